/// `chargenav merge SHARD_DIR... --out DIR`, and the cluster side of `chargenav sweep`:
/// `--shard K/N` (one shard into its own folder) and `--slurm N` (a Slurm job array,
/// a merge job and a report job). docs/cluster.md; the logic lives in the library
/// (experiments/sweep_shard.hpp, experiments/sweep_slurm.hpp).
#include "cmd_merge.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/sweep_shard.hpp"
#include "chargenav/experiments/sweep_slurm.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

namespace {

namespace fs = std::filesystem;

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot be opened");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// What identifies this sweep: the version, the result-defining arguments, and the
/// bytes of every scenario file and the map it names.
SweepIdentity identity(const SweepConfig& cfg, const std::vector<std::string>& scenario_files) {
  SweepIdentity id;
  id.version = CHARGENAV_VERSION;
  id.command = own_command_line();
  std::string args;
  for (const std::string& a : sweep_job_arguments(id.command, /*and_quiet=*/true)) args += a + '\n';
  id.inputs.push_back({"arguments", args});
  for (const std::string& f : scenario_files) id.inputs.push_back({"scenario " + f, file_bytes(f)});
  for (const Scenario& sc : cfg.scenarios) {
    std::error_code ec;
    if (const std::string& map = sc.world->map_source; !map.empty() && fs::is_regular_file(map, ec)) {
      id.inputs.push_back({"map " + map, file_bytes(map)});
    }
  }
  return id;
}

int run_shard(const SweepConfig& cfg, const SweepOutputOptions& output, const std::string& dir,
              const std::vector<std::string>& scenario_files, const std::string& spec) {
  const auto [k, n] = parse_shard_spec(spec);
  const SweepShardManifest m = run_sweep_shard(cfg, k, n, dir, identity(cfg, scenario_files), output);
  double cpu = 0.0;
  for (double c : m.task_cpu_s) cpu += c;
  std::cout << "sweep: shard " << k << " of " << n << ": " << m.tasks.size() << " of " << m.total_tasks << " tasks ("
            << m.skipped.size() << " maps skipped), " << fmt(m.wall_time_s, 1) << " s wall, " << fmt(cpu, 1)
            << " s CPU, digest " << m.digest << "; wrote " << dir << "\n";
  return kExitOk;
}

int run_slurm(const SweepConfig& cfg, const std::string& out_dir, std::optional<int> threads,
              const std::vector<std::string>& scenario_files, const SweepClusterArgs& a,
              const SweepOutputOptions& output) {
  SlurmSweepOptions o;
  o.shards = *a.slurm;
  o.sbatch_options = a.slurm_options;
  o.out_dir = fs::absolute(out_dir).lexically_normal().string();
  o.executable = own_executable();
  o.sweep_args = sweep_job_arguments(own_command_line());
  o.threads = threads.value_or(0);
  o.workdir = fs::current_path().string();
  o.digest = sweep_digest(cfg, output, identity(cfg, scenario_files));
  o.wait = a.wait;
  const SlurmSweepPlan plan = plan_slurm_sweep(o);
  for (const std::string& note : plan.notes) std::cerr << "sweep: " << note << "\n";
  std::cerr << "sweep: " << plan.finished.size() << " of " << o.shards << " shards finished before; "
            << (plan.pending.empty() ? std::string("none") : slurm_array_list(plan.pending)) << " to run\n";
  auto commands = [&] {
    std::string s;
    for (const auto& c : plan.commands) {
      s += " ";
      for (const std::string& w : c) s += " " + shell_quote(w);
      s += "\n";
    }
    return s;
  };
  if (a.dry_run) {
    if (!plan.array_script.empty()) std::cout << "# --- " << plan.array_path << "\n" << plan.array_script;
    std::cout << "# --- " << plan.merge_path << "\n" << plan.merge_script << "# --- submitted with ({array}: the "
              << "array's job id)\n" << commands();
    return kExitOk;
  }
  write_slurm_scripts(plan, o);
  if (!on_path("sbatch")) {
    std::cerr << "sweep: sbatch is not on the PATH: wrote the scripts to " << o.out_dir << "/slurm; submit them "
              << "with ({array}: the first call's job id):\n" << commands();
    return kExitOk;
  }
  const SlurmSubmission sub = submit_slurm_sweep(plan);
  if (!sub.array_job.empty()) {
    std::cout << "sweep: array job " << sub.array_job << " (shards " << slurm_array_list(plan.pending)
              << ", logs in " << o.out_dir << "/shards/K/), report job " << sub.report_job
              << " (runs only if a shard fails)\n";
  }
  std::cout << "sweep: merge job " << sub.merge_job << " writes the outputs to " << o.out_dir << " (log: " << o.out_dir
            << "/slurm/merge-" << sub.merge_job << ".log)\n";
  if (!a.wait) return kExitOk;
  // NB: sbatch --wait returned: the merge job ended, or was cancelled because a shard failed.
  if (sub.merge_status == 0 && fs::exists(fs::path(o.out_dir) / "merge.json")) {
    std::cout << "sweep: merged: " << o.out_dir << "/sweep_summary.md\n";
    return kExitOk;
  }
  const SlurmSweepPlan after = plan_slurm_sweep(o);
  const std::string log = o.out_dir + "/slurm/merge-" + sub.merge_job + ".log";
  if (fs::exists(log)) {
    std::cerr << "chargenav: error: merge job " << sub.merge_job << " failed (exit status " << sub.merge_status
              << "; its log: " << log << ")";
  } else {
    std::cerr << "chargenav: error: merge job " << sub.merge_job << " was cancelled: a shard failed (report job "
              << sub.report_job << " names it in " << o.out_dir << "/slurm/report-" << sub.report_job << ".log)";
  }
  std::cerr << "; unfinished shards: " << (after.pending.empty() ? "none" : slurm_array_list(after.pending)) << "\n";
  for (const std::string& note : after.notes) std::cerr << "chargenav: " << note << "\n";
  std::cerr << "chargenav: re-run the same command to resubmit only the unfinished shards\n";
  return kExitNoPath;
}

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool check = false;
};

int run_merge_command(const MergeArgs& a) {
  if (!a.check && a.out.empty()) throw InvalidInput("merge: --out DIR is required (or --check)");
  for (const std::string& d : a.dirs) {
    std::error_code ec;
    if (!a.check && fs::exists(a.out, ec) && fs::equivalent(a.out, d, ec)) {
      throw InvalidInput("merge: --out " + a.out + " is the shard folder " + d + " (its rows would be overwritten)");
    }
  }
  const SweepMerge m = merge_sweep_shards(a.dirs);
  const std::size_t tasks = sweep_tasks(m.result.config).size();
  if (a.check) {
    std::cout << "merge: every one of the " << m.shards << " shards is finished (" << tasks << " tasks)\n";
    return kExitOk;
  }
  const std::vector<std::string> files = write_sweep_merge(m, a.dirs, a.out);
  std::cout << "merge: " << m.shards << " shards, " << tasks << " tasks (" << m.result.maps.size() << " map rows, "
            << m.result.episodes.size() << " episodes), " << fmt(m.cpu_time_s, 1) << " s CPU in the tasks; wrote "
            << files.size() << " files to " << a.out << " (summary: sweep_summary.md)\n";
  return kExitOk;
}

}  // namespace

void add_sweep_cluster_options(CLI::App& sub, SweepClusterArgs& a) {
  sub.add_option("--shard", a.shard, "Run only shard K (0-based) of N, K/N, into --out (docs/cluster.md)");
  sub.add_option("--slurm", a.slurm, "Submit as a Slurm job array of N shards and a merge job into --out");
  sub.add_option("--slurm-option", a.slurm_options, "An sbatch option for every job, e.g. --slurm-option=--time=1:00:00");
  sub.add_flag("--slurm-wait", a.wait, "With --slurm: return when the merge job has ended (sbatch --wait)");
  sub.add_flag("--dry-run", a.dry_run, "With --slurm: print the job scripts and sbatch calls, write nothing");
}

int run_sweep_cluster(const SweepConfig& cfg, const SweepOutputOptions& output, const std::string& out_dir,
                      std::optional<int> threads, const std::vector<std::string>& scenario_files,
                      const SweepClusterArgs& a) {
  if (a.shard && a.slurm) throw InvalidInput("--shard and --slurm exclude each other (the jobs set --shard)");
  if ((a.dry_run || a.wait || !a.slurm_options.empty()) && !a.slurm) {
    throw InvalidInput("--dry-run, --slurm-wait and --slurm-option need --slurm N");
  }
  if (a.shard) return run_shard(cfg, output, out_dir, scenario_files, *a.shard);
  return run_slurm(cfg, out_dir, threads, scenario_files, a, output);
}

Action add_merge_command(CLI::App& app) {
  auto a = std::make_shared<MergeArgs>();
  CLI::App* sub = app.add_subcommand(
      "merge", "Merge the shard folders of one sweep (sweep --shard / --slurm) into the outputs of an unsharded run");
  sub->add_option("shards", a->dirs, "Shard folders (each with manifest.json), every shard of the sweep once")
      ->required();
  sub->add_option("--out", a->out, "Output directory (created if missing)");
  sub->add_flag("--check", a->check, "Only check that every shard is there and finished; write nothing");
  return [a] { return run_merge_command(*a); };
}

}  // namespace chargenav::cli
