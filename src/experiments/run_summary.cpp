#include "chargenav/experiments/run_summary.hpp"

#include <algorithm>
#include <cmath>

namespace chargenav {

void EpisodeRunsSummary::add(const EpisodeResult& r) {
  ++runs;
  collisions += r.collisions;
  replans += r.replans;
  if (r.success) {
    ++successes;
    length_sum_m += r.travel_length_m;
    time_sum_s += r.travel_time_s;
  }
  min_clearance_m = std::min(min_clearance_m, r.min_clearance_m);
  cycle_time_sum_s += r.cycle_time_mean_s;
  cycle_time_max_s = std::max(cycle_time_max_s, r.cycle_time_max_s);
}

double EpisodeRunsSummary::mean_length_m() const { return successes > 0 ? length_sum_m / successes : std::nan(""); }
double EpisodeRunsSummary::mean_time_s() const { return successes > 0 ? time_sum_s / successes : std::nan(""); }
double EpisodeRunsSummary::mean_cycle_time_s() const { return runs > 0 ? cycle_time_sum_s / runs : std::nan(""); }

EpisodeRunsSummary summarize_runs(std::span<const EpisodeResult> runs) {
  EpisodeRunsSummary s;
  for (const EpisodeResult& r : runs) s.add(r);
  return s;
}

}  // namespace chargenav
