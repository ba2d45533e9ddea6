#pragma once
/// Declared options (issue 11, modelled on OMPL's declareParam and Nav2's declared
/// parameters; issue 24: one visitor per struct). Each option struct's fields are
/// described once, by one visit function (OptionVisitor): the name (one spelling: the
/// YAML key path, the JSON key path, and the CLI flag as the same name with dashes;
/// the member path, CHARGENAV_MEMBER), the type, the constraint (a range or the choice
/// names), a one-line doc; the defaults are read from a reference value of the struct.
/// The OptionSet built from it is what the YAML reader (scenarios), the JSON writer
/// (`plan --json`, traces), the CLI flags with their --help text, the docs tables
/// (docs/cli.md, docs/scenarios.md), Python's keywords and the per-field part of
/// validate() go through.
///
/// NB: for I/O and validation only: no hot loop goes through it.
///
/// Validation messages have one format everywhere (OptionSpec::check, option_error):
///     <field>: expected <what>, got <value>
/// e.g. "dwa.weights.alpha: expected a non-negative number, got -1"; the YAML reader
/// puts "FILE:LINE: field '<path>': " in front instead.
#include <initializer_list>
#include <type_traits>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace chargenav {

enum class OptionKind { real, integer, boolean, choice };

/// Where a declared option can be set or read (a bit set).
enum OptionSurface : unsigned {
  kOptionYaml = 1u,  ///< a key of the scenario file
  kOptionCli = 2u,   ///< a command-line flag (plan, compare, sweep, reproduce)
  kOptionJson = 4u,  ///< a key of the JSON output
  kOptionEverywhere = 7u,
};

/// One value of a declared option: a real, an integer, a flag or a choice name.
using OptionValue = std::variant<double, long long, bool, std::string>;

/// The numbers a real or integer option accepts.
struct OptionBounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool infinity_ok = false;  ///< +infinity accepted (written `inf`); otherwise finite only

  static OptionBounds any() noexcept { return {}; }  ///< any finite number
  static OptionBounds positive() noexcept { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static OptionBounds non_negative() noexcept { return {0.0, std::numeric_limits<double>::infinity()}; }
  static OptionBounds at_least(double lo) noexcept { return {lo, std::numeric_limits<double>::infinity()}; }
  static OptionBounds closed(double lo, double hi) noexcept { return {lo, hi}; }
  static OptionBounds open_closed(double lo, double hi) noexcept { return {lo, hi, true, false}; }
  static OptionBounds closed_open(double lo, double hi) noexcept { return {lo, hi, false, true}; }
  OptionBounds or_infinity() const noexcept {
    OptionBounds b = *this;
    b.infinity_ok = true;
    return b;
  }
  bool contains(double v) const noexcept;
};

/// The description of one option (everything but its member).
struct OptionSpec {
  std::string name;  ///< dotted path inside its set ("improved.w1_min"): what writers write
  /// The C++ member path it reaches ("improved.w1_min"; empty for a selector without a
  /// member). Equal to the name but for the exceptions OptionMore::name gives.
  std::string path;
  /// The old name (issue 24: "weights.alpha" for critics.head.weight), accepted by every
  /// reader exactly like the name; empty: none. Giving both in one input is an error.
  std::string alias;
  bool has_member = true;  ///< false: a selector that only chooses the defaults
  OptionKind kind = OptionKind::real;
  std::string doc;   ///< one line
  OptionBounds bounds{};
  std::vector<std::string> choices;  ///< kind choice: the names, in order
  std::string what;  ///< wording of the constraint when the generated one is not enough
  unsigned surfaces = kOptionEverywhere;
  /// Chooses the defaults the other fields start from (e.g. SearchOptions' planner):
  /// applied first, by OptionSet::apply_preset.
  bool selector = false;
  /// Real options: the value in files = the member times this (e.g. deg for rad).
  double scale = 1.0;

  bool on(unsigned s) const noexcept { return (surfaces & s) == s; }
  /// The last component of the name ("w1_min").
  std::string leaf() const;
  /// `n` is the name or the alias.
  bool named(std::string_view n) const noexcept { return n == name || (!alias.empty() && n == alias); }
  /// The last component of the alias, else of the name: the CLI flag's and Python
  /// keyword's spelling, kept as it was when a field got its member path as its name.
  std::string flag_leaf() const;
  /// "--" + prefix + flag_leaf() with dashes ("--w1-min", "--smooth-sample-step-m").
  std::string cli_flag(std::string_view prefix) const;
  /// What is accepted, as it follows "expected ": "a positive number", "an integer in
  /// 1..1000", "one of keep, merge", "true or false".
  std::string expectation() const;
  /// Throws InvalidInput("<field>: expected <expectation>, got <value>").
  void check(const OptionValue& v, std::string_view field) const;
  /// Parses a CLI argument or a YAML scalar (numbers, `inf`, true/false/yes/no/on/off,
  /// names); throws InvalidInput("<field>: expected ..., got '<text>'"). Does not check
  /// the bounds (check() does).
  OptionValue parse(std::string_view text, std::string_view field) const;
};

/// A number as %.6g when that reads back exactly, else %.17g ("1e-09", "0.1", "inf").
std::string format_option_number(double v);
/// A value as the messages and CLI write it (numbers, true/false, names); with
/// `for_docs`, reals with 6 significant digits (10 deg, not 10.000000000000002).
std::string format_option_value(const OptionValue& v, bool for_docs = false);
/// "a.b" from "a" and "b" ("b" when a is empty).
std::string join_option_path(std::string_view a, std::string_view b);

// --- the one set of validation helpers (every module's validate() uses them) ---

/// Throws InvalidInput("<field>: expected <expected>, got <got>").
[[noreturn]] void option_error(std::string_view field, std::string_view expected, std::string_view got);
/// option_error(field, expected, format_option_number(got)) unless ok.
void require_option(bool ok, std::string_view field, std::string_view expected, double got);
/// `v` within `b` (expected: the bounds' wording, or `what` when given).
void require_bounds(double v, const OptionBounds& b, std::string_view field, std::string_view what = {});
void require_positive(double v, std::string_view field);      ///< a positive finite number
void require_non_negative(double v, std::string_view field);  ///< a non-negative finite number
void require_finite(double v, std::string_view field);        ///< any finite number
/// An integer in lo..hi.
void require_count(long long v, long long lo, long long hi, std::string_view field);
/// lo <= hi ("<lo_field>: expected <= <hi_field> (<hi>), got <lo>").
void require_ordered(double lo, double hi, std::string_view lo_field, std::string_view hi_field);
/// The wording of `b` ("a positive number", "a number in [0, 45)", ...).
std::string bounds_expectation(const OptionBounds& b, bool integer);

/// The choice names of enum values, spelled by their to_string() (found by ADL), so a
/// declared choice and the enum's own name can never differ.
template <class E>
std::vector<std::pair<std::string, E>> choice_names(std::initializer_list<E> values) {
  std::vector<std::pair<std::string, E>> out;
  for (const E e : values) out.emplace_back(std::string(to_string(e)), e);
  return out;
}

/// Extras of one declaration (OptionVisitor's last argument; all optional).
struct OptionMore {
  std::string_view what{};                ///< OptionSpec::what
  unsigned surfaces = kOptionEverywhere;  ///< OptionSpec::surfaces
  bool selects = false;                   ///< OptionSpec::selector (applied by OptionSet::apply_preset)
  /// Real options: files show member * scale_num / scale_den (deg for a member in rad:
  /// 180, pi); the member is set to value * scale_den / scale_num.
  double scale_num = 1.0, scale_den = 1.0;
  /// The declared name when it is not the member path. NB: on a field, each use is an
  /// exception with its reason beside it (a unit other than the member's);
  /// tests/cli/test_option_names.cpp lists them all. On an include: the group's name.
  std::string_view name{};
  /// The old name (OptionSpec::alias), relative like the name; on an include, the old
  /// name of the group (the fields' aliases are under it).
  std::string_view alias{};
  /// include: the fields' old names had no group prefix (their aliases have none).
  bool flat_alias = false;
};

/// A given value for a field, by name (what the readers collect before applying).
using OptionAssignment = std::pair<std::string, OptionValue>;

template <class T>
class OptionSet;

/// Walks the declared fields of one object: the one description of an options struct
/// is a function `template <class O> void visit(OptionVisitor& v, O& o)` (O the struct or
/// its const) calling real/integer/flag/choice/selector/include once per field, in the
/// order of the docs tables. OptionSet runs it to describe the fields (on its
/// reference), read an object's values, and set the given ones; nothing else reaches
/// the members. NB: for I/O and validation only; no hot loop goes through it.
class OptionVisitor {
 public:
  enum class Mode {
    describe,  ///< record every field's spec and value (a const object)
    read,      ///< record every field's value (a const object)
    write,     ///< set the fields named in `given` (selectors excepted)
    preset,    ///< apply the included sets' presets for the selectors in `given`
  };
  explicit OptionVisitor(Mode mode, const std::vector<OptionAssignment>* given = nullptr)
      : mode_(mode), given_(given) {}

  /// A double member within `b`.
  template <class M>
  void real(M& member, std::string_view path, OptionBounds b, std::string_view doc, const OptionMore& more = {}) {
    OptionSpec s = spec(path, OptionKind::real, doc, more);
    s.bounds = b;
    s.scale = more.scale_num / more.scale_den;
    if (recording()) return record(std::move(s), static_cast<double>(member) * more.scale_num / more.scale_den);
    if constexpr (!std::is_const_v<M>)
      if (const OptionValue* v = given(s)) member = std::get<double>(*v) * more.scale_den / more.scale_num;
  }
  /// An integer member (int, long long, uint64, size_t) within lo..hi.
  template <class M>
  void integer(M& member, std::string_view path, long long lo, long long hi, std::string_view doc,
               const OptionMore& more = {}) {
    OptionSpec s = spec(path, OptionKind::integer, doc, more);
    s.bounds = OptionBounds::closed(static_cast<double>(lo), static_cast<double>(hi));
    if (recording()) return record(std::move(s), static_cast<long long>(member));
    if constexpr (!std::is_const_v<M>)
      if (const OptionValue* v = given(s)) member = static_cast<M>(std::get<long long>(*v));
  }
  /// A bool member.
  template <class M>
  void flag(M& member, std::string_view path, std::string_view doc, const OptionMore& more = {}) {
    OptionSpec s = spec(path, OptionKind::boolean, doc, more);
    if (recording()) return record(std::move(s), static_cast<bool>(member));
    if constexpr (!std::is_const_v<M>)
      if (const OptionValue* v = given(s)) member = std::get<bool>(*v);
  }
  /// An enum member and its names (one spelling each).
  template <class M, class E>
  void choice(M& member, std::string_view path, const std::vector<std::pair<std::string, E>>& names,
              std::string_view doc, const OptionMore& more = {}) {
    static_assert(std::is_same_v<std::remove_const_t<M>, E>, "the names are of the member's enum");
    OptionSpec s = spec(path, OptionKind::choice, doc, more);
    for (const auto& [n, e] : names) s.choices.push_back(n);
    if (recording()) {
      std::string name = "?";
      for (const auto& [n, e] : names)
        if (e == member) name = n;
      return record(std::move(s), std::move(name));
    }
    if constexpr (!std::is_const_v<M>)
      if (const OptionValue* v = given(s))
        for (const auto& [n, e] : names)
          if (n == std::get<std::string>(*v)) member = e;
  }
  /// A choice that selects the defaults without a member (SearchOptions' `reading`):
  /// only OptionSet::apply_preset reads it.
  void selector(std::string_view name, std::vector<std::string> names, std::string_view doc,
                const OptionMore& more = {}) {
    OptionSpec s = spec(name, OptionKind::choice, doc, more);
    s.path.clear();
    s.has_member = false;
    s.selector = true;
    s.choices = std::move(names);
    if (recording()) record(std::move(s), std::nullopt);
  }
  /// Every field of `sub` (declared by `set`) under `path` (or more.name), e.g.
  /// include(dwa_option_set(), CHARGENAV_MEMBER(o, dwa)).
  template <class S>
  void include(const OptionSet<std::remove_const_t<S>>& set, S& sub, std::string_view path,
               const OptionMore& more = {});

  const std::vector<OptionSpec>& specs() const noexcept { return specs_; }
  const std::vector<std::optional<OptionValue>>& values() const noexcept { return values_; }

 private:
  bool recording() const noexcept { return mode_ == Mode::describe || mode_ == Mode::read; }
  OptionSpec spec(std::string_view path, OptionKind kind, std::string_view doc, const OptionMore& more) const {
    OptionSpec s;
    const std::string_view leaf = more.name.empty() ? path : more.name;
    s.name = join_option_path(prefix_, leaf);
    s.path = join_option_path(path_prefix_, path);
    s.alias = join_option_path(alias_prefix_, more.alias.empty() ? leaf : more.alias);
    if (s.alias == s.name) s.alias.clear();
    s.kind = kind;
    s.what = std::string(more.what);
    s.surfaces = more.surfaces;
    s.selector = more.selects;
    if (mode_ == Mode::describe) s.doc = std::string(doc);
    return s;
  }
  void record(OptionSpec s, std::optional<OptionValue> v) {
    if (mode_ == Mode::describe) specs_.push_back(std::move(s));
    values_.push_back(std::move(v));
  }
  /// The value given for `s` (write mode; selectors are apply_preset's), else null.
  const OptionValue* given(const OptionSpec& s) const {
    if (mode_ != Mode::write || s.selector) return nullptr;
    for (const auto& [n, v] : *given_)
      if (n == s.name) return &v;
    return nullptr;
  }

  Mode mode_;
  const std::vector<OptionAssignment>* given_;
  std::string prefix_, path_prefix_, alias_prefix_;
  std::vector<OptionSpec> specs_;
  std::vector<std::optional<OptionValue>> values_;
};

/// The declared options of T: its visit function, a reference value (the documented
/// defaults) and, for a set with selectors, its preset (the defaults a selection starts
/// from). Build once (a function-local static), then read. Readers apply given values
/// in two visible steps: apply_preset() (the selectors: SearchOptions' planner and
/// reading, RobotModel's kind), then apply() (every other field on top).
template <class T>
class OptionSet {
 public:
  using Visit = void (*)(OptionVisitor&, T&);
  using VisitConst = void (*)(OptionVisitor&, const T&);
  /// Resets `o` from the selectors given (name, value pairs of this set's own selectors).
  using Preset = void (*)(T&, const std::vector<OptionAssignment>&);

  OptionSet(T reference, Visit visit, VisitConst visit_const, Preset preset = nullptr)
      : reference_(std::move(reference)), visit_(visit), visit_const_(visit_const), preset_(preset) {
    OptionVisitor v(OptionVisitor::Mode::describe);
    visit_const_(v, reference_);
    fields_ = v.specs();
  }

  const std::vector<OptionSpec>& fields() const noexcept { return fields_; }
  const T& reference() const noexcept { return reference_; }
  /// The field named `name` or with the alias `name`.
  const OptionSpec* find(std::string_view name) const noexcept {
    for (const auto& f : fields_)
      if (f.named(name)) return &f;
    return nullptr;
  }
  /// `o`'s value of each field, in the order of fields() (none for a selector without a member).
  std::vector<std::optional<OptionValue>> values(const T& o) const {
    OptionVisitor v(OptionVisitor::Mode::read);
    visit_const_(v, o);
    return v.values();
  }
  /// `o`'s value of the field `name` (a declared field with a member).
  OptionValue value(const T& o, std::string_view name) const {
    const std::vector<std::optional<OptionValue>> all = values(o);
    for (std::size_t i = 0; i < fields_.size(); ++i)
      if (fields_[i].named(name) && all[i]) return *all[i];
    option_error(name, "a declared option with a member", "an unknown name");
  }

  /// Step 1 of applying `given`: each value checked (OptionSpec::check, field named
  /// `prefix`.name), then the selectors among them reset `o` to the defaults they choose:
  /// this set's own preset first, then each included set's (with its prefix stripped).
  void apply_preset(T& o, const std::vector<OptionAssignment>& given_any, std::string_view prefix = {}) const {
    const std::vector<OptionAssignment> given = canonical(given_any, prefix);
    std::vector<OptionAssignment> own, all;
    for (const auto& a : given)
      if (find(a.first)->selector) (a.first.find('.') == std::string::npos ? own : all).push_back(a);
    if (!own.empty() && preset_ != nullptr) preset_(o, own);
    if (all.empty()) return;
    OptionVisitor v(OptionVisitor::Mode::preset, &all);
    visit_(v, o);
  }
  /// Step 2: each value checked, then every field but the selectors set to its value.
  void apply(T& o, const std::vector<OptionAssignment>& given_any, std::string_view prefix = {}) const {
    const std::vector<OptionAssignment> given = canonical(given_any, prefix);
    OptionVisitor v(OptionVisitor::Mode::write, &given);
    visit_(v, o);
  }
  /// Checks every field of `o` against its constraint ("<prefix>.<name>: expected ...").
  void validate(const T& o, std::string_view prefix) const {
    const std::vector<std::optional<OptionValue>> all = values(o);
    for (std::size_t i = 0; i < fields_.size(); ++i)
      if (all[i]) fields_[i].check(*all[i], join_option_path(prefix, fields_[i].name));
  }

  Visit visit_fn() const noexcept { return visit_; }
  VisitConst visit_const_fn() const noexcept { return visit_const_; }
  Preset preset_fn() const noexcept { return preset_; }

 private:
  /// `given` with every alias replaced by its name, each value checked (the field named
  /// as given); an unknown name, or a field given twice (by its name and its alias), throws.
  std::vector<OptionAssignment> canonical(const std::vector<OptionAssignment>& given, std::string_view prefix) const {
    std::vector<OptionAssignment> out;
    std::vector<std::string> spelled;
    for (const auto& [n, v] : given) {
      const OptionSpec* f = find(n);
      if (f == nullptr) option_error(join_option_path(prefix, n), "a declared option", "an unknown name");
      f->check(v, join_option_path(prefix, n));
      for (std::size_t i = 0; i < out.size(); ++i)
        if (out[i].first == f->name && spelled[i] != n)
          option_error(join_option_path(prefix, n), "either it or its other name " + join_option_path(prefix, spelled[i]),
                       "both");
      out.emplace_back(f->name, v);
      spelled.push_back(n);
    }
    return out;
  }

  T reference_;
  Visit visit_;
  VisitConst visit_const_;
  Preset preset_;
  std::vector<OptionSpec> fields_;
};

template <class S>
void OptionVisitor::include(const OptionSet<std::remove_const_t<S>>& set, S& sub, std::string_view path,
                            const OptionMore& more) {
  const std::string name = more.name.empty() ? std::string(path) : std::string(more.name);
  const std::string alias = more.flat_alias ? std::string() : more.alias.empty() ? name : std::string(more.alias);
  if constexpr (!std::is_const_v<S>) {
    // NB: the included set's preset, for its selectors under this prefix (a set included
    // without a prefix has none to select).
    if (mode_ == Mode::preset && !name.empty() && set.preset_fn() != nullptr) {
      const std::string pre = join_option_path(prefix_, name) + ".";
      std::vector<OptionAssignment> sel;
      for (const auto& [n, v] : *given_)
        if (n.size() > pre.size() && n.compare(0, pre.size(), pre) == 0 && n.find('.', pre.size()) == std::string::npos)
          sel.emplace_back(n.substr(pre.size()), v);
      if (!sel.empty()) set.preset_fn()(sub, sel);
    }
  }
  const std::string keep = prefix_, keep_path = path_prefix_, keep_alias = alias_prefix_;
  prefix_ = join_option_path(prefix_, name);
  path_prefix_ = join_option_path(path_prefix_, path);
  alias_prefix_ = join_option_path(alias_prefix_, alias);
  if constexpr (std::is_const_v<S>) {
    // NB: the const visit (describe, read) of the sub-struct, through the set's own
    // visit function for const objects.
    set.visit_const_fn()(*this, sub);
  } else {
    set.visit_fn()(*this, sub);
  }
  prefix_ = keep;
  path_prefix_ = keep_path;
  alias_prefix_ = keep_alias;
}

/// One row of a docs table (options_markdown).
struct OptionDocRow {
  std::string name, accepts, doc;
  std::string alias;  ///< the old name, shown as "also: <alias>" (empty: none)
  std::vector<std::string> defaults;
};
/// A GitHub Markdown table: | `name` | accepts | <one column per default> | meaning |.
std::string option_rows_markdown(const std::vector<OptionDocRow>& rows, const std::vector<std::string>& default_headers);

/// The docs table of `set` on `surface` (kOptionYaml/kOptionJson: the names under
/// `name_prefix`; kOptionCli: the flags with `cli_prefix`), with one default column per
/// reference (none given: the set's own reference, column "default"). docs/cli.md and
/// docs/scenarios.md hold these tables; a test checks they match.
template <class T>
std::string options_markdown(const OptionSet<T>& set, unsigned surface, const std::string& name_prefix,
                             const std::string& cli_prefix = {},
                             const std::vector<std::pair<std::string, T>>& references = {}) {
  std::vector<std::pair<std::string, T>> refs = references;
  if (refs.empty()) refs.emplace_back("default", set.reference());
  std::vector<std::string> headers;
  for (const auto& r : refs) headers.push_back(r.first);
  std::vector<OptionDocRow> rows;
  std::vector<std::vector<std::optional<OptionValue>>> values;
  for (const auto& r : refs) values.push_back(set.values(r.second));
  for (std::size_t i = 0; i < set.fields().size(); ++i) {
    const OptionSpec& f = set.fields()[i];
    if (!f.on(surface)) continue;
    OptionDocRow row;
    row.name = surface == kOptionCli ? f.cli_flag(cli_prefix) : join_option_path(name_prefix, f.name);
    if (surface != kOptionCli && !f.alias.empty()) row.alias = join_option_path(name_prefix, f.alias);
    row.accepts = f.expectation();
    row.doc = f.doc;
    for (const auto& v : values) row.defaults.push_back(v[i] ? format_option_value(*v[i], true) : f.choices.front());
    rows.push_back(std::move(row));
  }
  return option_rows_markdown(rows, headers);
}

}  // namespace chargenav
