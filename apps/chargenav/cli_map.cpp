/// The map flags, coordinate parsing and the map's description of every command (cli_common.hpp).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "chargenav/core/error.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

void MapArgs::add(CLI::App& app) {
  app.add_option("map", path, "Map file: MovingAI .map, ROS .yaml (+ .pgm), BARN .npy, or text grid .txt")
      ->required();
  app.add_option("--unknown", unknown, "ROS maps: unknown cells are 'blocked' or 'free'")
      ->check(CLI::IsMember({"blocked", "free"}))
      ->capture_default_str();
  app.add_option("--npy-resolution", npy_resolution, "Resolution (m/cell) of .npy grids")
      ->capture_default_str();
}

LoadedMap MapArgs::load() const {
  MapLoadOptions opt;
  opt.unknown = unknown == "free" ? UnknownCells::free : UnknownCells::blocked;
  opt.npy_resolution_m = npy_resolution;
  LoadedMap m = load_map(path, opt);
  if (m.ros_image)
    for (const std::string& note : near_threshold_notes(*m.ros_image))
      std::cerr << "chargenav: note: " << m.source << ": " << note << "\n";
  return m;
}

void note_point_robot(const GridMap& map, double robot_radius_m) {
  if (robot_radius_m > 0.0 || map.resolution() >= 0.5) return;
  std::cerr << "chargenav: note: planning for a point robot on a " << fmt(map.resolution(), 3)
            << " m map: the path may pass " << fmt(0.5 * map.resolution(), 3)
            << " m from walls; pass --robot-radius-m R or --footprint L,W (docs/real_maps.md)\n";
}

Vec2 parse_xy(const std::string& text, const std::string& what) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) {
    throw InvalidInput(what + ": expected X,Y (two numbers separated by a comma), got '" + text + "'");
  }
  auto parse = [&](const std::string& s) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != s.size() || !std::isfinite(v)) {
      throw InvalidInput(what + ": '" + s + "' is not a finite number (expected X,Y)");
    }
    return v;
  };
  return {parse(text.substr(0, comma)), parse(text.substr(comma + 1))};
}

Cell resolve_cell(const LoadedMap& map, const std::optional<std::string>& flag, bool cells,
                  const std::optional<Cell>& from_file, const std::string& what) {
  if (!flag) {
    if (from_file) return *from_file;
    throw InvalidInput("no " + what + " given: pass --" + what + " X,Y (the map file '" + map.source +
                       "' marks none)");
  }
  const Vec2 v = parse_xy(*flag, "--" + what);
  Cell c;
  if (cells) {
    if (v.x != std::floor(v.x) || v.y != std::floor(v.y)) {
      throw InvalidInput("--" + what + " with --cells takes whole column,row indices, got '" + *flag + "'");
    }
    c = {static_cast<int>(std::clamp(v.x, -1e9, 1e9)), static_cast<int>(std::clamp(v.y, -1e9, 1e9))};
  } else {
    c = map.grid.world_to_cell(v);
  }
  if (!map.grid.in_bounds(c)) {
    std::ostringstream s;
    s << "--" << what << " " << *flag << (cells ? " (cell)" : " (m)") << " is off the map ("
      << map.grid.width() << "x" << map.grid.height() << " cells";
    if (!cells) {
      s << ", x in [" << map.grid.origin().x << ", " << map.grid.origin().x + map.grid.width() * map.grid.resolution()
        << "), y in [" << map.grid.origin().y << ", "
        << map.grid.origin().y + map.grid.height() * map.grid.resolution() << ") m";
    }
    s << ")";
    throw InvalidInput(s.str());
  }
  // A blocked endpoint: say where (world and cell) and what the cell is.
  if (const std::string why = endpoint_cell_problem(map, c); !why.empty()) {
    const std::string where = point_and_cell(cells ? map.grid.cell_center(c) : v, c);
    throw InvalidInput("--" + what + " " + where + " " + why +
                       (map.is_unknown(c) ? " (--unknown free treats unknown cells as free)" : ""));
  }
  return c;
}

void EndpointArgs::add(CLI::App& app) {
  app.add_option("--start", start, "Start X,Y in world metres (with --cells: column,row); default: the map's S mark");
  app.add_option("--goal", goal, "Goal X,Y in world metres (with --cells: column,row); default: the map's G mark");
  app.add_flag("--cells", cells, "--start/--goal are 0-based column,row cell indices (row 0 = bottom)");
}

std::pair<Cell, Cell> EndpointArgs::resolve(const LoadedMap& map) const {
  const Cell s = resolve_cell(map, start, cells, map.start, "start");
  return {s, resolve_cell(map, goal, cells, map.goal, "goal")};
}

std::string describe_map(const LoadedMap& m) {
  std::ostringstream s;
  s << m.source << " (" << m.grid.width() << "x" << m.grid.height() << " cells, " << m.grid.resolution()
    << " m/cell, " << fmt(100.0 * m.grid.obstacle_ratio(), 1) << " % obstacles";
  if (const auto& r = m.ros_image) {
    s << "; image: " << r->free << " free, " << r->occupied << " occupied, " << r->unknown << " unknown pixels"
      << (r->unknown > 0 ? (r->unknown_blocked ? " (unknown blocked)" : " (unknown free)") : "");
    if (r->near_free + r->near_occupied > 0)
      s << ", " << r->near_free + r->near_occupied << " of them near a threshold, see the notes";
  }
  s << ")";
  return s.str();
}

}  // namespace chargenav::cli
