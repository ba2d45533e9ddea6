#include "chargenav/core/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace chargenav {

std::string format_number(double v, Notation n, int digits) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // NB: large enough for %.30f of the largest double (309 integer digits).
  char buf[400];
  switch (n) {
    case Notation::shortest: {
      const auto res = std::to_chars(buf, buf + sizeof buf, v);
      return std::string(buf, res.ptr);
    }
    case Notation::general:
      std::snprintf(buf, sizeof buf, "%.*g", std::clamp(digits, 1, 30), v);
      return buf;
    case Notation::scientific:
      std::snprintf(buf, sizeof buf, "%.*e", std::clamp(digits, 0, 30), v);
      return buf;
    case Notation::fixed:
      std::snprintf(buf, sizeof buf, "%.*f", std::clamp(digits, 0, 30), v);
      return buf;
    case Notation::trimmed: {
      std::snprintf(buf, sizeof buf, "%.*f", std::clamp(digits, 0, 30), v);
      std::string s = buf;
      if (s.find('.') != std::string::npos) {
        while (s.back() == '0') s.pop_back();
        if (s.back() == '.') s.pop_back();
      }
      return s == "-0" ? "0" : s;
    }
  }
  return {};  // unreachable: every notation returns above
}

}  // namespace chargenav
