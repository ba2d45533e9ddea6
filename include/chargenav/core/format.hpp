#pragma once
/// The one number formatter of chargenav: every number in a table, a report, an
/// error message or a generated file goes through format_number() (or one of its
/// shortcuts below), so a value reads the same wherever it is printed.
///
/// NB: non-finite values are always "inf", "-inf" and "nan", in every notation (a
/// caller that prints "no value" as "-" or an empty field tests std::isnan first).
/// The text is locale independent.
#include <string>

namespace chargenav {

/// How format_number() writes a number.
enum class Notation {
  fixed,        ///< printf %.Nf: N decimals ("12.50")
  general,      ///< printf %.Ng: N significant digits, an exponent where needed ("1e-09", "0.0125")
  shortest,     ///< the shortest text that reads back as exactly the value (std::to_chars); N unused
  trimmed,      ///< %.Nf without trailing zeros and point, "-0" as "0" ("12.5", "3"): YAML and prose
  scientific,   ///< printf %.Ne: N decimals of the mantissa ("1.25e+05"): colour-scale labels
};

/// `v` in notation `n` with `digits` decimals (fixed, trimmed, scientific; clamped to [0, 30]) or
/// significant digits (general; clamped to [1, 30]).
std::string format_number(double v, Notation n, int digits);

/// Fixed point with `decimals` decimals ("%.3f"): tables and reports.
inline std::string fmt(double v, int decimals = 3) { return format_number(v, Notation::fixed, decimals); }
/// `digits` significant digits ("%.6g" by default): messages, and timings whose
/// magnitudes span 1e-6 .. 1 s (fmt_g(t, 3)).
inline std::string fmt_g(double v, int digits = 6) { return format_number(v, Notation::general, digits); }
/// The shortest exact text (std::to_chars): files that are read back.
inline std::string fmt_shortest(double v) { return format_number(v, Notation::shortest, 0); }
/// At most `decimals` decimals, trailing zeros dropped ("0.2", "12", "-1.25").
inline std::string fmt_trim(double v, int decimals = 3) { return format_number(v, Notation::trimmed, decimals); }

}  // namespace chargenav
