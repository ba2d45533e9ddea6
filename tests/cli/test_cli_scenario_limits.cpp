// Scenario limits before allocation, as a CLI user sees them (docs/scenarios.md,
// "Limits"): `chargenav simulate bad.yaml` with 10^9 DWA samples, a 10^-9 s control
// period, a time limit giving 10^10 cycles or an absurd rollout exits 2 at once with one
// line naming the file, the line, the field and the limit (never bad_alloc).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "cli_runner.hpp"

using chargenav::test::run_cli;
using chargenav::test::TempDir;

namespace {

const char* kMap = "# resolution: 1\n..........\n..........\n....##....\n....##....\n..........\n";
const char* kBase =
    "map: map.txt\n"
    "start: {x: 0.5, y: 0.5}\n"
    "goal: {x: 9.5, y: 4.5}\n"
    "robot:\n"
    "  kind: mecanum\n"
    "  footprint: {shape: circle, radius_m: 0.3}\n";

void expect_refused(const std::string& extra, std::initializer_list<std::string> needles, const std::string& flags = "") {
  TempDir d;
  d.write("map.txt", kMap);
  const auto p = d.write("bad.yaml", std::string(kBase) + extra);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_cli("simulate '" + p.string() + "'" + flags);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.code, 2) << extra << "\nstderr: " << r.err;
  EXPECT_EQ(r.err.rfind("chargenav: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line expected: " << r.err;
  EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
  for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << r.err << "' lacks '" << n << "'";
  EXPECT_LT(s, 10.0) << "refused only after " << s << " s";
}

}  // namespace

TEST(CliScenarioLimits, TenToTheNineDwaSamples) {
  expect_refused("overrides:\n  common:\n    dwa: {samples: {vx: 1000, vy: 1000, wz: 1000}}\n",
                 {"bad.yaml:9:", "field 'overrides.common.dwa'", "dwa.samples: expected at most limits.max_samples (100000)",
                  "got 1000 x 1000 x 1000 + 1 = 1000000001"});
}

TEST(CliScenarioLimits, RolloutPoseBuffer) {
  expect_refused("overrides:\n  improved:\n    dwa: {horizon_s: 1000, dt_s: 0.1}\n",
                 {"bad.yaml:9:", "expected at most limits.max_rollout_poses (16777216) rollout poses", "= 20012001"});
}

TEST(CliScenarioLimits, TenToTheMinusNineSecondControlPeriod) {
  expect_refused("control_period_s: 1e-9\n",
                 {"bad.yaml:7:", "field 'control_period_s'", "[0.0001, 10] s (the limit: 0.0001 s), got 1e-09"});
}

TEST(CliScenarioLimits, TimeLimitGivingTooManyCycles) {
  expect_refused("time_limit_s: 1e9\n", {"bad.yaml:7:", "field 'time_limit_s'",
                                          "expected at most limits.max_cycles (1000000) control cycles", "= 1e+10"});
  expect_refused("physics_substeps: 1000\ntime_limit_s: 3000\n",
                 {"bad.yaml:7:", "field 'physics_substeps'", "expected at most limits.max_physics_steps"});
}

TEST(CliScenarioLimits, TraceOfAnEpisodeTooLongToRecord) {
  TempDir out;
  expect_refused("time_limit_s: 20000\n",
                 {"200000 cycles", "limit of 100000 trace steps (TraceOptions::max_steps)"},
                 " --trace '" + (out.path / "t.json").string() + "'");
}
