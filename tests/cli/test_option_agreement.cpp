// Every declared option (core/options.hpp) read through each of its surfaces gives the
// same struct: for each field a non-default value is set through the YAML of a
// scenario, through the CLI (the plan/compare flags, parsed in-process; for scenario
// options `simulate --set NAME=VALUE`) and through the JSON round trip (written by
// options_to_json, read back by options_from_json), and the structs are compared field
// by field. Also: every field's CLI flag exists under its name with dashes, its JSON
// key is its name, and the fields missing from a surface are exactly the listed ones.
#include <gtest/gtest.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "chargenav/sim/scenario.hpp"
#include "cli_common.hpp"
#include "sim/option_json.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;

/// A valid value of `f` other than `cur`. NB: valid with the other fields at their
/// defaults too (fillet 0 or >= the turning radius, horizon a multiple of dt, ...).
OptionValue other_value(const OptionSpec& f, const OptionValue& cur) {
  if (f.name == "fillet_radius_m" || f.name == "smoothing.fillet_radius_m") return 0.75;
  switch (f.kind) {
    case OptionKind::boolean: return !std::get<bool>(cur);
    case OptionKind::choice:
      for (const std::string& c : f.choices)
        if (!std::holds_alternative<std::string>(cur) || c != std::get<std::string>(cur)) return c;
      return cur;
    case OptionKind::integer: {
      const long long v = std::get<long long>(cur);
      return f.bounds.contains(static_cast<double>(v + 1)) ? v + 1 : v - 1;
    }
    case OptionKind::real: break;
  }
  const double v = std::get<double>(cur);
  const OptionBounds& b = f.bounds;
  if (std::isfinite(b.hi) && std::isfinite(b.lo)) {
    const double m = b.lo + 0.37 * (b.hi - b.lo);
    return m != v ? m : b.lo + 0.61 * (b.hi - b.lo);
  }
  if (!std::isfinite(v) || v == 0.0) return 0.25;
  return v * 1.25;
}

/// The same value as text (the YAML and CLI spelling).
std::string text_of(const OptionValue& v) { return format_option_value(v); }

/// `a: {b: {c: v}}` for the name a.b.c.
std::string nest(const std::string& name, const std::string& value) {
  const std::size_t dot = name.find('.');
  if (dot == std::string::npos) return name + ": " + value;
  return name.substr(0, dot) + ": {" + nest(name.substr(dot + 1), value) + "}";
}

/// Every declared field of a and b equal (scaled reals: within 1e-12 relative).
template <class T>
void expect_same(const OptionSet<T>& set, const T& a, const T& b, const std::string& what) {
  for (const OptionSpec& f : set.fields()) {
    if (!f.has_member) continue;
    const OptionValue va = set.value(a, f.name), vb = set.value(b, f.name);
    if (f.kind == OptionKind::real && f.scale != 1.0)
      EXPECT_NEAR(std::get<double>(va), std::get<double>(vb), 1e-12 * std::abs(std::get<double>(va)))
          << what << ": " << f.name;
    else
      EXPECT_EQ(text_of(va), text_of(vb)) << what << ": " << f.name;
  }
}

bool json_has(const nlohmann::json& j, const std::string& name) {
  const nlohmann::json* at = &j;
  for (const std::string& p : detail::split_option_path(name)) {
    if (!at->is_object() || !at->contains(p)) return false;
    at = &(*at)[p];
  }
  return true;
}

class OptionAgreement : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("chargenav_opt_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream map(dir_ / "map.txt");
    map << "# resolution: 1\n";
    for (int y = 0; y < 10; ++y) map << std::string(20, '.') << "\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  Scenario load(const std::string& extra, std::vector<std::string> settings = {}) const {
    ScenarioLoadOptions lo;
    lo.settings = std::move(settings);
    return parse_scenario("map: map.txt\nstart: {x: 5.5, y: 4.5}\ngoal: {x: 15.5, y: 4.5}\n" + extra, "t.yaml",
                          dir_.string(), lo);
  }

  /// The robot keys `field` = `value` needs beside it (kind, the footprint's shape and
  /// sides), the field last.
  static std::vector<std::pair<std::string, std::string>> robot_pairs(const std::string& field, const std::string& value) {
    std::vector<std::pair<std::string, std::string>> p;
    if (field != "kind") p.emplace_back("kind", field.rfind("diff.", 0) == 0 ? "differential" : "mecanum");
    if (field == "footprint.radius_m") p.emplace_back("footprint.shape", "circle");
    const bool rect = field == "footprint.length_m" || field == "footprint.width_m" ||
                      field == "footprint.covering_circles" || field == "footprint.covering_rows" ||
                      (field == "footprint.shape" && value == "rectangle");
    if (rect && field != "footprint.shape") p.emplace_back("footprint.shape", "rectangle");
    if (rect && field != "footprint.length_m") p.emplace_back("footprint.length_m", "0.7");
    if (rect && field != "footprint.width_m") p.emplace_back("footprint.width_m", "0.55");
    if (field == "footprint.shape" && value == "circle") p.emplace_back("footprint.radius_m", "0.45");
    p.emplace_back(field, value);
    return p;
  }
  /// The flow mapping of dotted names: {a: {b: 1, c: 2}, d: 3}.
  static std::string flow(const std::vector<std::pair<std::string, std::string>>& pairs) {
    std::vector<std::string> heads;
    for (const auto& [n, v] : pairs) {
      const std::string h = n.substr(0, n.find('.'));
      if (std::find(heads.begin(), heads.end(), h) == heads.end()) heads.push_back(h);
    }
    std::string s = "{";
    for (const std::string& h : heads) {
      std::vector<std::pair<std::string, std::string>> sub;
      std::string leaf;
      for (const auto& [n, v] : pairs) {
        if (n == h) leaf = v;
        else if (n.rfind(h + ".", 0) == 0) sub.emplace_back(n.substr(h.size() + 1), v);
      }
      s += (s.size() > 1 ? ", " : "") + h + ": " + (sub.empty() ? leaf : flow(sub));
    }
    return s + "}";
  }
  static constexpr const char* kRobot = "robot: {kind: mecanum}\n";
  fs::path dir_;
};

TEST_F(OptionAgreement, ScenarioOptionsAgreeInYamlSetAndJson) {
  const Scenario base = load(kRobot);
  int checked = 0;
  // 1. The override block (fusion_option_set): overrides.improved.<name>.
  for (const OptionSpec& f : fusion_option_set().fields()) {
    if (!f.on(kOptionYaml)) continue;
    const OptionValue def =
        f.has_member ? fusion_option_set().value(base.options(Preset::improved), f.name) : OptionValue(f.choices.front());
    const std::string v = text_of(other_value(f, def));
    SCOPED_TRACE(f.name + " = " + v);
    const Scenario a = load(std::string(kRobot) + "overrides:\n  improved:\n    " + nest(f.name, v) + "\n");
    const Scenario b = load(kRobot, {"overrides.improved." + f.name + "=" + v});
    FusionOptions c = fusion_preset(Preset::improved);
    options_from_json(fusion_option_set(), options_to_json(fusion_option_set(), a.options(Preset::improved)), c);
    expect_same(fusion_option_set(), a.options(Preset::improved), b.options(Preset::improved), "yaml vs --set");
    expect_same(fusion_option_set(), a.options(Preset::improved), c, "yaml vs json");
    if (f.has_member)
      EXPECT_NE(text_of(fusion_option_set().value(a.options(Preset::improved), f.name)), text_of(def)) << "the value did not arrive";
    ++checked;
  }
  // 2. The episode (top-level keys).
  for (const OptionSpec& f : episode_option_set().fields()) {
    const std::string v = text_of(other_value(f, episode_option_set().value(base.episode, f.name)));
    SCOPED_TRACE(f.name + " = " + v);
    const Scenario a = load(std::string(kRobot) + nest(f.name, v) + "\n");
    const Scenario b = load(kRobot, {f.name + "=" + v});
    EpisodeOptions c;
    options_from_json(episode_option_set(), options_to_json(episode_option_set(), a.episode), c);
    expect_same(episode_option_set(), a.episode, b.episode, "yaml vs --set");
    expect_same(episode_option_set(), a.episode, c, "yaml vs json");
    EXPECT_NE(text_of(episode_option_set().value(a.episode, f.name)),
              text_of(episode_option_set().value(base.episode, f.name)))
        << "the value did not arrive";
    ++checked;
  }
  // 3. The robot.
  for (const OptionSpec& f : robot_option_set().fields()) {
    const RobotModel ref = f.name.rfind("diff.", 0) == 0 ? default_diff_drive_robot() : base.robot;
    const std::string v = text_of(other_value(f, robot_option_set().value(ref, f.name)));
    SCOPED_TRACE(f.name + " = " + v);
    const auto pairs = robot_pairs(f.name, v);
    const Scenario a = load("robot: " + flow(pairs) + "\n");
    std::vector<std::string> settings;
    for (const auto& [n, x] : pairs) settings.push_back("robot." + n + "=" + x);
    const Scenario b = load(kRobot, settings);
    RobotModel c;
    options_from_json(robot_option_set(), options_to_json(robot_option_set(), a.robot), c);
    expect_same(robot_option_set(), a.robot, b.robot, "yaml vs --set");
    expect_same(robot_option_set(), a.robot, c, "yaml vs json");
    EXPECT_NE(text_of(robot_option_set().value(a.robot, f.name)), text_of(robot_option_set().value(ref, f.name)))
        << "the value did not arrive";
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

/// Parses `args` (one flag and its value) into fresh PlannerArgs and SmoothArgs.
struct Parsed {
  cli::PlannerArgs planner;
  cli::SmoothArgs smooth;
  CLI::App app;
  explicit Parsed(const std::string& args) {
    planner.add(app);
    smooth.add(app);
    app.parse(args, false);
  }
};

TEST_F(OptionAgreement, PlannerAndSmoothingFlagsAgreeWithYamlAndJson) {
  const Scenario base = load(kRobot);
  // 1. SearchOptions: --flag vs overrides.improved.global.<name> vs JSON.
  for (const OptionSpec& f : search_option_set().fields()) {
    if (!f.on(kOptionCli)) continue;
    const OptionValue def =
        f.has_member ? search_option_set().value(base.options(Preset::improved).search, f.name) : OptionValue(f.choices.front());
    const std::string v = text_of(other_value(f, def));
    SCOPED_TRACE(f.name + " = " + v);
    Parsed p(f.cli_flag("") + " " + v);
    const SearchOptions cli = p.planner.options_for(parse_planner_kind(p.planner.planner));
    SearchOptions js = default_options(PlannerKind::improved);
    options_from_json(search_option_set(), cli::options_json(cli), js);
    expect_same(search_option_set(), cli, js, "cli vs json");
    if (f.on(kOptionYaml)) {
      const Scenario a = load(std::string(kRobot) + "overrides:\n  improved:\n    global: {" + nest(f.name, v) + "}\n");
      expect_same(search_option_set(), cli, a.options(Preset::improved).search, "cli vs yaml");
    }
    if (f.has_member && f.name != "planner")
      EXPECT_NE(text_of(search_option_set().value(cli, f.name)), text_of(def)) << "the value did not arrive";
  }
  // 2. SmoothOptions: --smooth-<name> vs overrides.improved.smoothing.<name> vs JSON.
  for (const OptionSpec& f : smooth_option_set().fields()) {
    if (!f.on(kOptionCli)) continue;
    const std::string v = text_of(other_value(f, smooth_option_set().value(SmoothOptions{}, f.name)));
    SCOPED_TRACE(f.name + " = " + v);
    Parsed p(f.cli_flag("smooth-") + " " + v);
    // NB: the options the CLI smooths with (a turning radius given alone holds on fine
    // grids: keep_given_turning_radius), as the scenario loader resolves them too.
    const SmoothOptions cli = p.smooth.options_for_radius(0.0);
    SmoothOptions js;
    options_from_json(smooth_option_set(), options_to_json(smooth_option_set(), cli), js);
    expect_same(smooth_option_set(), cli, js, "cli vs json");
    if (f.on(kOptionYaml)) {
      const Scenario a = load(std::string(kRobot) + "overrides:\n  improved:\n    smoothing: {" + nest(f.name, v) + "}\n");
      expect_same(smooth_option_set(), cli, a.options(Preset::improved).smooth, "cli vs yaml");
    }
    EXPECT_NE(text_of(smooth_option_set().value(cli, f.name)),
              text_of(smooth_option_set().value(SmoothOptions{}, f.name)))
        << "the value did not arrive";
  }
}

TEST(OptionNames, EveryFlagAndJsonKeyIsTheDeclaredName) {
  cli::PlannerArgs planner;
  cli::SmoothArgs smooth;
  CLI::App app;
  planner.add(app);
  smooth.add(app);
  std::set<std::string> flags;
  auto check_flags = [&](const auto& set, const std::string& prefix) {
    for (const auto& f : set.fields()) {
      if (!f.on(kOptionCli)) continue;
      // NB: the flag keeps the alias's spelling where a field got its member path as its
      // name (issue 24: --ob-radius-m over improved.ob.truncation_radius_m).
      std::string want = "--" + prefix + f.flag_leaf();
      for (char& c : want) c = c == '_' ? '-' : c;
      EXPECT_EQ(f.cli_flag(prefix), want);
      EXPECT_NE(app.get_option_no_throw(want), nullptr) << want;
      EXPECT_TRUE(flags.insert(want).second) << "two options share " << want;
    }
  };
  check_flags(search_option_set(), "");
  check_flags(smooth_option_set(), "smooth-");
  auto check_json = [](const auto& set, const auto& value) {
    const nlohmann::json j = options_to_json(set, value);
    for (const auto& f : set.fields())
      if (f.on(kOptionJson) && f.has_member) EXPECT_TRUE(json_has(j, f.name)) << f.name;
  };
  check_json(fusion_option_set(), fusion_preset(Preset::improved));
  check_json(episode_option_set(), EpisodeOptions{});
  check_json(robot_option_set(), default_mecanum_robot());
  EXPECT_TRUE(json_has(cli::options_json(default_options(PlannerKind::improved)), "improved.w1_min"));
  // The fields that are not on every surface, and why (docs/scenarios.md, docs/cli.md).
  std::set<std::string> partial;
  for (const auto& f : fusion_option_set().fields())
    if (f.surfaces != kOptionEverywhere) partial.insert("fusion:" + f.name);
  for (const auto& f : search_option_set().fields())
    if (f.surfaces != kOptionEverywhere) partial.insert("search:" + f.name);
  for (const auto& f : smooth_option_set().fields())
    if (f.surfaces != kOptionEverywhere) partial.insert("smooth:" + f.name);
  for (const auto& f : episode_option_set().fields())
    if (f.surfaces != kOptionEverywhere) partial.insert("episode:" + f.name);
  for (const auto& f : robot_option_set().fields())
    if (f.surfaces != kOptionEverywhere) partial.insert("robot:" + f.name);
  const std::set<std::string> expected = {
      // The global planner's robot size, endpoint policy and the DWA's period come from
      // the scenario (inflation, carve_endpoints, control_period_s); the smoother's
      // clearance and map edge from the inflation radius.
      "fusion:preset", "fusion:global.reading", "fusion:global.robot_radius_m", "fusion:global.endpoints",
      "fusion:smoothing.robot_radius_m", "fusion:smoothing.outside", "fusion:dwa.control_period_s",
      "search:reading", "search:robot_radius_m", "search:endpoints", "smooth:robot_radius_m", "smooth:outside"};
  EXPECT_EQ(partial, expected);
}

}  // namespace
}  // namespace chargenav
