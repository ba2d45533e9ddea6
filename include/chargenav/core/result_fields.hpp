#pragma once
/// Results written from one field list (docs/architecture.md, "Results").
///
/// A result type T (PathMetrics, SmoothResult, EpisodeResult, ...) declares, beside
/// itself, `template <class V> void for_each_field(const T&, V&& v)`, which calls
/// `v(name, value)` once per reported field, in the order they are shown. Every writer
/// (the CLI's JSON, the Python dicts, the trace's `result`, `simulate --json`) walks that
/// one list, so a field added there appears everywhere under the same name, and no
/// writer can drop or misspell one. The names are the JSON keys and the dict keys.
///
/// A value is one of: bool, an integer type, double, OrNull (a double written as
/// null/None when it is not finite), std::string_view.
#include <cmath>
#include <string_view>

namespace chargenav {

/// A real that is written as null (JSON) or None (Python) when it is not finite: the
/// +inf clearance of a map without obstacles, the NaN of a quantity a path does not have.
struct OrNull {
  double value = 0.0;
  bool finite() const noexcept { return std::isfinite(value); }
};

/// The names of T's fields, in order (for tests and column headers).
template <class T, class Out>
void field_names(const T& r, Out& out) {
  for_each_field(r, [&](std::string_view name, const auto&) { out.emplace_back(name); });
}

}  // namespace chargenav
