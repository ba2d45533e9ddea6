#include "chargenav/sim/social_force.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav {

namespace {

constexpr double kTiny = 1e-12;  ///< below this a length counts as zero (m)

Vec2 unit_or_zero(Vec2 v) noexcept {
  const double n = norm(v);
  return n > kTiny ? v / n : Vec2{};
}

}  // namespace

void SocialForceOptions::validate() const {
  require_positive(relaxation_time_s, "social.relaxation_time_s");
  require_option(std::isfinite(max_speed_factor) && max_speed_factor >= 1.0, "social.max_speed_factor",
                 "a finite number >= 1", max_speed_factor);
  require_non_negative(pedestrian_strength, "social.pedestrian_strength");
  require_positive(pedestrian_range_m, "social.pedestrian_range_m");
  require_non_negative(step_time_s, "social.step_time_s");
  require_non_negative(wall_strength, "social.wall_strength");
  require_positive(wall_range_m, "social.wall_range_m");
  require_non_negative(robot_strength, "social.robot_strength");
  require_positive(robot_range_m, "social.robot_range_m");
  require_option(std::isfinite(fov_half_angle_rad) && fov_half_angle_rad >= 0.0 && fov_half_angle_rad <= std::numbers::pi,
                 "social.fov_half_angle_rad", "an angle in [0, pi] (rad)", fov_half_angle_rad);
  require_option(std::isfinite(fov_outside_weight) && fov_outside_weight >= 0.0 && fov_outside_weight <= 1.0,
                 "social.fov_outside_weight", "a weight in [0, 1]", fov_outside_weight);
  require_positive(wall_search_m, "social.wall_search_m");
  require_positive(waypoint_radius_m, "social.waypoint_radius_m");
  require_non_negative(bounce_turn_m, "social.bounce_turn_m");
}

Vec2 driving_force(Vec2 velocity, Vec2 desired_dir, double desired_speed, const SocialForceOptions& opt) noexcept {
  return (desired_dir * desired_speed - velocity) / opt.relaxation_time_s;
}

double ellipse_semi_minor_axis(Vec2 r_ab, Vec2 step_b) noexcept {
  const double a = norm(r_ab) + norm(r_ab - step_b);
  const double s = norm(step_b);
  // NB: a >= |s| by the triangle inequality; the max absorbs round-off.
  return 0.5 * std::sqrt(std::max(0.0, a * a - s * s));
}

Vec2 pedestrian_repulsion(Vec2 r_ab, Vec2 velocity_b, const SocialForceOptions& opt) noexcept {
  const Vec2 s = velocity_b * opt.step_time_s;
  const double b = ellipse_semi_minor_axis(r_ab, s);
  const double mag = opt.pedestrian_strength / opt.pedestrian_range_m * std::exp(-b / opt.pedestrian_range_m);
  const double nr = norm(r_ab), nq = norm(r_ab - s);
  if (b <= kTiny || nr <= kTiny || nq <= kTiny) return unit_or_zero(r_ab) * mag;
  const Vec2 db = (r_ab / nr + (r_ab - s) / nq) * ((nr + nq) / (4.0 * b));
  return db * mag;
}

Vec2 wall_repulsion(const BorderPoint& p, const SocialForceOptions& opt) noexcept {
  return p.normal * (opt.wall_strength / opt.wall_range_m * std::exp(-p.distance / opt.wall_range_m));
}

Vec2 robot_repulsion(const BorderPoint& p, const SocialForceOptions& opt) noexcept {
  return p.normal * (opt.robot_strength / opt.robot_range_m * std::exp(-p.distance / opt.robot_range_m));
}

double fov_weight(Vec2 desired_dir, Vec2 force, const SocialForceOptions& opt) noexcept {
  const double nf = norm(force);
  if (nf <= 0.0 || norm(desired_dir) <= 0.0) return 1.0;
  return dot(desired_dir, force * -1.0) >= nf * std::cos(opt.fov_half_angle_rad) ? 1.0 : opt.fov_outside_weight;
}

Vec2 cap_speed(Vec2 w, double v_max) noexcept {
  const double n = norm(w);
  return n <= v_max ? w : w * (v_max / n);
}

Vec2 social_force(const PedestrianState& a, const SocialSurroundings& around, const SocialForceOptions& opt) noexcept {
  Vec2 f = driving_force(a.velocity, a.desired_dir, a.desired_speed, opt);
  for (const PedestrianState& b : around.others) {
    const Vec2 fab = pedestrian_repulsion(a.position - b.position, b.velocity, opt);
    f += fab * fov_weight(a.desired_dir, fab, opt);
  }
  if (around.robot) {
    const Vec2 fr = robot_repulsion(*around.robot, opt);
    f += fr * fov_weight(a.desired_dir, fr, opt);
  }
  for (const BorderPoint& p : around.borders) f += wall_repulsion(p, opt);
  return f;
}

Vec2 social_velocity_step(const PedestrianState& a, Vec2 force, double h, const SocialForceOptions& opt) noexcept {
  return cap_speed(a.velocity + force * h, opt.max_speed_factor * a.desired_speed);
}

BorderPoint nearest_box_point(Vec2 p, Vec2 lo, Vec2 hi) noexcept {
  BorderPoint b;
  const Vec2 q{std::clamp(p.x, lo.x, hi.x), std::clamp(p.y, lo.y, hi.y)};
  const Vec2 d = p - q;
  const double n = norm(d);
  if (n > 0.0) {
    b.point = q;
    b.distance = n;
    b.normal = d / n;
    return b;
  }
  // Inside (or on) the box: out through the nearest side.
  const double dl = p.x - lo.x, dr = hi.x - p.x, dd = p.y - lo.y, du = hi.y - p.y;
  const double m = std::min({dl, dr, dd, du});
  if (m == dl) b.point = {lo.x, p.y}, b.normal = {-1.0, 0.0};
  else if (m == dr) b.point = {hi.x, p.y}, b.normal = {1.0, 0.0};
  else if (m == dd) b.point = {p.x, lo.y}, b.normal = {0.0, -1.0};
  else b.point = {p.x, hi.y}, b.normal = {0.0, 1.0};
  b.distance = 0.0;
  return b;
}

BorderPoint nearest_obstacle_point(const MovingObstacle& o, Vec2 p) noexcept {
  if (o.shape == ObstacleShape::square) {
    const Vec2 h{o.size, o.size};
    return nearest_box_point(p, o.position - h, o.position + h);
  }
  BorderPoint b;
  const Vec2 d = p - o.position;
  const double n = norm(d);
  b.normal = n > kTiny ? d / n : Vec2{1.0, 0.0};
  b.point = o.position + b.normal * o.size;
  b.distance = std::max(0.0, n - o.size);
  return b;
}

std::optional<BorderPoint> nearest_static_point(const GridMap& map, const DistanceField& field, OutsideMap outside,
                                                Vec2 p, double search_m) {
  std::optional<BorderPoint> best;
  auto offer = [&](const BorderPoint& b) {
    if (b.distance <= search_m && (!best || b.distance < best->distance)) best = b;
  };
  const double res = map.resolution();
  const Vec2 org = map.origin();
  const Vec2 top{org.x + map.width() * res, org.y + map.height() * res};
  if (outside == OutsideMap::blocked) {
    // The edge as a wall: the nearest of the four sides (from inside), or the nearest
    // point of the map rectangle (from outside: the wall is everything beyond it).
    BorderPoint e;
    if (p.x >= org.x && p.x <= top.x && p.y >= org.y && p.y <= top.y) {
      const double dl = p.x - org.x, dr = top.x - p.x, dd = p.y - org.y, du = top.y - p.y;
      const double m = std::min({dl, dr, dd, du});
      if (m == dl) e.point = {org.x, p.y}, e.normal = {1.0, 0.0};
      else if (m == dr) e.point = {top.x, p.y}, e.normal = {-1.0, 0.0};
      else if (m == dd) e.point = {p.x, org.y}, e.normal = {0.0, 1.0};
      else e.point = {p.x, top.y}, e.normal = {0.0, -1.0};
      e.distance = m;
    } else {
      const BorderPoint in = nearest_box_point(p, org, top);
      e.point = in.point;
      e.normal = in.normal * -1.0;  // back into the map
      e.distance = 0.0;
    }
    offer(e);
  }
  if (!field.has_obstacles()) return best;
  // NB: the nearest obstacle square is within D(c) + half diagonal of p (the field is
  // exact at the centre of p's cell c and the distance is 1-Lipschitz).
  double reach = search_m;
  const Cell c = map.world_to_cell(p);
  if (map.in_bounds(c)) reach = std::min(reach, field.clearance(c) + res * std::numbers::sqrt2 / 2.0);
  if (best) reach = std::min(reach, best->distance);
  const int x0 = std::max(0, static_cast<int>(std::floor((p.x - reach - org.x) / res)));
  const int y0 = std::max(0, static_cast<int>(std::floor((p.y - reach - org.y) / res)));
  const int x1 = std::min(map.width() - 1, static_cast<int>(std::floor((p.x + reach - org.x) / res)));
  const int y1 = std::min(map.height() - 1, static_cast<int>(std::floor((p.y + reach - org.y) / res)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (!map.blocked(Cell{x, y})) continue;
      const Vec2 lo{org.x + x * res, org.y + y * res};
      offer(nearest_box_point(p, lo, lo + Vec2{res, res}));
    }
  return best;
}

}  // namespace chargenav
