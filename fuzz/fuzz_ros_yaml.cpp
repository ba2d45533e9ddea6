// libFuzzer target: the ROS map_server YAML (load_ros_map) beside a valid 4x3 PGM
// named m.pgm, so the fuzzed yaml's fields decide what is read.
#include "chargenav/grid/map_io.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace chargenav;
  static const bool pgm_written = [] {
    fuzz::write_file("m.pgm", std::string_view("P5\n4 3\n255\n\x00\xff\xcd\x10\xfe\x00\x01\x02\x03\xcd\x05\xff", 23));
    return true;
  }();
  (void)pgm_written;
  const std::string path = fuzz::write_file("f.yaml", {reinterpret_cast<const char*>(data), size});
  MapLoadOptions opt;
  opt.max_file_bytes = 1 << 20;  // a yaml naming /dev/zero or a big file is refused quickly
  fuzz::expect_documented_errors([&] {
    const LoadedMap m = load_ros_map(path, opt);
    (void)m.grid.obstacle_count();
  });
  return 0;
}
