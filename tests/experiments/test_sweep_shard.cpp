// Tests of sharded sweeps and their merge (include/chargenav/experiments/sweep_shard.hpp)
// and of the Slurm plan (sweep_slurm.hpp), without Slurm (tests/slurm runs a real one).
//
// Cross-checks rather than pins: the merged outputs of 1, 3 and 7 shards are compared
// with the unsharded run's, file by file and value by value (wall-clock columns aside);
// the deal of tasks is checked against its own invariants (a partition, LPT's bound).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/sweep.hpp"
#include "chargenav/experiments/sweep_report.hpp"
#include "chargenav/experiments/sweep_shard.hpp"
#include "chargenav/experiments/sweep_slurm.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("chargenav_shard_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Maps (two sizes, a density dense enough that some maps are skipped, every planner
/// row with the Bezier one) and paired episodes of one scenario.
SweepConfig shard_config() {
  SweepConfig c;
  c.sizes = {8, 12};
  c.densities = {0.3, 0.6};
  c.maps_per_cell = 4;
  c.max_map_attempts = 2;
  c.seed = 7;
  c.threads = 2;
  const std::string path = std::string(CHARGENAV_SOURCE_DIR) + "/data/scenarios/paper_moving.yaml";
  c.scenarios = {load_scenario(path)};
  c.scenarios[0].episode.time_limit_s = 40.0;  // bound the test's run time
  c.episodes_per_scenario = 1;
  return c;
}

/// One cell of small maps, grid planner rows only: a sweep of milliseconds.
SweepConfig small_config(int maps, std::vector<std::string> planners) {
  SweepConfig c;
  c.sizes = {8};
  c.densities = {0.2};
  c.maps_per_cell = maps;
  c.planners.clear();
  for (const auto& p : planners) c.planners.push_back(sweep_planner(p));
  c.threads = 1;
  return c;
}

SweepIdentity test_identity() {
  SweepIdentity id;
  id.version = "test";
  id.inputs = {{"arguments", "shard test"}};
  return id;
}

/// The columns of a CSV that hold wall-clock times (or statistics of them), blanked.
std::string without_wall_clock(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> timing;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    // NB: no field of these test sweeps holds a quoted comma (messages are empty or plain).
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (timing.empty()) {
      for (const std::string& h : cells) {
        timing.push_back(h.find("search_time_s") != std::string::npos || h.find("smooth_time_s") != std::string::npos ||
                         h.find("wall_time_s") != std::string::npos);
      }
    }
    for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + (timing[i] ? std::string("T") : cells[i]);
    out += "\n";
  }
  return out;
}

/// The Markdown summary without its wall-clock parts: the "threads, wall time" line and
/// the search-time column of the per-size tables.
std::string markdown_without_wall_clock(const std::string& md) {
  std::istringstream in(md);
  std::string line, out;
  int time_col = -1;
  while (std::getline(in, line)) {
    if (line.find(" s wall time") != std::string::npos) continue;
    if (line.rfind("| density |", 0) == 0) {
      time_col = 0;
      std::istringstream ls(line);
      for (std::string c; std::getline(ls, c, '|'); ++time_col) {
        if (c.find("search time") != std::string::npos) break;
      }
    } else if (line.empty()) {
      time_col = -1;
    }
    if (time_col > 0) {
      std::vector<std::string> cells;
      std::istringstream ls(line);
      for (std::string c; std::getline(ls, c, '|');) cells.push_back(c);
      if (static_cast<int>(cells.size()) > time_col) cells[static_cast<std::size_t>(time_col)] = "T";
      line.clear();
      for (const auto& c : cells) line += c + "|";
    }
    out += line + "\n";
  }
  return out;
}

TEST(SweepShard, TasksAreTheCanonicalListOfTheSweep) {
  const SweepConfig c = shard_config();
  const std::vector<SweepTask> tasks = sweep_tasks(c);
  ASSERT_EQ(tasks.size(), 2u * 2u * 4u + 1u * 2u);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    EXPECT_EQ(tasks[k].id, k);
    EXPECT_GT(tasks[k].cost, 0.0);
  }
  // Maps by (size, density) as configured, then map index; then episodes by scenario, episode, preset.
  EXPECT_EQ(tasks[0].kind, SweepTaskKind::map);
  EXPECT_EQ(tasks[5].size, 8);
  EXPECT_EQ(tasks[5].density, 0.6);
  EXPECT_EQ(tasks[5].map_index, 1);
  EXPECT_EQ(tasks[5].cell, 1u);
  EXPECT_EQ(tasks[15].size, 12);
  EXPECT_EQ(tasks[15].cell, 3u);
  EXPECT_EQ(tasks[16].kind, SweepTaskKind::episode);
  EXPECT_EQ(tasks[16].preset, Preset::traditional);
  EXPECT_EQ(tasks[17].preset, Preset::improved);
  // The cost model grows with the map and with the Bezier row (the smoother).
  EXPECT_GT(tasks[15].cost, tasks[0].cost);
  SweepConfig plain = c;
  plain.planners = {sweep_planner("traditional"), sweep_planner("improved")};
  EXPECT_LT(sweep_task_cost(plain, tasks[0]), tasks[0].cost);
}

TEST(SweepShard, EveryTaskLandsInExactlyOneShardAndTheLoadsAreBalanced) {
  SweepConfig c = shard_config();
  c.sizes = {10, 20, 50, 100};
  c.maps_per_cell = 5;
  const std::vector<SweepTask> tasks = sweep_tasks(c);
  double max_cost = 0.0;
  for (const auto& t : tasks) max_cost = std::max(max_cost, t.cost);
  for (int n : {1, 2, 3, 7, 16, 200}) {
    std::vector<int> owner(tasks.size(), -1);
    double lo = 1e300, hi = 0.0;
    for (int k = 0; k < n; ++k) {
      const std::vector<std::size_t> ids = shard_task_ids(tasks, k, n);
      EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
      double load = 0.0;
      for (std::size_t id : ids) {
        ASSERT_LT(id, tasks.size());
        EXPECT_EQ(owner[id], -1) << "task " << id << " in two shards of " << n;
        owner[id] = k;
        load += tasks[id].cost;
      }
      lo = std::min(lo, load);
      hi = std::max(hi, load);
    }
    EXPECT_EQ(std::count(owner.begin(), owner.end(), -1), 0) << n << " shards";
    // LPT: the most loaded shard got its last task while it was the least loaded one.
    EXPECT_LE(hi - lo, max_cost * (1 + 1e-12)) << n << " shards";
  }
  EXPECT_THROW(shard_task_ids(tasks, 3, 3), InvalidInput);
  EXPECT_THROW(shard_task_ids(tasks, -1, 3), InvalidInput);
  EXPECT_THROW(shard_task_ids(tasks, 0, 0), InvalidInput);
}

TEST(SweepShard, ParsesTheShardSpec) {
  EXPECT_EQ(parse_shard_spec("0/1"), std::make_pair(0, 1));
  EXPECT_EQ(parse_shard_spec("6/7"), std::make_pair(6, 7));
  for (const char* bad : {"", "1", "/3", "1/", "3/3", "-1/3", "1/0", "a/3", "1/3x", "1 /3"}) {
    EXPECT_THROW(parse_shard_spec(bad), InvalidInput) << bad;
  }
}

TEST(SweepShard, OneThreeAndSevenShardsMergeToTheUnshardedResult) {
  const SweepConfig c = shard_config();
  const SweepResult whole = run_sweep(c);
  ASSERT_FALSE(whole.episodes.empty());
  ASSERT_TRUE(std::any_of(whole.summary.begin(), whole.summary.end(),
                          [](const SweepSummaryRow& s) { return s.maps_skipped > 0; }))
      << "the seeded case must exercise skipped maps";
  const fs::path root = fresh_dir("merge");
  const fs::path one = root / "whole";
  SweepOutputOptions opt;
  opt.svg = false;
  opt.charts = {SweepMetric::min_clearance};
  write_sweep_outputs(whole, one.string(), opt);
  for (int n : {1, 3, 7}) {
    std::vector<std::string> dirs;
    for (int k = 0; k < n; ++k) {
      dirs.push_back((root / ("n" + std::to_string(n)) / std::to_string(k)).string());
      const SweepShardManifest m = run_sweep_shard(c, k, n, dirs.back(), test_identity(), opt);
      EXPECT_TRUE(m.done);
      EXPECT_EQ(m.tasks, shard_task_ids(sweep_tasks(c), k, n));
      EXPECT_EQ(read_sweep_shard_manifest(dirs.back()).digest, m.digest);
    }
    std::mt19937 rng(static_cast<unsigned>(n));
    std::shuffle(dirs.begin(), dirs.end(), rng);  // the order of the folders does not matter
    const SweepMerge m = merge_sweep_shards(dirs);
    EXPECT_EQ(m.shards, n);
    EXPECT_GT(m.cpu_time_s, 0.0);
    const fs::path merged = root / ("merged" + std::to_string(n));
    write_sweep_merge(m, dirs, merged.string());
    for (const char* f : {"sweep_maps.csv", "sweep_summary.csv", "sweep_paired.csv", "sweep_episodes.csv",
                          "sweep_episode_summary.csv"}) {
      EXPECT_EQ(without_wall_clock(read(merged / f)), without_wall_clock(read(one / f))) << n << " shards: " << f;
    }
    EXPECT_EQ(markdown_without_wall_clock(read(merged / "sweep_summary.md")),
              markdown_without_wall_clock(read(one / "sweep_summary.md")))
        << n << " shards";
    EXPECT_TRUE(fs::exists(merged / "sweep_min_clearance_vs_density.png"));
    EXPECT_TRUE(fs::exists(merged / "merge.json"));
    // The non-timing fields of the result itself, too.
    ASSERT_EQ(m.result.maps.size(), whole.maps.size());
    for (std::size_t i = 0; i < whole.maps.size(); ++i) {
      EXPECT_EQ(m.result.maps[i].map_seed, whole.maps[i].map_seed);
      EXPECT_EQ(m.result.maps[i].expanded, whole.maps[i].expanded);
      EXPECT_EQ(m.result.maps[i].min_clearance_m, whole.maps[i].min_clearance_m);
    }
    EXPECT_EQ(m.result.warnings, whole.warnings);
  }
  fs::remove_all(root);
}

TEST(SweepShard, MergeRefusesOtherSweepsMissingDuplicatedAndUnfinishedShards) {
  const SweepConfig c = small_config(3, {"traditional", "improved"});
  const fs::path root = fresh_dir("refuse");
  auto shard = [&](const SweepConfig& cfg, int k, int n, const std::string& name) {
    const std::string d = (root / name).string();
    run_sweep_shard(cfg, k, n, d, test_identity());
    return d;
  };
  const std::string a0 = shard(c, 0, 2, "a0"), a1 = shard(c, 1, 2, "a1");
  SweepConfig other = c;
  other.seed = 99;
  const std::string b1 = shard(other, 1, 2, "b1");
  auto refusal = [](const std::vector<std::string>& dirs) {
    try {
      merge_sweep_shards(dirs);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("(merged)");
  };
  EXPECT_EQ(merge_sweep_shards({a1, a0}).result.maps.size(), 6u);
  EXPECT_NE(refusal({a0, b1}).find("two different sweeps"), std::string::npos) << refusal({a0, b1});
  EXPECT_NE(refusal({a0}).find("shard(s) 1 of 2 are missing"), std::string::npos) << refusal({a0});
  EXPECT_NE(refusal({a0, a1, a0}).find("shard 0 of 2 is given twice"), std::string::npos);
  // Another identity (e.g. other scenario bytes) is another sweep, too.
  SweepIdentity id2 = test_identity();
  id2.inputs.push_back({"scenario x.yaml", "changed"});
  run_sweep_shard(c, 1, 2, (root / "c1").string(), id2);
  EXPECT_NE(refusal({a0, (root / "c1").string()}).find("two different sweeps"), std::string::npos);
  // A folder without a manifest, and one whose shard did not finish: named with its log.
  fs::create_directories(root / "empty");
  std::ofstream(root / "empty" / "slurm-12_1.log") << "killed\n";
  const std::string e = refusal({a0, (root / "empty").string()});
  EXPECT_NE(e.find("no shard manifest"), std::string::npos) << e;
  EXPECT_NE(e.find("slurm-12_1.log"), std::string::npos) << e;
  std::string text = read(fs::path(a1) / "manifest.json");
  text.replace(text.find("\"done\": true"), 12, "\"done\": false");
  std::ofstream(fs::path(a1) / "manifest.json") << text;
  EXPECT_NE(refusal({a0, a1}).find("did not finish"), std::string::npos) << refusal({a0, a1});
  fs::remove_all(root);
}

TEST(SweepShard, MergeNamesTheLineOfABadRow) {
  const SweepConfig c = small_config(2, {"traditional"});
  const fs::path d = fresh_dir("badrow");
  run_sweep_shard(c, 0, 1, d.string(), test_identity());
  std::string csv = read(d / "sweep_maps.csv");
  const auto line3 = csv.find('\n', csv.find('\n') + 1) + 1;  // the second data row
  csv.replace(line3, csv.find(',', line3) - line3, "x8");
  std::ofstream(d / "sweep_maps.csv") << csv;
  try {
    merge_sweep_shards({d.string()});
    ADD_FAILURE() << "a malformed row was accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep_maps.csv:3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("column 'size'"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST(SweepSlurm, ArrayListsAndJobArguments) {
  EXPECT_EQ(slurm_array_list({0, 1, 2, 3}), "0-3");
  EXPECT_EQ(slurm_array_list({1, 3, 5, 6, 7}), "1,3,5-7");
  EXPECT_EQ(slurm_array_list({4}), "4");
  EXPECT_EQ(shell_quote("--maps"), "--maps");
  EXPECT_EQ(shell_quote("a b'c"), "'a b'\\''c'");
  const std::vector<std::string> argv = {"/x/chargenav", "sweep", "--quick", "--out", "D", "--threads=4",
                                         "--slurm", "4", "--slurm-option=--time=5", "--dry-run",
                                         "--seed", "3", "--shard", "1/4", "--quiet"};
  EXPECT_EQ(sweep_job_arguments(argv), (std::vector<std::string>{"--quick", "--seed", "3", "--quiet"}));
  EXPECT_EQ(sweep_job_arguments(argv, true), (std::vector<std::string>{"--quick", "--seed", "3"}));
}

TEST(SweepSlurm, PlanSkipsFinishedShardsAndRefusesAnotherSweepsFolder) {
  const SweepConfig c = small_config(4, {"traditional"});
  const fs::path out = fresh_dir("plan");
  SlurmSweepOptions o;
  o.shards = 4;
  o.out_dir = out.string();
  o.executable = "/opt/chargenav";
  o.sweep_args = {"--quick", "--scenario", "my file.yaml"};
  o.workdir = "/work/study";
  o.digest = sweep_digest(c, {}, test_identity());
  o.sbatch_options = {"--partition=short"};
  SlurmSweepPlan p = plan_slurm_sweep(o);
  EXPECT_EQ(p.pending, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_NE(p.array_script.find("#SBATCH --array=0-3\n"), std::string::npos) << p.array_script;
  EXPECT_NE(p.array_script.find("#SBATCH --partition=short\n"), std::string::npos);
  EXPECT_NE(p.array_script.find("#SBATCH --chdir=/work/study\n"), std::string::npos);
  EXPECT_NE(p.array_script.find("--output=" + (out / "shards").string() + "/%a/slurm-%A_%a.log"), std::string::npos);
  EXPECT_NE(p.array_script.find("'my file.yaml' --shard \"${SLURM_ARRAY_TASK_ID}/4\""), std::string::npos);
  EXPECT_NE(p.merge_script.find("--kill-on-invalid-dep=yes"), std::string::npos);
  EXPECT_NE(p.merge_script.find(" merge \"$@\" --out "), std::string::npos) << p.merge_script;
  ASSERT_EQ(p.commands.size(), 3u);
  EXPECT_EQ(p.commands[1][4], "--dependency=afternotok:{array}");
  EXPECT_EQ(p.commands[2][2], "--dependency=afterok:{array}");
  // Shards 1 and 2 finished, shard 3 was interrupted (its log says why): 0 and 3 run again.
  run_sweep_shard(c, 1, 4, (out / "shards" / "1").string(), test_identity());
  run_sweep_shard(c, 2, 4, (out / "shards" / "2").string(), test_identity());
  fs::create_directories(out / "shards" / "3");
  std::ofstream(out / "shards" / "3" / "slurm-5_3.log") << "oom\n";
  p = plan_slurm_sweep(o);
  EXPECT_EQ(p.finished, (std::vector<int>{1, 2}));
  EXPECT_EQ(p.pending, (std::vector<int>{0, 3}));
  EXPECT_NE(p.array_script.find("#SBATCH --array=0,3\n"), std::string::npos);
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_NE(p.notes[0].find("slurm-5_3.log"), std::string::npos) << p.notes[0];
  write_slurm_scripts(p, o);
  EXPECT_TRUE(fs::is_directory(out / "shards" / "0"));  // Slurm does not create --output folders
  EXPECT_TRUE(fs::exists(out / "slurm" / "sweep.sbatch"));
  // Every shard finished: only the merge job, without a dependency.
  run_sweep_shard(c, 0, 4, (out / "shards" / "0").string(), test_identity());
  run_sweep_shard(c, 3, 4, (out / "shards" / "3").string(), test_identity());
  p = plan_slurm_sweep(o);
  EXPECT_TRUE(p.pending.empty());
  ASSERT_EQ(p.commands.size(), 1u);
  EXPECT_EQ(p.commands[0].back(), p.merge_path);
  // The same --out for a changed sweep is refused, not mixed.
  o.digest = "0123456789abcdef";
  EXPECT_THROW(plan_slurm_sweep(o), InvalidInput);
  o.sbatch_options = {"partition=short"};
  EXPECT_THROW(plan_slurm_sweep(o), InvalidInput);
  fs::remove_all(out);
}

}  // namespace
}  // namespace chargenav
