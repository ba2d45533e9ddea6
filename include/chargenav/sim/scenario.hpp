#pragma once
/// Simulation scenarios: everything one closed-loop episode needs (a WorldSpec, a Task
/// in it, the robot, the episode options, a seed, named fusion variants), and their YAML
/// files (the schema, field by field, is docs/scenarios.md).
///
/// A Scenario is a plain value (its world shared read-only between copies, so a copy is
/// cheap): tests build them in code, load_scenario() reads them
/// from YAML with every field checked (ParseError naming the file, the line and the
/// field, and what was expected; unknown and duplicate fields are errors too).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/robot/robot_model.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "chargenav/sim/realism.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "chargenav/sim/world.hpp"

namespace chargenav {

/// What happens when the robot touches an obstacle.
enum class CollisionPolicy {
  stop,      ///< the episode ends with outcome `collision` (default)
  count,     ///< every new contact is counted and the episode goes on
};
std::string_view to_string(CollisionPolicy p) noexcept;

/// How the robot executes a command over a control period.
enum class Actuation {
  /// The twist moves toward the command by at most a_i * (T / substeps) per physics
  /// sub-step (motors with bounded acceleration; reaches the command at the end of
  /// the period when it lies in the dynamic window). NB: the robot then travels
  /// farther than the DWA predicts while braking (docs/simulation.md, "Actuation").
  ramp,
  /// At the start of the period the twist moves toward the command by at most a_i * T
  /// per axis (which reaches any command from the DWA's dynamic window) and is then
  /// held: the discrete model of the classic DWA simulations (and of the paper's MATLAB
  /// setting), and exactly what the DWA's rollouts and admissibility test assume.
  /// (default)
  immediate,
};
std::string_view to_string(Actuation a) noexcept;

/// How long an episode may be, checked by EpisodeOptions::validate() before anything
/// runs: a 10^-9 s control period or a 10^12 s time limit is refused, naming the fields
/// and the limit, instead of running for ever. Raise them for really long episodes.
struct EpisodeLimits {
  /// ceil(time_limit_s / control_period_s). Default 10^6 (28 h at 0.1 s; the shipped
  /// scenarios need at most 3000).
  long long max_cycles = 1000000;
  /// cycles * physics_substeps. Default 2 * 10^7.
  long long max_physics_steps = 20000000;
};

/// The closed-loop settings of an episode.
struct EpisodeOptions {
  /// The smallest control period accepted (s): 10 kHz.
  static constexpr double kMinControlPeriod = 1e-4;
  /// Control period T (s), in [kMinControlPeriod, 10]: the DWA plans once per period
  /// and its command is held (ramped under the acceleration limits) for the period.
  double control_period_s = 0.1;
  /// Physics sub-steps per control period: the robot, the moving obstacles and the
  /// collision checks advance in steps of T / substeps.
  int physics_substeps = 5;
  Actuation actuation = Actuation::immediate;
  double time_limit_s = 300.0;  ///< simulated seconds; outcome `timeout` after it
  double goal_tolerance_m = 0.3;  ///< success when the robot's centre is this close to the goal
  /// ... and, when the scenario's goal has a heading (Task::goal_heading), its
  /// heading is this close to the goal's (rad; YAML goal_heading_tolerance_deg, 10 deg).
  double goal_heading_tolerance_rad = 10.0 * 3.14159265358979323846 / 180.0;
  CollisionPolicy on_collision = CollisionPolicy::stop;
  /// Outcome `stuck` when the distance to the goal has not improved by
  /// stuck_min_progress_m for stuck_time_s simulated seconds.
  double stuck_time_s = 30.0;
  double stuck_min_progress_m = 0.1;
  /// A footprint-obstacle distance <= this (m) is a contact (touching counts).
  double contact_tolerance_m = 1e-9;
  SensorOptions sensor{};
  WorldOptions world{};
  /// The DWA's copy of the known map (KnownMap, dwa_map_factor()): split to about
  /// 0.05 m on coarse maps, the map itself on maps of 0.1 m or finer, within a cell budget.
  DwaMapOptions dwa_map{};
  EpisodeLimits limits{};
  /// What the controller is told and what the robot does (sim/realism.hpp; YAML block
  /// `realism`, CLI `simulate --realism LEVEL`). Default: the ideal world.
  RealismOptions realism{};
  /// ceil(time_limit_s / control_period_s - 1e-9): the most control cycles the episode can run.
  double max_cycle_count() const noexcept;
  /// Throws InvalidInput naming the first bad field (and, for sizes, the limit).
  void validate() const;
};

/// The declared options of EpisodeOptions (core/options.hpp): the scenario files'
/// top-level keys (control_period_s, stuck.time_s, sensor.range_m, limits.max_cycles, ...;
/// goal_heading_tolerance_deg is the rad member in degrees) and the JSON key `episode`.
const OptionSet<EpisodeOptions>& episode_option_set();

/// What exists in a scenario: the map, the obstacles the robot does not know about and
/// the moving obstacles (docs/simulation.md, "World"). Named WorldSpec because `World`
/// (sim/world.hpp) is the running world an episode builds from it (its moving obstacles
/// drawn from a seed, stepped in time).
struct WorldSpec {
  std::string map_source;  ///< the map file ("" when built in code)
  /// The map the robot knows (and plans on) at the start.
  GridMap known;
  /// Cells blocked in the true world but free in `known` (the unknown static obstacles).
  std::vector<Cell> unknown_cells;
  std::vector<MovingObstacleSpec> moving;

  /// The true static grid: `known` plus `unknown_cells`.
  GridMap truth() const;
  /// Throws InvalidInput for an empty map, an unknown cell off the map or a bad moving
  /// obstacle spec.
  void validate() const;
};

/// What to do in the world: drive from `start` to `goal`. The goal tolerances stay in
/// EpisodeOptions (goal_tolerance_m, goal_heading_tolerance_rad): they are declared episode
/// options (top-level YAML keys, `--set`, the JSON's `episode` block) and decide when the
/// episode ends, like its other end conditions.
struct Task {
  Pose2 start{};
  Pose2 goal{};
  /// The goal's heading is a goal condition (within goal_heading_tolerance_rad); set
  /// when the file gives goal.theta_deg. Otherwise only the position is, and the heading
  /// error is only reported.
  bool goal_heading = false;
};

/// One named configuration of the fused planner a scenario can run (`simulate --preset
/// NAME`, Python's `preset=`): "traditional" and "improved" (the presets with the file's
/// overrides), then those of the file's `variants` block (docs/scenarios.md).
struct FusionVariant {
  std::string name;
  FusionOptions options;
};

/// "traditional" and "improved", fusion_preset() of each with the given control period.
std::vector<FusionVariant> preset_variants(double control_period_s = 0.1);

/// A closed-loop experiment: a world, a task in it, the robot, the episode's settings, a
/// seed and the fusion variants to run it with.
struct Scenario {
  std::string name;
  std::string description;
  std::string source;  ///< the YAML file it was read from ("" when built in code)
  /// What exists. NB: shared, read-only, with the traces of its episodes (EpisodeTrace::
  /// world), so a trace does not copy the map (a 0.05 m facility map is millions of
  /// cells); copies of a Scenario share it too. To change it, build a WorldSpec (a copy
  /// of `*world`, say) and set it with set_world().
  std::shared_ptr<const WorldSpec> world = std::make_shared<const WorldSpec>();
  Task task{};
  RobotModel robot = default_mecanum_robot();
  EpisodeOptions episode{};
  std::uint64_t seed = 1;
  /// The named fusion options, in order: always "traditional" and "improved" first.
  std::vector<FusionVariant> variants = preset_variants();
  /// The variant run when none is named (YAML `preset`; default "improved").
  std::string default_variant = "improved";

  /// Replaces the world (shared with nobody yet).
  void set_world(WorldSpec w) { world = std::make_shared<const WorldSpec>(std::move(w)); }
  /// The true static grid: world->truth().
  GridMap truth() const { return world->truth(); }
  /// The variant called `name`; throws InvalidInput naming it and listing the known ones.
  const FusionVariant& variant(std::string_view name) const;
  FusionVariant& variant(std::string_view name);
  /// Shortcut: the options of the variant of preset `p` ("traditional" or "improved").
  const FusionOptions& options(Preset p) const { return variant(to_string(p)).options; }
  FusionOptions& options(Preset p) { return variant(to_string(p)).options; }
  /// Checks the whole scenario (world, options, variants, robot, start and goal free
  /// in the true world and, unless told not to, the footprint clear at the start,
  /// which costs one DistanceField of the true map); throws InvalidInput.
  void validate(bool check_start_footprint = true) const;
};

struct ScenarioLoadOptions {
  /// Replaces `${CHARGENAV_SHARED_DATA}` in file paths. Empty: the environment
  /// variable CHARGENAV_SHARED_DATA, else A/data/third_party for the nearest ancestor
  /// folder A of the scenario file that has one (the repository's third-party data,
  /// data/third_party/README.md, or an installed copy with the same layout).
  std::string shared_data_dir;
  /// `NAME=VALUE` settings applied on top of the file, as if the file held them (the
  /// same key paths: `time_limit_s=60`, `overrides.common.dwa.weights.alpha=0.1`;
  /// CLI: `simulate --set NAME=VALUE`). Checked and reported like the file's own keys.
  std::vector<std::string> settings;
};

/// Reads a scenario file (docs/scenarios.md). Relative paths inside it are relative to
/// its folder. Throws ParseError("FILE:LINE: field 'a.b': ...") for any bad field.
Scenario load_scenario(const std::string& path, const ScenarioLoadOptions& opt = {});
/// The same from YAML text; `name` is used as the file name in messages and
/// `base_dir` resolves relative paths.
Scenario parse_scenario(const std::string& yaml_text, const std::string& name, const std::string& base_dir,
                        const ScenarioLoadOptions& opt = {});

}  // namespace chargenav
