#pragma once
/// CLI flags made from declared options (core/options.hpp): one flag per field on the
/// CLI surface, named as the field with dashes (`improved.w1_min` -> `--w1-min`, with a
/// group prefix: `--smooth-sample-step-m`), its --help text the field's doc, default and
/// constraint. A bad value is refused while parsing, with the declaration's message.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "chargenav/core/options.hpp"

// NB: declared, not included: CLI11 (header-only) costs ~5 s of compile per file, so
// only the files that register flags include <CLI/CLI.hpp>.
namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace chargenav::cli {

/// The --help line of a declared option: "doc [default X; constraint]".
std::string flag_help(const OptionSpec& spec, const std::string& default_text);

/// Adds one flag for `spec` storing its text in `storage` (checked while parsing).
CLI::Option* add_spec_flag(CLI::App* app, const OptionSpec& spec, const std::string& prefix, std::string& storage,
                           const std::string& default_text);

/// The flags of one declared option set.
class DeclaredFlags {
 public:
  using OnValue = std::function<void(const std::string& name, const OptionValue& v)>;

  /// Adds a flag to `group` for every field of `set` on the CLI surface (only those of
  /// `only` when it is not empty), except `skip`; `on_value` (optional) is called with
  /// each value as it is parsed.
  template <class T>
  void add(CLI::App* group, const OptionSet<T>& set, const std::string& prefix,
           const std::vector<std::string>& only = {}, const std::vector<std::string>& skip = {},
           OnValue on_value = {}) {
    const std::vector<std::optional<OptionValue>> defaults = set.values(set.reference());
    for (std::size_t i = 0; i < defaults.size(); ++i) {
      const OptionSpec& f = set.fields()[i];
      if (!f.on(kOptionCli)) continue;
      bool listed = only.empty(), skipped = false;
      for (const std::string& s : only) listed = listed || s == f.name;
      for (const std::string& s : skip) skipped = skipped || s == f.name;
      if (!listed || skipped) continue;
      add_one(group, f, prefix, defaults[i] ? format_option_value(*defaults[i], true) : std::string("-"), on_value);
    }
  }
  /// The values given (declaration order), parsed and checked.
  std::vector<OptionAssignment> given() const;
  bool has(const std::string& name) const;
  /// The value given for `name` (which must have been given).
  OptionValue value(const std::string& name) const;

 private:
  void add_one(CLI::App* group, const OptionSpec& spec, const std::string& prefix, const std::string& default_text,
               const OnValue& on_value);
  struct Flag {
    const OptionSpec* spec = nullptr;
    std::string flag;
    std::string text;
    bool given = false;
  };
  std::map<std::string, Flag> flags_;  // NB: node-based: CLI11 keeps pointers into it
  std::vector<std::string> order_;
};

}  // namespace chargenav::cli
