/// The sweep (include/chargenav/experiments/sweep.hpp; docs/sweep.md).
#include "chargenav/experiments/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/random_map.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/search/workspace.hpp"
#include "sweep_internal.hpp"

namespace chargenav {

namespace detail {

std::string sweep_num(double v) { return fmt_g(v); }  // the one number formatter: core/format.hpp

std::string sweep_density_text(double d) { return fmt(d, 2); }

std::uint64_t fnv1a(std::string_view s, std::uint64_t h) noexcept {
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  return h;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The key that decides whether two planners can share one MapFields: what
/// MapFields::compute_for_search() derives from the options (query.cpp's check_fields).
struct FieldsKey {
  double density_radius_m = 0.0;
  double truncation_radius_m = 0.0;
  FieldMethod method = FieldMethod::automatic;
  ObScaling scaling = ObScaling::per_cell;
  bool outside_is_obstacle = false;
  double ob_scale = 1.0;
  bool operator==(const FieldsKey&) const = default;
};
FieldsKey fields_key(const SearchOptions& o) {
  return {o.improved.density_radius_m, o.improved.ob.truncation_radius_m, o.improved.ob.method,
          o.improved.ob.scaling,       o.improved.ob.outside_is_obstacle,  o.improved.ob_scale};
}

/// Everything per map a task computes, built once per task.
struct PreparedMap {
  GridMap map;
  std::uint64_t seed = 0;
  int attempts = 0;
  Cell start{}, goal{};
  MapFields base;                      ///< clearance (+ the obstacle fields of keys[0] if any)
  std::vector<FieldsKey> keys;         ///< obstacle-field keys, keys[k] <-> extra[k - 1] (k >= 1)
  std::vector<MapFields> extra;
};

std::optional<PreparedMap> prepare_map(const SweepConfig& cfg, int size, double density, int index) {
  PreparedMap pm;
  const int min_manhattan =
      static_cast<int>(std::ceil(cfg.min_pair_share * static_cast<double>(2 * size - 2) - 1e-9));
  bool ok = false;
  // 1. Draw maps until one has a far-apart connected start/goal pair.
  for (int attempt = 0; attempt < cfg.max_map_attempts && !ok; ++attempt) {
    RandomMapOptions mo;
    mo.width = size;
    mo.height = size;
    mo.obstacle_ratio = density;
    mo.seed = sweep_map_seed(cfg.seed, size, density, index, attempt);
    mo.resolution = cfg.resolution_m;
    GridMap map = make_random_map(mo);
    Rng rng(splitmix64(mo.seed ^ 0x9e3779b97f4a7c15ULL));
    const auto pair = pick_connected_pair(map, rng, min_manhattan);
    if (pair) {
      pm.map = std::move(map);
      pm.seed = mo.seed;
      pm.attempts = attempt + 1;
      pm.start = pair->first;
      pm.goal = pair->second;
      ok = true;
    }
  }
  if (!ok) return std::nullopt;
  // 2. The fields, once per map and per distinct obstacle-field key.
  std::vector<const SearchOptions*> all;
  all.push_back(&cfg.reference);
  for (const auto& p : cfg.planners) all.push_back(&p.search);
  const SearchOptions* first_obstacle = nullptr;
  for (const SearchOptions* o : all) {
    if (!needs_obstacle_fields(*o)) continue;
    const FieldsKey k = fields_key(*o);
    if (std::find(pm.keys.begin(), pm.keys.end(), k) != pm.keys.end()) continue;
    pm.keys.push_back(k);
    if (first_obstacle == nullptr) {
      first_obstacle = o;
    } else {
      pm.extra.push_back(MapFields::compute_for_search(pm.map, *o));
    }
  }
  pm.base = MapFields::compute(pm.map, first_obstacle != nullptr ? *first_obstacle : cfg.reference);
  return pm;
}

/// Runs every planner on one map: the rows of one map task.
std::vector<SweepMapRow> run_map(const SweepConfig& cfg, const PreparedMap& pm, int size, double density,
                                 int index, SearchWorkspace& ws) {
  std::vector<SweepMapRow> rows;
  rows.reserve(cfg.planners.size());
  const DistanceField& field = pm.base.clearance;
  MetricOptions copt = cfg.metrics;
  copt.robot_radius_m = cfg.collision_radius_m >= 0.0 ? cfg.collision_radius_m : 0.25 * pm.map.resolution();

  // The plan -> smooth -> measure pipeline on this map, with its fields and the thread's workspace.
  PlanPipeline pipeline(&ws);
  pipeline.bind(pm.map, field);
  pipeline.share_fields(pm.base);
  for (const MapFields& f : pm.extra) pipeline.share_fields(f);
  const auto search = [&](const SearchOptions& o) {
    PipelineResult r;
    pipeline.search(pm.start, pm.goal, o, r.plan);
    if (r.plan.status == PlanStatus::endpoint_rejected) throw InvalidInput(r.plan.message);
    return r;
  };
  // 1. The reference optimum.
  const PipelineResult ref = search(cfg.reference);
  const double optimum = ref.plan.found ? ref.plan.length_m : kNaN;

  // 2. Every planner, measured on the same map, pair and fields.
  for (const SweepPlanner& p : cfg.planners) {
    SweepMapRow row;
    row.size = size;
    row.density = density;
    row.map_index = index;
    row.map_seed = pm.seed;
    row.attempts = pm.attempts;
    row.obstacle_ratio = pm.map.obstacle_ratio();
    row.start = pm.start;
    row.goal = pm.goal;
    row.optimal_length_m = optimum;
    row.planner = p.name;
    row.smoothed = p.smooth;
    PipelineResult res = search(p.search);
    const PlanResult& r = res.plan;
    row.found = r.found;
    row.search_time_s = r.stats.search_time_s;
    if (cfg.timing_repetitions > 1) {
      // NB: the median of the repetitions (the first run included); results are identical.
      std::vector<double> t{r.stats.search_time_s};
      for (int k = 1; k < cfg.timing_repetitions; ++k)
        t.push_back(search(p.search).plan.stats.search_time_s);
      row.search_time_s = summarize_times(t).median_s;
    }
    row.expanded = r.stats.expanded;
    if (!r.found) {
      row.message = r.message;
      rows.push_back(std::move(row));
      continue;
    }
    MetricOptions mopt = cfg.metrics;
    if (p.smooth) mopt.turn_threshold_rad = std::max(mopt.turn_threshold_rad, cfg.smoothed_turn_threshold_rad);
    PipelineSteps steps;
    if (p.smooth) steps.smooth = cfg.smooth;
    steps.measure = MeasureStep{mopt, copt};
    pipeline.complete(res, steps);
    if (res.smoothing) {
      const SmoothResult& sm = *res.smoothing;
      row.smooth_status = std::string(to_string(sm.status));
      row.smooth_time_s = sm.time_s;
      if (sm.status != SmoothStatus::ok && sm.status != SmoothStatus::trivial) row.message = sm.message;
    }
    const PathMetrics& m = *res.metrics;
    const CollisionStats& c = m.collisions;
    row.length_m = m.length_m;
    row.length_ratio = optimum > 0.0 ? m.length_m / optimum : kNaN;
    row.min_clearance_m = m.min_clearance_m;
    row.collision_rate = c.collision_rate;
    row.collision_free = c.colliding_samples == 0 && c.colliding_segments == 0;
    row.turning_points = m.turning_points;
    row.max_curvature = m.max_curvature;
    rows.push_back(std::move(row));
  }
  return rows;
}

/// Finite values of `get(row)` over the rows `use` selects.
template <class Rows, class Use, class Get>
std::vector<double> collect(const Rows& rows, Use use, Get get) {
  std::vector<double> v;
  for (const auto* r : rows) {
    if (!use(*r)) continue;
    const double x = get(*r);
    if (std::isfinite(x)) v.push_back(x);
  }
  return v;
}

}  // namespace

std::optional<std::vector<SweepMapRow>> run_sweep_map(const SweepConfig& cfg, int size, double density, int index,
                                                      SearchWorkspace& ws) {
  const auto pm = prepare_map(cfg, size, density, index);
  if (!pm) return std::nullopt;
  return run_map(cfg, *pm, size, density, index, ws);
}

SweepEpisodeRow run_sweep_episode(const Scenario& sc, Preset preset, int index, std::uint64_t seed) {
  const EpisodeResult e = run_episode(sc, sc.options(preset), seed);
  SweepEpisodeRow row;
  row.scenario = sc.name;
  row.preset = preset;
  row.episode = index;
  row.seed = seed;
  row.outcome = e.outcome;
  row.success = e.success;
  row.collisions = e.collisions;
  row.travel_length_m = e.travel_length_m;
  row.travel_time_s = e.travel_time_s;
  row.min_clearance_m = e.min_clearance_m;
  row.replans = e.replans;
  row.wall_time_s = e.wall_time_s;
  return row;
}

}  // namespace detail

std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t sweep_map_seed(std::uint64_t seed, int size, double density, int index, int attempt) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ static_cast<std::uint64_t>(size));
  h = splitmix64(h ^ static_cast<std::uint64_t>(std::llround(density * 1e6)));
  h = splitmix64(h ^ static_cast<std::uint64_t>(index));
  h = splitmix64(h ^ static_cast<std::uint64_t>(attempt));
  return h;
}

std::uint64_t sweep_episode_seed(std::uint64_t seed, std::string_view scenario, int index) {
  std::uint64_t h = splitmix64(seed ^ 0x6570697364650000ULL);  // "episode": a different stream than maps
  h = splitmix64(h ^ detail::fnv1a(scenario));
  h = splitmix64(h ^ static_cast<std::uint64_t>(index));
  return h;
}

SweepPlanner sweep_planner(std::string_view name) {
  SweepPlanner p;
  p.name = std::string(name);
  if (name == "bezier") {
    p.search = paper_options(PlannerKind::improved);
    p.smooth = true;
    return p;
  }
  try {
    p.search = paper_options(parse_planner_kind(name));
  } catch (const InvalidInput&) {
    throw InvalidInput("sweep planner '" + std::string(name) +
                       "': expected traditional, improved, bezier, dijkstra or reference8");
  }
  return p;
}

std::vector<SweepPlanner> default_sweep_planners() {
  std::vector<SweepPlanner> v;
  for (const char* n : {"traditional", "improved", "bezier", "dijkstra", "reference8"}) v.push_back(sweep_planner(n));
  return v;
}

SweepConfig moderate_sweep_config() {
  SweepConfig c;
  c.sizes = {20, 50, 100, 200};
  c.densities = {0.1, 0.2, 0.3, 0.4};
  c.maps_per_cell = 20;
  c.episodes_per_scenario = 10;
  return c;
}

SweepConfig quick_sweep_config() {
  SweepConfig c;
  c.sizes = {10, 20};
  c.densities = {0.1, 0.3};
  c.maps_per_cell = 3;
  c.episodes_per_scenario = 2;
  return c;
}

void SweepConfig::validate() const {
  auto bad = [](const std::string& what) { throw InvalidInput("sweep: " + what); };
  constexpr long long kMaxInt = std::numeric_limits<int>::max();
  require_count(maps_per_cell, 0, kMaxInt, "sweep.maps_per_cell");
  require_count(episodes_per_scenario, 0, kMaxInt, "sweep.episodes_per_scenario");
  require_count(timing_repetitions, 1, kMaxInt, "sweep.timing_repetitions");
  if (threads < 0) option_error("sweep.threads", "an integer >= 0 (0 = one per core)", std::to_string(threads));
  require_bounds(confidence, OptionBounds{0.0, 1.0, true, true}, "sweep.confidence");
  const bool run_maps = maps_per_cell > 0;
  const bool run_episodes = episodes_per_scenario > 0 && !scenarios.empty();
  if (!run_maps && !run_episodes) {
    bad("nothing to run: maps_per_cell is 0 and no scenario episodes are configured");
  }
  if (run_maps) {
    if (sizes.empty()) bad("sizes is empty (expected at least one map side, e.g. 20)");
    if (densities.empty()) bad("densities is empty (expected at least one obstacle share, e.g. 0.2)");
    std::set<int> seen_sizes;
    for (int s : sizes) {
      require_count(s, 4, 4096, "sweep.sizes");
      if (!seen_sizes.insert(s).second) bad("map size " + std::to_string(s) + " is listed twice");
    }
    std::set<long long> seen_d;
    for (double d : densities) {
      require_bounds(d, OptionBounds::closed_open(0.0, 0.9), "sweep.densities", "obstacle shares in [0, 0.9)");
      if (!seen_d.insert(std::llround(d * 1e6)).second) bad("obstacle density " + detail::sweep_num(d) + " is listed twice");
    }
    require_positive(resolution_m, "sweep.resolution_m");
    require_bounds(min_pair_share, OptionBounds::closed(0.0, 1.0), "sweep.min_pair_share");
    require_count(max_map_attempts, 1, kMaxInt, "sweep.max_map_attempts");
    if (planners.empty()) bad("planners is empty");
    std::set<std::string> names;
    bool any_smooth = false;
    for (const auto& p : planners) {
      if (p.name.empty()) bad("a planner has an empty name");
      if (!names.insert(p.name).second) bad("planner name '" + p.name + "' is listed twice");
      try {
        chargenav::validate(p.search);
      } catch (const InvalidInput& e) {
        bad("planner '" + p.name + "': " + e.what());
      }
      any_smooth = any_smooth || p.smooth;
    }
    try {
      chargenav::validate(reference);
    } catch (const InvalidInput& e) {
      bad(std::string("reference planner: ") + e.what());
    }
    validate_metric_options(metrics);
    require_bounds(collision_radius_m, OptionBounds::any(), "sweep.collision_radius_m",
                   "a finite number (< 0 = a quarter cell)");
    require_bounds(smoothed_turn_threshold_rad, OptionBounds::closed(0.0, std::numbers::pi),
                   "sweep.smoothed_turn_threshold_rad", "an angle in [0, pi] rad");
    if (any_smooth) validate_smooth_options(smooth);
  }
  if (run_episodes) {
    if (presets.empty()) bad("presets is empty (expected traditional and/or improved)");
    std::set<Preset> ps(presets.begin(), presets.end());
    if (ps.size() != presets.size()) bad("a preset is listed twice");
    std::set<std::string> names;
    for (const auto& sc : scenarios) {
      if (!names.insert(sc.name).second) {
        bad("scenario name '" + sc.name + "' is used twice (episode seeds derive from the name)");
      }
      try {
        sc.validate();
        for (Preset p : presets) sc.options(p).validate();
      } catch (const InvalidInput& e) {
        bad("scenario '" + sc.name + "': " + e.what());
      }
    }
  }
}

std::vector<SweepSummaryRow> summarize_sweep_maps(const std::vector<SweepMapRow>& rows,
                                                  const std::vector<int>& sizes,
                                                  const std::vector<double>& densities,
                                                  const std::vector<std::string>& planners,
                                                  const std::vector<std::size_t>& skipped, double confidence) {
  std::vector<SweepSummaryRow> out;
  for (std::size_t si = 0; si < sizes.size(); ++si) {
    for (std::size_t di = 0; di < densities.size(); ++di) {
      for (const std::string& name : planners) {
        std::vector<const SweepMapRow*> sel;
        for (const auto& r : rows) {
          if (r.size == sizes[si] && r.density == densities[di] && r.planner == name) sel.push_back(&r);
        }
        SweepSummaryRow s;
        s.size = sizes[si];
        s.density = densities[di];
        s.planner = name;
        s.maps = sel.size();
        const std::size_t cell = si * densities.size() + di;
        s.maps_skipped = cell < skipped.size() ? skipped[cell] : 0;
        std::size_t found = 0, free = 0;
        for (const auto* r : sel) {
          found += r->found ? 1 : 0;
          free += r->found && r->collision_free ? 1 : 0;
        }
        s.found = wilson_ci(found, sel.size(), confidence);
        s.collision_free = wilson_ci(free, found, confidence);
        const auto f = [](const SweepMapRow& r) { return r.found; };
        auto ci = [&](auto get) { return mean_ci(detail::collect(sel, f, get), confidence); };
        s.length_m = ci([](const SweepMapRow& r) { return r.length_m; });
        s.length_ratio = ci([](const SweepMapRow& r) { return r.length_ratio; });
        s.search_time_s = ci([](const SweepMapRow& r) { return r.search_time_s; });
        s.expanded = ci([](const SweepMapRow& r) { return static_cast<double>(r.expanded); });
        s.min_clearance_m = ci([](const SweepMapRow& r) { return r.min_clearance_m; });
        s.collision_rate = ci([](const SweepMapRow& r) { return r.collision_rate; });
        s.turning_points = ci([](const SweepMapRow& r) { return static_cast<double>(r.turning_points); });
        s.max_curvature = ci([](const SweepMapRow& r) { return r.max_curvature; });
        out.push_back(std::move(s));
      }
    }
  }
  return out;
}

namespace detail {
namespace {

SweepPairedRow pair_rows(const std::vector<std::pair<const SweepMapRow*, const SweepMapRow*>>& pairs, int size,
                         double density, const std::string& a, const std::string& b, double confidence) {
  SweepPairedRow p;
  p.size = size;
  p.density = density;
  p.a = a;
  p.b = b;
  p.n = pairs.size();
  std::size_t ge = 0, le = 0, shorter = 0;
  std::vector<double> dc, dcr, dl, dt, de;
  for (const auto& [ra, rb] : pairs) {
    ge += ra->min_clearance_m >= rb->min_clearance_m - 1e-9 ? 1 : 0;
    le += ra->collision_rate <= rb->collision_rate + 1e-12 ? 1 : 0;
    shorter += ra->length_m <= rb->length_m + 1e-9 ? 1 : 0;
    if (std::isfinite(ra->min_clearance_m) && std::isfinite(rb->min_clearance_m)) {
      dc.push_back(ra->min_clearance_m - rb->min_clearance_m);
    }
    dcr.push_back(ra->collision_rate - rb->collision_rate);
    if (std::isfinite(ra->length_ratio) && std::isfinite(rb->length_ratio)) {
      dl.push_back(ra->length_ratio - rb->length_ratio);
    }
    dt.push_back(ra->search_time_s - rb->search_time_s);
    de.push_back(static_cast<double>(ra->expanded) - static_cast<double>(rb->expanded));
  }
  p.clearance_ge = wilson_ci(ge, p.n, confidence);
  p.collision_le = wilson_ci(le, p.n, confidence);
  p.shorter_or_equal = wilson_ci(shorter, p.n, confidence);
  p.d_min_clearance_m = mean_ci(dc, confidence);
  p.d_collision_rate = mean_ci(dcr, confidence);
  p.d_length_ratio = mean_ci(dl, confidence);
  p.d_search_time_s = mean_ci(dt, confidence);
  p.d_expanded = mean_ci(de, confidence);
  return p;
}

}  // namespace
}  // namespace detail

std::vector<SweepPairedRow> pair_sweep_maps(const std::vector<SweepMapRow>& rows, const std::vector<int>& sizes,
                                            const std::vector<double>& densities,
                                            const std::vector<std::pair<std::string, std::string>>& comparisons,
                                            double confidence) {
  // (size, density key, map index, planner) -> row
  using Key = std::tuple<int, long long, int, std::string>;
  std::map<Key, const SweepMapRow*> index;
  for (const auto& r : rows) index[{r.size, std::llround(r.density * 1e6), r.map_index, r.planner}] = &r;
  std::vector<SweepPairedRow> out;
  using Pairs = std::vector<std::pair<const SweepMapRow*, const SweepMapRow*>>;
  std::vector<Pairs> pooled(comparisons.size());
  for (int size : sizes) {
    for (double d : densities) {
      for (std::size_t c = 0; c < comparisons.size(); ++c) {
        const auto& [a, b] = comparisons[c];
        Pairs pairs;
        for (const auto& r : rows) {
          if (r.size != size || r.density != d || r.planner != a || !r.found) continue;
          const auto it = index.find({size, std::llround(d * 1e6), r.map_index, b});
          if (it == index.end() || !it->second->found) continue;
          pairs.push_back({&r, it->second});
        }
        pooled[c].insert(pooled[c].end(), pairs.begin(), pairs.end());
        out.push_back(detail::pair_rows(pairs, size, d, a, b, confidence));
      }
    }
  }
  for (std::size_t c = 0; c < comparisons.size(); ++c) {
    out.push_back(detail::pair_rows(pooled[c], 0, std::numeric_limits<double>::quiet_NaN(), comparisons[c].first,
                                    comparisons[c].second, confidence));
  }
  return out;
}

std::vector<SweepEpisodeSummaryRow> summarize_sweep_episodes(const std::vector<SweepEpisodeRow>& rows,
                                                             double confidence) {
  std::vector<std::pair<std::string, Preset>> groups;
  for (const auto& r : rows) {
    const std::pair<std::string, Preset> g{r.scenario, r.preset};
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
  }
  std::vector<SweepEpisodeSummaryRow> out;
  for (const auto& [name, preset] : groups) {
    std::vector<const SweepEpisodeRow*> sel;
    for (const auto& r : rows) {
      if (r.scenario == name && r.preset == preset) sel.push_back(&r);
    }
    SweepEpisodeSummaryRow s;
    s.scenario = name;
    s.preset = preset;
    s.n = sel.size();
    std::size_t ok = 0, hit = 0;
    for (const auto* r : sel) {
      ok += r->success ? 1 : 0;
      hit += r->collisions > 0 ? 1 : 0;
    }
    s.success = wilson_ci(ok, s.n, confidence);
    s.collided = wilson_ci(hit, s.n, confidence);
    const auto all = [](const SweepEpisodeRow&) { return true; };
    const auto succ = [](const SweepEpisodeRow& r) { return r.success; };
    s.collisions = mean_ci(detail::collect(sel, all, [](const SweepEpisodeRow& r) { return double(r.collisions); }),
                           confidence);
    s.travel_length_m =
        mean_ci(detail::collect(sel, succ, [](const SweepEpisodeRow& r) { return r.travel_length_m; }), confidence);
    s.travel_time_s =
        mean_ci(detail::collect(sel, succ, [](const SweepEpisodeRow& r) { return r.travel_time_s; }), confidence);
    s.min_clearance_m =
        mean_ci(detail::collect(sel, all, [](const SweepEpisodeRow& r) { return r.min_clearance_m; }), confidence);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace chargenav
