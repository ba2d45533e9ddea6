// Tests of the one number formatter (include/chargenav/core/format.hpp): every
// notation read back and compared with the value, not golden strings alone.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/format.hpp"
#include "chargenav/core/random.hpp"

using namespace chargenav;

namespace {

double parse(const std::string& s) {
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  EXPECT_TRUE(r.ec == std::errc() && r.ptr == s.data() + s.size()) << "'" << s << "' does not read back";
  return v;
}

std::size_t decimals_of(const std::string& s) {
  const auto dot = s.find('.');
  return dot == std::string::npos ? 0 : s.size() - dot - 1;
}

std::size_t significant_digits(const std::string& s) {
  std::string m = s.substr(0, s.find_first_of("eE"));
  std::size_t n = 0;
  bool leading = true;
  for (char c : m) {
    if (c < '0' || c > '9') continue;
    if (leading && c == '0') continue;
    leading = false;
    ++n;
  }
  return n;
}

/// Calls f(v, digits) for 2000 seeded values v = span * U(-1, 1) * 10^k, k in
/// [lo, hi], with digits in [dlo, dhi].
template <class F>
void for_random_values(std::uint64_t seed, double span, int lo, int hi, int dlo, int dhi, F f) {
  Rng rng(seed);
  for (int i = 0; i < 2000; ++i) {
    const double v = rng.uniform(-span, span) * std::pow(10.0, static_cast<double>(rng.uniform_int(lo, hi)));
    f(v, static_cast<int>(rng.uniform_int(dlo, dhi)));
  }
}

}  // namespace

TEST(Format, NonFiniteHaveOneSpellingInEveryNotation) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Notation n : {Notation::fixed, Notation::general, Notation::shortest, Notation::trimmed, Notation::scientific}) {
    EXPECT_EQ(format_number(inf, n, 3), "inf");
    EXPECT_EQ(format_number(-inf, n, 3), "-inf");
    EXPECT_EQ(format_number(nan, n, 3), "nan");
    EXPECT_EQ(format_number(-nan, n, 3), "nan");
  }
}

TEST(Format, FixedReadsBackWithinHalfAUnitOfTheLastDecimal) {
  for_random_values(11, 1e4, -6, 3, 0, 8, [](double v, int d) {
    const std::string s = fmt(v, d);
    EXPECT_EQ(decimals_of(s), static_cast<std::size_t>(d)) << s;
    EXPECT_LE(std::abs(parse(s) - v), 0.5 * std::pow(10.0, -d) * (1 + 1e-9) + 1e-9 * std::abs(v)) << s;
  });
  EXPECT_EQ(fmt(2.5), "2.500");  // the default: 3 decimals
}

TEST(Format, FixedIsNotTruncatedForHugeValues) {
  const std::string s = fmt(1e300, 2);
  EXPECT_EQ(s.size(), 301u + 3u);
  EXPECT_DOUBLE_EQ(parse(s), 1e300);
}

TEST(Format, GeneralKeepsAtMostItsSignificantDigits) {
  for_random_values(12, 10.0, -12, 12, 1, 17, [](double v, int d) {
    const std::string s = fmt_g(v, d);
    EXPECT_LE(significant_digits(s), static_cast<std::size_t>(d)) << s;
    EXPECT_LE(std::abs(parse(s) - v), 0.5 * std::pow(10.0, 1 - d) * std::abs(v) * (1 + 1e-9)) << s << " " << d;
  });
  EXPECT_EQ(fmt_g(1e-9), "1e-09");  // an exponent where %g uses one
  EXPECT_EQ(fmt_g(0.1), "0.1");
  EXPECT_EQ(fmt_g(1.0 / 3.0, 40), fmt_g(1.0 / 3.0, 30));  // digits clamped to 30
}

TEST(Format, ShortestReadsBackExactly) {
  for_random_values(13, 1.0, -300, 300, 0, 0, [](double v, int) {
    const std::string s = fmt_shortest(v);
    EXPECT_EQ(parse(s), v) << s;
    // Never longer than %.17g, which always reads back.
    EXPECT_LE(s.size(), fmt_g(v, 17).size()) << s;
  });
}

TEST(Format, TrimmedIsFixedWithoutTrailingZeros) {
  Rng rng(14);
  for (int i = 0; i < 2000; ++i) {
    const double v = std::round(rng.uniform(-100.0, 100.0) * 1e3) / std::pow(10.0, rng.uniform_int(0, 5));
    const std::string t = fmt_trim(v, 3), f = fmt(v, 3);
    EXPECT_DOUBLE_EQ(parse(t), parse(f)) << t << " vs " << f;
    EXPECT_NE(t.back(), '.') << t;
    if (t.find('.') != std::string::npos) EXPECT_NE(t.back(), '0') << t;
    EXPECT_EQ(f.rfind(t, 0), t == "0" && f[0] == '-' ? std::string::npos : 0u) << t << " is not a prefix of " << f;
  }
  EXPECT_EQ(fmt_trim(-0.0001), "0");  // no "-0"
  EXPECT_EQ(fmt_trim(12.0), "12");
  EXPECT_EQ(fmt_trim(120.0, 0), "120");  // whole numbers keep their zeros
}

TEST(Format, ScientificHasItsMantissaDecimalsAndReadsBack) {
  for_random_values(15, 10.0, -200, 200, 0, 12, [](double v, int d) {
    const std::string s = format_number(v, Notation::scientific, d);
    const std::size_t e = s.find('e');
    ASSERT_NE(e, std::string::npos) << s;
    EXPECT_EQ(decimals_of(s.substr(0, e)), static_cast<std::size_t>(d)) << s;
    EXPECT_LE(std::abs(parse(s) - v), 0.5 * std::pow(10.0, -d) * std::abs(v) * (1 + 1e-9)) << s;  // |v| >= 10^exponent
  });
  EXPECT_EQ(format_number(125000.0, Notation::scientific, 2), "1.25e+05");
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity(), Notation::scientific, 2), "inf");
}
