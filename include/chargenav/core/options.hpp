#pragma once
/// Declared options (issue 11, modelled on OMPL's declareParam and Nav2's declared
/// parameters): each option struct describes each of its fields once, in an
/// OptionSet: the name (one spelling: the YAML key path, the JSON key path, and the
/// CLI flag as the same name with dashes), the member, the type, the constraint (a
/// range or the choice names), a one-line doc, and the default (read from a reference
/// value of the struct). The YAML reader (scenarios), the JSON writer (`plan --json`,
/// traces), the CLI flags with their --help text, the docs tables (docs/cli.md,
/// docs/scenarios.md) and the per-field part of validate() are made from it.
///
/// NB: for I/O and validation only: no hot loop goes through it (the getters and
/// setters are std::functions over plain members).
///
/// Validation messages have one format everywhere (OptionSpec::check, option_error):
///     <field>: expected <what>, got <value>
/// e.g. "dwa.weights.alpha: expected a non-negative number, got -1"; the YAML reader
/// puts "FILE:LINE: field '<path>': " in front instead.
#include <functional>
#include <initializer_list>
#include <type_traits>
#include <limits>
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
  std::string name;  ///< dotted path inside its set ("improved.w1_min")
  OptionKind kind = OptionKind::real;
  std::string doc;   ///< one line
  OptionBounds bounds{};
  std::vector<std::string> choices;  ///< kind choice: the names, in order
  std::string what;  ///< wording of the constraint when the generated one is not enough
  unsigned surfaces = kOptionEverywhere;
  /// Chooses the defaults the other fields start from (e.g. SearchOptions' planner):
  /// applied first, through OptionSet::select.
  bool selector = false;
  /// Real options: the value in files = the member times this (e.g. deg for rad).
  double scale = 1.0;

  bool on(unsigned s) const noexcept { return (surfaces & s) == s; }
  /// The last component of the name ("w1_min").
  std::string leaf() const;
  /// "--" + prefix + the leaf with dashes ("--w1-min", "--smooth-sample-step-m").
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

/// One field of an OptionSet: its spec and its member's getter and setter.
template <class T>
struct OptionField : OptionSpec {
  std::function<OptionValue(const T&)> get;         ///< null for a selector without a member
  std::function<void(T&, const OptionValue&)> set;  ///< null for selectors
};

/// A given value for a field, by name (what the readers collect before applying).
using OptionAssignment = std::pair<std::string, OptionValue>;

/// The declared options of T. Build once (a function-local static), then read.
template <class T>
class OptionSet {
 public:
  /// Resets `o` from the selectors given (name, value pairs; may be empty).
  using SelectFn = std::function<void(T&, const std::vector<OptionAssignment>&)>;

  /// `reference`: where the documented defaults are read from.
  explicit OptionSet(T reference = T{}) : reference_(std::move(reference)) {}

  /// A double member; `member` is a captureless `[](auto& o) -> auto& { return o.x; }`.
  template <class F>
  OptionSet& real(std::string name, F member, OptionBounds b, std::string doc) {
    OptionField<T> f = base(std::move(name), OptionKind::real, std::move(doc));
    f.bounds = b;
    f.get = [member](const T& o) -> OptionValue { return static_cast<double>(member(const_cast<T&>(o))); };
    f.set = [member](T& o, const OptionValue& v) { member(o) = std::get<double>(v); };
    fields_.push_back(std::move(f));
    return *this;
  }
  /// An integer member (int, long long, uint64, size_t) within [lo, hi].
  template <class F>
  OptionSet& integer(std::string name, F member, long long lo, long long hi, std::string doc) {
    OptionField<T> f = base(std::move(name), OptionKind::integer, std::move(doc));
    f.bounds = OptionBounds::closed(static_cast<double>(lo), static_cast<double>(hi));
    f.get = [member](const T& o) -> OptionValue { return static_cast<long long>(member(const_cast<T&>(o))); };
    f.set = [member](T& o, const OptionValue& v) {
      auto& m = member(o);
      m = static_cast<std::remove_reference_t<decltype(m)>>(std::get<long long>(v));
    };
    fields_.push_back(std::move(f));
    return *this;
  }
  /// A bool member.
  template <class F>
  OptionSet& flag(std::string name, F member, std::string doc) {
    OptionField<T> f = base(std::move(name), OptionKind::boolean, std::move(doc));
    f.get = [member](const T& o) -> OptionValue { return static_cast<bool>(member(const_cast<T&>(o))); };
    f.set = [member](T& o, const OptionValue& v) { member(o) = std::get<bool>(v); };
    fields_.push_back(std::move(f));
    return *this;
  }
  /// An enum member and its names (one spelling each).
  template <class E, class F>
  OptionSet& choice(std::string name, F member, std::vector<std::pair<std::string, E>> names, std::string doc) {
    OptionField<T> f = base(std::move(name), OptionKind::choice, std::move(doc));
    for (const auto& [n, e] : names) f.choices.push_back(n);
    f.get = [member, names](const T& o) -> OptionValue {
      const E e = member(const_cast<T&>(o));
      for (const auto& [n, x] : names)
        if (x == e) return n;
      return std::string("?");
    };
    f.set = [member, names](T& o, const OptionValue& v) {
      for (const auto& [n, x] : names)
        if (n == std::get<std::string>(v)) member(o) = x;
    };
    fields_.push_back(std::move(f));
    return *this;
  }
  /// A choice that selects the defaults (SearchOptions' `reading`): no member.
  OptionSet& selector(std::string name, std::vector<std::string> names, std::string doc) {
    OptionField<T> f = base(std::move(name), OptionKind::choice, std::move(doc));
    f.choices = std::move(names);
    f.selector = true;
    fields_.push_back(std::move(f));
    return *this;
  }
  /// Every field of `sub` under `prefix` ("dwa"), reached through `part` (o -> o.dwa).
  template <class U, class P>
  OptionSet& include(const std::string& prefix, const OptionSet<U>& sub, P part) {
    for (const OptionField<U>& s : sub.fields()) {
      OptionField<T> f;
      static_cast<OptionSpec&>(f) = s;
      f.name = join_option_path(prefix, s.name);
      if (s.get) f.get = [part, g = s.get](const T& o) { return g(part(const_cast<T&>(o))); };
      if (s.set) f.set = [part, st = s.set](T& o, const OptionValue& v) { st(part(o), v); };
      fields_.push_back(std::move(f));
    }
    if (sub.select_fn()) sub_selects_.push_back({prefix, [part, fn = sub.select_fn()](T& o, const std::vector<OptionAssignment>& a) {
                                                    fn(part(o), a);
                                                  }});
    return *this;
  }

  // Modifiers of the field added last.
  OptionSet& what(std::string w) { fields_.back().what = std::move(w); return *this; }
  OptionSet& only(unsigned surfaces) { fields_.back().surfaces = surfaces; return *this; }
  OptionSet& selects() { fields_.back().selector = true; return *this; }
  /// Files show member * num / den (a real option kept in rad, written in deg:
  /// scaled(180, pi)); the member is set to value * den / num.
  OptionSet& scaled(double num, double den) {
    OptionField<T>& f = fields_.back();
    f.scale = num / den;
    auto g = f.get;
    auto st = f.set;
    f.get = [g, num, den](const T& o) -> OptionValue { return std::get<double>(g(o)) * num / den; };
    f.set = [st, num, den](T& o, const OptionValue& v) { st(o, std::get<double>(v) * den / num); };
    return *this;
  }
  OptionSet& on_select(SelectFn fn) { select_ = std::move(fn); return *this; }

  const std::vector<OptionField<T>>& fields() const noexcept { return fields_; }
  const T& reference() const noexcept { return reference_; }
  const SelectFn& select_fn() const noexcept { return select_; }
  const OptionField<T>* find(std::string_view name) const noexcept {
    for (const auto& f : fields_)
      if (f.name == name) return &f;
    return nullptr;
  }

  /// Applies `given`: the selectors first (the set's own, then each included set's
  /// with its prefix stripped), then every other field in order. Each value is checked
  /// (OptionSpec::check, field named `prefix`.name); throws InvalidInput.
  void apply(T& o, const std::vector<OptionAssignment>& given, std::string_view prefix = {}) const {
    std::vector<OptionAssignment> own;
    for (const auto& [n, v] : given) {
      const OptionField<T>* f = find(n);
      if (f == nullptr) option_error(join_option_path(prefix, n), "a declared option", "an unknown name");
      f->check(v, join_option_path(prefix, n));
      if (f->selector && n.find('.') == std::string::npos) own.emplace_back(n, v);
    }
    if (!own.empty() && select_) select_(o, own);
    for (const auto& [pre, fn] : sub_selects_) {
      std::vector<OptionAssignment> sel;
      for (const auto& [n, v] : given)
        if (n.size() > pre.size() && n.compare(0, pre.size(), pre) == 0 && n[pre.size()] == '.' && find(n)->selector)
          sel.emplace_back(n.substr(pre.size() + 1), v);
      if (!sel.empty()) fn(o, sel);
    }
    for (const auto& [n, v] : given) {
      const OptionField<T>* f = find(n);
      if (!f->selector && f->set) f->set(o, v);
    }
  }

  /// Checks every field of `o` against its constraint ("<prefix>.<name>: expected ...").
  void validate(const T& o, std::string_view prefix) const {
    for (const auto& f : fields_)
      if (f.get) f.check(f.get(o), join_option_path(prefix, f.name));
  }

 private:
  OptionField<T> base(std::string name, OptionKind kind, std::string doc) const {
    OptionField<T> f;
    f.name = std::move(name);
    f.kind = kind;
    f.doc = std::move(doc);
    return f;
  }

  T reference_;
  std::vector<OptionField<T>> fields_;
  SelectFn select_;
  std::vector<std::pair<std::string, SelectFn>> sub_selects_;
};

/// One row of a docs table (options_markdown).
struct OptionDocRow {
  std::string name, accepts, doc;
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
  for (const OptionField<T>& f : set.fields()) {
    if (!f.on(surface)) continue;
    OptionDocRow row;
    row.name = surface == kOptionCli ? f.cli_flag(cli_prefix) : join_option_path(name_prefix, f.name);
    row.accepts = f.expectation();
    row.doc = f.doc;
    for (const auto& r : refs) row.defaults.push_back(f.get ? format_option_value(f.get(r.second), true) : f.choices.front());
    rows.push_back(std::move(row));
  }
  return option_rows_markdown(rows, headers);
}

}  // namespace chargenav
