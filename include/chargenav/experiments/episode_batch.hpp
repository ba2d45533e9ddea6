#pragma once
/// Many seeds of one scenario with several fused-planner configurations, in
/// parallel, and their summary: the report's Table 5 and Figure 8 over seeds and
/// the improved DWA's ablation (docs/results/report.md).
///
/// NB: the episodes are deterministic for (scenario, options, seed), so the rows do
/// not depend on the thread count or the order the workers take them in.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "chargenav/experiments/stats.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {

/// Calls job(i) for every i in [0, total) on `threads` workers (0 = one per core,
/// never more than `total`), the calling thread being one of them. The first
/// exception stops the workers from starting further jobs and is rethrown.
/// NB: job(i) must write only its own slot i: that is what makes the batches'
/// results independent of the thread count. InvalidInput for threads < 0.
void parallel_for_index(std::size_t total, int threads, const std::function<void(std::size_t)>& job);

/// One configuration: a label and the fused planner's options (a scenario's variants
/// are of the same type, sim/scenario.hpp).
using EpisodeVariant = FusionVariant;

/// The improved preset of `sc` with each of the improved DWA's three additions
/// switched off in turn ("improved", "no dynamic heading", "no guidance",
/// "no prediction"), and the traditional preset first ("traditional").
std::vector<EpisodeVariant> dwa_ablation_variants(const Scenario& sc);

/// One episode.
struct BatchEpisode {
  std::string variant;
  std::uint64_t seed = 0;
  EpisodeResult result;
};

/// Runs every variant at seeds first_seed .. first_seed + seeds - 1 (seeds >= 1) on
/// `threads` workers (0 = one per core). Rows ordered by variant, then seed.
std::vector<BatchEpisode> run_episode_batch(const Scenario& sc, const std::vector<EpisodeVariant>& variants,
                                            std::uint64_t first_seed, int seeds, int threads = 0);

/// One variant over its seeds.
struct BatchSummary {
  std::string variant;
  std::size_t n = 0;
  ProportionCi success;    ///< reached the goal (Wilson)
  ProportionCi collided;   ///< at least one contact (Wilson)
  ProportionCi collided_active;  ///< at least one active contact (Wilson)
  MeanCi travel_length_m, travel_time_s;  ///< successful episodes only
  MeanCi min_clearance_m;                 ///< every episode
  MeanCi min_static_clearance_m, min_moving_clearance_m;
  /// Share of episodes whose overall minimum clearance is to a moving obstacle.
  ProportionCi min_at_moving;
  std::vector<double> min_clearances;     ///< per episode, in seed order (for the histogram)
};
std::vector<BatchSummary> summarize_batch(const std::vector<BatchEpisode>& rows, double level = 0.95);

}  // namespace chargenav
