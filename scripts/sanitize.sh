#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer + UndefinedBehaviorSanitizer in its own
# folder and runs it; any sanitizer report aborts the test that made it, so the run
# fails (docs/reliability.md). Run after scripts/setup.sh (scripts/test.sh runs it).
#   BUILD_DIR  build folder (default build-asan)
#   SANITIZE   the -fsanitize= list (default address,undefined)
#   CXX_CLANG  the compiler (default clang++: it builds the instrumented suite about
#              twice as fast as g++, and the same build then holds the fuzz targets)
#   SANITIZE_FUZZ  ON (default) also builds fuzz/ into this folder (-fsanitize=fuzzer-no-link
#              on every target), so `BUILD_DIR=build-asan scripts/fuzz.sh` reuses it
#   CHARGENAV_CMAKE_ARGS  extra configure arguments (e.g. -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build-asan}"
SANITIZE="${SANITIZE:-address,undefined}"
CXX_CLANG="${CXX_CLANG:-clang++}"
SANITIZE_FUZZ="${SANITIZE_FUZZ:-ON}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:check_initialization_order=1:strict_init_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}"
# NB: -O1 keeps the instrumented libraries fast to build and run; the test bodies
# (GoogleTest macros, no hot loop) and the CLI's glue are built at -O0, 2-2.5x faster
# than at -O1 (CHARGENAV_TEST_OPTIMIZE, CHARGENAV_CLI_OPTIMIZE); the benchmarks are not
# built (they are not tests). One clang build serves the tests and the fuzz
# targets: CI builds the instrumented library once, not twice.
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$CXX_CLANG" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCHARGENAV_SANITIZE="$SANITIZE" -DCHARGENAV_FUZZ="$SANITIZE_FUZZ" -DCHARGENAV_TEST_OPTIMIZE=-O0 -DCHARGENAV_CLI_OPTIMIZE=-O0 -DCHARGENAV_BUILD_BENCH=OFF ${CHARGENAV_CMAKE_ARGS:-}
cmake --build "$BUILD_DIR" -j "$(nproc)"
# NB: the seed batches (the same episode code over 20-100 seeds: Soak, the 50-seed
# moving-obstacle episode, the four ROS scenarios x 20 seeds) and the viewer's headless
# Chromium runs (JavaScript, not our C++) are left to the Release suite of
# scripts/test.sh: under the sanitizers they took about a third of this run, and every
# code path they exercise also runs here, on fewer seeds, in the other tests
# (docs/reliability.md). The single-node Slurm cluster test (slurm.single_node) tests
# Slurm's handling of the job array, not our code, which its unit tests cover here. The
# `reproduce --quick` run and the report check on it (36-55 s under the sanitizers) test
# that the committed report is what the code makes: a Release question; every part of
# the pipeline it runs is in the sanitizer run through the sweep, ablation and episode tests.
# OptionAgreement.ScenarioOptionsAgreeInYamlSetAndJson (224 s here: every declared option
# loaded three ways, hundreds of scenario loads) checks that YAML, --set and JSON agree, a
# question of logic; the parser's memory safety is fuzz_scenario's and fuzz_cli_parse's
# below, and the other OptionAgreement tests stay.
# SANITIZE_EXCLUDE='' runs everything.
SANITIZE_EXCLUDE="${SANITIZE_EXCLUDE-^(Soak\.|Episode\.MovingObstaclesImprovedHasNoCollisionOver50Seeds|Maps/RosScenario\.ImprovedReaches|ViewerChromium\.|slurm\.|reproduce_quick_|ReproduceReport\.|OptionAgreement\.ScenarioOptionsAgreeInYamlSetAndJson)}"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" --timeout 900 ${SANITIZE_EXCLUDE:+-E "$SANITIZE_EXCLUDE"}
