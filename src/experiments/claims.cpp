#include "chargenav/experiments/claims.hpp"

#include <cmath>
#include <numbers>

#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"

namespace chargenav {

namespace {

using PaperMaps = std::map<std::string, PlannerComparison>;

const SweepPairedRow* pooled(const SweepResult* sw, const std::string& a, const std::string& b) {
  if (!sw) return nullptr;
  for (const auto& r : sw->paired)
    if (r.size == 0 && r.a == a && r.b == b) return &r;
  return nullptr;
}
const SweepSummaryRow* cell(const SweepResult* sw, int size, double density, const std::string& planner) {
  if (!sw) return nullptr;
  for (const auto& r : sw->summary)
    if (r.size == size && std::abs(r.density - density) < 1e-9 && r.planner == planner) return &r;
  return nullptr;
}
std::string share(const ProportionCi& c, const std::string& what) {
  return what + " on " + fmt(100 * c.p, 1) + " % of " + std::to_string(c.n) + " maps [" + fmt(100 * c.lo, 1) + ", " +
         fmt(100 * c.hi, 1) + "]";
}
std::string ci(const MeanCi& m, int prec, double scale = 1.0) {
  if (m.n < 2) return fmt(scale * m.mean, prec);
  return fmt(scale * m.mean, prec) + " [" + fmt(scale * m.lo, prec) + ", " + fmt(scale * m.hi, prec) + "]";
}
/// The per-map lists end in "; ": dropped, so a cell ends with its last item.
std::string without_trailing_separators(std::string s) {
  while (s.size() >= 2 && s.compare(s.size() - 2, 2, "; ") == 0) s.resize(s.size() - 2);
  return s;
}
double len(const PaperMaps& st, const char* m, const char* n) { return st.at(m).found_row(n).metrics.length_m; }
double crate(const PaperMaps& st, const char* m, const char* n) { return st.at(m).found_row(n).metrics.collision_rate; }
double msd(const PaperMaps& st, const char* m, const char* n) { return st.at(m).found_row(n).metrics.min_clearance_m; }
std::uint64_t nodes(const PaperMaps& st, const char* m, const char* n) { return st.at(m).found_row(n).expanded; }
double med(const PaperMaps& st, const char* m, const char* n) { return st.at(m).found_row(n).timing.median_s; }

/// InvalidInput when a paper map has no comparison.
void require_maps(const PaperMaps& st) {
  for (const char* m : kPaperMaps)
    if (st.find(m) == st.end())
      throw InvalidInput(std::string("paper claims: no comparison on the ") + m + " paper map");
}

}  // namespace

std::string_view to_string(Verdict v) noexcept {
  switch (v) {
    case Verdict::supported:
      return "supported";
    case Verdict::contradicted:
      return "contradicted";
    case Verdict::not_testable:
      return "not testable";
  }
  return "not testable";
}

std::vector<Claim> judge_moving_claims(const FusionEvidence& e) {
  std::vector<Claim> out;
  auto add = [&](const std::string& c, const std::string& p, const std::string& o, const std::string& w, Verdict v,
                 const std::string& why) {
    out.push_back(
        {c, p, without_trailing_separators(o), without_trailing_separators(w), v, without_trailing_separators(why)});
  };
  const BatchSummary* tb = e.moving_traditional_batch ? &*e.moving_traditional_batch : nullptr;
  const BatchSummary* ib = e.moving_improved_batch ? &*e.moving_improved_batch : nullptr;
  if (tb && ib) {
    const bool shorter =
        ib->travel_length_m.n > 1 && tb->travel_length_m.n > 1 && ib->travel_length_m.hi < tb->travel_length_m.lo;
    const bool faster =
        ib->travel_time_s.n > 1 && tb->travel_time_s.n > 1 && ib->travel_time_s.hi < tb->travel_time_s.lo;
    add("the improved fusion drives 13.8 % shorter and 31.4 % faster (Table 5)",
        "34.88 vs 40.46 m, 178.48 vs 260.23 s",
        "seed " + std::to_string(e.moving_seed) + ": " + fmt(e.moving_improved.travel_length_m, 2) + " vs " +
            fmt(e.moving_traditional.travel_length_m, 2) + " m",
        std::to_string(ib->n) + " seeds: " + ci(ib->travel_length_m, 2) + " vs " + ci(tb->travel_length_m, 2) +
            " m, " + ci(ib->travel_time_s, 1) + " vs " + ci(tb->travel_time_s, 1) + " s",
        verdict_of(shorter && faster, ib->travel_length_m.mean >= tb->travel_length_m.mean),
        "successful episodes only; traditional succeeds in " + fmt(100 * tb->success.p, 0) + " %");
    add("the improved DWA avoids the moving obstacles (Fig. 9)", "no collision shown",
        std::to_string(e.moving_improved.collisions) + " contacts at seed " + std::to_string(e.moving_seed),
        "collided in " + rate_ci_text(ib->collided) + " seeds (traditional " + rate_ci_text(tb->collided) + ")",
        verdict_of(ib->collided.successes == 0, ib->collided.successes > 0), "");
    const bool less = ib->min_clearance_m.hi < tb->min_clearance_m.lo;
    add("the improved fusion keeps a more reasonable distance to obstacles (Fig. 8-9 prose)", "qualitative",
        fmt(e.moving_improved.min_clearance_m, 3) + " vs " + fmt(e.moving_traditional.min_clearance_m, 3) +
            " m min clearance",
        ci(ib->min_clearance_m, 3) + " vs " + ci(tb->min_clearance_m, 3) + " m", verdict_of(false, less),
        less ? "it keeps less clearance than traditional (Table 5 section)" : "no significant difference");
  }
  return out;
}

std::vector<Claim> judge_paper_claims(const PaperMaps& st, const SweepResult* sw, const FusionEvidence* sim) {
  require_maps(st);
  std::vector<Claim> out;
  auto add = [&](const std::string& c, const std::string& p, const std::string& o, const std::string& w, Verdict v,
                 const std::string& why) {
    out.push_back(
        {c, p, without_trailing_separators(o), without_trailing_separators(w), v, without_trailing_separators(why)});
  };
  const SweepPairedRow* it = pooled(sw, "improved", "traditional");
  const SweepPairedRow* rt = pooled(sw, "reference8", "traditional");
  const SweepPairedRow* ir = pooled(sw, "improved", "reference8");
  const SweepPairedRow* bi = pooled(sw, "bezier", "improved");
  const char* maps3[] = {"10x10", "15x15", "20x20"};

  // 1-2. The abstract.
  const double t20 = crate(st, "20x20", "traditional"), i20 = crate(st, "20x20", "improved");
  const double red = t20 > 0 ? 100 * (t20 - i20) / t20 : 0.0;
  add("CR reduced by 66.7 % against standard A* on the 20x20 map (abstract, Table 1)", "30 % -> 10 % (-66.7 %)",
      fmt(100 * t20, 2) + " % -> " + fmt(100 * i20, 2) + " % (-" + fmt(red, 1) + " %)",
      it ? "paired d CR " + ci(it->d_collision_rate, 2, 100) + " points" : "-",
      verdict_of(red >= 66.7 - 1e-9 && (!it || it->d_collision_rate.hi < 0), red < 66.7 - 1e-9),
      "the reduction is real but comes from the corner rule need_both, not Eq. 3-8 (Ablation)");
  bool half = true;
  for (const char* m : kPaperMaps) half &= std::abs(msd(st, m, "improved") - 0.5) < 1e-9;
  add("the minimum safety distance increases to 0.5 m (abstract, Table 1)", "0.5 m",
      half ? "0.500 m on all 4 maps" : "not 0.5 on every map",
      it ? "improved - traditional " + ci(it->d_min_clearance_m, 3) + " m" : "-", verdict_of(half, !half),
      "0.5 m is half a cell: every path that never cuts a corner keeps it, traditional A* with need_both included");
  // 3-4. Table 1 safety.
  bool ge = true, le = true;
  for (const char* m : kPaperMaps) {
    ge &= msd(st, m, "improved") >= msd(st, m, "traditional") - 1e-9;
    le &= crate(st, m, "improved") <= crate(st, m, "traditional") + 1e-12;
  }
  add("improved keeps a larger minimum safety distance than traditional (Table 1)", "0.5 vs 0 m",
      ge ? "yes on all 4 maps" : "no", it ? share(it->clearance_ge, ">=") : "-",
      verdict_of(ge && (!it || it->clearance_ge.lo > 0.95), !ge), "see 2: the corner rule");
  add("improved has a lower CR than traditional on every map (Tables 1, 3, 4)", "10 vs 30 %, 30/16/11.76 vs 45/35/22 %",
      le ? "yes on all 4 maps" : "no", it ? share(it->collision_le, "<=") : "-", verdict_of(le, !le), "see 1");
  // 5-6. Nodes.
  const auto n8 = nodes(st, "20x20", "reference8"), nt = nodes(st, "20x20", "traditional"),
             ni = nodes(st, "20x20", "improved");
  // Where the paper maps and the sweep disagree, the sweep (hundreds of maps) decides.
  std::string sweep_fewest;
  Verdict sweep_verdict = Verdict::not_testable;
  if (rt && ir) {
    const bool fewest = rt->d_expanded.hi < 0 && ir->d_expanded.lo > 0;
    const bool not_fewest = rt->d_expanded.lo > 0 || ir->d_expanded.hi < 0;
    sweep_verdict = verdict_of(fewest, not_fewest);
    sweep_fewest = std::string(n8 <= nt && n8 <= ni ? "" : "not on our 20x20 reconstruction; ") +
                   (fewest ? "over the sweep Reference [8] expands fewer than both (improved - reference8 " +
                                 ci(ir->d_expanded, 0) + ")"
                           : "over the sweep it does not expand the fewest");
  }
  add("Reference [8] examines the fewest nodes (Table 1 prose)", "72 vs 126 and 106",
      std::to_string(n8) + " vs " + std::to_string(nt) + " and " + std::to_string(ni),
      rt ? "reference8 - traditional " + ci(rt->d_expanded, 0) + " nodes" : "-",
      sweep_fewest.empty() ? verdict_of(n8 <= nt && n8 <= ni, !(n8 <= nt && n8 <= ni)) : sweep_verdict, sweep_fewest);
  add("improved searches fewer nodes than traditional (Table 1: 106 vs 126)", "106 vs 126",
      std::to_string(ni) + " vs " + std::to_string(nt),
      it ? "improved - traditional " + ci(it->d_expanded, 0) + " nodes" : "-",
      verdict_of(ni < nt && (!it || it->d_expanded.hi < 0), ni >= nt),
      "Ob in F raises the priority of every node near obstacles: the search spreads out, it does not narrow (the "
      "paper's own Table 1 has improved slower, 0.025 vs 0.018 s)");
  // 7. Times (medians; they vary run to run).
  const double m8 = med(st, "20x20", "reference8"), mt = med(st, "20x20", "traditional"),
               mi = med(st, "20x20", "improved");
  add("Reference [8] has the longest search time (Table 1)", "0.033 vs 0.018 and 0.025 s",
      fmt_g(m8, 3) + " vs " + fmt_g(mt, 3) + " and " + fmt_g(mi, 3) + " s (medians)",
      rt ? "reference8 - traditional " + ci(rt->d_search_time_s, 4, 1e3) + " ms" : "-",
      verdict_of(m8 > mt && m8 > mi, !(m8 > mt && m8 > mi)),
      "microsecond searches (medians of repetitions, machine-dependent); the improved search is the slowest");
  {
    std::string o;
    bool slower = true;
    for (const char* m : maps3) {
      const PlannerRun& i = st.at(m).found_row("improved");
      const double f = i.timing_with_fields ? i.timing_with_fields->median_s : i.time_s;
      o += std::string(m) + " " + fmt(i.time_s / med(st, m, "traditional"), 1) +
           "x (with Ob, E: " + fmt(f / med(st, m, "traditional"), 1) + "x); ";
      slower &= f > med(st, m, "traditional");
    }
    add("improved costs 2-3 times traditional's time (Table 2 prose)", "0.06 vs 0.02 s etc.", o,
        it ? "improved - traditional " + ci(it->d_search_time_s, 4, 1e3) + " ms (search only)" : "-",
        verdict_of(slower, !slower),
        "direction agrees; the factor is MATLAB's, ours is given with and without the fields");
  }
  // 8. Reference [8] vs traditional CR.
  const bool r8_higher = crate(st, "20x20", "reference8") > crate(st, "20x20", "traditional") &&
                         crate(st, "45x45", "reference8") > crate(st, "45x45", "traditional");
  add("Reference [8] has a higher CR than traditional (Tables 1, 4)", "37.5 vs 30 %; 27.45 vs 7.89 %",
      fmt(100 * crate(st, "20x20", "reference8"), 2) + " vs " + fmt(100 * crate(st, "20x20", "traditional"), 2) +
          " %; " + fmt(100 * crate(st, "45x45", "reference8"), 2) + " vs " +
          fmt(100 * crate(st, "45x45", "traditional"), 2) + " %",
      rt ? "reference8 - traditional " + ci(rt->d_collision_rate, 2, 100) + " points" : "-",
      rt ? verdict_of(rt->d_collision_rate.lo > 0, rt->d_collision_rate.hi < 0) : verdict_of(r8_higher, !r8_higher),
      std::string(r8_higher ? "" : "lower on both reconstructed maps; ") +
          (rt && rt->d_collision_rate.lo > 0
               ? "higher over the sweep, but by ~1 point, not the paper's 7.5 and 19.6"
               : "our Reference [8] reading (a guideline term) keeps as close to obstacles as A*"));
  // 9-10. Lengths.
  {
    std::string o;
    bool shorter = true;
    std::vector<double> gaps;
    for (const char* m : maps3) {
      const double g = 100 * (len(st, m, "improved") - len(st, m, "traditional")) / len(st, m, "improved");
      gaps.push_back(g);
      o += std::string(m) + " " + fmt(g, 2) + " %; ";
      shorter &= g > 0;
    }
    add("traditional paths are 20.23 / 3.65 / 2.32 % shorter than improved (Table 2)", "20.23 / 3.65 / 2.32 %", o,
        it ? share(it->shorter_or_equal, "improved <= traditional") : "-", verdict_of(shorter, !shorter),
        "direction agrees; the magnitudes depend on the reconstructed maps");
    const SweepSummaryRow* a = cell(sw, 20, 0.4, "improved");
    const SweepSummaryRow* b = nullptr;
    if (sw && !sw->config.sizes.empty()) b = cell(sw, sw->config.sizes.back(), 0.4, "improved");
    const bool grows = a && b && b->length_ratio.lo > a->length_ratio.hi;
    const bool shrinks = a && b && b->length_ratio.hi < a->length_ratio.lo;
    add("the length gap narrows as the map grows (Table 2 prose)", "20.23 -> 3.65 -> 2.32 %", o,
        a && b ? "improved / Dijkstra at 40 %: " + ci(a->length_ratio, 2) + " (20x20) -> " + ci(b->length_ratio, 2) +
                     " (" + std::to_string(b->size) + "x" + std::to_string(b->size) + ")"
               : "-",
        verdict_of(shrinks, grows),
        "on the paper's three maps size and layout change together; on random maps of one density the gap grows");
  }
  add("on 45x45 improved is 9.2 % shorter than Reference [8] (Table 4)", "51.04 vs 56.21 m",
      fmt(len(st, "45x45", "improved"), 2) + " vs " + fmt(len(st, "45x45", "reference8"), 2) + " m",
      ir ? share(ir->shorter_or_equal, "improved <= reference8") : "-",
      verdict_of(
          len(st, "45x45", "improved") < len(st, "45x45", "reference8") && (!ir || ir->shorter_or_equal.lo > 0.5),
          len(st, "45x45", "improved") >= len(st, "45x45", "reference8")),
      "Ob and need_both detour; Reference [8] follows its guideline and cuts corners");
  // 11-12. Bezier.
  {
    bool shorter = true, smoother = true;
    std::string o;
    for (const char* m : kPaperMaps) {
      shorter &= len(st, m, "bezier") < len(st, m, "improved");
      const double a = st.at(m).found_row("improved").metrics.max_tangent_jump_rad;
      const double b = st.at(m).found_row("bezier").metrics.max_tangent_jump_rad;
      smoother &= b < a;
      o += std::string(m) + " " + fmt(a * 180 / std::numbers::pi, 0) + " -> " + fmt(b * 180 / std::numbers::pi, 1) +
           " deg; ";
    }
    add("Bezier smoothing shortens the improved path (Tables 2, 4)", "e.g. 51.04 -> 48.69 m",
        shorter ? "yes on all 4 maps" : "no", bi ? share(bi->shorter_or_equal, "bezier <= improved") : "-",
        verdict_of(shorter, !shorter), "");
    add("Bezier smoothing removes the sharp turns (conclusion)", "qualitative", "largest turn: " + o, "-",
        verdict_of(smoother, !smoother), "turn = largest tangent jump between consecutive segments");
  }
  // 13. CR reduction with density.
  {
    bool all = true;
    std::string o;
    for (const char* m : maps3) {
      const double a = crate(st, m, "traditional"), b = crate(st, m, "improved");
      o += std::string(m) + " -" + fmt(a > 0 ? 100 * (a - b) / a : 0, 0) + " %; ";
      all &= b < a;
    }
    add("the CR reduction holds as obstacle coverage rises 22 -> 35 % (Table 3 prose)", "-33.3 / -54.3 / -46.5 %", o,
        it ? share(it->collision_le, "<=") : "-", verdict_of(all, !all), "");
  }
  if (sim) {
    for (const Claim& c : judge_moving_claims(*sim)) out.push_back(c);
    const EpisodeResult& ut = sim->unknown_traditional;
    const EpisodeResult& ui = sim->unknown_improved;
    const bool better = ui.success && (!ut.success || ui.travel_length_m < ut.travel_length_m);
    add("with unknown obstacles the improved DWA reaches the goal with fewer detours (Fig. 8)", "qualitative",
        std::string("improved ") + (ui.success ? "reached" : "failed") + " (" + fmt(ui.travel_length_m, 2) +
            " m), traditional " + (ut.success ? "reached" : "failed") + " (" + fmt(ut.travel_length_m, 2) + " m)",
        "deterministic scenario", verdict_of(better, !better), "one reconstructed scenario");
    const double cyc = sim->moving_improved.cycle_time_mean_s;
    add("the method keeps computational efficiency / real time (abstract)", "qualitative",
        "improved DWA cycle " + fmt(1e3 * cyc, 2) + " ms (mean) per 100 ms control period", "-",
        verdict_of(cyc < 0.1, cyc >= 0.1), "cycle = sensing + re-planning + DWA, this machine");
  }
  return out;
}

}  // namespace chargenav
