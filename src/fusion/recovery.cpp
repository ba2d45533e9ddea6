#include "core/option_member.hpp"
#include "chargenav/fusion/recovery.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "chargenav/core/error.hpp"

namespace chargenav {

std::string_view to_string(RecoveryTrigger t) noexcept {
  switch (t) {
    case RecoveryTrigger::no_progress: return "no_progress";
    case RecoveryTrigger::no_admissible: return "no_admissible";
    case RecoveryTrigger::zero_command: return "zero_command";
  }
  return "?";
}

std::string_view to_string(RecoveryAction a) noexcept {
  switch (a) {
    case RecoveryAction::none: return "none";
    case RecoveryAction::clear: return "clear";
    case RecoveryAction::back_up: return "back_up";
    case RecoveryAction::rotate: return "rotate";
    case RecoveryAction::replan: return "replan";
    case RecoveryAction::give_up: return "give_up";
  }
  return "?";
}

namespace {

template <class O>
void visit_recovery(OptionVisitor& v, O& o) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  const OptionBounds pos = OptionBounds::positive();
  v.flag(CHARGENAV_MEMBER(o, enabled),
         "run the recovery behaviours when the robot gets stuck (docs/simulation.md, Recovery)");
  v.real(CHARGENAV_MEMBER(o, no_progress_s), nonneg,
         "recover after this long (s) without progress along the path (0 = off)");
  v.integer(CHARGENAV_MEMBER(o, no_admissible_cycles), 0, 1000000,
            "recover after this many cycles without an admissible DWA sample (0 = off)");
  v.real(CHARGENAV_MEMBER(o, zero_command_s), nonneg,
         "recover after the DWA commanded ~zero velocity with status ok for this long (s; 0 = off)");
  v.real(CHARGENAV_MEMBER(o, zero_speed_mps), nonneg, "a commanded speed below this (m/s) counts as zero");
  v.real(CHARGENAV_MEMBER(o, zero_turn_rps), nonneg, "a commanded turn rate below this (rad/s) counts as zero");
  v.real(CHARGENAV_MEMBER(o, clear_radius_m), nonneg,
         "clear: forget remembered obstacles within this radius (m; 0 = skip)");
  v.real(CHARGENAV_MEMBER(o, back_up_m), nonneg, "back_up: length of the straight segment (m; 0 = skip)");
  v.real(CHARGENAV_MEMBER(o, back_up_speed_mps), pos, "back_up: its speed (m/s)");
  v.real(CHARGENAV_MEMBER(o, rotate_tolerance_deg), OptionBounds::open_closed(0.0, 180.0),
         "rotate: done within this heading error of the path (deg)", {.what = "an angle in (0, 180] deg"});
  v.real(CHARGENAV_MEMBER(o, action_timeout_s), pos, "back_up and rotate end after this long (s)");
  v.real(CHARGENAV_MEMBER(o, block_radius_m), nonneg,
         "replan: radius (m) blocked around the narrowest point ahead in the planner's copy of the map");
  v.real(CHARGENAV_MEMBER(o, block_ahead_m), nonneg, "replan: how far along the path (m) that point is looked for");
  v.integer(CHARGENAV_MEMBER(o, max_attempts), 1, 1000, "full sequences before giving up (outcome stuck)");
  v.real(CHARGENAV_MEMBER(o, reset_progress_m), nonneg,
         "progress along the paths (m) after which the attempts count from 0 again");
}

}  // namespace

const OptionSet<RecoveryOptions>& recovery_option_set() {
  static const OptionSet<RecoveryOptions> set(RecoveryOptions{}, visit_recovery<RecoveryOptions>,
                                              visit_recovery<const RecoveryOptions>);
  return set;
}

void RecoveryOptions::validate() const { recovery_option_set().validate(*this, "fusion.recovery"); }

void RecoveryMonitor::reset(double t) noexcept {
  t_progress_ = t;
  t_zero_ = -1.0;
  no_adm_ = 0;
}

bool RecoveryMonitor::observe(double t, bool progressed, bool admissible, bool zero, RecoveryTrigger& why) noexcept {
  if (progressed) t_progress_ = t;
  no_adm_ = admissible ? 0 : no_adm_ + 1;
  if (admissible && zero) {
    if (t_zero_ < 0.0) t_zero_ = t;
  } else {
    t_zero_ = -1.0;
  }
  if (opt_.no_admissible_cycles > 0 && no_adm_ >= opt_.no_admissible_cycles) {
    why = RecoveryTrigger::no_admissible;
    return true;
  }
  // NB: >= with a small slack, so that 30 cycles of 0.1 s make 3 s whatever the rounding.
  if (opt_.zero_command_s > 0.0 && t_zero_ >= 0.0 && t - t_zero_ >= opt_.zero_command_s - 1e-9) {
    why = RecoveryTrigger::zero_command;
    return true;
  }
  if (opt_.no_progress_s > 0.0 && t - t_progress_ >= opt_.no_progress_s - 1e-9) {
    why = RecoveryTrigger::no_progress;
    return true;
  }
  return false;
}

bool zero_command(const Twist2& cmd, const RecoveryOptions& opt) noexcept {
  return std::hypot(cmd.vx, cmd.vy) < opt.zero_speed_mps && std::abs(cmd.wz) < opt.zero_turn_rps;
}

Vec2 narrowest_point_ahead(const GlobalPath& path, double s_from, double ahead_m, const GridMap& map,
                           const DistanceField& field) {
  const double s0 = std::clamp(s_from, 0.0, path.length());
  const double s1 = std::min(path.length(), s0 + ahead_m);
  const double ds = 0.5 * map.resolution();
  Vec2 best = path.point_at(s0);
  double best_c = std::numeric_limits<double>::infinity();
  for (double s = s0; s <= s1 + 1e-12; s += ds) {
    const Vec2 p = path.point_at(s);
    const Cell c = map.world_to_cell(p);
    if (!map.in_bounds(c)) continue;
    const double cl = field.clearance(c);
    if (cl < best_c) {
      best_c = cl;
      best = p;
    }
  }
  return best;
}

std::vector<Cell> cells_to_block(const GridMap& map, Vec2 center, double radius_m, std::span<const Vec2> keep,
                                 double keep_radius_m) {
  std::vector<Cell> out;
  const double res = map.resolution();
  const int reach = static_cast<int>(std::ceil(radius_m / res)) + 1;
  const Cell pc = map.world_to_cell(center);
  for (int y = pc.y - reach; y <= pc.y + reach; ++y)
    for (int x = pc.x - reach; x <= pc.x + reach; ++x) {
      const Cell c{x, y};
      if (!map.in_bounds(c) || map.blocked(c)) continue;
      const Vec2 cc = map.cell_center(c);
      if (distance(cc, center) > radius_m) continue;
      bool kept = false;
      for (const Vec2& k : keep) kept = kept || distance(cc, k) <= keep_radius_m;
      if (!kept) out.push_back(c);
    }
  return out;
}

}  // namespace chargenav
