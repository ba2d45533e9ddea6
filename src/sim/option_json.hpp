#pragma once
/// Private (in-tree targets reach it as "sim/option_json.hpp"): the JSON of declared
/// options (core/options.hpp), both ways. The keys are the declared names, nested at
/// the dots ("improved.w1_min" -> {"improved": {"w1_min": ...}}); +infinity is
/// written "inf" (JSON has no infinity). Only fields on the JSON surface.
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "option_path.hpp"

namespace chargenav {

namespace detail {

inline nlohmann::json option_value_json(const OptionValue& v) {
  if (const double* d = std::get_if<double>(&v)) return std::isfinite(*d) ? nlohmann::json(*d) : nlohmann::json(format_option_number(*d));
  if (const long long* i = std::get_if<long long>(&v)) return *i;
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  return std::get<std::string>(v);
}

/// The JSON value `j` as the spec's kind; throws InvalidInput naming `field`.
inline OptionValue option_value_from_json(const OptionSpec& s, const nlohmann::json& j, const std::string& field) {
  switch (s.kind) {
    case OptionKind::real:
      if (j.is_number()) return j.get<double>();
      if (j.is_string()) return s.parse(j.get<std::string>(), field);
      break;
    case OptionKind::integer:
      if (j.is_number_integer()) return j.get<long long>();
      break;
    case OptionKind::boolean:
      if (j.is_boolean()) return j.get<bool>();
      break;
    case OptionKind::choice:
      if (j.is_string()) return j.get<std::string>();
      break;
  }
  option_error(field, s.expectation(), j.dump());
}

}  // namespace detail

/// `o`'s declared options as nested JSON.
template <class T>
nlohmann::json options_to_json(const OptionSet<T>& set, const T& o) {
  nlohmann::json j = nlohmann::json::object();
  const std::vector<std::optional<OptionValue>> values = set.values(o);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const OptionSpec& f = set.fields()[i];
    if (!f.on(kOptionJson) || !values[i]) continue;
    nlohmann::json* at = &j;
    for (const std::string& part : detail::split_option_path(f.name)) at = &(*at)[part];
    *at = detail::option_value_json(*values[i]);
  }
  return j;
}

/// Applies the declared options present in `j` to `o` (the selectors' preset first,
/// then the other fields; each value checked); throws InvalidInput naming the field.
template <class T>
void options_from_json(const OptionSet<T>& set, const nlohmann::json& j, T& o, const std::string& prefix = {}) {
  std::vector<OptionAssignment> given;
  for (const OptionSpec& f : set.fields()) {
    if (!f.on(kOptionJson)) continue;
    // NB: the name or the alias (older traces); both is an error (OptionSet::apply).
    for (const std::string* spelling : {&f.name, &f.alias}) {
      if (spelling->empty()) continue;
      const nlohmann::json* at = &j;
      for (const std::string& part : detail::split_option_path(*spelling)) {
        if (!at->is_object() || !at->contains(part)) {
          at = nullptr;
          break;
        }
        at = &(*at)[part];
      }
      if (at != nullptr)
        given.emplace_back(*spelling, detail::option_value_from_json(f, *at, join_option_path(prefix, *spelling)));
    }
  }
  set.apply_preset(o, given, prefix);
  set.apply(o, given, prefix);
}

}  // namespace chargenav
