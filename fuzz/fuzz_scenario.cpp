// libFuzzer target: scenario YAML (parse_scenario, docs/scenarios.md), with the
// repo's data/scenarios as the folder relative map paths resolve against.
#include "chargenav/sim/scenario.hpp"
#include "sim/sim_json.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace chargenav;
  const std::string text(reinterpret_cast<const char*>(data), size);
  ScenarioLoadOptions opt;
  opt.shared_data_dir = CHARGENAV_SHARED_DATA;
  fuzz::expect_documented_errors([&] {
    const Scenario sc = parse_scenario(text, "fuzz.yaml", CHARGENAV_SOURCE_DIR "/data/scenarios", opt);
    (void)scenario_json(sc).dump();
  });
  return 0;
}
