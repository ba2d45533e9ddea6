#pragma once
/// The planner comparison (experiments/planner_comparison.hpp) from the CLI's flags,
/// and figure output. Used by `compare` and `reproduce`.
#include <string>

#include "chargenav/experiments/planner_comparison.hpp"
#include "chargenav/render/figure.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

/// The comparison's options: every planner of kComparedPlanners with the flags on
/// top, the metric policy, and the smoother's options for the planning radius.
ComparisonOptions comparison_options(const PlannerArgs& planner, const MetricPolicy& metrics,
                                     const SmoothArgs& smooth, int reps = 1);

/// Renders `fig` to PNG and SVG: `stem`.png and `stem`.svg.
void render_png_svg(const Figure& fig, const std::string& stem);

}  // namespace chargenav::cli
