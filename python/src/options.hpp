#pragma once
/// Keyword options of the planner, the metrics and the smoother, with the library's
/// defaults (docs/python.md, "Options"): every key is the name of the C++ field
/// (SearchOptions, ImprovedOptions, Reference8Options, SmoothOptions), so docs/search.md
/// and docs/smoothing.md document them.
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "chargenav/metrics/metric_policy.hpp"
#include "chargenav/metrics/path_metrics.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/sim/realism.hpp"
#include "chargenav/smooth/smoother.hpp"
#include "common.hpp"

namespace chargenav::python {

/// The robot a path is planned for: a disc of `radius` m, or a rectangle planned for
/// by its circumscribed disc.
struct RobotSize {
  double radius = 0.0;
  std::optional<RectFootprint> rect;
};
/// robot_radius (m) or footprint (length, width); ValueError when both or invalid.
RobotSize robot_size(double robot_radius, py::handle footprint);

/// default_options(kind) (reading 'physical') or paper_options(kind) ('paper') with the
/// keyword options on top; validated (ValueError naming the field).
SearchOptions search_options(PlannerKind kind, const std::string& reading, double robot_radius, Kwargs& kw);
/// SmoothOptions{} with the keys of `dict` on top (None: the defaults); validated.
SmoothOptions smooth_options(py::handle dict);
/// The smoother's options for a path planned for a disc of radius R: with R > 0 it keeps
/// R and the map edge counts as an obstacle (as `chargenav plan --smooth bezier`).
SmoothOptions smooth_for_radius(SmoothOptions o, double robot_radius);

/// Older keyword spellings of declared names (keyword -> declared name), e.g.
/// {"alpha", "weights.alpha"}.
using KeywordAliases = std::vector<std::pair<std::string, std::string>>;

/// The keywords of the declared `fields` on `surface` (but `skip`): each field's keyword
/// is its declared name with '_' for '.' (weights.alpha -> weights_alpha,
/// samples.vx -> samples_vx), or one of its `aliases`; a field given under two
/// spellings is a ValueError naming both. Returns (declared name, value) pairs for
/// OptionSet::apply_preset/apply, which check the values; the caller's Kwargs::finish()
/// refuses every other keyword.
std::vector<OptionAssignment> keyword_options(const std::vector<OptionSpec>& fields, unsigned surface, Kwargs& kw,
                                              const KeywordAliases& aliases = {},
                                              const std::vector<std::string>& skip = {});

/// The realism options of an episode (docs/python.md, "Realism"): `base` (the scenario's),
/// or realism_level(level) when `level` is given (a str: ideal, realistic, harsh), with
/// the keywords named as the declared realism.* options with '_' for '.' (pose_noise_m,
/// latency_cycles, slip_scale_vx, lidar_beams, ...) on top, as `simulate --realism LEVEL
/// --set realism.NAME=VALUE` applies them. Validated: ValueError naming the field
/// ("realism.level: expected one of ideal, realistic, harsh, got 'perfect'").
RealismOptions realism_options(const RealismOptions& base, py::handle level, Kwargs& kw);

/// The two metric discs of `chargenav plan` (the library's MetricPolicy, docs/metrics.md):
/// clearance for the planning disc, collisions for cr_radius, else the planning disc,
/// else a quarter cell. Validated on `map` (InvalidInput naming the field).
MetricPolicy metric_policy(const GridMap& map, double robot_radius, std::optional<double> cr_radius,
                           double sample_step);

/// The keys of `chargenav plan --json` for a PathMetrics (None for infinities).
py::object num(double v);  ///< None for a non-finite value
/// A result as a dict, from its one field list (core/result_fields.hpp): non-finite
/// OrNull values are None.
template <class T>
py::dict fields_dict(const T& r) {
  py::dict d;
  for_each_field(r, [&](std::string_view name, const auto& v) {
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<V, OrNull>) d[py::str(std::string(name))] = num(v.value);
    else if constexpr (std::is_same_v<V, std::string_view>) d[py::str(std::string(name))] = std::string(v);
    else d[py::str(std::string(name))] = v;
  });
  return d;
}
py::dict metrics_dict(const PathMetrics& m);
py::dict smooth_dict(const SmoothResult& r);
py::dict options_dict(const SearchOptions& o);
/// A finite double, or None.
py::object num(double v);

}  // namespace chargenav::python
