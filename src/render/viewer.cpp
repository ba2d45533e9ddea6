#include "chargenav/render/viewer.hpp"

#include "viewer_json.hpp"
#include "grid/io_detail.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"

namespace chargenav {

namespace detail {

// The page's assets, kept in viewer_assets/ as raw string literals so they read (and
// diff) as plain CSS / HTML / JavaScript.
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Woverlength-strings"
#endif
inline constexpr std::string_view viewer_css =
#include "viewer_assets/viewer_css.inc"
    ;
inline constexpr std::string_view viewer_body =
#include "viewer_assets/viewer_body.inc"
    ;
inline constexpr std::string_view viewer_js =
#include "viewer_assets/viewer_js.inc"
    ;
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

}  // namespace detail

namespace {

using json = nlohmann::json;

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw InvalidInput(key + ": " + what);
}

bool finite_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

/// A number or null (the trace writes non-finite values as null).
bool number_or_null(const json& v) { return v.is_null() || finite_number(v); }

const json& member(const json& obj, const std::string& key, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) bad(where + "." + key, "required key is missing");
  return *it;
}

void check_point(const json& p, const std::string& key) {
  if (!p.is_array() || p.size() < 2 || !finite_number(p[0]) || !finite_number(p[1]))
    bad(key, "expected a point [x, y] of finite numbers (m)");
}

void check_points(const json& a, const std::string& key) {
  if (!a.is_array()) bad(key, "expected an array of points [x, y]");
  for (std::size_t i = 0; i < a.size(); ++i) check_point(a[i], key + "[" + std::to_string(i) + "]");
}

void check_numbers(const json& a, const std::string& key, std::size_t min_size) {
  if (!a.is_array() || a.size() < min_size) bad(key, "expected an array of at least " + std::to_string(min_size) + " numbers");
  for (const json& v : a)
    if (!number_or_null(v)) bad(key, "expected numbers (or null)");
}

void check_in_map(long x, long y, const std::string& k, long w, long h) {
  if (x < 0 || y < 0 || x >= w || y >= h)
    bad(k, "cell (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " + std::to_string(w) + "x" +
               std::to_string(h) + " map");
}

void check_cells(const json& a, const std::string& key, long w, long h) {
  if (!a.is_array()) bad(key, "expected an array of cells [x, y]");
  for (std::size_t i = 0; i < a.size(); ++i) {
    const json& c = a[i];
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() || !c[1].is_number_integer())
      bad(k, "expected a cell [x, y] of two integers");
    check_in_map(c[0].get<long>(), c[1].get<long>(), k, w, h);
  }
}

/// A lidar trace's mark changes: [x, y, 1 marked | 0 cleared], cells of the map.
void check_mark_changes(const json& a, const std::string& key, long w, long h) {
  if (!a.is_array()) bad(key, "expected an array of mark changes [x, y, 1 | 0]");
  for (std::size_t i = 0; i < a.size(); ++i) {
    const json& c = a[i];
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (!c.is_array() || c.size() != 3 || !c[0].is_number_integer() || !c[1].is_number_integer() ||
        !c[2].is_number_integer() || (c[2].get<long>() != 0 && c[2].get<long>() != 1))
      bad(k, "expected a mark change [x, y, 1 (marked) or 0 (cleared)] of integers");
    check_in_map(c[0].get<long>(), c[1].get<long>(), k, w, h);
  }
}

void check_object_array(const json& a, const std::string& key) {
  if (!a.is_array()) bad(key, "expected an array of objects");
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!a[i].is_object()) bad(key + "[" + std::to_string(i) + "]", "expected an object");
}

/// The map: what the page rasterises (rows top first, '#' blocked).
void check_map(const json& m) {
  if (!m.is_object()) bad("trace.map", "expected an object {width, height, resolution, origin, rows}");
  constexpr long max_side = 1L << 15;
  const json& w = member(m, "width", "trace.map");
  const json& h = member(m, "height", "trace.map");
  if (!w.is_number_integer() || w.get<long>() < 1 || w.get<long>() > max_side)
    bad("trace.map.width", "expected an integer in [1, " + std::to_string(max_side) + "]");
  if (!h.is_number_integer() || h.get<long>() < 1 || h.get<long>() > max_side)
    bad("trace.map.height", "expected an integer in [1, " + std::to_string(max_side) + "]");
  const json& res = member(m, "resolution", "trace.map");
  if (!finite_number(res) || !(res.get<double>() > 0.0)) bad("trace.map.resolution", "expected a positive number (m per cell)");
  check_point(member(m, "origin", "trace.map"), "trace.map.origin");
  const json& rows = member(m, "rows", "trace.map");
  const std::size_t W = w.get<std::size_t>(), H = h.get<std::size_t>();
  if (!rows.is_array() || rows.size() != H)
    bad("trace.map.rows", "expected an array of " + std::to_string(H) + " strings (one per map row, top row first)");
  for (std::size_t r = 0; r < H; ++r) {
    const std::string key = "trace.map.rows[" + std::to_string(r) + "]";
    if (!rows[r].is_string()) bad(key, "expected a string");
    const std::string& s = rows[r].get_ref<const std::string&>();
    if (s.size() != W) bad(key, "expected " + std::to_string(W) + " characters, got " + std::to_string(s.size()));
    for (std::size_t x = 0; x < W; ++x)
      if (s[x] != '.' && s[x] != '#')
        bad(key, "expected only '.' (free) and '#' (blocked), got '" + std::string(1, s[x]) + "' at column " + std::to_string(x));
  }
}

void check_step(const json& s, const std::string& key, long w, long h) {
  if (!s.is_object()) bad(key, "expected an object");
  if (!finite_number(member(s, "t", key))) bad(key + ".t", "expected a finite number (s)");
  const json& pose = member(s, "pose", key);
  if (!pose.is_array() || pose.size() < 3 || !finite_number(pose[0]) || !finite_number(pose[1]) || !finite_number(pose[2]))
    bad(key + ".pose", "expected [x, y, theta] finite numbers");
  for (const char* k : {"twist", "command", "wheels"})
    if (const auto it = s.find(k); it != s.end() && !it->is_null()) check_numbers(*it, key + "." + k, 2);
  if (const auto it = s.find("target"); it != s.end() && !it->is_null()) check_point(*it, key + ".target");
  if (const auto it = s.find("chosen"); it != s.end() && !it->is_null()) check_points(*it, key + ".chosen");
  if (const auto it = s.find("revealed"); it != s.end()) check_cells(*it, key + ".revealed", w, h);
  if (const auto it = s.find("marks"); it != s.end()) check_mark_changes(*it, key + ".marks", w, h);
  if (const auto it = s.find("moving"); it != s.end()) {
    if (!it->is_array()) bad(key + ".moving", "expected an array of [x, y, vx, vy]");
    for (std::size_t j = 0; j < it->size(); ++j) check_numbers((*it)[j], key + ".moving[" + std::to_string(j) + "]", 2);
  }
  if (const auto it = s.find("tracked"); it != s.end()) {
    if (!it->is_array()) bad(key + ".tracked", "expected an array of [x, y, vx, vy, radius, growth]");
    for (std::size_t j = 0; j < it->size(); ++j) check_numbers((*it)[j], key + ".tracked[" + std::to_string(j) + "]", 6);
  }
  if (const auto it = s.find("seen"); it != s.end()) {
    if (!it->is_array()) bad(key + ".seen", "expected an array of moving-obstacle indices");
    for (const json& v : *it)
      if (!v.is_number_integer()) bad(key + ".seen", "expected integer indices");
  }
  if (const auto it = s.find("candidates"); it != s.end()) {
    check_object_array(*it, key + ".candidates");
    for (std::size_t j = 0; j < it->size(); ++j) {
      const std::string ck = key + ".candidates[" + std::to_string(j) + "]";
      const json& c = (*it)[j];
      if (const auto p = c.find("poses"); p != c.end()) check_points(*p, ck + ".poses");
      if (const auto tt = c.find("total"); tt != c.end() && !number_or_null(*tt)) bad(ck + ".total", "expected a number or null");
      if (const auto a = c.find("admissible"); a != c.end() && !a->is_boolean()) bad(ck + ".admissible", "expected a boolean");
    }
  }
}

json options_json(const nlohmann::json& trace, const ViewerOptions& o) {
  std::string title = o.title;
  if (title.empty()) {
    title = "chargenav replay";
    if (const auto sc = trace.find("scenario"); sc != trace.end() && sc->is_object())
      if (const auto n = sc->find("name"); n != sc->end() && n->is_string() && !n->get_ref<const std::string&>().empty())
        title += ": " + n->get<std::string>();
  }
  return {{"title", title},
          {"initial_step", o.initial_step},
          {"speed", o.speed},
          {"autoplay", o.autoplay},
          {"show_candidates", o.show_candidates},
          {"show_raw_path", o.show_raw_path},
          {"show_old_paths", o.show_old_paths},
          {"show_sensor_range", o.show_sensor_range},
          {"show_tracks", o.show_tracks},
          {"track_window_s", o.track_window_s}};
}

/// JSON text safe inside <script type="application/json">: every '<' (which JSON
/// only allows inside strings) becomes the escape \u003c, so neither "</script"
/// nor "<!--" can occur; any JSON parser reads back the same value.
std::string script_json(const json& j) {
  const std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + 64);
  for (const char c : text) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

std::string html_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

void ViewerOptions::validate() const {
  if (initial_step < 0) throw InvalidInput("viewer.initial_step: expected >= 0, got " + std::to_string(initial_step));
  if (!(speed >= 0.25 && speed <= 8.0))
    throw InvalidInput("viewer.speed: expected a playback speed in [0.25, 8], got " + std::to_string(speed));
  if (!(std::isfinite(track_window_s) && track_window_s >= 0.0))
    throw InvalidInput("viewer.track_window_s: expected a finite number >= 0 (s), got " + std::to_string(track_window_s));
}

void validate_viewer_trace(const nlohmann::json& trace) {
  // 1. Required: the map and the steps.
  if (!trace.is_object()) bad("trace", "expected a JSON object (the trace of run_episode)");
  check_map(member(trace, "map", "trace"));
  const json& map = trace["map"];
  const long w = map["width"].get<long>(), h = map["height"].get<long>();
  const json& steps = member(trace, "steps", "trace");
  if (!steps.is_array()) bad("trace.steps", "expected an array of step objects");
  double t_prev = -INFINITY;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string key = "trace.steps[" + std::to_string(i) + "]";
    check_step(steps[i], key, w, h);
    const double t = steps[i]["t"].get<double>();
    if (t < t_prev) bad(key + ".t", "expected time to be non-decreasing (previous step: " + std::to_string(t_prev) + ")");
    t_prev = t;
  }
  // 2. Optional parts, checked for type when present.
  if (const auto sc = trace.find("scenario"); sc != trace.end()) {
    if (!sc->is_object()) bad("trace.scenario", "expected an object");
    for (const char* k : {"start", "goal"})
      if (const auto p = sc->find(k); p != sc->end()) check_point(*p, std::string("trace.scenario.") + k);
    if (const auto r = sc->find("robot"); r != sc->end()) {
      if (!r->is_object()) bad("trace.scenario.robot", "expected an object");
      if (const auto f = r->find("footprint"); f != r->end() && !f->is_object())
        bad("trace.scenario.robot.footprint", "expected an object {shape, radius_m | length_m, width_m}");
    }
  }
  if (const auto gp = trace.find("global_paths"); gp != trace.end()) {
    check_object_array(*gp, "trace.global_paths");
    for (std::size_t i = 0; i < gp->size(); ++i) {
      const std::string key = "trace.global_paths[" + std::to_string(i) + "]";
      const json& p = (*gp)[i];
      for (const char* k : {"path", "raw"})
        if (const auto a = p.find(k); a != p.end()) check_points(*a, key + "." + k);
      if (const auto a = p.find("key_points"); a != p.end()) check_points(*a, key + ".key_points");
    }
  }
  if (const auto uc = trace.find("unknown_cells"); uc != trace.end()) check_cells(*uc, "trace.unknown_cells", w, h);
  if (const auto ir = trace.find("initial_revealed"); ir != trace.end()) check_cells(*ir, "trace.initial_revealed", w, h);
  if (const auto ev = trace.find("events"); ev != trace.end()) check_object_array(*ev, "trace.events");
  if (const auto mo = trace.find("moving_obstacles"); mo != trace.end()) check_object_array(*mo, "trace.moving_obstacles");
  if (const auto r = trace.find("result"); r != trace.end() && !r->is_object()) bad("trace.result", "expected an object");
  if (const auto f = trace.find("final"); f != trace.end() && !f->is_null()) {
    if (!f->is_object()) bad("trace.final", "expected an object {t, pose, twist}");
    if (!finite_number(member(*f, "t", "trace.final"))) bad("trace.final.t", "expected a finite number (s)");
    const json& pose = member(*f, "pose", "trace.final");
    if (!pose.is_array() || pose.size() < 3 || !finite_number(pose[0]) || !finite_number(pose[1]) || !finite_number(pose[2]))
      bad("trace.final.pose", "expected [x, y, theta] finite numbers");
    if (f->at("t").get<double>() < t_prev) bad("trace.final.t", "expected a time >= the last step's");
  }
}

std::string viewer_html(const nlohmann::json& trace, const ViewerOptions& opt) {
  opt.validate();
  validate_viewer_trace(trace);
  const json oj = options_json(trace, opt);
  const std::string data = script_json(trace);
  std::string html;
  html.reserve(data.size() + detail::viewer_js.size() + detail::viewer_css.size() + detail::viewer_body.size() + 1024);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  // NB: the policy forbids every fetch: the page must work from the file alone.
  html += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
          "style-src 'unsafe-inline'; img-src data: blob:\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"chargenav write_viewer\">\n";
  html += "<title>" + html_escape(oj["title"].get<std::string>()) + "</title>\n<style>";
  html += detail::viewer_css;
  html += "</style>\n</head>\n<body>";
  html += detail::viewer_body;
  html += "<script type=\"application/json\" id=\"trace-data\">";
  html += data;
  html += "</script>\n<script type=\"application/json\" id=\"viewer-options\">";
  html += script_json(oj);
  html += "</script>\n<script>";
  html += detail::viewer_js;
  html += "</script>\n</body>\n</html>\n";
  return html;
}

void write_viewer(const nlohmann::json& trace, const std::string& html_path, const ViewerOptions& opt) {
  if (html_path.empty()) throw InvalidInput("write_viewer: empty output path");
  const std::string html = viewer_html(trace, opt);  // validates before touching the disk

  write_file_atomic(html_path, html);
}

namespace {
json parse_trace(std::string_view text) {
  json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw InvalidInput("trace: not JSON: expected the JSON text of a trace (episode_trace_json)");
  return j;
}
}  // namespace

void validate_viewer_trace(std::string_view trace_json) { validate_viewer_trace(parse_trace(trace_json)); }

std::string viewer_html(std::string_view trace_json, const ViewerOptions& opt) {
  return viewer_html(parse_trace(trace_json), opt);
}

void write_viewer(std::string_view trace_json, const std::string& html_path, const ViewerOptions& opt) {
  write_viewer(parse_trace(trace_json), html_path, opt);
}

void write_viewer_file(const std::string& trace_path, const std::string& html_path, const ViewerOptions& opt) {
  if (trace_path.empty()) throw InvalidInput("write_viewer_file: empty trace path");
  if (html_path.empty()) throw InvalidInput("write_viewer_file: empty output path");
  opt.validate();
  // NB: the map loaders' reader: a missing file, a folder or a device is a ParseError
  //     naming the file and the OS reason.
  const std::string text = detail::read_file_bytes(trace_path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ParseError(trace_path, 0, "empty file; expected the JSON trace `chargenav simulate --trace` writes");
  json trace;
  try {
    trace = json::parse(text);
  } catch (const json::parse_error& e) {
    // NB: the line of the byte where parsing failed (1-based), for the user's editor.
    const std::size_t upto = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n'));
    std::string why = e.what();
    // nlohmann's "[json.exception.parse_error.101] parse error at line 3, column 5: ..." -> after the last ": ".
    const std::size_t colon = why.find(": ");
    if (colon != std::string::npos) why = why.substr(colon + 2);
    throw ParseError(trace_path, line, "not JSON: " + why);
  }
  try {
    validate_viewer_trace(trace);
  } catch (const InvalidInput& e) {
    // The key that is missing or malformed, in the file the user named.
    throw ParseError(trace_path, 0, e.what());
  }
  write_viewer(trace, html_path, opt);
}

}  // namespace chargenav
