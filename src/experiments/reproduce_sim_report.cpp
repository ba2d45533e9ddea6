/// `reproduce`: the fused planner's section of the report (Table 5, Figures 8-9).
#include <algorithm>
#include <sstream>

#include "chargenav/experiments/report_check.hpp"
#include "paper_values.hpp"
#include "reproduce_parts.hpp"

namespace chargenav::reproduce_detail {

namespace {

std::string single_seed_table(const std::map<std::string, SimRun>& runs, bool table5) {
  Table t({"algorithm", "travel length m", "(paper)", "travel time s", "(paper)", "success", "collisions",
           "min clearance m", "min static m", "min moving m", "replans", "cycle mean ms", "cycle max ms"});
  for (const char* pr : {"traditional", "improved"}) {
    const EpisodeResult& r = runs.at(pr).result;
    t.row({std::string(pr) + " A*&DWA", fmt(r.travel_length_m, 2), table5 ? fmt(paper::kTable5.at(pr).first, 2) : "-",
           fmt(r.travel_time_s, 2), table5 ? fmt(paper::kTable5.at(pr).second, 2) : "-", r.success ? "yes" : "no",
           std::to_string(r.collisions), fmt(r.min_clearance_m, 3), fmt(r.min_static_clearance_m, 3),
           fmt(std::min(r.min_moving_clearance_m, 9.999), 3), std::to_string(r.replans),
           fmt(1e3 * r.cycle_time_mean_s, 3), fmt(1e3 * r.cycle_time_max_s, 3)});
  }
  return checked_table(t, {"travel length m", "travel time s", "success", "collisions", "min clearance m",
                           "min static m", "min moving m", "replans"});
}

std::string batch_table(const std::vector<BatchSummary>& rows, const std::vector<std::string>& names) {
  Table t({"variant", "episodes", "success", "collided", "active contact", "travel length m", "travel time s",
           "min clearance m", "min static m", "min moving m", "minimum at a moving obstacle"});
  for (const BatchSummary& b : rows) {
    if (std::find(names.begin(), names.end(), b.variant) == names.end()) continue;
    t.row({b.variant, std::to_string(b.n), rate_ci_text(b.success), rate_ci_text(b.collided), rate_ci_text(b.collided_active),
           mean_pm(b.travel_length_m, 2), mean_pm(b.travel_time_s, 2), mean_pm(b.min_clearance_m, 3),
           mean_pm(b.min_static_clearance_m, 3), mean_pm(b.min_moving_clearance_m, 3), rate_ci_text(b.min_at_moving)});
  }
  return t.markdown();
}

/// Why the improved preset keeps less clearance: its variants over the same seeds.
std::string clearance_explanation(const SimResults& sim) {
  const BatchSummary* i = find_batch(sim, "moving", "improved");
  const BatchSummary* g = find_batch(sim, "moving", "no guidance");
  const BatchSummary* r = find_batch(sim, "moving", "no smoothing");
  const BatchSummary* t = find_batch(sim, "moving", "traditional");
  if (!i || !g || !r || !t) return "";
  std::ostringstream s;
  auto higher = [](const MeanCi& a, const MeanCi& b) { return a.n > 1 && b.n > 1 && a.lo > b.hi; };
  s << "Where it comes from (same seeds, minimum to the static obstacles): improved "
    << mean_pm(i->min_static_clearance_m, 3) << " m; without the guidance term " << mean_pm(g->min_static_clearance_m, 3)
    << " m; tracking the raw grid path instead of its Bezier smoothing " << mean_pm(r->min_static_clearance_m, 3)
    << " m; traditional " << mean_pm(t->min_static_clearance_m, 3) << " m. ";
  const bool by_guidance = higher(g->min_static_clearance_m, i->min_static_clearance_m);
  const bool by_smoothing = higher(r->min_static_clearance_m, i->min_static_clearance_m);
  if (by_guidance || by_smoothing) {
    s << "The lower clearance is caused by "
      << (by_guidance && by_smoothing ? "the guidance term, and a little by the smoothing"
                                      : by_guidance ? "the guidance term" : "the Bezier smoothing")
      << ". Both presets plan on the map inflated by 0.30 m (the 0.25 m robot disc + a 0.05 m margin), so their "
         "global paths, raw or smoothed, are only guaranteed 0.05 m of footprint clearance where the route passes "
         "close to an obstacle (docs/simulation.md, docs/smoothing.md); the improved DWA's guidance term holds the "
         "robot on that path, while the traditional DWA, which aims at key points only, is pushed off the walls by "
         "its dist critic (and pays with its success and collision rates). This is a property of the method (a DWA "
         "told to track a path keeps the path's clearance), and its size is our tuning: the inflation margin and "
         "the guidance weight delta set it, and the paper gives neither. The improved preset collided in "
      << i->collided.successes << " of " << i->n << " episodes.";
  } else {
    s << "No single variant explains the difference at this number of seeds (intervals overlap).";
  }
  return s.str();
}

/// What switching each addition off changes (intervals that do not overlap).
std::string dwa_findings(const SimResults& sim) {
  const BatchSummary* i = find_batch(sim, "moving", "improved");
  if (!i) return "";
  std::ostringstream s;
  auto apart = [](const MeanCi& a, const MeanCi& b) { return a.n > 1 && b.n > 1 && (a.lo > b.hi || a.hi < b.lo); };
  auto rate_apart = [](const ProportionCi& a, const ProportionCi& b) { return a.lo > b.hi || a.hi < b.lo; };
  for (const char* v : {"no dynamic heading", "no guidance", "no prediction"}) {
    const BatchSummary* b = find_batch(sim, "moving", v);
    if (!b) continue;
    std::vector<std::string> diffs;
    if (rate_apart(b->success, i->success)) diffs.push_back("success " + fmt(100 * b->success.p, 0) + " %");
    if (b->collided.successes != i->collided.successes)
      diffs.push_back("collided in " + std::to_string(b->collided.successes) + " of " + std::to_string(b->n) +
                      " (improved " + std::to_string(i->collided.successes) + ")");
    if (apart(b->travel_length_m, i->travel_length_m)) diffs.push_back("travel length " + mean_pm(b->travel_length_m, 2) + " m");
    if (apart(b->travel_time_s, i->travel_time_s)) diffs.push_back("travel time " + mean_pm(b->travel_time_s, 2) + " s");
    if (apart(b->min_clearance_m, i->min_clearance_m)) diffs.push_back("min clearance " + mean_pm(b->min_clearance_m, 3) + " m");
    s << "- *" << v << "*: ";
    if (diffs.empty()) {
      s << "no measurable difference from the improved preset on these seeds (every interval overlaps, no extra "
           "contact): this addition does nothing here.\n";
    } else {
      for (std::size_t k = 0; k < diffs.size(); ++k) s << (k ? "; " : "") << diffs[k];
      s << ".\n";
    }
  }
  return s.str();
}

}  // namespace

std::string sim_report(const ReportContext& ctx, const SimResults& sim) {
  std::ostringstream s;
  s << "## The fused planner (Table 5, Figures 8-9)\n\n"
    << "Closed-loop episodes in chargenav's simulator (docs/simulation.md): travel length is the robot centre's "
       "driven path; travel time is *simulated* seconds from start to goal. The paper does not say what its "
       "178-260 s count (they are far longer than a 35-40 m drive at the speeds a DWA uses), so compare ratios. "
       "Intervals: 95 % (means: Student t over the successful episodes for length and time, over all for clearance; "
       "rates: Wilson). `min static` / `min moving`: the smallest footprint distance to a static / to a moving "
       "obstacle over the episode.\n\n";
  const std::vector<BatchSummary>& mv = sim.batches.at("moving");
  const int n = mv.empty() ? 0 : static_cast<int>(mv.front().n);
  s << "### Table 5 over " << n << " seeds (seeds 1-" << n << ", " << sim.scenario_files.at("moving") << ")\n\n"
    << "The headline: every seed draws the four moving obstacles' speeds and phases.\n\n"
    << batch_table(mv, {"traditional", "improved"}) << "\n";
  const BatchSummary* t = find_batch(sim, "moving", "traditional");
  const BatchSummary* i = find_batch(sim, "moving", "improved");
  if (t && i && t->travel_length_m.n > 0 && i->travel_length_m.n > 0) {
    s << "Paper: the improved fusion drives " << fmt(100 * (1 - 34.88 / 40.46), 1) << " % shorter and "
      << fmt(100 * (1 - 178.48 / 260.23), 1) << " % faster. Here, over the successful episodes: "
      << fmt(100 * (1 - i->travel_length_m.mean / t->travel_length_m.mean), 1) << " % shorter and "
      << fmt(100 * (1 - i->travel_time_s.mean / t->travel_time_s.mean), 1) << " % faster; the traditional preset "
      << "reaches the goal in " << fmt(100 * t->success.p, 0) << " % of the seeds, the improved one in "
      << fmt(100 * i->success.p, 0) << " %.\n\n";
  }
  s << "![minimum clearance per episode](figures/table5_clearance.png)\n\n";
  s << "### The improved DWA's additions, each off in turn (" << n << " seeds)\n\n"
    << "The improved preset with one of its three additions (distance-dependent heading weight alpha(d), the global "
       "guidance term, the constant-velocity prediction of moving obstacles) switched off, same seeds.\n\n"
    << batch_table(mv, {"improved", "no dynamic heading", "no guidance", "no prediction", "no smoothing"}) << "\n"
    << "`no smoothing` is not a DWA addition: the improved preset tracking the raw grid path instead of its Bezier "
       "smoothing (to locate the clearance difference below).\n\n"
    << dwa_findings(sim) << "\n";

  const auto& one = sim.runs.at("moving");
  s << "### Table 5 and Figure 9 at one seed (seed " << sim.seeds.at("moving") << ")\n\n"
    << "The figure's episode. Its seed is the scenario file's: the first seed at which the traditional preset "
       "reaches the goal (docs/simulation.md, \"Results\"), so this single run flatters the traditional preset; "
       "the table over seeds above is the result.\n\n"
    << single_seed_table(one, true) << "\n";
  const EpisodeResult& a = one.at("traditional").result;
  const EpisodeResult& b = one.at("improved").result;
  auto kind = [](const EpisodeResult& r) { return r.min_static_clearance_m <= r.min_moving_clearance_m ? "a static" : "a moving"; };
  s << "**The clearance difference.** At this seed the improved run keeps " << fmt(b.min_clearance_m, 3)
    << " m (its minimum is to " << kind(b) << " obstacle), the traditional " << fmt(a.min_clearance_m, 3)
    << " m (to " << kind(a) << " one). ";
  if (t && i) {
    s << "Over " << n << " seeds the improved preset's minimum clearance is " << mean_pm(i->min_clearance_m, 3)
      << " m against " << mean_pm(t->min_clearance_m, 3) << " m, and it lies at a moving obstacle in "
      << fmt(100 * i->min_at_moving.p, 0) << " % of its episodes (traditional: " << fmt(100 * t->min_at_moving.p, 0)
      << " %). Its minimum to the static obstacles is " << mean_pm(i->min_static_clearance_m, 3) << " m (traditional "
      << mean_pm(t->min_static_clearance_m, 3) << " m), to the moving ones " << mean_pm(i->min_moving_clearance_m, 3)
      << " m (traditional " << mean_pm(t->min_moving_clearance_m, 3) << " m). ";
  }
  s << clearance_explanation(sim) << "\n\n";

  const auto& un = sim.runs.at("unknown");
  s << "### Figure 8 at one seed (seed " << sim.seeds.at("unknown") << ")\n\n"
    << "Unknown static obstacles (" << sim.scenario_files.at("unknown") << ").\n\n"
    << single_seed_table(un, false) << "\n";
  const std::vector<BatchSummary>& ub = sim.batches.at("unknown");
  bool same = true;
  for (const BatchSummary& x : ub)
    same &= std::all_of(x.min_clearances.begin(), x.min_clearances.end(),
                        [&](double v) { return v == x.min_clearances.front(); }) &&
            (x.success.successes == 0 || x.success.successes == x.n) &&
            (x.travel_length_m.n < 2 || x.travel_length_m.stddev < 1e-12);
  s << "Figure 8's scenario has no moving obstacles, so nothing in it depends on the seed: "
    << (same ? "its episodes are identical at every seed run below (checked), so one seed is the whole result."
             : "yet its episodes differ between seeds, which they should not (a finding).")
    << "\n\n"
    << batch_table(ub, {"traditional", "improved"}) << "\n"
    << "![Fig. 8a](figures/fig8a.png)\n![Fig. 8b](figures/fig8b.png)\n"
    << "![Fig. 9a](figures/fig9a.png)\n![Fig. 9b](figures/fig9b.png)\n\n";
  (void)ctx;
  return s.str();
}

}  // namespace chargenav::reproduce_detail
