#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/perception/tracker.hpp"

namespace chargenav {
namespace {

/// A standard normal by Box-Muller from Rng::uniform (portable, unlike std::normal_distribution).
double normal(Rng& rng) {
  const double u1 = 1.0 - rng.uniform();  // (0, 1]
  const double u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

Detection detect(Vec2 p, double stamp, double radius = 0.2) { return Detection{p, radius, 5, stamp}; }

/// The confirmed tracks. NB: a true detection falls outside the 99 % gate on 1 % of the
/// updates; the track then misses once and a tentative track starts at the detection
/// (and dies at the next update), so the tests look at confirmed tracks.
std::vector<Track> confirmed_tracks(const MultiObjectTracker& tr) {
  std::vector<Track> out;
  for (const Track& t : tr.tracks())
    if (t.confirmed) out.push_back(t);
  return out;
}

/// The 4-state NEES e^T P^-1 e (P row-major 4x4), by Gauss-Jordan elimination.
double nees(const Track& t, Vec2 pos, Vec2 vel) {
  double a[4][5];
  const double e[4] = {t.position.x - pos.x, t.position.y - pos.y, t.velocity.x - vel.x, t.velocity.y - vel.y};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) a[i][j] = t.cov[static_cast<std::size_t>(4 * i + j)];
    a[i][4] = e[i];
  }
  for (int c = 0; c < 4; ++c) {
    int piv = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
    for (int j = 0; j < 5; ++j) std::swap(a[c][j], a[piv][j]);
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      const double f = a[r][c] / a[c][c];
      for (int j = c; j < 5; ++j) a[r][j] -= f * a[c][j];
    }
  }
  double s = 0.0;
  for (int i = 0; i < 4; ++i) s += e[i] * a[i][4] / a[i][i];
  return s;
}

struct SingleTargetStats {
  double rms_velocity = 0.0;     ///< tracker, |v_est - v_true| RMS over runs (m/s)
  double rms_difference = 0.0;   ///< finite difference of the last two detections (m/s)
  double mean_nees = 0.0;        ///< 4-state NEES averaged over runs
  int lost = 0;                  ///< runs without exactly one confirmed track at the end
};

/// 200 seeded runs of a target at constant velocity, 0.05 m noise, 10 Hz, 2 s.
SingleTargetStats single_target(const TrackerOptions& opt) {
  Rng rng(12345);
  SingleTargetStats st;
  constexpr int runs = 200;
  constexpr double dt = 0.1, sigma = 0.05;
  for (int run = 0; run < runs; ++run) {
    const double speed = rng.uniform(0.3, 1.2), heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const Vec2 v{speed * std::cos(heading), speed * std::sin(heading)};
    const Vec2 p0{rng.uniform(-5, 5), rng.uniform(-5, 5)};
    MultiObjectTracker tr(opt);
    Vec2 prev{}, last{};
    for (int k = 0; k <= 20; ++k) {
      const double t = k * dt;
      const Vec2 z = p0 + v * t + Vec2{sigma * normal(rng), sigma * normal(rng)};
      prev = last;
      last = z;
      const Detection d = detect(z, t);
      tr.update(t, {&d, 1});
    }
    const auto confirmed = confirmed_tracks(tr);
    if (confirmed.size() != 1) {
      ++st.lost;
      continue;
    }
    const Track& track = confirmed[0];
    const Vec2 fd = (last - prev) / dt;
    st.rms_velocity += dot(track.velocity - v, track.velocity - v);
    st.rms_difference += dot(fd - v, fd - v);
    st.mean_nees += nees(track, p0 + v * 2.0, v);
  }
  const int n = runs - st.lost;
  st.rms_velocity = std::sqrt(st.rms_velocity / n);
  st.rms_difference = std::sqrt(st.rms_difference / n);
  st.mean_nees /= n;
  return st;
}

TEST(Tracker, ConstantVelocityTargetVelocityIsEstimatedWell) {
  const SingleTargetStats def = single_target(TrackerOptions{});
  TrackerOptions smooth;
  smooth.accel_sigma = 0.1;  // a model fit for objects that move straight
  const SingleTargetStats fit = single_target(smooth);
  std::printf("[ figures  ] single target, 200 runs, 2 s at 10 Hz, 0.05 m noise:\n"
              "             finite differences RMS %.3f m/s\n"
              "             tracker (accel_sigma 1.0) RMS %.3f m/s, mean NEES %.2f\n"
              "             tracker (accel_sigma 0.1) RMS %.3f m/s, mean NEES %.2f\n",
              def.rms_difference, def.rms_velocity, def.mean_nees, fit.rms_velocity, fit.mean_nees);
  EXPECT_EQ(def.lost, 0);
  EXPECT_EQ(fit.lost, 0);
  // Finite differences of two fixes 0.1 s apart: sqrt(2) * 0.05 / 0.1 per axis, ~1 m/s as a vector.
  EXPECT_GT(def.rms_difference, 0.85);
  EXPECT_LT(def.rms_difference, 1.15);
  // The filter is several times better even with the manoeuvring default...
  EXPECT_LT(def.rms_velocity, def.rms_difference / 3.0);
  // ...and below 0.1 m/s with a process noise fit for straight motion.
  EXPECT_LT(fit.rms_velocity, 0.1);
  EXPECT_LT(fit.rms_velocity, def.rms_difference / 10.0);
  // The covariance is consistent with the errors (4 for a perfectly matched model; the
  // truth has no process noise, so the filter is on the conservative side).
  EXPECT_GT(def.mean_nees, 1.0);
  EXPECT_LT(def.mean_nees, 8.0);
  EXPECT_GT(fit.mean_nees, 1.0);
  EXPECT_LT(fit.mean_nees, 8.0);
}

/// Two targets on straight paths that cross at `angle` (rad); their closest approach
/// is `sep` (m) at t = 3 s. Returns the runs on which either target's id changed.
int crossing_swaps(double angle, int runs, std::uint64_t seed, double* min_sep_seen) {
  Rng rng(seed);
  int bad = 0;
  constexpr double dt = 0.1, sigma = 0.05, t0 = 3.0;
  for (int run = 0; run < runs; ++run) {
    const double heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double sa = rng.uniform(0.5, 1.0), sb = rng.uniform(0.5, 1.0);
    const double sep = rng.uniform(0.4, 0.8);
    const Vec2 va{sa * std::cos(heading), sa * std::sin(heading)};
    const Vec2 vb{sb * std::cos(heading + angle), sb * std::sin(heading + angle)};
    // Offset B perpendicular to the relative velocity: the closest approach is exactly sep.
    const Vec2 rel = vb - va;
    const Vec2 n = Vec2{-rel.y, rel.x} / norm(rel);
    const Vec2 c{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    auto pa = [&](double t) { return c + va * (t - t0); };
    auto pb = [&](double t) { return c + n * sep + vb * (t - t0); };
    MultiObjectTracker tr;
    int id_a = -1, id_b = -1;
    bool swapped = false;
    for (int k = 0; k <= 60; ++k) {
      const double t = k * dt;
      *min_sep_seen = std::min(*min_sep_seen, distance(pa(t), pb(t)));
      Detection d[2] = {detect(pa(t) + Vec2{sigma * normal(rng), sigma * normal(rng)}, t),
                        detect(pb(t) + Vec2{sigma * normal(rng), sigma * normal(rng)}, t)};
      if (rng.bernoulli(0.5)) std::swap(d[0], d[1]);  // no help from the order
      tr.update(t, d);
      // From 1 s on (confirmation takes 3 hits, and a tentative track that misses is
      // restarted): exactly two confirmed tracks, each nearest its own target.
      if (k < 10) continue;
      const auto confirmed = confirmed_tracks(tr);
      if (confirmed.size() != 2) {
        std::printf("run %d k %d: %zu confirmed\n", run, k, confirmed.size());
        swapped = true;
        break;
      }
      const Track& t0r = confirmed[0];
      const Track& t1r = confirmed[1];
      const bool zero_is_a = distance(t0r.position, pa(t)) < distance(t1r.position, pa(t));
      const int a = zero_is_a ? t0r.id : t1r.id, b = zero_is_a ? t1r.id : t0r.id;
      if (id_a < 0) {
        id_a = a;
        id_b = b;
      }
      if (a != id_a || b != id_b) {
        std::printf("run %d k %d: ids %d %d -> %d %d\n", run, k, id_a, id_b, a, b);
        swapped = true;
        break;
      }
    }
    bad += swapped ? 1 : 0;
  }
  return bad;
}

TEST(Tracker, CrossingTargetsKeepTheirIds) {
  double min_sep = 1e9;
  const int swaps90 = crossing_swaps(std::numbers::pi / 2, 150, 77, &min_sep);
  const int swaps30 = crossing_swaps(std::numbers::pi / 6, 150, 78, &min_sep);
  const int swaps150 = crossing_swaps(5 * std::numbers::pi / 6, 150, 79, &min_sep);  // nearly head-on
  std::printf("[ figures  ] crossings (150 runs each, closest approach >= %.2f m): id changes 90 deg %d, "
              "30 deg %d, 150 deg %d\n", min_sep, swaps90, swaps30, swaps150);
  EXPECT_GE(min_sep, 0.4 - 1e-9);
  EXPECT_EQ(swaps90, 0);
  EXPECT_EQ(swaps30, 0);
  EXPECT_EQ(swaps150, 0);
}

TEST(Tracker, ConfirmedAfterExactlyConfirmHits) {
  for (int k : {1, 2, 3, 5}) {
    TrackerOptions opt;
    opt.confirm_hits = k;
    MultiObjectTracker tr(opt);
    for (int n = 1; n <= k + 2; ++n) {
      const Detection d = detect({1.0, 2.0}, 0.1 * n);
      tr.update(0.1 * n, {&d, 1});
      ASSERT_EQ(tr.tracks().size(), 1u);
      EXPECT_EQ(tr.tracks()[0].hits, n);
      EXPECT_EQ(tr.tracks()[0].confirmed, n >= k) << "k " << k << " n " << n;
    }
  }
}

TEST(Tracker, DeletedAfterMaxMissesAndIdsAreNeverReused) {
  for (int m : {1, 3, 5}) {
    TrackerOptions opt;
    opt.max_misses = m;
    MultiObjectTracker tr(opt);
    double t = 0.0;
    for (int n = 0; n < 4; ++n, t += 0.1) {
      const Detection d = detect({0.0, 0.0}, t);
      tr.update(t, {&d, 1});
    }
    ASSERT_EQ(tr.tracks().size(), 1u);
    ASSERT_TRUE(tr.tracks()[0].confirmed);
    const int id = tr.tracks()[0].id;
    for (int miss = 1; miss <= m; ++miss, t += 0.1) {
      tr.update(t, {});
      if (miss < m) {
        ASSERT_EQ(tr.tracks().size(), 1u) << "m " << m << " miss " << miss;
        EXPECT_EQ(tr.tracks()[0].misses, miss);
      } else {
        EXPECT_TRUE(tr.tracks().empty()) << "m " << m;
      }
    }
    const Detection d = detect({0.0, 0.0}, t);
    tr.update(t, {&d, 1});
    ASSERT_EQ(tr.tracks().size(), 1u);
    EXPECT_GT(tr.tracks()[0].id, id);
    EXPECT_FALSE(tr.tracks()[0].confirmed);
  }
}

TEST(Tracker, AMissResetsOnAHit) {
  MultiObjectTracker tr;
  double t = 0.0;
  for (int n = 0; n < 3; ++n, t += 0.1) {
    const Detection d = detect({0.0, 0.0}, t);
    tr.update(t, {&d, 1});
  }
  tr.update(t, {});
  t += 0.1;
  ASSERT_EQ(tr.tracks()[0].misses, 1);
  const Detection d = detect({0.0, 0.0}, t);
  tr.update(t, {&d, 1});
  EXPECT_EQ(tr.tracks()[0].misses, 0);
  EXPECT_EQ(tr.tracks()[0].hits, 4);
  EXPECT_DOUBLE_EQ(tr.tracks()[0].last_stamp, t);
  EXPECT_DOUBLE_EQ(tr.tracks()[0].first_stamp, 0.0);
}

TEST(Tracker, ClutterIsNeverConfirmed) {
  // A single clutter detection: a tentative track that dies at the next update.
  MultiObjectTracker tr;
  const Detection c = detect({4.0, 4.0}, 0.0);
  tr.update(0.0, {&c, 1});
  ASSERT_EQ(tr.tracks().size(), 1u);
  EXPECT_FALSE(tr.tracks()[0].confirmed);
  const Detection far = detect({-4.0, -4.0}, 0.1);
  tr.update(0.1, {&far, 1});
  ASSERT_EQ(tr.tracks().size(), 1u);
  EXPECT_NE(tr.tracks()[0].position.x, 4.0);
  // 300 frames of 3 uniform clutter returns in a 10 m x 10 m room: nothing is confirmed.
  Rng rng(5);
  MultiObjectTracker room;
  int confirmed = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = 0.1 * k;
    std::vector<Detection> d;
    for (int i = 0; i < 3; ++i) d.push_back(detect({rng.uniform(0, 10), rng.uniform(0, 10)}, t));
    room.update(t, d);
    for (const Track& x : room.tracks()) confirmed += x.confirmed ? 1 : 0;
    EXPECT_LE(room.tracks().size(), 3u);
  }
  EXPECT_EQ(confirmed, 0);
}

TEST(Tracker, StandingTargetVelocityGoesToZeroAndItsCovarianceShrinks) {
  for (double accel : {0.0, 1.0}) {
    TrackerOptions opt;
    opt.accel_sigma = accel;
    Rng rng(31);
    double sum_v2 = 0.0, sum_trace = 0.0;
    constexpr int runs = 50;
    for (int run = 0; run < runs; ++run) {
      MultiObjectTracker tr(opt);
      const Vec2 p{rng.uniform(-3, 3), rng.uniform(-3, 3)};
      double prev_trace = 1e9;
      int first_id = 1;
      for (int k = 0; k <= 100; ++k) {  // 10 s
        const double t = 0.1 * k;
        const Detection d = detect(p + Vec2{0.05 * normal(rng), 0.05 * normal(rng)}, t);
        tr.update(t, {&d, 1});
        ASSERT_GE(tr.tracks().size(), 1u);
        const Track& x = tr.tracks()[0];
        // NB: a tentative track that misses (1 % per update) is replaced by a new one.
        if (x.id != first_id) {
          ASSERT_LE(k, 3) << "the target's track was replaced after confirmation";
          first_id = x.id;
          prev_trace = 1e9;
        }
        const double trace = x.velocity_cov[0] + x.velocity_cov[3];
        // Shrinks at every hit (a miss, 1 % of the updates, leaves it unchanged with no
        // process noise).
        // With process noise it reaches its steady state within a few updates.
        if (accel == 0.0 || k <= 3) {
          if (x.misses == 0)
            EXPECT_LT(trace, prev_trace) << "k " << k;
          else
            EXPECT_LE(trace, prev_trace) << "k " << k;
        }
        prev_trace = trace;
      }
      const Track& x = tr.tracks()[0];
      sum_v2 += dot(x.velocity, x.velocity);
      sum_trace += x.velocity_cov[0] + x.velocity_cov[3];
      EXPECT_LT(x.velocity_cov[0] + x.velocity_cov[3], 0.3 * 2.0 * opt.initial_velocity_sigma * opt.initial_velocity_sigma);
    }
    const double rms = std::sqrt(sum_v2 / runs), predicted = std::sqrt(sum_trace / runs);
    std::printf("[ figures  ] standing target, accel_sigma %.1f, 10 s: |v| RMS %.4f m/s, filter's sqrt(trace) %.4f m/s\n",
                accel, rms, predicted);
    // The speed's spread is what the filter says it is (within a factor 2 either way)...
    EXPECT_LT(rms, 2.0 * predicted);
    EXPECT_GT(rms, 0.25 * predicted);
    // ...and near zero: with no process noise it shrinks like t^-1.5.
    EXPECT_LT(rms, accel == 0.0 ? 0.01 : 0.35);
  }
}

TEST(Tracker, PredictExtrapolatesAndMatchesACoastingUpdate) {
  TrackerOptions opt;
  opt.max_misses = 10;
  MultiObjectTracker tr(opt), coast(opt);
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k;
    const Detection d = detect({0.5 * t, -0.2 * t}, t);
    tr.update(t, {&d, 1});
    coast.update(t, {&d, 1});
  }
  const Track& x = tr.tracks()[0];
  const TrackPrediction now = tr.predict(x, tr.stamp());
  EXPECT_EQ(now.position, x.position);
  EXPECT_EQ(now.position_cov, x.position_cov);
  const TrackPrediction later = tr.predict(x, 1.5);
  EXPECT_NEAR(later.position.x, x.position.x + 0.5 * x.velocity.x, 1e-12);
  EXPECT_NEAR(later.position.y, x.position.y + 0.5 * x.velocity.y, 1e-12);
  EXPECT_GT(later.position_cov[0], x.position_cov[0]);
  EXPECT_GT(later.position_cov[3], x.position_cov[3]);
  EXPECT_DOUBLE_EQ(later.position_cov[1], later.position_cov[2]);
  // The same as the tracker's own prediction on an update without detections.
  coast.update(1.5, {});
  const Track& c = coast.tracks()[0];
  EXPECT_NEAR(c.position.x, later.position.x, 1e-12);
  EXPECT_NEAR(c.position.y, later.position.y, 1e-12);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(c.position_cov[static_cast<std::size_t>(i)], later.position_cov[static_cast<std::size_t>(i)], 1e-15);
  EXPECT_THROW((void)tr.predict(x, 0.5), InvalidInput);
  EXPECT_THROW((void)tr.predict(x, std::nan("")), InvalidInput);
}

TEST(Tracker, SameInputsSameOutputs) {
  auto run = [] {
    Rng rng(2024);
    MultiObjectTracker tr;
    std::vector<Detection> d;
    for (int k = 0; k < 100; ++k) {
      const double t = 0.1 * k;
      d.clear();
      for (int i = 0; i < 6; ++i)
        if (rng.bernoulli(0.9))
          d.push_back(detect({i + 0.3 * std::sin(0.5 * t + i) + 0.05 * normal(rng), 0.4 * t * (i % 2 ? 1 : -1)}, t,
                             rng.uniform(0.1, 0.3)));
      tr.update(t, d);
    }
    return std::vector<Track>(tr.tracks().begin(), tr.tracks().end());
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].position, b[i].position);
    EXPECT_EQ(a[i].velocity, b[i].velocity);
    EXPECT_EQ(a[i].cov, b[i].cov);
    EXPECT_EQ(a[i].radius, b[i].radius);
    EXPECT_EQ(a[i].hits, b[i].hits);
  }
  // Ids are unique and increasing in the list.
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_LT(a[i - 1].id, a[i].id);
}

TEST(Tracker, RadiusIsSmoothed) {
  MultiObjectTracker tr;
  for (int k = 0; k < 30; ++k) {
    const Detection d = detect({0, 0}, 0.1 * k, k == 0 ? 0.1 : 0.3);
    tr.update(0.1 * k, {&d, 1});
    if (k == 1) {
      EXPECT_GT(tr.tracks()[0].radius, 0.1);
      EXPECT_LT(tr.tracks()[0].radius, 0.3);
    }
  }
  EXPECT_NEAR(tr.tracks()[0].radius, 0.3, 1e-3);
}

TEST(Tracker, BackwardStampsAndBadDetectionsThrowAndChangeNothing) {
  MultiObjectTracker tr;
  const Detection d = detect({1, 1}, 1.0);
  tr.update(1.0, {&d, 1});
  tr.update(1.0, {&d, 1});  // equal stamps are fine
  ASSERT_EQ(tr.tracks().size(), 1u);
  const Track before = tr.tracks()[0];
  try {
    tr.update(0.9, {&d, 1});
    ADD_FAILURE() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("stamp"), std::string::npos) << e.what();
  }
  EXPECT_THROW(tr.update(std::nan(""), {}), InvalidInput);
  const Detection bad = detect({std::nan(""), 0}, 2.0);
  EXPECT_THROW(tr.update(2.0, {&bad, 1}), InvalidInput);
  EXPECT_EQ(tr.stamp(), 1.0);
  ASSERT_EQ(tr.tracks().size(), 1u);
  EXPECT_EQ(tr.tracks()[0].hits, before.hits);
  EXPECT_EQ(tr.tracks()[0].cov, before.cov);
}

TEST(Tracker, OptionsNameTheField) {
  auto message = [](TrackerOptions o) {
    try {
      o.validate();
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(TrackerOptions{}), "");
  struct Case {
    const char* field;
    void (*set)(TrackerOptions&);
  };
  const Case cases[] = {
      {"tracker.measurement_sigma_m", [](TrackerOptions& o) { o.measurement_sigma_m = 0; }},
      {"tracker.accel_sigma", [](TrackerOptions& o) { o.accel_sigma = -1; }},
      {"tracker.initial_velocity_sigma", [](TrackerOptions& o) { o.initial_velocity_sigma = std::nan(""); }},
      {"tracker.gate_chi2", [](TrackerOptions& o) { o.gate_chi2 = 0; }},
      {"tracker.gate_distance_m", [](TrackerOptions& o) { o.gate_distance_m = -0.5; }},
      {"tracker.confirm_hits", [](TrackerOptions& o) { o.confirm_hits = 0; }},
      {"tracker.max_misses", [](TrackerOptions& o) { o.max_misses = 0; }},
      {"tracker.tentative_max_misses", [](TrackerOptions& o) { o.tentative_max_misses = 6; }},
      {"tracker.max_tracks", [](TrackerOptions& o) { o.max_tracks = 0; }},
      {"tracker.radius_smoothing", [](TrackerOptions& o) { o.radius_smoothing = 0; }},
  };
  for (const Case& c : cases) {
    TrackerOptions o;
    c.set(o);
    const std::string m = message(o);
    EXPECT_EQ(m.rfind(std::string(c.field) + ": expected", 0), 0u) << m;
    EXPECT_THROW(MultiObjectTracker{o}, InvalidInput);
  }
  TrackerOptions o;
  o.confirm_hits = 0;
  EXPECT_NE(message(o).find("got 0"), std::string::npos) << message(o);
}

}  // namespace
}  // namespace chargenav
