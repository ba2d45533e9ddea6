// libFuzzer target: MovingAI .map files (load_movingai_map), also through load_map.
#include "chargenav/grid/map_io.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace chargenav;
  const std::string path = fuzz::write_file("f.map", {reinterpret_cast<const char*>(data), size});
  fuzz::expect_documented_errors([&] {
    const LoadedMap m = load_map(path);
    (void)m.grid.obstacle_count();
  });
  return 0;
}
