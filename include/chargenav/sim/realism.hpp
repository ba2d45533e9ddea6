#pragma once
/// The distance between the simulator and a robot (docs/simulation.md, "Realism"): what
/// the controller is told and what the robot does, made imperfect one named option at a
/// time.
///
/// - Pose estimate: the controller is given truth + drift + noise, never the true pose.
///   Drift is a random walk per metre driven (odometry: its standard deviation grows
///   with the square root of the distance); noise is white per control cycle
///   (localisation jitter).
/// - Measured twist: the wheels' twist (what the motor controllers track under the
///   acceleration limits), which the DWA's dynamic window is built around; the body
///   moves by the slipped twist.
/// - Command latency: a command reaches the motors `latency_cycles` control periods
///   after the cycle that computed it.
/// - Mecanum slip: the body twist = scale * wheel twist + noise, drawn once per period.
///
/// Levels (RealismLevel) set every field at once; fields given after the level override
/// it. `ideal` is the paper's world and the default: nothing is drawn and every episode
/// is the same, bit for bit, as without this block.
#include <cstdint>
#include <deque>
#include <string_view>

#include "chargenav/core/geometry.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/robot/kinematics.hpp"
#include "chargenav/sim/lidar.hpp"

namespace chargenav {

enum class RealismLevel {
  ideal,      ///< the paper's assumptions (default)
  realistic,  ///< the levels a real charging robot meets (docs/simulation.md, "Realism")
  harsh,      ///< twice the noise of realistic, two cycles of latency
};
std::string_view to_string(RealismLevel l) noexcept;

/// How the robot learns about obstacles.
enum class PerceptionMode {
  /// Unknown static cells revealed within a radius (through walls), moving obstacles
  /// given with their exact position and velocity: the paper's setting.
  ideal,
  /// A simulated 2D lidar (occlusion, noise, dropout): the known map is marked and
  /// cleared from its returns through the estimated pose, and moving obstacles are
  /// tracked from its unexplained returns (clusters, Kalman filter): the controller is
  /// never told a velocity.
  lidar,
};
std::string_view to_string(PerceptionMode m) noexcept;

struct RealismOptions {
  RealismLevel level = RealismLevel::ideal;
  PerceptionMode perception = PerceptionMode::ideal;
  /// White noise of the pose estimate per control cycle (standard deviations).
  double pose_noise_m = 0.0;
  double pose_noise_rad = 0.0;
  /// Odometry drift: a random walk whose standard deviation grows by these per square
  /// root of a metre driven (x and y each; heading).
  double drift_m_per_m = 0.0;
  double drift_rad_per_m = 0.0;
  /// Control periods between computing a command and the motors receiving it.
  int latency_cycles = 0;
  /// Mecanum slip: body twist = scale * wheel twist + N(0, noise), per axis, drawn per period.
  double slip_scale_vx = 1.0;
  double slip_scale_vy = 1.0;
  double slip_scale_wz = 1.0;
  double slip_noise_mps = 0.0;
  double slip_noise_radps = 0.0;
  /// Pedestrians (moving obstacles of kind pedestrian) move by the social force model
  /// and react to the robot and each other (docs/simulation.md, "Pedestrians that react").
  bool social_pedestrians = false;
  /// The lidar of PerceptionMode::lidar (sim/lidar.hpp).
  LidarOptions lidar{};
  /// Turn on the recovery behaviours (FusionOptions::recovery, docs/simulation.md
  /// "Recovery") for both presets: a robot that meets the real world needs them.
  bool recovery = false;
  /// Tell both presets the command latency (FusionOptions::command_latency_cycles =
  /// latency_cycles), as an engineer who measured it would: the controller plans from
  /// the state its command will meet. A remedy, like `recovery`.
  bool compensate_latency = false;

  /// True when anything differs from the ideal world.
  bool active() const noexcept;
  /// Throws InvalidInput naming the field.
  void validate() const;
};

/// The options of a level (every field).
RealismOptions realism_level(RealismLevel level);
/// "ideal", "realistic", "harsh"; throws InvalidInput otherwise.
RealismLevel parse_realism_level(std::string_view s);

/// The declared options (`realism.level` selects the defaults the others start from;
/// docs/scenarios.md, "Realism").
const OptionSet<RealismOptions>& realism_option_set();

/// The robot's side of RealismOptions in a closed loop: the pose estimate, the command
/// latency and the slip, each drawn from its own stream of one seed (so turning one
/// imperfection on does not change the draws of another). With the ideal options it
/// draws nothing and returns its inputs unchanged.
class RobotRealism {
 public:
  RobotRealism(const RealismOptions& opt, std::uint64_t seed);
  const RealismOptions& options() const noexcept { return opt_; }
  /// The controller's pose estimate of this cycle: truth + drift + white noise.
  Pose2 estimate(const Pose2& truth);
  /// The odometry's pose: truth + drift, without the localisation's white noise (smooth).
  Pose2 odometry(const Pose2& truth) const noexcept;
  /// The current drift (the estimate's error without the white noise).
  const Pose2& drift() const noexcept { return drift_; }
  /// The command the motors receive this period, given the one computed now
  /// (latency_cycles periods ago's, zero until the queue fills).
  Twist2 delay(const Twist2& command);
  /// Draws the period's slip noise (once per control period, before the physics).
  void draw_slip();
  /// The body twist the wheels' twist produces this period (scale and noise).
  Twist2 body(const Twist2& wheels) const noexcept;
  /// The robot drove `ds` metres: the drift's random walk advances.
  void drove(double ds);

 private:
  double normal_(Rng& rng);
  RealismOptions opt_;
  bool active_ = false;
  Rng noise_rng_, drift_rng_, slip_rng_;
  Pose2 drift_{};
  Twist2 slip_noise_{};
  std::deque<Twist2> queue_;
};

}  // namespace chargenav
