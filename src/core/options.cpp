#include "chargenav/core/options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"

namespace chargenav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool one_of(std::string_view s, std::initializer_list<std::string_view> list) {
  for (std::string_view x : list)
    if (s == x) return true;
  return false;
}

/// The number in `s` (all of it) or nullopt-like false.
bool parse_real(std::string_view text, double& out) {
  const std::string s(text);
  if (one_of(s, {"inf", "+inf", ".inf", "+.inf", ".Inf", "+.Inf", ".INF", "+.INF"})) return out = kInf, true;
  if (one_of(s, {"-inf", "-.inf", "-.Inf", "-.INF"})) return out = -kInf, true;
  if (one_of(s, {"nan", ".nan", ".NaN", ".NAN"})) return out = std::nan(""), true;
  if (s.empty() || std::isspace(static_cast<unsigned char>(s.front())) != 0) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  // NB: strtod also reads "infinity", hex floats and "nan(...)"; only plain decimals here.
  for (const char c : s)
    if (!(std::isdigit(static_cast<unsigned char>(c)) != 0 || one_of(std::string_view(&c, 1), {"+", "-", ".", "e", "E"})))
      return false;
  out = v;
  return true;
}

bool parse_integer(std::string_view text, long long& out) {
  const std::string s(text);
  if (s.empty()) return false;
  std::size_t i = (s[0] == '+' || s[0] == '-') ? 1 : 0;
  if (i == s.size()) return false;
  for (std::size_t k = i; k < s.size(); ++k)
    if (std::isdigit(static_cast<unsigned char>(s[k])) == 0) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno == ERANGE || end != s.c_str() + s.size()) return false;
  out = v;
  return true;
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace

bool OptionBounds::contains(double v) const noexcept {
  if (std::isnan(v)) return false;
  if (std::isinf(v)) return infinity_ok && v > 0.0 && hi == kInf;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string format_option_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // NB: the one number formatter (core/format.hpp): 6 significant digits when they
  // read back exactly, else the shortest exact text.
  const std::string g = fmt_g(v, 6);
  return std::strtod(g.c_str(), nullptr) == v ? g : fmt_shortest(v);
}

std::string format_option_value(const OptionValue& v, bool for_docs) {
  if (const double* d = std::get_if<double>(&v)) {
    return for_docs && std::isfinite(*d) ? fmt_g(*d, 6) : format_option_number(*d);
  }
  if (const long long* i = std::get_if<long long>(&v)) return std::to_string(*i);
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return std::get<std::string>(v);
}

std::string join_option_path(std::string_view a, std::string_view b) {
  if (a.empty()) return std::string(b);
  if (b.empty()) return std::string(a);
  return std::string(a) + "." + std::string(b);
}

std::string bounds_expectation(const OptionBounds& b, bool integer) {
  const auto n = [&](double x) { return integer ? std::to_string(static_cast<long long>(x)) : format_option_number(x); };
  const std::string inf = b.infinity_ok ? " or inf" : "";
  constexpr double kHuge = 4e18;  // integer bounds this large mean "no upper bound"
  const bool no_hi = b.hi == kInf || (integer && b.hi >= kHuge);
  const bool no_lo = b.lo == -kInf || (integer && b.lo <= -kHuge);
  if (integer) {
    if (no_lo && no_hi) return "an integer";
    if (no_hi) return "an integer >= " + n(b.lo);
    if (no_lo) return "an integer <= " + n(b.hi);
    return "an integer in " + n(b.lo) + ".." + n(b.hi);
  }
  if (no_lo && no_hi) return "a finite number" + inf;
  if (no_hi && b.lo == 0.0) return (b.lo_open ? "a positive number" : "a non-negative number") + inf;
  if (no_hi) return std::string("a number ") + (b.lo_open ? "> " : ">= ") + n(b.lo) + inf;
  if (no_lo) return std::string("a number ") + (b.hi_open ? "< " : "<= ") + n(b.hi);
  return std::string("a number in ") + (b.lo_open ? "(" : "[") + n(b.lo) + ", " + n(b.hi) + (b.hi_open ? ")" : "]");
}

std::string OptionSpec::leaf() const {
  const std::size_t dot = name.rfind('.');
  return dot == std::string::npos ? name : name.substr(dot + 1);
}

std::string OptionSpec::flag_leaf() const {
  const std::string& n = alias.empty() ? name : alias;
  const std::size_t dot = n.rfind('.');
  return dot == std::string::npos ? n : n.substr(dot + 1);
}

std::string OptionSpec::cli_flag(std::string_view prefix) const {
  // NB: the flags keep their spelling (flag_leaf) when a field's name became its member path.
  std::string s = "--" + std::string(prefix) + flag_leaf();
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

std::string OptionSpec::expectation() const {
  if (!what.empty()) return what;
  switch (kind) {
    case OptionKind::boolean: return "true or false";
    case OptionKind::choice: {
      std::string s = "one of ";
      for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
      return s;
    }
    case OptionKind::integer: return bounds_expectation(bounds, true);
    case OptionKind::real: break;
  }
  return bounds_expectation(bounds, false);
}

void OptionSpec::check(const OptionValue& v, std::string_view field) const {
  bool ok = false;
  switch (kind) {
    case OptionKind::real:
      ok = std::holds_alternative<double>(v) && bounds.contains(std::get<double>(v));
      break;
    case OptionKind::integer:
      ok = std::holds_alternative<long long>(v) && bounds.contains(static_cast<double>(std::get<long long>(v)));
      break;
    case OptionKind::boolean: ok = std::holds_alternative<bool>(v); break;
    case OptionKind::choice:
      if (const std::string* s = std::get_if<std::string>(&v))
        for (const std::string& c : choices) ok = ok || c == *s;
      break;
  }
  if (!ok) {
    const bool text = std::holds_alternative<std::string>(v);
    option_error(field, expectation(), text ? quoted(format_option_value(v)) : format_option_value(v));
  }
}

OptionValue OptionSpec::parse(std::string_view text, std::string_view field) const {
  switch (kind) {
    case OptionKind::real: {
      double v = 0.0;
      if (!parse_real(text, v)) option_error(field, "a number", quoted(text));
      if (std::isnan(v) || (std::isinf(v) && !bounds.infinity_ok))
        option_error(field, bounds.infinity_ok ? "a number or inf" : "a finite number", quoted(text));
      return v / 1.0;
    }
    case OptionKind::integer: {
      long long v = 0;
      if (!parse_integer(text, v)) option_error(field, "an integer", quoted(text));
      return v;
    }
    case OptionKind::boolean:
      if (one_of(text, {"true", "True", "TRUE", "yes", "Yes", "YES", "y", "Y", "on", "On", "ON"})) return true;
      if (one_of(text, {"false", "False", "FALSE", "no", "No", "NO", "n", "N", "off", "Off", "OFF"})) return false;
      option_error(field, "true or false", quoted(text));
    case OptionKind::choice: break;
  }
  const OptionValue v = std::string(text);
  check(v, field);
  return v;
}

// --------------------------------------------------------------- helpers ---

void option_error(std::string_view field, std::string_view expected, std::string_view got) {
  throw InvalidInput(std::string(field) + ": expected " + std::string(expected) + ", got " + std::string(got));
}

void require_option(bool ok, std::string_view field, std::string_view expected, double got) {
  if (!ok) option_error(field, expected, format_option_number(got));
}

void require_bounds(double v, const OptionBounds& b, std::string_view field, std::string_view what) {
  if (!b.contains(v)) option_error(field, what.empty() ? bounds_expectation(b, false) : std::string(what),
                                   format_option_number(v));
}

void require_positive(double v, std::string_view field) { require_bounds(v, OptionBounds::positive(), field); }
void require_non_negative(double v, std::string_view field) { require_bounds(v, OptionBounds::non_negative(), field); }
void require_finite(double v, std::string_view field) { require_bounds(v, OptionBounds::any(), field); }

void require_count(long long v, long long lo, long long hi, std::string_view field) {
  if (v < lo || v > hi)
    option_error(field, bounds_expectation(OptionBounds::closed(static_cast<double>(lo), static_cast<double>(hi)), true),
                 std::to_string(v));
}

void require_ordered(double lo, double hi, std::string_view lo_field, std::string_view hi_field) {
  if (lo > hi) option_error(lo_field, "<= " + std::string(hi_field) + " (" + format_option_number(hi) + ")",
                            format_option_number(lo));
}

std::string option_rows_markdown(const std::vector<OptionDocRow>& rows, const std::vector<std::string>& default_headers) {
  const auto esc = [](std::string t) {
    std::string out;
    for (const char c : t) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string s = "| name | accepts |";
  for (const std::string& h : default_headers) s += " " + h + " |";
  s += " meaning |\n|---|---|";
  for (std::size_t i = 0; i < default_headers.size(); ++i) s += "---|";
  s += "---|\n";
  for (const OptionDocRow& r : rows) {
    s += "| `" + r.name + "`" + (r.alias.empty() ? std::string() : " (also: `" + r.alias + "`)") + " | " + esc(r.accepts) +
         " |";
    for (const std::string& d : r.defaults) s += " " + esc(d) + " |";
    s += " " + esc(r.doc) + " |\n";
  }
  return s;
}

}  // namespace chargenav
