// Tests of the HTML replay viewer (include/chargenav/render/viewer.hpp, docs/viewer.md).
//
// The trace is synthetic, built here in the schema of docs/simulation.md ("Trace
// schema", written by src/sim/episode.cpp), so the test does not depend on how the
// simulator drives. The page itself is exercised in Debian's headless Chromium: in
// `#selftest` mode it renders one step and writes the canvas pixels it reads back
// at probe points into the DOM (`--dump-dom` prints it), and screenshots of two
// steps are decoded with Cairo and compared. Chromium missing is a FAILURE, not a
// skip: scripts/setup.sh installs it.
#include <gtest/gtest.h>

#include <cairo.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chargenav/core/error.hpp"
#include "chargenav/render/viewer.hpp"
#include "render/viewer_json.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

/// Debian's Chromium; CHARGENAV_CHROMIUM may name another binary.
std::string chromium_path() {
  const char* env = std::getenv("CHARGENAV_CHROMIUM");
  return env != nullptr && *env != '\0' ? env : "/usr/bin/chromium";
}

/// The synthetic episode: a 24 x 14 map of 0.5 m cells at origin (-1, 2), a wall
/// with a gap, three unknown obstacle cells revealed at step 5, a robot driving a
/// gentle S along y ~ 5.5 from x = 0 to x = 10 at 0.5 m per step.
struct Synthetic {
  static constexpr int W = 24, H = 14, N = 21;
  static constexpr double res = 0.5, ox = -1.0, oy = 2.0;
  static constexpr double length = 0.7, width = 0.55;  // rectangle footprint (m)

  static double px(int k) { return 0.5 * k; }
  static double py(int k) { return 5.5 + 0.8 * std::sin(k / 4.0); }
  static double heading(int k) { return std::atan2(0.8 / 4.0 * std::cos(k / 4.0), 0.5); }
  /// A point on the robot's body, behind its centre along the heading (the heading
  /// arrow starts at the centre and points forward, so this pixel is body colour).
  static std::pair<double, double> probe(int k) {
    const double b = 0.45 * length / 2;
    return {px(k) - b * std::cos(heading(k)), py(k) - b * std::sin(heading(k))};
  }
};

json synthetic_trace() {
  using S = Synthetic;
  json t;
  t["schema"] = "chargenav-trace/1";
  t["scenario"] = {
      {"name", "synthetic corridor"},
      {"description", "test trace </script><!-- <b>&amp; \u00fcnic\u00f6de \xe2\x80\xa8 \"quoted\""},
      {"source", "https://example.org/not-a-reference"},
      {"start", {S::px(0), S::py(0), S::heading(0)}},
      {"goal", {10.0, 5.6, 0.0}},
      {"robot",
       {{"kind", "mecanum"}, {"footprint", {{"shape", "rectangle"}, {"length_m", S::length}, {"width_m", S::width}}}}},
      {"episode", {{"control_period_s", 0.1}, {"sensor_range_m", 3.0}, {"goal_tolerance_m", 0.25}}}};
  t["preset"] = "improved";
  t["seed"] = 7;
  // The map: rows top first; a vertical wall at column 12 with a gap at rows 5..8.
  json rows = json::array();
  for (int y = S::H - 1; y >= 0; --y) {
    std::string row(S::W, '.');
    for (int x = 0; x < S::W; ++x)
      if (y == 0 || y == S::H - 1 || (x == 12 && (y < 5 || y > 8))) row[static_cast<std::size_t>(x)] = '#';
    rows.push_back(row);
  }
  t["map"] = {{"width", S::W}, {"height", S::H}, {"resolution", S::res}, {"origin", {S::ox, S::oy}}, {"rows", rows}};
  t["unknown_cells"] = json::array({{16, 3}, {16, 4}, {17, 4}});
  t["moving_obstacles"] = json::array({{{"name", "cart"}, {"shape", "square"}, {"size", 0.3}, {"motion", "bounce"}},
                                       {{"name", "walker"}, {"shape", "circle"}, {"size", 0.25}, {"motion", "waypoints"}}});
  t["control_period_s"] = 0.1;
  auto plan = [&](double t0, const char* reason, double bend) {
    json path = json::array(), raw = json::array(), keys = json::array();
    for (int i = 0; i <= 20; ++i) {
      const double x = 0.5 * i, y = 5.5 + bend * std::sin(i / 4.0);
      path.push_back({x, y});
      raw.push_back({x, std::round(y)});
      if (i % 5 == 0) keys.push_back({x, y, 0.5 * i});
    }
    return json{{"t", t0}, {"reason", reason}, {"found", true}, {"smoothed", true}, {"length_m", 10.4},
                {"path", path}, {"raw", raw}, {"key_points", keys}};
  };
  t["global_paths"] = json::array({plan(0.0, "initial", 0.7), plan(1.0, "blocked", 0.8)});
  t["events"] = json::array({{{"t", 1.0}, {"type", "replan"}, {"reason", "blocked"}, {"found", true}},
                             {{"t", 1.75}, {"type", "collision"}, {"with", "moving"}, {"pose", {8.9, 6.0, 0.0}}}});
  json steps = json::array();
  for (int k = 0; k < S::N; ++k) {
    const double x = S::px(k), y = S::py(k), th = S::heading(k);
    json s;
    s["t"] = 0.1 * k;
    s["pose"] = {x, y, th};
    s["twist"] = {0.5, 0.05 * std::cos(k / 3.0), 0.1 * std::sin(k / 5.0)};
    s["command"] = {0.6, 0.0, 0.1};
    s["wheels"] = {7.1, 7.3, 7.2, 7.0};
    s["target"] = {std::min(10.0, x + 2.5), 5.6};
    s["key_index"] = k / 5;
    s["plan_index"] = k >= 10 ? 1 : 0;
    s["path_s"] = 0.5 * k;
    s["dwa_status"] = k == 7 ? "no_admissible" : "ok";
    s["heading_weight"] = 0.2;
    s["moving"] = json::array({{6.0, 8.0 - 0.2 * k, 0.0, -2.0}, {9.5 - 0.1 * k, 3.5, -1.0, 0.0}});
    s["seen"] = k > 8 ? json::array({0}) : json::array();
    // A lidar trace's tracker discs, from step 10 on.
    if (k >= 10) s["tracked"] = json::array({{6.1, 8.0 - 0.2 * k, 0.0, -1.8, 0.4, 0.25}, {3.0, 3.0, 0.0, 0.0, 0.3, 0.15}});
    if (k == 5) s["revealed"] = json::array({{16, 3}, {16, 4}});
    // A lidar's marks: two cells marked at step 2, one of them cleared at step 12.
    if (k == 2) s["marks"] = json::array({{18, 3, 1}, {19, 3, 1}});
    if (k == 12) s["marks"] = json::array({{18, 3, 0}});
    // Candidates: arcs ahead of the robot, the straight one best; one inadmissible.
    json cands = json::array();
    json chosen = json::array();
    for (int c = -3; c <= 3; ++c) {
      json poses = json::array();
      const double w = 0.25 * c;
      for (int i = 0; i <= 6; ++i) {
        const double a = th + w * 0.25 * i;
        poses.push_back({x + 0.25 * i * std::cos(a), y + 0.25 * i * std::sin(a)});
      }
      if (c == 0) chosen = poses;
      // Per-critic scores with many digits, as the simulator writes them (the Step
      // panel shows the chosen one's: the row that once pushed the values off the panel).
      const json raw = {0.123456 * (c + 4), 1.234567, 0.456789, 12.345678, 0.987654};
      const json normalised = {0.111111 * (c + 4), 0.765432, 0.333333, 0.999999, 0.654321};
      cands.push_back({{"twist", {0.6, 0.0, w}}, {"total", 1.0 - 0.1 * std::abs(c)}, {"admissible", c != 3},
                       {"raw", raw}, {"normalised", normalised}, {"clearance", 0.5}, {"poses", poses}});
    }
    s["chosen"] = chosen;
    s["candidates"] = cands;
    s["candidate_count"] = 120;
    s["cycle_time_s"] = 0.0012;
    steps.push_back(s);
  }
  t["steps"] = steps;
  t["critics"] = json::array({"head", "dist", "vel", "goal", "align"});
  t["final"] = {{"t", 0.1 * S::N}, {"pose", {10.0, 5.6, 0.0}}, {"twist", {0.0, 0.0, 0.0}}};
  t["result"] = {{"success", true}, {"outcome", "goal"}, {"message", "reached the goal"}, {"collisions", 1},
                 {"travel_length_m", 10.6}, {"travel_time_s", 2.1}, {"min_clearance_m", 0.0}, {"cycles", S::N},
                 {"cycle_time_mean_s", 0.0012}, {"realtime_factor", nullptr}};
  return t;
}

struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "chargenav_viewer_XXXXXX").string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path = buf.data();
  }
  ~TempDir() {
    std::error_code ec;
    if (std::getenv("CHARGENAV_VIEWER_KEEP") == nullptr) fs::remove_all(path, ec);
    else std::fprintf(stderr, "kept %s\n", path.c_str());
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The text of the element `<script type="application/json" id="ID">`.
std::string script_text(const std::string& html, const std::string& id) {
  const std::string open = "<script type=\"application/json\" id=\"" + id + "\">";
  const auto a = html.find(open);
  if (a == std::string::npos) return {};
  const auto b = html.find("</script>", a);
  if (b == std::string::npos) return {};
  return html.substr(a + open.size(), b - a - open.size());
}

std::size_t count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

TEST(Viewer, EmbeddedTraceRoundTripsAndCannotCloseItsScript) {
  const json trace = synthetic_trace();
  const std::string html = viewer_html(trace);
  const std::string text = script_text(html, "trace-data");
  ASSERT_FALSE(text.empty()) << "no <script type=application/json id=trace-data> in the page";
  EXPECT_EQ(text.find('<'), std::string::npos) << "a raw '<' inside the embedded JSON";
  const json back = json::parse(text);
  EXPECT_EQ(back, trace) << "the embedded JSON does not round-trip";
  // Exactly the three scripts of the page close: the description's "</script>" was escaped.
  EXPECT_EQ(count(html, "</script>"), 3u);
  const json opt = json::parse(script_text(html, "viewer-options"));
  EXPECT_EQ(opt.at("title"), "chargenav replay: synthetic corridor");
  EXPECT_NE(html.find("<title>chargenav replay: synthetic corridor</title>"), std::string::npos);
}

TEST(Viewer, TakesTheTraceAsJsonText) {
  // The installed API takes the trace's JSON text (episode_trace_json()): the same page.
  const json trace = synthetic_trace();
  const std::string text = trace.dump(-1, ' ', false, json::error_handler_t::replace);
  EXPECT_EQ(viewer_html(std::string_view(text)), viewer_html(trace));
  try {
    (void)viewer_html(std::string_view("{\"map\": "));
    ADD_FAILURE() << "text that is not JSON was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("trace: not JSON"), std::string::npos) << e.what();
  }
  EXPECT_THROW(validate_viewer_trace(std::string_view("[]")), InvalidInput);
}

TEST(Viewer, PageHasNoExternalReferences) {
  const std::string html = viewer_html(synthetic_trace());
  // The trace is data (its "source" is a URL string on purpose); everything else is page.
  const std::string data = script_text(html, "trace-data");
  std::string page = html;
  page.erase(page.find(data), data.size());
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  const std::regex ref(R"((src|href|action|poster|data)\s*=\s*["']?\s*(https?:|//|file:|ftp:))", std::regex::icase);
  EXPECT_FALSE(std::regex_search(page, ref)) << "an attribute references another resource";
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("@import"), std::string::npos);
  EXPECT_EQ(page.find("url(http"), std::string::npos);
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<img"), std::string::npos);
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos) << "the page should forbid fetches by policy";
}

std::string error_of(const json& trace) {
  try {
    (void)viewer_html(trace);
  } catch (const InvalidInput& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "no exception";
}

TEST(Viewer, BadTraceThrowsInvalidInputNamingTheKey) {
  const json good = synthetic_trace();
  struct Case {
    std::string key;  // expected in the message
    json trace;
  };
  std::vector<Case> cases;
  cases.push_back({"trace", json::array()});
  {
    json t = good;
    t.erase("map");
    cases.push_back({"trace.map", t});
  }
  {
    json t = good;
    t.erase("steps");
    cases.push_back({"trace.steps", t});
  }
  {
    json t = good;
    t["map"].erase("rows");
    cases.push_back({"trace.map.rows", t});
  }
  {
    json t = good;
    t["map"]["rows"][1] = "..";
    cases.push_back({"trace.map.rows[1]", t});
  }
  {
    json t = good;
    t["map"]["resolution"] = -1.0;
    cases.push_back({"trace.map.resolution", t});
  }
  {
    json t = good;
    t["steps"][2].erase("pose");
    cases.push_back({"trace.steps[2].pose", t});
  }
  {
    json t = good;
    t["steps"][4]["pose"] = {1.0, "x", 0.0};
    cases.push_back({"trace.steps[4].pose", t});
  }
  {
    json t = good;
    t["steps"][3].erase("t");
    cases.push_back({"trace.steps[3].t", t});
  }
  {
    json t = good;
    t["steps"][6]["t"] = 0.0;  // time going backwards
    cases.push_back({"trace.steps[6].t", t});
  }
  {
    json t = good;
    t["steps"][5]["revealed"] = json::array({{99, 3}});
    cases.push_back({"trace.steps[5].revealed[0]", t});
  }
  {
    json t = good;
    t["steps"][1]["candidates"][2]["poses"] = "none";
    cases.push_back({"trace.steps[1].candidates[2].poses", t});
  }
  {
    json t = good;
    t["global_paths"][1]["path"][3] = {1.0};
    cases.push_back({"trace.global_paths[1].path[3]", t});
  }
  {
    json t = good;
    t["unknown_cells"][0] = {1.5, 2};
    cases.push_back({"trace.unknown_cells[0]", t});
  }
  {
    json t = good;
    t["steps"][12]["tracked"][1] = {3.0, 3.0, 0.0};
    cases.push_back({"trace.steps[12].tracked[1]", t});
  }
  {
    json t = good;
    t["steps"][12]["marks"][0] = {18, 3, 2};
    cases.push_back({"trace.steps[12].marks[0]", t});
  }
  {
    json t = good;
    t["steps"][2]["marks"][1] = {100000, 3, 1};
    cases.push_back({"trace.steps[2].marks[1]", t});
  }
  for (const Case& c : cases) {
    const std::string msg = error_of(c.trace);
    EXPECT_NE(msg.find(c.key + ":"), std::string::npos) << "expected the message to name '" << c.key << "', got: " << msg;
  }
  // Optional keys may all be absent: a map and an empty step list is a valid trace.
  json minimal = {{"map", good["map"]}, {"steps", json::array()}};
  EXPECT_NO_THROW((void)viewer_html(minimal));
  // Bad input writes nothing.
  TempDir dir;
  const fs::path out = dir.path / "bad.html";
  json t = good;
  t.erase("map");
  EXPECT_THROW(write_viewer(t, out.string()), InvalidInput);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(dir.path));
}

TEST(Viewer, BadOptionsThrow) {
  const json t = synthetic_trace();
  ViewerOptions o;
  o.speed = 0.1;
  EXPECT_THROW((void)viewer_html(t, o), InvalidInput);
  o = {};
  o.speed = 16;
  EXPECT_THROW((void)viewer_html(t, o), InvalidInput);
  o = {};
  o.initial_step = -2;
  EXPECT_THROW((void)viewer_html(t, o), InvalidInput);
  o = {};
  o.track_window_s = std::nan("");
  EXPECT_THROW((void)viewer_html(t, o), InvalidInput);
}

TEST(Viewer, WritesAtomicallyAndFailsCleanly) {
  TempDir dir;
  const json trace = synthetic_trace();
  // 1. A missing directory: ParseError naming the path, no file anywhere.
  const fs::path missing = dir.path / "no_such_dir" / "viewer.html";
  try {
    write_viewer(trace, missing.string());
    ADD_FAILURE() << "expected a ParseError for a missing directory";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_TRUE(fs::is_empty(dir.path));
  // 2. The target is a directory: the rename fails, the temporary file is removed.
  fs::create_directory(dir.path / "taken.html");
  EXPECT_THROW(write_viewer(trace, (dir.path / "taken.html").string()), ParseError);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path)) ++entries;
  EXPECT_EQ(entries, 1) << "a temporary file was left behind";
  // 3. Success: the file is the document, replacing an older one.
  const fs::path out = dir.path / "viewer.html";
  { std::ofstream(out) << "old"; }
  write_viewer(trace, out.string());
  EXPECT_EQ(slurp(out), viewer_html(trace));
  entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path)) ++entries;
  EXPECT_EQ(entries, 2);
}

// ---------------------------------------------------------------- headless Chromium

bool chromium_present() { return ::access(chromium_path().c_str(), X_OK) == 0; }

std::string chromium_missing() {
  return chromium_path() +
         " is missing: the viewer test needs Debian's chromium (scripts/setup.sh installs it; or: apt-get install -y chromium)";
}

struct ChromiumJob {
  std::string url;   ///< file://...#fragment
  std::string mode;  ///< "--dump-dom", "--screenshot=PATH" or both
  std::string tag;   ///< names the profile and output files
  std::string window = "1280,800";  ///< --window-size W,H (CSS pixels at scale factor 1)
};
struct ChromiumRun {
  int rc = -1;
  std::string cmd, out, err;
};

/// Runs headless Chromium on one page with a fresh profile, time-boxed: `timeout`
/// kills it after 60 s. No gtest assertions here: it runs on worker threads.
ChromiumRun run_chromium(const TempDir& dir, const ChromiumJob& job) {
  const fs::path profile = dir.path / ("profile_" + job.tag);
  std::error_code ec;
  fs::create_directory(profile, ec);
  const fs::path out = dir.path / (job.tag + ".out"), err = dir.path / (job.tag + ".err");
  ChromiumRun r;
  r.cmd = "timeout -k 5 60 " + chromium_path() +
          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
          " --disable-background-networking --disable-component-update --disable-sync"
          " --disable-dev-shm-usage --hide-scrollbars --force-device-scale-factor=1"
          " --user-data-dir=" + profile.string() +
          " --window-size=" + job.window + " --virtual-time-budget=5000 " + job.mode + " '" + job.url + "' >" + out.string() +
          " 2>" + err.string();
  r.rc = std::system(r.cmd.c_str());
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove_all(profile, ec);
  return r;
}

/// Runs the jobs concurrently (Chromium mostly waits; this halves the wall time)
/// and checks that every run exited cleanly.
std::vector<ChromiumRun> run_chromium(const TempDir& dir, const std::vector<ChromiumJob>& jobs) {
  std::vector<std::future<ChromiumRun>> futures;
  for (const ChromiumJob& j : jobs) futures.push_back(std::async(std::launch::async, [&dir, j] { return run_chromium(dir, j); }));
  std::vector<ChromiumRun> runs;
  for (auto& f : futures) runs.push_back(f.get());
  for (const ChromiumRun& r : runs)
    EXPECT_EQ(r.rc, 0) << "chromium failed (exit status " << r.rc << "; 124 = timed out): " << r.cmd << "\nstderr:\n"
                       << r.err.substr(0, 4000);
  return runs;
}

std::string html_unescape(std::string s) {
  const std::pair<const char*, const char*> ents[] = {{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"},
                                                      {"&nbsp;", " "}, {"&amp;", "&"}};
  for (const auto& [from, to] : ents)
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + 1)) s.replace(p, std::strlen(from), to);
  return s;
}

/// The selftest report the page wrote into <pre id="selftest-result">.
json selftest_report(const std::string& dom) {
  const std::string open = "<pre id=\"selftest-result\">";
  const auto a = dom.find(open);
  if (a == std::string::npos) return json{{"dump_error", "no selftest element in the dumped DOM"}};
  const auto b = dom.find("</pre>", a);
  const std::string text = html_unescape(dom.substr(a + open.size(), b - a - open.size()));
  if (text.empty()) return json{{"dump_error", "the page did not write its selftest report (script did not run?)"}};
  return json::parse(text, nullptr, false);
}

std::string file_url(const fs::path& p, const std::string& fragment) { return "file://" + p.string() + "#" + fragment; }

std::string probe_arg(const std::vector<std::pair<double, double>>& pts) {
  std::string s;
  char buf[64];
  for (const auto& [x, y] : pts) {
    std::snprintf(buf, sizeof buf, "%s%.6f,%.6f", s.empty() ? "" : ";", x, y);
    s += buf;
  }
  return s;
}

int rgb_diff(const json& rgba, const json& rgb) {
  if (!rgba.is_array() || rgba.size() < 3) return 999;
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(rgba[c].get<int>() - rgb[c].get<int>()));
  return d;
}

/// A decoded PNG screenshot (Cairo ARGB32).
struct Shot {
  int w = 0, h = 0;
  std::vector<std::uint32_t> px;
  std::uint32_t at(double x, double y) const {
    const int i = std::clamp(static_cast<int>(std::floor(x)), 0, w - 1);
    const int j = std::clamp(static_cast<int>(std::floor(y)), 0, h - 1);
    return px[static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + static_cast<std::size_t>(i)];
  }
};

Shot load_png(const fs::path& p) {
  Shot s;
  cairo_surface_t* surf = cairo_image_surface_create_from_png(p.c_str());
  if (cairo_surface_status(surf) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(surf);
    s.w = cairo_image_surface_get_width(surf);
    s.h = cairo_image_surface_get_height(surf);
    const int stride = cairo_image_surface_get_stride(surf);
    const unsigned char* data = cairo_image_surface_get_data(surf);
    s.px.resize(static_cast<std::size_t>(s.w) * static_cast<std::size_t>(s.h));
    for (int y = 0; y < s.h; ++y)
      std::memcpy(&s.px[static_cast<std::size_t>(y) * static_cast<std::size_t>(s.w)], data + static_cast<std::ptrdiff_t>(y) * stride,
                  static_cast<std::size_t>(s.w) * 4);
  }
  cairo_surface_destroy(surf);
  return s;
}

int px_diff(std::uint32_t p, const json& rgb) {
  const int r = static_cast<int>((p >> 16) & 0xFF), g = static_cast<int>((p >> 8) & 0xFF), b = static_cast<int>(p & 0xFF);
  return std::max({std::abs(r - rgb[0].get<int>()), std::abs(g - rgb[1].get<int>()), std::abs(b - rgb[2].get<int>())});
}

TEST(ViewerChromium, DrawsTheRequestedStep) {
  if (!chromium_present()) FAIL() << chromium_missing();
  TempDir dir;
  const fs::path html = dir.path / "viewer.html";
  write_viewer(synthetic_trace(), html.string());
  constexpr int kA = 3, kB = 15;
  const auto pa = Synthetic::probe(kA), pb = Synthetic::probe(kB);
  const std::string probes = probe_arg({pa, pb});
  constexpr int kTol = 8;  // the body is filled with one opaque colour: only rounding may differ

  json reports[2];
  Shot shots[2];
  const int steps[2] = {kA, kB};
  // One run per step gives both the DOM and the screenshot. NB: a fixed stage
  // (#canvas=WxH): Chromium dumps the DOM at a shorter viewport than it takes the
  // screenshot at, and the page's layout must not depend on it.
  std::vector<ChromiumJob> jobs;
  for (int i = 0; i < 2; ++i) {
    const std::string tag = "step" + std::to_string(steps[i]);
    jobs.push_back({file_url(html, "selftest&canvas=900x560&step=" + std::to_string(steps[i]) + "&probe=" + probes),
                    "--dump-dom --screenshot=" + (dir.path / (tag + ".png")).string(), tag});
  }
  const std::vector<ChromiumRun> runs = run_chromium(dir, jobs);
  for (int i = 0; i < 2; ++i) {
    const std::string tag = jobs[static_cast<std::size_t>(i)].tag;
    const fs::path png = dir.path / (tag + ".png");
    // 1. The page's own read-back of its canvas.
    json& r = reports[i];
    r = selftest_report(runs[static_cast<std::size_t>(i)].out);
    ASSERT_FALSE(r.is_discarded()) << "the selftest report is not JSON";
    ASSERT_FALSE(r.contains("dump_error")) << r.dump();
    ASSERT_TRUE(r.value("ok", false)) << "the page reported errors: " << r.dump();
    EXPECT_EQ(r.at("frame"), steps[i]);
    EXPECT_EQ(r.at("drawn").at("moving"), 2);
    EXPECT_EQ(r.at("drawn").at("tracked"), steps[i] >= 10 ? 2 : 0);
    EXPECT_EQ(r.at("drawn").at("marks"), steps[i] >= 12 ? 1 : 2);
    EXPECT_EQ(r.at("drawn").at("candidates"), 7);
    EXPECT_EQ(r.at("drawn").at("chosen"), 1);
    EXPECT_EQ(r.at("drawn").at("plan_index"), steps[i] >= 10 ? 1 : 0);
    // Unknown cells: grey until step 5 reveals two of the three.
    EXPECT_EQ(r.at("drawn").at("revealed_cells"), steps[i] >= 5 ? 2 : 0);
    const json& pr = r.at("probes");
    ASSERT_EQ(pr.size(), 2u) << r.dump();
    const json& robot = r.at("robot_rgb");
    const int own = rgb_diff(pr[i].at("rgba"), robot), other = rgb_diff(pr[1 - i].at("rgba"), robot);
    EXPECT_LE(own, kTol) << "step " << steps[i] << ": not robot colour at the step's pose; probe " << pr[i].dump();
    EXPECT_GT(other, 3 * kTol) << "step " << steps[i] << ": robot colour at the other step's pose; probe " << pr[1 - i].dump();
    // The world -> canvas map is a uniform scale with y flipped.
    const double dx = pr[1].at("canvas")[0].get<double>() - pr[0].at("canvas")[0].get<double>();
    const double dy = pr[1].at("canvas")[1].get<double>() - pr[0].at("canvas")[1].get<double>();
    const double sx = dx / (pb.first - pa.first), sy = -dy / (pb.second - pa.second);
    const double scale = r.at("view").at("scale").get<double>() * r.at("dpr").get<double>();
    EXPECT_NEAR(sx, scale, 0.02 * scale + 1.0);
    EXPECT_NEAR(sy, scale, std::abs(2.0 / (pb.second - pa.second)) + 0.02 * scale);
    // The whole map is in view, on the fixed stage.
    EXPECT_EQ(r.at("canvas").at("css_width"), 900);
    EXPECT_EQ(r.at("canvas").at("css_height"), 560);
    EXPECT_GT(scale * Synthetic::W * Synthetic::res, 200.0);

    // 2. What is on the screen: a screenshot decoded with Cairo.
    shots[i] = load_png(png);
    ASSERT_EQ(shots[i].w, 1280) << "no screenshot at " << png;
    ASSERT_EQ(shots[i].h, 800);
    const auto at_page = [&](const json& probe) {
      return shots[i].at(probe.at("page")[0].get<double>(), probe.at("page")[1].get<double>());
    };
    EXPECT_LE(px_diff(at_page(pr[i]), robot), kTol) << "screenshot of step " << steps[i] << ": no robot at its pose";
    EXPECT_GT(px_diff(at_page(pr[1 - i]), robot), 3 * kTol) << "screenshot of step " << steps[i] << ": robot at the other pose";
  }
  // 3. Two different steps give different pictures.
  std::size_t differ = 0;
  for (std::size_t k = 0; k < shots[0].px.size() && k < shots[1].px.size(); ++k)
    if (shots[0].px[k] != shots[1].px[k]) ++differ;
  EXPECT_GT(differ, 2000u) << "the screenshots of steps " << kA << " and " << kB << " hardly differ";
}

TEST(ViewerChromium, ShowsTracesWithoutOptionalParts) {
  if (!chromium_present()) FAIL() << chromium_missing();
  TempDir dir;
  const json full = synthetic_trace();
  // A map and two bare steps, nothing else: the page must still draw the robot.
  json bare = {{"map", full["map"]}, {"steps", json::array()}};
  for (int k : {0, 12}) bare["steps"].push_back({{"t", 0.1 * k}, {"pose", {Synthetic::px(k), Synthetic::py(k), Synthetic::heading(k)}}});
  const fs::path html = dir.path / "bare.html";
  write_viewer(bare, html.string());
  // An empty episode (no path found): no steps at all.
  json none = {{"map", full["map"]}, {"steps", json::array()}, {"scenario", full["scenario"]},
               {"global_paths", json::array({{{"t", 0.0}, {"found", false}, {"message", "goal blocked"}}})}};
  const fs::path html2 = dir.path / "none.html";
  write_viewer(none, html2.string());
  const auto runs = run_chromium(dir, {{file_url(html, "selftest&step=1"), "--dump-dom", "bare"},
                                       {file_url(html2, "selftest&step=4"), "--dump-dom", "none"}});
  const json r = selftest_report(runs[0].out);
  ASSERT_FALSE(r.is_discarded());
  ASSERT_TRUE(r.value("ok", false)) << r.dump();
  EXPECT_EQ(r.at("frame"), 1);
  // With no footprint in the trace the robot is a disc; the default probe is its
  // centre, which the heading arrow (starting just ahead of it) leaves body colour.
  ASSERT_EQ(r.at("probes").size(), 1u);
  EXPECT_LE(rgb_diff(r.at("probes")[0].at("rgba"), r.at("robot_rgb")), 8) << r.dump();
  const json r2 = selftest_report(runs[1].out);
  ASSERT_FALSE(r2.is_discarded());
  EXPECT_TRUE(r2.value("ok", false)) << r2.dump();
  EXPECT_EQ(r2.at("frames"), 0);
}

// The Step panel at the window sizes users have (issue 23: at 1400x900 and 1920x1080 the
// per-critic row and `white-space: nowrap` pushed the right-aligned values past the
// panel's edge, so it showed labels without values). The page's selftest reports the
// rendered box (getBoundingClientRect) of every key and value cell of the Step panel and
// of the panel itself; each value must be non-empty and lie inside the panel and the window.
TEST(ViewerChromium, StepPanelShowsEveryValueInsideThePanel) {
  if (!chromium_present()) FAIL() << chromium_missing();
  TempDir dir;
  const fs::path html = dir.path / "viewer.html";
  write_viewer(synthetic_trace(), html.string());
  const std::vector<std::pair<int, int>> sizes = {{1366, 768}, {1400, 900}, {1920, 1080}};
  std::vector<ChromiumJob> jobs;
  for (const auto& [w, h] : sizes) {
    // Step 12: a step with every optional row (twist, wheels, critics, plan, moving, ...).
    jobs.push_back({file_url(html, "selftest&step=12"), "--dump-dom", "panel" + std::to_string(w),
                    std::to_string(w) + "," + std::to_string(h)});
  }
  const std::vector<ChromiumRun> runs = run_chromium(dir, jobs);
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const auto [w, h] = sizes[i];
    SCOPED_TRACE("window " + std::to_string(w) + "x" + std::to_string(h));
    const json r = selftest_report(runs[i].out);
    ASSERT_FALSE(r.is_discarded()) << "the selftest report is not JSON";
    ASSERT_FALSE(r.contains("dump_error")) << r.dump();
    ASSERT_TRUE(r.value("ok", false)) << "the page reported errors: " << r.dump();
    const json& sp = r.at("step_panel");
    EXPECT_EQ(sp.at("window")[0], w) << "Chromium did not open the requested window width";
    const json& card = sp.at("panel");
    const double l = card.at("left"), rt = card.at("right"), t = card.at("top"), b = card.at("bottom");
    EXPECT_LE(rt, sp.at("window")[0].get<double>() + 0.5) << "the panel itself is cut off: " << card.dump();
    const json& rows = sp.at("rows");
    // Every row of step 12's panel: the two times, pose and goal, twist (3), command,
    // wheels (2), DWA status, heading weight, candidates, the chosen score and its five
    // critics, key point, progress, plan, moving, cycle time.
    ASSERT_GE(rows.size(), 20u) << sp.dump();
    std::size_t critics = 0;
    for (const json& row : rows) {
      const std::string key = row.at("key"), value = row.at("value");
      SCOPED_TRACE("row '" + key + "' = '" + value + "'");
      EXPECT_FALSE(key.empty());
      EXPECT_NE(value.find_first_not_of(" \t\n"), std::string::npos) << "an empty value";
      const json& v = row.at("value_box");
      EXPECT_GT(v.at("width").get<double>(), 0.0);
      EXPECT_GE(v.at("left").get<double>(), l - 0.5) << v.dump() << " panel " << card.dump();
      EXPECT_LE(v.at("right").get<double>(), rt + 0.5) << v.dump() << " panel " << card.dump();
      EXPECT_GE(v.at("top").get<double>(), t - 0.5) << v.dump() << " panel " << card.dump();
      EXPECT_LE(v.at("bottom").get<double>(), b + 0.5) << v.dump() << " panel " << card.dump();
      // The text itself, not only its cell: its ink ends inside the cell (nothing clipped).
      const json& ink = row.at("value_text");
      EXPECT_LE(ink.at("right").get<double>(), rt + 0.5) << ink.dump() << " panel " << card.dump();
      EXPECT_GE(ink.at("left").get<double>(), l - 0.5) << ink.dump() << " panel " << card.dump();
      if (key.rfind("critic ", 0) == 0) ++critics;
    }
    EXPECT_EQ(critics, 5u) << "each critic of the chosen candidate in its own row: " << rows.dump();
  }
}

}  // namespace
}  // namespace chargenav
