// The robustness study (experiments/robustness.hpp): its conditions come from the
// realistic level, its cells count what its episodes did, and nothing depends on the
// thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <set>
#include <stdexcept>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/robustness.hpp"
#include "sim/sim_test_util.hpp"

using namespace chargenav;

namespace {

/// test::small_room (a 12 x 8 m room at 0.25 m with a wall segment) with a 40 s limit
/// and one walker crossing the route.
Scenario room_with_walker() {
  Scenario sc = test::small_room(40.0);
  MovingObstacleSpec walker;
  walker.kind = MovingKind::pedestrian;
  walker.shape = ObstacleShape::circle;
  walker.size = 0.3;
  walker.motion = MotionKind::ping_pong;
  walker.waypoints = {{3.5, 1.0}, {3.5, 7.0}};
  walker.speed_min = 0.3;
  walker.speed_max = 0.6;
  walker.phase.reset();  // drawn from the seed
  WorldSpec w = *sc.world;
  w.moving = {walker};
  sc.set_world(std::move(w));
  return sc;
}

const RobustnessCondition& condition(const std::vector<RobustnessCondition>& cs, const std::string& name) {
  for (const RobustnessCondition& c : cs)
    if (c.name == name) return c;
  throw std::runtime_error("no condition " + name);
}

std::vector<RobustnessCondition> subset(const std::vector<std::string>& names) {
  const std::vector<RobustnessCondition> all = robustness_conditions();
  std::vector<RobustnessCondition> out;
  for (const std::string& n : names) out.push_back(condition(all, n));
  return out;
}

/// A hand-made episode result.
EpisodeResult fake(bool success, int active, int passive, double time, double rmse, int samples,
                   Outcome outcome = Outcome::goal) {
  EpisodeResult r;
  r.success = success;
  r.outcome = success ? Outcome::goal : outcome;
  r.collisions_active = active;
  r.collisions_passive = passive;
  r.collisions = active + passive;
  r.travel_time_s = time;
  r.track_velocity_rmse_mps = rmse;
  r.track_velocity_samples = samples;
  return r;
}

}  // namespace

// The list: ideal, the six imperfections alone, realistic, harsh; each alone condition
// is ideal with exactly its fields at the realistic level's values.
TEST(Robustness, ConditionsAreBuiltFromTheRealisticLevel) {
  const std::vector<RobustnessCondition> cs = robustness_conditions();
  const std::vector<std::string> names = {"ideal", "pose noise", "drift", "latency", "slip", "lidar",
                                          "social pedestrians", "realistic", "harsh"};
  ASSERT_EQ(cs.size(), names.size());
  for (std::size_t k = 0; k < cs.size(); ++k) EXPECT_EQ(cs[k].name, names[k]);
  const RealismOptions ideal = realism_level(RealismLevel::ideal);
  const RealismOptions realistic = realism_level(RealismLevel::realistic);
  EXPECT_TRUE(realism_field_differences(ideal, cs[0].realism).empty());
  EXPECT_TRUE(cs[0].fields.empty());
  EXPECT_EQ(cs[0].noise_level, 0.0);
  EXPECT_TRUE(realism_field_differences(realistic, condition(cs, "realistic").realism).empty());
  EXPECT_EQ(condition(cs, "realistic").noise_level, 1.0);
  EXPECT_TRUE(realism_field_differences(realism_level(RealismLevel::harsh), condition(cs, "harsh").realism).empty());
  EXPECT_EQ(condition(cs, "harsh").noise_level, 2.0);

  const std::pair<const char*, std::vector<std::string>> expected[] = {
      {"pose noise", {"pose_noise_m", "pose_noise_deg"}},
      {"drift", {"drift_m_per_m", "drift_deg_per_m"}},
      {"latency", {"latency_cycles"}},
      {"slip", {"slip.scale_vx", "slip.scale_vy", "slip.noise_mps", "slip.noise_radps"}},
      {"lidar", {"perception", "lidar.dropout"}},
      {"social pedestrians", {"social_pedestrians"}},
  };
  std::set<std::string> alone;
  for (const auto& [name, fields] : expected) {
    SCOPED_TRACE(name);
    const RobustnessCondition& c = condition(cs, name);
    EXPECT_TRUE(std::isnan(c.noise_level));
    EXPECT_EQ(realism_field_differences(ideal, c.realism), fields);  // differs from ideal in exactly these
    EXPECT_EQ(c.fields, fields);
    // ... and in each of them it has the realistic level's value.
    for (const std::string& f : realism_field_differences(realistic, c.realism))
      EXPECT_EQ(std::find(fields.begin(), fields.end(), f), fields.end()) << f << " is not realistic's";
    EXPECT_EQ(c.realism.lidar.beams, realistic.lidar.beams);  // the lidar block as a whole
    EXPECT_FALSE(c.realism.recovery);
    EXPECT_FALSE(c.realism.compensate_latency);
    alone.insert(fields.begin(), fields.end());
  }
  // Together with the remedies (recovery, latency compensation: not imperfections) they
  // are the whole level.
  alone.insert("recovery");
  alone.insert("compensate_latency");
  const std::vector<std::string> whole = realism_field_differences(ideal, realistic);
  EXPECT_EQ(alone, std::set<std::string>(whole.begin(), whole.end()));
}

// The cells count their episodes: hand-made results, so every figure is known.
TEST(Robustness, CellsCountTheirEpisodes) {
  const std::vector<RobustnessCondition> cs = subset({"ideal", "lidar"});
  std::vector<RobustnessEpisode> eps;
  // ideal, traditional: 1 of 3 reached the goal, contacts 2+1 active, 1 passive.
  eps.push_back({0, 0, Preset::traditional, 1, fake(true, 0, 0, 20.0, 0.0, 0)});
  eps.push_back({0, 0, Preset::traditional, 2, fake(false, 2, 0, 5.0, 0.0, 0, Outcome::collision)});
  eps.push_back({0, 0, Preset::traditional, 3, fake(false, 1, 1, 60.0, 0.0, 0, Outcome::timeout)});
  // ideal, improved: all 3.
  for (std::uint64_t s = 1; s <= 3; ++s)
    eps.push_back({0, 0, Preset::improved, s, fake(true, 0, 0, 10.0 + static_cast<double>(s), 0.0, 0)});
  // lidar, improved: 2 of 3, tracks with 10 and 30 samples; one stuck.
  eps.push_back({0, 1, Preset::improved, 1, fake(true, 0, 0, 12.0, 0.3, 10)});
  eps.push_back({0, 1, Preset::improved, 2, fake(true, 1, 0, 14.0, 0.1, 30)});
  eps.push_back({0, 1, Preset::improved, 3, fake(false, 0, 0, 40.0, 0.0, 0, Outcome::stuck)});
  const std::vector<RobustnessCell> cells = summarize_robustness({"room"}, cs, eps);
  ASSERT_EQ(cells.size(), 3u);  // lidar x traditional has no episode: no cell

  const RobustnessCell& t = cells[0];
  EXPECT_EQ(t.condition, "ideal");
  EXPECT_EQ(t.preset, Preset::traditional);
  EXPECT_EQ(t.n, 3u);
  const ProportionCi w = wilson_ci(1, 3);
  EXPECT_EQ(t.success.successes, 1u);
  EXPECT_EQ(t.success.lo, w.lo);
  EXPECT_EQ(t.success.hi, w.hi);
  EXPECT_EQ(t.collisions_active, 3);
  EXPECT_EQ(t.collisions_passive, 1);
  EXPECT_DOUBLE_EQ(t.active_per_episode.mean, 1.0);
  EXPECT_EQ(t.travel_time_s.n, 1u);  // the successful run only
  EXPECT_DOUBLE_EQ(t.travel_time_s.mean, 20.0);
  EXPECT_EQ(t.collision_stops, 1);
  EXPECT_EQ(t.timeouts, 1);
  EXPECT_EQ(t.stuck, 0);
  EXPECT_TRUE(std::isnan(t.track_velocity_rmse_mps));
  EXPECT_EQ(t.track_velocity_samples, 0);

  const RobustnessCell& i = cells[1];
  EXPECT_EQ(i.success.successes, 3u);
  EXPECT_EQ(i.success.lo, wilson_ci(3, 3).lo);
  EXPECT_DOUBLE_EQ(i.travel_time_s.mean, 12.0);
  EXPECT_TRUE(rate_above(i.success, ProportionCi{}) == false);  // an empty interval is never below

  const RobustnessCell& l = cells[2];
  EXPECT_EQ(l.condition, "lidar");
  EXPECT_EQ(l.success.successes, 2u);
  EXPECT_EQ(l.stuck, 1);
  EXPECT_EQ(l.track_velocity_samples, 40);
  EXPECT_NEAR(l.track_velocity_rmse_mps, std::sqrt((0.09 * 10 + 0.01 * 30) / 40.0), 1e-15);  // pooled, not averaged

  EXPECT_TRUE(rate_above(wilson_ci(50, 50), wilson_ci(10, 50)));
  EXPECT_FALSE(rate_above(wilson_ci(3, 3), wilson_ci(1, 3)));  // they overlap at n = 3
}

// A real (tiny) study: the cells agree with its episodes and its batch rows, the lidar
// condition has track samples, and the results do not depend on the thread count.
TEST(Robustness, StudyOnASmallRoomIsDeterministicAcrossThreads) {
  const std::vector<RobustnessScenario> scen = {{"room", room_with_walker()}};
  const std::vector<RobustnessCondition> cs = subset({"ideal", "lidar"});
  RobustnessOptions opt;
  opt.seeds = 2;
  opt.threads = 1;
  const RobustnessResult one = run_robustness_study(scen, cs, opt);
  ASSERT_EQ(one.episodes.size(), 2u * 2u * 2u);
  ASSERT_EQ(one.cells.size(), 4u);
  // Ordered by scenario, condition, preset, seed.
  for (std::size_t k = 0; k < one.episodes.size(); ++k) {
    EXPECT_EQ(one.episodes[k].condition, k / 4);
    EXPECT_EQ(one.episodes[k].preset, (k / 2) % 2 == 0 ? Preset::traditional : Preset::improved);
    EXPECT_EQ(one.episodes[k].seed, 1 + k % 2);
  }
  for (const RobustnessCell& c : one.cells) {
    SCOPED_TRACE(c.condition + " " + std::string(to_string(c.preset)));
    std::size_t ok = 0;
    int active = 0;
    for (std::uint64_t s = 1; s <= 2; ++s) {
      const EpisodeResult* e = one.episode("room", c.condition, c.preset, s);
      ASSERT_NE(e, nullptr);
      ok += e->success ? 1 : 0;
      active += e->collisions_active;
    }
    EXPECT_EQ(c.n, 2u);
    EXPECT_EQ(c.success.successes, ok);
    EXPECT_EQ(c.success.lo, wilson_ci(ok, 2).lo);
    EXPECT_EQ(c.collisions_active, active);
    EXPECT_EQ(c.track_velocity_samples > 0, c.condition == "lidar") << "tracks only with the lidar";
  }
  EXPECT_EQ(one.episode("room", "ideal", Preset::improved, 3), nullptr);
  // The batch rows feed summarize_batch() (the claims' input) with the same counts.
  const std::vector<BatchSummary> b = summarize_batch(one.batch_rows("room", "lidar"));
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].variant, "traditional");
  EXPECT_EQ(b[1].success.successes, one.find("room", "lidar", Preset::improved)->success.successes);

  for (int threads : {3}) {
    SCOPED_TRACE(threads);
    opt.threads = threads;
    const RobustnessResult many = run_robustness_study(scen, cs, opt);
    ASSERT_EQ(many.episodes.size(), one.episodes.size());
    for (std::size_t k = 0; k < one.episodes.size(); ++k) {
      const EpisodeResult& a = one.episodes[k].result;
      const EpisodeResult& z = many.episodes[k].result;
      EXPECT_EQ(a.outcome, z.outcome) << k;
      EXPECT_EQ(a.travel_time_s, z.travel_time_s) << k;
      EXPECT_EQ(a.travel_length_m, z.travel_length_m) << k;
      EXPECT_EQ(a.collisions_active, z.collisions_active) << k;
      EXPECT_EQ(a.collisions_passive, z.collisions_passive) << k;
      EXPECT_EQ(a.track_velocity_rmse_mps, z.track_velocity_rmse_mps) << k;
      EXPECT_EQ(a.track_velocity_samples, z.track_velocity_samples) << k;
    }
    for (std::size_t k = 0; k < one.cells.size(); ++k) {
      EXPECT_EQ(one.cells[k].success.successes, many.cells[k].success.successes);
      EXPECT_EQ(one.cells[k].travel_time_s.mean, many.cells[k].travel_time_s.mean);
    }
  }

  // The figure: success and active contacts per noise level (ideal only here), per preset.
  const Chart chart = robustness_chart(one, {"room"});
  ASSERT_EQ(chart.panels.size(), 2u);
  ASSERT_EQ(chart.panels[0].series.size(), 2u);
  EXPECT_EQ(chart.panels[0].series[1].x, std::vector<double>{0.0});
  EXPECT_EQ(chart.panels[0].series[1].y[0], one.find("room", "ideal", Preset::improved)->success.p);
  EXPECT_THROW(robustness_chart(one, {"garage"}), InvalidInput);
}

TEST(Robustness, RejectsInvalidStudies) {
  const std::vector<RobustnessScenario> scen = {{"room", room_with_walker()}};
  RobustnessOptions opt;
  opt.seeds = 0;
  EXPECT_THROW(run_robustness_study(scen, subset({"ideal"}), opt), InvalidInput);
  opt.seeds = 1;
  EXPECT_THROW(run_robustness_study({}, subset({"ideal"}), opt), InvalidInput);
  EXPECT_THROW(run_robustness_study(scen, {}, opt), InvalidInput);
  EXPECT_THROW(run_robustness_study(scen, subset({"ideal", "ideal"}), opt), InvalidInput);
  EXPECT_THROW(run_robustness_study({{"a", room_with_walker()}, {"a", room_with_walker()}}, subset({"ideal"}), opt), InvalidInput);
}

// The batches' worker pool: every index once, on any number of threads; the first
// error is rethrown.
TEST(Robustness, ParallelForIndexRunsEveryIndexOnce) {
  for (int threads : {0, 1, 4}) {
    std::vector<std::atomic<int>> hits(57);
    parallel_for_index(hits.size(), threads, [&](std::size_t i) { ++hits[i]; });
    for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  }
  EXPECT_THROW(parallel_for_index(10, 2, [](std::size_t i) {
                 if (i == 3) throw InvalidInput("three");
               }),
               InvalidInput);
  EXPECT_THROW(parallel_for_index(1, -1, [](std::size_t) {}), InvalidInput);
}
