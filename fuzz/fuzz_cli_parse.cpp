// libFuzzer target: the CLI's coordinate and list parsing: parse_xy and
// resolve_cell (world metres and --cells, apps/chargenav/cli_map.cpp) and the robot's
// --footprint / radius (apps/chargenav/cli_common.cpp), and the sweep's comma lists (split_list,
// parse_list<int>, parse_list<double> in apps/chargenav/cmd_sweep.cpp, included here because
// they are internal to that file). The first input byte chooses the parser.
#include "../apps/chargenav/cmd_sweep.cpp"  // NB: the list parsers are file-local

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace chargenav;
  using namespace chargenav::cli;
  if (size < 1) return 0;
  const unsigned which = data[0] % 7;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  static const LoadedMap map{GridMap(10, 8, 0.5, {-1.0, 2.0}), std::nullopt, Cell{1, 1}, "fuzz.txt"};
  fuzz::expect_documented_errors([&] {
    switch (which) {
      case 0: {
        const Vec2 v = parse_xy(text, "--start");
        if (!std::isfinite(v.x) || !std::isfinite(v.y)) __builtin_trap();
        break;
      }
      case 1:
      case 2: {
        const Cell c = resolve_cell(map, text, which == 2, std::nullopt, "goal");
        if (!map.grid.in_bounds(c)) __builtin_trap();
        break;
      }
      case 3: {
        PlannerArgs a;
        a.footprint = text;
        const double r = a.planning_radius();
        if (!(r >= 0.0)) __builtin_trap();
        break;
      }
      case 4: (void)split_list(text, "--planners"); break;
      case 5: (void)parse_list<int>(text, "--sizes"); break;
      default: {
        for (double v : parse_list<double>(text, "--densities"))
          if (!std::isfinite(v)) __builtin_trap();
        break;
      }
    }
  });
  return 0;
}
