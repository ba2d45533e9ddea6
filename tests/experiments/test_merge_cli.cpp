// `chargenav sweep --shard`, `chargenav merge` and `chargenav sweep --slurm` through the
// command line (apps/chargenav/cmd_merge.cpp): the merge refuses what is not one whole
// sweep with exit code 2 and a clear message; --dry-run prints the job scripts and
// writes nothing; with an `sbatch` on the PATH (here a stand-in that records its
// calls) the array, the report and the merge job are submitted with their dependencies.
// tests/slurm/slurm_test.sh runs the same against a real single-node Slurm.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliRun run_cli(const std::string& args, const fs::path& dir, const std::string& env = "") {
  const std::string cmd = env + " " + std::string(CHARGENAV_CLI) + " " + args + " >" + (dir / "stdout.txt").string() +
                          " 2>" + (dir / "stderr.txt").string();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read(dir / "stdout.txt");
  r.err = read(dir / "stderr.txt");
  return r;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("chargenav_merge_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kSweep = "sweep --sizes 8 --densities 0.2 --maps 3 --planners traditional,improved --threads 1 "
                           "--quiet --no-png --no-svg";

TEST(MergeCli, MergesShardsAndRefusesWhatIsNotOneWholeSweepWithExitCode2) {
  ASSERT_TRUE(fs::exists(CHARGENAV_CLI)) << "the chargenav CLI was not built: " << CHARGENAV_CLI;
  const fs::path d = fresh_dir("refuse");
  for (int k = 0; k < 3; ++k) {
    const CliRun r = run_cli(kSweep + " --shard " + std::to_string(k) + "/3 --out " + (d / std::to_string(k)).string(), d);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("shard " + std::to_string(k) + " of 3"), std::string::npos) << r.out;
  }
  ASSERT_EQ(run_cli(kSweep + " --seed 2 --shard 2/3 --out " + (d / "other").string(), d).code, 0);
  const std::string s0 = (d / "0").string(), s1 = (d / "1").string(), s2 = (d / "2").string();
  {
    const CliRun r = run_cli("merge " + s0 + " " + s1 + " " + s2 + " --out " + (d / "merged").string(), d);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(d / "merged" / "sweep_summary.md"));
    EXPECT_EQ(run_cli("merge --check " + s0 + " " + s1 + " " + s2, d).code, 0);
  }
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {s0 + " " + s1 + " " + (d / "other").string(), "two different sweeps"},
      {s0 + " " + s2, "shard(s) 1 of 3 are missing"},
      {s0 + " " + s1 + " " + s2 + " " + s1, "shard 1 of 3 is given twice"},
      {s0 + " " + s1 + " " + (d / "nothing").string(), "no shard manifest"},
  };
  for (const Case& c : cases) {
    const CliRun r = run_cli("merge " + c.args + " --out " + (d / "refused").string(), d);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("chargenav: error: merge: ", 0), 0u) << r.err;  // one clear line
    EXPECT_FALSE(fs::exists(d / "refused")) << "nothing is written";
  }
  EXPECT_EQ(run_cli("merge " + s0, d).code, 2);  // neither --out nor --check
  const CliRun into_shard = run_cli("merge " + s0 + " " + s1 + " " + s2 + " --out " + s1, d);
  EXPECT_EQ(into_shard.code, 2);
  EXPECT_NE(into_shard.err.find("is the shard folder"), std::string::npos) << into_shard.err;
  EXPECT_EQ(run_cli(kSweep + " --shard 3/3 --out " + (d / "x").string(), d).code, 2);
  EXPECT_EQ(run_cli(kSweep + " --shard 0/2 --slurm 2 --out " + (d / "x").string(), d).code, 2);
  EXPECT_EQ(run_cli(kSweep + " --dry-run --out " + (d / "x").string(), d).code, 2);
  fs::remove_all(d);
}

TEST(MergeCli, SlurmDryRunPrintsTheJobsAndWritesNothing) {
  const fs::path d = fresh_dir("dry");
  const CliRun r = run_cli(kSweep + " --slurm 4 --slurm-option=--time=0:10:00 --dry-run --out " + (d / "study").string(), d);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* needle : {"#SBATCH --array=0-3", "#SBATCH --time=0:10:00", "--shard \"${SLURM_ARRAY_TASK_ID}/4\"",
                             "--dependency=afterok:{array}", "--dependency=afternotok:{array}", "merge.sbatch"}) {
    EXPECT_NE(r.out.find(needle), std::string::npos) << needle << "\n" << r.out;
  }
  EXPECT_EQ(r.out.find("--dry-run"), std::string::npos) << "the jobs must not get --dry-run";
  EXPECT_FALSE(fs::exists(d / "study"));
  fs::remove_all(d);
}

TEST(MergeCli, SlurmSubmitsTheArrayTheReportAndTheMergeJobWithTheirDependencies) {
  const fs::path d = fresh_dir("submit");
  // A stand-in sbatch: records its arguments and prints the next job id, as --parsable does.
  const fs::path bin = d / "bin";
  fs::create_directories(bin);
  {
    std::ofstream s(bin / "sbatch");
    s << "#!/bin/sh\nn=$(cat " << (d / "n").string() << " 2>/dev/null || echo 100)\nn=$((n + 1))\necho $n > "
      << (d / "n").string() << "\necho \"$*\" >> " << (d / "calls").string() << "\necho \"$n;cluster\"\n";
  }
  ::chmod((bin / "sbatch").c_str(), 0755);
  const std::string env = "PATH=" + bin.string() + ":$PATH";
  const fs::path study = d / "study";
  CliRun r = run_cli(kSweep + " --slurm 3 --out " + study.string(), d, env);
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream calls(read(d / "calls"));
  std::string array, report, merge;
  std::getline(calls, array);
  std::getline(calls, report);
  std::getline(calls, merge);
  EXPECT_EQ(array, "--parsable " + (study / "slurm" / "sweep.sbatch").string());
  EXPECT_NE(report.find("--dependency=afternotok:101 "), std::string::npos) << report;
  EXPECT_NE(report.find("merge.sbatch --check"), std::string::npos) << report;
  EXPECT_NE(merge.find("--dependency=afterok:101 "), std::string::npos) << merge;
  EXPECT_NE(r.out.find("array job 101"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("merge job 103"), std::string::npos) << r.out;
  EXPECT_NE(read(study / "slurm" / "sweep.sbatch").find("#SBATCH --array=0-2"), std::string::npos);
  // The array's shards run as the jobs would; the next submission only merges.
  for (int k = 0; k < 3; ++k) {
    const CliRun s = run_cli(kSweep + " --shard " + std::to_string(k) + "/3 --out " +
                             (study / "shards" / std::to_string(k)).string(), d);
    ASSERT_EQ(s.code, 0) << s.err;
  }
  fs::remove(d / "calls");
  r = run_cli(kSweep + " --slurm 3 --out " + study.string(), d, env);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("3 of 3 shards finished before"), std::string::npos) << r.err;
  EXPECT_EQ(read(d / "calls"), "--parsable " + (study / "slurm" / "merge.sbatch").string() + "\n");
  // A changed command with the same --out is refused rather than mixed with the old shards.
  r = run_cli(kSweep + " --seed 5 --slurm 3 --out " + study.string(), d, env);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("another sweep"), std::string::npos) << r.err;
  fs::remove_all(d);
}

}  // namespace
