#pragma once
/// Ablations of the paper's improvements (docs/results/report.md, "Ablation").
///
/// Global planner: which part of the improved A* (SPEC Eq. 3-8) produces which
/// effect. The improved planner is run with every combination of
///   - the corner rule (allow / need_one / need_both: when a diagonal may pass an
///     obstacle's corner),
///   - Ob (off: lambda = 0; literal: Eq. 3 summed over every obstacle cell, in F;
///     physical: the physical-units reading of docs/search.md),
///   - the weights (fixed: w1 = w2 = 1, i.e. delta_w = 0; adaptive: Eq. 5-8),
/// and traditional A* with each corner rule. Everything else is the paper's literal
/// configuration (paper_options(improved): Manhattan H, 8-connected).
///
/// NB: improved with Ob off and fixed weights *is* traditional A* with the same
/// corner rule (F = G + 1 H + 0): the ablation's own consistency check.
#include <string>
#include <vector>

#include "chargenav/grid/grid_map.hpp"
#include "chargenav/metrics/path_metrics.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/experiments/stats.hpp"

namespace chargenav {

/// One planner configuration of the ablation.
struct AblationVariant {
  std::string name;     ///< e.g. "improved need_both Ob=literal w=adaptive", "traditional allow"
  std::string planner;  ///< "traditional" or "improved" (or "shortest" for the Dijkstra references)
  CornerRule corner = CornerRule::allow;
  std::string ob;       ///< "off", "literal", "physical" ("-" for traditional)
  std::string weights;  ///< "fixed", "adaptive" ("-" for traditional)
  SearchOptions search;
};

/// The Ob readings of the ablation.
inline constexpr const char* kAblationObReadings[] = {"off", "literal", "physical"};

/// The variant of improved A* with these parts (ob: "off", "literal" or "physical";
/// adaptive_weights false: delta_w = 0). Throws InvalidInput for another `ob`.
AblationVariant improved_variant(CornerRule corner, const std::string& ob, bool adaptive_weights);
/// Traditional A* (paper_options) with this corner rule.
AblationVariant traditional_variant(CornerRule corner);
/// The shortest 8-connected path under this corner rule (Dijkstra): the reference lengths.
AblationVariant shortest_variant(CornerRule corner);
/// Traditional x 3 corner rules, then improved x 3 corner rules x 3 Ob x 2 weights (21).
std::vector<AblationVariant> astar_ablation_variants();

/// One variant on one map.
struct AblationRow {
  std::string variant;
  bool found = false;
  double length_m = 0.0;
  double min_clearance_m = 0.0;         ///< of the path line (metric clearance options)
  double collision_rate = 0.0;          ///< sampled CR for the collision disc (docs/metrics.md)
  double segment_collision_rate = 0.0;  ///< k/N over segments for the collision disc
  std::uint64_t expanded = 0;
};

/// Runs every variant between start and goal on `map`. `clearance` measures the
/// minimum safe distance, `collision` the CR figures (its robot_radius_m is the
/// collision disc). Fields are computed per distinct Ob reading.
std::vector<AblationRow> run_ablation(const GridMap& map, Cell start, Cell goal,
                                      const std::vector<AblationVariant>& variants, const MetricOptions& clearance,
                                      const MetricOptions& collision);

/// Times `f` (which returns the seconds one run took) `reps` >= 1 times.
template <class F>
TimingSummary time_repeated(int reps, F&& f) {
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(reps > 0 ? reps : 1));
  for (int i = 0; i < std::max(reps, 1); ++i) t.push_back(f());
  return summarize_times(t);
}

}  // namespace chargenav
