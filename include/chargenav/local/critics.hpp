#pragma once
/// The DWA's critics (SPEC section 3; docs/dwa.md, "Critics").
///
/// A critic scores every candidate of a cycle; its *raw* score is higher = better
/// (Fox et al.'s convention). The planner normalises raw scores over the admissible
/// samples and adds them, each times its critic's weight. Two kinds:
///   - the built-in critics (head, dist, vel, goal, align): small value types that own
///     their options and weight and meet the BuiltinCritic concept; the planner runs
///     them as one statically dispatched set (DwaCritics), no virtual call per sample;
///   - user critics (local/user_critic.hpp), written outside the library: one
///     type-erased call per critic per cycle, scoring a CriticBatch (every rollout pose
///     of every candidate).
/// A critic can be tested alone with a hand-made CriticContext.
#include <array>
#include <concepts>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/local/global_path.hpp"
#include "chargenav/local/obstacles.hpp"
#include "chargenav/local/trajectory.hpp"
#include "chargenav/robot/footprint.hpp"

namespace chargenav {

/// The index of a built-in critic's raw and normalised scores (DwaCandidate), in
/// DwaCritics' order.
enum class CriticId : int { head = 0, dist = 1, vel = 2, goal = 3, align = 4 };

/// Clearances at the start pose, which every candidate of a cycle shares: filled once
/// per cycle by the planner (DwaPlanner::plan), so that each rollout's pose 0 costs
/// nothing. Used only when `valid` and `pose` equals the trajectory's first pose.
struct StartCache {
  bool valid = false;
  Pose2 pose{};
  /// Per footprint disc: StaticClearance::lower_bound(disc centre) - radius.
  std::span<const double> static_clearance{};
  /// [obstacle i * discs + disc j]: signed_distance(moving[i], its position now, disc centre) - radius.
  std::span<const double> moving_clearance{};
};

/// Everything the critics read for one planning cycle. DwaPlanner::plan() builds it
/// from a DwaContext and the options; tests fill it by hand. NB: it only holds views;
/// what they point to must outlive the scoring.
struct CriticContext {
  // --- head ---
  Vec2 target{};  ///< the local target the heading critic aims at (world)

  // --- dist (and admissibility) ---
  StaticClearance static_clearance{};           ///< known static obstacles (lower bound)
  std::span<const MovingObstacle> moving{};     ///< moving obstacles (exact shapes)
  std::span<const Circle> footprint{};          ///< body-frame covering discs (robot/footprint.hpp)
  /// false (traditional): moving obstacles stay where they are now; true (improved):
  /// at rollout time t each is at position + velocity * t (constant-velocity prediction).
  bool predict_moving = false;
  double clearance_cap_m = 1.5;  ///< the dist critic's cap (m)
  double safety_margin_m = 0.0;  ///< a pose is unsafe when its clearance < this (+ sweep margin)
  /// Also require half the per-step displacement of each disc (and of a predicted
  /// obstacle) as clearance, so the motion *between* two safe poses is safe too.
  bool sweep_margin = true;

  // --- goal (global guidance) ---
  const GlobalPath* path = nullptr;  ///< null: the guidance critic scores 0
  double path_s0 = 0.0;              ///< arc length of the current pose's projection
  double path_s_lo = 0.0;            ///< projection window for trajectory ends [s_lo, s_hi]
  double path_s_hi = 0.0;
  /// Optional: path->window_segments(path_s_lo, path_s_hi) precomputed once per cycle
  /// (the planner fills it); empty = the critic projects with path->project().
  std::span<const PathSegment> path_window{};
  /// Optional: GlobalPath::block_segments(path_window) (the planner fills it), for the
  /// pruned projection of GuidanceCritic::score with a hint.
  std::span<const PathBlock> path_blocks{};

  // --- per-cycle cache ---
  StartCache start_cache{};  ///< optional; see StartCache
};

/// Which poses of a rollout a critic reads. The planner's batch path keeps only each
/// rollout's end pose unless a critic of the cycle reads the whole rollout (then every
/// pose of every candidate is stored for it, CriticBatch).
enum class RolloutUse {
  end_pose,  ///< only the last pose (and the twist)
  whole,     ///< every pose
};

/// A batch view of one cycle's candidates: the twist and every rollout pose of each.
/// NB: views the planner's buffers; valid during the scoring call only.
struct CriticBatch {
  std::span<const Twist2> twists{};  ///< candidate i's twist
  std::span<const Pose2> poses{};    ///< [i * poses_per_rollout + k], k = 0 (the start) .. horizon / dt
  int poses_per_rollout = 0;
  double dt = 0.0;  ///< rollout step (s)

  std::size_t size() const noexcept { return twists.size(); }
  /// Candidate i's rollout poses.
  std::span<const Pose2> rollout(std::size_t i) const noexcept {
    const auto n = static_cast<std::size_t>(poses_per_rollout);
    return poses.subspan(i * n, n);
  }
  /// Candidate i as a Trajectory (what a built-in critic's score() takes).
  Trajectory trajectory(std::size_t i) const noexcept { return {twists[i], dt, rollout(i)}; }
};

/// Fills `cache` (and its storage) for trajectories starting at `start` under `c`.
/// NB: `c.footprint`, `c.moving` and `c.static_clearance` must be final.
void fill_start_cache(const CriticContext& c, const Pose2& start, std::vector<double>& static_storage,
                      std::vector<double>& moving_storage, StartCache& cache);

// ---------------------------------------------------------------------------
// head

enum class HeadingReference {
  /// The direction of the world velocity at the trajectory end, theta_N + atan2(vy, vx)
  /// (the paper: "the angle between the robot's velocity direction and the target");
  /// falls back to the body heading for a twist with no translation. (default)
  velocity_direction,
  /// The body heading theta_N (Fox et al.'s original; equal for a unicycle driving forward).
  body_heading,
};

/// head = 1 - |wrap(phi - psi)| / pi in [0, 1], where phi = bearing from the trajectory's
/// end point to the target and psi the reference direction at the end; 1 when the end
/// point is on the target. (Fox et al. use 180 deg - angle; the sum normalisation
/// makes the two identical.)
struct HeadingCritic {
  static constexpr CriticId kId = CriticId::head;
  static constexpr std::string_view kName = "head";
  static constexpr bool kSigned = false;
  static constexpr RolloutUse kReads = RolloutUse::end_pose;
  HeadingReference reference = HeadingReference::velocity_direction;
  /// alpha (alpha0 of alpha(d): the planner scales it per cycle, DynamicHeadingOptions).
  double weight = 0.05;
  double score(const Trajectory& t, const CriticContext& c) const noexcept;
  /// The same with cos/sin of the end heading given (the planner's samples share a
  /// few end headings: one per turn rate).
  double score(const Trajectory& t, const CriticContext& c, double cos_end, double sin_end) const noexcept;
};

// ---------------------------------------------------------------------------
// dist

struct ClearanceEval {
  /// min over the poses and footprint discs of the disc clearance (m) to the static
  /// lower bound and the moving obstacles; negative = overlap. NB: exact (relative to
  /// the view) below the cap; values above the cap are only guaranteed to be >= cap.
  double min_clearance = 1e300;
  /// Index of the first unsafe pose (clearance < safety margin + sweep margin), or
  /// poses.size() when all are safe.
  int first_unsafe = 0;
  /// The rollout time up to which the trajectory is known safe: (first_unsafe - 1) dt,
  /// or the duration when all poses are safe; negative when the start pose is unsafe.
  double safe_time = 0.0;
};

/// Where a trajectory's smallest clearance was found: a seed for the next, similar
/// trajectory (the planner's samples come in neighbouring order). Evaluated first, it
/// gives the skipping a tight limit from the start; the result does not depend on it.
struct ClearanceHint {
  int source = -2;  ///< -2: none; -1: the static bound; i >= 0: CriticContext::moving[i]
  int disc = 0;     ///< footprint disc
  int pose = 0;     ///< pose index
};

/// dist = min(cap, max(0, min_clearance)): the trajectory's clearance to obstacles as
/// seen now (traditional) or as predicted along the horizon (predict_moving).
struct ClearanceCritic {
  static constexpr CriticId kId = CriticId::dist;
  static constexpr std::string_view kName = "dist";
  static constexpr bool kSigned = false;
  /// NB: the planner evaluates the clearance on whole rollouts before the scoring step
  /// (evaluate(), or the batch's local/clearance_batch.hpp) and takes the dist score
  /// from that evaluation, so the scoring step needs no more than the end pose.
  static constexpr RolloutUse kReads = RolloutUse::end_pose;
  double weight = 0.2;  ///< beta
  ClearanceEval evaluate(const Trajectory& t, const CriticContext& c) const noexcept;
  /// The same evaluation seeded with `hint` (then overwritten with this trajectory's
  /// argmin): first_unsafe, safe_time and a min_clearance below the cap are identical
  /// to evaluate(t, c); a min_clearance above the cap may differ (either only
  /// guarantees >= cap there).
  ClearanceEval evaluate(const Trajectory& t, const CriticContext& c, ClearanceHint& hint) const noexcept;
  double score(const Trajectory& t, const CriticContext& c) const noexcept;
};

// ---------------------------------------------------------------------------
// vel

enum class VelocityMeasure {
  translational_speed,  ///< hypot(vx, vy) (default; a holonomic robot's speed)
  forward_speed,        ///< max(0, vx) (Fox et al.'s v for a unicycle)
};

struct VelocityCritic {
  static constexpr CriticId kId = CriticId::vel;
  static constexpr std::string_view kName = "vel";
  static constexpr bool kSigned = false;
  static constexpr RolloutUse kReads = RolloutUse::end_pose;
  VelocityMeasure measure = VelocityMeasure::translational_speed;
  double weight = 0.1;  ///< gamma
  double score(const Trajectory& t, const CriticContext& c) const noexcept;
};

// ---------------------------------------------------------------------------
// goal (global guidance, the improved DWA's new term)

/// goal = progress_weight * (s_N - s0) - deviation_weight * e_N, where (s_N, e_N) is the
/// projection of the trajectory's end point onto the global path within
/// [path_s_lo, path_s_hi] (arc length, distance) and s0 the current pose's: reward for
/// progress along the path minus a penalty for leaving it. Metres; can be negative
/// (the planner's sum normalisation shifts it by its minimum, docs/dwa.md). 0 without a path.
struct GuidanceCritic {
  static constexpr CriticId kId = CriticId::goal;
  static constexpr std::string_view kName = "goal";
  static constexpr bool kSigned = true;  ///< progress minus deviation: can be negative
  static constexpr RolloutUse kReads = RolloutUse::end_pose;
  double progress_weight = 1.0;
  double deviation_weight = 1.0;
  double weight = 0.0;  ///< delta
  double score(const Trajectory& t, const CriticContext& c) const noexcept;
  /// The same score, projecting with c.path_blocks (when filled) from the segment
  /// `hint` (then set to this end point's nearest: the next, neighbouring trajectory's seed).
  double score(const Trajectory& t, const CriticContext& c, int& hint) const noexcept;
};

// ---------------------------------------------------------------------------
// align (footprint alignment with the passage ahead; holonomic bases)

/// align = the mean, over the global path ahead of the trajectory's end, of the
/// clearance the footprint would have there if it kept the end's heading:
///   s_N = projection of the end point onto the path (within [path_s_lo, path_s_hi]),
///   q_k = path point at s_N + k step_m, k = 0..K, K = floor(lookahead_m / step_m),
///         stopping at the path's end (at least q_0),
///   c_k = min over the footprint discs placed at (q_k, theta_N) of
///         StaticClearance::lower_bound(disc centre) - radius (the dist critic's bound),
///   align = mean_k clamp(c_k, 0, cap_m)   (m, in [0, cap_m]).
/// A heading that fits the passage ahead scores up to cap_m; where every heading leaves
/// at least cap_m the critic is constant (cap_m) and so chooses nothing: it only acts in
/// passages narrower than the footprint's widest cross-section + 2 cap_m. Why: a
/// holonomic base's heading critic judges the velocity direction, so nothing else turns
/// a rectangular body into line with a gap it must pass (it stops in front of it with
/// the body across). cap_m when there is no path or no static map; the planner does not
/// call it for a single centred disc (every heading is the same).
struct PassageAlignCritic {
  static constexpr CriticId kId = CriticId::align;
  static constexpr std::string_view kName = "align";
  static constexpr bool kSigned = false;
  static constexpr RolloutUse kReads = RolloutUse::end_pose;
  double lookahead_m = 1.0;
  double step_m = 0.1;
  double cap_m = 0.1;
  double weight = 0.0;  ///< epsilon
  double score(const Trajectory& t, const CriticContext& c) const noexcept;
};

/// What the planner requires of a built-in critic: its id (the index of its raw and
/// normalised scores in DwaCandidate), its name (traces, JSON, Python), whether its raw
/// score can be negative (then the sum normalisation shifts it), which poses it reads,
/// its weight, and a raw score per trajectory.
template <class C>
concept BuiltinCritic = requires(const C& c, const Trajectory& t, const CriticContext& cc) {
  { C::kId } -> std::convertible_to<CriticId>;
  { C::kName } -> std::convertible_to<std::string_view>;
  { C::kSigned } -> std::convertible_to<bool>;
  { C::kReads } -> std::convertible_to<RolloutUse>;
  { c.weight } -> std::convertible_to<double>;
  { c.score(t, cc) } -> std::convertible_to<double>;
};

/// The built-in critic types, in CriticId order, and what the planner needs of them as
/// a whole (compile time).
template <BuiltinCritic... C>
struct CriticList {
  static constexpr int size = sizeof...(C);
  static constexpr std::array<std::string_view, sizeof...(C)> names{C::kName...};
  static constexpr std::array<bool, sizeof...(C)> is_signed{C::kSigned...};
  static constexpr bool reads_whole_rollout = ((C::kReads == RolloutUse::whole) || ...);
  /// Each critic's kId is its place in the list.
  static constexpr bool ids_in_order() noexcept {
    int i = 0;
    return ((static_cast<int>(C::kId) == i++) && ...);
  }
};

/// The built-in critic set the planner runs (static dispatch), one configured value of
/// each critic (its weight and options: DwaOptions::critics). Traditional and improved
/// are two configurations of it (goal and align weigh 0 in the traditional set).
///
/// Adding a built-in critic touches this file and src/local/critics.cpp only
/// (docs/architecture.md, "Adding a critic to the DWA"): its struct and CriticId above,
/// a member here, in each() and in List; its score() and its declared options
/// (visit_critics) in critics.cpp.
struct DwaCritics {
  HeadingCritic head{};
  ClearanceCritic dist{};
  VelocityCritic vel{};
  GuidanceCritic goal{};
  PassageAlignCritic align{};

  using List = CriticList<HeadingCritic, ClearanceCritic, VelocityCritic, GuidanceCritic, PassageAlignCritic>;

  /// Calls f(critic) for each built-in critic, in CriticId order.
  template <class F>
  void for_each(F&& f) const {
    each(*this, f);
  }
  template <class F>
  void for_each(F&& f) {
    each(*this, f);
  }
  /// The weights, indexed by CriticId.
  std::array<double, List::size> weights() const {
    std::array<double, List::size> w{};
    for_each([&](const auto& c) { w[static_cast<int>(c.kId)] = c.weight; });
    return w;
  }
  /// Whether some built-in critic reads whole rollouts (then the batch stores them).
  static constexpr bool reads_whole_rollout() noexcept { return List::reads_whole_rollout; }

 private:
  /// The one list of the members (const or not).
  template <class Self, class F>
  static void each(Self& self, F& f) {
    f(self.head);
    f(self.dist);
    f(self.vel);
    f(self.goal);
    f(self.align);
  }
};
static_assert(DwaCritics::List::ids_in_order(), "a built-in critic's kId is its place in DwaCritics::List");

/// The number of built-in critics (the columns of DwaCandidate::raw and normalised).
inline constexpr int kCriticCount = DwaCritics::List::size;
/// A built-in critic's name ("head", "dist", ...), from its kName.
constexpr std::string_view critic_name(CriticId id) noexcept {
  const auto i = static_cast<std::size_t>(id);
  return i < DwaCritics::List::names.size() ? DwaCritics::List::names[i] : std::string_view("?");
}
/// Whether a critic's raw score can be negative (then the sum normalisation shifts it).
constexpr bool critic_is_signed(CriticId id) noexcept {
  const auto i = static_cast<std::size_t>(id);
  return i < DwaCritics::List::is_signed.size() && DwaCritics::List::is_signed[i];
}

/// The critics' own declared options (core/options.hpp), under DwaOptions' `critics.`:
/// the place of a new built-in critic's weight and options (`critics.<name>.weight`,
/// ...), declared in src/local/critics.cpp's visit_critics. NB: the five of issue 11
/// keep their older names (weights.alpha, heading_reference, guidance.progress_weight,
/// ...), declared with DwaOptions (src/local/local_options.cpp) in the docs' order.
const OptionSet<DwaCritics>& critic_option_set();

}  // namespace chargenav
