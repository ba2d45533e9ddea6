#include "chargenav/fusion/checkers.hpp"

#include <cmath>

#include "chargenav/core/options.hpp"

namespace chargenav {

void ControllerGoal::validate() const {
  require_finite(pose.x, "goal.pose.x");
  require_finite(pose.y, "goal.pose.y");
  require_finite(pose.theta, "goal.pose.theta");
  require_positive(tolerance_m, "goal.tolerance_m");
  require_positive(heading_tolerance_rad, "goal.heading_tolerance_rad");
}

GoalChecker::GoalChecker(const ControllerGoal& goal) : goal_(goal) { goal_.validate(); }

double GoalChecker::heading_error(const Pose2& p) const noexcept {
  return std::abs(wrap_angle(p.theta - goal_.pose.theta));
}

bool GoalChecker::reached(const Pose2& p) const noexcept {
  // NB: the position within tolerance and, if the goal has a heading, the heading too.
  return distance(p.position(), goal_.pose.position()) <= goal_.tolerance_m &&
         (!goal_.heading || heading_error(p) <= goal_.heading_tolerance_rad);
}

}  // namespace chargenav
