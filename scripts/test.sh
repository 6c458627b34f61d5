#!/bin/sh
# Installs what is missing, builds, and runs every test (C++ unit tests, pvpython tests, XML GUI
# tests) under a virtual X server. Exits non-zero on any failure.
. "$(dirname "$0")/common.sh"
dti_install_dependencies
dti_build
cd "$DTI_BUILD"
# --repeat until-pass:3: on this Debian/Xvfb/llvmpipe stack about 1 in 20 pvpython or paraview
# starts fails in XOpenDisplay ("bad X server connection", reproduced with a two-line script that
# only opens a render view), before any plugin code runs. A test that really fails fails all
# three times; the retries are listed in the output.
dti_with_display ctest --output-on-failure -j "$(nproc)" --repeat until-pass:3 "$@"
