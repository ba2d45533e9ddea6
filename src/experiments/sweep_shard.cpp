/// Shards of a sweep: the deal of tasks, the digest, and the shard folder with its
/// manifest (include/chargenav/experiments/sweep_shard.hpp; docs/cluster.md).
#include "chargenav/experiments/sweep_shard.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <queue>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"
#include "sweep_internal.hpp"

namespace chargenav {

namespace detail {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kManifest = "manifest.json";
constexpr const char* kFormat = "chargenav-sweep-shard";
constexpr int kFormatVersion = 1;

json config_json(const SweepConfig& c) {
  json planners = json::array();
  for (const auto& p : c.planners) planners.push_back({{"name", p.name}, {"smooth", p.smooth}});
  json comps = json::array();
  for (const auto& [a, b] : c.comparisons) comps.push_back({a, b});
  json scenarios = json::array();
  for (const auto& sc : c.scenarios) scenarios.push_back(sc.name);
  json presets = json::array();
  for (Preset p : c.presets) presets.push_back(std::string(to_string(p)));
  return {{"sizes", c.sizes},
          {"densities", c.densities},
          {"maps_per_cell", c.maps_per_cell},
          {"seed", c.seed},
          {"resolution_m", c.resolution_m},
          {"min_pair_share", c.min_pair_share},
          {"max_map_attempts", c.max_map_attempts},
          {"planners", planners},
          {"reference", std::string(to_string(c.reference.planner))},
          {"robot_radius_m", c.metrics.robot_radius_m},
          {"collision_radius_m", c.collision_radius_m},
          {"comparisons", comps},
          {"confidence", c.confidence},
          {"timing_repetitions", c.timing_repetitions},
          {"scenarios", scenarios},
          {"presets", presets},
          {"episodes_per_scenario", c.episodes_per_scenario}};
}

json output_json(const SweepOutputOptions& o) {
  json charts = json::array();
  for (SweepMetric m : o.charts) charts.push_back(std::string(to_string(m)));
  return {{"png", o.png}, {"svg", o.svg}, {"charts", charts}, {"chart_size", o.chart_size}};
}

/// Reads field `key` of object `j` as T; ParseError(path, 0, "field 'where.key': ...") otherwise.
template <class T>
T field(const json& j, const std::string& key, const std::string& path, const std::string& where) {
  const std::string name = where.empty() ? key : where + "." + key;
  if (!j.is_object() || !j.contains(key)) throw ParseError(path, 0, "field '" + name + "' is missing");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw ParseError(path, 0, "field '" + name + "' has the wrong type (" + j.at(key).dump() + ")");
  }
}

SweepConfig config_from_json(const json& j, const std::string& path) {
  SweepConfig c;
  const std::string w = "config";
  c.sizes = field<std::vector<int>>(j, "sizes", path, w);
  c.densities = field<std::vector<double>>(j, "densities", path, w);
  c.maps_per_cell = field<int>(j, "maps_per_cell", path, w);
  c.seed = field<std::uint64_t>(j, "seed", path, w);
  c.resolution_m = field<double>(j, "resolution_m", path, w);
  c.min_pair_share = field<double>(j, "min_pair_share", path, w);
  c.max_map_attempts = field<int>(j, "max_map_attempts", path, w);
  c.planners.clear();
  for (const json& p : field<json>(j, "planners", path, w)) {
    SweepPlanner sp;
    sp.name = field<std::string>(p, "name", path, w + ".planners[]");
    sp.smooth = field<bool>(p, "smooth", path, w + ".planners[]");
    c.planners.push_back(std::move(sp));  // NB: the search options are not needed by the outputs
  }
  try {
    c.reference.planner = parse_planner_kind(field<std::string>(j, "reference", path, w));
  } catch (const InvalidInput& e) {
    throw ParseError(path, 0, std::string("field 'config.reference': ") + e.what());
  }
  c.metrics.robot_radius_m = field<double>(j, "robot_radius_m", path, w);
  c.collision_radius_m = field<double>(j, "collision_radius_m", path, w);
  c.comparisons = field<std::vector<std::pair<std::string, std::string>>>(j, "comparisons", path, w);
  c.confidence = field<double>(j, "confidence", path, w);
  c.timing_repetitions = field<int>(j, "timing_repetitions", path, w);
  c.scenarios.clear();
  for (const std::string& name : field<std::vector<std::string>>(j, "scenarios", path, w)) {
    Scenario sc;  // NB: only the name is needed by the outputs
    sc.name = name;
    c.scenarios.push_back(std::move(sc));
  }
  c.presets.clear();
  for (const std::string& p : field<std::vector<std::string>>(j, "presets", path, w)) {
    try {
      c.presets.push_back(parse_preset(p));
    } catch (const InvalidInput& e) {
      throw ParseError(path, 0, std::string("field 'config.presets': ") + e.what());
    }
  }
  c.episodes_per_scenario = field<int>(j, "episodes_per_scenario", path, w);
  c.threads = 1;
  return c;
}

SweepOutputOptions output_from_json(const json& j, const std::string& path) {
  SweepOutputOptions o;
  o.png = field<bool>(j, "png", path, "output");
  o.svg = field<bool>(j, "svg", path, "output");
  o.chart_size = field<int>(j, "chart_size", path, "output");
  o.charts.clear();
  for (const std::string& m : field<std::vector<std::string>>(j, "charts", path, "output")) {
    try {
      o.charts.push_back(parse_sweep_metric(m));
    } catch (const InvalidInput& e) {
      throw ParseError(path, 0, std::string("field 'output.charts': ") + e.what());
    }
  }
  return o;
}

json manifest_json(const SweepShardManifest& m) {
  return {{"format", kFormat},
          {"format_version", kFormatVersion},
          {"chargenav_version", m.version},
          {"command", m.command},
          {"digest", m.digest},
          {"shard", m.shard},
          {"shards", m.shards},
          {"total_tasks", m.total_tasks},
          {"tasks", m.tasks},
          {"skipped", m.skipped},
          {"task_cpu_s", m.task_cpu_s},
          {"done", m.done},
          {"threads_used", m.threads_used},
          {"wall_time_s", m.wall_time_s},
          {"config", config_json(m.config)},
          {"output", output_json(m.output)}};
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot be opened");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw ParseError(path, 0, "cannot be read");
  return s.str();
}

}  // namespace
}  // namespace detail

std::pair<int, int> parse_shard_spec(const std::string& text) {
  const auto slash = text.find('/');
  int k = -1, n = 0;
  bool ok = slash != std::string::npos;
  if (ok) {
    const char* b = text.data();
    const char* e = b + text.size();
    const auto r1 = std::from_chars(b, b + slash, k);
    const auto r2 = std::from_chars(b + slash + 1, e, n);
    ok = r1.ec == std::errc() && r1.ptr == b + slash && slash > 0 && r2.ec == std::errc() && r2.ptr == e &&
         slash + 1 < text.size();
  }
  if (!ok || n < 1 || k < 0 || k >= n) {
    throw InvalidInput("--shard '" + text + "': expected K/N, shard K (0-based) of N shards, 0 <= K < N");
  }
  return {k, n};
}

std::vector<std::size_t> shard_task_ids(const std::vector<SweepTask>& tasks, int shard, int shards) {
  if (shards < 1) throw InvalidInput("shard count must be >= 1, got " + std::to_string(shards));
  if (shard < 0 || shard >= shards) {
    throw InvalidInput("shard " + std::to_string(shard) + " of " + std::to_string(shards) +
                       ": expected 0 <= shard < " + std::to_string(shards));
  }
  // 1. Longest processing time first: the costliest task first (ties: lower id).
  std::vector<std::size_t> order(tasks.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return tasks[a].cost > tasks[b].cost; });
  // 2. Each to the least loaded shard so far (ties: the lower shard index).
  using Load = std::pair<double, int>;
  std::priority_queue<Load, std::vector<Load>, std::greater<>> load;
  for (int s = 0; s < shards; ++s) load.push({0.0, s});
  std::vector<std::size_t> mine;
  for (std::size_t k : order) {
    Load l = load.top();
    load.pop();
    if (l.second == shard) mine.push_back(tasks[k].id);
    l.first += tasks[k].cost;
    load.push(l);
  }
  std::sort(mine.begin(), mine.end());
  return mine;
}

std::string sweep_digest(const SweepConfig& cfg, const SweepOutputOptions& output, const SweepIdentity& id) {
  // NB: the canonical text is the manifest's own config and output JSON (exact
  // numbers), the fields the manifest does not keep, the version and the inputs.
  std::ostringstream s;
  s << detail::kFormat << ' ' << detail::kFormatVersion << '\n' << "version " << id.version << '\n';
  s << detail::config_json(cfg).dump() << '\n' << detail::output_json(output).dump() << '\n';
  const MetricOptions& m = cfg.metrics;
  for (double v : {m.sample_step_m, m.turn_threshold_rad, m.touch_tol_m, m.duplicate_tol_m, m.corner_margin_m,
                   cfg.smoothed_turn_threshold_rad}) {
    s << fmt_shortest(v) << ' ';
  }
  s << '\n';
  for (const auto& p : cfg.planners) {
    s << "planner " << p.name << ' ' << to_string(p.search.planner) << ' ' << to_string(p.search.heuristic) << ' '
      << to_string(p.search.corner_rule) << ' ' << fmt_shortest(p.search.heuristic_weight) << '\n';
  }
  for (const auto& [name, content] : id.inputs) s << "input " << name << ' ' << content.size() << '\n' << content << '\n';
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(detail::fnv1a(s.str())));
  return hex;
}

SweepShardManifest run_sweep_shard(const SweepConfig& cfg, int shard, int shards, const std::string& dir,
                                   const SweepIdentity& id, const SweepOutputOptions& output) {
  namespace fs = std::filesystem;
  cfg.validate();
  const std::vector<SweepTask> tasks = sweep_tasks(cfg);
  SweepShardManifest m;
  m.version = id.version;
  m.command = id.command;
  m.digest = sweep_digest(cfg, output, id);
  m.shard = shard;
  m.shards = shards;
  m.total_tasks = tasks.size();
  m.tasks = shard_task_ids(tasks, shard, shards);
  m.config = cfg;
  m.config.progress = nullptr;
  m.output = output;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    throw ParseError(dir, 0, "cannot create the shard folder" + (ec ? ": " + ec.message() : std::string()));
  }
  const std::string manifest = (fs::path(dir) / detail::kManifest).string();
  // 1. Not done (yet): an interrupted shard is never taken for a finished one.
  write_file_atomic(manifest, detail::manifest_json(m).dump(1) + "\n");
  // 2. The rows, in task order.
  SweepTaskRun run = run_sweep_tasks(cfg, m.tasks);
  SweepResult rows;
  for (SweepTaskResult& r : run.results) {
    if (r.skipped) m.skipped.push_back(r.task);
    m.task_cpu_s.push_back(r.cpu_time_s);
    for (auto& row : r.maps) rows.maps.push_back(std::move(row));
    if (r.episode) rows.episodes.push_back(std::move(*r.episode));
  }
  write_file_atomic((fs::path(dir) / "sweep_maps.csv").string(), sweep_maps_csv(rows));
  write_file_atomic((fs::path(dir) / "sweep_episodes.csv").string(), sweep_episodes_csv(rows));
  // 3. Done, last.
  m.done = true;
  m.threads_used = run.threads_used;
  m.wall_time_s = run.wall_time_s;
  write_file_atomic(manifest, detail::manifest_json(m).dump(1) + "\n");
  return m;
}

SweepShardManifest read_sweep_shard_manifest(const std::string& dir) {
  using detail::field;
  const std::string path = (std::filesystem::path(dir) / detail::kManifest).string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ParseError(path, 0, "no shard manifest (the shard has not run)");
  detail::json j;
  try {
    j = detail::json::parse(detail::read_text(path));
  } catch (const detail::json::exception& e) {
    throw ParseError(path, 0, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", std::string()) != detail::kFormat) {
    throw ParseError(path, 0, std::string("not a sweep shard manifest (field 'format' is not '") + detail::kFormat +
                                  "')");
  }
  if (field<int>(j, "format_version", path, "") != detail::kFormatVersion) {
    throw ParseError(path, 0, "manifest format_version " + j.at("format_version").dump() + ", expected " +
                                  std::to_string(detail::kFormatVersion));
  }
  SweepShardManifest m;
  m.version = field<std::string>(j, "chargenav_version", path, "");
  m.command = field<std::vector<std::string>>(j, "command", path, "");
  m.digest = field<std::string>(j, "digest", path, "");
  m.shard = field<int>(j, "shard", path, "");
  m.shards = field<int>(j, "shards", path, "");
  m.total_tasks = field<std::size_t>(j, "total_tasks", path, "");
  m.tasks = field<std::vector<std::size_t>>(j, "tasks", path, "");
  m.skipped = field<std::vector<std::size_t>>(j, "skipped", path, "");
  m.task_cpu_s = field<std::vector<double>>(j, "task_cpu_s", path, "");
  m.done = field<bool>(j, "done", path, "");
  m.threads_used = field<int>(j, "threads_used", path, "");
  m.wall_time_s = field<double>(j, "wall_time_s", path, "");
  m.config = detail::config_from_json(field<detail::json>(j, "config", path, ""), path);
  m.output = detail::output_from_json(field<detail::json>(j, "output", path, ""), path);
  if (m.shards < 1 || m.shard < 0 || m.shard >= m.shards) {
    throw ParseError(path, 0, "fields 'shard' and 'shards': " + std::to_string(m.shard) + " of " +
                                  std::to_string(m.shards) + " (expected 0 <= shard < shards)");
  }
  if (m.done && m.task_cpu_s.size() != m.tasks.size()) {
    throw ParseError(path, 0, "field 'task_cpu_s' has " + std::to_string(m.task_cpu_s.size()) + " values for " +
                                  std::to_string(m.tasks.size()) + " tasks");
  }
  return m;
}

std::vector<std::string> shard_logs(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::pair<fs::file_time_type, std::string>> logs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".log") continue;
    logs.emplace_back(e.last_write_time(ec), e.path().string());
  }
  std::sort(logs.begin(), logs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> out;
  for (auto& l : logs) out.push_back(std::move(l.second));
  return out;
}

}  // namespace chargenav
