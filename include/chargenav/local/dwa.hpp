#pragma once
/// The Dynamic Window Approach, traditional and improved (SPEC section 3; paper
/// section 3; docs/dwa.md). Shaped like Nav2's DWB without the framework: a
/// trajectory generator (local/trajectory.hpp), a rollout into preallocated buffers,
/// the admissible set, a set of weighted built-in critics (local/critics.hpp) and
/// any user critics (local/user_critic.hpp, DwaPlanner::add_critic).
///
/// One cycle, DwaPlanner::plan():
///   1. sample the dynamic window (Vs ∩ Vd, wheel-speed limit) -> twists;
///   2. roll each twist out over the horizon with the motion model;
///   3. evaluate clearance once per trajectory: its dist score and its admissibility
///      (it can stop before its first unsafe pose: SPEC's v <= sqrt(2 dist a_brake));
///   4. raw critic scores, normalised over the admissible samples (sigma), weighted:
///        traditional  G   = alpha head + beta dist + gamma vel
///        improved     G_N = alpha(d) head + beta dist + gamma vel + delta goal
///                           (+ epsilon align: the footprint's fit in the passage ahead)
///      (+ constant-velocity prediction of moving obstacles in dist/admissibility)
///      (+ each user critic's weight times its normalised score);
///   5. the admissible sample with the highest G (ties: lowest index); none -> stop
///      (with stand_still.only_when_blocked, not a standing one while the way is free).
#include <array>
#include <optional>
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/local/clearance_batch.hpp"
#include "chargenav/local/critics.hpp"
#include "chargenav/local/global_path.hpp"
#include "chargenav/local/obstacles.hpp"
#include "chargenav/local/trajectory.hpp"
#include "chargenav/local/user_critic.hpp"
#include "chargenav/robot/motion.hpp"
#include "chargenav/robot/robot_model.hpp"

namespace chargenav {

struct RolloutOptions {
  double horizon_s = 2.0;  ///< simulated time per candidate (s)
  double dt_s = 0.1;       ///< rollout step (s); the horizon must be a multiple within 1e-9
  Integrator integrator = Integrator::euler;  ///< SPEC motion model (default) or exact arcs
};

struct SafetyOptions {
  double clearance_cap_m = 1.5;  ///< the dist critic's cap (Fox et al. cap it too)
  double safety_margin_m = 0.0;  ///< extra clearance required of every rollout pose
  bool sweep_margin = true;      ///< see CriticContext::sweep_margin
  /// The map's outer edge counts as an obstacle (the robot must stay on the map).
  bool outside_map_blocked = true;
  StaticBound static_bound = StaticBound::half_diagonal;
  /// A second, finer cover of a rectangular footprint for the cycles whose start the
  /// robot's own cover calls unsafe: `fine_rows` rows of discs (Footprint::covering_rows,
  /// its automatic count), 0 = none. When the fine cover finds the start safe, the cycle
  /// is judged with it. NB: each cover holds the rectangle, so a pose safe under either
  /// is safe; one row of discs overhangs the rectangle's ends by 0.14-0.17 m (0.6 x 0.5 m),
  /// two rows by 0.06 m, so a robot whose end faced a wall 0.1 m away was judged in
  /// collision, every sample inadmissible, and it stood until the recovery gave up
  /// (parking_garage under realistic). Only there: the fine cover everywhere let the DWA
  /// drive closer to posts, into nooks it could not turn out of (tb3_sandbox 49 -> 24/50).
  int fine_rows = 0;
};

/// What "the distance d to the target" of alpha(d) is measured to.
enum class HeadingDistanceTo {
  goal,          ///< the final goal (DwaContext::goal, else the local target) (default)
  local_target,  ///< the current local target
};

/// Improvement 1: alpha(d) = alpha0 * (1 + gain * exp(-d / decay_m)), d = distance from
/// the robot to the target; grows from alpha0 far away to alpha0 (1 + gain) at the target.
struct DynamicHeadingOptions {
  bool enabled = false;
  double gain = 2.0;     ///< k: alpha at the target is (1 + k) alpha0
  double decay_m = 1.5;  ///< d0 (m): distance scale of the growth
  HeadingDistanceTo distance_to = HeadingDistanceTo::goal;
};

/// Improvement 2: the global guidance term (GuidanceCritic, DwaOptions::critics.goal:
/// its weight delta and its progress and deviation weights).
struct GuidanceOptions {
  bool enabled = false;
  /// Trajectory ends are projected onto [s0 - lookback_m, s0 + reach + lookahead_margin_m],
  /// reach = the fastest sample's translation over the horizon.
  double lookback_m = 0.5;
  double lookahead_margin_m = 1.0;
  /// With a hint (DwaContext::path_hint_s >= 0) the pose is projected within
  /// [hint - hint_window_m, hint + hint_window_m]; without one, onto the whole path.
  double hint_window_m = 2.0;
};

/// The passage-alignment term (PassageAlignCritic, DwaOptions::critics.align: its weight
/// epsilon, lookahead, step and cap): turns a
/// holonomic base with a non-round footprint into line with a narrow passage on the
/// global path ahead before it gets there. Used only when enabled, with a path, for a
/// holonomic robot (a differential drive's heading is its direction of travel, which
/// head and guidance already steer) whose footprint is not one centred disc.
struct PassageAlignOptions {
  bool enabled = false;
};

/// When standing still may win. With the sum normalisation the dist critic rewards the
/// clearance a robot already has, so in front of a passage narrower than its
/// surroundings the zero twist (which keeps today's clearance) beats every sample that
/// enters it, cycle after cycle, although nothing blocks the way. With
/// only_when_blocked, a sample that neither translates nor turns is not selected while
/// some admissible sample translates and makes progress along the global path (its
/// goal critic, progress minus deviation, exceeds min_progress_m): the robot stops only
/// when it is blocked (every sample that would progress is inadmissible). Nav2's DWB
/// gets the same by never generating twists below its minimum speeds. Needs the guidance
/// term (a path); otherwise inactive.
struct StandStillOptions {
  bool only_when_blocked = false;
  double min_progress_m = 0.05;  ///< goal critic (m over the horizon) that counts as progress
};

/// What to do when no sample is admissible (or the pose itself is unsafe). Off: brake
/// (stop_mode). On: an evasive manoeuvre, "the motion that gains clearance fastest".
/// Targets v* on a grid over the robot's whole velocity bounds (Vs, not only the
/// window; targets the wheel limit forbids are dropped, the zero twist is always one)
/// are each driven to at the acceleration limits (the twist moves toward v* by a_i dt
/// per axis every rollout step, accelerate_toward, then holds it; exact arcs), and
/// judged over rollout poses 1..steps against the static bound and the moving
/// obstacles (predicted when predict_moving): first by how long the
/// manoeuvre stays safe (its time to the first unsafe pose, by the DWA's conservative
/// clearance), then by its smallest clearance. The command is the manoeuvre's first
/// step, which lies in the dynamic window. A Mecanum base thus strafes out of the way
/// of what keeps coming, or flees along its path when it cannot get out of it, and
/// backs away from a wall it is too close to, instead of waiting to be hit.
struct EscapeOptions {
  bool enabled = false;
  int steps = 20;  ///< rollout poses (after the start) a manoeuvre is judged over (capped at the horizon)
  /// Target values per axis, evenly spaced over Vs including both ends.
  struct Targets {
    int vx = 7;
    int vy = 7;  ///< holonomic robots only
    /// Three: -wz_max, 0, wz_max. Finer turning targets made it worse: turning swings a
    /// rectangle's corners, which the covering discs the clearance is judged on only bound.
    int wz = 3;
  } targets;
  /// Rank manoeuvres by how long they stay clear of the *static* obstacles first, then
  /// by how long they stay safe of everything, then by their smallest clearance. A
  /// static contact is certain; a predicted moving obstacle (a track grown by its
  /// uncertainty) is not: ranked together, a manoeuvre fled a tracked disc into a post
  /// (map_circular under the lidar). false (the default, and the traditional preset,
  /// which does not escape): one ranking over both; improved_dwa() sets it (0.14).
  bool static_first = false;
  /// When the start pose is already unsafe (DwaStatus::start_in_collision), rank
  /// manoeuvres by how soon they leave the unsafe region for good (the first pose from
  /// which every later one is safe: sooner is better; the static obstacles first with
  /// static_first), then by the clearance of their last pose. The time to the first
  /// unsafe pose, the ranking otherwise, is 0 for every manoeuvre then, and the smallest
  /// clearance is that of the poses still overlapping: it hardly differs between them
  /// (the static bound is read per cell), so the zero twist won the tie and the robot
  /// stood, its covering discs a centimetre into a wall, until the recovery gave up.
  /// false: the one ranking for both cases (before 0.14).
  bool exit_first = false;
};

/// Size limits, checked by DwaOptions::validate() (so before DwaPlanner allocates its
/// buffers): a scenario asking for 10^9 samples is refused with the field and the limit
/// named instead of failing with bad_alloc. Raise them when more is really needed.
struct DwaLimits {
  /// samples.vx * samples.vy * samples.wz (+ the brake sample); vy counts for every robot.
  /// Default 100000 (the presets use 2001; a candidate is about 130 bytes).
  long long max_samples = 100000;
  /// samples * (horizon_s / dt_s + 1): the rollout pose buffer (24 bytes a pose).
  /// Default 2^24 = 16,777,216 poses (384 MiB; the presets use 42,021).
  long long max_rollout_poses = 1LL << 24;
};

/// sigma, the per-critic normalisation over the admissible samples.
enum class Normalisation {
  /// x_i / sum_j x_j (Fox et al.; the MATLAB DWA the paper follows). Signed critics
  /// (goal) are first shifted by their minimum so that all values are >= 0. (default)
  sum,
  min_max,  ///< (x_i - min) / (max - min) (Nav2-style)
  none,     ///< raw values
};

enum class StopMode {
  proportional,  ///< brake_proportional: stays on the current path (default)
  per_axis,      ///< brake_per_axis: each axis as fast as possible
};

struct DwaOptions {
  /// T of the dynamic window [v - a T, v + a T]: the time until the next command (s).
  double control_period_s = 0.1;
  SamplingOptions samples{};
  RolloutOptions rollout{};
  SafetyOptions safety{};
  /// The built-in critics, each with its weight and options (local/critics.hpp). The
  /// weights of SPEC's G and G_N (with the sum normalisation only their ratios matter):
  /// (alpha, beta, gamma) = (0.05, 0.2, 0.1) by default, those of the widely used MATLAB
  /// DWA (A. Sakai's "evalParam"), the paper gives none; delta (goal) and epsilon
  /// (align) are 0 unless guidance / align are on (docs/dwa.md, "Presets").
  DwaCritics critics{};
  Normalisation normalisation = Normalisation::sum;
  StopMode stop_mode = StopMode::proportional;  ///< the command when nothing is admissible
  DynamicHeadingOptions dynamic_heading{};      ///< improvement 1 (off)
  GuidanceOptions guidance{};                   ///< improvement 2 (off)
  PassageAlignOptions align{};                  ///< passage alignment (off)
  StandStillOptions stand_still{};              ///< when the zero twist may win (always)
  EscapeOptions escape{};                       ///< when nothing is admissible (brake)
  /// Improvement 3: moving obstacles at position + velocity * t along the rollout
  /// (off: at their current positions, the traditional "as seen now").
  bool predict_moving = false;
  DwaLimits limits{};  ///< buffer sizes validate() accepts

  /// Throws InvalidInput naming the first bad field (and, for sizes, the limit).
  void validate() const;
};

/// The declared options of DwaOptions (core/options.hpp): the scenario files' `dwa:`
/// keys and the JSON key `dwa` (`weights.alpha`, `samples.vx`, `horizon_s`, ...);
/// defaults from improved_dwa(). DwaOptions::validate() checks each against it.
const OptionSet<DwaOptions>& dwa_option_set();

/// Traditional DWA: G = sigma(alpha head + beta dist + gamma vel) with
/// alpha = 0.05, beta = 0.2, gamma = 0.1, no improvement (docs/dwa.md, "Presets").
DwaOptions traditional_dwa();
/// Improved DWA: traditional + alpha(d) (gain 2, decay 1.5 m) + global guidance
/// (delta = 0.2, progress 1, deviation 1) + constant-velocity prediction.
DwaOptions improved_dwa();

/// alpha(d) of DynamicHeadingOptions (alpha0 when disabled).
double heading_weight(double alpha0, const DynamicHeadingOptions& opt, double d) noexcept;

/// The input of one cycle. NB: views only; the pointed-to data must outlive plan().
struct DwaContext {
  Pose2 pose{};                ///< robot pose (world)
  Twist2 velocity{};           ///< current body twist
  Vec2 local_target{};         ///< where the heading critic aims (e.g. the next key point)
  std::optional<Vec2> goal{};  ///< final goal for alpha(d); unset = local_target
  const GlobalPath* path = nullptr;  ///< global path for the guidance term (may be null)
  /// Arc length near which the pose's projection is searched (e.g. the previous cycle's
  /// DwaResult::path_s0); < 0: search the whole path.
  double path_hint_s = -1.0;
  ObstacleView obstacles{};
};

enum class DwaStatus {
  ok,                  ///< `command` is the best admissible sample
  no_admissible,       ///< no sample can stop before its first unsafe pose: braking (or escaping)
  start_in_collision,  ///< the current pose is already unsafe (clearance bound < margin): braking (or escaping)
};
std::string_view to_string(DwaStatus s) noexcept;

/// One scored sample, kept for drawing and analysis.
struct DwaCandidate {
  Twist2 twist{};
  std::array<double, kCriticCount> raw{};         ///< indexed by CriticId
  std::array<double, kCriticCount> normalised{};  ///< sigma(raw) over the admissible set
  double total = 0.0;        ///< weighted sum of the normalised scores (G or G_N)
  bool admissible = false;
  double min_clearance = 0.0;  ///< ClearanceEval::min_clearance (m)
  double safe_time = 0.0;      ///< ClearanceEval::safe_time (s)
  double stop_time = 0.0;      ///< stopping_time_on_rollout (s)
  bool brake_sample = false;   ///< the appended brake_proportional sample
  /// The escape manoeuvre (EscapeOptions): twist = its first command, poses = the
  /// manoeuvre's (not a constant-twist rollout); never admissible, total 0.
  bool escape_manoeuvre = false;
};

class DwaPlanner;

/// The output of one cycle. NB: `candidates` and trajectory() view the planner's buffers
/// and stay valid until the next plan() or check() on the same planner, while the
/// planner is neither moved nor destroyed (copy what you keep).
struct DwaResult {
  DwaStatus status = DwaStatus::no_admissible;
  Twist2 command{};  ///< the twist to apply for the next control period
  int chosen = -1;   ///< index into candidates, -1 when braking or escaping
  /// Index into candidates of the escape manoeuvre commanded (EscapeOptions; the last
  /// candidate, `escape_manoeuvre` set, its poses the manoeuvre's), else -1.
  int escape = -1;
  Twist2 escape_target{};  ///< the manoeuvre's target twist v* (when escape >= 0)
  /// The robot's cover called the start unsafe and the cycle was judged with the fine
  /// cover (SafetyOptions::fine_rows), which did not.
  bool fine_cover = false;
  double heading_weight = 0.0;  ///< the alpha (or alpha(d)) used this cycle
  double path_s0 = 0.0;         ///< projection of the pose on the path (feed back as path_hint_s)
  std::span<const DwaCandidate> candidates{};
  int poses_per_trajectory = 0;  ///< horizon / dt + 1
  double dt = 0.0;

  /// Candidate i's rollout (0 <= i < candidates.size()), poses_per_trajectory poses.
  /// NB: a controller needs none of them, so plan() does not store the batch's
  /// rollouts (2001 x 21 poses, 1 MB a cycle); this rolls candidate i out again into
  /// the planner's buffer, bit for bit the poses plan() judged. Each call rewrites only
  /// candidate i's slot, so it is cheap for the few a tool draws, and calls for
  /// different candidates may not run concurrently on one result.
  Trajectory trajectory(int i) const;

  /// The user critics' scores (DwaPlanner::add_critic), [u * samples + i] for critic u
  /// and sample i (the escape manoeuvre, when there is one, has none); empty without.
  std::span<const double> user_raw{};
  std::span<const double> user_normalised{};

 private:
  friend class DwaPlanner;
  DwaPlanner* source_ = nullptr;  ///< the planner whose buffers this result views
};

/// A DWA controller instance: options, robot and reusable buffers.
/// NB: after the first plan() (warm-up) a cycle allocates nothing unless the number of
/// moving obstacles grows (or user critics are added: their normalisation's few
/// accumulators are allocated each cycle, besides what the critics themselves do).
class DwaPlanner {
 public:
  /// Validates both; throws InvalidInput.
  DwaPlanner(RobotModel robot, DwaOptions options);

  const RobotModel& robot() const noexcept { return robot_; }
  const DwaOptions& options() const noexcept { return options_; }
  std::span<const Circle> footprint_circles() const noexcept { return footprint_; }

  /// One cycle. Throws InvalidInput for a non-finite pose/velocity/target or a
  /// map/field mismatch in ctx.obstacles.
  DwaResult plan(const DwaContext& ctx);

  /// Checks one given twist (e.g. the final approach's, local/goal_approach.hpp) with
  /// exactly plan()'s rollout, footprint clearance and admissibility test. The result
  /// holds that one candidate (raw critic scores; normalised = raw, total = 0): status
  /// ok and command = `twist` when it is admissible, else plan()'s braking command and
  /// status. NB: no allocation after the first plan() (the same buffers).
  DwaResult check(const DwaContext& ctx, const Twist2& twist);

  /// DwaResult::trajectory(): candidate i of the last plan() or check().
  Trajectory trajectory(int i);

  /// The CriticContext plan() scores with (exposed for tests, tools and drawing).
  CriticContext critic_context(const DwaContext& ctx, double& path_s0);

  /// Adds a user critic to the set plan() scores with (after the built-in ones).
  /// Throws InvalidInput for an empty name or a weight that is negative or not finite.
  void add_critic(UserCritic critic);
  std::span<const UserCritic> user_critics() const noexcept { return user_critics_; }

 private:
  /// What one cycle's scoring depends on beyond the CriticContext (plan(), check()).
  struct Cycle {
    bool unsafe_now = false;  ///< the current pose is already unsafe (every sample inadmissible)
    bool use_goal = false;    ///< guidance enabled and a path given
    bool use_align = false;   ///< align active and a path given
    double alpha = 0.0;       ///< the heading weight, alpha(d) when dynamic
    std::array<double, kCriticCount> weight{};  ///< the built-in critics' weights this cycle
  };
  /// The cycle's flags and weights (calls start_unsafe()).
  Cycle cycle(const DwaContext& ctx, const CriticContext& cc) const;
  /// plan()'s jobs, in order: sample the window into samples_; evaluate every sample
  /// (rollout, clearance, admissibility, built-in raw scores; true when by the batch);
  /// the user critics' raw scores; normalise, weight and select (the chosen index or
  /// -1); the fallback when nothing is admissible (brake, or escape()).
  void sample(const DwaContext& ctx);
  bool evaluate_samples(const DwaContext& ctx, const CriticContext& cc, const Cycle& cy);
  void score_user_critics(const CriticContext& cc);
  int normalise_and_select(const Cycle& cy);
  void fallback(const DwaContext& ctx, const CriticContext& cc, bool unsafe_now, DwaResult& res);
  /// The escape manoeuvre (EscapeOptions): the best target, appended as the last
  /// candidate and commanded, when there is one.
  void escape(const DwaContext& ctx, const CriticContext& cc, bool unsafe_now, DwaResult& res);
  /// The first of poses 1..n of `tr` from which every later pose is safe under `cc`
  /// (n + 1: the last pose is unsafe), judged one pose at a time from the end.
  int exit_index(const Trajectory& tr, const CriticContext& cc) const noexcept;
  /// The escape's target grid over Vs (the constructor's, fixed per planner).
  void make_escape_targets();
  /// Whether this planner's critics need every rollout pose stored (a user critic, or
  /// a built-in one reading whole rollouts).
  bool whole_rollouts() const noexcept { return DwaCritics::reads_whole_rollout() || !user_critics_.empty(); }

  /// True when the current pose is already unsafe (then every sample is inadmissible).
  bool start_unsafe(const DwaContext& ctx, const CriticContext& cc) const;
  /// plan()'s sines and cosines of one turn rate (Euler rollouts from one pose):
  /// of wz dt for the rollout and of the end heading for the heading critic.
  struct TurnTrig {
    double wz = 0.0;
    double cos_step = 1.0, sin_step = 0.0;
    bool end_known = false;  ///< cos_end/sin_end filled (after the first rollout)
    double cos_end = 1.0, sin_end = 0.0;
  };
  /// Rolls `tw` out into `buf` and fills `cand` (score()). The one evaluation plan()
  /// (without the batch) and check() share. With a hint (plan(): the previous sample's
  /// argmin) the clearance is seeded (ClearanceCritic::evaluate with a hint); with a
  /// TurnTrig the Euler rollout and the heading critic take its sines and cosines.
  void evaluate(DwaCandidate& cand, const Twist2& tw, std::span<Pose2> buf, const DwaContext& ctx,
                const CriticContext& cc, const Cycle& cy, ClearanceHint* hint = nullptr, TurnTrig* trig = nullptr,
                int* path_hint = nullptr) const;
  /// Fills `cand` from a rolled-out trajectory and its clearance: stop time,
  /// admissibility (NB: it can stop on its own curve before the first unsafe pose) and
  /// raw scores. evaluate() and the batch share it. NB: the batch passes the end pose
  /// alone unless whole_rollouts() (the built-in critics' kReads say what they need).
  void score(DwaCandidate& cand, const Trajectory& tr, const ClearanceEval& ce, const CriticContext& cc,
             const Cycle& cy, const TurnTrig* trig, int* path_hint) const;
  /// plan()'s evaluation with the batch (src/local/dwa_batch.cpp): per turn-rate group,
  /// the Euler rollouts, then the moving and the static obstacles' clearance of the
  /// group (local/clearance_batch.hpp), then each sample's scores.
  void evaluate_batch(const DwaContext& ctx, const CriticContext& cc, const Cycle& cy);
  /// evaluate_batch's steps: the samples grouped by turn rate (batch_.members); one
  /// group's rollout rows (batch_.x/y/theta, its largest heading step returned); and
  /// each member's scores from the group's clearance (poses_ filled when whole_rollouts()).
  void group_by_turn_rate();
  double roll_group(const DwaContext& ctx, std::span<const int> members, TurnTrig& trig, bool single);
  void score_group(const CriticContext& cc, const Cycle& cy, std::span<const int> members, TurnTrig& trig,
                   int& path_hint);
  /// The TurnTrig of `wz` in turn_trig_ (added when new).
  TurnTrig& turn_trig(double wz);
  /// The command when nothing is admissible: braking by stop_mode.
  Twist2 stop_command(const DwaContext& ctx) const;
  /// Drives from `v0` toward `target` at the acceleration limits into `out` (out[0] = pose).
  void manoeuvre(const Pose2& pose, const Twist2& v0, const Twist2& target, std::span<Pose2> out) const;

  RobotModel robot_;
  DwaOptions options_;
  DwaCritics critics_;
  std::vector<UserCritic> user_critics_;
  std::vector<double> user_raw_, user_normalised_;  ///< [u * samples + i]
  std::vector<Circle> footprint_;
  std::vector<Circle> fine_footprint_;  ///< SafetyOptions::fine_rows' cover (empty: none)
  std::vector<double> fine_static_, fine_moving_;  ///< its StartCache storage
  int steps_ = 0;  ///< rollout steps per trajectory
  bool align_active_ = false;  ///< align enabled, holonomic, footprint not one centred disc
  std::vector<Twist2> samples_;
  /// [candidate * (steps_ + 1) + k]: the rollouts, stored by the non-batch path, the
  /// escape manoeuvre and check(); the batch's are rolled out again on request.
  std::vector<Pose2> poses_;
  bool lazy_poses_ = false;  ///< the last plan() used the batch (poses_ not filled)
  Pose2 start_pose_{};       ///< the last plan()'s pose (the lazy rollouts' start)
  std::vector<DwaCandidate> candidates_;
  std::vector<MovingObstacle> moving_;  ///< the cycle's relevant moving obstacles
  std::vector<MovingObstacle> escape_moving_;  ///< moving_ one rollout step on (escape)
  std::vector<Twist2> escape_targets_;  ///< the escape's target grid (fixed per planner)
  std::vector<Pose2> escape_poses_;     ///< scratch: one manoeuvre's poses
  std::vector<PathSegment> path_window_;  ///< the cycle's guidance window
  std::vector<PathBlock> path_blocks_;    ///< its blocks (GlobalPath::block_segments)
  std::vector<double> start_static_, start_moving_;  ///< the cycle's StartCache storage
  std::vector<TurnTrig> turn_trig_;  ///< the cycle's turn rates (reserved: one per sample)
  detail::BatchBuffers batch_;       ///< evaluate_batch's buffers
  std::size_t turn_last_ = 0;        ///< the last turn_trig() hit
  double cos_start_ = 1.0, sin_start_ = 0.0;  ///< of the cycle's start heading
};

}  // namespace chargenav
