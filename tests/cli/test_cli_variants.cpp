/// `chargenav simulate --preset NAME` runs any of the scenario's fusion variants (the two
/// presets and the file's own `variants`, docs/scenarios.md); its JSON and its trace
/// report the variant's name; an unknown name exits 2 naming the known ones.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "cli_runner.hpp"

namespace chargenav::test {
namespace {

const std::string kScenario = "data/scenarios/paper_moving.yaml";

TEST(CliVariants, PresetRunsAVariantOfTheFileAndReportsItsName) {
  TempDir d;
  const std::string trace = (d.path / "t.json").string();
  const CliRun r = run_cli("simulate " + kScenario + " --preset improved_no_prediction --seed 4 --json --trace '" +
                           trace + "'");
  ASSERT_TRUE(r.code == 0 || r.code == 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["preset"], "improved_no_prediction");
  const auto t = nlohmann::json::parse(read_all(trace));
  EXPECT_EQ(t["preset"], "improved_no_prediction");
  EXPECT_EQ(t["result"]["preset"], "improved_no_prediction");
  EXPECT_EQ(t["options"]["dwa"]["predict_moving"], false);
  // The variant differs from the preset it starts from (the prediction is off): the
  // same seed with --preset improved drives otherwise.
  const CliRun imp = run_cli("simulate " + kScenario + " --preset improved --seed 4 --json");
  ASSERT_TRUE(imp.code == 0 || imp.code == 3) << imp.err;
  const auto ji = nlohmann::json::parse(imp.out);
  EXPECT_EQ(ji["preset"], "improved");
  EXPECT_NE(ji["travel_length_m"], j["travel_length_m"]);
}

TEST(CliVariants, AnUnknownVariantIsRefusedListingTheKnownOnes) {
  const CliRun r = run_cli("simulate " + kScenario + " --preset fastest --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("unknown variant 'fastest': the scenario has traditional, improved, improved_no_prediction"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace chargenav::test
