#!/usr/bin/env bash
# Builds the Debian package chargenav_<version>_<arch>.deb into the build folder and
# checks it with lintian (docs/install.md). On a fresh Debian 12 machine:
#   bash scripts/package.sh && sudo apt install ./build/chargenav_*.deb
# BUILD_DIR (default build) is configured in Release if it is not yet; the package is
# made of the build's install rules with the prefix /usr (cmake/packaging.cmake).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR="${BUILD_DIR:-build}"
if [[ ! -f $BUILD_DIR/CMakeCache.txt ]]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$BUILD_DIR/CMakeCache.txt")
if [[ $build_type != Release ]]; then
  echo "package: $BUILD_DIR is a '$build_type' build; the package is made from a Release build (BUILD_DIR=...)" >&2
  exit 2
fi
# What the package holds: the libraries, the CLI, the Python module, the man page and
# the changelog (not the tests or the benchmarks).
cmake --build "$BUILD_DIR" -j "$(nproc)" --target chargenav_cli chargenav_python chargenav_man chargenav_deb_changelog
rm -f "$BUILD_DIR"/chargenav_*.deb
(cd "$BUILD_DIR" && cpack -G DEB)
deb=$(ls "$BUILD_DIR"/chargenav_*.deb)
# Errors fail; warnings are printed (docs/install.md lists what lintian says).
lintian --fail-on error "$deb" 2> >(grep -v "running with root privileges is not recommended" >&2)
echo "package: $deb ($(dpkg-deb -f "$deb" Version)); install it with: apt install ./$deb"
