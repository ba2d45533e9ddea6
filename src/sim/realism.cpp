#include "core/option_member.hpp"
#include "chargenav/sim/realism.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "chargenav/core/error.hpp"

namespace chargenav {

std::string_view to_string(RealismLevel l) noexcept {
  switch (l) {
    case RealismLevel::ideal: return "ideal";
    case RealismLevel::realistic: return "realistic";
    case RealismLevel::harsh: return "harsh";
  }
  return "?";
}

std::string_view to_string(PerceptionMode m) noexcept { return m == PerceptionMode::ideal ? "ideal" : "lidar"; }

RealismLevel parse_realism_level(std::string_view s) {
  for (RealismLevel l : {RealismLevel::ideal, RealismLevel::realistic, RealismLevel::harsh})
    if (s == to_string(l)) return l;
  throw InvalidInput("realism.level: expected one of ideal, realistic, harsh, got '" + std::string(s) + "'");
}

bool RealismOptions::active() const noexcept {
  const RealismOptions ideal{};
  return perception != ideal.perception || pose_noise_m != 0.0 || pose_noise_rad != 0.0 || drift_m_per_m != 0.0 ||
         drift_rad_per_m != 0.0 || latency_cycles != 0 || slip_scale_vx != 1.0 || slip_scale_vy != 1.0 ||
         slip_scale_wz != 1.0 || slip_noise_mps != 0.0 || slip_noise_radps != 0.0 || social_pedestrians || recovery ||
         compensate_latency;
}

RealismOptions realism_level(RealismLevel level) {
  RealismOptions o;
  o.level = level;
  if (level == RealismLevel::ideal) return o;
  // NB: the levels of issue 22's table, measured one at a time against the ideal world
  // (docs/simulation.md, "Realism"): a localised robot's jitter, wheel odometry's drift,
  // one cycle of command latency, Mecanum rollers' slip (lateral worse than forward).
  const double k = level == RealismLevel::harsh ? 2.0 : 1.0;
  o.perception = PerceptionMode::lidar;
  o.pose_noise_m = 0.05 * k;
  o.pose_noise_rad = 2.0 * k * 3.14159265358979323846 / 180.0;
  o.drift_m_per_m = 0.01 * k;
  o.drift_rad_per_m = 0.2 * k * 3.14159265358979323846 / 180.0;
  o.latency_cycles = level == RealismLevel::harsh ? 2 : 1;
  o.slip_scale_vx = 1.0 - 0.05 * k;
  o.slip_scale_vy = 1.0 - 0.15 * k;
  o.slip_scale_wz = 1.0;
  o.slip_noise_mps = 0.03 * k;
  o.slip_noise_radps = 0.05 * k;
  o.social_pedestrians = true;
  o.recovery = true;
  o.compensate_latency = true;
  o.lidar.beams = 360;
  o.lidar.range_max_m = 8.0;
  o.lidar.range_noise_m = 0.01 * k;
  o.lidar.dropout = 0.01 * k;
  return o;
}

namespace {

template <class O>
void visit_realism(OptionVisitor& v, O& o) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  v.choice(
      CHARGENAV_MEMBER(o, level), choice_names({RealismLevel::ideal, RealismLevel::realistic, RealismLevel::harsh}),
      "ideal (the paper's world), realistic or harsh; every realism option below starts from it", {.selects = true});
  v.choice(CHARGENAV_MEMBER(o, perception), choice_names({PerceptionMode::ideal, PerceptionMode::lidar}),
           "ideal: sensed by radius, exact obstacle velocities; lidar: returns, marking and tracking");
  v.real(CHARGENAV_MEMBER(o, pose_noise_m), nonneg,
         "white noise of the pose estimate per cycle, x and y (m, standard deviation)");
  // NB: angles written in deg over members in rad (the name says the unit); slip.* are aliases.
  v.real(CHARGENAV_MEMBER(o, pose_noise_rad), nonneg,
         "white noise of the estimated heading per cycle (deg, standard deviation)",
         {.scale_num = 180.0, .scale_den = 3.14159265358979323846, .name = "pose_noise_deg"});
  v.real(CHARGENAV_MEMBER(o, drift_m_per_m), nonneg,
         "odometry drift: random walk of x and y (m per square root of a metre driven)");
  v.real(CHARGENAV_MEMBER(o, drift_rad_per_m), nonneg,
         "odometry drift of the heading (deg per square root of a metre driven)",
         {.scale_num = 180.0, .scale_den = 3.14159265358979323846, .name = "drift_deg_per_m"});
  v.integer(CHARGENAV_MEMBER(o, latency_cycles), 0, 100,
            "control periods between computing a command and the motors receiving it");
  v.real(CHARGENAV_MEMBER(o, slip_scale_vx), OptionBounds::closed(0.0, 2.0),
         "body vx = this x the wheels' vx (Mecanum slip)", {.alias = "slip.scale_vx"});
  v.real(CHARGENAV_MEMBER(o, slip_scale_vy), OptionBounds::closed(0.0, 2.0), "body vy = this x the wheels' vy",
         {.alias = "slip.scale_vy"});
  v.real(CHARGENAV_MEMBER(o, slip_scale_wz), OptionBounds::closed(0.0, 2.0), "body wz = this x the wheels' wz",
         {.alias = "slip.scale_wz"});
  v.real(CHARGENAV_MEMBER(o, slip_noise_mps), nonneg,
         "noise of the body's vx and vy per period (m/s, standard deviation)", {.alias = "slip.noise_mps"});
  v.real(CHARGENAV_MEMBER(o, slip_noise_radps), nonneg, "noise of the body's wz per period (rad/s, standard deviation)",
         {.alias = "slip.noise_radps"});
  v.flag(CHARGENAV_MEMBER(o, social_pedestrians), "pedestrians move by the social force model and react to the robot");
  v.flag(CHARGENAV_MEMBER(o, recovery), "turn the recovery behaviours on for both presets (fusion.recovery.enabled)");
  v.flag(CHARGENAV_MEMBER(o, compensate_latency),
         "tell both presets the latency (fusion.command_latency_cycles = latency_cycles)");
  v.integer(CHARGENAV_MEMBER(o, lidar.beams), 1, 100000, "lidar beams per scan");
  v.real(CHARGENAV_MEMBER(o, lidar.fov_rad), OptionBounds::open_closed(0.0, 360.0),
         "lidar field of view (deg), centred on the robot's heading",
         {.scale_num = 180.0, .scale_den = 3.14159265358979323846, .name = "lidar.fov_deg"});
  v.real(CHARGENAV_MEMBER(o, lidar.range_min_m), nonneg, "returns closer than this are invalid (m)");
  v.real(CHARGENAV_MEMBER(o, lidar.range_max_m), OptionBounds::positive(),
         "lidar range (m); nothing within it is +inf");
  v.real(CHARGENAV_MEMBER(o, lidar.rate_hz), OptionBounds::positive(),
         "scans per second (at most one per control cycle)");
  v.real(CHARGENAV_MEMBER(o, lidar.range_noise_m), nonneg, "Gaussian range noise (m, standard deviation)");
  v.real(CHARGENAV_MEMBER(o, lidar.dropout), OptionBounds::closed(0.0, 1.0),
         "probability that a beam returns nothing (NaN)");
}

/// The preset (OptionSet::apply_preset): a level selected, every field starts from it.
void select_realism_level(RealismOptions& o, const std::vector<OptionAssignment>& given) {
  for (const auto& [n, v] : given)
    if (n == "level") o = realism_level(parse_realism_level(std::get<std::string>(v)));
}

}  // namespace

const OptionSet<RealismOptions>& realism_option_set() {
  static const OptionSet<RealismOptions> set(RealismOptions{}, visit_realism<RealismOptions>,
                                             visit_realism<const RealismOptions>, select_realism_level);
  return set;
}

void RealismOptions::validate() const {
  realism_option_set().validate(*this, "realism");
  lidar.validate();
}

RobotRealism::RobotRealism(const RealismOptions& opt, std::uint64_t seed)
    : opt_(opt),
      active_(opt.active()),
      noise_rng_(seed * 0x9E3779B97F4A7C15ull + 0x51),
      drift_rng_(seed * 0x9E3779B97F4A7C15ull + 0x52),
      slip_rng_(seed * 0x9E3779B97F4A7C15ull + 0x53) {
  opt_.validate();
}

double RobotRealism::normal_(Rng& rng) {
  // Box-Muller from the project's portable uniform draws (core/random.hpp).
  const double u1 = 1.0 - rng.uniform();  // (0, 1]
  const double u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

Pose2 RobotRealism::odometry(const Pose2& truth) const noexcept {
  if (!active_) return truth;
  return Pose2{truth.x + drift_.x, truth.y + drift_.y, wrap_angle(truth.theta + drift_.theta)};
}

Pose2 RobotRealism::estimate(const Pose2& truth) {
  if (!active_) return truth;
  Pose2 e{truth.x + drift_.x, truth.y + drift_.y, truth.theta + drift_.theta};
  if (opt_.pose_noise_m > 0.0) {
    e.x += opt_.pose_noise_m * normal_(noise_rng_);
    e.y += opt_.pose_noise_m * normal_(noise_rng_);
  }
  if (opt_.pose_noise_rad > 0.0) e.theta += opt_.pose_noise_rad * normal_(noise_rng_);
  e.theta = wrap_angle(e.theta);
  return e;
}

Twist2 RobotRealism::delay(const Twist2& command) {
  if (opt_.latency_cycles <= 0) return command;
  if (queue_.empty()) queue_.assign(static_cast<std::size_t>(opt_.latency_cycles), Twist2{});
  queue_.push_back(command);
  const Twist2 out = queue_.front();
  queue_.pop_front();
  return out;
}

void RobotRealism::draw_slip() {
  if (!active_) return;
  slip_noise_ = Twist2{};
  if (opt_.slip_noise_mps > 0.0) {
    slip_noise_.vx = opt_.slip_noise_mps * normal_(slip_rng_);
    slip_noise_.vy = opt_.slip_noise_mps * normal_(slip_rng_);
  }
  if (opt_.slip_noise_radps > 0.0) slip_noise_.wz = opt_.slip_noise_radps * normal_(slip_rng_);
}

Twist2 RobotRealism::body(const Twist2& w) const noexcept {
  if (!active_) return w;
  // NB: noise only while the wheels turn: a robot at rest does not creep.
  const bool moving = w.vx != 0.0 || w.vy != 0.0 || w.wz != 0.0;
  Twist2 b{opt_.slip_scale_vx * w.vx, opt_.slip_scale_vy * w.vy, opt_.slip_scale_wz * w.wz};
  if (moving) {
    b.vx += slip_noise_.vx;
    b.vy += slip_noise_.vy;
    b.wz += slip_noise_.wz;
  }
  return b;
}

void RobotRealism::drove(double ds) {
  if (!active_ || ds <= 0.0 || (opt_.drift_m_per_m == 0.0 && opt_.drift_rad_per_m == 0.0)) return;
  const double r = std::sqrt(ds);
  drift_.x += opt_.drift_m_per_m * r * normal_(drift_rng_);
  drift_.y += opt_.drift_m_per_m * r * normal_(drift_rng_);
  drift_.theta += opt_.drift_rad_per_m * r * normal_(drift_rng_);
}

}  // namespace chargenav
