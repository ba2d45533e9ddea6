// `chargenav sweep` end to end through the command line (apps/chargenav/cmd_sweep.cpp):
// the files it writes, and a clear error with exit code 2 for bad input.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string err;
};

/// Runs the CLI with `args`, stderr captured in a file, stdout discarded.
CliRun run_cli(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(CHARGENAV_CLI) + " " + args + " >/dev/null 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

fs::path fresh_dir() {
  const fs::path d = fs::temp_directory_path() / ("chargenav_sweep_cli_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(SweepCli, QuickSweepWritesEveryFile) {
  ASSERT_TRUE(fs::exists(CHARGENAV_CLI)) << "the chargenav CLI was not built: " << CHARGENAV_CLI;
  const fs::path dir = fresh_dir();
  const fs::path out = dir / "out";
  const CliRun r = run_cli("sweep --quick --threads 2 --maps 2 --charts min_clearance --no-svg --out " + out.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("sweep: "), std::string::npos);  // progress lines
  for (const char* f : {"sweep_maps.csv", "sweep_summary.csv", "sweep_paired.csv", "sweep_episodes.csv",
                        "sweep_summary.md", "sweep_min_clearance_vs_density.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_FALSE(fs::exists(out / "sweep_min_clearance_vs_density.svg"));
  // 2 sizes x 2 densities x 2 maps x 5 planners rows + the header.
  std::ifstream maps(out / "sweep_maps.csv");
  std::size_t lines = 0;
  for (std::string l; std::getline(maps, l);) ++lines;
  EXPECT_EQ(lines, 1u + 2u * 2u * 2u * 5u);
  fs::remove_all(dir);
}

TEST(SweepCli, AblationAddsThe21AStarVariantsAsPlannerRows) {
  const fs::path dir = fresh_dir();
  const fs::path out = dir / "out";
  const CliRun r = run_cli("sweep --sizes 8 --densities 0.2 --maps 2 --planners improved,ablation --threads 1 --no-png "
                           "--no-svg --quiet --out " + out.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream maps(out / "sweep_maps.csv");
  std::size_t lines = 0, variants = 0;
  for (std::string l; std::getline(maps, l);) {
    ++lines;
    variants += l.find(",improved need_both Ob=literal w=adaptive,") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(lines, 1u + 2u * (1u + 21u));  // 2 maps x (improved + the 21 variants)
  EXPECT_EQ(variants, 2u);
  fs::remove_all(dir);
}

/// sweep_episodes.csv without its last column (wall_time_s, the one that is not deterministic).
std::string episode_rows(const fs::path& out) {
  std::ifstream in(out / "sweep_episodes.csv");
  std::string rows;
  for (std::string l; std::getline(in, l);) rows += l.substr(0, l.rfind(',')) + "\n";
  return rows;
}

TEST(SweepCli, RealismLevelAppliesToTheScenarioEpisodes) {
  ASSERT_TRUE(fs::exists(CHARGENAV_CLI)) << "the chargenav CLI was not built: " << CHARGENAV_CLI;
  const fs::path dir = fresh_dir();
  const std::string base = "sweep --sizes 8 --densities 0.2 --maps 1 --planners improved,traditional --threads 2 "
                           "--quiet --no-png --no-svg --episodes 1 --scenario " CHARGENAV_SOURCE_DIR
                           "/data/scenarios/paper_moving.yaml";
  auto run = [&](const std::string& name, const std::string& flags) {
    const CliRun r = run_cli(base + flags + " --out " + (dir / name).string(), dir);
    EXPECT_EQ(r.code, 0) << flags << ": " << r.err;
    return episode_rows(dir / name);
  };
  const std::string none = run("none", "");
  const std::string ideal = run("ideal", " --realism ideal");
  const std::string realistic = run("realistic", " --realism realistic");
  const std::string again = run("again", " --realism realistic");
  ASSERT_NE(none.find("paper_moving,improved,0,"), std::string::npos) << none;
  EXPECT_EQ(ideal, none);             // ideal is the default world, bit for bit
  EXPECT_NE(realistic, ideal);        // the lidar, the noise, the latency and the slip change the episodes
  EXPECT_EQ(realistic, again);        // and the same seeds give the same episodes
  fs::remove_all(dir);
}

TEST(SweepCli, BadInputIsAClearErrorWithExitCode2) {
  ASSERT_TRUE(fs::exists(CHARGENAV_CLI)) << "the chargenav CLI was not built: " << CHARGENAV_CLI;
  const fs::path dir = fresh_dir();
  const std::string out = " --out " + (dir / "out").string();
  struct Case {
    const char* args;
    const char* needle;
  };
  const Case cases[] = {{"sweep --quick --densities 0.95", "sweep.densities: expected obstacle shares in [0, 0.9), got 0.95"},
                        {"sweep --quick --densities 0.1,x", "not a finite number"},
                        {"sweep --quick --sizes ,", "empty item"},
                        {"sweep --quick --maps 0", "--maps must be >= 1"},
                        {"sweep --quick --threads 0", "--threads must be >= 1"},
                        {"sweep --quick --planners improved,astar", "astar"},
                        {"sweep --quick --episodes 3", "needs at least one --scenario"},
                        {"sweep --quick --scenario /nonexistent.yaml", "nonexistent.yaml"},
                        {"sweep --quick --realism perfect", "--realism"},
                        {"sweep --quick --realism realistic", "--realism needs at least one --scenario"}};
  std::ofstream(dir / "a_file") << "x";
  {
    const CliRun r = run_cli("sweep --quick --out " + (dir / "a_file").string(), dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("not a directory"), std::string::npos) << r.err;
  }
  for (const Case& c : cases) {
    const CliRun r = run_cli(std::string(c.args) + out, dir);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "sweep_maps.csv")) << c.args;  // nothing written
  }
  fs::remove_all(dir);
}

}  // namespace
