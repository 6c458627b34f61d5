#!/bin/sh
# Installs what is missing, builds, and runs every test (C++ unit tests, pvpython tests, XML GUI
# tests) under a virtual X server. Exits non-zero on any failure.
. "$(dirname "$0")/common.sh"
dti_install_dependencies
dti_build
cd "$DTI_BUILD"
# --repeat until-pass:2: a guard against infrastructure failures before any plugin code runs.
# The one seen here ("bad X server connection": Xvfb resetting when its last client left, while
# the next test connected) is fixed by -noreset in dti_with_display; a test that really fails
# fails both times, and a retry shows in the output.
dti_with_display ctest --output-on-failure -j "$(nproc)" --repeat until-pass:2 "$@"
