/// `chargenav viewer TRACE.json OUT.html` (docs/viewer.md, "From a trace file"): the
/// viewer of a trace written earlier by `simulate --trace` is the page `simulate
/// --viewer` writes in the same run, and a missing, malformed or incomplete trace is
/// an error naming the file (and the line or the key), exit 2, with OUT.html untouched.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace chargenav::test {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kScenario = "data/scenarios/paper_moving.yaml";

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

/// The files in `dir` (a failed write must leave no temporary file beside the target).
std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(CliViewer, TraceFileGivesThePageSimulateWrites) {
  TempDir d;
  const fs::path trace = d.path / "t.json", direct = d.path / "direct.html", later = d.path / "later.html";
  const CliRun sim = run_cli("simulate " + kScenario + " --trace " + q(trace) + " --viewer " + q(direct));
  ASSERT_EQ(sim.code, 0) << sim.err;
  const CliRun r = run_cli("viewer " + q(trace) + " " + q(later));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(later.string()), std::string::npos) << r.out;
  const std::string page = read_all(later);
  ASSERT_FALSE(page.empty());
  // The same trace, so the same page as simulate's own --viewer (one episode, one trace).
  EXPECT_EQ(page, read_all(direct));
  // And options reach the page: the title is in its <title>.
  const fs::path titled = d.path / "titled.html";
  const CliRun t = run_cli("viewer " + q(trace) + " " + q(titled) + " --title 'Episode 7 of the depot' --step 5 --quiet");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(t.out.empty()) << t.out;
  EXPECT_NE(read_all(titled).find("<title>Episode 7 of the depot</title>"), std::string::npos);
  EXPECT_NE(read_all(titled), page);
}

TEST(CliViewer, BadTracesNameTheFileAndLeaveTheOutputAlone) {
  TempDir d;
  const fs::path trace = d.path / "t.json";
  ASSERT_EQ(run_cli("simulate " + kScenario + " --trace " + q(trace)).code, 0);
  json good = json::parse(read_all(trace));
  json no_pose = good;
  no_pose["steps"][2].erase("pose");
  json short_row = good;
  short_row["map"]["rows"][1] = "..";
  const fs::path out = d.path / "out.html";
  struct Case {
    std::string name;
    std::string text;  // empty: the file does not exist
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"missing.json", "", "missing.json: cannot open file: No such file or directory"},
      {"empty.json", "  \n", "empty.json: empty file"},
      {"syntax.json", "{\n  \"map\": {\n    \"width\": 3,,\n", "syntax.json:3: not JSON"},
      {"array.json", "[1, 2]", "array.json: trace"},
      {"no_pose.json", no_pose.dump(1), "no_pose.json: trace.steps[2].pose: required key is missing"},
      {"short_row.json", short_row.dump(), "short_row.json: trace.map.rows[1]: expected"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path in = d.path / c.name;
    if (!c.text.empty()) std::ofstream(in, std::ios::binary) << c.text;
    { std::ofstream(out, std::ios::binary) << "old"; }
    const std::size_t before = entries(d.path);
    const CliRun r = run_cli("viewer " + q(in) + " " + q(out));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(read_all(out), "old") << "a failed run replaced the output";
    EXPECT_EQ(entries(d.path), before) << "a failed run left a file behind";
  }
  // A folder given as the trace: named, refused before it is read.
  {
    const fs::path dir = d.path / "a_folder.json";
    fs::create_directory(dir);
    { std::ofstream(out, std::ios::binary) << "old"; }
    const CliRun r = run_cli("viewer " + q(dir) + " " + q(out));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("a_folder.json: cannot open file: it is a directory"), std::string::npos) << r.err;
    EXPECT_EQ(read_all(out), "old");
    fs::remove(dir);
  }
  // An output folder that does not exist: named, nothing written.
  const CliRun r = run_cli("viewer " + q(trace) + " " + q(d.path / "no" / "v.html"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path / "no"));
  // A bad option: named.
  const CliRun s = run_cli("viewer " + q(trace) + " " + q(out) + " --speed 20");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("speed"), std::string::npos) << s.err;
  EXPECT_EQ(read_all(out), "old");
}

}  // namespace
}  // namespace chargenav::test
