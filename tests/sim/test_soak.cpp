// The soak test (issue 9, item 6; the 1000-seed version is bench/bench_soak, not in CI):
// 100 seeds each of the parking garage and the paper's moving-obstacle experiment with
// the improved preset, two episodes at a time. No active collision (the robot moving
// into an obstacle, docs/simulation.md "Collisions: active and passive"); passive ones
// and the success rate are printed.
#include <gtest/gtest.h>

#include <atomic>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "chargenav/sim/episode.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

struct SoakFigures {
  int episodes = 0, success = 0, active = 0, passive = 0;
  std::string failures;
};

SoakFigures soak(const Scenario& sc, std::uint64_t first, int n) {
  std::vector<EpisodeResult> rs(static_cast<std::size_t>(n));
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i; (i = next++) < n;)
      rs[static_cast<std::size_t>(i)] = run_episode(sc, sc.options(Preset::improved), first + static_cast<std::uint64_t>(i));
  };
  std::thread a(work), b(work);
  a.join();
  b.join();
  SoakFigures f;
  for (const EpisodeResult& r : rs) {
    ++f.episodes;
    f.success += r.success ? 1 : 0;
    f.active += r.collisions_active;
    f.passive += r.collisions_passive;
    EXPECT_EQ(r.collisions, r.collisions_active + r.collisions_passive) << r.seed;
    if (!r.success) f.failures += " " + std::to_string(r.seed) + ":" + r.message;
  }
  return f;
}

TEST(Soak, HundredSeedsWithoutAnActiveCollision) {
  for (const char* file : {"parking_garage.yaml", "paper_moving.yaml"}) {
    SCOPED_TRACE(file);
    const Scenario sc = test::load_shipped(file);
    const SoakFigures f = soak(sc, 1, 100);
    std::cout << "[ soak " << file << " improved, seeds 1..100 ] success " << f.success << "/" << f.episodes
              << ", active collisions " << f.active << ", passive " << f.passive
              << (f.failures.empty() ? "" : ", failed:" + f.failures) << "\n";
    EXPECT_EQ(f.active, 0);
    EXPECT_GE(f.success, 97);
  }
}

}  // namespace
}  // namespace chargenav
