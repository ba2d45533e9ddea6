# libFuzzer targets, one per reader (docs/reliability.md). Configured by the top
# level with -DCHARGENAV_FUZZ=ON and clang, which also builds every library with
# -fsanitize=fuzzer-no-link plus CHARGENAV_SANITIZE (address,undefined by default):
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCHARGENAV_FUZZ=ON \
#         -DCHARGENAV_BUILD_TESTS=OFF -DCHARGENAV_BUILD_BENCH=OFF
#   ninja -C build-fuzz fuzz_all
#   build-fuzz/fuzz/fuzz_npy -max_total_time=20 fuzz/corpus/fuzz_npy
# Seed corpora: fuzz/corpus/<target>/ (committed, small).
# The third-party data: CHARGENAV_SHARED_DATA (top-level CMakeLists.txt; default data/third_party).

add_custom_target(fuzz_all)
function(chargenav_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${F_LIBS} chargenav::internal)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE
    CHARGENAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CHARGENAV_SHARED_DATA="${CHARGENAV_SHARED_DATA}")
  add_dependencies(fuzz_all ${name})
endfunction()

chargenav_fuzz_target(fuzz_movingai_map LIBS chargenav::grid)
chargenav_fuzz_target(fuzz_movingai_scen LIBS chargenav::search)
chargenav_fuzz_target(fuzz_ros_yaml LIBS chargenav::grid)
chargenav_fuzz_target(fuzz_pgm LIBS chargenav::grid)
chargenav_fuzz_target(fuzz_npy LIBS chargenav::grid)
chargenav_fuzz_target(fuzz_text_grid LIBS chargenav::grid)
chargenav_fuzz_target(fuzz_scenario LIBS chargenav::sim)
chargenav_fuzz_target(fuzz_trace LIBS chargenav::render)
# NB: the CLI's shared sources (apps/), cmd_merge.cpp among them, which cmd_sweep.cpp
# (included by the target) calls; built with the coverage flags when CHARGENAV_FUZZ.
if(NOT TARGET chargenav_cli_shared)
  message(FATAL_ERROR "CHARGENAV_FUZZ needs CHARGENAV_BUILD_CLI=ON (fuzz_cli_parse parses the CLI's flags)")
endif()
chargenav_fuzz_target(fuzz_cli_parse LIBS chargenav_cli_shared)
