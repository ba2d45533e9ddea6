#pragma once
/// Sweeps that outgrow one machine (docs/cluster.md): a sweep is a deterministic
/// list of independent tasks (one per seeded map, one per scenario episode and
/// preset); a *shard* runs a subset of them and writes its rows and a manifest into
/// its own folder; a *merge* reads every shard of one sweep back and gives the same
/// SweepResult as run_sweep() -- identical rows and statistics apart from the
/// wall-clock fields (search_time_s, smooth_time_s, wall_time_s and what is built on
/// them).
///
/// NB: a task derives everything from its own seed (docs/sweep.md, "Determinism"),
/// so which process, thread or machine runs it cannot change its rows.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "chargenav/experiments/sweep.hpp"
#include "chargenav/experiments/sweep_report.hpp"

namespace chargenav {

enum class SweepTaskKind { map, episode };

/// One independent task of a sweep.
struct SweepTask {
  std::size_t id = 0;  ///< its position in sweep_tasks()
  SweepTaskKind kind = SweepTaskKind::map;
  // map tasks: map `map_index` of cell (size, density); cell = size index * densities + density index
  int size = 0;
  double density = 0.0;
  int map_index = 0;
  std::size_t cell = 0;
  // episode tasks: episode `episode` of scenarios[scenario] with `preset`
  std::size_t scenario = 0;
  int episode = 0;
  Preset preset = Preset::improved;
  /// Estimated CPU time in seconds on one core of the 2-core development machine
  /// (sweep_task_cost); it only balances the shards, never changes a result.
  double cost = 0.0;
};

/// The sweep's tasks in their canonical order: the map tasks by (size, density) as
/// configured, then map index; then the episode tasks by scenario, episode, preset.
/// Empty parts are left out (maps_per_cell 0, no scenarios or episodes).
std::vector<SweepTask> sweep_tasks(const SweepConfig& cfg);

/// The cost model of sweep_tasks(), in CPU seconds of the development machine: a
/// map task costs size^1.3 x (1.5e-5 + 2e-6 per grid planner row + 3e-5 per smoothed
/// row); an episode 0.3 s. Fitted to per-task CPU times (docs/cluster.md): within a
/// factor of about 2 for maps of 20 to 200 cells, while episodes vary from 0.07 s
/// (parking_garage) to 0.7 s (paper_unknown, traditional).
double sweep_task_cost(const SweepConfig& cfg, const SweepTask& task);

/// The ids of the tasks of shard `shard` (0-based) of `shards`, ascending. The tasks
/// are dealt by longest-processing-time first: by descending cost (ties: lower id),
/// each to the shard with the least total cost so far (ties: lower shard index), so
/// the shards take about the same time. Every task lands in exactly one shard.
/// Throws InvalidInput unless 0 <= shard < shards.
std::vector<std::size_t> shard_task_ids(const std::vector<SweepTask>& tasks, int shard, int shards);

/// Parses "K/N" (--shard): 0 <= K < N, N >= 1. Throws InvalidInput naming `text`.
std::pair<int, int> parse_shard_spec(const std::string& text);

/// What one task produced.
struct SweepTaskResult {
  std::size_t task = 0;
  bool skipped = false;                    ///< a map without a far-apart connected pair (no rows)
  std::vector<SweepMapRow> maps;           ///< a map task: one row per planner, in planner order
  std::optional<SweepEpisodeRow> episode;  ///< an episode task
  double cpu_time_s = 0.0;                 ///< CPU time of the thread that ran it (load independent)
};

struct SweepTaskRun {
  std::vector<SweepTaskResult> results;  ///< in the order of the ids asked for
  int threads_used = 0;
  double wall_time_s = 0.0;
};

/// Runs the tasks `ids` of sweep_tasks(cfg) on cfg.threads workers (validates cfg
/// first; progress as run_sweep). The first exception of a task is rethrown.
SweepTaskRun run_sweep_tasks(const SweepConfig& cfg, const std::vector<std::size_t>& ids);

/// The SweepResult of a complete set of task results (any order, every task of
/// sweep_tasks(cfg) exactly once, else InvalidInput naming the task): the rows in
/// canonical order, the summaries, pairs and warnings, as run_sweep() builds them.
SweepResult assemble_sweep(const SweepConfig& cfg, std::vector<SweepTaskResult> results, int threads_used,
                           double wall_time_s);

// --- shard folders ---

/// What identifies one sweep across its shards.
struct SweepIdentity {
  std::string version;                ///< chargenav's version
  std::vector<std::string> command;   ///< the command line of this process (recorded, not compared)
  /// Further inputs that define the results and are not in SweepConfig's plain
  /// fields: e.g. the option text of the command line and each scenario file's bytes
  /// (name, content). They enter the digest.
  std::vector<std::pair<std::string, std::string>> inputs;
};

/// The manifest of a shard folder (manifest.json).
struct SweepShardManifest {
  std::string version;
  std::vector<std::string> command;
  std::string digest;  ///< 16 hex digits: sweep_digest()
  int shard = 0;       ///< 0-based
  int shards = 1;
  std::size_t total_tasks = 0;
  std::vector<std::size_t> tasks;    ///< this shard's task ids (shard_task_ids)
  std::vector<std::size_t> skipped;  ///< its map tasks that were skipped (no rows)
  std::vector<double> task_cpu_s;    ///< CPU seconds per task, parallel to `tasks`
  bool done = false;                 ///< written last: every row file is in place
  int threads_used = 0;
  double wall_time_s = 0.0;
  SweepConfig config;                ///< the fields the outputs need (planner options are not kept)
  SweepOutputOptions output;
};

/// FNV-1a (64 bit) over a canonical text of the result-defining fields of `cfg`,
/// the output options, the version and `id.inputs`: equal for every shard of one sweep.
std::string sweep_digest(const SweepConfig& cfg, const SweepOutputOptions& output, const SweepIdentity& id);

/// Runs shard `shard` of `shards` and writes into `dir` (created): sweep_maps.csv and
/// sweep_episodes.csv with the rows of its tasks (the CSV of sweep_report.hpp), then
/// manifest.json with done = true. A manifest with done = false is written first, so
/// an interrupted shard is never taken for a finished one. Every file is atomic.
/// Returns the manifest.
SweepShardManifest run_sweep_shard(const SweepConfig& cfg, int shard, int shards, const std::string& dir,
                                   const SweepIdentity& id, const SweepOutputOptions& output = {});

/// Reads `dir`/manifest.json; ParseError naming the file and field when it is
/// missing or malformed.
SweepShardManifest read_sweep_shard_manifest(const std::string& dir);

/// The Slurm logs (`*.log`) in a shard folder, newest first (where a failed shard says why).
std::vector<std::string> shard_logs(const std::string& dir);

struct SweepMerge {
  SweepResult result;
  SweepOutputOptions output;  ///< the shards' output options
  std::string digest;         ///< the sweep's (every shard's) digest
  std::string version;        ///< the shards' chargenav version
  int shards = 0;
  double cpu_time_s = 0.0;    ///< sum of every task's CPU time
};

/// Reads every shard folder and assembles the sweep. Throws InvalidInput (the CLI's
/// exit 2) with a message naming the folders when: a folder has no finished manifest
/// (naming its newest log, if any), the manifests belong to different sweeps (digest,
/// version or shard count differ), a shard is given twice, a shard is missing, or a
/// task is not present exactly once; ParseError for a malformed row file.
SweepMerge merge_sweep_shards(const std::vector<std::string>& dirs);

/// write_sweep_outputs(m.result, dir, m.output), then, last, dir/merge.json: the
/// digest, the shard folders, the CPU time of every task together. Returns the paths.
std::vector<std::string> write_sweep_merge(const SweepMerge& m, const std::vector<std::string>& dirs,
                                           const std::string& dir);

}  // namespace chargenav
