// Issue 24 item 8: a Scenario is a world (WorldSpec) and a task in it, runs named fusion
// variants ("traditional", "improved" and the file's own `variants`), and its traces
// share its world instead of copying the map.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/sim/scenario.hpp"
#include "sim/sim_json.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;

/// A scratch folder with a 10 x 5 map; scenario texts are written beside it.
class Variants : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("chargenav_variants_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "map.txt") << "# resolution: 1\n..........\n..........\n....##....\n....##....\n..........\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  Scenario load(const std::string& text) {
    const std::string path = (dir_ / "v.yaml").string();
    std::ofstream(path) << text;
    return load_scenario(path);
  }
  /// Expects a ParseError at `line` whose message contains `what`.
  void expect_error(const std::string& text, int line, const std::string& what) {
    try {
      (void)load(text);
      ADD_FAILURE() << "no error for:\n" << text;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << "expected '" << what << "' in: " << e.what();
    }
  }
  static std::string base() {
    return test::minimal_scenario_yaml() +                     // 1-6
           "overrides:\n"                                     // 7
           "  improved: {dwa: {safety_margin_m: 0.05}}\n";    // 8
  }
  fs::path dir_;
};

std::string options_text(const FusionOptions& o) { return fusion_options_json(o).dump(); }

TEST_F(Variants, WithoutTheBlockTheTwoPresetsInOrder) {
  const Scenario sc = load(base());
  ASSERT_EQ(sc.variants.size(), 2u);
  EXPECT_EQ(sc.variants[0].name, "traditional");
  EXPECT_EQ(sc.variants[1].name, "improved");
  EXPECT_EQ(sc.default_variant, "improved");
  // The lookup and the Preset shortcut are the same object.
  EXPECT_EQ(&sc.variant("improved").options, &sc.options(Preset::improved));
  EXPECT_EQ(sc.variant("improved").options.dwa.safety.safety_margin_m, 0.05);  // the file's override
  EXPECT_EQ(sc.variant("traditional").options.preset, Preset::traditional);
}

TEST_F(Variants, AVariantIsItsBaseWithTheOverridesAndItsOwnKeys) {
  const Scenario sc = load(base() +
                           "variants:\n"                                              // 9
                           "  no_prediction:\n"                                       // 10
                           "    base: improved\n"                                     // 11
                           "    dwa: {predict_moving: false}\n"                       // 12
                           "  no_prediction_slow:\n"                                  // 13
                           "    base: no_prediction\n"                                // 14
                           "    dwa: {samples: {vx: 5}}\n"                            // 15
                           "preset: no_prediction\n");
  ASSERT_EQ(sc.variants.size(), 4u);
  EXPECT_EQ(sc.variants[2].name, "no_prediction");
  EXPECT_EQ(sc.variants[3].name, "no_prediction_slow");
  EXPECT_EQ(sc.default_variant, "no_prediction");
  // Cross-check against the same options made by hand from the improved variant (with
  // the file's override): only the variant's own keys differ.
  FusionOptions expect = sc.options(Preset::improved);
  EXPECT_TRUE(expect.dwa.predict_moving);
  expect.dwa.predict_moving = false;
  EXPECT_EQ(options_text(sc.variant("no_prediction").options), options_text(expect));
  EXPECT_EQ(sc.variant("no_prediction").options.dwa.safety.safety_margin_m, 0.05);
  expect.dwa.samples.vx = 5;
  EXPECT_EQ(options_text(sc.variant("no_prediction_slow").options), options_text(expect));
  EXPECT_EQ(sc.variant("no_prediction_slow").options.preset, Preset::improved);  // the base's critic set
  // --set reaches a variant's keys like the file's others.
  ScenarioLoadOptions lo;
  lo.settings = {"variants.no_prediction.dwa.samples.wz=9"};
  const Scenario set = load_scenario((dir_ / "v.yaml").string(), lo);
  EXPECT_EQ(set.variant("no_prediction").options.dwa.samples.wz, 9);
  EXPECT_EQ(set.variant("no_prediction_slow").options.dwa.samples.wz, 9);  // its base, read first
}

TEST_F(Variants, BadVariantsNameTheFieldAndTheLine) {
  expect_error(base() + "variants:\n  fast:\n    dwa: {predict_moving: false}\n", 11,
               "field 'variants.fast.base': required: the variant it starts from (traditional, improved)");
  expect_error(base() + "variants:\n  fast: {base: quick}\n", 10,
               "field 'variants.fast.base': expected one of traditional, improved");
  expect_error(base() + "variants:\n  improved: {base: improved}\n", 10,
               "'improved' is a preset: change its options under overrides.improved");
  expect_error(base() + "variants:\n  a.b: {base: improved}\n", 10, "letters, digits, '_' and '-'");
  expect_error(base() + "variants:\n  fast: {base: improved, dwa: {bogus: 1}}\n", 10, "variants.fast.dwa.bogus");
  expect_error(base() + "variants:\n  fast: {base: improved, dwa: {samples: {vx: 0}}}\n", 10, "variants.fast.dwa");
  expect_error(base() + "variants: [fast]\n", 9, "field 'variants': expected a mapping NAME:");
  expect_error(base() + "preset: fast\n", 9, "field 'preset': expected one of traditional, improved");
}

TEST_F(Variants, AnUnknownNameListsTheKnownOnes) {
  const Scenario sc = load(base() + "variants:\n  fast: {base: traditional}\n");
  try {
    (void)sc.variant("quick");
    ADD_FAILURE() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("unknown variant 'quick': the scenario has traditional, improved, fast"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)run_episode(sc, "quick"), InvalidInput);
  Scenario broken = sc;
  broken.default_variant = "quick";
  EXPECT_THROW(broken.validate(false), InvalidInput);
  broken = sc;
  broken.variants.push_back(broken.variants.back());
  EXPECT_THROW(broken.validate(false), InvalidInput);  // two called 'fast'
}

// The shipped example (data/scenarios/paper_moving.yaml): its variant is the improved
// preset without the DWA's prediction, run and reported under its own name; the figures
// equal those of the same options run by hand.
TEST(ShippedVariant, PaperMovingImprovedNoPrediction) {
  const Scenario sc = load_scenario(test::scenario_dir() + "/paper_moving.yaml");
  const FusionVariant& v = sc.variant("improved_no_prediction");
  FusionOptions hand = sc.options(Preset::improved);
  hand.dwa.predict_moving = false;
  EXPECT_EQ(options_text(v.options), options_text(hand));
  EpisodeTrace tr;
  const EpisodeResult a = run_episode(sc, v, 4, &tr);
  const EpisodeResult b = run_episode(sc, hand, 4);
  EXPECT_EQ(a.variant, "improved_no_prediction");
  EXPECT_EQ(b.variant, "improved");  // options of one's own: their preset's name
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.cycles, b.cycles);
  EXPECT_EQ(a.travel_length_m, b.travel_length_m);
  EXPECT_EQ(a.min_clearance_m, b.min_clearance_m);
  const nlohmann::json j = trace_json(tr);
  EXPECT_EQ(j["preset"], "improved_no_prediction");
  EXPECT_EQ(j["result"]["preset"], "improved_no_prediction");
  EXPECT_EQ(j["options"]["preset"], "improved");
  EXPECT_EQ(j["options"]["dwa"]["predict_moving"], false);
  EXPECT_EQ(j["scenario"]["preset"], "improved");  // the scenario's default variant
  EXPECT_FALSE(j["scenario"].contains("options"));  // the variant run is the top-level `options`
}

// A trace refers to the scenario's world, it does not copy it: on the 0.05 m facility
// (2000 x 1200 cells) the trace's world is the scenario's own object, its map included.
TEST(WorldSharing, AFacilityTraceHoldsTheScenariosWorldNotACopy) {
  Scenario sc = load_scenario(test::scenario_dir() + "/facility/res_0.05/facility_scenario.yaml");
  ASSERT_GE(sc.world->known.width() * sc.world->known.height(), 1000000);
  sc.episode.time_limit_s = 0.5;  // a few cycles: what the trace holds is checked, not the drive
  const long owners = sc.world.use_count();
  EpisodeTrace tr;
  (void)run_episode(sc, sc.variant("improved"), sc.seed, &tr);
  ASSERT_GT(tr.steps.size(), 0u);
  EXPECT_EQ(tr.world.get(), sc.world.get());
  EXPECT_EQ(&tr.world->known, &sc.world->known);
  EXPECT_EQ(sc.world.use_count(), owners + 1);  // the trace is one more owner, nothing copied
  // A copy of the scenario shares it too, and the trace outlives the scenario.
  const Scenario copy = sc;
  EXPECT_EQ(copy.world.get(), sc.world.get());
  const WorldSpec* w = sc.world.get();
  sc = Scenario{};
  EXPECT_EQ(tr.world.get(), w);
  // What the run used is kept: its task, robot, episode options, variant and seed.
  EXPECT_EQ(tr.task.start.position(), copy.task.start.position());
  EXPECT_EQ(tr.task.goal_heading, copy.task.goal_heading);
  EXPECT_EQ(tr.robot.footprint.length_m, copy.robot.footprint.length_m);
  EXPECT_EQ(tr.episode.time_limit_s, 0.5);
  EXPECT_EQ(tr.variant, "improved");
  EXPECT_EQ(tr.seed, copy.seed);
  EXPECT_EQ(tr.scenario_name, copy.name);
  // ... and its JSON still draws the map from it.
  const nlohmann::json j = trace_json(tr);
  EXPECT_EQ(j["map"]["width"], copy.world->known.width());
  EXPECT_EQ(j["scenario"]["map_source"], copy.world->map_source);
}

TEST(WorldSharing, ChangingAWorldLeavesTheOtherOwnersAlone) {
  Scenario sc = test::small_room();
  EpisodeTrace tr;
  (void)run_episode(sc, "improved");
  (void)run_episode(sc, sc.variant("improved"), 1, &tr);
  WorldSpec walled = *sc.world;
  for (int y = 0; y < 32; ++y) walled.known.set_blocked(Cell{36, y}, true);
  sc.set_world(std::move(walled));
  EXPECT_NE(tr.world.get(), sc.world.get());
  EXPECT_FALSE(tr.world->known.blocked(Cell{36, 0}));
  EXPECT_TRUE(sc.world->known.blocked(Cell{36, 0}));
  Scenario none = sc;
  none.world = nullptr;
  EXPECT_THROW(none.validate(false), InvalidInput);
}

}  // namespace
}  // namespace chargenav
