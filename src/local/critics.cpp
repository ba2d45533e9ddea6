#include "core/option_member.hpp"
#include "chargenav/local/critics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace chargenav {

namespace {
/// |v| with a plain sqrt: std::hypot's overflow care costs ~20 ns, and nothing here is
/// anywhere near overflow.
inline double len(Vec2 v) noexcept { return std::sqrt(v.x * v.x + v.y * v.y); }
inline double len(double x, double y) noexcept { return std::sqrt(x * x + y * y); }
}  // namespace

namespace {

/// The built-in critics' own declared options, under DwaOptions' `critics.` (the five of
/// issue 11 are declared with DwaOptions, src/local/local_options.cpp, under their older
/// names). A new built-in critic declares its weight and options here, e.g.
///   v.real(CHARGENAV_MEMBER(c, lateral.weight), OptionBounds::non_negative(), "weight of lateral");
template <class O>
void visit_critics(OptionVisitor& v, O& c) {
  (void)v;
  (void)c;
}

}  // namespace

const OptionSet<DwaCritics>& critic_option_set() {
  static const OptionSet<DwaCritics> set(DwaCritics{}, visit_critics<DwaCritics>, visit_critics<const DwaCritics>);
  return set;
}

double HeadingCritic::score(const Trajectory& t, const CriticContext& c) const noexcept {
  if (t.poses.empty()) return 0.0;
  return score(t, c, std::cos(t.poses.back().theta), std::sin(t.poses.back().theta));
}

double HeadingCritic::score(const Trajectory& t, const CriticContext& c, double cos_end, double sin_end) const noexcept {
  if (t.poses.empty()) return 0.0;
  const Pose2& end = t.poses.back();
  const Vec2 to_target = c.target - end.position();
  if (len(to_target) < 1e-9) return 1.0;
  // Reference direction u at the end: the body heading, rotated by the body-frame
  // velocity direction when there is a translation (velocity_direction).
  Vec2 u{cos_end, sin_end};
  const double speed = len(t.twist.vx, t.twist.vy);
  if (reference == HeadingReference::velocity_direction && speed > 1e-9) {
    const double cv = t.twist.vx / speed, sv = t.twist.vy / speed;
    u = {u.x * cv - u.y * sv, u.x * sv + u.y * cv};
  }
  // The unsigned angle between u and the bearing, in [0, pi], without wrapping.
  const double angle = std::atan2(std::abs(cross(u, to_target)), dot(u, to_target));
  return 1.0 - angle / std::numbers::pi;
}

namespace {

/// Per-disc constants: the pose threshold (margin + half the disc's step) and the
/// disc's displacement per pose.
struct DiscInfo {
  Circle disc;
  double threshold;
  double step;
};

/// A moving obstacle the broad phase kept.
struct Listed {
  std::uint32_t index;
  double lb;     ///< lower bound of every clearance of this obstacle along the trajectory
  double speed;  ///< |velocity|
};

/// One visit chain of a (moving obstacle, disc) pair (ClearanceWalk::run_moving).
struct Chain {
  const Circle* d;
  double threshold;
  double step;
  double inv_step;
  double reach;  ///< radii subtracted from the centre-to-shape distance
  int idx;       ///< index into c.moving
  int jd;        ///< footprint disc
  int k;
};

/// The body of ClearanceCritic::evaluate, specialised on prediction and on the common
/// single centred disc so the inner loops carry no run-time branches on either (and on
/// a seed, kSeeded). One object per evaluation: the broad phase, the per-disc constants,
/// the seed, the static pass and the moving obstacles' chains, in that order (run()).
template <bool kPredict, bool kSingle, bool kSeeded>
class ClearanceWalk {
 public:
  ClearanceWalk(const Trajectory& t, const CriticContext& c) noexcept
      : t_(t), c_(c), n_(static_cast<int>(t.poses.size())), dt_(t.dt), speed_(len(t.twist.vx, t.twist.vy)),
        abs_wz_(std::abs(t.twist.wz)), n_discs_(c.footprint.size()), cap_(c.clearance_cap_m), first_unsafe_(n_) {}

  ClearanceEval run(ClearanceHint* hint) noexcept {
    ClearanceEval out;
    out.first_unsafe = n_;
    if (n_ == 0) return out;
    broad_phase();
    for (std::size_t j = 0; j < std::min(n_discs_, kMaxDiscs); ++j) discs_buf_[j] = disc_info(c_.footprint[j]);
    const StartCache& cache = c_.start_cache;
    use_cache_ = cache.valid && cache.pose.x == t_.poses[0].x && cache.pose.y == t_.poses[0].y &&
                 cache.pose.theta == t_.poses[0].theta && cache.static_clearance.size() == n_discs_ &&
                 cache.moving_clearance.size() == n_discs_ * c_.moving.size();
    if constexpr (kSeeded) seed(*hint);
    run_static();
    run_moving();
    if constexpr (kSeeded) {
      if (arg_src_ != -2) *hint = ClearanceHint{arg_src_, arg_disc_, arg_pose_};
    }
    out.min_clearance = min_cl_;
    out.first_unsafe = first_unsafe_;
    out.safe_time = first_unsafe_ == n_ ? dt_ * (n_ - 1) : dt_ * (first_unsafe_ - 1);
    return out;
  }

 private:
  static constexpr bool predict = kPredict;
  static constexpr int kMaxListed = 64;
  static constexpr std::size_t kMaxDiscs = 16;
  static constexpr int kMaxChains = 64;

  /// 1. Broad phase: which moving obstacles can come within `need` of any disc of this
  ///    trajectory (box of the rollout vs box swept by the obstacle)? A skipped obstacle
  ///    can neither lower the capped clearance nor make a pose unsafe. NB: up to 64
  ///    survivors are listed; beyond that all are checked.
  void broad_phase() noexcept {
    const Trajectory& t = t_;
    const CriticContext& c = c_;
    const double dt = dt_;
    double fp_bound = 0.0;
    double max_half_step = 0.0;
    for (const Circle& d : c.footprint) {
      fp_bound = std::max(fp_bound, len(d.center) + d.radius);
      max_half_step = std::max(max_half_step, 0.5 * (speed_ + abs_wz_ * len(d.center)) * dt);
    }
    const double duration = dt * (n_ - 1);
    // Bounding box of the body origin over the rollout.
    // Also the largest step between consecutive poses (translation and rotation): the
    // skipping below relies on it, so it is measured, not assumed from the twist.
    Vec2 lo = t.poses.front().position(), hi = lo;
    double max_step2 = 0.0, max_turn = 0.0;
    for (std::size_t k = 1; k < t.poses.size(); ++k) {
      const Pose2& p = t.poses[k];
      const Pose2& q = t.poses[k - 1];
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
      const double dx = p.x - q.x, dy = p.y - q.y;
      max_step2 = std::max(max_step2, dx * dx + dy * dy);
      double dth = std::abs(p.theta - q.theta);
      if (dth > std::numbers::pi) dth = std::abs(dth - 2.0 * std::numbers::pi);
      max_turn = std::max(max_turn, dth);
    }
    max_step_ = std::sqrt(max_step2);
    max_turn_ = max_turn;
    for (std::size_t i = 0; i < c.moving.size(); ++i) {
      const MovingObstacle& o = c.moving[i];
      // NB: a growing obstacle's boundary moves by at most |v| + growth per second (the
      // growth is 0, and so every value here unchanged, for an exactly known obstacle).
      const double o_speed = len(o.velocity) + o.growth_mps;
      const double extra = (predict && c.sweep_margin) ? 0.5 * o_speed * dt : 0.0;
      const double need = std::max(c.clearance_cap_m, c.safety_margin_m + (c.sweep_margin ? max_half_step : 0.0) + extra);
      // The obstacle's box over the horizon (a point without prediction) vs the rollout's box.
      const Vec2 o1 = predict ? o.position_at(duration) : o.position;
      const double gx = std::max({0.0, std::min(o.position.x, o1.x) - hi.x, lo.x - std::max(o.position.x, o1.x)});
      const double gy = std::max({0.0, std::min(o.position.y, o1.y) - hi.y, lo.y - std::max(o.position.y, o1.y)});
      const double lb = len(gx, gy) - fp_bound - o.bounding_radius() - (predict ? o.growth_mps * duration : 0.0);
      if (lb > need) continue;
      if (n_listed_ == kMaxListed) {
        use_list_ = false;
        break;
      }
      listed_[static_cast<std::size_t>(n_listed_++)] = Listed{static_cast<std::uint32_t>(i), lb, o_speed};
    }
    n_moving_ = use_list_ ? n_listed_ : static_cast<int>(c.moving.size());
  }

  DiscInfo disc_info(const Circle& d) const noexcept {
    const double lever = len(d.center);
    const double move = (speed_ + abs_wz_ * lever) * dt_;  // the sweep margin's step (from the twist)
    // `step` bounds |q_k+1 - q_k| for the disc centre, from the measured pose steps.
    return DiscInfo{d, c_.safety_margin_m + (c_.sweep_margin ? 0.5 * move : 0.0), max_step_ + max_turn_ * lever};
  }
  /// NB: footprints of more than 16 discs are handled, just without the cached constants.
  DiscInfo disc(std::size_t j) const noexcept { return j < kMaxDiscs ? discs_buf_[j] : disc_info(c_.footprint[j]); }

  Vec2 disc_at(const Pose2& p, const Circle& d) const noexcept {
    if constexpr (kSingle) {
      (void)d;
      return p.position();
    } else {
      const double cs = std::cos(p.theta), sn = std::sin(p.theta);
      return {p.x + cs * d.center.x - sn * d.center.y, p.y + sn * d.center.x + cs * d.center.y};
    }
  }
  /// A clearance found (kSeeded: where the smallest was, the seed for the next trajectory).
  void note(double cl, int src, std::size_t j, int k) noexcept {
    if constexpr (kSeeded) {
      if (cl < min_cl_) {
        arg_src_ = src;
        arg_disc_ = static_cast<int>(j);
        arg_pose_ = k;
      }
    }
    min_cl_ = std::min(min_cl_, cl);
  }
  /// The clearance of disc j at pose k to the static bound. NB: the start pose is shared
  /// by every candidate of a cycle: its clearances may come from the cycle's cache
  /// (CriticContext::start_cache) when it matches this rollout.
  double static_at(std::size_t j, const Circle& d, int k) const noexcept {
    if (k == 0 && use_cache_) return c_.start_cache.static_clearance[j];
    return c_.static_clearance.lower_bound(disc_at(t_.poses[static_cast<std::size_t>(k)], d)) - d.radius;
  }
  /// ... and to moving obstacle c.moving[idx] (reach: the radii subtracted from the
  /// centre-to-shape distance).
  double moving_at(std::size_t idx, std::size_t jd, const Circle& d, double reach, int k) const noexcept {
    if (k == 0 && use_cache_) return c_.start_cache.moving_clearance[idx * n_discs_ + jd];
    const MovingObstacle& o = c_.moving[idx];
    const Vec2 q = disc_at(t_.poses[static_cast<std::size_t>(k)], d);
    const Vec2 oc = predict ? o.position_at(dt_ * k) : o.position;
    // The shape grown by growth * t (docs/dwa.md, "Uncertain obstacles"); NB: x - 0.0 is x,
    // so an obstacle without growth gives the same values bit for bit.
    const double grown = predict ? o.growth_mps * (dt_ * k) : 0.0;
    const double ax = std::abs(q.x - oc.x), ay = std::abs(q.y - oc.y);
    if (o.shape == ObstacleShape::circle) return std::sqrt(ax * ax + ay * ay) - reach - grown;
    const double ex = ax - o.size, ey = ay - o.size;
    if (ex <= 0.0 && ey <= 0.0) return std::max(ex, ey) - reach - grown;
    const double ux = std::max(ex, 0.0), uy = std::max(ey, 0.0);
    return std::sqrt(ux * ux + uy * uy) - reach - grown;
  }
  static double reach_of(const MovingObstacle& o, const Circle& d) noexcept {
    return o.shape == ObstacleShape::circle ? o.size + d.radius : d.radius;
  }
  double extra_of(const MovingObstacle& o) const noexcept {
    return (predict && c_.sweep_margin) ? 0.5 * (len(o.velocity) + o.growth_mps) * dt_ : 0.0;
  }

  /// 2a. The seed (kSeeded): the previous trajectory's argmin, evaluated first so that
  ///     the skipping limit is tight from the start. It is one of this trajectory's
  ///     clearances (or, for an obstacle the broad phase dropped, one above the cap and
  ///     every threshold), so min_cl below the cap and first_unsafe stay exact.
  void seed(const ClearanceHint& h) noexcept {
    if (!(h.source != -2 && h.pose >= 0 && h.pose < n_ && h.disc >= 0 && static_cast<std::size_t>(h.disc) < n_discs_))
      return;
    const auto j = static_cast<std::size_t>(h.disc);
    const DiscInfo di = disc(j);
    if (h.source == -1 && !c_.static_clearance.empty()) {
      const double cl = static_at(j, di.disc, h.pose);
      note(cl, -1, j, h.pose);
      if (cl < di.threshold) first_unsafe_ = std::min(first_unsafe_, h.pose);
    } else if (h.source >= 0 && static_cast<std::size_t>(h.source) < c_.moving.size()) {
      const auto idx = static_cast<std::size_t>(h.source);
      const MovingObstacle& o = c_.moving[idx];
      const double cl = moving_at(idx, j, di.disc, reach_of(o, di.disc), h.pose);
      note(cl, h.source, j, h.pose);
      if (cl < di.threshold + extra_of(o)) first_unsafe_ = std::min(first_unsafe_, h.pose);
    }
  }

  /// 2. Static obstacles, pose by pose with skipping: Lipschitz skipping as for moving
  ///    obstacles below, with the bound's slack L: bound(q') >= bound(q) - |q - q'| - L,
  ///    so after a pose whose bound exceeds lim + L by g, the next floor(g / step) poses
  ///    cannot fall below lim.
  void run_static() noexcept {
    if (c_.static_clearance.empty()) return;
    const double slack = c_.static_clearance.lipschitz_slack();
    const int n = n_;
    for (std::size_t j = 0; j < n_discs_; ++j) {
      const DiscInfo di = disc(j);
      const double inv_step = di.step > 0.0 ? 1.0 / di.step : 0.0;
      int k = 0;
      while (k < n) {
        const double cl = static_at(j, di.disc, k);
        note(cl, -1, j, k);
        if (cl < di.threshold) first_unsafe_ = std::min(first_unsafe_, k);
        const double gap = cl - std::max(std::min(min_cl_, cap_), di.threshold) - slack;
        if (gap <= 0.0) {
          ++k;
        } else if (di.step <= 0.0) {
          break;  // the disc does not move
        } else {
          k += 1 + static_cast<int>(std::min(gap * inv_step, static_cast<double>(n)));
        }
      }
    }
  }

  /// One visit of chain ch at pose k with clearance cl; advances ch.k.
  void advance(Chain& ch, int k, double cl) noexcept {
    note(cl, ch.idx, static_cast<std::size_t>(ch.jd), k);
    if (cl < ch.threshold) first_unsafe_ = std::min(first_unsafe_, k);
    const double gap = cl - std::max(std::min(min_cl_, cap_), ch.threshold);
    if (gap <= 0.0) {
      ch.k = k + 1;
    } else if (ch.step <= 0.0) {
      ch.k = n_;  // nothing moves: every later pose has the same clearance
    } else {
      // NB: gap > 0, so truncation is floor; the min keeps the int conversion safe.
      ch.k = k + 1 + static_cast<int>(std::min(gap * ch.inv_step, static_cast<double>(n_)));
    }
  }
  void visit(Chain& ch) noexcept {
    const int k = ch.k;
    advance(ch, k, moving_at(static_cast<std::size_t>(ch.idx), static_cast<std::size_t>(ch.jd), *ch.d, ch.reach, k));
  }
  /// NB: the chains are advanced round-robin, one visit each per round, so their
  /// sqrt/skip latencies overlap instead of adding up.
  void run_chains() noexcept {
    while (n_chains_ > 0) {
      for (int i = 0; i < n_chains_;) {
        Chain& ch = chains_[static_cast<std::size_t>(i)];
        visit(ch);
        if (ch.k >= n_) chains_[static_cast<std::size_t>(i)] = chains_[static_cast<std::size_t>(--n_chains_)];
        else ++i;
      }
    }
  }

  /// 3. Moving obstacles, one chain of visits per (obstacle, disc) pair, with Lipschitz
  ///    skipping: the distance between a disc and an obstacle changes by at most `step`
  ///    per pose (the disc's displacement plus the predicted obstacle's), so after a pose
  ///    with clearance cl > lim the next floor((cl - lim) / step) poses cannot reach lim.
  ///    lim = max(min(min_cl, cap), threshold) only decreases, so skipped poses stay
  ///    irrelevant: they could lower neither the capped clearance nor be unsafe.
  void run_moving() noexcept {
    const CriticContext& c = c_;
    const double dt = dt_;
    for (int j = 0; j < n_moving_; ++j) {
      const std::size_t idx = use_list_ ? listed_[static_cast<std::size_t>(j)].index : static_cast<std::size_t>(j);
      const MovingObstacle& o = c.moving[idx];
      const double o_speed = use_list_ ? listed_[static_cast<std::size_t>(j)].speed : len(o.velocity) + o.growth_mps;
      const double extra = (predict && c.sweep_margin) ? 0.5 * o_speed * dt : 0.0;  // = extra_of(o)
      for (std::size_t jd = 0; jd < n_discs_; ++jd) {
        const Circle& d = c.footprint[jd];
        const DiscInfo di = disc(jd);
        Chain ch;
        ch.d = &d;
        ch.threshold = di.threshold + extra;
        ch.step = di.step + (predict ? o_speed * dt : 0.0);  // disc step + obstacle step
        ch.inv_step = ch.step > 0.0 ? 1.0 / ch.step : 0.0;
        ch.reach = reach_of(o, d);
        ch.idx = static_cast<int>(idx);
        ch.jd = static_cast<int>(jd);
        ch.k = 0;
        // NB: with the limit the seed and the static pass leave, an obstacle whose box
        // bound already exceeds it needs no visit at all (1e-9: the bound's round-off).
        if (kSeeded && use_list_ &&
            listed_[static_cast<std::size_t>(j)].lb - 1e-9 > std::max(std::min(min_cl_, cap_), ch.threshold))
          continue;
        if (use_cache_) {
          advance(ch, 0, c.start_cache.moving_clearance[idx * n_discs_ + jd]);
          if (ch.k >= n_) continue;
        }
        if (n_chains_ == kMaxChains) run_chains();  // full: drain, then keep filling
        chains_[static_cast<std::size_t>(n_chains_++)] = ch;
      }
    }
    run_chains();
  }

  const Trajectory& t_;
  const CriticContext& c_;
  const int n_;
  const double dt_, speed_, abs_wz_;
  const std::size_t n_discs_;
  const double cap_;
  double max_step_ = 0.0, max_turn_ = 0.0;
  std::array<Listed, kMaxListed> listed_;
  int n_listed_ = 0;
  bool use_list_ = true;
  int n_moving_ = 0;
  std::array<DiscInfo, kMaxDiscs> discs_buf_;
  bool use_cache_ = false;
  double min_cl_ = 1e300;
  int first_unsafe_;
  int arg_src_ = -2, arg_disc_ = 0, arg_pose_ = 0;  ///< where min_cl_ was found (kSeeded)
  std::array<Chain, kMaxChains> chains_;
  int n_chains_ = 0;
};

template <bool kPredict, bool kSingle, bool kSeeded>
ClearanceEval evaluate_impl(const Trajectory& t, const CriticContext& c, ClearanceHint* hint) noexcept {
  return ClearanceWalk<kPredict, kSingle, kSeeded>(t, c).run(hint);
}

}  // namespace

ClearanceEval ClearanceCritic::evaluate(const Trajectory& t, const CriticContext& c) const noexcept {
  const bool single = c.footprint.size() == 1 && c.footprint[0].center == Vec2{};
  if (c.predict_moving)
    return single ? evaluate_impl<true, true, false>(t, c, nullptr) : evaluate_impl<true, false, false>(t, c, nullptr);
  return single ? evaluate_impl<false, true, false>(t, c, nullptr) : evaluate_impl<false, false, false>(t, c, nullptr);
}

ClearanceEval ClearanceCritic::evaluate(const Trajectory& t, const CriticContext& c, ClearanceHint& hint) const noexcept {
  const bool single = c.footprint.size() == 1 && c.footprint[0].center == Vec2{};
  if (c.predict_moving)
    return single ? evaluate_impl<true, true, true>(t, c, &hint) : evaluate_impl<true, false, true>(t, c, &hint);
  return single ? evaluate_impl<false, true, true>(t, c, &hint) : evaluate_impl<false, false, true>(t, c, &hint);
}

void fill_start_cache(const CriticContext& c, const Pose2& start, std::vector<double>& static_storage,
                      std::vector<double>& moving_storage, StartCache& cache) {
  const double cs = std::cos(start.theta), sn = std::sin(start.theta);
  static_storage.clear();
  moving_storage.clear();
  for (const Circle& d : c.footprint) {
    const Vec2 q{start.x + cs * d.center.x - sn * d.center.y, start.y + sn * d.center.x + cs * d.center.y};
    static_storage.push_back(c.static_clearance.empty() ? 1e300 : c.static_clearance.lower_bound(q) - d.radius);
  }
  for (const MovingObstacle& o : c.moving)
    for (const Circle& d : c.footprint) {
      const Vec2 q{start.x + cs * d.center.x - sn * d.center.y, start.y + sn * d.center.x + cs * d.center.y};
      moving_storage.push_back(signed_distance(o, o.position, q) - d.radius);
    }
  cache.valid = true;
  cache.pose = start;
  cache.static_clearance = static_storage;
  cache.moving_clearance = moving_storage;
}

double ClearanceCritic::score(const Trajectory& t, const CriticContext& c) const noexcept {
  return std::clamp(evaluate(t, c).min_clearance, 0.0, c.clearance_cap_m);
}

double VelocityCritic::score(const Trajectory& t, const CriticContext&) const noexcept {
  if (measure == VelocityMeasure::forward_speed) return std::max(0.0, t.twist.vx);
  return len(t.twist.vx, t.twist.vy);
}

double GuidanceCritic::score(const Trajectory& t, const CriticContext& c) const noexcept {
  if (c.path == nullptr || c.path->empty() || t.poses.empty()) return 0.0;
  const Vec2 end = t.poses.back().position();
  const PathProjection pr = c.path_window.empty() ? c.path->project(end, c.path_s_lo, c.path_s_hi)
                                                  : GlobalPath::project_onto(c.path_window, end);
  return progress_weight * (pr.s - c.path_s0) - deviation_weight * pr.distance;
}

double GuidanceCritic::score(const Trajectory& t, const CriticContext& c, int& hint) const noexcept {
  if (c.path_blocks.empty() || c.path_window.empty()) return score(t, c);
  if (c.path == nullptr || c.path->empty() || t.poses.empty()) return 0.0;
  const PathProjection pr = GlobalPath::project_onto(c.path_window, c.path_blocks, t.poses.back().position(), hint);
  return progress_weight * (pr.s - c.path_s0) - deviation_weight * pr.distance;
}

double PassageAlignCritic::score(const Trajectory& t, const CriticContext& c) const noexcept {
  if (c.path == nullptr || c.path->empty() || t.poses.empty() || c.static_clearance.empty()) return cap_m;
  const Pose2& end = t.poses.back();
  const PathProjection pr = c.path_window.empty() ? c.path->project(end.position(), c.path_s_lo, c.path_s_hi)
                                                  : GlobalPath::project_onto(c.path_window, end.position());
  const double cs = std::cos(end.theta), sn = std::sin(end.theta);
  const double length = c.path->length();
  const int k_max = step_m > 0.0 ? static_cast<int>(std::floor(lookahead_m / step_m + 1e-9)) : 0;
  double sum = 0.0;
  int count = 0;
  for (int k = 0; k <= k_max; ++k) {
    const double s = pr.s + k * step_m;
    if (k > 0 && s > length + 1e-9) break;
    const Vec2 q = c.path->point_at(s);
    double cl = 1e300;
    for (const Circle& d : c.footprint) {
      const Vec2 p{q.x + cs * d.center.x - sn * d.center.y, q.y + sn * d.center.x + cs * d.center.y};
      cl = std::min(cl, c.static_clearance.lower_bound(p) - d.radius);
    }
    sum += std::clamp(cl, 0.0, cap_m);
    ++count;
  }
  return count > 0 ? sum / count : cap_m;
}

}  // namespace chargenav
