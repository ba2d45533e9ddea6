#include "chargenav/search/movingai_scen.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"

namespace chargenav {

namespace {

constexpr const char* kFieldNames[9] = {"bucket", "map", "map width", "map height", "start x",
                                        "start y", "goal x", "goal y", "optimal length"};

std::vector<std::string_view> split(std::string_view line, bool tabs) {
  std::vector<std::string_view> out;
  if (tabs) {
    std::size_t b = 0;
    for (;;) {
      const std::size_t e = line.find('\t', b);
      out.push_back(line.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
      if (e == std::string_view::npos) break;
      b = e + 1;
    }
  } else {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i >= line.size()) break;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      out.push_back(line.substr(i, j - i));
      i = j;
    }
  }
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

int parse_int(std::string_view s, const std::string& file, int line, int field) {
  s = trim(s);
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw ParseError(file, line,
                     std::string("field ") + std::to_string(field + 1) + " (" + kFieldNames[field] +
                         "): expected an integer, got '" + std::string(s) + "'");
  return v;
}

/// How a number was printed: digits after the point and significant digits.
struct Printed {
  double value = 0.0;
  int decimals = 0;
  int significant = 0;
};

Printed parse_printed(std::string_view s, const std::string& file, int line) {
  s = trim(s);
  Printed p;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), p.value);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(p.value))
    throw ParseError(file, line, "field 9 (optimal length): expected a number, got '" + std::string(s) + "'");
  if (p.value < 0.0)
    throw ParseError(file, line, "field 9 (optimal length): expected a length >= 0, got '" + std::string(s) + "'");
  // Count the mantissa's digits (an exponent, if any, does not change them).
  std::string_view m = s.substr(0, s.find_first_of("eE"));
  if (!m.empty() && (m.front() == '+' || m.front() == '-')) m.remove_prefix(1);
  const std::size_t dot = m.find('.');
  p.decimals = dot == std::string_view::npos ? 0 : static_cast<int>(m.size() - dot - 1);
  bool leading = true;
  for (char c : m) {
    if (c == '.') continue;
    if (leading && c == '0') continue;
    leading = false;
    ++p.significant;
  }
  return p;
}

/// The header line "version 1", else ParseError naming the file and line.
void check_version_line(std::string_view l, const std::string& name, int line) {
  const auto f = split(l, false);
  if (f.size() != 2 || f[0] != "version")
    throw ParseError(name, line, "expected the header 'version 1', got '" + std::string(l) + "'");
  double v = 0.0;
  const auto r = std::from_chars(f[1].data(), f[1].data() + f[1].size(), v);
  if (r.ec != std::errc() || r.ptr != f[1].data() + f[1].size() || v != 1.0)
    throw ParseError(name, line, "unsupported scenario version '" + std::string(f[1]) + "' (expected 1)");
}

/// Each problem's tolerance from how the file printed its optimum (see the header).
void set_tolerances(const std::vector<Printed>& printed, std::vector<ScenProblem>& out) {
  bool fixed = !printed.empty() && printed.front().decimals > 0;
  int max_sig = 0;
  for (const Printed& pr : printed) {
    fixed = fixed && pr.decimals == printed.front().decimals;
    max_sig = std::max(max_sig, pr.significant);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Printed& pr = printed[i];
    double tol;
    if (fixed) {
      tol = 0.5 * std::pow(10.0, -pr.decimals);
    } else {
      const int e = pr.value > 0.0 ? static_cast<int>(std::floor(std::log10(pr.value))) : 0;
      tol = 0.5 * std::pow(10.0, e - max_sig + 1);
      // A value printed with more decimals than that is at least that precise.
      tol = std::min(tol, pr.decimals > 0 ? 0.5 * std::pow(10.0, -pr.decimals) : tol);
      // NB: the "%g" files' lengths went through a 32-bit float before printing
      // (den520d.map.scen line 588 prints 235.764 for 235.764502: float(235.764502)
      // = 235.764496): allow one float ulp of the value.
      if (pr.value > 0.0) tol += std::ldexp(1.0, std::ilogb(pr.value) - 23);
    }
    out[i].tolerance = tol + 1e-9 * std::max(1.0, pr.value);
  }
}

}  // namespace

std::vector<ScenProblem> parse_scenarios(const std::string& text, const std::string& name) {
  std::vector<ScenProblem> out;
  std::vector<Printed> printed;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  bool have_version = false;
  while (std::getline(in, raw)) {
    ++line;
    const std::string_view l = trim(raw);
    if (l.empty()) continue;
    // 1. The header: "version N".
    if (!have_version) {
      check_version_line(l, name, line);
      have_version = true;
      continue;
    }
    // 2. A problem: 9 tab-separated fields (whitespace accepted as a fallback).
    auto f = split(l, true);
    if (f.size() != 9) f = split(l, false);
    if (f.size() != 9)
      throw ParseError(name, line, "expected 9 tab-separated fields (bucket, map, width, height, sx, sy, gx, gy, "
                                   "optimal), got " + std::to_string(f.size()));
    ScenProblem p;
    p.bucket = parse_int(f[0], name, line, 0);
    p.map = std::string(trim(f[1]));
    if (p.map.empty()) throw ParseError(name, line, "field 2 (map): empty map name");
    p.map_width = parse_int(f[2], name, line, 2);
    p.map_height = parse_int(f[3], name, line, 3);
    if (p.map_width <= 0 || p.map_height <= 0)
      throw ParseError(name, line, "fields 3-4 (map width, height): expected a positive size, got " +
                                       std::to_string(p.map_width) + "x" + std::to_string(p.map_height));
    p.start_file = {parse_int(f[4], name, line, 4), parse_int(f[5], name, line, 5)};
    p.goal_file = {parse_int(f[6], name, line, 6), parse_int(f[7], name, line, 7)};
    for (int k = 0; k < 2; ++k) {
      const Cell c = k == 0 ? p.start_file : p.goal_file;
      if (c.x < 0 || c.y < 0 || c.x >= p.map_width || c.y >= p.map_height)
        throw ParseError(name, line, std::string(k == 0 ? "fields 5-6 (start x, y)" : "fields 7-8 (goal x, y)") +
                                         ": (" + std::to_string(c.x) + "," + std::to_string(c.y) +
                                         ") is outside the " + std::to_string(p.map_width) + "x" +
                                         std::to_string(p.map_height) + " map");
    }
    // NB: MovingAI rows count from the top; GridMap row 0 is the bottom.
    p.start = {p.start_file.x, p.map_height - 1 - p.start_file.y};
    p.goal = {p.goal_file.x, p.map_height - 1 - p.goal_file.y};
    const Printed pr = parse_printed(f[8], name, line);
    p.optimal = pr.value;
    p.source = name;
    p.line = line;
    out.push_back(std::move(p));
    printed.push_back(pr);
  }
  if (!have_version) throw ParseError(name, 0, "empty scenario file: expected the header 'version 1'");

  // 3. Tolerances from the file's printing (see the header).
  set_tolerances(printed, out);
  return out;
}

std::vector<ScenProblem> load_scenarios(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ParseError(path, 0, "cannot open the scenario file");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw ParseError(path, 0, "read error");
  return parse_scenarios(ss.str(), path);
}

std::string scen_map_file_name(const ScenProblem& p) {
  const std::size_t k = p.map.find_last_of("/\\");
  return k == std::string::npos ? p.map : p.map.substr(k + 1);
}

SearchOptions scen_search_options(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::traditional: return movingai_options();
    case PlannerKind::dijkstra: {
      SearchOptions o = default_options(PlannerKind::dijkstra);
      o.corner_rule = CornerRule::need_both;
      return o;
    }
    case PlannerKind::jps: return default_options(PlannerKind::jps);
    case PlannerKind::improved: case PlannerKind::reference8: break;
  }
  throw InvalidInput("planner '" + std::string(to_string(kind)) +
                     "' does not return optimal lengths, so it cannot be checked against a scenario file: expected "
                     "traditional, dijkstra or jps");
}

ScenRunResult run_scenario(const GridMap& map, const std::vector<ScenProblem>& problems, const ScenRunOptions& opt) {
  if (opt.stride == 0) throw InvalidInput("ScenRunOptions.stride must be >= 1");
  const auto t0 = std::chrono::steady_clock::now();
  ScenRunResult r;
  Planner planner(map, opt.search);
  const double res = map.resolution();
  for (std::size_t i = opt.first; i < problems.size(); i += opt.stride) {
    if (opt.max_problems != 0 && r.problems >= opt.max_problems) break;
    const ScenProblem& p = problems[i];
    if (p.map_width != map.width() || p.map_height != map.height())
      throw InvalidInput(p.source + ":" + std::to_string(p.line) + ": the scenario is for a " +
                         std::to_string(p.map_width) + "x" + std::to_string(p.map_height) + " map, but the map is " +
                         std::to_string(map.width()) + "x" + std::to_string(map.height()));
    const PlanResult pr = planner.plan(p.start, p.goal);
    ++r.problems;
    r.expanded += pr.stats.expanded;
    r.search_time_s += pr.stats.search_time_s;
    const double got = pr.found ? pr.length_m / res : std::numeric_limits<double>::quiet_NaN();
    if (!pr.found || !(std::abs(got - p.optimal) <= p.tolerance)) {
      ScenMismatch m;
      m.index = i;
      m.source = p.source;
      m.line = p.line;
      m.expected = p.optimal;
      m.got = got;
      m.tolerance = p.tolerance;
      std::ostringstream d;
      d << p.source << ":" << p.line << ": start (" << p.start_file.x << "," << p.start_file.y << ") goal ("
        << p.goal_file.x << "," << p.goal_file.y << ") [file coordinates]: ";
      if (pr.found)
        d << "length " << fmt_g(got, 10) << " differs from the optimal " << fmt_g(p.optimal, 10) << " by "
          << fmt_g(std::abs(got - p.optimal), 10) << " > tolerance " << fmt_g(p.tolerance, 10);
      else
        d << "no path found (" << pr.message << "), optimal " << fmt_g(p.optimal, 10);
      m.detail = d.str();
      r.mismatches.push_back(std::move(m));
    }
  }
  r.total_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.expansions_per_s = r.search_time_s > 0.0 ? static_cast<double>(r.expanded) / r.search_time_s : 0.0;
  return r;
}

}  // namespace chargenav
