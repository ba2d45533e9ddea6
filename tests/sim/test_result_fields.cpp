// Results written from one field list (core/result_fields.hpp): the JSON of an episode
// result (simulate --json, a trace's `result`, Python's dict) has exactly the listed
// fields, a non-finite OrNull is null, and a field's value is the struct's.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chargenav/core/result_fields.hpp"
#include "chargenav/metrics/path_metrics.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/smooth/smoother.hpp"

namespace chargenav {
namespace {

template <class T>
std::set<std::string> names_of(const T& r) {
  std::vector<std::string> v;
  field_names(r, v);
  EXPECT_EQ(std::set<std::string>(v.begin(), v.end()).size(), v.size()) << "a name is listed twice";
  return {v.begin(), v.end()};
}

TEST(ResultFields, EpisodeJsonIsTheFieldListAndNonFiniteIsNull) {
  EpisodeResult r;
  r.collisions_active = 3;
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  r.travel_time_s = 12.5;
  r.wall_time_s = 0.0;  // no realtime factor
  r.message = "reached the goal";
  const nlohmann::json j = nlohmann::json::parse(episode_result_json_text(r));
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  EXPECT_EQ(keys, names_of(r));
  EXPECT_EQ(j["collisions_active"].get<int>(), 3);
  EXPECT_DOUBLE_EQ(j["travel_time_s"].get<double>(), 12.5);
  EXPECT_TRUE(j["min_clearance_m"].is_null());
  EXPECT_TRUE(j["realtime_factor"].is_null());
  EXPECT_EQ(j["message"].get<std::string>(), "reached the goal");
  EXPECT_EQ(j["outcome"].get<std::string>(), std::string(to_string(r.outcome)));
}

TEST(ResultFields, EveryValueKindIsVisitedAndNamesAreUnique) {
  int reals = 0, nulls = 0, texts = 0, flags = 0, counts = 0;
  auto tally = [&](std::string_view, const auto& v) {
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<V, OrNull>) ++nulls;
    else if constexpr (std::is_same_v<V, std::string_view>) ++texts;
    else if constexpr (std::is_same_v<V, bool>) ++flags;
    else if constexpr (std::is_floating_point_v<V>) ++reals;
    else ++counts;
  };
  for_each_field(PathMetrics{}, tally);
  for_each_field(SmoothResult{}, tally);
  for_each_field(EpisodeResult{}, tally);
  EXPECT_GT(reals, 0);
  EXPECT_GT(nulls, 0);
  EXPECT_GT(texts, 0);
  EXPECT_GT(flags, 0);
  EXPECT_GT(counts, 0);
  EXPECT_EQ(names_of(PathMetrics{}).count("min_clearance_m"), 1u);
  EXPECT_EQ(names_of(SmoothResult{}).count("min_turning_radius_m"), 1u);
}

}  // namespace
}  // namespace chargenav
