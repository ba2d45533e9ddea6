// Regression tests for scenario inputs found by the fuzz target fuzz_scenario
// (docs/reliability.md, "Found"): each input is refused with a ParseError, where
// before it was accepted and broke a later step.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/sim/scenario.hpp"
#include "sim/sim_json.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

std::string shipped_text(const std::string& file) {
  std::ifstream in(test::scenario_dir() + "/" + file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// fuzz_scenario crash 825c85f4: a byte that is not UTF-8 in a string of the scenario
// was accepted, and scenario_json(sc).dump() (the trace, simulate --json) then threw
// nlohmann's type_error 316 "invalid UTF-8 byte".
TEST(ScenarioFuzz, InvalidUtf8IsRefusedAtLoad) {
  std::string text = shipped_text("paper_moving.yaml");
  ASSERT_NE(text.find("name: paper_moving\n"), std::string::npos);
  const auto with_name = [&](const std::string& name) {
    std::string t = text;
    t.replace(t.find("name: paper_moving\n"), 19, "name: " + name + "\n");
    return t;
  };
  for (const std::string bad : {"caf\xe9", "x\xff", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "ab\xe2\x82"}) {
    SCOPED_TRACE(bad);
    try {
      (void)parse_scenario(with_name(bad), "bad.yaml", test::scenario_dir());
      ADD_FAILURE() << "accepted";
    } catch (const ParseError& e) {
      EXPECT_EQ(e.line(), 6) << e.what();
      EXPECT_NE(std::string(e.what()).find("invalid UTF-8 (byte 0x"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("scenario files must be UTF-8 text"), std::string::npos) << e.what();
    }
  }
  // Valid UTF-8 (2-, 3- and 4-byte forms) loads and its JSON can be written.
  const Scenario sc = parse_scenario(with_name("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x97"), "ok.yaml", test::scenario_dir());
  EXPECT_EQ(sc.name, "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x97");
  EXPECT_NO_THROW((void)scenario_json(sc).dump());
}

}  // namespace
}  // namespace chargenav
