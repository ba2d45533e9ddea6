/// A sweep as a Slurm job array (include/chargenav/experiments/sweep_slurm.hpp; docs/cluster.md).
#include "chargenav/experiments/sweep_slurm.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/experiments/sweep_shard.hpp"

namespace chargenav {

namespace {

namespace fs = std::filesystem;

std::string join(const fs::path& a, const std::string& b) { return (a / b).string(); }

/// The header lines every job shares: working directory and the user's options.
std::string common_header(const SlurmSweepOptions& o) {
  std::string s = "#SBATCH --chdir=" + o.workdir + "\n";
  for (const std::string& opt : o.sbatch_options) s += "#SBATCH " + opt + "\n";
  return s;
}

std::string array_script(const SlurmSweepOptions& o, const std::vector<int>& pending) {
  const std::string shards = join(o.out_dir, "shards");
  std::string s = "#!/bin/bash\n";
  s += "# chargenav sweep as a Slurm job array: array task K runs shard K of " + std::to_string(o.shards) +
       " (docs/cluster.md).\n# Written by `chargenav sweep ... --slurm " + std::to_string(o.shards) +
       "`; re-running that command resubmits only the unfinished shards.\n";
  s += "#SBATCH --job-name=chargenav-sweep\n";
  s += "#SBATCH --array=" + slurm_array_list(pending) + "\n";
  s += "#SBATCH --output=" + shards + "/%a/slurm-%A_%a.log\n";
  if (o.threads > 0) s += "#SBATCH --cpus-per-task=" + std::to_string(o.threads) + "\n";
  s += common_header(o);
  s += "set -eu\n";
  s += "exec " + shell_quote(o.executable) + " sweep";
  for (const std::string& a : o.sweep_args) s += " " + shell_quote(a);
  s += " --shard \"${SLURM_ARRAY_TASK_ID}/" + std::to_string(o.shards) + "\"";
  s += o.threads > 0 ? " --threads " + std::to_string(o.threads) : std::string(" --threads \"${SLURM_CPUS_PER_TASK:-1}\"");
  s += " --out " + shell_quote(shards) + "/\"${SLURM_ARRAY_TASK_ID}\"\n";
  return s;
}

std::string merge_script(const SlurmSweepOptions& o) {
  std::string s = "#!/bin/bash\n";
  s += "# chargenav sweep: merges the " + std::to_string(o.shards) +
       " shards once every array task succeeded (afterok); submitted with --check after a\n"
       "# failed one (afternotok), it names the unfinished shards and their logs (docs/cluster.md).\n";
  s += "#SBATCH --job-name=chargenav-merge\n";
  s += "#SBATCH --output=" + join(o.out_dir, "slurm") + "/merge-%j.log\n";
  s += "#SBATCH --kill-on-invalid-dep=yes\n";
  s += common_header(o);
  s += "set -eu\n";
  s += "exec " + shell_quote(o.executable) + " merge \"$@\" --out " + shell_quote(o.out_dir) + " " +
       shell_quote(join(o.out_dir, "shards")) + "/{0.." + std::to_string(o.shards - 1) + "}\n";
  return s;
}

/// Runs `args` (no shell involved in their meaning: each is quoted) and returns its stdout.
std::string run_capture(const std::vector<std::string>& args, int& status) {
  std::string cmd;
  for (const std::string& a : args) cmd += (cmd.empty() ? "" : " ") + shell_quote(a);
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) throw InvalidInput("cannot run " + cmd);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int st = ::pclose(p);
  status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  return out;
}

/// "123" of sbatch --parsable's "123" or "123;cluster".
std::string job_id(const std::string& out) {
  std::string id = out.substr(0, out.find_first_of(";\r\n"));
  return id;
}

}  // namespace

std::string shell_quote(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=,:%+@") ==
                        std::string::npos) {
    return w;
  }
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurm_array_list(const std::vector<int>& idx) {
  std::string s;
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j + 1 < idx.size() && idx[j + 1] == idx[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(idx[i]) + (j > i ? "-" + std::to_string(idx[j]) : std::string());
    i = j + 1;
  }
  return s;
}

SlurmSweepPlan plan_slurm_sweep(const SlurmSweepOptions& o) {
  if (o.shards < 1) throw InvalidInput("--slurm must be >= 1 array tasks, got " + std::to_string(o.shards));
  for (const std::string& opt : o.sbatch_options) {
    if (opt.size() < 2 || opt[0] != '-' || opt.find_first_of("\n\r") != std::string::npos) {
      throw InvalidInput("--slurm-option '" + opt + "': expected one sbatch option such as --partition=short");
    }
  }
  SlurmSweepPlan plan;
  const fs::path slurm = fs::path(o.out_dir) / "slurm";
  plan.array_path = (slurm / "sweep.sbatch").string();
  plan.merge_path = (slurm / "merge.sbatch").string();
  // 1. Which shards are finished (a done manifest of this very sweep).
  for (int k = 0; k < o.shards; ++k) {
    const std::string dir = (fs::path(o.out_dir) / "shards" / std::to_string(k)).string();
    const std::vector<std::string> logs = shard_logs(dir);
    const std::string log = logs.empty() ? std::string() : "; its log: " + logs.front();
    std::error_code ec;
    if (!fs::exists(fs::path(dir) / "manifest.json", ec)) {
      if (!logs.empty()) plan.notes.push_back("shard " + std::to_string(k) + " did not finish" + log);
      plan.pending.push_back(k);
      continue;
    }
    SweepShardManifest m;
    try {
      m = read_sweep_shard_manifest(dir);
    } catch (const ParseError& e) {
      plan.notes.push_back("shard " + std::to_string(k) + ": " + e.what() + log);
      plan.pending.push_back(k);
      continue;
    }
    if (!m.done) {
      plan.notes.push_back("shard " + std::to_string(k) + " did not finish" + log);
      plan.pending.push_back(k);
    } else if (m.digest != o.digest || m.shards != o.shards) {
      throw InvalidInput(dir + " holds a finished shard of another sweep (digest " + m.digest + ", " +
                         std::to_string(m.shards) + " shards; this one: digest " + o.digest + ", " +
                         std::to_string(o.shards) + " shards): use another --out or remove " +
                         (fs::path(o.out_dir) / "shards").string());
    } else {
      plan.finished.push_back(k);
    }
  }
  // 2. The scripts and the calls.
  if (!plan.pending.empty()) plan.array_script = array_script(o, plan.pending);
  plan.merge_script = merge_script(o);
  std::vector<std::string> merge = {"sbatch", "--parsable"};
  if (o.wait) merge.push_back("--wait");
  if (!plan.pending.empty()) {
    plan.commands.push_back({"sbatch", "--parsable", plan.array_path});
    plan.commands.push_back({"sbatch", "--parsable", "--job-name=chargenav-report",
                             "--output=" + (slurm / "report-%j.log").string(), "--dependency=afternotok:{array}",
                             plan.merge_path, "--check"});
    merge.push_back("--dependency=afterok:{array}");
  }
  merge.push_back(plan.merge_path);
  plan.commands.push_back(merge);
  return plan;
}

void write_slurm_scripts(const SlurmSweepPlan& plan, const SlurmSweepOptions& o) {
  std::error_code ec;
  const fs::path slurm = fs::path(o.out_dir) / "slurm";
  fs::create_directories(slurm, ec);
  if (!fs::is_directory(slurm)) throw ParseError(slurm.string(), 0, "cannot create the folder: " + ec.message());
  for (int k : plan.pending) {
    const fs::path d = fs::path(o.out_dir) / "shards" / std::to_string(k);
    fs::create_directories(d, ec);
    if (!fs::is_directory(d)) throw ParseError(d.string(), 0, "cannot create the shard folder: " + ec.message());
  }
  fs::remove(fs::path(o.out_dir) / "merge.json", ec);
  for (const auto& [path, text] : {std::pair{plan.array_path, plan.array_script}, {plan.merge_path, plan.merge_script}}) {
    if (text.empty()) continue;
    write_file_atomic(path, text);
    if (::chmod(path.c_str(), 0755) != 0) throw ParseError(path, 0, "cannot make the script executable");
  }
}

SlurmSubmission submit_slurm_sweep(const SlurmSweepPlan& plan) {
  SlurmSubmission sub;
  for (std::size_t c = 0; c < plan.commands.size(); ++c) {
    std::vector<std::string> args = plan.commands[c];
    for (std::string& a : args) {
      const auto at = a.find("{array}");
      if (at != std::string::npos) a.replace(at, 7, sub.array_job);
    }
    int status = 0;
    const std::string id = job_id(run_capture(args, status));
    const bool is_merge = c + 1 == plan.commands.size();
    const bool waited = is_merge && std::find(args.begin(), args.end(), "--wait") != args.end();
    if ((status != 0 && !waited) || id.empty()) {
      std::string cmd;
      for (const std::string& a : args) cmd += " " + shell_quote(a);
      throw InvalidInput("sbatch failed (exit status " + std::to_string(status) + "):" + cmd);
    }
    if (is_merge) {
      sub.merge_job = id;
      sub.merge_status = status;
    } else if (c == 0) {
      sub.array_job = id;
    } else {
      sub.report_job = id;
    }
  }
  return sub;
}

bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::istringstream in(path);
  for (std::string dir; std::getline(in, dir, ':');) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p)) return true;
  }
  return false;
}

std::vector<std::string> sweep_job_arguments(const std::vector<std::string>& argv, bool and_quiet) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < argv.size() && argv[i] != "sweep") ++i;
  const std::vector<std::string> valued = {"--out", "--shard", "--threads", "--slurm", "--slurm-option"};
  for (++i; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--dry-run" || a == "--slurm-wait" || (and_quiet && a == "--quiet")) continue;
    bool drop = false;
    for (const std::string& v : valued) {
      if (a == v) {
        ++i;  // and its value
        drop = true;
      } else if (a.rfind(v + "=", 0) == 0) {
        drop = true;
      }
    }
    if (!drop) out.push_back(a);
  }
  return out;
}

std::vector<std::string> own_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> out;
  for (std::string a; std::getline(in, a, '\0');) out.push_back(a);
  return out;
}

std::string own_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InvalidInput("cannot find this program's path (/proc/self/exe): " + ec.message());
  return p.string();
}

}  // namespace chargenav
