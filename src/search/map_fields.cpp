/// MapFields: the clearance, Ob and E a planner reads, computed once per map.
#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <thread>
#include <utility>

#include "chargenav/core/error.hpp"
#include "chargenav/core/memory.hpp"
#include "chargenav/search/planner.hpp"

namespace chargenav {

namespace {

/// Ob and E of `opt.improved` into `f`.
void compute_obstacle_fields(const GridMap& map, const SearchOptions& opt, MapFields& f) {
  const ImprovedOptions& im = opt.improved;
  DensityOptions dopt;
  dopt.radius_m = im.density_radius_m;
  dopt.outside_is_obstacle = im.ob.outside_is_obstacle;
  InfluenceAndDensity both = compute_influence_and_density(map, im.ob, dopt);
  f.influence = std::move(both.influence);
  f.density = std::move(both.density);
  f.influence_options = im.ob;
  f.ob_scale = im.ob_scale;
}

/// f's Ob and E folded into f.improved_terms. `terms` is the storage to use (empty,
/// or already populated for this map's padded size on another thread:
/// MapFields::compute), moved into f.
void fold_improved_terms(const GridMap& map, const SearchOptions& opt, MapFields& f,
                         std::vector<MapFields::ImprovedTerms>&& terms) {
  const ImprovedOptions& im = opt.improved;
  f.improved_terms = std::move(terms);
  detail::assign_filled(f.improved_terms, map.padded_size(), MapFields::ImprovedTerms{1.0, 0.0});
  // NB: E = count * scale with an integer count (grid/fields.hpp), so exp(-E^2) is
  // a table over the counts that occur: no exp() per cell.
  std::uint32_t max_count = 0;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) max_count = std::max(max_count, f.density.count_at_index(map.index({x, y})));
  std::vector<double> exp_table(static_cast<std::size_t>(max_count) + 1);
  for (std::uint32_t k = 0; k <= max_count; ++k) {
    const double e = static_cast<double>(k) * f.density.scale();
    exp_table[k] = std::exp(-e * e);
  }
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) {
      const int i = map.index({x, y});
      f.improved_terms[static_cast<std::size_t>(i)] = {exp_table[f.density.count_at_index(i)],
                                                       im.ob_scale * f.influence.at_index(i)};
    }
}

}  // namespace

void MapFields::update(const GridMap& map, std::span<const Cell> new_obstacles) {
  if (!has_obstacle_fields() || padded_size != map.padded_size())
    throw InvalidInput("MapFields::update: fields without Ob and E, or of another map size (padded size " +
                       std::to_string(padded_size) + ", the map's is " + std::to_string(map.padded_size()) + ")");
  if (new_obstacles.empty()) return;
  influence.update(map, new_obstacles);
  density.update(map, new_obstacles);
  // The box whose terms changed: the new cells' bounding box grown by both radii.
  const double t = influence_options.truncation_radius_m;
  const bool local = t > 0.0 && std::isfinite(t);
  int x0 = 0, y0 = 0, x1 = map.width() - 1, y1 = map.height() - 1;
  if (local) {
    const int reach = static_cast<int>(std::ceil(std::max(t, density.radius_m()) / map.resolution())) + 1;
    x0 = x1 = new_obstacles.front().x;
    y0 = y1 = new_obstacles.front().y;
    for (const Cell& c : new_obstacles) {
      x0 = std::min(x0, c.x);
      x1 = std::max(x1, c.x);
      y0 = std::min(y0, c.y);
      y1 = std::max(y1, c.y);
    }
    x0 = std::max(0, x0 - reach);
    y0 = std::max(0, y0 - reach);
    x1 = std::min(map.width() - 1, x1 + reach);
    y1 = std::min(map.height() - 1, y1 + reach);
  }
  // NB: the same expressions as fold_improved_terms (exp(-E^2) of E = count * scale).
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const int i = map.index({x, y});
      const double e = static_cast<double>(density.count_at_index(i)) * density.scale();
      improved_terms[static_cast<std::size_t>(i)] = {std::exp(-e * e), ob_scale * influence.at_index(i)};
    }
  map_fingerprint = map.fingerprint();
}

MapFields MapFields::compute_for_search(const GridMap& map, const SearchOptions& opt) {
  validate(opt);
  MapFields f;
  f.padded_size = map.padded_size();
  f.map_fingerprint = map.fingerprint();
  if (needs_obstacle_fields(opt)) {
    compute_obstacle_fields(map, opt, f);
    fold_improved_terms(map, opt, f, {});
  }
  return f;
}

MapFields MapFields::compute(const GridMap& map, const SearchOptions& opt) {
  // NB: on large maps the distance field is computed on a second thread while Ob and
  // E are (both read the map only), and that thread then populates the storage of
  // the improved terms (first-touching 16 B per cell costs about as much as the EDT
  // on the VMs measured, docs/performance.md); below 2^20 cells a thread costs more
  // than it saves.
  if (needs_obstacle_fields(opt) && map.cell_count() >= (std::size_t{1} << 20)) {
    validate(opt);
    DistanceField clearance;
    std::vector<ImprovedTerms> terms;
    std::exception_ptr error;
    std::thread t([&] {
      try {
        clearance = DistanceField::compute(map);
        detail::assign_filled(terms, map.padded_size(), ImprovedTerms{1.0, 0.0});
      } catch (...) {
        error = std::current_exception();
      }
    });
    MapFields f;
    f.padded_size = map.padded_size();
    f.map_fingerprint = map.fingerprint();
    try {
      compute_obstacle_fields(map, opt, f);
    } catch (...) {
      t.join();
      throw;
    }
    t.join();
    if (error) std::rethrow_exception(error);
    fold_improved_terms(map, opt, f, std::move(terms));
    f.clearance = std::move(clearance);
    return f;
  }
  MapFields f = compute_for_search(map, opt);
  f.clearance = DistanceField::compute(map);
  return f;
}

}  // namespace chargenav
