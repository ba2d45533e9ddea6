/// `reproduce`: every quantitative or directional claim of the paper's abstract, Sec. 5 and conclusion, judged
/// (experiments/claims.hpp), printed as the report's table.
#include <sstream>

#include "chargenav/experiments/claims.hpp"
#include "chargenav/experiments/options_json.hpp"
#include "reproduce_parts.hpp"

namespace chargenav::reproduce_detail {

namespace {
/// The fused planner's evidence from the reproduce runs.
FusionEvidence fusion_evidence(const SimResults& sim) {
  FusionEvidence e;
  e.moving_seed = sim.seeds.at("moving");
  e.moving_traditional = sim.runs.at("moving").at("traditional").result;
  e.moving_improved = sim.runs.at("moving").at("improved").result;
  e.unknown_traditional = sim.runs.at("unknown").at("traditional").result;
  e.unknown_improved = sim.runs.at("unknown").at("improved").result;
  const BatchSummary* tb = find_batch(sim, "moving", "traditional");
  const BatchSummary* ib = find_batch(sim, "moving", "improved");
  if (tb && ib) {
    e.moving_traditional_batch = *tb;
    e.moving_improved_batch = *ib;
  }
  return e;
}
}  // namespace

std::string claims_report(const StaticResults& st, const SimResults* sim, const SweepSummary* sw) {
  std::ostringstream s;
  s << "## The paper's claims, judged\n\n"
    << "Every quantitative or directional statement of the abstract, Section 5 and the conclusion. `supported`: our "
       "numbers on the reconstructed paper maps agree in direction (and, over the sweep, the 95 % interval does); "
       "`contradicted`: they disagree; `not testable`: the statement is qualitative, or our data cannot decide it. "
       "Where the reconstructed paper maps and the sweep (hundreds of seeded maps) disagree, the sweep decides and "
       "`why` says so. Contradictions are findings about the method as specified, on maps we had to reconstruct.\n\n";
  std::optional<FusionEvidence> fusion;
  if (sim) fusion = fusion_evidence(*sim);
  Table t({"#", "claim (source)", "paper", "ours: paper maps", "ours: sweep (95 % CI)", "verdict", "why"});
  int k = 0;
  for (const Claim& c : judge_paper_claims(st.maps, sw, fusion ? &*fusion : nullptr))
    t.row({std::to_string(++k), c.statement, c.paper, c.paper_maps, c.sweep,
           "**" + std::string(to_string(c.verdict)) + "**", c.why});
  s << t.markdown() << "\n";
  return s.str();
}

std::string settings_md(const ReportContext& ctx) {
  std::ostringstream s;
  s << "planners " << search_options_json(planner_options(ctx, PlannerKind::improved)) << "; smoothing kappa_max "
    << fmt(1.0 / ctx.smooth_given.min_turning_radius_m, 2) << " 1/m, clearance " << ctx.smooth_given.robot_radius_m
    << " m.";
  return s.str();
}

}  // namespace chargenav::reproduce_detail
