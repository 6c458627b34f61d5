# Shared by scripts/demo.sh and scripts/test.sh: install what is missing, configure, build.
# Idempotent: apt runs only when a package is missing, CMake configures only once, and the
# build is incremental, so a second run with nothing changed takes seconds.
set -eu

DTI_ROOT=$(cd "$(dirname "$0")/.." && pwd)
DTI_BUILD=${DTI_BUILD:-"$DTI_ROOT/build"}

# Debian 12 packages: ParaView 5.11 and its SDK, the -dev packages of every module that
# find_package(ParaView) loads (see docs/building.md), Teem (the NRRD
# reader's library, and teem-unu to write test files), the test tools.
DTI_PACKAGES="paraview paraview-dev python3-paraview python3-numpy libeigen3-dev libgtest-dev
cmake ninja-build g++ qtbase5-dev libqt5svg5-dev qttools5-dev libqt5x11extras5-dev
libqt5opengl5-dev qtxmlpatterns5-dev-tools libutfcpp-dev libhdf5-mpi-dev libnetcdf-dev
libtiff-dev libtheora-dev libpng-dev libxml2-dev liblzma-dev liblz4-dev libjpeg-dev libglew-dev
libgl2ps-dev libgdal-dev libfreetype-dev libavcodec-dev libavformat-dev libavutil-dev
libswscale-dev libexpat1-dev libboost-dev libdouble-conversion-dev zlib1g-dev libx11-dev
libxt-dev mpi-default-dev python3-mpi4py libpython3-dev libgl-dev libglu1-mesa-dev libtbb-dev
libjsoncpp-dev libpugixml-dev libprotobuf-dev libcgns-dev libexodusii-dev libfmt-dev libproj-dev
xvfb xauth libteem-dev teem-apps mrtrix3 python3-nibabel python3-dipy"

dti_install_dependencies() {
  missing=""
  for p in $DTI_PACKAGES; do
    status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    case "$status" in *"install ok installed"*) ;; *) missing="$missing $p" ;; esac
  done
  [ -z "$missing" ] && return 0
  echo "== installing:$missing"
  sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  $sudo apt-get update
  # shellcheck disable=SC2086
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends $missing
}

dti_build() {
  if [ ! -f "$DTI_BUILD/CMakeCache.txt" ]; then
    echo "== configuring in $DTI_BUILD"
    cmake -S "$DTI_ROOT" -B "$DTI_BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON
  fi
  echo "== building"
  cmake --build "$DTI_BUILD" -j "$(nproc)"
}

# Runs a command under a virtual X server (rendering uses Mesa's llvmpipe), unless a display
# is already there.
dti_with_display() {
  if [ -n "${DISPLAY:-}" ]; then
    "$@"
  else
    # -n: start the search for a free display at a number drawn from our pid, so that two runs
    # starting together (xvfb-run's default is 99 for everyone) do not race for the same one.
    # -noreset: by default Xvfb resets whenever its last client disconnects, and a client that
    # connects during that reset is refused ("bad X server connection" in XOpenDisplay). Two
    # concurrent loops of 40 pvpython starts (2026-12-13): 6 and 4 or more of 80 failed in two
    # runs by default, 0 of 80 in each of two runs with -noreset.
    xvfb-run -a -n $(( $$ % 800 + 100 )) -s "-screen 0 1280x1024x24 -noreset" "$@"
  fi
}

dti_plugin() { cat "$DTI_BUILD/DTIFibersPluginPath.txt"; }
