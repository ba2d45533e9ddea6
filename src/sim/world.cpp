#include "chargenav/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/core/random.hpp"

namespace chargenav {

namespace {

constexpr double kOverlapTol = 1e-9;  ///< intervals must overlap by more than this (m)

bool finite(Vec2 p) noexcept { return std::isfinite(p.x) && std::isfinite(p.y); }

/// Point at arc length s (clamped) along the polyline pts with cumulative lengths cum;
/// `closed` adds the segment from the last point back to the first. Also returns the
/// unit direction of the segment s lies on.
Vec2 polyline_at(std::span<const Vec2> pts, std::span<const double> cum, bool closed, double s, Vec2& dir) {
  const std::size_t n_seg = closed ? pts.size() : pts.size() - 1;
  s = std::clamp(s, 0.0, cum[n_seg]);
  // First segment whose end arc length is >= s.
  std::size_t i = static_cast<std::size_t>(std::lower_bound(cum.begin() + 1, cum.begin() + static_cast<long>(n_seg) + 1, s) -
                                           (cum.begin() + 1));
  i = std::min(i, n_seg - 1);
  // Skip zero-length segments for the direction.
  const Vec2 a = pts[i];
  const Vec2 b = pts[(i + 1) % pts.size()];
  const double len = cum[i + 1] - cum[i];
  if (len > 0.0) {
    dir = (b - a) / len;
    return a + dir * (s - cum[i]);
  }
  dir = {0.0, 0.0};
  return a;
}

}  // namespace

// ---------------------------------------------------------------------------
// Footprint geometry

PlacedFootprint place_footprint(const Footprint& f, const Pose2& pose) noexcept {
  PlacedFootprint p;
  p.shape = f.shape;
  p.center = pose.position();
  p.theta = pose.theta;
  if (f.shape == FootprintShape::circle) {
    p.radius = f.radius_m;
    return p;
  }
  p.half_length = 0.5 * f.length_m;
  p.half_width = 0.5 * f.width_m;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Vec2 ax{c * p.half_length, s * p.half_length};   // body x
  const Vec2 ay{-s * p.half_width, c * p.half_width};    // body y
  p.corners[0] = p.center + ax + ay;  // front-left
  p.corners[1] = p.center - ax + ay;  // rear-left
  p.corners[2] = p.center - ax - ay;  // rear-right
  p.corners[3] = p.center + ax - ay;  // front-right
  return p;
}

double PlacedFootprint::bounding_radius() const noexcept {
  return shape == FootprintShape::circle ? radius : std::hypot(half_length, half_width);
}

bool PlacedFootprint::contains(Vec2 p) const noexcept {
  const Vec2 d = p - center;
  if (shape == FootprintShape::circle) return norm(d) <= radius;
  const double c = std::cos(theta), s = std::sin(theta);
  const double bx = d.x * c + d.y * s;
  const double by = -d.x * s + d.y * c;
  return std::abs(bx) <= half_length && std::abs(by) <= half_width;
}

BorderPoint nearest_footprint_point(const PlacedFootprint& f, Vec2 p) noexcept {
  if (f.shape == FootprintShape::circle) {
    MovingObstacle disc;
    disc.shape = ObstacleShape::circle;
    disc.position = f.center;
    disc.size = f.radius;
    return nearest_obstacle_point(disc, p);
  }
  // In the body frame the rectangle is the box [-hl, hl] x [-hw, hw].
  const double c = std::cos(f.theta), s = std::sin(f.theta);
  const Vec2 d = p - f.center;
  const Vec2 body{d.x * c + d.y * s, -d.x * s + d.y * c};
  const BorderPoint b = nearest_box_point(body, Vec2{-f.half_length, -f.half_width}, Vec2{f.half_length, f.half_width});
  auto to_world = [&](Vec2 v) { return Vec2{v.x * c - v.y * s, v.x * s + v.y * c}; };
  BorderPoint w;
  w.point = f.center + to_world(b.point);
  w.normal = to_world(b.normal);
  w.distance = b.distance;
  return w;
}

double footprint_box_distance(const PlacedFootprint& f, Vec2 lo, Vec2 hi) noexcept {
  if (f.shape == FootprintShape::circle) return std::max(0.0, point_box_distance(f.center, lo, hi) - f.radius);
  // NB: for two disjoint convex polygons the distance is attained between a vertex of
  // one and the boundary of the other, so min over the rectangle's edges of the
  // edge-to-solid-box distance is exact; a box wholly inside the rectangle touches no
  // edge, hence the containment test.
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) d = std::min(d, segment_box_distance(f.corners[i], f.corners[(i + 1) % 4], lo, hi));
  if (d > 0.0 && f.contains((lo + hi) * 0.5)) return 0.0;
  return d;
}

double footprint_obstacle_distance(const PlacedFootprint& f, const MovingObstacle& o) noexcept {
  if (o.shape == ObstacleShape::square) {
    const Vec2 h{o.size, o.size};
    return footprint_box_distance(f, o.position - h, o.position + h);
  }
  if (f.shape == FootprintShape::circle) return std::max(0.0, distance(f.center, o.position) - f.radius - o.size);
  const Vec2 d = o.position - f.center;
  const double c = std::cos(f.theta), s = std::sin(f.theta);
  const double ex = std::max(0.0, std::abs(d.x * c + d.y * s) - f.half_length);
  const double ey = std::max(0.0, std::abs(-d.x * s + d.y * c) - f.half_width);
  return std::max(0.0, std::hypot(ex, ey) - o.size);
}

double footprint_static_distance(const ClearanceQuery& q, const GridMap& map, const PlacedFootprint& f, double cap) {
  if (f.shape == FootprintShape::circle) {
    const double d = q.point(f.center, cap + f.radius);
    return std::min(cap, std::max(0.0, d - f.radius));
  }
  double d = cap;
  for (int i = 0; i < 4; ++i) d = std::min(d, q.segment(f.corners[i], f.corners[(i + 1) % 4], d));
  if (d <= 0.0) return 0.0;
  // An obstacle square wholly inside the rectangle has its centre inside it.
  Vec2 lo = f.corners[0], hi = f.corners[0];
  for (const Vec2& c : f.corners) {
    lo = {std::min(lo.x, c.x), std::min(lo.y, c.y)};
    hi = {std::max(hi.x, c.x), std::max(hi.y, c.y)};
  }
  const Cell a = map.world_to_cell(lo), b = map.world_to_cell(hi);
  for (int y = std::max(0, a.y); y <= std::min(map.height() - 1, b.y); ++y)
    for (int x = std::max(0, a.x); x <= std::min(map.width() - 1, b.x); ++x)
      if (map.blocked(Cell{x, y}) && f.contains(map.cell_center(Cell{x, y}))) return 0.0;
  return d;
}

// ---------------------------------------------------------------------------
// Moving obstacles

std::string_view to_string(MotionKind k) noexcept {
  switch (k) {
    case MotionKind::bounce: return "bounce";
    case MotionKind::ping_pong: return "ping_pong";
    case MotionKind::loop: return "loop";
  }
  return "?";
}

MotionKind parse_motion_kind(std::string_view s) {
  if (s == "bounce") return MotionKind::bounce;
  if (s == "ping_pong") return MotionKind::ping_pong;
  if (s == "loop") return MotionKind::loop;
  throw InvalidInput("motion: expected bounce, ping_pong or loop, got '" + std::string(s) + "'");
}

std::string_view to_string(MovingKind k) noexcept {
  switch (k) {
    case MovingKind::vehicle: return "vehicle";
    case MovingKind::pedestrian: return "pedestrian";
  }
  return "?";
}

MovingKind parse_moving_kind(std::string_view s) {
  if (s == "vehicle") return MovingKind::vehicle;
  if (s == "pedestrian") return MovingKind::pedestrian;
  throw InvalidInput("kind: expected vehicle or pedestrian, got '" + std::string(s) + "'");
}

void MovingObstacleSpec::validate() const {
  const std::string who = "moving obstacle" + (name.empty() ? std::string() : " '" + name + "'") + ".";
  require_positive(size, who + "size");
  if (kind == MovingKind::pedestrian && shape != ObstacleShape::circle)
    throw InvalidInput(who + "kind: a pedestrian must be a circle (shape: circle), not a square");
  if (!(std::isfinite(speed_min) && std::isfinite(speed_max) && speed_min >= 0.0 && speed_max >= speed_min))
    throw InvalidInput(who + "speed: expected 0 <= min <= max, finite (m/s)");
  require_count(train_count, 1, 100, who + "train.count");
  require_non_negative(train_spacing_m, who + "train.spacing_m");
  if (motion == MotionKind::bounce) {
    if (!finite(position)) throw InvalidInput(who + "position: expected finite coordinates");
    if (heading_rad && !std::isfinite(*heading_rad)) throw InvalidInput(who + "heading: expected a finite angle");
    if (train_count != 1) throw InvalidInput(who + "train: only waypoint motions (ping_pong, loop) can form a train");
    return;
  }
  if (waypoints.size() < 2) throw InvalidInput(who + "waypoints: expected at least 2 points");
  double len = 0.0;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (!finite(waypoints[i])) throw InvalidInput(who + "waypoints[" + std::to_string(i) + "]: not finite");
    if (i > 0) len += distance(waypoints[i - 1], waypoints[i]);
  }
  if (!(len > 0.0)) throw InvalidInput(who + "waypoints: the polyline has zero length");
  if (phase && !(std::isfinite(*phase) && *phase >= 0.0 && *phase < 1.0))
    option_error(who + "phase", "a share in [0, 1)", format_option_number(*phase));
}

World::World(GridMap truth, std::vector<MovingObstacleSpec> specs, std::uint64_t seed, WorldOptions opt)
    : grid_(std::move(truth)),
      field_(DistanceField::compute(grid_)),
      query_(grid_, field_, opt.outside),
      opt_(opt),
      specs_(std::move(specs)) {
  if (!(std::isfinite(opt_.clearance_cap_m) && opt_.clearance_cap_m > 0.0))
    throw InvalidInput("world: clearance_cap_m must be positive and finite");
  if (opt_.social_pedestrians) opt_.social.validate();
  Rng rng(seed);
  cum_.resize(specs_.size());
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const MovingObstacleSpec& sp = specs_[k];
    sp.validate();
    // NB: draws happen in a fixed order (speed, then heading or phase) per spec, so a
    // scenario's randomness depends only on the seed and the spec order.
    const double speed = sp.speed_max > sp.speed_min ? rng.uniform(sp.speed_min, sp.speed_max) : sp.speed_min;
    if (sp.motion == MotionKind::bounce) {
      const double heading = sp.heading_rad ? *sp.heading_rad : rng.uniform(0.0, 2.0 * std::numbers::pi);
      MovingObstacle o;
      o.shape = sp.shape;
      o.size = sp.size;
      o.position = sp.position;
      o.velocity = Vec2{std::cos(heading), std::sin(heading)} * speed;
      if (shape_overlaps_static(o, o.position))
        throw InvalidInput("moving obstacle " + std::to_string(k) + (sp.name.empty() ? "" : " '" + sp.name + "'") +
                           ": starts overlapping a static obstacle or the map edge");
      moving_.push_back(o);
      spec_of_.push_back(static_cast<int>(k));
      tracks_.push_back(Track{static_cast<int>(k), speed, 0.0});
      continue;
    }
    std::vector<double>& cum = cum_[k];
    const bool closed = sp.motion == MotionKind::loop;
    const std::size_t n = sp.waypoints.size();
    cum.assign(1, 0.0);
    for (std::size_t i = 1; i < n; ++i) cum.push_back(cum.back() + distance(sp.waypoints[i - 1], sp.waypoints[i]));
    if (closed) cum.push_back(cum.back() + distance(sp.waypoints[n - 1], sp.waypoints[0]));
    const double period = closed ? cum.back() : 2.0 * cum.back();
    const double phase = sp.phase ? *sp.phase : rng.uniform();
    for (int j = 0; j < sp.train_count; ++j) {
      MovingObstacle o;
      o.shape = sp.shape;
      o.size = sp.size;
      moving_.push_back(o);
      spec_of_.push_back(static_cast<int>(k));
      double u = phase * period - j * sp.train_spacing_m;
      u = std::fmod(u, period);
      if (u < 0.0) u += period;
      tracks_.push_back(Track{static_cast<int>(k), speed, u});
      place_on_path_(moving_.size() - 1);
    }
  }
  // Social pedestrians: their start is the scripted one (same draws); then their own
  // state (target waypoint, desired direction).
  if (!opt_.social_pedestrians) return;
  for (std::size_t i = 0; i < moving_.size(); ++i) {
    Track& t = tracks_[i];
    const MovingObstacleSpec& sp = specs_[static_cast<std::size_t>(t.spec)];
    if (sp.kind != MovingKind::pedestrian) continue;
    t.social = has_social_ = true;
    // NB: a scripted walker may pass through a rack (a scenario copied to another map):
    // a reacting one starts at the first clear point at or after its drawn start along
    // its path (0.05 m steps over one period), and is an error only when there is none.
    if (sp.motion != MotionKind::bounce && shape_overlaps_static(moving_[i], moving_[i].position)) {
      const double period = cum_[static_cast<std::size_t>(t.spec)].back() * (sp.motion == MotionKind::loop ? 1.0 : 2.0);
      const double u0 = t.u;
      for (double du = 0.05; du < period && shape_overlaps_static(moving_[i], moving_[i].position); du += 0.05) {
        t.u = std::fmod(u0 + du, period);
        place_on_path_(i);
      }
    }
    if (shape_overlaps_static(moving_[i], moving_[i].position))
      throw InvalidInput("moving obstacle " + std::to_string(t.spec) + (sp.name.empty() ? "" : " '" + sp.name + "'") +
                         ": a social pedestrian must start clear of the static obstacles and inside the map");
    if (sp.motion == MotionKind::bounce) {
      const double v = norm(moving_[i].velocity);
      // NB: a pedestrian drawn at speed 0 still has a heading: the drawn one.
      t.desired = v > 0.0 ? moving_[i].velocity / v
                          : Vec2{std::cos(sp.heading_rad.value_or(0.0)), std::sin(sp.heading_rad.value_or(0.0))};
      continue;
    }
    // The segment the start lies on, and which way along it the scripted motion went.
    const std::vector<double>& cum = cum_[static_cast<std::size_t>(t.spec)];
    const bool closed = sp.motion == MotionKind::loop;
    const std::size_t n = sp.waypoints.size();
    const std::size_t n_seg = closed ? n : n - 1;
    const double len = cum.back();
    const bool back = !closed && t.u > len;
    const double s = back ? 2.0 * len - t.u : t.u;
    std::size_t seg = static_cast<std::size_t>(
        std::lower_bound(cum.begin() + 1, cum.begin() + static_cast<long>(n_seg) + 1, s) - (cum.begin() + 1));
    seg = std::min(seg, n_seg - 1);
    t.dir = back ? -1 : 1;
    t.target = static_cast<int>(back ? seg : (seg + 1) % n);
  }
  social_velocity_.resize(moving_.size());
}

void World::place_on_path_(std::size_t i) {
  Track& t = tracks_[i];
  const MovingObstacleSpec& sp = specs_[static_cast<std::size_t>(t.spec)];
  const std::vector<double>& cum = cum_[static_cast<std::size_t>(t.spec)];
  const bool closed = sp.motion == MotionKind::loop;
  const double len = cum.back();
  const double period = closed ? len : 2.0 * len;
  t.u = std::fmod(t.u, period);
  if (t.u < 0.0) t.u += period;
  double s = t.u;
  double sign = 1.0;
  if (!closed && t.u > len) {
    s = period - t.u;
    sign = -1.0;
  }
  Vec2 dir;
  moving_[i].position = polyline_at(sp.waypoints, cum, closed, s, dir);
  moving_[i].velocity = dir * (sign * t.speed);
}

void World::step(double dt) { step(dt, nullptr); }

void World::step(double dt, const PlacedFootprint* robot) {
  if (!(std::isfinite(dt) && dt >= 0.0)) throw InvalidInput("world.step: dt must be finite and >= 0");
  // NB: the pedestrians' forces are computed from the state at the start of the step
  // (before the vehicles move), then the scripted motions, then the pedestrians move.
  if (has_social_) step_social_(dt, robot);
  for (std::size_t i = 0; i < moving_.size(); ++i) {
    Track& t = tracks_[i];
    if (t.social) continue;
    if (specs_[static_cast<std::size_t>(t.spec)].motion != MotionKind::bounce) {
      t.u += t.speed * dt;
      place_on_path_(i);
      continue;
    }
    // Bounce: each axis separately; an axis whose move would overlap is reversed and
    // not moved this step (NB: the obstacle never enters a static obstacle).
    MovingObstacle& o = moving_[i];
    Vec2 p = o.position;
    const Vec2 try_x{p.x + o.velocity.x * dt, p.y};
    if (shape_overlaps_static(o, try_x)) o.velocity.x = -o.velocity.x;
    else p = try_x;
    const Vec2 try_y{p.x, p.y + o.velocity.y * dt};
    if (shape_overlaps_static(o, try_y)) o.velocity.y = -o.velocity.y;
    else p = try_y;
    o.position = p;
  }
  time_ += dt;
}

Vec2 World::desired_direction_(std::size_t i) {
  Track& t = tracks_[i];
  const MovingObstacleSpec& sp = specs_[static_cast<std::size_t>(t.spec)];
  if (sp.motion == MotionKind::bounce) return t.desired;
  const Vec2 p = moving_[i].position;
  const int n = static_cast<int>(sp.waypoints.size());
  const double reach = opt_.social.waypoint_radius_m;
  // NB: at most n advances, so coincident waypoints cannot loop for ever.
  for (int k = 0; k < n && distance(p, sp.waypoints[static_cast<std::size_t>(t.target)]) < reach; ++k) {
    if (sp.motion == MotionKind::loop) {
      t.target = (t.target + 1) % n;
    } else {
      if (t.target + t.dir < 0 || t.target + t.dir >= n) t.dir = -t.dir;
      t.target += t.dir;
    }
  }
  const Vec2 d = sp.waypoints[static_cast<std::size_t>(t.target)] - p;
  const double len = norm(d);
  return len > 0.0 ? d / len : Vec2{};
}

void World::step_social_(double dt, const PlacedFootprint* robot) {
  const SocialForceOptions& so = opt_.social;
  // 1. Every social pedestrian's state now.
  peds_.clear();
  ped_index_.clear();
  for (std::size_t i = 0; i < moving_.size(); ++i) {
    if (!tracks_[i].social) continue;
    PedestrianState a;
    a.position = moving_[i].position;
    a.velocity = moving_[i].velocity;
    a.desired_dir = desired_direction_(i);
    a.desired_speed = tracks_[i].speed;
    peds_.push_back(a);
    ped_index_.push_back(i);
  }
  // 2. Forces from that state (Jacobi: no pedestrian sees another's new state).
  std::vector<PedestrianState> others;
  others.reserve(peds_.size());
  for (std::size_t k = 0; k < peds_.size(); ++k) {
    const std::size_t i = ped_index_[k];
    const PedestrianState& a = peds_[k];
    others.clear();
    for (std::size_t m = 0; m < peds_.size(); ++m)
      if (m != k) others.push_back(peds_[m]);
    borders_.clear();
    const std::optional<BorderPoint> wall = nearest_static_point(grid_, field_, opt_.outside, a.position, so.wall_search_m);
    if (wall) borders_.push_back(*wall);
    for (std::size_t j = 0; j < moving_.size(); ++j) {
      if (tracks_[j].social) continue;
      const BorderPoint b = nearest_obstacle_point(moving_[j], a.position);
      if (b.distance <= so.wall_search_m) borders_.push_back(b);
    }
    SocialSurroundings around;
    around.others = others;
    around.borders = borders_;
    if (robot != nullptr) around.robot = nearest_footprint_point(*robot, a.position);
    social_velocity_[i] = social_velocity_step(a, social_force(a, around, so), dt, so);
    // Bounce pedestrians turn at a wall they are walking into (its normal component
    // of the desired direction reversed), as the scripted bounce does.
    Track& t = tracks_[i];
    if (specs_[static_cast<std::size_t>(t.spec)].motion == MotionKind::bounce && wall &&
        wall->distance - moving_[i].size < so.bounce_turn_m && dot(t.desired, wall->normal) < 0.0)
      t.desired = t.desired - wall->normal * (2.0 * dot(t.desired, wall->normal));
  }
  // 3. Move, one axis at a time; an axis whose move would overlap a static obstacle
  // (or leave the map) is not taken and its velocity component is zeroed.
  if (dt <= 0.0) return;
  for (const std::size_t i : ped_index_) {
    MovingObstacle& o = moving_[i];
    Track& t = tracks_[i];
    const bool bounce = specs_[static_cast<std::size_t>(t.spec)].motion == MotionKind::bounce;
    Vec2 v = social_velocity_[i];
    Vec2 p = o.position;
    const Vec2 try_x{p.x + v.x * dt, p.y};
    if (shape_overlaps_static(o, try_x)) {
      v.x = 0.0;
      if (bounce && t.desired.x * social_velocity_[i].x > 0.0) t.desired.x = -t.desired.x;
    } else {
      p = try_x;
    }
    const Vec2 try_y{p.x, p.y + v.y * dt};
    if (shape_overlaps_static(o, try_y)) {
      v.y = 0.0;
      if (bounce && t.desired.y * social_velocity_[i].y > 0.0) t.desired.y = -t.desired.y;
    } else {
      p = try_y;
    }
    o.position = p;
    o.velocity = v;
  }
}

bool World::shape_overlaps_static(const MovingObstacle& o, Vec2 at) const {
  if (o.shape == ObstacleShape::circle) return query_.point(at, o.size) < o.size - kOverlapTol;
  const double res = grid_.resolution();
  const Vec2 org = grid_.origin();
  const Vec2 lo{at.x - o.size, at.y - o.size}, hi{at.x + o.size, at.y + o.size};
  if (opt_.outside == OutsideMap::blocked) {
    const Vec2 mlo = org, mhi{org.x + grid_.width() * res, org.y + grid_.height() * res};
    if (lo.x < mlo.x - kOverlapTol || lo.y < mlo.y - kOverlapTol || hi.x > mhi.x + kOverlapTol ||
        hi.y > mhi.y + kOverlapTol)
      return true;
  }
  // Cells whose square overlaps the open box by more than the tolerance.
  const int x0 = std::max(0, static_cast<int>(std::floor((lo.x + kOverlapTol - org.x) / res)));
  const int y0 = std::max(0, static_cast<int>(std::floor((lo.y + kOverlapTol - org.y) / res)));
  const int x1 = std::min(grid_.width() - 1, static_cast<int>(std::ceil((hi.x - kOverlapTol - org.x) / res)) - 1);
  const int y1 = std::min(grid_.height() - 1, static_cast<int>(std::ceil((hi.y - kOverlapTol - org.y) / res)) - 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (grid_.blocked(Cell{x, y})) return true;
  return false;
}

double World::static_distance(const PlacedFootprint& f) const {
  return footprint_static_distance(query_, grid_, f, opt_.clearance_cap_m);
}

double World::static_lower_bound(const PlacedFootprint& f) const noexcept {
  const Cell c = grid_.world_to_cell(f.center);
  if (!grid_.in_bounds(c)) return 0.0;
  const double res = grid_.resolution();
  double d = field_.clearance(c) - res * std::numbers::sqrt2 / 2.0;
  if (opt_.outside == OutsideMap::blocked) {
    const Vec2 o = grid_.origin();
    d = std::min({d, f.center.x - o.x, o.x + grid_.width() * res - f.center.x, f.center.y - o.y,
                  o.y + grid_.height() * res - f.center.y});
  }
  return std::max(0.0, d - f.bounding_radius());
}

ContactCause contact_cause(const PlacedFootprint& before, const PlacedFootprint& after, bool static_contact,
                           std::span<const MovingObstacle> moving_before, std::span<const MovingObstacle> moving_after,
                           double contact_tolerance_m) noexcept {
  ContactCause c;
  c.active = static_contact;
  const std::size_t n = std::min(moving_before.size(), moving_after.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (footprint_obstacle_distance(after, moving_after[i]) > contact_tolerance_m) continue;
    // NB: the robot's motion alone: its new footprint against the obstacle where it was.
    const double d_before = footprint_obstacle_distance(before, moving_before[i]);
    const double d_robot = footprint_obstacle_distance(after, moving_before[i]);
    c.closing_m = std::max(c.closing_m, d_before - d_robot);
    if (d_robot < d_before - 1e-9) c.active = true;
  }
  return c;
}

double World::moving_distance(const PlacedFootprint& f) const noexcept {
  double d = opt_.clearance_cap_m;
  for (const MovingObstacle& o : moving_) {
    if (distance(o.position, f.center) - o.bounding_radius() - f.bounding_radius() >= d) continue;
    d = std::min(d, footprint_obstacle_distance(f, o));
  }
  return d;
}

}  // namespace chargenav
