// The sweep's CSVs are written from the rows' field lists (visit_fields): the header is
// the list's names, each once, and the cells are formatted as the list says (exact
// reals, wall-clock figures with 6 digits, enums by name, quoted text). Reading back
// through the same lists is what the shard merge does (MergeCli.*).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/experiments/sweep.hpp"
#include "chargenav/experiments/sweep_report.hpp"

namespace chargenav {
namespace {

template <class Row>
std::vector<std::string> names() {
  std::vector<std::string> out;
  const Row r{};
  visit_fields(r, [&](std::string_view n, const auto&) { out.emplace_back(n); });
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else out.back() += c;
  }
  return out;
}

TEST(SweepFields, TheCsvHeadersAreTheFieldListsAndEveryRowIsAsWide) {
  SweepResult r;
  SweepMapRow m;
  m.size = 20;
  m.density = 0.25;
  m.map_seed = 12345678901234ULL;
  m.start = {1, 2};
  m.goal = {18, 17};
  m.planner = "improved";
  m.found = true;
  m.length_m = 0.1 + 0.2;  // the shortest text that reads back exactly
  m.search_time_s = 1.0 / 3.0;
  m.smooth_status = "ok";
  m.message = "a, \"quoted\" message";
  r.maps.push_back(m);
  SweepEpisodeRow e;
  e.scenario = "paper_moving";
  e.preset = Preset::traditional;
  e.outcome = Outcome::stuck;
  e.wall_time_s = 2.0 / 3.0;
  r.episodes.push_back(e);

  const std::string maps = sweep_maps_csv(r), episodes = sweep_episodes_csv(r);
  const std::vector<std::string> mh = split(maps.substr(0, maps.find('\n')));
  const std::vector<std::string> eh = split(episodes.substr(0, episodes.find('\n')));
  EXPECT_EQ(mh, names<SweepMapRow>());
  EXPECT_EQ(eh, names<SweepEpisodeRow>());
  EXPECT_EQ(std::set<std::string>(mh.begin(), mh.end()).size(), mh.size());
  EXPECT_EQ(std::set<std::string>(eh.begin(), eh.end()).size(), eh.size());
  // Values as the writers format them: exact reals, wall clock with 6 digits, enums by name.
  EXPECT_NE(maps.find(",0.30000000000000004,"), std::string::npos) << maps;
  EXPECT_NE(maps.find(",0.333333,"), std::string::npos) << maps;
  EXPECT_NE(maps.find(",12345678901234,"), std::string::npos) << maps;
  EXPECT_NE(maps.find("\"a, \"\"quoted\"\" message\""), std::string::npos) << maps;
  EXPECT_NE(episodes.find("paper_moving,traditional,0,0,stuck,0,"), std::string::npos) << episodes;
  EXPECT_NE(episodes.find(",0.666667\n"), std::string::npos) << episodes;
}

}  // namespace
}  // namespace chargenav
