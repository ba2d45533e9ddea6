// Issue 24 item 5: a declared option's old name (OptionSpec::alias) is read by the
// scenario loader and `--set` exactly like its name; both in one file is an error naming
// both at the line; a `--set` under either spelling overrides the file's key under the other.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/sim/scenario.hpp"
#include "sim/sim_json.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;

class Aliases : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("chargenav_aliases_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "map.txt") << "# resolution: 1\n..........\n..........\n....##....\n....##....\n..........\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// The scenario of base() with `root` keys and the improved override block `improved`.
  Scenario load(const std::string& root, const std::string& improved, const std::vector<std::string>& settings = {}) {
    const std::string path = (dir_ / "a.yaml").string();
    std::ofstream(path) << "map: map.txt\n"
                           "start: {x: 0.5, y: 0.5}\n"
                           "goal: {x: 9.5, y: 4.5}\n"
                           "robot:\n"
                           "  kind: mecanum\n"
                           "  footprint: {shape: circle, radius_m: 0.3}\n"
                        << root << "overrides:\n  improved: " << improved << "\n";
    ScenarioLoadOptions lo;
    lo.settings = settings;
    return load_scenario(path, lo);
  }
  static std::string text(const Scenario& sc) { return fusion_options_json(sc.options(Preset::improved)).dump(); }

  fs::path dir_;
};

TEST_F(Aliases, TheLoaderReadsTheOldAndTheNewNamesAlike) {
  const Scenario old_names = load("stuck: {time_s: 7}\nrealism: {slip: {scale_vx: 0.9}}\n",
                                  "{dwa: {weights: {alpha: 0.3}, horizon_s: 2.5}, "
                                  "fusion: {inflation_radius_m: 0.4, key_turn_deg: 20}, "
                                  "global: {improved: {ob_radius_m: 1.5}}}");
  const Scenario new_names = load("stuck_time_s: 7\nrealism: {slip_scale_vx: 0.9}\n",
                                  "{dwa: {critics: {head: {weight: 0.3}}, rollout: {horizon_s: 2.5}}, "
                                  "fusion: {inflation: {radius_m: 0.4}, key_points: {turn_deg: 20}}, "
                                  "global: {improved: {ob: {truncation_radius_m: 1.5}}}}");
  const FusionOptions& o = new_names.options(Preset::improved);
  EXPECT_EQ(o.dwa.critics.head.weight, 0.3);
  EXPECT_EQ(o.dwa.rollout.horizon_s, 2.5);
  EXPECT_EQ(o.inflation.radius_m, 0.4);
  EXPECT_EQ(o.key_points.turn_deg, 20.0);
  EXPECT_EQ(o.search.improved.ob.truncation_radius_m, 1.5);
  EXPECT_EQ(new_names.episode.stuck_time_s, 7.0);
  EXPECT_EQ(new_names.episode.realism.slip_scale_vx, 0.9);
  EXPECT_EQ(text(old_names), text(new_names));
  EXPECT_EQ(old_names.episode.stuck_time_s, 7.0);
  EXPECT_EQ(old_names.episode.realism.slip_scale_vx, 0.9);
  // The writers write the new names only.
  const std::string written = text(old_names);
  EXPECT_NE(written.find("\"critics\""), std::string::npos) << written;
  EXPECT_EQ(written.find("\"weights\""), std::string::npos) << written;
  EXPECT_EQ(written.find("inflation_radius_m"), std::string::npos) << written;
}

TEST_F(Aliases, BothSpellingsInOneFileAreAnErrorNamingBothAtTheLine) {
  try {
    (void)load("", "{dwa: {horizon_s: 2.5, rollout: {horizon_s: 2.0}}}");
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.line(), 8) << what;
    EXPECT_NE(what.find("overrides.improved.dwa.horizon_s"), std::string::npos) << what;
    EXPECT_NE(what.find("overrides.improved.dwa.rollout.horizon_s"), std::string::npos) << what;
  }
}

TEST_F(Aliases, SetAcceptsBothSpellingsAndOverridesTheFileUnderEither) {
  const std::string file_old = "{dwa: {weights: {alpha: 0.3}}}", file_new = "{dwa: {critics: {head: {weight: 0.3}}}}";
  for (const std::string& file : {file_old, file_new})
    for (const char* set : {"overrides.improved.dwa.weights.alpha=0.7", "overrides.improved.dwa.critics.head.weight=0.7"}) {
      const Scenario sc = load("", file, {set});
      EXPECT_EQ(sc.options(Preset::improved).dwa.critics.head.weight, 0.7) << file << " --set " << set;
    }
  EXPECT_EQ(load("", "{}", {"stuck.time_s=9"}).episode.stuck_time_s, 9.0);
  EXPECT_EQ(load("", "{}", {"stuck_time_s=9"}).episode.stuck_time_s, 9.0);
}

}  // namespace
}  // namespace chargenav
