// libFuzzer target: NumPy .npy files as BARN grids (load_npy_grid) and as BARN
// path files (load_barn_path).
#include "chargenav/grid/map_io.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace chargenav;
  const std::string path = fuzz::write_file("f.npy", {reinterpret_cast<const char*>(data), size});
  fuzz::expect_documented_errors([&] {
    const LoadedMap m = load_npy_grid(path);
    (void)m.grid.obstacle_count();
  });
  fuzz::expect_documented_errors([&] { (void)load_barn_path(path, 30); });
  return 0;
}
