find_package(benchmark REQUIRED)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS bench_srcs)
  get_filename_component(n ${src} NAME_WE)
  add_executable(${n} ${src})
  target_link_libraries(${n} PRIVATE chargenav::chargenav chargenav::internal benchmark::benchmark)
  target_compile_definitions(${n} PRIVATE
    CHARGENAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CHARGENAV_SHARED_DATA="${CHARGENAV_SHARED_DATA}"
    CHARGENAV_BINARY_DIR="${PROJECT_BINARY_DIR}")
endforeach()
# Boost only for the Boost Graph Library A* that bench_search compares against.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(bench_search PRIVATE Boost::headers)
