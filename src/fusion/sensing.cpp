#include "chargenav/fusion/sensing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/perception/ray_cast.hpp"

namespace chargenav {

void SensorOptions::validate() const {
  require_positive(range_m, "sensor.range_m");
}

bool cell_in_range(const GridMap& map, Cell c, Vec2 from, double range) noexcept {
  const double r = map.resolution();
  const Vec2 lo{map.origin().x + c.x * r, map.origin().y + c.y * r};
  return point_box_distance(from, lo, lo + Vec2{r, r}) <= range;
}

bool moving_in_range(const MovingObstacle& o, Vec2 from, double range) noexcept {
  return signed_distance(o, o.position, from) <= range;
}

void sense_moving(std::span<const MovingObstacle> truth, Vec2 from, double range, std::vector<MovingObstacle>& out) {
  out.clear();
  for (const MovingObstacle& o : truth)
    if (moving_in_range(o, from, range)) out.push_back(o);
}

void DwaMapOptions::validate() const {
  require_non_negative(resolution_m, "dwa_map.resolution_m");
  require_non_negative(native_below_m, "dwa_map.native_below_m");
  if (max_cells < 1) option_error("dwa_map.max_cells", "an integer >= 1", "0");
}

int dwa_map_factor(const GridMap& map, const DwaMapOptions& opt) {
  opt.validate();
  const double res = map.resolution();
  if (opt.resolution_m <= 0.0 || res <= opt.native_below_m * (1.0 + 1e-9)) return 1;
  const double want = std::ceil(res / opt.resolution_m - 1e-9);
  int k = static_cast<int>(std::clamp(want, 1.0, 1000.0));
  constexpr double kGridLimit = static_cast<double>(1LL << 30);  // GridMap's cell limit
  const double budget = std::min(static_cast<double>(opt.max_cells), kGridLimit);
  auto cells = [&](int f) {
    return (static_cast<double>(map.width()) * f + 2.0) * (static_cast<double>(map.height()) * f + 2.0);
  };
  while (k > 1 && cells(k) > budget) --k;
  return k;
}

GridMap upsample_map(const GridMap& map, int k) {
  if (k < 1 || k > 1000) throw InvalidInput("upsample_map: factor must be 1..1000, got " + std::to_string(k));
  // NB: in 64 bits before GridMap (W k overflows int on wide maps); GridMap's own limit.
  const long long fw = static_cast<long long>(map.width()) * k, fh = static_cast<long long>(map.height()) * k;
  if ((fw + 2) * (fh + 2) > (1LL << 30))
    throw InvalidInput("upsample_map: a fine grid of " + std::to_string(fw) + " x " + std::to_string(fh) + " cells (" +
                       std::to_string(map.width()) + " x " + std::to_string(map.height()) + " cells split " +
                       std::to_string(k) + " times) is larger than GridMap's limit of 2^30 cells");
  GridMap out(map.width() * k, map.height() * k, map.resolution() / k, map.origin());
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (map.blocked(Cell{x, y}))
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i) out.set_blocked(Cell{x * k + i, y * k + j}, true);
  return out;
}

KnownMap::KnownMap(GridMap known, int dwa_factor, double exact_below_m)
    : grid_(std::move(known)), exact_below_m_(exact_below_m), factor_(dwa_factor) {
  if (factor_ < 1 || factor_ > 1000) throw InvalidInput("known map: dwa_factor must be 1..1000");
  if (!(exact_below_m_ > 0.0)) throw InvalidInput("known map: exact_below_m must be > 0");
  static_.assign(grid_.occupancy(), grid_.occupancy() + grid_.padded_size());
  field_ = DistanceField::compute(grid_);
  if (factor_ > 1) {
    fine_ = upsample_map(grid_, factor_);
    fine_field_ = DistanceField::compute(fine_);
  }
}

void KnownMap::refresh_(DistanceField& f, const GridMap& g, std::span<const Cell> cells) const {
  if (cells.empty()) return;
  // A local update touches about pi (cap / res)^2 cells per new cell; a recompute all.
  const double per = std::numbers::pi * std::pow(std::min(exact_below_m_, 1e6) / g.resolution(), 2.0);
  if (std::isfinite(exact_below_m_) && static_cast<double>(cells.size()) * per < static_cast<double>(g.cell_count()))
    f.update(g, cells, exact_below_m_);
  else
    f = DistanceField::compute(g);
}

const DistanceField& KnownMap::field() const {
  if (!stale_.empty())
    throw std::logic_error("known map: the planning field is stale (add_obstacles() added " + std::to_string(stale_.size()) +
                           " cells since the last update_field()); call update_field() first");
  return field_;
}

const DistanceField& KnownMap::update_field() {
  if (!stale_.empty()) {
    refresh_(field_, grid_, stale_);
    stale_.clear();
  }
  return field_;
}

void KnownMap::block_(Cell c) {
  grid_.set_blocked(c, true);
  if (factor_ > 1)
    for (int j = 0; j < factor_; ++j)
      for (int k = 0; k < factor_; ++k) fine_.set_blocked(Cell{c.x * factor_ + k, c.y * factor_ + j}, true);
  revealed_.push_back(c);
}

void KnownMap::refresh_revealed_() {
  if (revealed_.empty()) return;
  if (factor_ > 1) {
    fine_revealed_.clear();
    for (const Cell& c : revealed_)
      for (int j = 0; j < factor_; ++j)
        for (int k = 0; k < factor_; ++k) fine_revealed_.push_back(Cell{c.x * factor_ + k, c.y * factor_ + j});
    refresh_(fine_field_, fine_, fine_revealed_);
    stale_.insert(stale_.end(), revealed_.begin(), revealed_.end());  // the planning field: update_field()
  } else {
    refresh_(field_, grid_, revealed_);
  }
  ++version_;
}

std::span<const Cell> KnownMap::add_obstacles(std::span<const Cell> cells) {
  revealed_.clear();
  for (const Cell& c : cells) {
    if (!grid_.in_bounds(c))
      throw InvalidInput("known map: obstacle cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                         ") is off the " + std::to_string(grid_.width()) + " x " + std::to_string(grid_.height()) +
                         " map");
    if (grid_.is_free(c)) block_(c);
  }
  refresh_revealed_();
  return revealed_;
}

// ---------------------------------------------------------------------------
// Marking and clearing from a lidar scan

void ScanMarkingOptions::validate() const {
  require_non_negative(static_tolerance_m, "scan_marking.static_tolerance_m");
  require_option(mark_max_m > 0.0, "scan_marking.mark_max_m", "a positive number or inf", mark_max_m);
  require_option(raytrace_max_m > 0.0, "scan_marking.raytrace_max_m", "a positive number or inf", raytrace_max_m);
}

bool KnownMap::scan_marked(Cell c) const noexcept {
  return grid_.in_bounds(c) && !marks_.empty() && marks_[static_cast<std::size_t>(grid_.index(c))] != 0;
}

bool KnownMap::static_obstacle(Cell c) const noexcept {
  return grid_.in_bounds(c) && static_[static_cast<std::size_t>(grid_.index(c))] != 0;
}

bool KnownMap::explains(Vec2 p, double tol, double now, double min_mark_age_s, double mark_tol) const noexcept {
  if (!grid_.in_bounds(grid_.world_to_cell(p)) || grid_.near_edge(p, tol)) return true;
  if (marks_.empty()) return any_cell_within_(p, tol, [&](Cell c, std::size_t) { return grid_.blocked(c); });
  if (any_cell_within_(p, tol, [&](Cell c, std::size_t j) { return grid_.blocked(c) && !marks_[j]; })) return true;
  // NB: a mark younger than min_mark_age_s may be something moving: it does not count.
  return any_cell_within_(p, mark_tol < 0.0 ? tol : mark_tol, [&](Cell c, std::size_t j) {
    return grid_.blocked(c) && marks_[j] && now - mark_t_[j] >= min_mark_age_s;
  });
}

bool KnownMap::near_static_(Vec2 p, double tol) const noexcept {
  return any_cell_within_(p, tol, [&](Cell, std::size_t j) { return static_[j] != 0; });
}

void KnownMap::unblock_(Cell c) {
  grid_.set_blocked(c, false);
  if (factor_ > 1)
    for (int j = 0; j < factor_; ++j)
      for (int k = 0; k < factor_; ++k) fine_.set_blocked(Cell{c.x * factor_ + k, c.y * factor_ + j}, false);
}

void KnownMap::clear_along_beams_(const LaserScan& scan, const Pose2& pose, double trace_max) {
  const Vec2 from = pose.position();
  auto idx = [&](Cell c) { return static_cast<std::size_t>(grid_.index(c)); };
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double r = scan.ranges[i];
    double len = 0.0;
    bool hit = false;
    if (scan.valid(i)) {
      hit = r <= trace_max;
      len = std::min(r, trace_max);
    } else if (r > scan.range_max) {  // +inf: nothing within range
      len = trace_max;
    } else {
      continue;  // NaN (dropped), below range_min: no information
    }
    const double a = pose.theta + scan.angle(i);
    const Vec2 end{pose.x + len * std::cos(a), pose.y + len * std::sin(a)};
    segment_cells(grid_, from, end, ray_);
    std::size_t m = ray_.size();
    const Cell hc = grid_.world_to_cell(end);
    if (hit && m > 0) --m;  // the last cell is the return's
    for (std::size_t k = 0; k < m; ++k) {
      const Cell c = ray_[k];
      const std::size_t j = idx(c);
      if (!marks_[j] || pending_[j] || (hit && c == hc)) continue;
      unblock_(c);
      marks_[j] = 0;
      cleared_.push_back(c);
    }
  }
}

ScanChanges KnownMap::integrate_scan(const LaserScan& scan, const Pose2& pose, const ScanMarkingOptions& opt,
                                     std::span<const std::uint8_t> no_mark) {
  opt.validate();
  if (!no_mark.empty() && no_mark.size() != scan.size())
    throw InvalidInput("known map: integrate_scan: no_mark has " + std::to_string(no_mark.size()) +
                       " entries for a scan of " + std::to_string(scan.size()) + " beams");
  marked_.clear();
  cleared_.clear();
  to_mark_.clear();
  if (marks_.size() != grid_.padded_size()) {
    marks_.assign(grid_.padded_size(), 0);
    mark_t_.assign(grid_.padded_size(), 0.0);
    pending_.assign(grid_.padded_size(), 0);
  }
  const double mark_max = std::min(opt.mark_max_m, scan.range_max);
  const double trace_max = std::min(opt.raytrace_max_m, scan.range_max);
  auto idx = [&](Cell c) { return static_cast<std::size_t>(grid_.index(c)); };
  // 1. The cells this scan marks (flagged in pending_, so clearing skips them).
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.valid(i) || scan.ranges[i] > mark_max || (!no_mark.empty() && no_mark[i] != 0)) continue;
    const double a = pose.theta + scan.angle(i);
    const double r = scan.ranges[i];
    // NB: the same expression as scan_points(): the return's world point.
    const Vec2 p{pose.x + r * std::cos(a), pose.y + r * std::sin(a)};
    const Cell c = grid_.world_to_cell(p);
    if (!grid_.in_bounds(c) || static_[idx(c)] || pending_[idx(c)]) continue;
    if (near_static_(p, opt.static_tolerance_m)) continue;
    pending_[idx(c)] = 1;
    to_mark_.push_back(c);
  }
  // 2. Clearing along every beam that saw something or nothing within range.
  clear_along_beams_(scan, pose, trace_max);
  // 3. Marking.
  for (const Cell& c : to_mark_) {
    const std::size_t j = idx(c);
    pending_[j] = 0;
    if (grid_.blocked(c)) continue;  // already known (sensed, added or marked before)
    grid_.set_blocked(c, true);
    if (factor_ > 1)
      for (int y = 0; y < factor_; ++y)
        for (int x = 0; x < factor_; ++x) fine_.set_blocked(Cell{c.x * factor_ + x, c.y * factor_ + y}, true);
    marks_[j] = 1;
    mark_t_[j] = scan.stamp;
    marked_.push_back(c);
  }
  // 4. The fields: the freed cells first (update_freed sees the new marks in its box),
  // then the new obstacles (and, with dwa_factor > 1, what add_obstacles() left stale).
  if (factor_ > 1) {
    expand_(cleared_, fine_freed_);
    expand_(marked_, fine_revealed_);
    fine_field_.update_freed(fine_, fine_freed_, exact_below_m_);
    refresh_(fine_field_, fine_, fine_revealed_);
  }
  field_.update_freed(grid_, cleared_, exact_below_m_);
  stale_.insert(stale_.end(), marked_.begin(), marked_.end());
  update_field();
  if (!marked_.empty() || !cleared_.empty()) ++version_;
  return ScanChanges{marked_, cleared_};
}

void KnownMap::expand_(std::span<const Cell> cells, std::vector<Cell>& out) const {
  out.clear();
  for (const Cell& c : cells)
    for (int y = 0; y < factor_; ++y)
      for (int x = 0; x < factor_; ++x) out.push_back(Cell{c.x * factor_ + x, c.y * factor_ + y});
}

std::span<const Cell> KnownMap::clear_marks(Vec2 center, double radius) {
  if (!(radius >= 0.0) || !std::isfinite(center.x) || !std::isfinite(center.y))
    throw InvalidInput("known map: clear_marks: expected a finite centre and a radius >= 0, got radius " +
                       std::to_string(radius));
  cleared_.clear();
  marked_.clear();
  if (marks_.empty()) return cleared_;
  const double res = grid_.resolution();
  const Cell lo = grid_.world_to_cell(center - Vec2{radius, radius});
  const Cell hi = grid_.world_to_cell(center + Vec2{radius, radius});
  for (int y = std::max(0, lo.y); y <= std::min(grid_.height() - 1, hi.y); ++y)
    for (int x = std::max(0, lo.x); x <= std::min(grid_.width() - 1, hi.x); ++x) {
      const Cell c{x, y};
      const std::size_t j = static_cast<std::size_t>(grid_.index(c));
      const Vec2 a{grid_.origin().x + x * res, grid_.origin().y + y * res};
      // NB: a cell counts when any point of its square lies within the radius.
      if (!marks_[j] || point_box_distance(center, a, a + Vec2{res, res}) > radius) continue;
      unmark_(c, j);
    }
  return finish_clearing_();
}

std::span<const Cell> KnownMap::clear_cells(std::span<const Cell> cells) {
  cleared_.clear();
  marked_.clear();
  if (marks_.empty()) return cleared_;
  for (const Cell& c : cells) {
    if (!grid_.in_bounds(c)) continue;
    const std::size_t j = static_cast<std::size_t>(grid_.index(c));
    if (marks_[j]) unmark_(c, j);
  }
  return finish_clearing_();
}

void KnownMap::unmark_(Cell c, std::size_t j) {
  unblock_(c);
  marks_[j] = 0;
  cleared_.push_back(c);
}

std::span<const Cell> KnownMap::finish_clearing_() {
  if (cleared_.empty()) return cleared_;
  if (factor_ > 1) {
    expand_(cleared_, fine_freed_);
    fine_field_.update_freed(fine_, fine_freed_, exact_below_m_);
  }
  field_.update_freed(grid_, cleared_, exact_below_m_);
  ++version_;
  return cleared_;
}

void KnownMap::lower_exact_below(double m) {
  if (!(m > 0.0) || m > exact_below_m_)
    throw InvalidInput("known map: exact_below_m can only be lowered (is " + std::to_string(exact_below_m_) + ", got " +
                       std::to_string(m) + ")");
  exact_below_m_ = m;
}

}  // namespace chargenav
