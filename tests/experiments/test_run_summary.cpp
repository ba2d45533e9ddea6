// The simulate run summary (include/chargenav/experiments/run_summary.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "chargenav/core/random.hpp"
#include "chargenav/experiments/run_summary.hpp"

using namespace chargenav;

TEST(RunSummary, MeansOverTheSuccessfulRunsOnly) {
  Rng rng(3);
  std::vector<EpisodeResult> rs(40);
  double len = 0.0, time = 0.0, cycles = 0.0, min_c = 1e9, max_cycle = 0.0;
  int ok = 0, col = 0, rep = 0;
  for (EpisodeResult& r : rs) {
    r.success = rng.uniform(0.0, 1.0) < 0.6;
    r.collisions = static_cast<int>(rng.uniform_int(0, 3));
    r.replans = static_cast<int>(rng.uniform_int(0, 5));
    r.travel_length_m = rng.uniform(10.0, 50.0);
    r.travel_time_s = rng.uniform(20.0, 200.0);
    r.min_clearance_m = rng.uniform(0.0, 1.0);
    r.cycle_time_mean_s = rng.uniform(1e-3, 1e-2);
    r.cycle_time_max_s = r.cycle_time_mean_s * rng.uniform(1.0, 5.0);
    if (r.success) {
      ++ok;
      len += r.travel_length_m;
      time += r.travel_time_s;
    }
    col += r.collisions;
    rep += r.replans;
    cycles += r.cycle_time_mean_s;
    min_c = std::min(min_c, r.min_clearance_m);
    max_cycle = std::max(max_cycle, r.cycle_time_max_s);
  }
  const EpisodeRunsSummary s = summarize_runs(rs);
  EXPECT_EQ(s.runs, 40);
  EXPECT_EQ(s.successes, ok);
  EXPECT_EQ(s.collisions, col);
  EXPECT_EQ(s.replans, rep);
  EXPECT_NEAR(s.mean_length_m(), len / ok, 1e-9);
  EXPECT_NEAR(s.mean_time_s(), time / ok, 1e-9);
  EXPECT_NEAR(s.mean_cycle_time_s(), cycles / 40, 1e-15);
  EXPECT_DOUBLE_EQ(s.min_clearance_m, min_c);
  EXPECT_DOUBLE_EQ(s.cycle_time_max_s, max_cycle);
  // A failed run longer than every success does not move the means.
  EpisodeRunsSummary t = s;
  EpisodeResult far;
  far.travel_length_m = 1e6;
  far.travel_time_s = 1e6;
  far.min_clearance_m = 5.0;
  t.add(far);
  EXPECT_DOUBLE_EQ(t.mean_length_m(), s.mean_length_m());
  EXPECT_DOUBLE_EQ(t.min_clearance_m, s.min_clearance_m);
  EXPECT_EQ(t.runs, 41);
}

TEST(RunSummary, NoSuccessGivesNoMean) {
  std::vector<EpisodeResult> rs(3);
  const EpisodeRunsSummary s = summarize_runs(rs);
  EXPECT_TRUE(std::isnan(s.mean_length_m()));
  EXPECT_TRUE(std::isnan(s.mean_time_s()));
  EXPECT_TRUE(std::isnan(summarize_runs({}).mean_cycle_time_s()));
}
