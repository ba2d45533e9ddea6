// Cross-checks of the A* engine: admissible A* == Dijkstra == a textbook
// reference Dijkstra on many seeded random maps, for every move rule.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/search/engine.hpp"
#include "chargenav/search/planner.hpp"
#include "search_test_util.hpp"

using namespace chargenav;
using chargenav::test::cell_str;

namespace {

struct MoveRule {
  Connectivity conn;
  CornerRule rule;
};
const MoveRule kRules[] = {{Connectivity::four, CornerRule::allow},
                           {Connectivity::eight, CornerRule::allow},
                           {Connectivity::eight, CornerRule::need_both},
                           {Connectivity::eight, CornerRule::need_one}};

SearchOptions with_rule(SearchOptions o, MoveRule r, Heuristic h) {
  o.connectivity = r.conn;
  o.corner_rule = r.rule;
  o.heuristic = h;
  return o;
}

}  // namespace

// >= 200 random maps (8x8 .. 64x64, 0-40 % obstacles), 3 queries each, 4 move
// rules: every admissible heuristic gives Dijkstra's cost (1e-9), and both agree
// with the independent reference (also on found / not found).
TEST(Engine, AdmissibleAStarEqualsDijkstraOnRandomMaps) {
  Rng rng(20251214);
  int compared = 0, unreachable = 0;
  SearchWorkspace ws;
  for (int map_i = 0; map_i < 240; ++map_i) {
    const int w = static_cast<int>(rng.uniform_int(8, 64));
    const int h = static_cast<int>(rng.uniform_int(8, 64));
    const double density = rng.uniform(0.0, 0.4);
    const double res = map_i % 3 == 0 ? 0.25 : 1.0;
    const GridMap m = test::random_map(rng, w, h, density, res);
    for (int q = 0; q < 3; ++q) {
      const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
      if (s.x < 0 || g.x < 0) continue;
      for (const MoveRule& r : kRules) {
        const double ref = test::reference_dijkstra(m, s, g, r.conn, r.rule);
        const PlanResult dj =
            plan_with_workspace(m, nullptr, with_rule(default_options(PlannerKind::dijkstra), r, Heuristic::zero), s, g, ws);
        ASSERT_EQ(dj.found, std::isfinite(ref)) << "map " << map_i << " " << cell_str(s) << "->" << cell_str(g);
        if (!dj.found) {
          ++unreachable;
          EXPECT_FALSE(dj.message.empty());
          continue;
        }
        EXPECT_NEAR(dj.cost, ref, 1e-9) << "map " << map_i;
        std::vector<Heuristic> hs = {Heuristic::octile, Heuristic::euclidean, Heuristic::chebyshev, Heuristic::zero};
        if (r.conn == Connectivity::four) hs.push_back(Heuristic::manhattan);  // admissible on 4-connected grids
        for (Heuristic hh : hs) {
          const PlanResult a =
              plan_with_workspace(m, nullptr, with_rule(default_options(PlannerKind::traditional), r, hh), s, g, ws);
          ASSERT_TRUE(a.found);
          EXPECT_NEAR(a.cost, dj.cost, 1e-9) << "map " << map_i << " heuristic " << to_string(hh) << " rule "
                                             << to_string(r.rule) << " conn " << to_string(r.conn);
          EXPECT_EQ(a.cost, a.length_m);
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 2000);
  EXPECT_GT(unreachable, 0);  // the density range must produce some disconnected pairs
}

// A better heuristic never expands more than Dijkstra (sanity of the ordering).
TEST(Engine, OctileExpandsNoMoreThanDijkstraOnOpenMap) {
  GridMap m(64, 64);
  const PlanResult a = plan_path(m, {0, 0}, {63, 40}, movingai_options());
  SearchOptions d = movingai_options();
  d.planner = PlannerKind::dijkstra;
  const PlanResult b = plan_path(m, {0, 0}, {63, 40}, d);
  ASSERT_TRUE(a.found && b.found);
  EXPECT_NEAR(a.cost, b.cost, 1e-9);
  EXPECT_NEAR(a.cost, 23.0 + 40.0 * std::sqrt(2.0), 1e-9);
  EXPECT_LT(a.stats.expanded, b.stats.expanded);
  // Ties broken toward larger G: on an open map A* walks the path and little more.
  EXPECT_LE(a.stats.expanded, 3u * a.cells.size());
}

// Costs scale with the resolution (world metres).
TEST(Engine, CostsAreInMetres) {
  Rng rng(7);
  for (int i = 0; i < 20; ++i) {
    GridMap m1 = test::random_map(rng, 30, 20, 0.2, 1.0);
    GridMap m2(30, 20, 0.05, {3.0, -2.0});
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 30; ++x)
        if (m1.blocked({x, y})) m2.set_blocked({x, y});
    const Cell s = test::random_free_cell(rng, m1), g = test::random_free_cell(rng, m1);
    for (PlannerKind k : {PlannerKind::traditional, PlannerKind::dijkstra, PlannerKind::improved, PlannerKind::reference8}) {
      const PlanResult a = plan_path(m1, s, g, default_options(k));
      const PlanResult b = plan_path(m2, s, g, default_options(k));
      ASSERT_EQ(a.found, b.found);
      if (!a.found) continue;
      // NB: Ob (Eq. 3) sums 1/(1 + d) with d in metres, so the improved planner's
      // field - and possibly its path - changes with the resolution.
      if (k != PlannerKind::improved) {
        // NB: the paths themselves may differ among equal-cost ones: rounding of
        // the scaled sums decides some ties differently.
        EXPECT_NEAR(b.length_m, 0.05 * a.length_m, 1e-9) << to_string(k);
        EXPECT_NEAR(b.cost, 0.05 * a.cost, 1e-9) << to_string(k);
      }
      ASSERT_EQ(b.path.size(), b.cells.size());
      EXPECT_NEAR(b.path.front().x, 3.0 + 0.05 * (s.x + 0.5), 1e-12);
      EXPECT_NEAR(b.path.front().y, -2.0 + 0.05 * (s.y + 0.5), 1e-12);
    }
  }
}

// The heap keys: quantisation is monotone, so it never reorders distinct F values.
TEST(Engine, KeyQuantisationIsMonotone) {
  Rng rng(3);
  const double inv_q = 1.0 / detail::kKeyQuantum;
  double prev_f = 0.0, prev_k = detail::quantize_key(0.0, inv_q);
  for (int i = 0; i < 100000; ++i) {
    const double f = prev_f + rng.uniform() * (i % 100 == 0 ? 1e6 : 1e-9);
    const double k = detail::quantize_key(f, inv_q);
    ASSERT_GE(k, prev_k);
    prev_f = f;
    prev_k = k;
  }
  EXPECT_EQ(detail::quantize_key(1.0, inv_q), detail::quantize_key(1.0 + 1e-14, inv_q));
  EXPECT_LT(detail::quantize_key(1.0, inv_q), detail::quantize_key(1.0 + 1e-9, inv_q));
}

// The d-ary heaps pop in open_before order (checked against sorting), and the
// packed entry orders by key, then larger g, then smaller index.
TEST(Engine, HeapPopsInOrder) {
  using detail::OpenEntry;
  EXPECT_TRUE(detail::open_before(OpenEntry::make(1.0, 0.0f, 9), OpenEntry::make(2.0, 5.0f, 1)));
  EXPECT_TRUE(detail::open_before(OpenEntry::make(2.0, 5.0f, 9), OpenEntry::make(2.0, 4.0f, 1)));
  EXPECT_TRUE(detail::open_before(OpenEntry::make(2.0, 5.0f, 1), OpenEntry::make(2.0, 5.0f, 2)));
  EXPECT_FALSE(detail::open_before(OpenEntry::make(2.0, 5.0f, 1), OpenEntry::make(2.0, 5.0f, 1)));
  const OpenEntry e = OpenEntry::make(123.0, 4.5f, 77);
  EXPECT_EQ(e.key(), 123.0);
  EXPECT_EQ(e.g(), 4.5f);
  EXPECT_EQ(e.idx(), 77u);
  Rng rng(11);
  detail::DaryHeap<4> h4;
  detail::DaryHeap<2> h2;
  std::vector<OpenEntry> all;
  for (int i = 0; i < 5000; ++i) {
    const OpenEntry x = OpenEntry::make(std::floor(rng.uniform(0, 50)), static_cast<float>(std::floor(rng.uniform(0, 10))),
                                        static_cast<std::uint32_t>(i));
    h4.push(x);
    h2.push(x);
    all.push_back(x);
    if (i % 7 == 0) {  // interleave pops: both heaps agree (the order is total)
      const auto a = h4.pop(), b = h2.pop();
      EXPECT_EQ(a.idx(), b.idx());
      for (auto it = all.begin(); it != all.end(); ++it)
        if (it->idx() == a.idx()) { all.erase(it); break; }
    }
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return detail::open_before(a, b); });
  for (const auto& x : all) {
    ASSERT_FALSE(h4.empty());
    ASSERT_FALSE(h2.empty());
    EXPECT_EQ(h4.pop().idx(), x.idx());
    EXPECT_EQ(h2.pop().idx(), x.idx());
  }
  EXPECT_TRUE(h4.empty());
  detail::DaryHeap<4> copy;
  copy.push(OpenEntry::make(1.0, 1.0f, 1));
  detail::DaryHeap<4> c2 = copy;
  EXPECT_EQ(c2.pop().idx(), 1u);
}

// Decrease-key (the engine's open list): random pushes, decreases (including
// "decreases" that only lose the tie-break, as rounding can make them in the
// search) and pops against a sorted reference; the positions reported to the
// tracker are the ones the open list later hands back.
TEST(Engine, OpenListDecreaseKeyMatchesSortedReference) {
  using detail::OpenEntry;
  struct Track {
    std::vector<std::uint32_t>* pos;
    void operator()(const OpenEntry& e, std::uint32_t p) const { (*pos)[e.idx()] = p; }
  };
  auto before = [](const OpenEntry& a, const OpenEntry& b) { return detail::open_before(a, b); };
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng rng(seed);
    constexpr std::uint32_t kIds = 600;
    std::vector<std::uint32_t> pos(kIds, 0);
    std::vector<OpenEntry> live(kIds);
    std::vector<char> in(kIds, 0);
    std::set<OpenEntry, decltype(before)> ref(before);
    detail::OpenList<4> open;
    const Track track{&pos};
    std::size_t ops = 0;
    for (int step = 0; step < 4000; ++step) {
      const std::uint32_t id = static_cast<std::uint32_t>(rng.uniform_int(0, kIds - 1));
      const double r = rng.uniform(0, 1);
      if (r < 0.45 && !in[id]) {
        const OpenEntry e = OpenEntry::make(std::floor(rng.uniform(10, 60)), static_cast<float>(rng.uniform_int(0, 9)), id);
        open.push(e, track);
        ref.insert(e);
        live[id] = e;
        in[id] = 1;
      } else if (r < 0.85 && in[id]) {
        // A smaller key, or the same key with a smaller g (later by the tie-break).
        const OpenEntry old = live[id];
        const bool tie_only = rng.uniform(0, 1) < 0.25;
        const OpenEntry e = tie_only ? OpenEntry::make(old.key(), old.g() - 1.0f, id)
                                     : OpenEntry::make(old.key() - std::floor(rng.uniform(0, 5)), old.g() + 1.0f, id);
        open.decrease(pos[id], e, track);
        ref.erase(old);
        ref.insert(e);
        live[id] = e;
      } else if (!ref.empty()) {
        const OpenEntry got = open.pop(track);
        ASSERT_EQ(got.idx(), ref.begin()->idx()) << "seed " << seed << " step " << step;
        ASSERT_EQ(got.key(), ref.begin()->key());
        in[got.idx()] = 0;
        ref.erase(ref.begin());
      }
      ASSERT_EQ(open.size(), ref.size());
      ++ops;
    }
    while (!ref.empty()) {
      ASSERT_EQ(open.pop(track).idx(), ref.begin()->idx()) << "seed " << seed;
      ref.erase(ref.begin());
    }
    EXPECT_TRUE(open.empty());
    EXPECT_EQ(ops, 4000u);
  }
}

namespace chargenav {
namespace {

// Issue 9 review fault: a moved-from heap (and open list, and workspace) is empty and
// usable; with the defaulted move its next push wrote through a null buffer.
TEST(Engine, MovedFromHeapsAndWorkspacesAreEmptyAndUsable) {
  using detail::OpenEntry;
  detail::DaryHeap<4> a;
  for (std::uint32_t i = 0; i < 100; ++i) a.push(OpenEntry::make(100.0 - i, 0.0f, i));
  detail::DaryHeap<4> b(std::move(a));
  EXPECT_TRUE(a.empty());  // NOLINT(bugprone-use-after-move): the point of the test
  a.push(OpenEntry::make(1.0, 0.0f, 7));
  EXPECT_EQ(a.pop().idx(), 7u);
  EXPECT_TRUE(a.empty());
  detail::DaryHeap<4> c;
  c = std::move(b);
  EXPECT_TRUE(b.empty());  // NOLINT(bugprone-use-after-move)
  b.push(OpenEntry::make(2.0, 0.0f, 8));
  EXPECT_EQ(b.pop().idx(), 8u);
  EXPECT_EQ(c.size(), 100u);
  EXPECT_EQ(c.pop().idx(), 99u);

  detail::OpenList<4> l;
  l.push(OpenEntry::make(1.0, 0.0f, 1));
  l.push(OpenEntry::make(2.0, 0.0f, 2));
  detail::OpenList<4> m(std::move(l));
  EXPECT_TRUE(l.empty());  // NOLINT(bugprone-use-after-move)
  l.push(OpenEntry::make(3.0, 0.0f, 3));
  EXPECT_EQ(l.pop().idx(), 3u);
  EXPECT_EQ(m.pop().idx(), 1u);
  EXPECT_EQ(m.pop().idx(), 2u);

  // A workspace moved away (Planner::set_workspace moves) and the one left behind
  // both give what a fresh planner gives.
  Rng rng(5);
  const GridMap map = test::random_map(rng, 40, 30, 0.25);
  const SearchOptions o = default_options(PlannerKind::traditional);
  const Cell s = test::random_free_cell(rng, map), g = test::random_free_cell(rng, map);
  ASSERT_GE(s.x, 0);
  ASSERT_GE(g.x, 0);
  SearchWorkspace w1;
  const PlanResult r0 = plan_with_workspace(map, nullptr, o, s, g, w1);
  SearchWorkspace w2(std::move(w1));
  const PlanResult r1 = plan_with_workspace(map, nullptr, o, s, g, w1);  // NOLINT(bugprone-use-after-move)
  const PlanResult r2 = plan_with_workspace(map, nullptr, o, s, g, w2);
  EXPECT_EQ(r0.cells, r1.cells);
  EXPECT_EQ(r0.cells, r2.cells);
  EXPECT_EQ(r0.stats.expanded, r1.stats.expanded);
}

// Issue 9 review fault: fields of another map of the same size were read silently.
TEST(Engine, FieldsOfAnotherMapOfTheSameSizeAreRefused) {
  Rng rng(6);
  const GridMap a = test::random_map(rng, 30, 20, 0.2);
  GridMap b = a;
  b.set_blocked({3, 4}, !b.blocked({3, 4}));
  for (const PlannerKind k : {PlannerKind::improved, PlannerKind::traditional}) {
    SearchOptions o = default_options(k);
    o.robot_radius_m = 0.4;
    const MapFields fa = MapFields::compute(a, o);
    EXPECT_NO_THROW(Planner(a, o, &fa));
    const GridMap copy = a;
    EXPECT_NO_THROW(Planner(copy, o, &fa));  // the same contents: accepted
    try {
      Planner p(b, o, &fa);
      ADD_FAILURE() << "accepted fields of another map";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("another map"), std::string::npos) << e.what();
    }
    SearchWorkspace ws;
    EXPECT_THROW(plan_with_workspace(b, &fa, o, {0, 0}, {1, 1}, ws), InvalidInput);
  }
}

// Issue 9 review fault: the fields' docs call truncation_radius_m = +inf "exact"
// (the literal sum, like 0); the planner accepts it and plans as with 0.
TEST(Engine, InfiniteTruncationRadiusIsTheLiteralSum) {
  Rng rng(8);
  const GridMap m = test::random_map(rng, 25, 25, 0.2);
  SearchOptions zero = paper_options(PlannerKind::improved);
  zero.improved.ob.truncation_radius_m = 0.0;
  SearchOptions inf = zero;
  inf.improved.ob.truncation_radius_m = std::numeric_limits<double>::infinity();
  const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
  ASSERT_GE(s.x, 0);
  const PlanResult a = Planner(m, zero).plan(s, g);
  const PlanResult b = Planner(m, inf).plan(s, g);
  EXPECT_EQ(a.found, b.found);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(a.stats.expanded, b.stats.expanded);
}

}  // namespace
}  // namespace chargenav
