#!/bin/sh
# Installs what is missing, builds, and runs the main job on the embedded default data (the DTI
# Phantom): pictures go to demo-output/ (or $1), a summary to the terminal.
. "$(dirname "$0")/common.sh"
dti_install_dependencies
dti_build
out=${1:-"$DTI_ROOT/demo-output"}
mkdir -p "$out"
dti_with_display pvpython --dr "$DTI_ROOT/scripts/demo.py" --plugin "$(dti_plugin)" --output-dir "$out"
