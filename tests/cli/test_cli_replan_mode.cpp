// `simulate --set overrides.common.fusion.replan.mode=...` reaches the controller through
// the declared option (ReplanOptions::mode): next_cycle re-plans on paper_unknown, gives
// the same episode twice and reaches the goal like sync; a bad mode is exit 2 naming the
// field and the choices.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

using chargenav::test::run_cli;

namespace {

nlohmann::json simulate(const std::string& mode) {
  const auto r = run_cli("simulate data/scenarios/paper_unknown.yaml --json --set overrides.common.fusion.replan.mode=" +
                         mode);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

/// The episode's result without its wall-clock figures.
nlohmann::json deterministic(nlohmann::json j) {
  if (j.contains("result")) j = j["result"];
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [k, v] : j.items())
    if (k.find("time_mean") == std::string::npos && k.find("time_max") == std::string::npos &&
        k.find("plan_time") == std::string::npos && k != "wall_time_s" && k != "realtime_factor")
      out[k] = v;
  return out;
}

}  // namespace

TEST(CliReplanMode, NextCycleThroughSetIsDeterministicAndReachesTheGoal) {
  const nlohmann::json a = deterministic(simulate("next_cycle"));
  const nlohmann::json b = deterministic(simulate("next_cycle"));
  const nlohmann::json s = deterministic(simulate("sync"));
  ASSERT_TRUE(a.contains("replans")) << a.dump();
  EXPECT_EQ(a, b);
  EXPECT_GT(a["replans"].get<int>(), 0);
  EXPECT_EQ(a["success"], s["success"]);
  EXPECT_TRUE(a["success"].get<bool>());
  EXPECT_NE(a["travel_length_m"], s["travel_length_m"]);  // the mode took effect: a plan adopted a cycle late
}

TEST(CliReplanMode, ABadModeNamesTheFieldAndTheChoices) {
  const auto r = run_cli("simulate data/scenarios/paper_unknown.yaml --set overrides.common.fusion.replan.mode=soon");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("overrides.common.fusion.replan.mode"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sync, next_cycle, background"), std::string::npos) << r.err;
}
