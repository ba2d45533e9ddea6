#pragma once
/// Private: YAML reading with precise errors for the scenario loader, and the reader of
/// declared options (core/options.hpp): every key of a section is checked against the
/// declared names (unknown or duplicate keys are errors), every value parsed and
/// checked against its declaration, each error a ParseError at the value's line:
///     FILE:LINE: field 'overrides.common.dwa.weights.alpha': expected a non-negative number, got -1
#include <yaml-cpp/yaml.h>

#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/geometry.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav::detail {

/// The tag of a value written by a `--set` setting (ScenarioLoadOptions::settings): when
/// a field is given by its name and its alias and one of them is a setting, the setting
/// wins (it overrides the file); otherwise both is an error.
inline constexpr std::string_view kSettingTag = "!chargenav-setting";

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  static int line_of(const YAML::Node& n);
  [[noreturn]] void fail(const YAML::Node& n, const std::string& field, const std::string& what) const;
  /// `n` must be a map whose keys are all in `allowed`, each at most once.
  void keys(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) const;
  std::string scalar(const YAML::Node& n, const std::string& path, const std::string& what) const;
  double number(const YAML::Node& n, const std::string& path) const;
  double number_in(const YAML::Node& n, const std::string& path, double lo, double hi, const char* desc) const;
  double positive(const YAML::Node& n, const std::string& path) const;
  double non_negative(const YAML::Node& n, const std::string& path) const;
  long long integer(const YAML::Node& n, const std::string& path, long long lo, long long hi) const;
  std::string string(const YAML::Node& n, const std::string& path) const { return scalar(n, path, "a string"); }
  std::string choice(const YAML::Node& n, const std::string& path, const std::vector<std::string>& options) const;
  /// A list of exactly `count` numbers.
  std::vector<double> numbers(const YAML::Node& n, const std::string& path, std::size_t count) const;
  /// [x, y].
  Vec2 xy(const YAML::Node& n, const std::string& path) const {
    const std::vector<double> v = numbers(n, path, 2);
    return {v[0], v[1]};
  }

  /// The values of the declared options under `n` (section `path`), in declaration
  /// order; `specs` are the declarations on the YAML surface, `extra` further keys the
  /// section may hold (read by the caller).
  std::vector<OptionAssignment> declared(const YAML::Node& n, const std::string& path,
                                         const std::vector<const OptionSpec*>& specs,
                                         const std::vector<std::string>& extra = {}) const;

  /// Reads the declared options of `set` under `n` into `o`: the selectors' preset
  /// first (OptionSet::apply_preset), then every other given field on top (apply).
  template <class T>
  void read(const YAML::Node& n, const std::string& path, const OptionSet<T>& set, T& o,
            const std::vector<std::string>& extra = {}) const {
    std::vector<const OptionSpec*> specs;
    for (const OptionSpec& f : set.fields())
      if (f.on(kOptionYaml)) specs.push_back(&f);
    const std::vector<OptionAssignment> given = declared(n, path, specs, extra);
    try {
      set.apply_preset(o, given, path);
      set.apply(o, given, path);
    } catch (const InvalidInput& e) {
      fail(n, path, e.what());
    }
  }

 private:
  std::string file_;
};

}  // namespace chargenav::detail
