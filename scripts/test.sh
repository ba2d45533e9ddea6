#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine and runs every chargenav test (CTest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR="${BUILD_DIR:-build}"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j "$(nproc)"
# NB: one test more than the cores: the Slurm cluster test and the headless-browser
# tests mostly wait (scheduling, polling), and would hold a core idle (-j 3 on 2 cores:
# 69 s instead of 88 s for the suite). No test asserts wall time, so none can fail for it.
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(($(nproc) + 1))" --timeout 600
