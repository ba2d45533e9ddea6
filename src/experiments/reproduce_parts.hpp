#pragma once
/// Private to the experiments module: the parts of run_reproduction()
/// (include/chargenav/experiments/reproduction.hpp); each runs one group of the
/// paper's experiments and renders its section of OUT/report.md.
///   reproduction.cpp          the whole run: the steps in order, the report assembled
///   reproduce_parts.cpp       Tables 1-4 and Figures 2, 4-7 (static planning)
///   reproduce_sim.cpp         Table 5 and Figures 8-9 (one seed and over seeds), the DWA ablation
///   reproduce_sim_report.cpp  their report section
///   reproduce_ablation.cpp    the improved A*'s ablation (paper maps and a sweep)
///   reproduce_resolution.cpp  timings and the resolution study
///   reproduce_ablation_findings.cpp  what the ablation shows, in words
///   reproduce_robustness.cpp  the robustness study (realism conditions), claims 16-18 under realistic
///   reproduce_sweep.cpp       the moderate sweep
///   reproduce_claims.cpp      the paper's claims, judged
/// Tables whose values depend only on the code and the data carry a drift-check
/// marker (experiments/report_check.hpp), so a test can compare them with a fresh run.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "chargenav/core/format.hpp"
#include "chargenav/core/table.hpp"
#include "chargenav/experiments/ablation.hpp"
#include "chargenav/experiments/claims.hpp"  // kPaperMaps
#include "chargenav/experiments/episode_batch.hpp"
#include "chargenav/experiments/planner_comparison.hpp"
#include "chargenav/experiments/reproduction.hpp"
#include "chargenav/experiments/robustness.hpp"
#include "chargenav/experiments/sweep.hpp"
#include "chargenav/render/figure.hpp"
#include "chargenav/sim/episode.hpp"

namespace chargenav::reproduce_detail {

/// Counts the steps and passes each to ReproductionOptions::progress.
class Progress {
 public:
  Progress(int total, ReproductionProgress report) : total_(total), report_(std::move(report)) {}
  void step(const std::string& what) {
    ++done_;
    if (report_) report_(done_, total_, what);
  }

 private:
  int total_ = 0;
  int done_ = 0;
  ReproductionProgress report_;
};

/// What every part reads: ReproductionOptions with the defaults resolved.
struct ReportContext {
  std::string out_dir;
  std::string fig_dir;   ///< OUT/figures
  std::string data_dir;
  ComparisonOptions comparison;  ///< the static experiments' planners, metrics and smoother (reps = `reps`)
  MetricPolicy metrics;          ///< comparison.metrics
  SmoothOptions smooth_given;    ///< the smoother's options as given (the settings line)
  bool quick = false;  ///< few seeds and small sweeps (the deterministic tables are the same)
  int seeds = 50;      ///< seeds of the fused-planner batches
  int reps = 21;       ///< repetitions of every timed search
  int robustness_seeds = 50;  ///< seeds per cell of the robustness study (quick: 2)
};

/// The options of comparison.planners whose planner is `kind`; throws InvalidInput
/// when there is none.
const SearchOptions& planner_options(const ReportContext& ctx, PlannerKind kind);
/// Renders `fig` to PNG and SVG: `stem`.png and `stem`.svg.
void render_png_svg(const Figure& fig, const std::string& stem);

/// A table with its drift-check marker (the named columns are deterministic).
std::string checked_table(const Table& t, const std::vector<std::string>& columns);
/// "mean ± half" (or the mean alone when n < 2), "-" for n = 0.
std::string mean_pm(const MeanCi& m, int prec);

/// The four paper maps, keyed "10x10", "15x15", "20x20", "45x45".
struct StaticResults {
  std::map<std::string, PlannerComparison> maps;
};
StaticResults run_static_experiments(const ReportContext& ctx, Progress& progress);
std::string static_report(const ReportContext& ctx, const StaticResults& st);
void draw_static_figures(const ReportContext& ctx, const StaticResults& st);
std::string static_figures_md(const ReportContext& ctx);

// --- timings and the resolution study (reproduce_resolution.cpp) ---
std::string machine_md();
std::string timing_report(const ReportContext& ctx, const StaticResults& st);
struct ResolutionRow {
  double resolution_m = 0.0;
  int width = 0, height = 0;
  std::string reading;  ///< "shortest", "literal", "physical"
  bool found = false;
  double length_m = 0.0, ratio = 0.0, min_clearance_m = 0.0;
  std::uint64_t expanded = 0;
  TimingSummary search, with_fields;
};
std::vector<ResolutionRow> run_resolution_study(const ReportContext& ctx, Progress& progress);
std::string resolution_report(const ReportContext& ctx, const std::vector<ResolutionRow>& rows);

// --- the A* ablation (reproduce_ablation.cpp) ---
struct AblationResults {
  std::vector<AblationVariant> variants;
  std::map<std::string, std::vector<AblationRow>> maps;  ///< [paper map] -> rows (variants, then shortest x 3)
  SweepResult sweep;
};
AblationResults run_astar_ablation(const ReportContext& ctx, const StaticResults& st, Progress& progress);
std::string astar_ablation_report(const ReportContext& ctx, const AblationResults& ab);
/// The computed findings of the ablation, in words (reproduce_ablation_findings.cpp).
std::string ablation_findings(const AblationResults& ab);
const AblationRow* find_row(const std::vector<AblationRow>& rows, const std::string& name);
/// Mean with interval of `get` over the sweep's found rows of `planner`.
MeanCi sweep_mean(const SweepResult& sw, const std::string& planner,
                  const std::function<double(const SweepMapRow&)>& get);

// --- the fused planner (reproduce_sim.cpp) ---
struct SimRun {
  EpisodeResult result;
  EpisodeTrace trace;
};
/// "unknown" (Fig. 8) and "moving" (Fig. 9, Table 5), each with both presets.
struct SimResults {
  std::map<std::string, std::map<std::string, SimRun>> runs;  ///< [experiment][preset]
  std::map<std::string, std::string> scenario_files;
  std::map<std::string, std::uint64_t> seeds;  ///< the single-seed runs' seeds
  /// [experiment] -> every seed with each variant (moving: the DWA ablation too).
  std::map<std::string, std::vector<BatchSummary>> batches;
};
SimResults run_sim_experiments(const ReportContext& ctx, Progress& progress);
std::string sim_report(const ReportContext& ctx, const SimResults& sim);
const BatchSummary* find_batch(const SimResults& sim, const std::string& exp, const std::string& variant);

// --- the robustness study (reproduce_robustness.cpp) ---
struct RobustnessRun {
  RobustnessResult study;
  std::map<std::string, std::string> files;  ///< [scenario] -> its file
  std::vector<std::string> skipped;          ///< scenarios not run (their maps were not found), with why
  std::uint64_t moving_seed = 0;             ///< paper_moving's one-seed column (in the study's seeds)
};
/// Runs the study (--quick: paper_moving and parking_garage, 1 seed) and draws
/// FIG_DIR/robustness.{png,svg}.
RobustnessRun run_robustness(const ReportContext& ctx, Progress& progress);
/// The report's section: conditions, one table per scenario, the figure, whether the
/// improved preset's success stays above, and claims 16-18 under realistic.
std::string robustness_report(const ReportContext& ctx, const RobustnessRun& run, const StaticResults& st);

// --- the sweep and the claims (reproduce_claims.cpp) ---
using SweepSummary = SweepResult;
SweepSummary run_moderate_sweep(const ReportContext& ctx, Progress& progress);
std::string sweep_report(const ReportContext& ctx, const SweepSummary& sw);
/// The paper's claims, judged (experiments/claims.hpp), as a report section.
std::string claims_report(const StaticResults& st, const SimResults* sim, const SweepSummary* sweep);
std::string settings_md(const ReportContext& ctx);

}  // namespace chargenav::reproduce_detail
