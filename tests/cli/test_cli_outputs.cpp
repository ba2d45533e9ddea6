/// Every file the CLI writes goes through core/atomic_file.hpp: a write that fails
/// (an unwritable folder, a full disk) is a clear error naming the file, a non-zero
/// exit, and leaves nothing that looks valid.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_runner.hpp"

namespace chargenav::test {
namespace {

namespace fs = std::filesystem;

const std::string kMap = "data/maps/paper_20x20.txt";

void expect_write_failure(const CliRun& r, const std::string& path, const std::string& reason) {
  EXPECT_NE(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
}

TEST(CliOutputs, FigureToAFullDiskOrAnUnwritableFolderFails) {
  if (!fs::exists(CHARGENAV_SOURCE_DIR "/" + kMap)) GTEST_SKIP() << kMap;
  const std::string plan = "plan " + kMap + " --json --figure ";
  expect_write_failure(run_cli(plan + "/nonexistent-chargenav-folder/f.png"), "/nonexistent-chargenav-folder/f.png",
                       "does not exist");
  if (fs::exists("/dev/full")) {
    // A figure must end in .png or .svg: write through a symlink named .png.
    TempDir d;
    const fs::path link = d.path / "full.png";
    fs::create_symlink("/dev/full", link);
    expect_write_failure(run_cli(plan + "'" + link.string() + "'"), link.string(), "No space left on device");
    EXPECT_TRUE(fs::is_character_file("/dev/full"));
  }
  if (fs::is_directory("/sys")) {
    expect_write_failure(run_cli(plan + "/sys/chargenav.png"), "/sys/chargenav.png", "Permission denied");
    EXPECT_FALSE(fs::exists("/sys/chargenav.png"));
  }
}

TEST(CliOutputs, TraceViewerAndFacilityFailCleanly) {
  const std::string scen = "data/scenarios/paper_moving.yaml";
  if (fs::exists(CHARGENAV_SOURCE_DIR "/" + scen) && fs::exists("/dev/full")) {
    TempDir d;
    const fs::path link = d.path / "full.json";
    fs::create_symlink("/dev/full", link);
    expect_write_failure(run_cli("simulate " + scen + " --trace '" + link.string() + "'"), link.string(),
                         "No space left on device");
    const fs::path vlink = d.path / "full.html";
    fs::create_symlink("/dev/full", vlink);
    expect_write_failure(run_cli("simulate " + scen + " --viewer '" + vlink.string() + "'"), vlink.string(),
                         "No space left on device");
  }
  if (fs::is_directory("/sys")) {
    const CliRun r = run_cli("facility --out /sys --resolution 0.2");
    EXPECT_NE(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("/sys"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists("/sys/facility.yaml"));
    EXPECT_FALSE(fs::exists("/sys/facility.pgm"));
  }
}

}  // namespace
}  // namespace chargenav::test
