#pragma once
/// Pedestrians that react: the social force model of Helbing & Molnar (1995), "Social
/// force model for pedestrian dynamics", Phys. Rev. E 51, 4282 (H&M below), with the
/// defaults of H&M and of Helbing, Farkas & Vicsek (2000), "Simulating dynamical
/// features of escape panic", Nature 407, 487 (HFV below). docs/simulation.md,
/// "Pedestrians that react".
///
/// Each pedestrian a is a disc of radius r_a with position x_a and velocity v_a. Its
/// acceleration (force per unit mass, m/s^2) is
///
///   F_a = (v0_a e_a - v_a) / tau                                  (H&M eq. 2)
///       + sum_b w(e_a, f_ab) f_ab                                 (other pedestrians)
///       + w(e_a, f_aR) f_aR                                       (the robot)
///       + sum_B f_aB                                              (walls, vehicles)
///
/// - e_a: the unit direction toward the pedestrian's current target (waypoint).
/// - f_ab = -grad_{r_ab} V0 exp(-b / sigma), with b the semi-minor axis of the ellipse
///   through x_a with foci x_b and x_b + v_b dt (H&M eq. 3-4):
///   2b = sqrt((|r_ab| + |r_ab - v_b dt|)^2 - |v_b dt|^2), r_ab = x_a - x_b.
///   NB: the elliptical potential (not HFV's circular A exp((r_ab - d_ab)/B)) is the
///   one used everywhere here: it anticipates where b is going, which is what makes two
///   walkers sidestep before they meet.
/// - f_aB = (U0 / R) exp(-|r_aB| / R) n_aB, r_aB from the nearest point of border B
///   to x_a, n_aB its unit direction (H&M eq. 5; the gradient of U0 exp(-|r_aB|/R)).
/// - f_aR: the robot as a stronger, wider agent: (V_R / sigma_R) exp(-d_aR / sigma_R)
///   n_aR from the nearest point of its footprint (people keep more distance from a
///   machine than from each other).
/// - w(e, f) = 1 when the source of f lies within the field of view,
///   e . (-f) >= |f| cos(phi), else c (H&M eq. 7-8): what is behind matters less.
/// - The velocity is capped at v_max = 1.3 v0 (H&M eq. 11-12).
///
/// Every term is a pure function below, so each can be checked by hand; World
/// (world.hpp) applies them per physics sub-step by semi-implicit Euler:
/// v' = cap(v + F h), x' = x + v' h.
#include <numbers>
#include <optional>
#include <span>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/obstacles.hpp"

namespace chargenav {

/// The model's parameters. Defaults from H&M (1995) Table/text and HFV (2000).
struct SocialForceOptions {
  /// tau (s): how fast a pedestrian returns to its desired velocity. H&M: 0.5 s
  /// (HFV: 0.5 s too).
  double relaxation_time_s = 0.5;
  /// v_max / v0: the largest speed as a multiple of the desired speed. H&M: 1.3.
  double max_speed_factor = 1.3;
  /// V0 (m^2/s^2): strength of the pedestrian-pedestrian potential. H&M: 2.1.
  double pedestrian_strength = 2.1;
  /// sigma (m): its range. H&M: 0.3 m.
  double pedestrian_range_m = 0.3;
  /// dt (s) of the ellipse: how far ahead another walker's step is anticipated. H&M: 2 s.
  double step_time_s = 2.0;
  /// U0 (m^2/s^2): strength of a wall's (border's) potential. H&M: 10.
  double wall_strength = 10.0;
  /// R (m): its range. H&M: 0.2 m.
  double wall_range_m = 0.2;
  /// V_R (m^2/s^2): strength of the robot's potential. Not in H&M: twice V0, so the
  /// robot pushes harder than a person (chargenav's choice).
  double robot_strength = 4.2;
  /// sigma_R (m): its range, twice sigma: people keep about twice the distance from a
  /// machine (chargenav's choice).
  double robot_range_m = 0.6;
  /// phi (rad): half the field of view. H&M: 2 phi = 200 degrees.
  double fov_half_angle_rad = 100.0 * std::numbers::pi / 180.0;
  /// c: weight of a force whose source lies outside the field of view. H&M: 0.5.
  double fov_outside_weight = 0.5;
  /// Walls farther than this from a pedestrian's centre (m) are ignored (at the
  /// default R the force there is (U0/R) e^-7.5 ~ 0.03 m/s^2).
  double wall_search_m = 1.5;
  /// A waypoint counts as reached within this distance of the pedestrian's centre (m):
  /// a walker rounds a corner instead of pressing into it.
  double waypoint_radius_m = 0.5;
  /// Bounce pedestrians: the desired direction is mirrored at a wall (its component
  /// along the wall's normal reversed) when the pedestrian's body comes this close to
  /// it while heading into it (m). Without this they would stop where the wall's push
  /// balances the driving term and stand there for ever.
  double bounce_turn_m = 0.4;

  /// Throws InvalidInput naming the field ("social.<field>").
  void validate() const;
};

/// The nearest point of a border to a pedestrian's centre: `distance` = |x - point|
/// (0 when x is inside the border) and `normal`, the unit vector from the border
/// toward x (away from the border's inside when x is inside).
struct BorderPoint {
  Vec2 point{};
  Vec2 normal{};
  double distance = 0.0;
};

/// Driving term (H&M eq. 2): (v0 e - v) / tau. `e` must be a unit vector or zero
/// (no target: the pedestrian just slows down).
Vec2 driving_force(Vec2 velocity, Vec2 desired_dir, double desired_speed, const SocialForceOptions& opt) noexcept;

/// b of H&M eq. 4: 2b = sqrt((|r| + |r - s|)^2 - |s|^2), r = x_a - x_b, s = v_b dt.
double ellipse_semi_minor_axis(Vec2 r_ab, Vec2 step_b) noexcept;

/// Repulsion of pedestrian a by pedestrian b (H&M eq. 3-4): -grad_r V0 exp(-b/sigma),
/// = (V0/sigma) exp(-b/sigma) db/dr with
/// db/dr = (|r| + |r - s|) / (4 b) (r/|r| + (r - s)/|r - s|), r = x_a - x_b,
/// s = v_b dt. NB: on the degenerate ellipse (b = 0: x_a on the segment from x_b to
/// x_b + s, where the gradient's direction is undefined) and for coincident points
/// it returns (V0/sigma) r/|r| (zero for r = 0).
Vec2 pedestrian_repulsion(Vec2 r_ab, Vec2 velocity_b, const SocialForceOptions& opt) noexcept;

/// Repulsion by a border (H&M eq. 5): (U0/R) exp(-d/R) n.
Vec2 wall_repulsion(const BorderPoint& p, const SocialForceOptions& opt) noexcept;

/// Repulsion by the robot: (V_R/sigma_R) exp(-d/sigma_R) n from the nearest point of
/// its footprint.
Vec2 robot_repulsion(const BorderPoint& p, const SocialForceOptions& opt) noexcept;

/// Field-of-view weight (H&M eq. 8): 1 when e . (-f) >= |f| cos(phi) (the source of f
/// is within the field of view around e), else c. 1 for f = 0 or e = 0.
double fov_weight(Vec2 desired_dir, Vec2 force, const SocialForceOptions& opt) noexcept;

/// H&M eq. 12: w when |w| <= v_max, else w v_max / |w|.
Vec2 cap_speed(Vec2 w, double v_max) noexcept;

/// The state of one pedestrian as the force sees it.
struct PedestrianState {
  Vec2 position{};
  Vec2 velocity{};
  /// Unit direction toward the target, or zero.
  Vec2 desired_dir{};
  double desired_speed = 0.0;
};

/// What acts on a pedestrian besides its own goal.
struct SocialSurroundings {
  /// The other pedestrians (not the one the force is for).
  std::span<const PedestrianState> others{};
  /// Nearest points of the borders: the static world and each vehicle (no
  /// field-of-view weight: a wall repels whatever way one faces).
  std::span<const BorderPoint> borders{};
  /// Nearest point of the robot's footprint, if there is a robot.
  std::optional<BorderPoint> robot{};
};

/// The total acceleration (m/s^2) of pedestrian `a` (H&M eq. 9 without attraction and
/// fluctuation): driving + weighted pedestrian and robot repulsions + borders.
Vec2 social_force(const PedestrianState& a, const SocialSurroundings& around, const SocialForceOptions& opt) noexcept;

/// One semi-implicit Euler step of length h (s): v' = cap(v + F h, max_speed_factor *
/// v0); returns v' (the position update x + v' h is the caller's, which keeps the
/// pedestrian out of static obstacles).
Vec2 social_velocity_step(const PedestrianState& a, Vec2 force, double h, const SocialForceOptions& opt) noexcept;

/// Nearest point of the closed box [lo, hi] to p (p inside: the nearest point of its
/// boundary, with the normal pointing out through it and distance 0).
BorderPoint nearest_box_point(Vec2 p, Vec2 lo, Vec2 hi) noexcept;

/// Nearest point of a moving obstacle's shape (circle or axis-aligned square) to p.
BorderPoint nearest_obstacle_point(const MovingObstacle& o, Vec2 p) noexcept;

/// Nearest point to p of the static world: the obstacle cells' squares within
/// `search_m` of p (exact: clamp of p onto each candidate square), and the map edge
/// when `outside` is blocked. The cells scanned are those within
/// min(search_m, D(c) + half a cell diagonal) of p, D the field's exact clearance of
/// p's cell c, which holds the nearest obstacle square. Nothing within search_m:
/// nullopt.
std::optional<BorderPoint> nearest_static_point(const GridMap& map, const DistanceField& field, OutsideMap outside,
                                                Vec2 p, double search_m);

}  // namespace chargenav
