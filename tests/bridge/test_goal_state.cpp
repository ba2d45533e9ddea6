// Every transition of the goal state machine (bridge/goal_state.hpp), allowed or not.
#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "chargenav/bridge/goal_state.hpp"

using namespace chargenav;

namespace {

using Event = std::function<void(GoalStateMachine&)>;
struct NamedEvent {
  std::string name;
  Event apply;
};
std::vector<NamedEvent> events() {
  return {{"accept", [](GoalStateMachine& g) { g.accept(); }},
          {"reject", [](GoalStateMachine& g) { g.reject("off the map"); }},
          {"succeed", [](GoalStateMachine& g) { g.succeed(); }},
          {"abort", [](GoalStateMachine& g) { g.abort("no path"); }},
          {"preempt", [](GoalStateMachine& g) { g.preempt(); }}};
}
/// A machine brought to `s` by allowed events.
GoalStateMachine in_state(GoalState s) {
  GoalStateMachine g;
  switch (s) {
    case GoalState::pending: break;
    case GoalState::active: g.accept(); break;
    case GoalState::succeeded: g.accept(); g.succeed(); break;
    case GoalState::aborted: g.accept(); g.abort("no path"); break;
    case GoalState::preempted: g.accept(); g.preempt(); break;
  }
  return g;
}

}  // namespace

TEST(GoalStateMachine, StartsPending) {
  const GoalStateMachine g;
  EXPECT_EQ(g.state(), GoalState::pending);
  EXPECT_FALSE(g.terminal());
  EXPECT_TRUE(g.reason().empty());
}

TEST(GoalStateMachine, EveryStateAndEventAgreesWithTheDiagram) {
  // The diagram of the header: (from, event) -> to; anything else throws and leaves the state.
  struct Edge {
    GoalState from;
    std::string event;
    GoalState to;
  };
  const std::vector<Edge> allowed = {
      {GoalState::pending, "accept", GoalState::active},     {GoalState::pending, "reject", GoalState::aborted},
      {GoalState::pending, "preempt", GoalState::preempted}, {GoalState::active, "succeed", GoalState::succeeded},
      {GoalState::active, "abort", GoalState::aborted},      {GoalState::active, "preempt", GoalState::preempted}};
  int checked = 0;
  for (GoalState from : {GoalState::pending, GoalState::active, GoalState::succeeded, GoalState::aborted,
                         GoalState::preempted}) {
    for (const NamedEvent& e : events()) {
      GoalStateMachine g = in_state(from);
      ASSERT_EQ(g.state(), from);
      const Edge* edge = nullptr;
      for (const Edge& a : allowed)
        if (a.from == from && a.event == e.name) edge = &a;
      if (edge != nullptr) {
        e.apply(g);
        EXPECT_EQ(g.state(), edge->to) << to_string(from) << " " << e.name;
        EXPECT_EQ(g.terminal(), edge->to != GoalState::active);
      } else {
        try {
          e.apply(g);
          ADD_FAILURE() << e.name << " from " << to_string(from) << " was allowed";
        } catch (const std::logic_error& err) {
          const std::string m = err.what();
          EXPECT_NE(m.find(e.name), std::string::npos) << m;
          EXPECT_NE(m.find(to_string(from)), std::string::npos) << m;
        }
        EXPECT_EQ(g.state(), from);
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 25);
}

TEST(GoalStateMachine, AbortAndRejectKeepTheReason) {
  GoalStateMachine a;
  a.accept();
  a.abort("no path to the goal: blocked");
  EXPECT_EQ(a.reason(), "no path to the goal: blocked");
  GoalStateMachine r;
  r.reject("goal (30.000, 2.000) m = cell (30, 2) is outside the 20x20-cell map");
  EXPECT_EQ(r.state(), GoalState::aborted);
  EXPECT_NE(r.reason().find("outside"), std::string::npos);
  GoalStateMachine s = in_state(GoalState::succeeded);
  EXPECT_TRUE(s.reason().empty());
}

TEST(GoalStateMachine, NamesAreActionlibs) {
  EXPECT_EQ(to_string(GoalState::pending), "PENDING");
  EXPECT_EQ(to_string(GoalState::active), "ACTIVE");
  EXPECT_EQ(to_string(GoalState::succeeded), "SUCCEEDED");
  EXPECT_EQ(to_string(GoalState::aborted), "ABORTED");
  EXPECT_EQ(to_string(GoalState::preempted), "PREEMPTED");
}
