// Counts heap allocations around MultiObjectTracker::update(): the hot path must not
// allocate after warm-up. NB: replaces the global operator new/delete of test_perception
// (counting only while `counting` is set on the calling thread).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>
#include <vector>

#include "chargenav/core/random.hpp"
#include "chargenav/perception/tracker.hpp"

namespace {
thread_local bool counting = false;
thread_local long allocations = 0;
int* volatile sink = nullptr;  // keeps the sanity check's allocation from being elided
}  // namespace

void* operator new(std::size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace chargenav {
namespace {

TEST(TrackerAlloc, UpdateDoesNotAllocateAfterWarmUp) {
  // The counter sees allocations at all.
  counting = true;
  sink = new int(1);
  counting = false;
  delete sink;
  ASSERT_EQ(allocations, 1);
  Rng rng(8);
  MultiObjectTracker tr;
  std::vector<Vec2> pos(20), vel(20);
  for (int i = 0; i < 20; ++i) {
    pos[static_cast<std::size_t>(i)] = {1.5 * (i % 5), 1.5 * (i / 5)};
    const double a = rng.uniform(0, 2 * std::numbers::pi);
    vel[static_cast<std::size_t>(i)] = {0.3 * std::cos(a), 0.3 * std::sin(a)};
  }
  std::vector<Detection> d;
  d.reserve(32);
  auto frame = [&](int k) {
    const double t = 0.1 * k;
    d.clear();
    for (std::size_t i = 0; i < 20; ++i)
      if (k < 20 || rng.bernoulli(0.9))  // misses after warm-up
        d.push_back({pos[i] + vel[i] * t + Vec2{rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)}, 0.2, 5, t});
    // Clutter far away: tentative tracks started and deleted every frame.
    d.push_back({{rng.uniform(20, 30), rng.uniform(20, 30)}, 0.1, 2, t});
    d.push_back({{rng.uniform(-30, -20), rng.uniform(20, 30)}, 0.1, 2, t});
    counting = k >= 20;
    tr.update(t, d);
    counting = false;
  };
  for (int k = 0; k < 20; ++k) frame(k);
  allocations = 0;
  for (int k = 20; k < 120; ++k) frame(k);
  EXPECT_EQ(allocations, 0);
  int confirmed = 0;
  for (const Track& x : tr.tracks()) confirmed += x.confirmed ? 1 : 0;
  EXPECT_EQ(confirmed, 20);
}

}  // namespace
}  // namespace chargenav
