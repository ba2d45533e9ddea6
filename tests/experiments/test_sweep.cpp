// Tests of the sweep (include/chargenav/experiments/sweep.hpp, sweep_report.hpp).
//
// Cross-checks rather than pins: every map row is re-derived independently from
// its documented seed; the aggregated rows are recomputed from the per-map rows;
// results are compared between 1 and 3 threads field by field; CSV files are
// parsed back.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/sweep.hpp"
#include "chargenav/experiments/sweep_report.hpp"
#include "chargenav/grid/random_map.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;

SweepConfig tiny_config() {
  SweepConfig c;
  c.sizes = {10, 16};
  c.densities = {0.1, 0.3};
  c.maps_per_cell = 3;
  c.seed = 42;
  c.threads = 1;
  return c;
}

/// A sweep of the tiny config, computed once for the tests that only read it.
const SweepResult& tiny_result() {
  static const SweepResult r = run_sweep(tiny_config());
  return r;
}

/// RFC 4180 line splitting (quoted fields may hold commas; no embedded newlines here).
std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cur += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) rows.push_back(split_csv_line(line));
  return rows;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("chargenav_sweep_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST(Sweep, ValidationRejectsBadInput) {
  auto expect_bad = [](SweepConfig c, const std::string& needle) {
    try {
      c.validate();
      ADD_FAILURE() << "expected InvalidInput mentioning '" << needle << "'";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  SweepConfig c = tiny_config();
  c.validate();
  { auto d = c; d.sizes.clear(); expect_bad(d, "sizes is empty"); }
  { auto d = c; d.densities = {0.95}; expect_bad(d, "sweep.densities: expected obstacle shares in [0, 0.9)"); }
  { auto d = c; d.densities = {-0.1}; expect_bad(d, "sweep.densities: expected obstacle shares in [0, 0.9)"); }
  { auto d = c; d.densities = {0.2, 0.2}; expect_bad(d, "listed twice"); }
  { auto d = c; d.sizes = {3}; expect_bad(d, "sweep.sizes: expected an integer in 4..4096, got 3"); }
  { auto d = c; d.maps_per_cell = -1; expect_bad(d, "maps_per_cell"); }
  { auto d = c; d.maps_per_cell = 0; expect_bad(d, "nothing to run"); }
  { auto d = c; d.threads = -2; expect_bad(d, "threads"); }
  { auto d = c; d.confidence = 1.0; expect_bad(d, "confidence"); }
  { auto d = c; d.planners.push_back(sweep_planner("improved")); expect_bad(d, "listed twice"); }
  { auto d = c; d.planners.clear(); expect_bad(d, "planners is empty"); }
  { auto d = c; d.planners[0].search.heuristic_weight = -1.0; expect_bad(d, "planner 'traditional'"); }
  { auto d = c; d.min_pair_share = 1.5; expect_bad(d, "min_pair_share"); }
  EXPECT_THROW(sweep_planner("astar"), InvalidInput);
  EXPECT_THROW(run_sweep([] { auto d = tiny_config(); d.sizes.clear(); return d; }()), InvalidInput);
}

TEST(Sweep, SeedsAreDocumentedFunctionsOfTheirArguments) {
  std::set<std::uint64_t> seen;
  for (int size : {10, 20})
    for (double d : {0.1, 0.2})
      for (int i = 0; i < 5; ++i)
        for (int a = 0; a < 3; ++a) seen.insert(sweep_map_seed(7, size, d, i, a));
  EXPECT_EQ(seen.size(), 2u * 2u * 5u * 3u);  // all distinct
  EXPECT_EQ(sweep_map_seed(7, 20, 0.2, 3, 0), sweep_map_seed(7, 20, 0.2, 3, 0));
  EXPECT_NE(sweep_map_seed(7, 20, 0.2, 3, 0), sweep_map_seed(8, 20, 0.2, 3, 0));
  EXPECT_NE(sweep_episode_seed(1, "a", 0), sweep_episode_seed(1, "b", 0));
  EXPECT_NE(sweep_episode_seed(1, "a", 0), sweep_episode_seed(1, "a", 1));
}

TEST(Sweep, RowsAreOrderedAndComplete) {
  const SweepResult& r = tiny_result();
  const SweepConfig c = tiny_config();
  const std::size_t P = c.planners.size();
  ASSERT_EQ(r.maps.size(), c.sizes.size() * c.densities.size() * c.maps_per_cell * P);
  std::size_t k = 0;
  for (int size : c.sizes)
    for (double d : c.densities)
      for (int i = 0; i < c.maps_per_cell; ++i)
        for (const auto& p : c.planners) {
          const SweepMapRow& m = r.maps[k++];
          EXPECT_EQ(m.size, size);
          EXPECT_EQ(m.density, d);
          EXPECT_EQ(m.map_index, i);
          EXPECT_EQ(m.planner, p.name);
        }
  EXPECT_EQ(r.summary.size(), c.sizes.size() * c.densities.size() * P);
  EXPECT_TRUE(r.episodes.empty());
}

TEST(Sweep, EveryMapRowIsReproducibleFromItsSeed) {
  const SweepResult& r = tiny_result();
  const SweepConfig c = tiny_config();
  for (const SweepMapRow& m : r.maps) {
    // 1. The map and the pair obey the documented rules.
    RandomMapOptions mo;
    mo.width = mo.height = m.size;
    mo.obstacle_ratio = m.density;
    mo.seed = m.map_seed;
    EXPECT_EQ(m.map_seed, sweep_map_seed(c.seed, m.size, m.density, m.map_index, m.attempts - 1));
    const GridMap map = make_random_map(mo);
    EXPECT_DOUBLE_EQ(map.obstacle_ratio(), m.obstacle_ratio);
    EXPECT_FALSE(map.blocked(m.start));
    EXPECT_FALSE(map.blocked(m.goal));
    const int manhattan = std::abs(m.start.x - m.goal.x) + std::abs(m.start.y - m.goal.y);
    EXPECT_GE(manhattan, static_cast<int>(std::ceil(0.5 * (2 * m.size - 2))));
    Rng rng(splitmix64(m.map_seed ^ 0x9e3779b97f4a7c15ULL));
    const auto pair = pick_connected_pair(map, rng, static_cast<int>(std::ceil(0.5 * (2 * m.size - 2))));
    ASSERT_TRUE(pair);
    EXPECT_EQ(pair->first, m.start);
    EXPECT_EQ(pair->second, m.goal);
    // 2. Every planner finds a path (the pair is 4-connected) and the figures are
    // those of an independent one-shot plan.
    ASSERT_TRUE(m.found) << m.planner << ": " << m.message;
    const PlanResult ref = plan_path(map, m.start, m.goal, default_options(PlannerKind::dijkstra));
    EXPECT_DOUBLE_EQ(m.optimal_length_m, ref.length_m);
    if (!m.smoothed) {
      const PlanResult p = plan_path(map, m.start, m.goal, sweep_planner(m.planner).search);
      EXPECT_DOUBLE_EQ(m.length_m, p.length_m) << m.planner;
      EXPECT_EQ(m.expanded, p.stats.expanded) << m.planner;
      EXPECT_GE(m.length_ratio, 1.0 - 1e-12) << m.planner;  // nothing beats the permissive optimum
      const DistanceField f = DistanceField::compute(map);
      EXPECT_DOUBLE_EQ(m.min_clearance_m, min_clearance(map, f, p.path));
    } else {
      EXPECT_EQ(m.planner, "bezier");
      EXPECT_FALSE(m.smooth_status.empty());
    }
    if (m.planner == "dijkstra") EXPECT_DOUBLE_EQ(m.length_ratio, 1.0);
  }
}

/// Everything but the wall-clock fields.
void expect_same_rows(const SweepResult& a, const SweepResult& b) {
  ASSERT_EQ(a.maps.size(), b.maps.size());
  for (std::size_t i = 0; i < a.maps.size(); ++i) {
    const SweepMapRow& x = a.maps[i];
    const SweepMapRow& y = b.maps[i];
    EXPECT_EQ(x.size, y.size);
    EXPECT_EQ(x.density, y.density);
    EXPECT_EQ(x.map_index, y.map_index);
    EXPECT_EQ(x.map_seed, y.map_seed);
    EXPECT_EQ(x.attempts, y.attempts);
    EXPECT_EQ(x.start, y.start);
    EXPECT_EQ(x.goal, y.goal);
    EXPECT_EQ(x.planner, y.planner);
    EXPECT_EQ(x.found, y.found);
    EXPECT_EQ(x.length_m, y.length_m);
    EXPECT_EQ(x.optimal_length_m, y.optimal_length_m);
    EXPECT_EQ(x.expanded, y.expanded);
    EXPECT_EQ(x.min_clearance_m, y.min_clearance_m);
    EXPECT_EQ(x.collision_rate, y.collision_rate);
    EXPECT_EQ(x.turning_points, y.turning_points);
    EXPECT_EQ(x.max_curvature, y.max_curvature);
    EXPECT_EQ(x.smooth_status, y.smooth_status);
    EXPECT_EQ(x.message, y.message);
  }
  ASSERT_EQ(a.summary.size(), b.summary.size());
  for (std::size_t i = 0; i < a.summary.size(); ++i) {
    EXPECT_EQ(a.summary[i].length_ratio.mean, b.summary[i].length_ratio.mean);
    EXPECT_EQ(a.summary[i].min_clearance_m.hi, b.summary[i].min_clearance_m.hi);
    EXPECT_EQ(a.summary[i].collision_rate.lo, b.summary[i].collision_rate.lo);
  }
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (std::size_t i = 0; i < a.episodes.size(); ++i) {
    EXPECT_EQ(a.episodes[i].seed, b.episodes[i].seed);
    EXPECT_EQ(a.episodes[i].outcome, b.episodes[i].outcome);
    EXPECT_EQ(a.episodes[i].travel_length_m, b.episodes[i].travel_length_m);
    EXPECT_EQ(a.episodes[i].collisions, b.episodes[i].collisions);
  }
}

TEST(Sweep, ResultsDoNotDependOnTheThreadCount) {
  SweepConfig c = tiny_config();
  c.threads = 3;
  std::size_t calls = 0;
  std::size_t last_total = 0;
  c.progress = [&](const SweepProgress& p) {
    ++calls;  // NB: serialised by run_sweep
    last_total = p.total;
    EXPECT_LE(p.done, p.total);
  };
  const SweepResult many = run_sweep(c);
  EXPECT_EQ(many.threads_used, 3);
  EXPECT_EQ(calls, c.sizes.size() * c.densities.size() * c.maps_per_cell);
  EXPECT_EQ(last_total, calls);
  expect_same_rows(tiny_result(), many);
}

TEST(Sweep, SummaryAndPairsAreRecomputedFromTheRows) {
  const SweepResult& r = tiny_result();
  for (const SweepSummaryRow& s : r.summary) {
    std::vector<double> ratio, clear;
    std::size_t found = 0, n = 0;
    for (const auto& m : r.maps) {
      if (m.size != s.size || m.density != s.density || m.planner != s.planner) continue;
      ++n;
      if (!m.found) continue;
      ++found;
      ratio.push_back(m.length_ratio);
      if (std::isfinite(m.min_clearance_m)) clear.push_back(m.min_clearance_m);
    }
    EXPECT_EQ(s.maps, n);
    EXPECT_EQ(s.found.successes, found);
    const MeanCi a = mean_ci(ratio);
    EXPECT_DOUBLE_EQ(s.length_ratio.mean, a.mean);
    EXPECT_DOUBLE_EQ(s.length_ratio.half_width, a.half_width);
    EXPECT_DOUBLE_EQ(s.min_clearance_m.mean, mean_ci(clear).mean);
  }
  // Pairs: improved vs traditional, recomputed by hand per cell and pooled.
  std::size_t pooled_n = 0, pooled_ge = 0;
  for (const SweepPairedRow& p : r.paired) {
    if (p.size == 0) continue;
    std::size_t n = 0, ge = 0;
    for (const auto& a : r.maps) {
      if (a.size != p.size || a.density != p.density || a.planner != p.a || !a.found) continue;
      for (const auto& b : r.maps) {
        if (b.size == a.size && b.density == a.density && b.map_index == a.map_index && b.planner == p.b && b.found) {
          ++n;
          ge += a.min_clearance_m >= b.min_clearance_m - 1e-9 ? 1 : 0;
        }
      }
    }
    EXPECT_EQ(p.n, n);
    EXPECT_EQ(p.clearance_ge.successes, ge);
    if (p.a == "improved") {
      pooled_n += n;
      pooled_ge += ge;
    }
  }
  const auto pooled = std::find_if(r.paired.begin(), r.paired.end(),
                                   [](const SweepPairedRow& p) { return p.size == 0 && p.a == "improved"; });
  ASSERT_NE(pooled, r.paired.end());
  EXPECT_EQ(pooled->n, pooled_n);
  EXPECT_EQ(pooled->clearance_ge.successes, pooled_ge);
}

TEST(Sweep, CsvFilesAreWellFormed) {
  const SweepResult& r = tiny_result();
  const auto maps = parse_csv(sweep_maps_csv(r));
  ASSERT_EQ(maps.size(), 1 + r.maps.size());  // header + maps x planners
  EXPECT_EQ(maps[0][0], "size");
  EXPECT_EQ(maps[0][11], "planner");
  for (const auto& row : maps) EXPECT_EQ(row.size(), maps[0].size());
  for (std::size_t i = 1; i < maps.size(); ++i) {
    EXPECT_EQ(maps[i][11], r.maps[i - 1].planner);
    EXPECT_DOUBLE_EQ(std::stod(maps[i][13]), r.maps[i - 1].length_m);
  }
  const auto summary = parse_csv(sweep_summary_csv(r));
  ASSERT_EQ(summary.size(), 1 + r.summary.size());
  for (const auto& row : summary) EXPECT_EQ(row.size(), summary[0].size());
  const auto paired = parse_csv(sweep_paired_csv(r));
  ASSERT_EQ(paired.size(), 1 + r.paired.size());
  for (const auto& row : paired) EXPECT_EQ(row.size(), paired[0].size());
  const auto episodes = parse_csv(sweep_episodes_csv(r));
  ASSERT_EQ(episodes.size(), 1u);  // header only
  // Quoting: a planner name with a comma and a quote survives the round trip.
  SweepResult q = r;
  q.maps.resize(1);
  q.maps[0].message = "a, \"b\"";
  const auto qr = parse_csv(sweep_maps_csv(q));
  ASSERT_EQ(qr.size(), 2u);
  EXPECT_EQ(qr[1].back(), "a, \"b\"");
  EXPECT_EQ(qr[1].size(), qr[0].size());
}

TEST(Sweep, WritesEveryOutputAtomically) {
  const SweepResult& r = tiny_result();
  const fs::path dir = fresh_dir("out");
  SweepOutputOptions opt;
  opt.charts = {SweepMetric::length_ratio, SweepMetric::min_clearance};
  const auto files = write_sweep_outputs(r, (dir / "sub").string(), opt);
  for (const char* name : {"sweep_maps.csv", "sweep_summary.csv", "sweep_paired.csv", "sweep_episodes.csv",
                           "sweep_episode_summary.csv", "sweep_summary.md", "sweep_length_ratio_vs_density.png",
                           "sweep_length_ratio_vs_density.svg", "sweep_min_clearance_vs_density.png"}) {
    EXPECT_TRUE(fs::exists(dir / "sub" / name)) << name;
  }
  EXPECT_EQ(files.size(), 6u + 4u);
  for (const auto& e : fs::directory_iterator(dir / "sub")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();  // no temporary left
  }
  std::ifstream png(dir / "sub" / "sweep_length_ratio_vs_density.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::ifstream md(dir / "sub" / "sweep_summary.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("improved vs traditional"), std::string::npos);
  EXPECT_NE(ss.str().find("## 16 x 16 maps"), std::string::npos);
  // A target that cannot be a directory: ParseError, nothing half-written.
  const fs::path file = dir / "plain_file";
  std::ofstream(file) << "x";
  EXPECT_THROW(write_sweep_outputs(r, file.string(), opt), ParseError);
  fs::remove_all(dir);
}

TEST(Sweep, ChartsHaveOnePanelPerSizeAndOneSeriesPerPlanner) {
  const SweepResult& r = tiny_result();
  const Chart all = sweep_metric_chart(r, SweepMetric::collision_rate);
  ASSERT_EQ(all.panels.size(), 2u);
  ASSERT_EQ(all.panels[0].series.size(), r.config.planners.size());
  const auto& se = all.panels[1].series[1];  // 16x16, improved
  EXPECT_EQ(se.label, "improved");
  EXPECT_EQ(se.color, colors::purple);
  ASSERT_EQ(se.x.size(), 2u);
  EXPECT_DOUBLE_EQ(se.x[1], 30.0);
  const auto row = std::find_if(r.summary.begin(), r.summary.end(), [](const SweepSummaryRow& s) {
    return s.size == 16 && s.density == 0.3 && s.planner == "improved";
  });
  ASSERT_NE(row, r.summary.end());
  EXPECT_DOUBLE_EQ(se.y[1], 100.0 * row->collision_rate.mean);
  const Chart one = sweep_metric_chart(r, SweepMetric::found_rate, 10);
  EXPECT_EQ(one.panels.size(), 1u);
  EXPECT_THROW(sweep_metric_chart(r, SweepMetric::length, 12), InvalidInput);
  EXPECT_EQ(parse_sweep_metric("search_time"), SweepMetric::search_time);
  EXPECT_THROW(parse_sweep_metric("speed"), InvalidInput);
}

TEST(Sweep, SkipsMapsWithoutAFarConnectedPairAndSaysSo) {
  SweepConfig c;
  c.sizes = {8};
  c.densities = {0.6};
  c.maps_per_cell = 6;
  c.max_map_attempts = 2;
  c.planners = {sweep_planner("traditional"), sweep_planner("improved")};
  c.threads = 1;
  const SweepResult r = run_sweep(c);
  ASSERT_EQ(r.summary.size(), 2u);
  // Brute force: a map is skipped exactly when none of its draws has a pair.
  std::size_t skipped = 0;
  for (int i = 0; i < c.maps_per_cell; ++i) {
    bool any = false;
    for (int a = 0; a < c.max_map_attempts && !any; ++a) {
      RandomMapOptions mo;
      mo.width = mo.height = 8;
      mo.obstacle_ratio = 0.6;
      mo.seed = sweep_map_seed(c.seed, 8, 0.6, i, a);
      const GridMap map = make_random_map(mo);
      Rng rng(splitmix64(mo.seed ^ 0x9e3779b97f4a7c15ULL));
      any = pick_connected_pair(map, rng, 7).has_value();
    }
    skipped += any ? 0 : 1;
  }
  EXPECT_GT(skipped, 0u) << "the seeded case must exercise skipping";
  EXPECT_LT(skipped, 6u) << "the seeded case must also run some maps";
  EXPECT_EQ(r.summary[0].maps_skipped, skipped);
  EXPECT_EQ(r.summary[0].maps + r.summary[0].maps_skipped, 6u);
  EXPECT_EQ(r.maps.size(), 2u * r.summary[0].maps);
  const bool warned = std::any_of(r.warnings.begin(), r.warnings.end(),
                                  [](const std::string& w) { return w.find("were skipped") != std::string::npos; });
  EXPECT_EQ(warned, skipped > 0);
  // The (bezier vs traditional) comparison has no bezier row: skipped with a warning.
  EXPECT_TRUE(std::any_of(r.warnings.begin(), r.warnings.end(),
                          [](const std::string& w) { return w.find("bezier vs traditional") != std::string::npos; }));
}

TEST(Sweep, FusedPresetEpisodesArePairedSeededAndThreadIndependent) {
  const std::string path = std::string(CHARGENAV_SOURCE_DIR) + "/data/scenarios/paper_moving.yaml";
  ASSERT_TRUE(fs::exists(path)) << "missing scenario file " << path;
  SweepConfig c;
  c.maps_per_cell = 0;  // episodes only
  c.scenarios = {load_scenario(path)};
  c.scenarios[0].episode.time_limit_s = 60.0;  // bound the test's run time
  c.episodes_per_scenario = 2;
  c.threads = 1;
  const SweepResult one = run_sweep(c);
  ASSERT_EQ(one.episodes.size(), 4u);  // 2 seeds x 2 presets, ordered by episode then preset
  EXPECT_TRUE(one.maps.empty());
  for (std::size_t k = 0; k < 4; ++k) {
    const SweepEpisodeRow& e = one.episodes[k];
    EXPECT_EQ(e.scenario, "paper_moving");
    EXPECT_EQ(e.episode, static_cast<int>(k / 2));
    EXPECT_EQ(e.preset, k % 2 == 0 ? Preset::traditional : Preset::improved);
    EXPECT_EQ(e.seed, sweep_episode_seed(c.seed, "paper_moving", e.episode));  // both presets: one seed
    EXPECT_EQ(e.success, e.outcome == Outcome::goal);
  }
  // Cross-check one row against a direct run_episode() call.
  const EpisodeResult direct =
      run_episode(c.scenarios[0], c.scenarios[0].options(Preset::improved), one.episodes[1].seed);
  EXPECT_EQ(direct.outcome, one.episodes[1].outcome);
  EXPECT_EQ(direct.travel_length_m, one.episodes[1].travel_length_m);
  // Summaries recomputed from the rows.
  ASSERT_EQ(one.episode_summary.size(), 2u);
  for (const auto& s : one.episode_summary) {
    std::size_t ok = 0;
    for (const auto& e : one.episodes) ok += (e.preset == s.preset && e.success) ? 1 : 0;
    EXPECT_EQ(s.n, 2u);
    EXPECT_EQ(s.success.successes, ok);
    EXPECT_EQ(s.travel_length_m.n, ok);
  }
  c.threads = 2;
  expect_same_rows(one, run_sweep(c));
  const auto csv = parse_csv(sweep_episodes_csv(one));
  ASSERT_EQ(csv.size(), 5u);
  for (const auto& row : csv) EXPECT_EQ(row.size(), csv[0].size());
}

}  // namespace
}  // namespace chargenav
