#pragma once
/// The simulated world (docs/simulation.md, "World"): the *true* static grid (the map
/// the robot planned on plus the unknown obstacles it does not know about), moving
/// obstacles, and exact collision geometry between the robot's footprint and both.
///
/// Moving obstacles are circles or axis-aligned squares (the shapes the DWA models,
/// local/obstacles.hpp) driven by one of three motions:
/// - bounce: constant velocity, reflected off the true static obstacles and the map
///   edge (per axis: an axis whose move would overlap an obstacle is reversed);
/// - ping_pong: along a waypoint polyline at constant speed, reversing at its ends;
/// - loop: along the closed waypoint polygon at constant speed.
/// Speeds, headings and phases may be drawn from a seed (same seed, same motion).
/// Moving obstacles do not react to the robot or to each other, except pedestrians
/// (MovingKind::pedestrian) when WorldOptions::social_pedestrians is on: they then walk
/// by the social force model (social_force.hpp) toward their waypoints, around each
/// other, the robot, the vehicles and the walls.
///
/// NB: all collision distances here are exact (no lower bounds): they are the
/// reference the episode's collision count and minimum clearance are measured with.
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/obstacles.hpp"
#include "chargenav/robot/footprint.hpp"
#include "chargenav/sim/social_force.hpp"

namespace chargenav {

// ---------------------------------------------------------------------------
// Exact footprint geometry

/// The robot's footprint placed at a pose: a disc or a rotated rectangle (world frame).
struct PlacedFootprint {
  FootprintShape shape = FootprintShape::circle;
  Vec2 center{};
  double radius = 0.0;  ///< circle
  double theta = 0.0;   ///< rectangle heading
  double half_length = 0.0, half_width = 0.0;  ///< rectangle half extents along body x, y
  /// Rectangle corners in world coordinates, counter-clockwise: front-left,
  /// rear-left, rear-right, front-right.
  Vec2 corners[4]{};
  /// Radius of the smallest disc around `center` containing the footprint.
  double bounding_radius() const noexcept;
  /// True when world point p lies in the closed footprint.
  bool contains(Vec2 p) const noexcept;
};

PlacedFootprint place_footprint(const Footprint& f, const Pose2& pose) noexcept;

/// The nearest point of the footprint to world point p (exact; p inside: the nearest
/// point of its boundary, distance 0, the normal pointing out through it).
BorderPoint nearest_footprint_point(const PlacedFootprint& f, Vec2 p) noexcept;

/// Exact Euclidean distance (m) between the footprint and the closed axis-aligned box
/// [lo, hi]; 0 when they touch or overlap.
double footprint_box_distance(const PlacedFootprint& f, Vec2 lo, Vec2 hi) noexcept;

/// Exact distance (m) between the footprint and a moving obstacle's shape at its
/// current position; 0 when they touch or overlap.
double footprint_obstacle_distance(const PlacedFootprint& f, const MovingObstacle& o) noexcept;

/// Exact distance (m), capped at `cap`, between the footprint and the nearest obstacle
/// square of the query's map (and the map edge when the query counts it as blocked);
/// 0 on contact or overlap. Uses ClearanceQuery for the boundary and one scan of the
/// cells under the footprint for an obstacle lying wholly inside it.
double footprint_static_distance(const ClearanceQuery& q, const GridMap& map, const PlacedFootprint& f,
                                 double cap = std::numeric_limits<double>::infinity());

/// How a contact began (docs/simulation.md, "Collisions: active and passive").
struct ContactCause {
  /// The robot's own motion over the step brought it closer to an obstacle it touches.
  bool active = false;
  /// The largest approach by the robot's motion alone (m) over the touched moving obstacles.
  double closing_m = 0.0;
};

/// Classifies the physics step in which a contact began. `before`, `after`: the
/// footprint at the start and the end of the step; `moving_before`, `moving_after`: the
/// moving obstacles then (same order); `static_contact`: the footprint touches a static
/// obstacle (or the map edge) after the step. Active when static_contact (static
/// obstacles do not move, so only the robot closed that gap), or when for some moving
/// obstacle within `contact_tolerance_m` of `after`, the distance from `after` to where
/// the obstacle was before the step is smaller (by more than 1e-9 m) than the distance
/// before the step: the robot moved toward it. Otherwise passive: the robot was at rest,
/// or moving away from or along everything it touches, and an obstacle moved into it.
ContactCause contact_cause(const PlacedFootprint& before, const PlacedFootprint& after, bool static_contact,
                           std::span<const MovingObstacle> moving_before, std::span<const MovingObstacle> moving_after,
                           double contact_tolerance_m) noexcept;

// ---------------------------------------------------------------------------
// Moving obstacles

enum class MotionKind { bounce, ping_pong, loop };
std::string_view to_string(MotionKind k) noexcept;
/// "bounce", "ping_pong", "loop"; throws InvalidInput otherwise.
MotionKind parse_motion_kind(std::string_view s);

/// What a moving obstacle is (docs/scenarios.md, `kind`).
enum class MovingKind {
  /// A car, cart or anything driven: always follows its scripted motion (default).
  vehicle,
  /// A person: a circle that, with WorldOptions::social_pedestrians, walks by the
  /// social force model; otherwise scripted like a vehicle.
  pedestrian,
};
std::string_view to_string(MovingKind k) noexcept;
/// "vehicle", "pedestrian"; throws InvalidInput otherwise.
MovingKind parse_moving_kind(std::string_view s);

/// A moving obstacle as a scenario describes it.
struct MovingObstacleSpec {
  std::string name;  ///< for traces and messages (may be empty)
  ObstacleShape shape = ObstacleShape::circle;
  double size = 0.3;  ///< radius (circle) or half side (square), m
  MotionKind motion = MotionKind::bounce;
  /// Speed (m/s), drawn uniformly from [speed_min, speed_max] per seed (equal = fixed).
  double speed_min = 0.5, speed_max = 0.5;
  // --- bounce ---
  Vec2 position{};  ///< start position (m)
  /// Initial direction of motion (rad); unset = uniform in [0, 2 pi) per seed.
  std::optional<double> heading_rad{};
  // --- ping_pong / loop ---
  std::vector<Vec2> waypoints;  ///< >= 2 points
  /// Start position as a share [0, 1) of the motion's period (ping_pong: out and back);
  /// unset = uniform per seed.
  std::optional<double> phase{};
  /// A train of `train_count` identical shapes following each other along the
  /// waypoints, `train_spacing_m` of arc length apart (a car as three squares).
  int train_count = 1;
  double train_spacing_m = 0.0;
  /// Vehicle (default) or pedestrian. NB: without WorldOptions::social_pedestrians the
  /// kind changes nothing: a pedestrian follows its scripted motion bit for bit.
  MovingKind kind = MovingKind::vehicle;

  /// Throws InvalidInput naming the field (non-finite, negative, too few waypoints, a
  /// square pedestrian...).
  void validate() const;
};

/// Options of the world itself.
struct WorldOptions {
  /// Whether the region beyond the map's edge is a wall (for collisions and bouncing).
  OutsideMap outside = OutsideMap::blocked;
  /// Distances (clearance) are only computed exactly up to this value (m).
  double clearance_cap_m = 5.0;
  /// false (default): every moving obstacle follows its scripted motion (bit-identical
  /// to a world without pedestrians' kinds). true: pedestrians (MovingKind::pedestrian)
  /// walk by the social force model toward their waypoints (ping_pong: the next
  /// waypoint, reversing at the ends; loop: cycling; bounce: along their heading,
  /// mirrored at walls) at the drawn speed as desired speed; vehicles keep their
  /// scripted motion and repel pedestrians like walls of their shape.
  bool social_pedestrians = false;
  /// The model's parameters (used when social_pedestrians is on).
  SocialForceOptions social{};
};

/// The true world. Owns the true grid, its distance field and the moving obstacles.
class World {
 public:
  /// `truth` is the true static grid. The specs are validated; the seed draws every
  /// randomised speed/heading/phase (in spec order). Throws InvalidInput when a bounce
  /// obstacle starts overlapping a static obstacle.
  World(GridMap truth, std::vector<MovingObstacleSpec> specs, std::uint64_t seed, WorldOptions opt = {});
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const GridMap& grid() const noexcept { return grid_; }
  const DistanceField& field() const noexcept { return field_; }
  const ClearanceQuery& query() const noexcept { return query_; }
  const WorldOptions& options() const noexcept { return opt_; }
  double time() const noexcept { return time_; }

  /// Current moving obstacles (true positions and velocities), one per shape
  /// (a train contributes train_count entries).
  std::span<const MovingObstacle> moving() const noexcept { return moving_; }
  /// Index of the spec each entry of moving() comes from.
  std::span<const int> moving_spec() const noexcept { return spec_of_; }
  const std::vector<MovingObstacleSpec>& specs() const noexcept { return specs_; }

  /// Advances the moving obstacles by dt (s); pedestrians (with social_pedestrians)
  /// see no robot. Same as step(dt, nullptr).
  void step(double dt);
  /// Advances the moving obstacles by dt (s). With social_pedestrians, pedestrians are
  /// repelled by `robot` (the robot's footprint at the start of the step; nullptr: no
  /// robot) and move by one semi-implicit Euler step of the social force computed from
  /// the state at the start of the step (vehicles at their positions then).
  /// NB: a pedestrian never overlaps a static obstacle or (blocked edge) leaves the
  /// map: a step's axis whose move would overlap is not taken and that velocity
  /// component is zeroed, so moving() reports its true velocity (displacement / dt).
  void step(double dt, const PlacedFootprint* robot);

  /// Exact distance (m, capped) from the footprint to the static world; 0 on contact.
  double static_distance(const PlacedFootprint& f) const;
  /// A cheap lower bound of static_distance() (from the true field at the centre's
  /// cell, minus half a cell diagonal and the footprint's bounding radius); the
  /// episode skips the exact test when this bound cannot change its result.
  double static_lower_bound(const PlacedFootprint& f) const noexcept;
  /// Exact distance (m, capped) from the footprint to the nearest moving obstacle.
  double moving_distance(const PlacedFootprint& f) const noexcept;
  /// True when the shape of moving obstacle `o` placed at `at` overlaps (with positive
  /// area) a static obstacle or leaves the map (when the edge is blocked).
  bool shape_overlaps_static(const MovingObstacle& o, Vec2 at) const;

 private:
  struct Track {  // per moving() entry
    int spec = 0;
    double speed = 0.0;
    double u = 0.0;  ///< waypoint motions: unfolded arc length
    // --- social pedestrians ---
    bool social = false;
    int target = 0;   ///< index of the waypoint walked toward
    int dir = 1;      ///< ping_pong: +1 forward, -1 back
    Vec2 desired{};   ///< bounce: the desired direction (unit)
  };
  void place_on_path_(std::size_t i);
  /// Social pedestrian i: advances its target when reached and returns e_a.
  Vec2 desired_direction_(std::size_t i);
  void step_social_(double dt, const PlacedFootprint* robot);

  GridMap grid_;
  DistanceField field_;
  ClearanceQuery query_;
  WorldOptions opt_;
  std::vector<MovingObstacleSpec> specs_;
  /// Per spec: cumulative arc length of its waypoints (loop: closed).
  std::vector<std::vector<double>> cum_;
  std::vector<MovingObstacle> moving_;
  std::vector<int> spec_of_;
  std::vector<Track> tracks_;
  bool has_social_ = false;
  std::vector<Vec2> social_velocity_;   ///< scratch: each pedestrian's new velocity
  std::vector<PedestrianState> peds_;   ///< scratch: the social pedestrians' states
  std::vector<std::size_t> ped_index_;  ///< scratch: their moving() indices
  std::vector<BorderPoint> borders_;    ///< scratch
  double time_ = 0.0;
};

}  // namespace chargenav
