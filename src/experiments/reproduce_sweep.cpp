/// `reproduce`: the moderate sweep beyond the paper (docs/sweep.md).
#include <filesystem>
#include <sstream>

#include "chargenav/experiments/sweep_report.hpp"
#include "reproduce_parts.hpp"

namespace chargenav::reproduce_detail {

namespace fs = std::filesystem;

SweepSummary run_moderate_sweep(const ReportContext& ctx, Progress& progress) {
  SweepConfig cfg = ctx.quick ? quick_sweep_config() : moderate_sweep_config();
  cfg.comparisons = {{"improved", "traditional"}, {"bezier", "traditional"}, {"bezier", "improved"},
                     {"reference8", "traditional"}, {"improved", "reference8"}};
  cfg.timing_repetitions = ctx.quick ? 3 : ctx.reps;
  cfg.episodes_per_scenario = 0;  // the fused planner's seeds: the Table 5 section
  SweepResult r = run_sweep(cfg);
  write_sweep_outputs(r, (fs::path(ctx.out_dir) / "sweep").string());
  progress.step("sweep beyond the paper");
  return r;
}

std::string sweep_report(const ReportContext& ctx, const SweepSummary& sw) {
  std::ostringstream s;
  s << "## Beyond the paper: a sweep over seeded random maps\n\n"
    << "The paper draws each conclusion from one map per size. This sweep runs every planner on "
    << sw.config.maps_per_cell << " seeded random maps for each size and obstacle density (master seed "
    << sw.config.seed << "; " << sw.threads_used << " threads; " << fmt(sw.wall_time_s, 1)
    << " s), and reports means with 95 % confidence intervals (Student t; Wilson for proportions). Search times: "
       "median of " << sw.config.timing_repetitions << " runs per map, then the mean over maps. "
       "Per-map rows: `sweep/sweep_maps.csv`; docs/sweep.md defines everything.\n\n"
    << sweep_summary_markdown(sw) << "\n";
  for (const char* m : {"length_ratio", "min_clearance", "collision_rate", "search_time"})
    s << "![" << m << "](sweep/sweep_" << m << "_vs_density.png)\n";
  s << "\n";
  (void)ctx;
  return s.str();
}

}  // namespace chargenav::reproduce_detail
