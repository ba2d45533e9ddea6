#pragma once
/// The paper's claims, judged: every quantitative or directional statement of the
/// abstract, Section 5 and the conclusion (Zhu & Chen 2025), checked against the
/// planner comparison on the reconstructed paper maps, the seeded sweep and the
/// fused planner's episodes (docs/results/report.md, "The paper's claims, judged").
///
/// A claim is `supported` when our numbers agree in direction (and, over the sweep,
/// the 95 % interval does), `contradicted` when they disagree, `not testable` when
/// the statement is qualitative or our data cannot decide it. Where the paper maps
/// and the sweep disagree, the sweep decides.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/experiments/episode_batch.hpp"
#include "chargenav/experiments/planner_comparison.hpp"
#include "chargenav/experiments/sweep.hpp"
#include "chargenav/sim/episode.hpp"

namespace chargenav {

/// The paper's four maps (reconstructed: data/maps/paper_<name>.txt), the keys of
/// the comparisons judge_paper_claims() reads.
inline constexpr const char* kPaperMaps[] = {"10x10", "15x15", "20x20", "45x45"};

enum class Verdict { supported, contradicted, not_testable };
/// "supported", "contradicted", "not testable".
std::string_view to_string(Verdict v) noexcept;
/// supported when `supported`, else contradicted when `contradicted`, else not testable.
constexpr Verdict verdict_of(bool supported, bool contradicted) noexcept {
  return supported ? Verdict::supported : contradicted ? Verdict::contradicted : Verdict::not_testable;
}

/// One claim with our evidence, as the report's table prints it.
struct Claim {
  std::string statement;   ///< the claim and where the paper makes it
  std::string paper;       ///< the paper's figures
  std::string paper_maps;  ///< ours on the reconstructed paper maps (or the one seed)
  std::string sweep;       ///< ours over the sweep or the seeds, with the 95 % CI; "-" without
  Verdict verdict = Verdict::not_testable;
  std::string why;
};

/// What the fused planner's claims (Table 5, Figures 8-9) are judged on.
struct FusionEvidence {
  std::uint64_t moving_seed = 0;                        ///< the single-seed runs' seed (Fig. 9)
  EpisodeResult moving_traditional, moving_improved;    ///< Fig. 9 / Table 5 at that seed
  EpisodeResult unknown_traditional, unknown_improved;  ///< Fig. 8 (no moving obstacles)
  /// The moving scenario over seeds (both or neither: the Table 5 claims need both).
  std::optional<BatchSummary> moving_traditional_batch, moving_improved_batch;
};

/// Judges every claim. `paper_maps` must hold a comparison for each of kPaperMaps
/// with reference8, traditional, improved and bezier rows that found a path
/// (InvalidInput naming the map and row otherwise). Without a sweep the sweep
/// column is "-" and the paper maps decide; without `fusion` the fused planner's
/// claims are left out. NB: the search-time claims read medians of wall-clock
/// timings, so their verdicts can vary from run to run.
std::vector<Claim> judge_paper_claims(const std::map<std::string, PlannerComparison>& paper_maps,
                                      const SweepResult* sweep, const FusionEvidence* fusion);

/// The claims judged on the moving-obstacle experiment over seeds (Table 5, Fig. 9:
/// shorter and faster, no contact, more clearance), in the order and wording of
/// judge_paper_claims(), which includes them; empty without both batches. The
/// robustness study judges them again on its own batches (experiments/robustness.hpp).
std::vector<Claim> judge_moving_claims(const FusionEvidence& fusion);

}  // namespace chargenav
