#include "cli_options.hpp"

#include <CLI/CLI.hpp>

#include <cmath>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/options_json.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

namespace {

/// A CLI11 check that parses and checks the text against `spec` (its message without the field).
CLI::Validator spec_validator(const OptionSpec* spec, const std::string& flag) {
  return CLI::Validator(
      [spec, flag](std::string& s) -> std::string {
        try {
          spec->check(spec->parse(s, flag), flag);
        } catch (const InvalidInput& e) {
          const std::string m = e.what();
          return m.size() > flag.size() + 2 ? m.substr(flag.size() + 2) : m;
        }
        return {};
      },
      "");
}

}  // namespace

std::string flag_help(const OptionSpec& spec, const std::string& default_text) {
  return spec.doc + " [default " + default_text + "; " + spec.expectation() + "]";
}

CLI::Option* add_spec_flag(CLI::App* app, const OptionSpec& spec, const std::string& prefix, std::string& storage,
                           const std::string& default_text) {
  const std::string flag = spec.cli_flag(prefix);
  const char* type = spec.kind == OptionKind::real      ? "FLOAT"
                     : spec.kind == OptionKind::integer ? "INT"
                     : spec.kind == OptionKind::boolean ? "BOOL"
                                                        : "NAME";
  return app->add_option(flag, storage, flag_help(spec, default_text))
      ->type_name(type)
      ->check(spec_validator(&spec, flag));
}

void DeclaredFlags::add_one(CLI::App* group, const OptionSpec& spec, const std::string& prefix,
                            const std::string& default_text, const OnValue& on_value) {
  Flag& f = flags_[spec.name];
  f.spec = &spec;
  f.flag = spec.cli_flag(prefix);
  order_.push_back(spec.name);
  CLI::Option* o = add_spec_flag(group, spec, prefix, f.text, default_text);
  o->each([&f, on_value](const std::string& s) {
    f.given = true;
    if (on_value) on_value(f.spec->name, f.spec->parse(s, f.flag));
  });
}

std::vector<OptionAssignment> DeclaredFlags::given() const {
  std::vector<OptionAssignment> out;
  for (const std::string& name : order_)
    if (const Flag& f = flags_.at(name); f.given) out.emplace_back(name, f.spec->parse(f.text, f.flag));
  return out;
}

bool DeclaredFlags::has(const std::string& name) const {
  const auto it = flags_.find(name);
  return it != flags_.end() && it->second.given;
}

OptionValue DeclaredFlags::value(const std::string& name) const {
  const Flag& f = flags_.at(name);
  return f.spec->parse(f.text, f.flag);
}

// ------------------------------------------------------- planner flags ---

void PlannerArgs::add(CLI::App& app, bool with_planner_flag) {
  const OptionSet<SearchOptions>& set = search_option_set();
  if (with_planner_flag) add_spec_flag(&app, *set.find("planner"), "", planner, planner);
  auto* g = app.add_option_group("planner options", "Override the planner's defaults (docs/search.md)");
  add_spec_flag(g, *set.find("reading"), "", reading, reading);
  const std::vector<std::string> robot = {"robot_radius_m", "endpoints", "max_expansions", "timeout_s"};
  std::vector<std::string> skip = robot;
  skip.insert(skip.end(), {"planner", "reading"});
  flags.add(g, set, "", {}, skip);
  auto* r = app.add_option_group("robot", "The robot the path is planned for (docs/real_maps.md)");
  flags.add(r, set, "", robot);
  r->add_option("--footprint", footprint,
                "Rectangular robot L,W (m): planned for its circumscribed disc, the rectangle checked by the metrics");
}

std::optional<RectFootprint> PlannerArgs::rect_footprint() const {
  if (!footprint) return std::nullopt;
  const Vec2 v = parse_xy(*footprint, "--footprint");
  if (!(v.x > 0.0 && v.y > 0.0))
    throw InvalidInput("--footprint: length and width must be positive metres, got '" + *footprint + "'");
  return RectFootprint{v.x, v.y};
}

double PlannerArgs::planning_radius() const {
  const bool radius = flags.has("robot_radius_m");
  if (radius && footprint) throw InvalidInput("--robot-radius-m and --footprint both give the robot's size: pass one");
  if (radius) return std::get<double>(flags.value("robot_radius_m"));
  if (const auto fp = rect_footprint()) return 0.5 * std::hypot(fp->length_m, fp->width_m);
  return 0.0;
}

SearchOptions PlannerArgs::options_for(PlannerKind kind) const {
  // NB: the selectors first (the planner's defaults, physical or paper), then the flags.
  std::vector<OptionAssignment> given = {{"planner", std::string(to_string(kind))}, {"reading", reading}};
  for (OptionAssignment& a : flags.given()) given.push_back(std::move(a));
  SearchOptions o;
  search_option_set().apply_preset(o, given);
  search_option_set().apply(o, given);
  o.robot_radius_m = planning_radius();
  return o;
}

// ------------------------------------------------------ smoothing flags ---

void SmoothArgs::add(CLI::App& app, bool with_mode_flag) {
  if (with_mode_flag) {
    app.add_option("--smooth", mode, "Path smoothing: none | bezier (segmented dynamic-order Bezier)")
        ->check(CLI::IsMember({"none", "bezier"}))
        ->capture_default_str();
  }
  auto* g = app.add_option_group("smoothing options", "Bezier smoother (docs/smoothing.md)");
  flags.add(g, smooth_option_set(), "smooth-", {}, {}, [this](const std::string& name, const OptionValue& v) {
    smooth_option_set().apply(opt, {{name, v}});
  });
}

SmoothOptions SmoothArgs::options_for_radius(double robot_radius_m) const {
  SmoothOptions o = opt;
  // NB: --smooth-min-turning-radius-m given alone holds on fine grids too (never silently replaced).
  keep_given_turning_radius(o, flags.has("min_turning_radius_m"), flags.has("fine_grid_min_turning_radius_m"));
  if (robot_radius_m > 0.0) {
    o.robot_radius_m = robot_radius_m;
    o.outside = OutsideMap::blocked;
  }
  return o;
}

// ------------------------------------------------------ the comparison ---

ComparisonOptions comparison_options(const PlannerArgs& planner, const MetricPolicy& metrics,
                                     const SmoothArgs& smooth, int reps) {
  ComparisonOptions o;
  for (const PlannerKind kind : kComparedPlanners) o.planners.push_back(planner.options_for(kind));
  o.metrics = metrics;
  o.smooth = smooth.options_for_radius(metrics.clearance_radius_m);
  o.reps = reps;
  return o;
}

// ------------------------------------------------------------- output ---

std::string describe_options(const SearchOptions& o) {
  const OptionSet<SearchOptions>& set = search_option_set();
  std::string s = std::string(to_string(o.planner)) + " (";
  std::vector<std::string> shown = {"connectivity", "corner_rule", "heuristic"};
  if (o.planner == PlannerKind::improved)
    for (const char* n : {"improved.ob_placement", "improved.progress", "improved.density_radius_m", "improved.ob_radius_m"})
      shown.emplace_back(n);
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const auto* f = set.find(shown[i]);
    s += (i ? ", " : "") + f->flag_leaf() + " " + format_option_value(set.value(o, f->name), true);
  }
  return s + ")";
}

nlohmann::json options_json(const SearchOptions& o) {
  return nlohmann::json::parse(search_options_json(o));  // NB: the library's text (no private JSON header)
}

}  // namespace chargenav::cli
