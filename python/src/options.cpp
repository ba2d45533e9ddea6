/// Keyword options (options.hpp).
#include "options.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav::python {

py::object num(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none()); }

RobotSize robot_size(double robot_radius, py::handle footprint) {
  RobotSize s;
  if (!footprint.is_none()) {
    if (robot_radius != 0.0) throw InvalidInput("robot_radius_m and footprint both give the robot's size: pass one");
    const Vec2 v = to_vec2(footprint, "footprint");
    if (!(v.x > 0.0 && v.y > 0.0 && std::isfinite(v.x) && std::isfinite(v.y)))
      throw InvalidInput("footprint: length and width must be positive metres, got (" + fmt(v.x) + ", " +
                         fmt(v.y) + ")");
    s.rect = RectFootprint{v.x, v.y};
    // NB: the disc that holds the rectangle at every heading (half its diagonal).
    s.radius = 0.5 * std::hypot(v.x, v.y);
    return s;
  }
  if (!std::isfinite(robot_radius) || robot_radius < 0.0)
    throw InvalidInput("robot_radius_m must be a finite radius >= 0 in metres, got " + fmt(robot_radius));
  s.radius = robot_radius;
  return s;
}

namespace {

/// The keyword `name` as the declared field `f` takes it; choices accept any object
/// whose str() is a choice name (connectivity=8 is "8").
std::optional<OptionValue> keyword_value(const OptionSpec& f, Kwargs& kw, const std::string& name) {
  switch (f.kind) {
    case OptionKind::real: if (auto v = kw.opt<double>(name.c_str())) return OptionValue(*v); break;
    case OptionKind::integer:
      // NB: a count that cannot be negative converts as unsigned: -1 is a TypeError naming it.
      if (f.bounds.lo >= 0.0) {
        if (auto v = kw.opt<unsigned long long>(name.c_str())) return OptionValue(static_cast<long long>(*v));
      } else if (auto v = kw.opt<long long>(name.c_str())) {
        return OptionValue(*v);
      }
      break;
    case OptionKind::boolean: if (auto v = kw.opt<bool>(name.c_str())) return OptionValue(*v); break;
    case OptionKind::choice:
      if (kw.has(name.c_str())) return OptionValue(std::string(py::str(kw.raw(name.c_str()))));
      break;
  }
  return std::nullopt;
}

/// The keywords named as the declared fields' last components (the CLI flags' names with
/// underscores: w1_min, density_radius_m, ob_radius_m, ...), except `skip`.
template <class T>
void declared_keywords(const OptionSet<T>& set, unsigned surface, Kwargs& kw, const std::vector<std::string>& skip,
                       std::vector<OptionAssignment>& out) {
  for (const OptionSpec& f : set.fields()) {
    if (!f.on(surface) || std::find(skip.begin(), skip.end(), f.name) != skip.end()) continue;
    if (auto v = keyword_value(f, kw, f.flag_leaf())) out.emplace_back(f.name, std::move(*v));
  }
}

std::string underscored(std::string name) {
  std::replace(name.begin(), name.end(), '.', '_');
  return name;
}

py::object option_py(const OptionValue& v) {
  if (const double* d = std::get_if<double>(&v)) return std::isfinite(*d) ? py::object(py::float_(*d)) : py::object(py::str(format_option_number(*d)));
  if (const long long* i = std::get_if<long long>(&v)) return py::int_(*i);
  if (const bool* b = std::get_if<bool>(&v)) return py::bool_(*b);
  return py::str(std::get<std::string>(v));
}

}  // namespace

std::vector<OptionAssignment> keyword_options(const std::vector<OptionSpec>& fields, unsigned surface, Kwargs& kw,
                                              const KeywordAliases& aliases, const std::vector<std::string>& skip) {
  std::vector<OptionAssignment> out;
  for (const OptionSpec& f : fields) {
    if (!f.on(surface) || std::find(skip.begin(), skip.end(), f.name) != skip.end()) continue;
    std::vector<std::string> keys = {underscored(f.name)};
    if (!f.alias.empty()) keys.push_back(underscored(f.alias));
    for (const auto& [key, name] : aliases)
      if (f.named(name)) keys.push_back(key);
    std::string from;
    for (const std::string& key : keys) {
      std::optional<OptionValue> v = keyword_value(f, kw, key);
      if (!v) continue;
      if (!from.empty())
        throw InvalidInput("keywords '" + from + "' and '" + key + "': expected one of them, got both (" + f.name + ")");
      from = key;
      out.emplace_back(f.name, std::move(*v));
    }
  }
  return out;
}

SearchOptions search_options(PlannerKind kind, const std::string& reading, double robot_radius, Kwargs& kw) {
  // NB: the declared options (search_option_set): the planner's defaults first, then the keywords.
  std::vector<OptionAssignment> given = {{"planner", std::string(to_string(kind))}, {"reading", reading}};
  declared_keywords(search_option_set(), kOptionCli, kw, {"planner", "reading", "robot_radius_m"}, given);
  SearchOptions o;
  search_option_set().apply_preset(o, given);
  search_option_set().apply(o, given);
  o.robot_radius_m = robot_radius;
  if (kw.has("guideline")) o.reference8.guideline = to_points(kw.raw("guideline"), "guideline");
  validate(o);
  return o;
}

RealismOptions realism_options(const RealismOptions& base, py::handle level, Kwargs& kw) {
  // NB: the level is the set's selector: applied first, it resets every field, and the
  // keywords then override single fields (the order of simulate's --realism and --set).
  std::vector<OptionAssignment> given;
  if (!level.is_none()) {
    if (!py::isinstance<py::str>(level)) throw py::type_error("realism: expected a level name (str) or None");
    given.emplace_back("level", level.cast<std::string>());
  }
  for (OptionAssignment& a : keyword_options(realism_option_set().fields(), kOptionYaml, kw, {}, {"level"}))
    given.push_back(std::move(a));
  RealismOptions o = base;
  realism_option_set().apply_preset(o, given, "realism");
  realism_option_set().apply(o, given, "realism");
  o.validate();
  return o;
}

SmoothOptions smooth_options(py::handle dict) {
  SmoothOptions o;
  if (dict.is_none()) return o;
  if (!py::isinstance<py::dict>(dict)) throw py::type_error("smooth_options: expected a dict of SmoothOptions fields");
  const py::kwargs kwd = py::reinterpret_borrow<py::kwargs>(dict);
  Kwargs kw(kwd, "smooth_options");
  std::vector<OptionAssignment> given;
  declared_keywords(smooth_option_set(), kOptionJson, kw, {}, given);
  kw.finish();
  smooth_option_set().apply(o, given, "smooth_options");
  bool min_given = false, fine_given = false;
  for (const OptionAssignment& a : given) {
    min_given = min_given || a.first == "min_turning_radius_m";
    fine_given = fine_given || a.first == "fine_grid_min_turning_radius_m";
  }
  keep_given_turning_radius(o, min_given, fine_given);  // an explicit radius holds on fine grids too
  validate_smooth_options(o);
  return o;
}

SmoothOptions smooth_for_radius(SmoothOptions o, double robot_radius) {
  if (robot_radius > 0.0) {
    o.robot_radius_m = robot_radius;
    o.outside = OutsideMap::blocked;
  }
  return o;
}

MetricPolicy metric_policy(const GridMap& map, double robot_radius, std::optional<double> cr_radius,
                           double sample_step) {
  MetricPolicy p;
  p.clearance_radius_m = robot_radius;
  p.collision_radius_m = cr_radius;
  p.sample_step_m = sample_step;
  (void)p.collision_options(map);  // validates both discs
  return p;
}

py::dict metrics_dict(const PathMetrics& m) { return fields_dict(m); }

py::dict smooth_dict(const SmoothResult& r) { return fields_dict(r); }

py::dict options_dict(const SearchOptions& o) {
  // NB: the keys of `chargenav plan --json`'s options (the declared names, nested at the dots).
  py::dict d;
  const std::vector<std::optional<OptionValue>> values = search_option_set().values(o);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const OptionSpec& f = search_option_set().fields()[i];
    if (!f.on(kOptionJson) || !values[i]) continue;
    const std::string& n = f.name;
    const std::size_t dot = n.find('.');
    if (dot == std::string::npos) {
      d[py::str(n)] = option_py(*values[i]);
      continue;
    }
    const py::str head(n.substr(0, dot));
    if (!d.contains(head)) d[head] = py::dict();
    py::dict sub = d[head].cast<py::dict>();
    sub[py::str(n.substr(dot + 1))] = option_py(*values[i]);
  }
  d["effective_corner_rule"] = std::string(to_string(effective_corner_rule(o)));
  return d;
}

}  // namespace chargenav::python
