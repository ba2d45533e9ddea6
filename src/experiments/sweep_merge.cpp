/// The merge of a sweep's shards: the manifests checked against each other, the row
/// files read back, the result assembled (include/chargenav/experiments/sweep_shard.hpp).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <system_error>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/experiments/sweep_report.hpp"
#include "chargenav/experiments/sweep_shard.hpp"
#include "sweep_internal.hpp"

namespace chargenav {

namespace detail {
namespace {

namespace fs = std::filesystem;

/// One CSV record and the line it starts on.
struct CsvRecord {
  int line = 0;
  std::vector<std::string> cells;
};

/// RFC 4180: fields separated by commas, records by \n (or \r\n), a quoted field may
/// hold commas, quotes ("") and line breaks. ParseError(path, line) for an unclosed quote.
std::vector<CsvRecord> parse_csv(const std::string& text, const std::string& path) {
  std::vector<CsvRecord> out;
  CsvRecord rec;
  std::string cell;
  int line = 1;
  rec.line = 1;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        if (ch == '\n') ++line;
        cell += ch;
      }
      continue;
    }
    if (ch == '"') {
      quoted = true;
      any = true;
    } else if (ch == ',') {
      rec.cells.push_back(std::move(cell));
      cell.clear();
      any = true;
    } else if (ch == '\n') {
      if (!cell.empty() && cell.back() == '\r') cell.pop_back();
      rec.cells.push_back(std::move(cell));
      cell.clear();
      out.push_back(std::move(rec));
      rec = CsvRecord{};
      rec.line = ++line;
      any = false;
    } else {
      cell += ch;
      any = true;
    }
  }
  if (quoted) throw ParseError(path, rec.line, "a quoted field is not closed");
  if (any || !cell.empty()) {
    rec.cells.push_back(std::move(cell));
    out.push_back(std::move(rec));
  }
  return out;
}

/// Reads the cells of one row by column, with errors naming the file, line and column.
class RowReader {
 public:
  RowReader(const std::string& path, const std::vector<std::string>& header, const CsvRecord& rec)
      : path_(path), header_(header), rec_(rec) {
    if (rec.cells.size() != header.size()) {
      throw ParseError(path, rec.line, std::to_string(rec.cells.size()) + " fields, expected " +
                                           std::to_string(header.size()) + " (the header's)");
    }
  }
  const std::string& text() { return rec_.cells[next_++]; }
  double real() {
    const std::string& s = text();
    if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
    double v = 0.0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) bad(s, "a number");
    return v;
  }
  template <class Int>
  Int whole() {
    const std::string& s = text();
    Int v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) bad(s, "a whole number");
    return v;
  }
  bool flag() {
    const std::string& s = text();
    if (s != "0" && s != "1") bad(s, "0 or 1");
    return s == "1";
  }
  [[noreturn]] void bad(const std::string& value, const std::string& expected) const {
    throw ParseError(path_, rec_.line, "column '" + header_[next_ - 1] + "': '" + value + "' is not " + expected);
  }
  int line() const { return rec_.line; }

 private:
  const std::string& path_;
  const std::vector<std::string>& header_;
  const CsvRecord& rec_;
  std::size_t next_ = 0;
};

/// The records of `dir`/`name` after its header, which must be `expected_header`
/// (the first line of the writer's own output).
std::vector<CsvRecord> read_rows(const std::string& dir, const std::string& name, const std::string& header_line,
                                 std::string& path, std::vector<std::string>& header) {
  path = (fs::path(dir) / name).string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot be opened (a finished shard has it)");
  std::ostringstream s;
  s << in.rdbuf();
  std::vector<CsvRecord> recs = parse_csv(s.str(), path);
  header = parse_csv(header_line, path).at(0).cells;
  if (recs.empty() || recs[0].cells != header) {
    throw ParseError(path, 1, "the header is not the sweep's (" + header_line.substr(0, header_line.size() - 1) + ")");
  }
  recs.erase(recs.begin());
  return recs;
}

std::string first_line(const std::string& csv) { return csv.substr(0, csv.find('\n') + 1); }

/// One cell into a row's field (visit_fields: the writer's list, read back in order).
void read_cell(RowReader& r, std::string& v) { v = r.text(); }
void read_cell(RowReader& r, double& v) { v = r.real(); }
void read_cell(RowReader& r, bool& v) { v = r.flag(); }
template <class D>
void read_cell(RowReader& r, WallClock<D> v) {
  v.value = r.real();
}
template <class I>
  requires std::is_integral_v<I>
void read_cell(RowReader& r, I& v) {
  v = r.whole<I>();
}
void read_cell(RowReader& r, Preset& v) {
  const std::string preset = r.text();
  try {
    v = parse_preset(preset);
  } catch (const InvalidInput&) {
    r.bad(preset, "a preset (traditional or improved)");
  }
}
void read_cell(RowReader& r, Outcome& v) {
  const std::string outcome = r.text();
  for (Outcome o : {Outcome::goal, Outcome::collision, Outcome::timeout, Outcome::stuck, Outcome::no_path})
    if (to_string(o) == outcome) {
      v = o;
      return;
    }
  r.bad(outcome, "an outcome (goal, collision, timeout, stuck or no_path)");
}

/// A row read from its record, field by field in the writer's order.
template <class Row>
Row read_row(RowReader& r) {
  Row row;
  visit_fields(row, [&](std::string_view, auto&& field) { read_cell(r, field); });
  return row;
}

std::string newest_log_hint(const std::string& dir) {
  const std::vector<std::string> logs = shard_logs(dir);
  return logs.empty() ? std::string(" (no log in the folder)") : "; its log: " + logs.front();
}

}  // namespace
}  // namespace detail

SweepMerge merge_sweep_shards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InvalidInput("merge: no shard folder given");
  // 1. Every manifest, finished, of one sweep, each shard once.
  std::vector<SweepShardManifest> ms;
  for (const std::string& d : dirs) {
    SweepShardManifest m;
    try {
      m = read_sweep_shard_manifest(d);
    } catch (const ParseError& e) {
      throw InvalidInput(std::string("merge: ") + e.what() + detail::newest_log_hint(d));
    }
    if (!m.done) {
      throw InvalidInput("merge: " + d + ": shard " + std::to_string(m.shard) + " of " + std::to_string(m.shards) +
                         " did not finish (its manifest says done = false)" + detail::newest_log_hint(d));
    }
    ms.push_back(std::move(m));
  }
  const SweepShardManifest& ref = ms[0];
  std::map<int, std::size_t> by_shard;
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const SweepShardManifest& m = ms[i];
    const std::string pair = dirs[0] + " and " + dirs[i];
    if (m.version != ref.version) {
      throw InvalidInput("merge: " + pair + " come from different chargenav versions (" + ref.version + " vs " +
                         m.version + ")");
    }
    if (m.digest != ref.digest || m.shards != ref.shards || m.total_tasks != ref.total_tasks) {
      throw InvalidInput("merge: " + pair + " are shards of two different sweeps (digest " + ref.digest + ", " +
                         std::to_string(ref.shards) + " shards vs digest " + m.digest + ", " +
                         std::to_string(m.shards) + " shards): their options, inputs or shard counts differ");
    }
    const auto [it, fresh] = by_shard.emplace(m.shard, i);
    if (!fresh) {
      throw InvalidInput("merge: shard " + std::to_string(m.shard) + " of " + std::to_string(m.shards) +
                         " is given twice: " + dirs[it->second] + " and " + dirs[i]);
    }
  }
  std::string missing;
  for (int s = 0; s < ref.shards; ++s) {
    if (!by_shard.count(s)) missing += (missing.empty() ? "" : ", ") + std::to_string(s);
  }
  if (!missing.empty()) {
    throw InvalidInput("merge: shard(s) " + missing + " of " + std::to_string(ref.shards) +
                       " are missing (every shard 0.." + std::to_string(ref.shards - 1) + " is needed)");
  }

  // 2. Every task in exactly one shard.
  const SweepConfig& cfg = ref.config;
  const std::vector<SweepTask> tasks = sweep_tasks(cfg);
  if (tasks.size() != ref.total_tasks) {
    throw InvalidInput("merge: " + dirs[0] + ": the manifest counts " + std::to_string(ref.total_tasks) +
                       " tasks, its configuration has " + std::to_string(tasks.size()));
  }
  std::vector<int> owner(tasks.size(), -1);
  for (std::size_t i = 0; i < ms.size(); ++i) {
    for (std::size_t id : ms[i].tasks) {
      if (id >= tasks.size()) throw InvalidInput("merge: " + dirs[i] + ": task " + std::to_string(id) + " does not exist");
      if (owner[id] >= 0) {
        throw InvalidInput("merge: task " + std::to_string(id) + " is in two shards: " +
                           dirs[static_cast<std::size_t>(owner[id])] + " and " + dirs[i]);
      }
      owner[id] = static_cast<int>(i);
    }
  }
  for (const SweepTask& t : tasks) {
    if (owner[t.id] < 0) {
      throw InvalidInput("merge: task " + std::to_string(t.id) + " (" + detail::sweep_task_text(cfg, t) +
                         ") is in no shard");
    }
  }

  // 3. The rows, each into its task's result.
  std::vector<SweepTaskResult> results(tasks.size());
  for (const SweepTask& t : tasks) results[t.id].task = t.id;
  std::map<std::pair<std::size_t, int>, std::size_t> map_task;  // (cell, map index) -> task id
  std::map<std::tuple<std::string, int, Preset>, std::size_t> episode_task;
  for (const SweepTask& t : tasks) {
    if (t.kind == SweepTaskKind::map) map_task[{t.cell, t.map_index}] = t.id;
    else episode_task[{cfg.scenarios[t.scenario].name, t.episode, t.preset}] = t.id;
  }
  SweepMerge out;
  out.output = ref.output;
  out.digest = ref.digest;
  out.version = ref.version;
  out.shards = ref.shards;
  int threads = 0;
  double wall = 0.0;
  const SweepResult empty;
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const SweepShardManifest& m = ms[i];
    threads = std::max(threads, m.threads_used);
    wall += m.wall_time_s;
    for (std::size_t k = 0; k < m.tasks.size(); ++k) out.cpu_time_s += m.task_cpu_s[k];
    for (std::size_t id : m.skipped) {
      if (id >= tasks.size() || owner[id] != static_cast<int>(i) || tasks[id].kind != SweepTaskKind::map) {
        throw InvalidInput("merge: " + dirs[i] + ": skipped task " + std::to_string(id) + " is not a map task of it");
      }
      results[id].skipped = true;
    }
    std::string path;
    std::vector<std::string> header;
    for (const detail::CsvRecord& rec :
         detail::read_rows(dirs[i], "sweep_maps.csv", detail::first_line(sweep_maps_csv(empty)), path, header)) {
      detail::RowReader rr(path, header, rec);
      SweepMapRow row = detail::read_row<SweepMapRow>(rr);
      const auto si = std::find(cfg.sizes.begin(), cfg.sizes.end(), row.size) - cfg.sizes.begin();
      const auto di = std::find(cfg.densities.begin(), cfg.densities.end(), row.density) - cfg.densities.begin();
      const auto it = map_task.find({static_cast<std::size_t>(si) * cfg.densities.size() + di, row.map_index});
      if (si == static_cast<long>(cfg.sizes.size()) || di == static_cast<long>(cfg.densities.size()) ||
          it == map_task.end() || owner[it->second] != static_cast<int>(i)) {
        throw ParseError(path, rec.line, "this row's map is not one of the shard's tasks");
      }
      results[it->second].maps.push_back(std::move(row));
    }
    for (const detail::CsvRecord& rec : detail::read_rows(dirs[i], "sweep_episodes.csv",
                                                          detail::first_line(sweep_episodes_csv(empty)), path,
                                                          header)) {
      detail::RowReader rr(path, header, rec);
      SweepEpisodeRow row = detail::read_row<SweepEpisodeRow>(rr);
      const auto it = episode_task.find({row.scenario, row.episode, row.preset});
      if (it == episode_task.end() || owner[it->second] != static_cast<int>(i) || results[it->second].episode) {
        throw ParseError(path, rec.line, "this row's episode is not one of the shard's tasks, or is there twice");
      }
      results[it->second].episode = std::move(row);
    }
  }
  // 4. The same assembly as run_sweep (which checks every task's rows once more).
  out.result = assemble_sweep(cfg, std::move(results), threads, wall);
  return out;
}

std::vector<std::string> write_sweep_merge(const SweepMerge& m, const std::vector<std::string>& dirs,
                                           const std::string& dir) {
  std::vector<std::string> files = write_sweep_outputs(m.result, dir, m.output);
  const nlohmann::json j = {{"format", "chargenav-sweep-merge"}, {"chargenav_version", m.version},
                            {"digest", m.digest},                {"shards", m.shards},
                            {"shard_dirs", dirs},                {"tasks", sweep_tasks(m.result.config).size()},
                            {"cpu_time_s", m.cpu_time_s},        {"shard_wall_time_s", m.result.wall_time_s}};
  const std::string path = (std::filesystem::path(dir) / "merge.json").string();
  write_file_atomic(path, j.dump(1) + "\n");
  files.push_back(path);
  return files;
}

}  // namespace chargenav
