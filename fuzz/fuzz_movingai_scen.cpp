// libFuzzer target: MovingAI .scen files (parse_scenarios).
#include "chargenav/search/movingai_scen.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace chargenav;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_documented_errors([&] {
    for (const ScenProblem& p : parse_scenarios(text, "fuzz.scen")) (void)scen_map_file_name(p);
  });
  return 0;
}
