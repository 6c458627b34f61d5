#!/bin/sh
# Installs what is missing, builds, and runs every test (C++ unit tests, pvpython tests, XML GUI
# tests) under a virtual X server. Exits non-zero on any failure.
. "$(dirname "$0")/common.sh"
dti_install_dependencies
dti_build
cd "$DTI_BUILD"
dti_with_display ctest --output-on-failure -j "$(nproc)" "$@"
