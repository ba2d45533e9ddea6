// The paper's claims, judged (include/chargenav/experiments/claims.hpp): on the real
// comparisons of the four paper maps, each verdict recomputed from the rows it
// reads, and flipped by changing those rows; the fused planner's claims on
// hand-made evidence.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/claims.hpp"
#include "chargenav/grid/map_io.hpp"

using namespace chargenav;

namespace {

using PaperMaps = std::map<std::string, PlannerComparison>;

const PaperMaps& paper_maps() {
  static const PaperMaps maps = [] {
    PaperMaps m;
    ComparisonOptions o;
    for (const PlannerKind k : kComparedPlanners) o.planners.push_back(default_options(k));
    for (const char* name : kPaperMaps)
      m.emplace(name, run_planner_comparison(
                          load_map(std::string(CHARGENAV_SOURCE_DIR) + "/data/maps/paper_" + name + ".txt"), o));
    return m;
  }();
  return maps;
}

PathMetrics& metrics_of(PaperMaps& m, const char* map, const char* row) {
  for (PlannerRun& r : m.at(map).rows)
    if (r.name == row) return r.metrics;
  throw std::logic_error("no row");
}

const Claim& claim_starting(const std::vector<Claim>& cs, const std::string& prefix) {
  for (const Claim& c : cs)
    if (c.statement.rfind(prefix, 0) == 0) return c;
  throw std::logic_error("no claim starting '" + prefix + "'");
}

MeanCi interval(double lo, double hi) {
  MeanCi m;
  m.n = 10;
  m.mean = 0.5 * (lo + hi);
  m.lo = lo;
  m.hi = hi;
  m.half_width = 0.5 * (hi - lo);
  return m;
}

}  // namespace

TEST(Claims, EveryStaticClaimIsJudgedWithoutASweep) {
  const std::vector<Claim> cs = judge_paper_claims(paper_maps(), nullptr, nullptr);
  ASSERT_EQ(cs.size(), 15u);
  for (const Claim& c : cs) {
    EXPECT_FALSE(c.statement.empty());
    EXPECT_EQ(c.sweep, "-") << c.statement;
    // The per-map lists lose their trailing separator.
    EXPECT_FALSE(c.paper_maps.size() >= 2 && c.paper_maps.substr(c.paper_maps.size() - 2) == "; ") << c.paper_maps;
  }
  // Claim 4 recomputed from the rows it reads.
  bool le = true;
  for (const char* m : kPaperMaps)
    le &= paper_maps().at(m).found_row("improved").metrics.collision_rate <=
          paper_maps().at(m).found_row("traditional").metrics.collision_rate + 1e-12;
  EXPECT_EQ(claim_starting(cs, "improved has a lower CR").verdict, le ? Verdict::supported : Verdict::contradicted);
}

TEST(Claims, ChangingTheRowsFlipsTheVerdicts) {
  PaperMaps m = paper_maps();
  // Improved colliding more than traditional on one map contradicts claim 4.
  metrics_of(m, "15x15", "improved").collision_rate = metrics_of(m, "15x15", "traditional").collision_rate + 0.1;
  EXPECT_EQ(claim_starting(judge_paper_claims(m, nullptr, nullptr), "improved has a lower CR").verdict,
            Verdict::contradicted);
  // A Bezier path longer than the improved one on one map contradicts "shortens".
  PaperMaps b = paper_maps();
  metrics_of(b, "45x45", "bezier").length_m = metrics_of(b, "45x45", "improved").length_m + 1.0;
  const std::vector<Claim> cb = judge_paper_claims(b, nullptr, nullptr);
  EXPECT_EQ(claim_starting(cb, "Bezier smoothing shortens").verdict, Verdict::contradicted);
  EXPECT_EQ(claim_starting(cb, "Bezier smoothing shortens").paper_maps, "no");
  // The minimum safety distance of 0.5 m on every map, or not.
  PaperMaps h = paper_maps();
  for (const char* name : kPaperMaps) metrics_of(h, name, "improved").min_clearance_m = 0.5;
  EXPECT_EQ(claim_starting(judge_paper_claims(h, nullptr, nullptr), "the minimum safety distance").verdict,
            Verdict::supported);
  metrics_of(h, "10x10", "improved").min_clearance_m = 0.4;
  EXPECT_EQ(claim_starting(judge_paper_claims(h, nullptr, nullptr), "the minimum safety distance").verdict,
            Verdict::contradicted);
}

TEST(Claims, FusionClaimsFollowTheIntervals) {
  FusionEvidence f;
  f.moving_seed = 7;
  f.moving_improved.travel_length_m = 30.0;
  f.moving_traditional.travel_length_m = 40.0;
  f.unknown_improved.success = true;
  f.unknown_improved.travel_length_m = 20.0;
  f.unknown_traditional.success = true;
  f.unknown_traditional.travel_length_m = 25.0;
  f.moving_improved.cycle_time_mean_s = 0.01;
  // Without the batches: the two single-run claims only.
  EXPECT_EQ(judge_paper_claims(paper_maps(), nullptr, &f).size(), 17u);
  BatchSummary ib, tb;
  ib.n = tb.n = 10;
  ib.travel_length_m = interval(30, 32);
  tb.travel_length_m = interval(38, 42);
  ib.travel_time_s = interval(100, 110);
  tb.travel_time_s = interval(150, 170);
  ib.min_clearance_m = interval(0.1, 0.2);
  tb.min_clearance_m = interval(0.3, 0.4);
  ib.collided = wilson_ci(0, 10);
  tb.collided = wilson_ci(3, 10);
  tb.success = wilson_ci(8, 10);
  f.moving_improved_batch = ib;
  f.moving_traditional_batch = tb;
  std::vector<Claim> cs = judge_paper_claims(paper_maps(), nullptr, &f);
  ASSERT_EQ(cs.size(), 20u);
  EXPECT_EQ(claim_starting(cs, "the improved fusion drives").verdict, Verdict::supported);
  EXPECT_EQ(claim_starting(cs, "the improved DWA avoids").verdict, Verdict::supported);
  EXPECT_EQ(claim_starting(cs, "the improved fusion keeps").verdict, Verdict::contradicted);
  EXPECT_EQ(claim_starting(cs, "with unknown obstacles").verdict, Verdict::supported);
  EXPECT_EQ(claim_starting(cs, "the method keeps computational").verdict, Verdict::supported);
  // Overlapping intervals decide nothing; a collision contradicts "avoids".
  f.moving_improved_batch->travel_length_m = interval(35, 41);
  f.moving_improved_batch->collided = wilson_ci(1, 10);
  f.moving_improved_batch->min_clearance_m = interval(0.2, 0.35);
  cs = judge_paper_claims(paper_maps(), nullptr, &f);
  EXPECT_EQ(claim_starting(cs, "the improved fusion drives").verdict, Verdict::not_testable);
  EXPECT_EQ(claim_starting(cs, "the improved DWA avoids").verdict, Verdict::contradicted);
  EXPECT_EQ(claim_starting(cs, "the improved fusion keeps").verdict, Verdict::not_testable);
}

TEST(Claims, AMissingPaperMapIsAnError) {
  PaperMaps m = paper_maps();
  m.erase("45x45");
  try {
    (void)judge_paper_claims(m, nullptr, nullptr);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("45x45"), std::string::npos) << e.what();
  }
}

TEST(Claims, VerdictNames) {
  EXPECT_EQ(to_string(Verdict::supported), "supported");
  EXPECT_EQ(to_string(Verdict::contradicted), "contradicted");
  EXPECT_EQ(to_string(Verdict::not_testable), "not testable");
  EXPECT_EQ(verdict_of(true, true), Verdict::supported);
  EXPECT_EQ(verdict_of(false, true), Verdict::contradicted);
  EXPECT_EQ(verdict_of(false, false), Verdict::not_testable);
}
