// libFuzzer target: chargenav's text grid (parse_text_grid), and a round trip of
// every map it accepts through format_text_grid.
#include "chargenav/grid/map_io.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace chargenav;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_documented_errors([&] {
    const LoadedMap m = parse_text_grid(text, "fuzz.txt");
    // A start and goal on the same cell cannot be written (documented InvalidInput).
    const LoadedMap back = parse_text_grid(format_text_grid(m), "back.txt");
    if (!(back.grid == m.grid) || back.start != m.start || back.goal != m.goal) __builtin_trap();
  });
  return 0;
}
