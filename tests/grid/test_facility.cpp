// The parking-facility generator (grid/facility.hpp): determinism, sizes, the same
// geometry at 0.2 / 0.1 / 0.05 m, clear start and goal, the layout's invariants, the
// unknown band through the ROS writer, and option errors.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "grid_test_util.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/grid/facility.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/map_io.hpp"

using namespace chargenav;
namespace fs = std::filesystem;

namespace {

using test::TempDir;

std::string read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

Facility make(double res, std::uint64_t seed = 1) {
  FacilityOptions o;
  o.resolution_m = res;
  o.seed = seed;
  return generate_parking_facility(o);
}

bool overlaps(const AxisRect& a, const AxisRect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

/// Expects `fn` to throw InvalidInput whose message contains `field`.
template <class Fn>
void expect_invalid(Fn fn, const std::string& field) {
  try {
    fn();
    ADD_FAILURE() << "no InvalidInput for " << field;
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Facility, SameSeedGivesTheSameBytesAndAnotherSeedAnotherFacility) {
  TempDir d("chargenav_facility");
  const Facility a = make(0.1, 5), b = make(0.1, 5), c = make(0.1, 6);
  for (const char* sub : {"a", "b", "c"}) fs::create_directory(d.path() / sub);
  const auto file = [&](const char* sub, const char* name) { return d.path() / sub / name; };
  write_ros_map(file("a", "f.yaml").string(), a.grid, a.unknown);
  write_ros_map(file("b", "f.yaml").string(), b.grid, b.unknown);
  write_ros_map(file("c", "f.yaml").string(), c.grid, c.unknown);
  EXPECT_EQ(read_bytes(file("a", "f.pgm")), read_bytes(file("b", "f.pgm")));
  EXPECT_EQ(read_bytes(file("a", "f.yaml")), read_bytes(file("b", "f.yaml")));
  EXPECT_NE(read_bytes(file("a", "f.pgm")), read_bytes(file("c", "f.pgm")));
  EXPECT_EQ(a.cars, b.cars);
  EXPECT_NE(a.cars, c.cars);
  EXPECT_EQ(a.goal.x, b.goal.x);
  EXPECT_EQ(a.goal.y, b.goal.y);
}

TEST(Facility, SizesFollowTheResolution) {
  for (const auto& [res, w, h] : {std::tuple{0.05, 2000, 1200}, std::tuple{0.1, 1000, 600}, std::tuple{0.2, 500, 300}}) {
    const Facility f = make(res);
    EXPECT_EQ(f.grid.width(), w) << res;
    EXPECT_EQ(f.grid.height(), h) << res;
    EXPECT_EQ(f.grid.resolution(), res);
    EXPECT_EQ(f.unknown.size(), f.grid.cell_count());
  }
  FacilityOptions o;
  o.width_m = 120.0;
  o.height_m = 80.0;
  o.bay_rows = 8;
  o.resolution_m = 0.2;
  const Facility f = generate_parking_facility(o);
  EXPECT_EQ(f.grid.width(), 600);
  EXPECT_EQ(f.grid.height(), 400);
  EXPECT_EQ(f.aisles.size(), 4u + 2u);
}

TEST(Facility, StartAndGoalAreFreeWithHalfAMetreOfClearance) {
  for (const double res : {0.2, 0.1, 0.05}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const Facility f = make(res, seed);
      const DistanceField df = DistanceField::compute(f.grid);
      for (const Pose2& p : {f.start, f.goal}) {
        const Cell c = f.grid.world_to_cell(p.position());
        ASSERT_TRUE(f.grid.in_bounds(c));
        EXPECT_TRUE(f.grid.is_free(c)) << res << " seed " << seed;
        EXPECT_GE(df.clearance(c), 0.5) << res << " seed " << seed << " at " << p.x << "," << p.y;
      }
    }
  }
}

TEST(Facility, TheGeometryIsTheSameAtTwoTenthsATenthAndAFiftiethOfAMetre) {
  const Facility f20 = make(0.2), f10 = make(0.1), f05 = make(0.05);
  // The same layout, start and goal.
  for (const Facility* f : {&f10, &f05}) {
    EXPECT_EQ(f->cars, f20.cars);
    EXPECT_EQ(f->pillars, f20.pillars);
    EXPECT_EQ(f->walls, f20.walls);
    EXPECT_EQ(f->goal_bay, f20.goal_bay);
    EXPECT_EQ(f->start.x, f20.start.x);
    EXPECT_EQ(f->start.y, f20.start.y);
    EXPECT_EQ(f->goal.x, f20.goal.x);
    EXPECT_EQ(f->goal.y, f20.goal.y);
    EXPECT_EQ(f->goal.theta, f20.goal.theta);
  }
  // Obstacle area fractions agree (exactly, by the lattice; allow round-off).
  EXPECT_NEAR(f10.grid.obstacle_ratio(), f20.grid.obstacle_ratio(), 1e-12);
  EXPECT_NEAR(f05.grid.obstacle_ratio(), f20.grid.obstacle_ratio(), 1e-12);
  // Stronger: the fine grids are the 0.2 m grid with every cell split 2x2 / 4x4.
  for (const auto& [fine, k] : {std::pair{&f10, 2}, std::pair{&f05, 4}}) {
    long long mismatches = 0;
    for (int y = 0; y < fine->grid.height(); ++y)
      for (int x = 0; x < fine->grid.width(); ++x) {
        mismatches += fine->grid.blocked({x, y}) != f20.grid.blocked({x / k, y / k});
        const std::size_t i = static_cast<std::size_t>(y) * fine->grid.width() + x;
        const std::size_t j = static_cast<std::size_t>(y / k) * f20.grid.width() + x / k;
        mismatches += fine->unknown[i] != f20.unknown[j];
      }
    EXPECT_EQ(mismatches, 0) << "factor " << k;
  }
  // Every pillar and car rectangle is fully covered at each resolution.
  for (const Facility* f : {&f20, &f10, &f05}) {
    for (const auto* list : {&f->pillars, &f->cars, &f->walls}) {
      for (const AxisRect& r : *list) {
        const CellRange cr = cells_overlapping(f->grid, r);
        ASSERT_FALSE(cr.empty());
        const double res = f->grid.resolution();
        EXPECT_NEAR((cr.x1 - cr.x0 + 1) * res, r.width(), 1e-9);
        EXPECT_NEAR((cr.y1 - cr.y0 + 1) * res, r.height(), 1e-9);
        for (int y = cr.y0; y <= cr.y1; ++y)
          for (int x = cr.x0; x <= cr.x1; ++x) ASSERT_TRUE(f->grid.blocked({x, y}));
      }
    }
  }
}

TEST(Facility, OffLatticeResolutionsAreConservative) {
  FacilityOptions o;
  o.width_m = 99.0;
  o.height_m = 60.0;
  o.resolution_m = 0.15;
  const Facility f = generate_parking_facility(o);
  EXPECT_EQ(f.grid.width(), 660);
  EXPECT_EQ(f.grid.height(), 400);
  // Every cell that overlaps an obstacle is blocked (so the blocked area >= the real one).
  double area = 0.0;
  for (const auto* list : {&f.pillars, &f.cars})
    for (const AxisRect& r : *list) {
      area += r.area();
      const CellRange cr = cells_overlapping(f.grid, r);
      for (int y = cr.y0; y <= cr.y1; ++y)
        for (int x = cr.x0; x <= cr.x1; ++x) ASSERT_TRUE(f.grid.blocked({x, y}));
      // The range covers the rectangle.
      EXPECT_LE(cr.x0 * 0.15, r.x0 + 1e-9);
      EXPECT_GE((cr.x1 + 1) * 0.15, r.x1 - 1e-9);
    }
  EXPECT_GT(area, 0.0);
}

TEST(Facility, LayoutInvariants) {
  const Facility f = make(0.2, 4);
  const FacilityOptions& o = f.options;
  ASSERT_EQ(f.bays.size(), 180u);
  EXPECT_EQ(f.aisles.size(), 3u + 2u);
  for (const FacilityAisle& a : f.aisles) {
    EXPECT_GE(a.cross ? a.area.width() : a.area.height(), 5.0);
    ASSERT_EQ(a.centre_line.size(), 2u);
    for (const Vec2& p : a.centre_line) EXPECT_TRUE(a.area.contains(p));
  }
  int parked = 0;
  for (const FacilityBay& b : f.bays) {
    EXPECT_NEAR(b.area.width(), 2.5, 1e-9);
    EXPECT_NEAR(b.area.height(), 5.0, 1e-9);
    if (b.car < 0) continue;
    ++parked;
    const AxisRect& c = f.cars[static_cast<std::size_t>(b.car)];
    EXPECT_NEAR(c.width(), 1.8, 1e-9);
    EXPECT_NEAR(c.height(), 4.4, 1e-9);
    EXPECT_GE(c.x0, b.area.x0 + 0.05);  // inside its bay, with a gap
    EXPECT_LE(c.x1, b.area.x1 - 0.05);
    EXPECT_GE(c.y0, b.area.y0 + 0.05);
    EXPECT_LE(c.y1, b.area.y1 - 0.05);
    for (const AxisRect& p : f.pillars) EXPECT_FALSE(overlaps(c, p));
  }
  EXPECT_EQ(parked, static_cast<int>(f.cars.size()));
  EXPECT_NEAR(static_cast<double>(parked) / 180.0, o.fill_ratio, 0.1);
  EXPECT_EQ(f.pillars.size(), 6u * 11u);
  for (const AxisRect& p : f.pillars) {
    EXPECT_NEAR(p.width(), 0.6, 1e-9);
    EXPECT_NEAR(p.height(), 0.6, 1e-9);
  }
  // The goal: in the free bay next to the target car, facing its charging port from
  // charge_gap_m + the robot's half length.
  const FacilityBay& gb = f.bays[static_cast<std::size_t>(f.goal_bay)];
  EXPECT_EQ(gb.car, -1);
  EXPECT_TRUE(gb.area.contains(f.goal.position()));
  ASSERT_GE(f.target_car, 0);
  const AxisRect& tc = f.cars[static_cast<std::size_t>(f.target_car)];
  const Vec2 heading{std::cos(f.goal.theta), std::sin(f.goal.theta)};
  const Vec2 to_port = f.charging_port - f.goal.position();
  EXPECT_NEAR(std::abs(to_port.x), o.charge_gap_m + o.robot_half_length_m, 0.03);
  EXPECT_NEAR(to_port.y, 0.0, 0.03);
  EXPECT_GT(dot(heading, to_port), 0.0);  // facing the car
  EXPECT_TRUE(f.charging_port.x == tc.x0 || f.charging_port.x == tc.x1);
  // The start is inside the building, in the entrance's aisle, heading in.
  EXPECT_TRUE(f.aisles[0].area.contains(f.start.position()));
  EXPECT_EQ(f.start.theta, 0.0);
}

TEST(Facility, UnknownOutsideTheWallsRoundTripsThroughTheRosWriter) {
  TempDir d("chargenav_facility");
  const Facility f = make(0.2, 2);
  const std::string yaml = (d.path() / "f.yaml").string();
  write_ros_map(yaml, f.grid, f.unknown);
  const std::string pgm = read_bytes(d.path() / "f.pgm");
  EXPECT_NE(pgm.find(static_cast<char>(205)), std::string::npos);
  EXPECT_EQ(load_ros_map(yaml).grid, f.grid);  // unknown read as blocked
  MapLoadOptions free_unknown;
  free_unknown.unknown = UnknownCells::free;
  const GridMap g = load_ros_map(yaml, free_unknown).grid;
  // Outside the building: unknown (free when read so); the ramp free; the walls blocked.
  EXPECT_TRUE(f.unknown[0]);
  EXPECT_TRUE(g.is_free({0, 0}));
  EXPECT_TRUE(f.grid.blocked({0, 0}));
  const AxisRect& ramp = f.entrance_gaps.at(0);
  const Cell rc = f.grid.world_to_cell(ramp.center());
  EXPECT_TRUE(f.grid.is_free(rc));
  EXPECT_TRUE(f.grid.is_free(f.grid.world_to_cell({0.1, ramp.center().y})));  // the ramp reaches the map edge
  const Cell wc = f.grid.world_to_cell({f.building.x0 + 0.1, f.building.y0 + 0.1});
  EXPECT_TRUE(g.blocked(wc));
  long long unknown_cells = 0;
  for (const auto u : f.unknown) unknown_cells += u;
  // The 1 m band round the 98 x 58 m building, less the ramp through it, in 0.04 m^2 cells.
  EXPECT_NEAR(static_cast<double>(unknown_cells), (6000.0 - 98.0 * 58.0 - ramp.height() * 1.0) / 0.04, 0.5);
  // A wrong-sized unknown mask is refused.
  EXPECT_THROW(write_ros_map(yaml, f.grid, std::vector<std::uint8_t>(3, 0)), InvalidInput);
}

TEST(Facility, BadOptionsNameTheField) {
  const auto gen = [](auto set) {
    return [set] {
      FacilityOptions o;
      set(o);
      generate_parking_facility(o);
    };
  };
  expect_invalid(gen([](FacilityOptions& o) { o.bay_rows = 3; }), "bay_rows");
  expect_invalid(gen([](FacilityOptions& o) { o.lane_width_m = 4.0; }), "lane_width_m");
  expect_invalid(gen([](FacilityOptions& o) { o.resolution_m = -0.1; }), "resolution_m");
  expect_invalid(gen([](FacilityOptions& o) { o.resolution_m = 0.3; }), "width_m");  // 100 / 0.3 cells
  expect_invalid(gen([](FacilityOptions& o) { o.height_m = 30.0; }), "height_m");   // 6 rows do not fit
  expect_invalid(gen([](FacilityOptions& o) { o.width_m = 20.0; }), "width_m");
  expect_invalid(gen([](FacilityOptions& o) { o.fill_ratio = 1.5; }), "fill_ratio");
  expect_invalid(gen([](FacilityOptions& o) { o.car_length_m = 4.9; }), "car_length_m");
  expect_invalid(gen([](FacilityOptions& o) { o.entrances = {}; }), "entrances");
  expect_invalid(gen([](FacilityOptions& o) { o.entrances = {{FacilitySide::east, 3, 0.0}}; }), "entrances[0].aisle");
  expect_invalid(gen([](FacilityOptions& o) { o.bays_per_group = 1; }), "bays_per_group");
  expect_invalid([] { parse_facility_side("north"); }, "west");
}

TEST(Facility, FullCarParkStillHasItsChargingBay) {
  FacilityOptions o;
  o.resolution_m = 0.2;
  o.fill_ratio = 1.0;
  o.entrances = {{FacilitySide::east, 2, 4.0}, {FacilitySide::west, 0, 0.0}};
  const Facility f = generate_parking_facility(o);
  EXPECT_EQ(f.cars.size(), f.bays.size() - 1);
  EXPECT_EQ(f.bays[static_cast<std::size_t>(f.goal_bay)].car, -1);
  EXPECT_EQ(f.entrance_gaps.size(), 2u);
  EXPECT_NEAR(f.entrance_gaps[0].height(), 4.0, 1e-9);
  EXPECT_NEAR(f.start.theta, std::acos(-1.0), 1e-12);  // from the east entrance, heading west
  EXPECT_TRUE(f.aisles[2].area.contains(f.start.position()));
}
