#!/usr/bin/env bash
# Builds every libFuzzer target (fuzz/) with clang, ASan and UBSan, and runs each
# for a bounded time on a copy of its seed corpus fuzz/corpus/<target>/; fails when
# any target crashes, hangs (> 5 s on one input), leaks, exceeds 2 GB or trips a
# sanitizer. Prints the inputs each target executed (docs/reliability.md).
#   BUILD_DIR   build folder (default build-fuzz)
#   FUZZ_TIME   seconds per target (default 20)
#   FUZZ_TARGETS  space-separated subset (default: all)
#   FUZZ_JOBS   targets run at once (default: the number of cores)
# A crashing input is left in $BUILD_DIR/fuzz-artifacts/; reproduce it with
#   $BUILD_DIR/fuzz/<target> $BUILD_DIR/fuzz-artifacts/<target>-crash-...
#   CHARGENAV_CMAKE_ARGS  extra configure arguments (e.g. -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build-fuzz}"
FUZZ_TIME="${FUZZ_TIME:-20}"
CXX_CLANG="${CXX_CLANG:-clang++}"
ALL="fuzz_movingai_map fuzz_movingai_scen fuzz_ros_yaml fuzz_pgm fuzz_npy fuzz_text_grid fuzz_scenario fuzz_trace fuzz_cli_parse"
TARGETS="${FUZZ_TARGETS:-$ALL}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}"
# NB: a folder scripts/sanitize.sh configured with the fuzz targets (CHARGENAV_FUZZ=ON,
# as .ci/run does with BUILD_DIR=build-asan) is reused as it is: same flags, no rebuild.
if ! grep -qs '^CHARGENAV_FUZZ:BOOL=ON' "$BUILD_DIR/CMakeCache.txt"; then
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$CXX_CLANG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCHARGENAV_FUZZ=ON -DCHARGENAV_BUILD_TESTS=OFF -DCHARGENAV_BUILD_BENCH=OFF ${CHARGENAV_CMAKE_ARGS:-}
fi
# shellcheck disable=SC2086
cmake --build "$BUILD_DIR" -j "$(nproc)" --target $TARGETS
rm -rf "$BUILD_DIR/fuzz-work" "$BUILD_DIR/fuzz-artifacts"
mkdir -p "$BUILD_DIR/fuzz-artifacts"
# One target per core at a time (each libFuzzer run is single-threaded).
JOBS="${FUZZ_JOBS:-$(nproc)}"
run_target() {
  local t=$1 work="$BUILD_DIR/fuzz-work/$1" log="$BUILD_DIR/fuzz-work/$1.log"
  mkdir -p "$work"
  echo "fuzz: $t for ${FUZZ_TIME} s"
  # NB: new inputs go to the work folder (the first corpus folder), never into the repo.
  if "$BUILD_DIR/fuzz/$t" -max_total_time="$FUZZ_TIME" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$BUILD_DIR/fuzz-artifacts/$t-" "$work" "fuzz/corpus/$t" >"$log" 2>&1; then
    echo ok >"$BUILD_DIR/fuzz-work/$t.status"
  else
    echo FAILED >"$BUILD_DIR/fuzz-work/$t.status"
  fi
}
running=0
for t in $TARGETS; do
  run_target "$t" &
  running=$((running + 1))
  if ((running >= JOBS)); then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true
failed=()
summary=""
for t in $TARGETS; do
  log="$BUILD_DIR/fuzz-work/$t.log"
  status=$(cat "$BUILD_DIR/fuzz-work/$t.status" 2>/dev/null || echo FAILED)
  if [[ $status != ok ]]; then
    failed+=("$t")
    tail -n 60 "$log" || true
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  cov=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1 | sed -E 's/.*cov: ([0-9]+).*/\1/')
  summary+=$(printf '%-20s %-7s execs %-10s cov %s' "$t" "$status" "${execs:-?}" "${cov:-?}")$'\n'
done
echo "fuzz summary (${FUZZ_TIME} s per target):"
printf '%s' "$summary"
if ((${#failed[@]})); then
  echo "fuzz: FAILED: ${failed[*]} (inputs in $BUILD_DIR/fuzz-artifacts/)"
  exit 1
fi
