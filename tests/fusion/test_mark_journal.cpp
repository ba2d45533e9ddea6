// ControlStep::mark_changes, the journal of the known map's scan marks that a trace
// records (JSON `marks`) and the viewer draws: replayed from none it equals the known
// map's marks after every step, start()'s marks included, through marking, beam
// clearing and the marks a box leaves when it is moved away.
#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/robot/motion.hpp"
#include "../perception/scan_test_util.hpp"

namespace chargenav {
namespace {

/// A 10 x 6 m room of 0.1 m cells, empty (its edge is the wall).
GridMap room() { return GridMap(100, 60, 0.1); }

void block(GridMap& g, int x0, int y0, int x1, int y1, bool on) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) g.set_blocked(Cell{x, y}, on);
}

std::set<std::pair<int, int>> marks_of(const KnownMap& km) {
  std::set<std::pair<int, int>> out;
  for (int y = 0; y < km.grid().height(); ++y)
    for (int x = 0; x < km.grid().width(); ++x)
      if (km.scan_marked(Cell{x, y})) out.insert({x, y});
  return out;
}

TEST(MarkJournal, ReplayedItEqualsTheKnownMapsMarksAfterEveryStep) {
  const GridMap map = room();
  GridMap world = map;
  block(world, 50, 28, 54, 32, true);  // a box the map does not have, ahead of the robot
  FusionOptions opt = fusion_preset(Preset::improved, 0.1);
  FusedController ctl(default_mecanum_robot(), opt, map, ControllerGoal{Pose2{8.5, 3.0, 0.0}, false, 0.3},
                      {.control_period_s = 0.1});
  Pose2 truth{1.5, 3.0, 0.0};
  Twist2 twist{};
  LaserScan s = test::grid_scan(world, truth, 0.0);
  Perception p;
  p.scan = &s;
  ASSERT_TRUE(ctl.start(0.0, truth, p));
  std::set<std::pair<int, int>> replay;
  int marked = 0, cleared = 0;
  for (int k = 1; k <= 60; ++k) {
    const double t = 0.1 * k;
    if (k == 30) {  // the box is carried off: its marks are cleared by the beams
      block(world, 50, 28, 54, 32, false);
      block(world, 70, 45, 74, 49, true);
    }
    s = test::grid_scan(world, truth, t);
    const ControlStep st = ctl.step(t, truth, twist, p);
    for (const MarkChange& m : st.mark_changes) {
      if (m.marked) {
        EXPECT_TRUE(replay.insert({m.cell.x, m.cell.y}).second) << "marked twice without a clear at step " << k;
        ++marked;
      } else {
        EXPECT_EQ(replay.erase({m.cell.x, m.cell.y}), 1u) << "cleared a cell not marked at step " << k;
        ++cleared;
      }
    }
    ASSERT_EQ(replay, marks_of(ctl.known_map())) << "after step " << k;
    twist = st.command;
    truth = integrate_twist(truth, twist, 0.1);
  }
  EXPECT_GT(marked, 10) << "the box was never marked: the check above saw nothing";
  EXPECT_GT(cleared, 5) << "no mark was cleared: the check above saw only marking";
}

TEST(MarkJournal, TheIdealSensorJournalsNothing) {
  const GridMap map = room();
  FusedController ctl(default_mecanum_robot(), fusion_preset(Preset::improved, 0.1), map,
                      ControllerGoal{Pose2{8.5, 3.0, 0.0}, false, 0.3}, {.control_period_s = 0.1});
  const std::vector<Cell> cells{Cell{50, 30}, Cell{51, 30}};
  Perception p{cells, {}};
  ASSERT_TRUE(ctl.start(0.0, Pose2{1.5, 3.0, 0.0}, p));
  const ControlStep st = ctl.step(0.1, Pose2{1.5, 3.0, 0.0}, Twist2{}, p);
  EXPECT_TRUE(st.mark_changes.empty());
  EXPECT_TRUE(ctl.known_map().grid().blocked(Cell{50, 30})) << "the sensed cells are in the map, as truth";
}

}  // namespace
}  // namespace chargenav
