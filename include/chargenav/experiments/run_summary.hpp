#pragma once
/// The summary of a few episodes of one configuration, as `chargenav simulate
/// --runs N` prints it: counts, and means of the length and time over the
/// successful runs. (Many seeds with confidence intervals: episode_batch.hpp.)
#include <limits>
#include <span>

#include "chargenav/sim/episode.hpp"

namespace chargenav {

struct EpisodeRunsSummary {
  int runs = 0, successes = 0, collisions = 0, replans = 0;
  /// Sums over the successful runs only, so that a run cut short by a collision
  /// does not look "shorter".
  double length_sum_m = 0.0, time_sum_s = 0.0;
  double min_clearance_m = std::numeric_limits<double>::infinity();  ///< over every run
  double cycle_time_sum_s = 0.0;  ///< of the runs' mean cycle times
  double cycle_time_max_s = 0.0;  ///< the longest cycle of any run

  void add(const EpisodeResult& r);
  /// Means over the successful runs (NaN when none succeeded).
  double mean_length_m() const;
  double mean_time_s() const;
  /// The mean over the runs of their mean cycle time (NaN for no run).
  double mean_cycle_time_s() const;
};

EpisodeRunsSummary summarize_runs(std::span<const EpisodeResult> runs);

}  // namespace chargenav
