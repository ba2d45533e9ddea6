#!/usr/bin/env bash
# Installs every Debian package that chargenav's build, tests and main job need.
# Idempotent; run as root (or via sudo). Skips apt-get when everything is present.
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config git
  ccache   # used when installed: the examples' and the pip test's builds (docs/install.md)
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libcairo2-dev libfftw3-dev libboost-graph-dev libeigen3-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  clang libclang-rt-14-dev llvm   # fuzz targets (libFuzzer, ASan/UBSan runtimes, llvm-symbolizer)
  python3
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib   # the Python package (docs/python.md)
  slurm-wlm munge   # the single-node Slurm cluster of tests/slurm/slurm_test.sh (docs/cluster.md)
  chromium
  help2man lintian   # the Debian package: its man page and its check (lintian brings file and dpkg-dev, which CPack's dpkg-shlibdeps step runs; docs/install.md)
  python3-pip python3-setuptools python3-wheel python3-venv   # pip install --no-build-isolation . (docs/install.md)
  # The ROS 1 nodes and their integration tests (ros1/, docs/ros.md; CTest label ros1):
  # roscore, roscpp and the message packages found by pkg-config, rospy and actionlib for the tests.
  ros-core libroscpp-dev libactionlib-dev libtf2-ros-dev libnav-msgs-dev libsensor-msgs-dev
  libgeometry-msgs-dev libmove-base-msgs-dev libvisualization-msgs-dev python3-actionlib
  python3-rosbag librosbag-dev
  python3-rospy python3-roslaunch python3-nav-msgs python3-sensor-msgs python3-tf2-msgs
  python3-visualization-msgs python3-rosgraph-msgs
)
missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
