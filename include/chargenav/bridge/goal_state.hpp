#pragma once
/// The life of one navigation goal, as actionlib's server side sees it (docs/ros.md):
///
///   pending --accept--> active --succeed--> succeeded
///      |                  |----abort(reason)--> aborted
///      |                  |----preempt--------> preempted   (a new goal, or a cancel)
///      |--reject(reason)--> aborted                          (never started: off the map...)
///      |--preempt---------> preempted                        (cancelled before it started)
///
/// Terminal states (succeeded, aborted, preempted) accept nothing more. A transition that
/// the diagram does not have is a programming error: std::logic_error naming the state
/// and the event. Middleware-free: the ROS node maps the states to actionlib's
/// setAccepted/setSucceeded/setAborted/setPreempted.
#include <string>
#include <string_view>

namespace chargenav {

enum class GoalState { pending, active, succeeded, aborted, preempted };
/// "PENDING", "ACTIVE", "SUCCEEDED", "ABORTED", "PREEMPTED" (actionlib's spelling).
std::string_view to_string(GoalState s) noexcept;

class GoalStateMachine {
 public:
  GoalState state() const noexcept { return state_; }
  bool terminal() const noexcept {
    return state_ == GoalState::succeeded || state_ == GoalState::aborted || state_ == GoalState::preempted;
  }
  /// Why the goal was aborted (reject() or abort()); empty otherwise.
  const std::string& reason() const noexcept { return reason_; }

  void accept();                          ///< pending -> active
  void reject(std::string reason);        ///< pending -> aborted
  void succeed();                         ///< active -> succeeded
  void abort(std::string reason);         ///< active -> aborted
  void preempt();                         ///< pending or active -> preempted

 private:
  void require_(bool ok, std::string_view event) const;
  GoalState state_ = GoalState::pending;
  std::string reason_;
};

}  // namespace chargenav
