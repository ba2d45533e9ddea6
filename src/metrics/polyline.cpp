#include "chargenav/metrics/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "chargenav/core/error.hpp"
#include "sampling.hpp"

namespace chargenav {

namespace {

void check_tol(double tol, const char* name) {
  if (!(std::isfinite(tol) && tol >= 0.0)) {
    throw InvalidInput(std::string(name) + " must be a finite number >= 0, got " + std::to_string(tol));
  }
}

/// Menger curvature after rescaling both arms at b to their mean length (Bench-MR).
double equal_arms_curvature(Vec2 a, Vec2 b, Vec2 c) noexcept {
  const Vec2 v1 = a - b;
  const Vec2 v2 = c - b;
  const double n1 = norm(v1);
  const double n2 = norm(v2);
  if (n1 == 0.0 || n2 == 0.0) return 0.0;
  const double m = 0.5 * (n1 + n2);
  return menger_curvature(b + v1 * (m / n1), b, b + v2 * (m / n2));
}

}  // namespace

void validate_path(std::span<const Vec2> path, const char* what) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!std::isfinite(path[i].x) || !std::isfinite(path[i].y)) {
      std::ostringstream os;
      os << what << ": vertex " << i << " is (" << path[i].x << ", " << path[i].y
         << "); path coordinates must be finite";
      throw InvalidInput(os.str());
    }
  }
}

double path_length(std::span<const Vec2> path) {
  validate_path(path, "path_length");
  return detail::polyline_length(path);
}

std::vector<Vec2> remove_consecutive_duplicates(std::span<const Vec2> path, double tol_m) {
  validate_path(path, "remove_consecutive_duplicates");
  check_tol(tol_m, "remove_consecutive_duplicates: tolerance");
  std::vector<Vec2> out;
  if (path.empty()) return out;
  out.reserve(path.size());
  out.push_back(path.front());
  bool last_dropped = false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    last_dropped = !(distance(path[i], out.back()) > tol_m);
    if (!last_dropped) out.push_back(path[i]);
  }
  // NB: keep the true endpoint; a path that collapses to one vertex keeps its start.
  if (last_dropped && out.size() > 1) out.back() = path.back();
  return out;
}

double turn_angle(Vec2 a, Vec2 b, Vec2 c) noexcept {
  const Vec2 u = b - a;
  const Vec2 v = c - b;
  if ((u.x == 0.0 && u.y == 0.0) || (v.x == 0.0 && v.y == 0.0)) return 0.0;
  return std::atan2(std::abs(cross(u, v)), dot(u, v));
}

int turning_points(std::span<const Vec2> path, double threshold_rad, double duplicate_tol_m) {
  if (!(std::isfinite(threshold_rad) && threshold_rad >= 0.0)) {
    throw InvalidInput("turning_points: threshold must be a finite angle >= 0 rad, got " +
                       std::to_string(threshold_rad));
  }
  const std::vector<Vec2> q = remove_consecutive_duplicates(path, duplicate_tol_m);
  int count = 0;
  for (std::size_t i = 1; i + 1 < q.size(); ++i)
    if (turn_angle(q[i - 1], q[i], q[i + 1]) > threshold_rad) ++count;
  return count;
}

int count_turns(std::span<const Vec2> path, double min_turn_rad, double corner_rad, double noise_rad,
                double duplicate_tol_m) {
  for (const auto& [v, name] : {std::pair{min_turn_rad, "min_turn_rad"}, std::pair{corner_rad, "corner_rad"},
                                std::pair{noise_rad, "noise_rad"}})
    if (!(std::isfinite(v) && v >= 0.0))
      throw InvalidInput(std::string("count_turns: ") + name + " must be a finite angle >= 0 rad, got " + std::to_string(v));
  const std::vector<Vec2> q = remove_consecutive_duplicates(path, duplicate_tol_m);
  int count = 0;
  // The run being accumulated: its turning direction (0 = none), total turn and sharp corners.
  int run_sign = 0, run_sharp = 0;
  double run_total = 0.0;
  const auto close_run = [&] {
    if (run_sign != 0) count += run_sharp > 0 ? run_sharp : (run_total >= min_turn_rad ? 1 : 0);
    run_sign = 0;
    run_sharp = 0;
    run_total = 0.0;
  };
  for (std::size_t i = 1; i + 1 < q.size(); ++i) {
    const double theta = turn_angle(q[i - 1], q[i], q[i + 1]);
    if (!(theta > noise_rad)) {
      close_run();
      continue;
    }
    // NB: a reversal (theta = pi) has no side: it is its own run.
    const double c = cross(q[i] - q[i - 1], q[i + 1] - q[i]);
    const int sign = c > 0.0 ? 1 : (c < 0.0 ? -1 : 2);
    if (sign != run_sign || sign == 2) close_run();
    run_sign = sign;
    run_total += theta;
    if (theta >= corner_rad) ++run_sharp;
  }
  close_run();
  return count;
}

double max_tangent_jump(std::span<const Vec2> path, double duplicate_tol_m) {
  const std::vector<Vec2> q = remove_consecutive_duplicates(path, duplicate_tol_m);
  double best = 0.0;
  for (std::size_t i = 1; i + 1 < q.size(); ++i) best = std::max(best, turn_angle(q[i - 1], q[i], q[i + 1]));
  return best;
}

double menger_curvature(Vec2 a, Vec2 b, Vec2 c) noexcept {
  const double ab = distance(a, b);
  const double bc = distance(b, c);
  const double ca = distance(c, a);
  const double denom = ab * bc * ca;
  if (!(denom > 0.0)) return 0.0;
  // 4 * area = 2 * |cross|.
  return 2.0 * std::abs(cross(b - a, c - a)) / denom;
}

std::vector<double> vertex_curvatures(std::span<const Vec2> path, CurvatureFormula formula,
                                      double duplicate_tol_m) {
  const std::vector<Vec2> q = remove_consecutive_duplicates(path, duplicate_tol_m);
  std::vector<double> k;
  if (q.size() < 3) return k;
  k.reserve(q.size() - 2);
  for (std::size_t i = 1; i + 1 < q.size(); ++i) {
    const Vec2 a = q[i - 1], b = q[i], c = q[i + 1];
    // A back-step a-b-a has no circle through its points (Bench-MR skips it).
    if (!(distance(a, c) > duplicate_tol_m)) {
      k.push_back(0.0);
      continue;
    }
    k.push_back(formula == CurvatureFormula::menger ? menger_curvature(a, b, c)
                                                    : equal_arms_curvature(a, b, c));
  }
  return k;
}

double max_curvature(std::span<const Vec2> path, CurvatureFormula formula, double duplicate_tol_m) {
  const std::vector<double> k = vertex_curvatures(path, formula, duplicate_tol_m);
  return k.empty() ? 0.0 : *std::max_element(k.begin(), k.end());
}

double ompl_smoothness(std::span<const Vec2> path) {
  validate_path(path, "ompl_smoothness");
  // Mirrors ompl/geometric/src/PathGeometric.cpp, PathGeometric::smoothness():
  // the distance is RealVectorStateSpace's L2 norm, sqrt(dx^2 + dy^2).
  const auto dist = [](Vec2 p, Vec2 q) {
    const double dx = p.x - q.x;
    const double dy = p.y - q.y;
    return std::sqrt(dx * dx + dy * dy);
  };
  double s = 0.0;
  if (path.size() > 2) {
    double a = dist(path[0], path[1]);
    for (std::size_t i = 2; i < path.size(); ++i) {
      const double b = dist(path[i - 1], path[i]);
      const double c = dist(path[i - 2], path[i]);
      const double acos_value = (a * a + b * b - c * c) / (2.0 * a * b);
      // NB: NaN (a or b == 0) fails both comparisons and is skipped, as in OMPL.
      if (acos_value > -1.0 && acos_value < 1.0) {
        const double angle = std::numbers::pi - std::acos(acos_value);
        const double k = 2.0 * angle / (a + b);
        s += k * k;
      }
      a = b;
    }
  }
  return s;
}

std::vector<Vec2> resample_by_arclength(std::span<const Vec2> path, double step) {
  validate_path(path, "resample_by_arclength");
  const double length = detail::polyline_length(path);
  detail::check_sample_step(step, length, "resample_by_arclength");
  std::vector<Vec2> out;
  if (path.empty()) return out;
  out.reserve(static_cast<std::size_t>(length / step) + 2);
  detail::for_each_arclength_sample(path, step, length, [&](Vec2 p, double) { out.push_back(p); });
  return out;
}

}  // namespace chargenav
