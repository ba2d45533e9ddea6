#include "chargenav/search/config_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <string>
#include <utility>

#include "chargenav/core/error.hpp"

namespace chargenav {

double cell_clearance_with_edge(const GridMap& map, const DistanceField& field, Cell c) noexcept {
  const int edge_cells = std::min(std::min(c.x, map.width() - 1 - c.x), std::min(c.y, map.height() - 1 - c.y));
  const double edge = (edge_cells + 0.5) * map.resolution();
  return std::min(field.clearance(c), edge);
}

namespace {
void check_field(const GridMap& map, const DistanceField& field) {
  if (field.values().size() != map.padded_size() || field.stride() != map.stride())
    throw InvalidInput("the DistanceField was computed for another map (" + std::to_string(field.values().size()) +
                       " padded cells, this " + std::to_string(map.width()) + "x" + std::to_string(map.height()) +
                       " map has " + std::to_string(map.padded_size()) + ")");
}
}  // namespace

ConfigurationSpace ConfigurationSpace::build(const GridMap& map, const DistanceField& field, double radius_m,
                                             std::span<const Cell> carve) {
  if (!std::isfinite(radius_m) || radius_m < 0.0)
    throw InvalidInput("robot_radius_m must be a finite radius >= 0 in metres, got " + std::to_string(radius_m));
  check_field(map, field);
  ConfigurationSpace cs;
  cs.grid_ = map;
  cs.radius_m_ = radius_m;
  if (radius_m <= 0.0) return cs;
  const double need = radius_m - kClearanceSlackM;
  const double res = map.resolution();
  const int w = map.width(), h = map.height();
  // NB: cells closer than R to the edge are those with (k + 0.5) res < R, i.e. a
  // band of ceil(R / res - 0.5) cells; the interior test reads only the field.
  std::size_t blocked = 0;
  for (int y = 0; y < h; ++y) {
    const int ey = std::min(y, h - 1 - y);
    for (int x = 0; x < w; ++x) {
      const Cell c{x, y};
      if (map.blocked(c)) continue;
      const int e = std::min(std::min(x, w - 1 - x), ey);
      const double clr = std::min(field.clearance(c), (e + 0.5) * res);
      if (clr < need) {
        cs.grid_.set_blocked(c, true);
        ++blocked;
      }
    }
  }
  for (Cell c : carve)
    if (map.in_bounds(c) && map.is_free(c) && cs.grid_.blocked(c)) {
      cs.grid_.set_blocked(c, false);
      --blocked;
    }
  cs.blocked_by_radius_ = blocked;
  return cs;
}

std::vector<Cell> escape_zone(const GridMap& map, Cell c, double radius_m) {
  std::vector<Cell> out;
  const double res = map.resolution();
  const int k = static_cast<int>(std::ceil(radius_m / res)) + 1;
  const double r2 = (radius_m / res) * (radius_m / res) * (1.0 + 1e-12);
  for (int dy = -k; dy <= k; ++dy)
    for (int dx = -k; dx <= k; ++dx) {
      const Cell n{c.x + dx, c.y + dy};
      if (double(dx) * dx + double(dy) * dy > r2) continue;
      if (map.in_bounds(n) && map.is_free(n)) out.push_back(n);
    }
  return out;
}

Bottleneck find_bottleneck(const GridMap& map, const DistanceField& field, Cell start, Cell goal) {
  check_field(map, field);
  Bottleneck b;
  if (!map.in_bounds(start) || !map.in_bounds(goal) || map.blocked(start) || map.blocked(goal)) return b;
  const int stride = map.stride();
  const std::uint8_t* occ = map.occupancy();
  // NB: lexicographic labels (bottleneck, then length): among the widest routes the
  // shortest, so the route does not wander and its narrowest point is the real one.
  // Both parts are monotone along a path, so label-setting (Dijkstra) is exact.
  std::vector<double> best(map.padded_size(), -1.0);
  std::vector<double> len(map.padded_size(), std::numeric_limits<double>::infinity());
  std::vector<int> parent(map.padded_size(), -1);
  std::vector<std::uint8_t> done(map.padded_size(), 0);
  auto clr = [&](int idx) { return cell_clearance_with_edge(map, field, map.cell_of(idx)); };
  struct Item {
    double b, neg_len;
    int idx;
    bool operator<(const Item& o) const { return b != o.b ? b < o.b : neg_len < o.neg_len; }
  };
  std::priority_queue<Item> open;  // largest bottleneck first, then shortest
  const int s = map.index(start), g = map.index(goal);
  best[static_cast<std::size_t>(s)] = clr(s);
  len[static_cast<std::size_t>(s)] = 0.0;
  open.push({best[static_cast<std::size_t>(s)], 0.0, s});
  const int d[8][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  while (!open.empty()) {
    const Item it = open.top();
    open.pop();
    const int u = it.idx;
    if (done[static_cast<std::size_t>(u)]) continue;
    done[static_cast<std::size_t>(u)] = 1;
    if (u == g) break;
    for (int k = 0; k < 8; ++k) {
      const int v = u + d[k][1] * stride + d[k][0];
      if (occ[v] != 0 || done[static_cast<std::size_t>(v)]) continue;
      // NB: the blocked border makes every neighbour index of an in-map cell valid.
      if (k >= 4 && (occ[u + d[k][0]] != 0 || occ[u + d[k][1] * stride] != 0)) continue;
      const double bv = std::min(it.b, clr(v));
      const double lv = -it.neg_len + (k >= 4 ? std::numbers::sqrt2 : 1.0);
      const auto vi = static_cast<std::size_t>(v);
      if (bv > best[vi] || (bv == best[vi] && lv < len[vi])) {
        best[vi] = bv;
        len[vi] = lv;
        parent[vi] = u;
        open.push({bv, -lv, v});
      }
    }
  }
  if (!done[static_cast<std::size_t>(g)]) return b;
  b.reachable = true;
  // The narrowest cell on the widest route.
  double lo = std::numeric_limits<double>::infinity();
  int arg = g;
  for (int i = g; i >= 0; i = parent[static_cast<std::size_t>(i)]) {
    const double c = clr(i);
    if (c <= lo) {  // NB: <=: of equal narrow cells, the one nearest the start
      lo = c;
      arg = i;
    }
  }
  b.clearance_m = lo;
  b.point = map.cell_center(map.cell_of(arg));
  b.width_m = 2.0 * lo + map.resolution();
  return b;
}

}  // namespace chargenav
