#pragma once
/// The robustness study (docs/reproduction.md, "Robustness"): both fused presets on
/// several scenarios and seeds under the simulator's realism conditions
/// (sim/realism.hpp): the paper's ideal world, each imperfection of the `realistic`
/// level alone on top of it, the `realistic` level and the `harsh` one. It asks how
/// much of Table 5's result survives a robot that is not told the truth.
///
/// NB: every condition's options are built from realism_level(realistic) (and
/// harsh), never typed here, so the study stays in step with the level's table.
/// NB: episodes are deterministic for (scenario, options, seed): the cells do not
/// depend on the thread count or on the order the workers take the episodes in.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "chargenav/experiments/episode_batch.hpp"
#include "chargenav/experiments/stats.hpp"
#include "chargenav/render/chart.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/sim/realism.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {

/// One world the presets are run in.
struct RobustnessCondition {
  std::string name;  ///< "ideal", "pose noise", ..., "realistic", "harsh"
  /// The noise level on the figure's x axis: ideal 0, realistic 1, harsh 2; NaN for
  /// the single-imperfection conditions (they are not on that axis).
  double noise_level = std::numeric_limits<double>::quiet_NaN();
  /// The realism fields this condition sets (realism_field_differences() names);
  /// empty for ideal, every differing field for realistic and harsh.
  std::vector<std::string> fields;
  RealismOptions realism{};
};

/// The study's conditions, in report order: ideal; each imperfection of
/// realism_level(realistic) alone on top of ideal ("pose noise", "drift", "latency",
/// "slip", "lidar" (the perception mode with the level's lidar: scans, marking and
/// the tracker), "social pedestrians"); "realistic"; "harsh".
/// NB: the realistic level also turns the recovery behaviours on; that is a remedy,
/// not an imperfection, so the single-imperfection conditions keep ideal's (off) and
/// only "realistic" and "harsh" have it.
std::vector<RobustnessCondition> robustness_conditions();

/// The names of the RealismOptions fields (as realism_option_set() spells them:
/// "pose_noise_deg", "slip.scale_vy", "lidar.beams", ...) whose values differ
/// between `a` and `b`, in declaration order. `level` is a label, not compared.
std::vector<std::string> realism_field_differences(const RealismOptions& a, const RealismOptions& b);

/// A scenario of the study, with the name the report prints.
struct RobustnessScenario {
  std::string name;
  Scenario scenario;
};

struct RobustnessOptions {
  std::uint64_t first_seed = 1;  ///< seeds first_seed .. first_seed + seeds - 1
  int seeds = 50;                ///< per (scenario, condition, preset), >= 1
  int threads = 0;               ///< workers; 0 = one per core
  double level = 0.95;           ///< of every interval
  void validate() const;         ///< InvalidInput naming the field
};

/// One episode of the study.
struct RobustnessEpisode {
  std::size_t scenario = 0, condition = 0;  ///< indices into the result's lists
  Preset preset = Preset::improved;
  std::uint64_t seed = 0;
  EpisodeResult result;
};

/// One (scenario, condition, preset) over its seeds.
struct RobustnessCell {
  std::string scenario, condition;
  Preset preset = Preset::improved;
  std::size_t n = 0;
  ProportionCi success;            ///< reached the goal (Wilson)
  int collisions_active = 0;       ///< contact events, summed over the episodes
  int collisions_passive = 0;
  MeanCi active_per_episode;       ///< active contact events per episode (t interval)
  MeanCi travel_time_s;            ///< successful episodes only
  int timeouts = 0, stuck = 0, collision_stops = 0, no_path = 0;  ///< the failures by outcome
  /// The tracker's velocity error pooled over every (track, cycle) sample of the
  /// cell's episodes: sqrt(sum rmse_i^2 k_i / sum k_i); NaN when there was none
  /// (no lidar, or no confirmed track near a moving obstacle).
  double track_velocity_rmse_mps = std::numeric_limits<double>::quiet_NaN();
  long long track_velocity_samples = 0;
};

struct RobustnessResult {
  std::vector<std::string> scenarios;
  std::vector<RobustnessCondition> conditions;
  RobustnessOptions options{};
  /// Ordered by scenario, condition, preset (traditional, improved), seed.
  std::vector<RobustnessEpisode> episodes;
  /// Ordered by scenario, condition, preset.
  std::vector<RobustnessCell> cells;
  /// The cell, or nullptr.
  const RobustnessCell* find(const std::string& scenario, const std::string& condition, Preset preset) const;
  /// The episode of (scenario, condition, preset) at `seed`, or nullptr (not run).
  const EpisodeResult* episode(const std::string& scenario, const std::string& condition, Preset preset,
                               std::uint64_t seed) const;
  /// The episodes of (scenario, condition) as an episode batch's rows (variants
  /// "traditional" and "improved"), for summarize_batch() and the claims.
  std::vector<BatchEpisode> batch_rows(const std::string& scenario, const std::string& condition) const;
};

/// Runs every scenario x condition x preset (the scenario's own traditional and
/// improved options) x seed, each scenario with its `episode.realism` replaced by the
/// condition's, in parallel. Throws InvalidInput for invalid options, an empty list
/// or a duplicate name.
RobustnessResult run_robustness_study(const std::vector<RobustnessScenario>& scenarios,
                                      const std::vector<RobustnessCondition>& conditions,
                                      const RobustnessOptions& opt = {});

/// Summarises episodes into cells (what run_robustness_study() does after running).
std::vector<RobustnessCell> summarize_robustness(const std::vector<std::string>& scenarios,
                                                 const std::vector<RobustnessCondition>& conditions,
                                                 const std::vector<RobustnessEpisode>& episodes, double level = 0.95);

/// True when `a`'s interval lies entirely above `b`'s (a.lo > b.hi).
bool rate_above(const ProportionCi& a, const ProportionCi& b) noexcept;

/// The study's figure: for each of `scenarios` (columns) the success rate with its
/// Wilson interval (top row) and the active contacts per episode with their t
/// interval (bottom row) against the noise level of the conditions that have one
/// (ideal 0, realistic 1, harsh 2), one series per preset. InvalidInput for a
/// scenario the result does not have.
Chart robustness_chart(const RobustnessResult& r, const std::vector<std::string>& scenarios);

}  // namespace chargenav
