/// `chargenav reproduce --out DIR`: the paper's experiments (Tables 1-5, Figures 2
/// and 4-9) on the shipped maps and scenarios, a moderate sweep beyond the paper,
/// and DIR/report.md with chargenav's figures next to the paper's and a verdict on
/// each of the paper's claims. `--quick` runs the same deterministic tables with few
/// seeds and small sweeps (the report-drift tests use it). The work is the library's
/// run_reproduction() (experiments/reproduction.hpp); this file parses and prints.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "chargenav/experiments/reproduction.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

namespace {

/// The progress bar: on a terminal one line on stderr, redrawn at each step; otherwise
/// one line per step (a log, a CI job).
ReproductionProgress stderr_progress() {
  const bool tty = isatty(STDERR_FILENO) != 0;
  return [tty](int done, int total, const std::string& what) {
    if (tty) {
      constexpr int kWidth = 30;
      const int filled = total > 0 ? kWidth * done / total : kWidth;
      std::fprintf(stderr, "\r[%s%s] %d/%d %-48.48s", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(kWidth - filled), ' ').c_str(), done, total, what.c_str());
      if (done >= total) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "reproduce: [%d/%d] %s\n", done, total, what.c_str());
    }
    std::fflush(stderr);
  };
}

struct ReproduceArgs {
  std::string out = "out";
  std::string data_dir = "data";
  bool no_sweep = false;
  bool no_sim = false;
  bool no_robustness = false;
  bool quick = false;
  int seeds = 0;  // 0: 50 (--quick: 1)
  int robustness_seeds = 0;  // 0: 50 (--quick: 2)
  int reps = 21;
  PlannerArgs planner;
  MetricArgs metrics;
  SmoothArgs smooth;
};

int run_reproduce(const ReproduceArgs& a) {
  MetricArgs metrics = a.metrics;
  metrics.robot_radius = a.planner.planning_radius();
  ReproductionOptions o;
  o.out_dir = a.out;
  o.data_dir = a.data_dir;
  o.sim = !a.no_sim;
  o.robustness = !a.no_robustness;
  o.sweep = !a.no_sweep;
  o.quick = a.quick;
  o.seeds = a.seeds;
  o.robustness_seeds = a.robustness_seeds;
  o.reps = a.reps;
  o.comparison = comparison_options(a.planner, metrics.policy(), a.smooth, a.reps);
  o.smooth_given = a.smooth.opt;
  o.progress = stderr_progress();
  const ReproductionResult r = run_reproduction(o);
  std::cout << "wrote " << r.report_path << " (" << fmt(r.wall_time_s, 1) << " s)\n";
  return kExitOk;
}
}  // namespace

Action add_reproduce_command(CLI::App& app) {
  auto a = std::make_shared<ReproduceArgs>();
  CLI::App* sub = app.add_subcommand("reproduce", "Reproduce the paper's Tables 1-5 and figures into DIR/report.md");
  sub->add_option("--out", a->out, "Output directory")->capture_default_str();
  sub->add_option("--data", a->data_dir, "The repo's data directory (maps, scenarios)")->capture_default_str();
  sub->add_flag("--no-sweep", a->no_sweep, "Skip the sweep beyond the paper");
  sub->add_flag("--no-sim", a->no_sim, "Skip the closed-loop experiments (Table 5, Figures 8-9)");
  sub->add_flag("--no-robustness", a->no_robustness,
                "Skip the robustness study (the fused presets under the realism conditions)");
  sub->add_flag("--quick", a->quick,
                "Few seeds and small sweeps (the deterministic tables are those of the full run; for tests)");
  sub->add_option("--seeds", a->seeds, "Seeds of the fused-planner batches (default 50; --quick 1)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--robustness-seeds", a->robustness_seeds,
                  "Seeds per cell of the robustness study (default 50; --quick 2)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--reps", a->reps, "Repetitions of every timed search (median, min, max)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  a->planner.reading = "paper";  // NB: the paper's tables use the literal Eq. 3-8
  a->planner.add(*sub, /*with_planner_flag=*/false);
  a->metrics.add(*sub);
  a->smooth.add(*sub, /*with_mode_flag=*/false);
  return [a] { return run_reproduce(*a); };
}

}  // namespace chargenav::cli
