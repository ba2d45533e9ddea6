/// `reproduce`: the robustness study (experiments/robustness.hpp): both presets under
/// the realism conditions on the paper's scenarios and the ROS maps, its figure, and
/// the moving-obstacle claims (16-18) judged again under `realistic`.
#include <cmath>
#include <filesystem>
#include <sstream>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/report_check.hpp"
#include "chargenav/render/chart.hpp"
#include "reproduce_parts.hpp"

namespace chargenav::reproduce_detail {

namespace fs = std::filesystem;

namespace {

/// The study's scenarios (name, file under DATA/scenarios); the figure's two first.
constexpr std::pair<const char*, const char*> kStudyScenarios[] = {
    {"paper_moving", "paper_moving.yaml"},       {"parking_garage", "parking_garage.yaml"},
    {"depot", "ros/depot.yaml"},                 {"tb3_sandbox", "ros/tb3_sandbox.yaml"},
    {"smoothers_world", "ros/smoothers_world.yaml"}, {"map_circular", "ros/map_circular.yaml"},
};
/// NB: --quick keeps the CI's reproduce run within a few seconds of what it was:
/// parking_garage alone at 2 seeds (ReportContext::robustness_seeds; 36 episodes, ~4 s of CPU). paper_moving's lidar
/// episodes cost ~2 ms per cycle (a `realistic` + `harsh` pair of both presets ~7 s of
/// CPU at one seed), so the quick run leaves it, and claims 16-18, to the full run.
constexpr const char* kQuickScenario = "parking_garage";
constexpr const char* kFigureScenarios[] = {"paper_moving", "parking_garage"};

/// The fused planner's evidence of one condition on paper_moving: the study's batches
/// and its episodes at the one-seed column's seed (RobustnessRun::moving_seed).
FusionEvidence evidence(const RobustnessRun& r, const std::string& condition) {
  FusionEvidence e;
  e.moving_seed = r.moving_seed;
  if (const EpisodeResult* x = r.study.episode("paper_moving", condition, Preset::traditional, r.moving_seed))
    e.moving_traditional = *x;
  if (const EpisodeResult* x = r.study.episode("paper_moving", condition, Preset::improved, r.moving_seed))
    e.moving_improved = *x;
  for (const BatchSummary& b : summarize_batch(r.study.batch_rows("paper_moving", condition), r.study.options.level))
    (b.variant == "traditional" ? e.moving_traditional_batch : e.moving_improved_batch) = b;
  return e;
}

std::string fields_text(const RobustnessCondition& c) {
  if (c.fields.empty()) return "(none: the paper's world)";
  const RealismOptions& o = c.realism;
  std::ostringstream s;
  for (std::size_t k = 0; k < c.fields.size(); ++k) {
    const std::string& f = c.fields[k];
    s << (k ? ", " : "") << f << " ";
    // The value as the scenario file spells it (realism_option_set()).
    if (f == "perception") s << to_string(o.perception);
    else if (f == "pose_noise_m") s << fmt_trim(o.pose_noise_m, 3);
    else if (f == "pose_noise_deg") s << fmt_trim(o.pose_noise_rad * 180.0 / 3.14159265358979323846, 2);
    else if (f == "drift_m_per_m") s << fmt_trim(o.drift_m_per_m, 3);
    else if (f == "drift_deg_per_m") s << fmt_trim(o.drift_rad_per_m * 180.0 / 3.14159265358979323846, 2);
    else if (f == "latency_cycles") s << o.latency_cycles;
    else if (f == "slip.scale_vx") s << fmt_trim(o.slip_scale_vx, 3);
    else if (f == "slip.scale_vy") s << fmt_trim(o.slip_scale_vy, 3);
    else if (f == "slip.scale_wz") s << fmt_trim(o.slip_scale_wz, 3);
    else if (f == "slip.noise_mps") s << fmt_trim(o.slip_noise_mps, 3);
    else if (f == "slip.noise_radps") s << fmt_trim(o.slip_noise_radps, 3);
    else if (f == "social_pedestrians") s << (o.social_pedestrians ? "true" : "false");
    else if (f == "recovery") s << (o.recovery ? "true" : "false");
    else if (f == "lidar.beams") s << o.lidar.beams;
    else if (f == "lidar.range_max_m") s << fmt_trim(o.lidar.range_max_m, 2);
    else if (f == "lidar.range_noise_m") s << fmt_trim(o.lidar.range_noise_m, 3);
    else if (f == "lidar.dropout") s << fmt_trim(o.lidar.dropout, 3);
    else s << "(set)";
  }
  return s.str();
}

std::string failures_text(const RobustnessCell& c) {
  std::vector<std::string> f;
  if (c.collision_stops) f.push_back(std::to_string(c.collision_stops) + " collision");
  if (c.timeouts) f.push_back(std::to_string(c.timeouts) + " timeout");
  if (c.stuck) f.push_back(std::to_string(c.stuck) + " stuck");
  if (c.no_path) f.push_back(std::to_string(c.no_path) + " no path");
  if (f.empty()) return "-";
  std::string s;
  for (std::size_t k = 0; k < f.size(); ++k) s += (k ? ", " : "") + f[k];
  return s;
}

std::string rmse_text(const RobustnessCell& c) {
  if (c.track_velocity_samples == 0) return "-";
  return fmt(c.track_velocity_rmse_mps, 3) + " (" + std::to_string(c.track_velocity_samples) + ")";
}

std::string scenario_table(const RobustnessResult& r, const std::string& scenario) {
  Table t({"condition", "traditional success", "improved success", "improved above", "active / passive contacts (trad.)",
           "active / passive contacts (impr.)", "time s (trad.)", "time s (impr.)", "failures (trad.)",
           "failures (impr.)", "track RMSE m/s (samples), trad. / impr."});
  for (const RobustnessCondition& c : r.conditions) {
    const RobustnessCell* a = r.find(scenario, c.name, Preset::traditional);
    const RobustnessCell* b = r.find(scenario, c.name, Preset::improved);
    if (!a || !b) continue;
    t.row({c.name, rate_ci_text(a->success), rate_ci_text(b->success), rate_above(b->success, a->success) ? "yes" : "no",
           std::to_string(a->collisions_active) + " / " + std::to_string(a->collisions_passive),
           std::to_string(b->collisions_active) + " / " + std::to_string(b->collisions_passive),
           mean_pm(a->travel_time_s, 1), mean_pm(b->travel_time_s, 1), failures_text(*a), failures_text(*b),
           rmse_text(*a) + " / " + rmse_text(*b)});
  }
  return t.markdown();
}

}  // namespace

RobustnessRun run_robustness(const ReportContext& ctx, Progress& progress) {
  RobustnessRun out;
  std::vector<RobustnessScenario> scenarios;
  for (const auto& [name, file] : kStudyScenarios) {
    if (ctx.quick && std::string(name) != kQuickScenario) continue;
    const std::string path = (fs::path(ctx.data_dir) / "scenarios" / file).string();
    try {
      Scenario sc = load_scenario(path);
      out.files[name] = path;
      scenarios.push_back({name, std::move(sc)});
    } catch (const std::exception& e) {
      // The ROS scenarios read their maps from data/third_party/ros (paths relative to the
      // scenario file): a data folder without them (a trimmed copy) is said, not fatal.
      if (std::string(file).rfind("ros/", 0) != 0) throw;
      out.skipped.push_back(std::string(name) + " (" + e.what() + ")");
    }
  }
  RobustnessOptions opt;
  opt.seeds = ctx.robustness_seeds;
  // The scenario file's seed (Fig. 9's) when the study runs it, else its first seed.
  const std::uint64_t fig9 = scenarios.front().name == "paper_moving" ? scenarios.front().scenario.seed : 0;
  out.moving_seed = fig9 >= opt.first_seed && fig9 < opt.first_seed + static_cast<std::uint64_t>(opt.seeds)
                        ? fig9
                        : opt.first_seed;
  out.study = run_robustness_study(scenarios, robustness_conditions(), opt);
  std::vector<std::string> fig;
  for (const char* f : kFigureScenarios)
    if (out.files.count(f)) fig.push_back(f);
  const Chart chart = robustness_chart(out.study, fig);
  const std::string stem = (fs::path(ctx.fig_dir) / "robustness").string();
  render_chart(chart, stem + ".png");
  render_chart(chart, stem + ".svg");
  progress.step("robustness study");
  return out;
}

std::string robustness_report(const ReportContext& ctx, const RobustnessRun& run, const StaticResults& st) {
  const RobustnessResult& r = run.study;
  std::ostringstream s;
  s << "## Robustness: the fused planner under realism\n\n"
    << "Table 5's presets, each scenario's own traditional and improved options, with the simulator's imperfections "
       "(docs/simulation.md, \"Realism\"): the paper's ideal world; each imperfection of the `realistic` level alone "
       "on top of it (the level's value of those fields, everything else ideal); the `realistic` level; the `harsh` "
       "one. The conditions are built from `realism_level(realistic)` (experiments/robustness.hpp), so they follow "
       "the level. `realistic` and `harsh` also turn the recovery behaviours and the latency compensation on "
       "(remedies, not imperfections: the single-imperfection conditions keep them off). "
    << r.options.seeds << " seeds per cell (seeds " << r.options.first_seed << "-"
    << r.options.first_seed + static_cast<std::uint64_t>(r.options.seeds) - 1 << "); success with its 95 % Wilson "
       "interval; contacts are events summed over the cell's episodes (active: the robot's own motion closed the gap; "
       "passive: only a moving obstacle did); time: mean ± 95 % t half-width over the successful episodes; track "
       "RMSE: the lidar tracker's velocity error against the nearest moving obstacle, pooled over every (track, "
       "cycle) sample; `improved above`: the improved preset's success interval lies entirely above the "
       "traditional one's.\n\n";
  if (ctx.quick)
    s << "**Quick run**: " << r.options.seeds << " seeds on " << kQuickScenario
      << " only; the full run covers six scenarios and judges claims 16-18 again.\n\n";
  s << "### Robustness conditions\n\n";
  Table ct({"condition", "noise level", "realism fields set"});
  for (const RobustnessCondition& c : r.conditions)
    ct.row({c.name, std::isfinite(c.noise_level) ? fmt_trim(c.noise_level, 1) : "-", fields_text(c)});
  s << checked_table(ct, {"noise level", "realism fields set"}) << "\n";
  for (const std::string& sc : r.scenarios) {
    s << "### Robustness on " << sc << " (" << run.files.at(sc) << ", " << r.options.seeds << " seeds)\n\n"
      << scenario_table(r, sc) << "\n";
  }
  if (!run.skipped.empty()) {
    s << "Not run (their maps were not found):";
    for (const std::string& x : run.skipped) s << " " << x << ";";
    s << "\n\n";
  }
  s << "![success rate and active contacts against the noise level](figures/robustness.png)\n\n";

  // Does the improved preset's advantage survive?
  s << "**Is the improved preset's success interval above the traditional one's?**\n\n";
  for (const char* sc : kFigureScenarios) {
    if (!run.files.count(sc)) continue;
    s << "- " << sc << ":";
    for (const char* c : {"ideal", "realistic", "harsh"}) {
      const RobustnessCell* a = r.find(sc, c, Preset::traditional);
      const RobustnessCell* b = r.find(sc, c, Preset::improved);
      if (!a || !b) continue;
      const bool above = rate_above(b->success, a->success);
      s << " " << c << " " << (above ? "**yes**" : "**no**") << " (" << rate_ci_text(b->success) << " vs "
        << rate_ci_text(a->success) << ")" << (std::string(c) == "harsh" ? "." : ";");
    }
    s << "\n";
  }
  s << "\n";

  // Claims 16-18 judged again (the numbers are those of the claims table).
  if (!run.files.count("paper_moving")) return s.str();
  const FusionEvidence ideal = evidence(run, "ideal");
  const FusionEvidence real = evidence(run, "realistic");
  const std::vector<Claim> all = judge_paper_claims(st.maps, nullptr, &ideal);
  const std::vector<Claim> ci = judge_moving_claims(ideal);
  const std::vector<Claim> cr = judge_moving_claims(real);
  s << "### Claims 16-18 under realistic\n\n"
    << "The moving-obstacle claims (Table 5, Fig. 9) judged by the same code and wording as in the claims table "
       "(experiments/claims.hpp), on this study's paper_moving episodes: ideal against realistic, same seeds. The "
       "one-seed column is seed " << run.moving_seed << " (the scenario file's seed, as in the claims table, when the "
       "study runs it).\n\n";
  Table t({"#", "claim (source)", "ideal: over seeds", "ideal", "realistic: one seed", "realistic: over seeds",
           "realistic", "why (realistic)"});
  std::ostringstream verdicts;
  for (std::size_t k = 0; k < ci.size() && k < cr.size(); ++k) {
    std::size_t number = 0;
    for (std::size_t j = 0; j < all.size(); ++j)
      if (all[j].statement == ci[k].statement) number = j + 1;
    const std::string num = number ? std::to_string(number) : "-";
    t.row({num, ci[k].statement, ci[k].sweep, "**" + std::string(to_string(ci[k].verdict)) + "**", cr[k].paper_maps,
           cr[k].sweep, "**" + std::string(to_string(cr[k].verdict)) + "**", cr[k].why});
    verdicts << "- Claim " << num << " (" << ci[k].statement << "): ";
    if (ci[k].verdict == cr[k].verdict)
      verdicts << "the same verdict under realistic, **" << to_string(cr[k].verdict) << "**"
               << (cr[k].verdict == Verdict::supported ? ": it still holds.\n" : ".\n");
    else if (ci[k].verdict == Verdict::supported)
      verdicts << "**no longer holds under realistic** (" << to_string(ci[k].verdict) << " -> "
               << to_string(cr[k].verdict) << ").\n";
    else
      verdicts << to_string(ci[k].verdict) << " in the ideal world, **" << to_string(cr[k].verdict)
               << "** under realistic.\n";
  }
  s << t.markdown() << "\n" << verdicts.str() << "\n";
  return s.str();
}

}  // namespace chargenav::reproduce_detail
