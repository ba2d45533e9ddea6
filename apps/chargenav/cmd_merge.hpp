#pragma once
/// The cluster side of `chargenav sweep` (--shard K/N, --slurm N) and the `merge`
/// subcommand (cmd_merge.cpp; docs/cluster.md). The logic lives in the library
/// (experiments/sweep_shard.hpp, experiments/sweep_slurm.hpp).
#include <optional>
#include <string>
#include <vector>

#include "chargenav/experiments/sweep.hpp"
#include "chargenav/experiments/sweep_report.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

struct SweepClusterArgs {
  std::optional<std::string> shard;        ///< --shard K/N
  std::optional<int> slurm;                ///< --slurm N
  std::vector<std::string> slurm_options;  ///< --slurm-option OPT (repeatable)
  bool dry_run = false;                    ///< --dry-run: print the Slurm scripts
  bool wait = false;                       ///< --slurm-wait: sbatch --wait on the merge job
  /// Any of the cluster options given (the sweep is then run_sweep_cluster's).
  bool given() const { return shard || slurm || dry_run || wait || !slurm_options.empty(); }
};

/// Adds --shard, --slurm, --slurm-option, --slurm-wait and --dry-run to `sweep`.
void add_sweep_cluster_options(CLI::App& sub, SweepClusterArgs& a);

/// Runs shard K/N into `out_dir`, or writes and submits the Slurm job array; `threads`
/// is --threads when given, `scenario_files` the --scenario files (their bytes enter
/// the sweep's digest). Returns the exit code.
int run_sweep_cluster(const SweepConfig& cfg, const SweepOutputOptions& output, const std::string& out_dir,
                      std::optional<int> threads, const std::vector<std::string>& scenario_files,
                      const SweepClusterArgs& a);

Action add_merge_command(CLI::App& app);

}  // namespace chargenav::cli
