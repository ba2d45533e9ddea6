#pragma once
/// A sweep as a Slurm job array (docs/cluster.md): one array task per shard
/// (`chargenav sweep ... --shard $SLURM_ARRAY_TASK_ID/N`), a merge job that depends on
/// the array (`--dependency=afterok`), and a report job that runs only when a shard
/// failed (`--dependency=afternotok`) and names it with its log. Everything waits
/// through Slurm's own mechanisms (dependencies, `sbatch --wait`); nothing here polls.
///
/// Folder layout under the sweep's --out OUT:
///   OUT/shards/K/        shard K: rows, manifest.json, slurm-<array>_<K>.log
///   OUT/slurm/           sweep.sbatch (the array), merge.sbatch, merge-<id>.log, report-<id>.log
///   OUT/                 the merged outputs (write_sweep_outputs) and merge.json
#include <string>
#include <vector>

namespace chargenav {

struct SlurmSweepOptions {
  int shards = 0;                           ///< array tasks, >= 1
  std::vector<std::string> sbatch_options;  ///< extra `#SBATCH` lines of every job, e.g. "--partition=short"
  std::string out_dir;                      ///< the sweep's --out (made absolute)
  std::string executable;                   ///< the chargenav binary the jobs run (absolute)
  /// The sweep's arguments without --out, --shard, --threads and the --slurm ones
  /// (sweep_job_arguments); each job adds its own.
  std::vector<std::string> sweep_args;
  int threads = 0;           ///< threads per shard (--cpus-per-task); 0: $SLURM_CPUS_PER_TASK, else 1
  std::string workdir;       ///< the jobs' working directory (relative paths of the arguments)
  std::string digest;        ///< sweep_digest(): a finished shard with it is not run again
  bool wait = false;         ///< `sbatch --wait` on the merge job (the call returns when it has ended)
};

struct SlurmSweepPlan {
  std::vector<int> finished;       ///< shards whose folder has a finished manifest of this sweep
  std::vector<int> pending;        ///< the array's indices: every other shard
  std::vector<std::string> notes;  ///< e.g. "shard 2 did not finish before; its log: ..."
  std::string array_path, merge_path;      ///< OUT/slurm/sweep.sbatch, OUT/slurm/merge.sbatch
  std::string array_script, merge_script;  ///< their text (no array script when nothing is pending)
  /// The sbatch calls in order, each an argument list; "{array}" stands for the
  /// array's job id: the array (if any), the report job (if any), the merge job.
  std::vector<std::vector<std::string>> commands;
};

/// "0-3", "1,3,5-7": Slurm's --array list of ascending indices.
std::string slurm_array_list(const std::vector<int>& indices);

/// Looks at OUT/shards/K for every K and builds the scripts and the sbatch calls.
/// Throws InvalidInput when shards < 1, an sbatch option is not one `--name[=value]`
/// word, or a shard folder holds a finished shard of another sweep (another digest or
/// shard count: the same --out for a changed command).
SlurmSweepPlan plan_slurm_sweep(const SlurmSweepOptions& opt);

/// Creates OUT/slurm and every pending shard folder (Slurm does not create the folder
/// of an --output file) and writes the scripts (atomically, mode 0755). Removes a stale
/// OUT/merge.json, so that only this submission's merge can leave one.
void write_slurm_scripts(const SlurmSweepPlan& plan, const SlurmSweepOptions& opt);

struct SlurmSubmission {
  std::string array_job, report_job, merge_job;  ///< job ids ("" when not submitted)
  int merge_status = 0;  ///< exit status of the merge's sbatch (with wait: of the job; 0 also when cancelled)
};

/// Runs the plan's sbatch calls (`--parsable`). Throws InvalidInput naming the call
/// and its exit status when sbatch fails.
SlurmSubmission submit_slurm_sweep(const SlurmSweepPlan& plan);

/// Whether `name` is an executable file in a folder of $PATH.
bool on_path(const std::string& name);

/// The arguments after the subcommand `sweep` of `argv`, without the options a
/// shard or a job sets itself: --out, --shard, --threads, --slurm, --slurm-option
/// (each `--x V` or `--x=V`), --dry-run and --slurm-wait; `and_quiet` also drops
/// --quiet (for the digest: progress does not change a result).
std::vector<std::string> sweep_job_arguments(const std::vector<std::string>& argv, bool and_quiet = false);

/// This process's command line (/proc/self/cmdline) and executable (/proc/self/exe).
std::vector<std::string> own_command_line();
std::string own_executable();

/// `word` quoted for a POSIX shell ('...' unless it is plain).
std::string shell_quote(const std::string& word);

}  // namespace chargenav
