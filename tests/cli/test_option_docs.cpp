// docs/cli.md and docs/scenarios.md hold the tables of the declared options
// (core/options.hpp, options_markdown), each between
//     <!-- declared-options: NAME -->
//     ...the table...
//     <!-- /declared-options -->
// This test makes every table again from the declarations and compares, so the docs
// cannot drift from the code (every option with its name, constraint and default).
// To rewrite the tables after changing a declaration:
//     CHARGENAV_UPDATE_DOCS=1 build/tests/test_cli --gtest_filter='OptionDocs.*'
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "chargenav/sim/scenario.hpp"

namespace chargenav {
namespace {

/// The tables by marker name ("cli-..." in docs/cli.md, "scenario-..." in docs/scenarios.md).
std::map<std::string, std::string> declared_tables() {
  return {
      {"cli-planner", options_markdown(search_option_set(), kOptionCli, "", "")},
      {"cli-smoothing", options_markdown(smooth_option_set(), kOptionCli, "", "smooth-")},
      {"scenario-episode", options_markdown(episode_option_set(), kOptionYaml, "")},
      {"scenario-robot", options_markdown(robot_option_set(), kOptionYaml, "robot", "",
                                          {{"mecanum", default_mecanum_robot()},
                                           {"differential", default_diff_drive_robot()}})},
      {"scenario-overrides", options_markdown(fusion_option_set(), kOptionYaml, "", "",
                                              {{"improved", fusion_preset(Preset::improved)},
                                               {"traditional", fusion_preset(Preset::traditional)}})},
  };
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Checks (or, with CHARGENAV_UPDATE_DOCS, rewrites) the tables of one docs file.
void check_doc(const std::string& rel, const std::string& family) {
  const std::string path = std::string(CHARGENAV_SOURCE_DIR) + "/" + rel;
  std::string text = read_file(path);
  ASSERT_FALSE(text.empty()) << path;
  const std::map<std::string, std::string> tables = declared_tables();
  const std::string open = "<!-- declared-options: ", close = "<!-- /declared-options -->";
  std::map<std::string, int> seen;
  std::size_t at = 0;
  bool changed = false;
  while ((at = text.find(open, at)) != std::string::npos) {
    const std::size_t name_end = text.find(" -->", at);
    ASSERT_NE(name_end, std::string::npos) << rel;
    const std::string name = text.substr(at + open.size(), name_end - at - open.size());
    const std::size_t body = name_end + 5;  // after " -->\n"
    const std::size_t end = text.find(close, body);
    ASSERT_NE(end, std::string::npos) << rel << ": " << name << " is not closed";
    const auto t = tables.find(name);
    ASSERT_NE(t, tables.end()) << rel << ": unknown table " << name;
    ++seen[name];
    if (text.compare(body, end - body, t->second) != 0) {
      if (std::getenv("CHARGENAV_UPDATE_DOCS") != nullptr) {
        text.replace(body, end - body, t->second);
        changed = true;
      } else {
        ADD_FAILURE() << rel << ": the table " << name << " differs from the declarations; expected:\n" << t->second;
      }
    }
    at = text.find(close, body) + close.size();
  }
  for (const auto& [name, table] : tables)
    if (name.rfind(family, 0) == 0) EXPECT_EQ(seen[name], 1) << rel << " must hold the table " << name << " once";
  if (changed) std::ofstream(path, std::ios::binary) << text;
}

TEST(OptionDocs, CliTablesMatchTheDeclarations) { check_doc("docs/cli.md", "cli-"); }
TEST(OptionDocs, ScenarioTablesMatchTheDeclarations) { check_doc("docs/scenarios.md", "scenario-"); }

TEST(OptionDocs, EveryDeclaredOptionIsInATable) {
  const std::map<std::string, std::string> t = declared_tables();
  for (const auto& f : search_option_set().fields())
    if (f.on(kOptionCli)) EXPECT_NE(t.at("cli-planner").find("`" + f.cli_flag("") + "`"), std::string::npos) << f.name;
  for (const auto& f : fusion_option_set().fields())
    if (f.on(kOptionYaml)) EXPECT_NE(t.at("scenario-overrides").find("`" + f.name + "`"), std::string::npos) << f.name;
  for (const auto& f : episode_option_set().fields())
    EXPECT_NE(t.at("scenario-episode").find("`" + f.name + "`"), std::string::npos) << f.name;
}

}  // namespace
}  // namespace chargenav
