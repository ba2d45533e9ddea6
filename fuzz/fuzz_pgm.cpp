// libFuzzer target: PGM images (P2 and P5, 8 and 16 bit) through a valid ROS yaml
// naming them. The first input byte chooses negate, mode and the unknown-cell rule.
#include "chargenav/grid/map_io.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace chargenav;
  if (size < 1) return 0;
  const unsigned flags = data[0];
  const std::string yaml = std::string("image: f.pgm\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\n") +
                           "negate: " + ((flags & 1) != 0 ? "1" : "0") +
                           "\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: " +
                           ((flags & 2) != 0 ? "scale" : "trinary") + "\n";
  const std::string yaml_path = fuzz::write_file("f.yaml", yaml);
  fuzz::write_file("f.pgm", {reinterpret_cast<const char*>(data) + 1, size - 1});
  MapLoadOptions opt;
  opt.unknown = (flags & 4) != 0 ? UnknownCells::free : UnknownCells::blocked;
  fuzz::expect_documented_errors([&] {
    const LoadedMap m = load_ros_map(yaml_path, opt);
    (void)m.grid.obstacle_count();
  });
  return 0;
}
