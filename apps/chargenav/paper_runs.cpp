#include "paper_runs.hpp"

namespace chargenav::cli {

ComparisonOptions comparison_options(const PlannerArgs& planner, const MetricPolicy& metrics,
                                     const SmoothArgs& smooth, int reps) {
  ComparisonOptions o;
  for (const PlannerKind kind : kComparedPlanners) o.planners.push_back(planner.options_for(kind));
  o.metrics = metrics;
  o.smooth = smooth.options_for_radius(metrics.clearance_radius_m);
  o.reps = reps;
  return o;
}

void render_png_svg(const Figure& fig, const std::string& stem) {
  render_figure(fig, stem + ".png");
  render_figure(fig, stem + ".svg");
}

}  // namespace chargenav::cli
