#include "chargenav/bridge/goal_state.hpp"

#include <stdexcept>

namespace chargenav {

std::string_view to_string(GoalState s) noexcept {
  switch (s) {
    case GoalState::pending: return "PENDING";
    case GoalState::active: return "ACTIVE";
    case GoalState::succeeded: return "SUCCEEDED";
    case GoalState::aborted: return "ABORTED";
    case GoalState::preempted: return "PREEMPTED";
  }
  return "?";
}

void GoalStateMachine::require_(bool ok, std::string_view event) const {
  if (!ok)
    throw std::logic_error("goal state machine: no transition '" + std::string(event) + "' from " +
                           std::string(to_string(state_)));
}

void GoalStateMachine::accept() {
  require_(state_ == GoalState::pending, "accept");
  state_ = GoalState::active;
}

void GoalStateMachine::reject(std::string reason) {
  require_(state_ == GoalState::pending, "reject");
  state_ = GoalState::aborted;
  reason_ = std::move(reason);
}

void GoalStateMachine::succeed() {
  require_(state_ == GoalState::active, "succeed");
  state_ = GoalState::succeeded;
}

void GoalStateMachine::abort(std::string reason) {
  require_(state_ == GoalState::active, "abort");
  state_ = GoalState::aborted;
  reason_ = std::move(reason);
}

void GoalStateMachine::preempt() {
  require_(state_ == GoalState::pending || state_ == GoalState::active, "preempt");
  state_ = GoalState::preempted;
}

}  // namespace chargenav
