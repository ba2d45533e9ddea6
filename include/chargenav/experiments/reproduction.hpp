#pragma once
/// The reproduction of Zhu & Chen (Electronics 2025): the paper's experiments
/// (Tables 1-5, Figures 2 and 4-9) on the shipped maps and scenarios, the A* and DWA
/// ablations, the robustness and resolution studies, a moderate sweep beyond the paper,
/// and OUT/report.md with the figures next to the paper's values and a verdict on each
/// of the paper's claims (docs/reproduction.md). `chargenav reproduce` parses its flags
/// into ReproductionOptions, calls run_reproduction() and prints where the report is.
#include <functional>
#include <string>

#include "chargenav/experiments/planner_comparison.hpp"
#include "chargenav/smooth/smoother.hpp"

namespace chargenav {

/// Called after each of the reproduction's steps: `done` of `total` steps are
/// finished, the last being `what` (e.g. "planners on the 20x20 paper map").
using ReproductionProgress = std::function<void(int done, int total, const std::string& what)>;

struct ReproductionOptions {
  std::string out_dir = "out";    ///< report.md, figures/, sweep/ (created when missing)
  std::string data_dir = "data";  ///< the repository's data folder (maps/, scenarios/)
  bool sim = true;                ///< the closed-loop experiments (Table 5, Figures 8-9)
  bool robustness = true;         ///< the robustness study (with `sim` only)
  bool sweep = true;              ///< the sweep beyond the paper
  /// Few seeds and small sweeps; the deterministic tables are those of the full run
  /// (the report-drift tests use it).
  bool quick = false;
  int seeds = 0;             ///< seeds of the fused-planner batches; 0: 50 (quick: 1)
  int robustness_seeds = 0;  ///< seeds per cell of the robustness study; 0: 50 (quick: 2)
  int reps = 21;             ///< repetitions of every timed search (median, min, max), >= 1
  /// The planner comparison of the static experiments: one SearchOptions per planner
  /// of kComparedPlanners (the paper's tables use paper_options()), the metric policy
  /// and the smoother's options for the Bezier rows. Its `reps` is replaced by `reps`.
  ComparisonOptions comparison;
  /// The smoother's options as given, before the planning radius is applied: the
  /// report's settings line quotes their kappa_max and clearance.
  SmoothOptions smooth_given;
  /// Called after every step (none when empty).
  ReproductionProgress progress;
};

struct ReproductionResult {
  std::string report_path;  ///< OUT/report.md
  double wall_time_s = 0.0;  ///< the whole reproduction (the report's last line)
};

/// The options of `chargenav reproduce` without flags: every planner of
/// kComparedPlanners with paper_options() (the literal Eq. 3-8 of the paper's tables),
/// a point robot, SmoothOptions{}.
ReproductionOptions paper_reproduction_options();

/// Runs the reproduction and writes OUT/report.md (its first line names the command
/// `chargenav reproduce --out OUT [--quick] [--robustness-seeds N]`) (atomically, at the end), its
/// figures under OUT/figures and the sweep's outputs under OUT/sweep. Throws
/// InvalidInput for invalid options (e.g. no improved planner in `comparison`, reps
/// < 1) and ParseError for a missing map or scenario under `data_dir`.
ReproductionResult run_reproduction(const ReproductionOptions& opt);

}  // namespace chargenav
