#!/usr/bin/env bash
# Installs the Debian packages skelgraph needs (only the missing ones), then configures and
# builds into build/ (or $SKELGRAPH_BUILD_DIR). Quick when repeated.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(build-essential cmake ninja-build pkg-config
  libeigen3-dev libnanoflann-dev libqhull-dev libpcl-dev
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3-dev python3-pybind11 pybind11-dev python3-numpy python3-pytest python3-networkx
  python3-matplotlib
  # python3 -m skelgraph.distributed: tiled builds fanned out on Dask
  python3-distributed
  # `pip install .` (setup.py runs CMake) and its test, which installs into a fresh venv
  python3-setuptools python3-wheel python3-pip python3-venv
  liboctomap-dev clang libclang-rt-14-dev
  # the sanitizer stage of test.sh (GCC's ASan/UBSan runtimes) and scripts/fuzz.sh (clang's
  # libFuzzer runtime above; llvm-symbolizer for readable crash reports)
  libasan8 libubsan1 llvm-14
  libpng-dev chromium
  # the ROS1 node (ros/): roscpp, the message headers it uses, the definitions and generators
  # our messages are built with; the master, roslaunch, rosrun and rospy (with the Python side
  # of the messages) for its tests
  libroscpp-dev libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev libnav-msgs-dev
  libvisualization-msgs-dev libstd-srvs-dev ros-std-msgs ros-geometry-msgs
  python3-genmsg python3-gencpp python3-genpy
  python3-rosmaster python3-roslaunch python3-rospy rosbash rospack-tools
  python3-sensor-msgs python3-nav-msgs python3-std-srvs python3-geometry-msgs
  python3-visualization-msgs)
# Node.js and npm fetch three.js for the viewer (viewer/package-lock.json); any install will do.
command -v npm >/dev/null 2>&1 || PACKAGES+=(nodejs npm)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "skelgraph setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# three.js for `skelgraph view`, at the version pinned in viewer/package-lock.json.
if [ ! -f viewer/node_modules/.package-lock.json ] ||
   [ viewer/package-lock.json -nt viewer/node_modules/.package-lock.json ]; then
  echo "skelgraph setup: npm ci in viewer/ (three.js)" >&2
  npm ci --prefix viewer --no-audit --no-fund >/dev/null
fi

BUILD_DIR="${SKELGRAPH_BUILD_DIR:-build}"
BUILD_TYPE="${SKELGRAPH_BUILD_TYPE:-Release}"
# The benchmarks (bench/, Google Benchmark) are built too, so that the test command keeps
# them compiling and BENCHMARK.md's numbers can be re-run from this build.
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DSKELGRAPH_BUILD_BENCH=ON \
    ${SKELGRAPH_CMAKE_ARGS:-} >/dev/null
fi
cmake --build "$BUILD_DIR" -j "${SKELGRAPH_JOBS:-2}"
