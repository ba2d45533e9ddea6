/// Reading scenario files (docs/scenarios.md): the declared options through the
/// declared YAML reader (yaml_reader.hpp), the rest (map, poses, obstacles) by hand.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/sim/scenario.hpp"
#include "yaml_reader.hpp"

namespace chargenav {

namespace fs = std::filesystem;

namespace {

using Reader = detail::YamlReader;

/// Wraps a library validation (InvalidInput) into a ParseError at `n`'s line.
template <class F>
void checked(const Reader& rd, const YAML::Node& n, const std::string& field, F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    rd.fail(n, field, e.what());
  }
}

// --- declared sections -------------------------------------------------------

/// An override block (global, smoothing, dwa, fusion): the declared reader, then each
/// section's library validation at that section's line, then the whole.
void read_override(const Reader& rd, const YAML::Node& n, const std::string& p, FusionOptions& f,
                   const std::vector<std::string>& extra = {}) {
  rd.read(n, p, fusion_option_set(), f, extra);
  // NB: a turning radius the file (or --set) gives holds on fine grids too, unless it
  //     gives the fine-grid one as well (keep_given_turning_radius; docs/cli.md).
  if (const YAML::Node sm = n["smoothing"]; sm && sm.IsMap())
    keep_given_turning_radius(f.smooth, static_cast<bool>(sm["min_turning_radius_m"]),
                              static_cast<bool>(sm["fine_grid_min_turning_radius_m"]));
  const std::string q = p + ".";
  if (n["global"]) checked(rd, n["global"], q + "global", [&] { validate(f.search); });
  if (n["smoothing"]) checked(rd, n["smoothing"], q + "smoothing", [&] { validate_smooth_options(f.smooth); });
  if (n["dwa"]) checked(rd, n["dwa"], q + "dwa", [&] { f.dwa.validate(); });
  checked(rd, n, p, [&] { f.validate(); });
}

/// The names of the variants so far, in order.
std::vector<std::string> variant_names(const Scenario& sc) {
  std::vector<std::string> names;
  for (const FusionVariant& v : sc.variants) names.push_back(v.name);
  return names;
}

/// The file's `variants` block: NAME: {base: a variant before it, <the keys of an
/// override block>}, each the base's options (overrides applied) with its keys on top.
void read_own_variants(const Reader& rd, const YAML::Node& vs, Scenario& sc) {
  if (!vs.IsMap())
    rd.fail(vs, "variants", "expected a mapping NAME: {base: traditional | improved | a variant above it, "
                            "<the keys of overrides.improved>}");
  for (auto it = vs.begin(); it != vs.end(); ++it) {
    const std::string name = rd.string(it->first, "variants");
    const std::string q = "variants." + name;
    const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!plain) rd.fail(it->first, q, "a variant's name is letters, digits, '_' and '-'");
    const std::vector<std::string> names = variant_names(sc);
    if (std::find(names.begin(), names.end(), name) != names.end())
      rd.fail(it->first, q,
              name == "traditional" || name == "improved"
                  ? "'" + name + "' is a preset: change its options under overrides." + name + ", or give this variant another name"
                  : "a second variant called '" + name + "'");
    const YAML::Node n = it->second;
    if (!n.IsMap() || !n["base"]) {
      std::string known;
      for (const std::string& k : names) known += (known.empty() ? "" : ", ") + k;
      rd.fail(n, q + ".base", "required: the variant it starts from (" + known + ")");
    }
    const std::string base = rd.choice(n["base"], q + ".base", names);
    FusionVariant v{name, sc.variant(base).options};
    read_override(rd, n, q, v.options, {"base"});
    sc.variants.push_back(std::move(v));
  }
}

/// Section 4 of a scenario: the presets with the overrides (common first, then the
/// preset's own), the file's own variants, then the default one (`preset`).
void read_variants(const Reader& rd, const YAML::Node& root, Scenario& sc) {
  const double T = sc.episode.control_period_s;
  sc.variants = preset_variants(T);
  FusionOptions& traditional = sc.variant("traditional").options;
  FusionOptions& improved = sc.variant("improved").options;
  if (const YAML::Node ov = root["overrides"]) {
    rd.keys(ov, "overrides", {"common", "traditional", "improved"});
    if (ov["common"]) {
      read_override(rd, ov["common"], "overrides.common", traditional);
      read_override(rd, ov["common"], "overrides.common", improved);
    }
    if (ov["traditional"]) read_override(rd, ov["traditional"], "overrides.traditional", traditional);
    if (ov["improved"]) read_override(rd, ov["improved"], "overrides.improved", improved);
  }
  // NB: the references above die here (the list grows).
  if (const YAML::Node vs = root["variants"]) read_own_variants(rd, vs, sc);
  for (FusionVariant& v : sc.variants) v.options.dwa.control_period_s = T;
  if (root["preset"]) sc.default_variant = rd.choice(root["preset"], "preset", variant_names(sc));
}

/// The robot: `kind` is required; a footprint's shape decides which sizes it takes.
RobotModel read_robot(const Reader& rd, const YAML::Node& n) {
  if (!n) throw ParseError(rd.file(), 0, "field 'robot': required (kind, footprint, limits)");
  if (n.IsMap() && !n["kind"]) rd.fail(n, "robot.kind", "required: mecanum or differential");
  RobotModel r;
  rd.read(n, "robot", robot_option_set(), r);
  if (const YAML::Node f = n["footprint"]) {
    const std::string q = "robot.footprint";
    if (!f["shape"]) rd.fail(f, q + ".shape", "required: circle or rectangle");
    if (r.footprint.shape == FootprintShape::circle) {
      if (!f["radius_m"]) rd.fail(f, q + ".radius_m", "required for a circle footprint");
      if (f["length_m"] || f["width_m"] || f["covering_circles"] || f["covering_rows"])
        rd.fail(f, q, "a circle footprint takes radius_m only");
    } else {
      if (!f["length_m"] || !f["width_m"]) rd.fail(f, q, "a rectangle footprint needs length_m and width_m");
      if (f["radius_m"]) rd.fail(f["radius_m"], q + ".radius_m", "a rectangle footprint takes length_m and width_m");
    }
  }
  if (n["mecanum"] && r.kind != DriveKind::mecanum) rd.fail(n["mecanum"], "robot.mecanum", "only for kind: mecanum");
  if (n["diff"] && r.kind != DriveKind::differential) rd.fail(n["diff"], "robot.diff", "only for kind: differential");
  checked(rd, n, "robot", [&] { r.validate(); });
  return r;
}

/// `NAME=VALUE` (ScenarioLoadOptions::settings) written into the file's tree, so it is
/// read, checked and reported exactly like the same key in the file.
void apply_setting(YAML::Node root, const std::string& setting, const std::string& file) {
  const std::size_t eq = setting.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ParseError(file, 0, "setting '" + setting + "': expected NAME=VALUE (a scenario key path, docs/scenarios.md)");
  const std::string name = setting.substr(0, eq);
  YAML::Node cur;
  cur.reset(root);
  std::size_t start = 0;
  for (std::size_t dot = name.find('.'); dot != std::string::npos; dot = name.find('.', start)) {
    const std::string part = name.substr(start, dot - start);
    YAML::Node child = cur[part];
    if (child.IsDefined() && !child.IsNull() && !child.IsMap())
      throw ParseError(file, 0, "setting '" + setting + "': '" + name.substr(0, dot) + "' is not a section");
    if (!child.IsDefined() || child.IsNull()) cur[part] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[part];
    cur.reset(next);
    start = dot + 1;
  }
  cur[name.substr(start)] = setting.substr(eq + 1);
  // NB: marked, so that it overrides the file's key under the field's other name
  //     (OptionSpec::alias) instead of counting as both given (YamlReader::declared).
  YAML::Node set = cur[name.substr(start)];
  set.SetTag(std::string(detail::kSettingTag));
}

// --- paths -----------------------------------------------------------------

/// The folder `${CHARGENAV_SHARED_DATA}` stands for: the option, else the environment
/// variable, else A/data/third_party for the nearest ancestor A of the scenario's folder
/// that has one (the repository's own copy, or an installed copy with the same layout),
/// so a clone needs nothing beside it. Empty when none applies.
std::string shared_data_dir(const ScenarioLoadOptions& opt, const std::string& base_dir) {
  if (!opt.shared_data_dir.empty()) return opt.shared_data_dir;
  if (const char* e = std::getenv("CHARGENAV_SHARED_DATA"); e != nullptr && *e != '\0') return e;
  std::error_code ec;
  fs::path d = fs::absolute(base_dir.empty() ? fs::path(".") : fs::path(base_dir), ec).lexically_normal();
  for (; !d.empty(); d = d.parent_path()) {
    const fs::path candidate = d / "data" / "third_party";
    if (fs::is_directory(candidate, ec)) return candidate.string();
    if (d == d.parent_path()) break;
  }
  return {};
}

std::string resolve_path(const Reader& rd, const YAML::Node& n, const std::string& field, const std::string& base_dir,
                         const ScenarioLoadOptions& opt) {
  std::string s = rd.string(n, field);
  const std::string var = "${CHARGENAV_SHARED_DATA}";
  if (const auto pos = s.find(var); pos != std::string::npos) {
    const std::string dir = shared_data_dir(opt, base_dir);
    if (dir.empty())
      rd.fail(n, field, "cannot resolve ${CHARGENAV_SHARED_DATA}: no folder data/third_party above the scenario; "
                        "set the environment variable CHARGENAV_SHARED_DATA (or --shared-data) to the folder "
                        "holding barn/, movingai/ and ros/");
    s.replace(pos, var.size(), dir);
  }
  fs::path p(s);
  if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
  return p.lexically_normal().string();
}

/// Pads `g` with free cells; the origin moves so world coordinates are unchanged.
GridMap pad_map(const GridMap& g, int l, int r, int b, int t) {
  const double res = g.resolution();
  GridMap out(g.width() + l + r, g.height() + b + t, res, Vec2{g.origin().x - l * res, g.origin().y - b * res});
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.blocked(Cell{x, y})) out.set_blocked(Cell{x + l, y + b}, true);
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------

namespace {
/// Byte offset of the first byte that is not part of valid UTF-8 (RFC 3629: no
/// overlong forms, surrogates or code points above U+10FFFF), or npos.
std::size_t first_invalid_utf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned c = p[i];
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c < 0x80) len = 1;
    else if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) { len = 3; if (c == 0xE0) lo = 0xA0; if (c == 0xED) hi = 0x9F; }
    else if (c >= 0xF0 && c <= 0xF4) { len = 4; if (c == 0xF0) lo = 0x90; if (c == 0xF4) hi = 0x8F; }
    else return i;
    if (len > n - i) return i;
    for (std::size_t k = 1; k < len; ++k) {
      const unsigned b = p[i + k];
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return i;
    }
    i += len;
  }
  return std::string::npos;
}
}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& name, const std::string& base_dir,
                        const ScenarioLoadOptions& opt) {
  const Reader rd(name);
  // NB: YAML text is Unicode; invalid UTF-8 in a name would otherwise reach the
  // JSON of traces and --json output, whose writer refuses it (found by fuzz_scenario).
  if (const std::size_t bad = first_invalid_utf8(yaml_text); bad != std::string::npos) {
    const int line = 1 + static_cast<int>(std::count(yaml_text.begin(), yaml_text.begin() + static_cast<std::ptrdiff_t>(bad), '\n'));
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(yaml_text[bad]));
    throw ParseError(name, line, std::string("invalid UTF-8 (byte ") + byte + "): scenario files must be UTF-8 text");
  }
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ParseError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax error: " + e.msg);
  }
  if (!root || root.IsNull()) throw ParseError(name, 0, "empty scenario file");
  if (!root.IsMap()) rd.fail(root, "", "expected a mapping (key: value lines)");
  for (const std::string& setting : opt.settings) apply_setting(root, setting, name);
  // NB: the root's keys: the episode's declared options (episode_option_set) and these.
  Scenario sc;
  WorldSpec world;  // NB: built here, then shared read-only (sc.set_world) before the final checks
  Task& task = sc.task;
  rd.read(root, "", episode_option_set(), sc.episode,
          {"name", "description", "map", "map_options", "barn_path", "start", "goal", "robot", "preset", "overrides",
           "variants", "seed", "unknown_obstacles", "moving_obstacles"});
  sc.source = name;
  sc.name = root["name"] ? rd.string(root["name"], "name") : fs::path(name).stem().string();
  if (root["description"]) sc.description = rd.string(root["description"], "description");

  // 1. The map (as loaded), then padding.
  if (!root["map"]) throw ParseError(name, 0, "field 'map': required (the map file, relative to the scenario)");
  MapLoadOptions mlo;
  int pad[4] = {0, 0, 0, 0};
  if (const YAML::Node mo = root["map_options"]) {
    rd.keys(mo, "map_options", {"npy_resolution_m", "unknown", "pad_cells"});
    if (mo["npy_resolution_m"]) mlo.npy_resolution_m = rd.positive(mo["npy_resolution_m"], "map_options.npy_resolution_m");
    if (mo["unknown"])
      mlo.unknown = rd.choice(mo["unknown"], "map_options.unknown", {"blocked", "free"}) == "free" ? UnknownCells::free
                                                                                                   : UnknownCells::blocked;
    if (const YAML::Node pc = mo["pad_cells"]) {
      if (!pc.IsSequence() || pc.size() != 4)
        rd.fail(pc, "map_options.pad_cells", "expected [left, right, bottom, top] (free cells added on each side)");
      for (std::size_t i = 0; i < 4; ++i)
        pad[i] = static_cast<int>(rd.integer(pc[i], "map_options.pad_cells[" + std::to_string(i) + "]", 0, 10000));
    }
  }
  world.map_source = resolve_path(rd, root["map"], "map", base_dir, opt);
  LoadedMap lm;
  try {
    lm = load_map(world.map_source, mlo);
  } catch (const ParseError& e) {
    rd.fail(root["map"], "map", std::string("cannot load the map: ") + e.what());
  } catch (const InvalidInput& e) {
    rd.fail(root["map"], "map", std::string("cannot load the map: ") + e.what());
  }
  const GridMap loaded = lm.grid;
  world.known = pad_map(loaded, pad[0], pad[1], pad[2], pad[3]);
  // Cells in the scenario file refer to the map as loaded (before padding).
  auto cell_to_padded = [&](Cell c) { return Cell{c.x + pad[0], c.y + pad[2]}; };
  auto loaded_cell_ok = [&](Cell c) { return loaded.in_bounds(c); };

  // 2. Start and goal.
  std::optional<Cell> barn_start, barn_goal;
  if (const YAML::Node bp = root["barn_path"]) {
    const std::string file = resolve_path(rd, bp, "barn_path", base_dir, opt);
    std::vector<Cell> cells;
    try {
      cells = load_barn_path(file, loaded.height());
    } catch (const std::exception& e) {
      rd.fail(bp, "barn_path", std::string("cannot load the BARN path: ") + e.what());
    }
    if (cells.empty()) rd.fail(bp, "barn_path", "the path file holds no cell");
    for (const Cell& c : {cells.front(), cells.back()})
      if (!loaded_cell_ok(c)) rd.fail(bp, "barn_path", "the path's end cells lie off the map");
    barn_start = cells.front();
    barn_goal = cells.back();
  }
  auto read_pose = [&](const char* field, const std::optional<Cell>& from_barn, const std::optional<Cell>& from_map) {
    Pose2 p;
    const YAML::Node n = root[field];
    std::optional<Cell> cell;
    bool have_xy = false;
    if (n) {
      rd.keys(n, field, {"x", "y", "cell", "theta_deg"});
      if (n["cell"] && (n["x"] || n["y"])) rd.fail(n, field, "give either x and y (metres) or cell, not both");
      if (n["x"] || n["y"]) {
        if (!n["x"] || !n["y"]) rd.fail(n, field, "needs both x and y (metres)");
        p.x = rd.number(n["x"], std::string(field) + ".x");
        p.y = rd.number(n["y"], std::string(field) + ".y");
        have_xy = true;
      } else if (const YAML::Node c = n["cell"]) {
        if (!c.IsSequence() || c.size() != 2) rd.fail(c, std::string(field) + ".cell", "expected [column, row] (row 0 = bottom)");
        const Cell cc{static_cast<int>(rd.integer(c[0], std::string(field) + ".cell[0]", -1000000000, 1000000000)),
                      static_cast<int>(rd.integer(c[1], std::string(field) + ".cell[1]", -1000000000, 1000000000))};
        if (!loaded_cell_ok(cc)) rd.fail(c, std::string(field) + ".cell", "lies off the map");
        cell = cc;
      }
      if (n["theta_deg"]) {
        p.theta = wrap_angle(rd.number(n["theta_deg"], std::string(field) + ".theta_deg") * std::numbers::pi / 180.0);
        if (std::string(field) == "goal") task.goal_heading = true;
      }
    }
    if (!have_xy && !cell) cell = from_barn ? from_barn : from_map;
    if (!have_xy) {
      if (!cell)
        throw ParseError(name, n ? Reader::line_of(n) : 0,
                         std::string("field '") + field + "': required (x/y or cell), and neither barn_path nor the map gives one");
      const Vec2 c = world.known.cell_center(cell_to_padded(*cell));
      p.x = c.x;
      p.y = c.y;
    }
    return p;
  };
  task.start = read_pose("start", barn_start, lm.start);
  task.goal = read_pose("goal", barn_goal, lm.goal);

  // 3. Robot and episode settings.
  sc.robot = read_robot(rd, root["robot"]);
  EpisodeOptions& eo = sc.episode;
  // NB: the episode's length (cycles, physics steps) is checked here, before anything
  // is planned or allocated for it, at the line of the field that is out of bounds.
  try {
    eo.validate();
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    const std::size_t colon = m.find(": ");
    if (m.rfind("episode.", 0) != 0 || colon == std::string::npos) throw ParseError(name, 0, m);
    const std::string field = m.substr(8, colon - 8);
    const YAML::Node at = root[field.substr(0, field.find('.'))];
    throw ParseError(name, Reader::line_of(at), "field '" + field + "': " + m.substr(colon + 2));
  }
  if (root["seed"]) sc.seed = static_cast<std::uint64_t>(rd.integer(root["seed"], "seed", 0, std::numeric_limits<long long>::max()));

  // 4. The variants: the presets with the overrides, the file's own, the default one.
  read_variants(rd, root, sc);

  // 5. Unknown obstacles.
  if (const YAML::Node uo = root["unknown_obstacles"]) {
    if (!uo.IsSequence()) rd.fail(uo, "unknown_obstacles", "expected a list of {cells: [c0, r0, c1, r1]} or {box: [x0, y0, x1, y1]}");
    std::set<std::pair<int, int>> added;
    for (std::size_t i = 0; i < uo.size(); ++i) {
      const YAML::Node e = uo[i];
      const std::string q = "unknown_obstacles[" + std::to_string(i) + "]";
      rd.keys(e, q, {"cells", "box", "name"});
      if (static_cast<bool>(e["cells"]) == static_cast<bool>(e["box"])) rd.fail(e, q, "give exactly one of cells or box");
      std::vector<Cell> cells;
      if (e["cells"]) {
        const auto v = rd.numbers(e["cells"], q + ".cells", 4);
        for (double d : v)
          if (d != std::floor(d)) rd.fail(e["cells"], q + ".cells", "cell indices must be integers");
        const Cell a{static_cast<int>(std::min(v[0], v[2])), static_cast<int>(std::min(v[1], v[3]))};
        const Cell b{static_cast<int>(std::max(v[0], v[2])), static_cast<int>(std::max(v[1], v[3]))};
        if (!loaded_cell_ok(a) || !loaded_cell_ok(b)) rd.fail(e["cells"], q + ".cells", "the rectangle leaves the map");
        for (int y = a.y; y <= b.y; ++y)
          for (int x = a.x; x <= b.x; ++x) cells.push_back(cell_to_padded(Cell{x, y}));
      } else {
        const auto v = rd.numbers(e["box"], q + ".box", 4);
        const Vec2 lo{std::min(v[0], v[2]), std::min(v[1], v[3])}, hi{std::max(v[0], v[2]), std::max(v[1], v[3])};
        if (!(hi.x > lo.x && hi.y > lo.y)) rd.fail(e["box"], q + ".box", "the box has no area");
        const GridMap& g = world.known;
        const double res = g.resolution();
        bool any = false;
        for (int y = 0; y < g.height(); ++y)
          for (int x = 0; x < g.width(); ++x) {
            const Vec2 clo{g.origin().x + x * res, g.origin().y + y * res};
            if (clo.x < hi.x - 1e-9 && clo.x + res > lo.x + 1e-9 && clo.y < hi.y - 1e-9 && clo.y + res > lo.y + 1e-9) {
              cells.push_back(Cell{x, y});
              any = true;
            }
          }
        if (!any) rd.fail(e["box"], q + ".box", "covers no cell of the map");
      }
      // NB: an obstacle wholly inside the map's walls would be dropped without a
      //     trace (a scenario copied to another map, docs/real_maps.md): an error that
      //     names it; one that only touches a wall keeps its free part.
      const std::string label = q + (e["name"] ? " '" + rd.string(e["name"], q + ".name") + "'" : std::string());
      if (e["box"]) {
        const auto v = rd.numbers(e["box"], q + ".box", 4);
        const GridMap& g = world.known;
        const Vec2 edge_lo = g.origin(), edge_hi{g.origin().x + g.width() * g.resolution(), g.origin().y + g.height() * g.resolution()};
        if (std::min(v[0], v[2]) < edge_lo.x - 1e-9 || std::max(v[0], v[2]) > edge_hi.x + 1e-9 ||
            std::min(v[1], v[3]) < edge_lo.y - 1e-9 || std::max(v[1], v[3]) > edge_hi.y + 1e-9)
          rd.fail(e["box"], q + ".box",
                  label + ", box [" + fmt(v[0]) + ", " + fmt(v[1]) + ", " + fmt(v[2]) + ", " + fmt(v[3]) +
                      "] m, reaches off the map (x in [" + fmt(edge_lo.x) + ", " + fmt(edge_hi.x) + "], y in [" + fmt(edge_lo.y) +
                      ", " + fmt(edge_hi.y) + "] m)");
      }
      std::size_t fresh = 0;
      for (const Cell& c : cells) {
        if (world.known.blocked(c)) continue;  // already a known obstacle
        ++fresh;
        if (added.insert({c.x, c.y}).second) world.unknown_cells.push_back(c);
      }
      if (fresh == 0) {
        const Vec2 lo = world.known.cell_center(cells.front()), hi = world.known.cell_center(cells.back());
        rd.fail(e, q, label + " (cells (" + std::to_string(cells.front().x) + ", " + std::to_string(cells.front().y) + ") to (" +
                          std::to_string(cells.back().x) + ", " + std::to_string(cells.back().y) + "), centres (" + fmt(lo.x) +
                          ", " + fmt(lo.y) + ") to (" + fmt(hi.x) + ", " + fmt(hi.y) +
                          ") m) lies wholly inside the map's obstacles: it would change nothing; move it or remove it");
      }
    }
  }

  // 6. Moving obstacles.
  if (const YAML::Node mv = root["moving_obstacles"]) {
    if (!mv.IsSequence()) rd.fail(mv, "moving_obstacles", "expected a list of obstacles");
    GridMap truth;  // the true static world and its field, for the walkers' routes (once)
    std::optional<DistanceField> route_field;
    for (std::size_t i = 0; i < mv.size(); ++i) {
      const YAML::Node e = mv[i];
      const std::string q = "moving_obstacles[" + std::to_string(i) + "]";
      rd.keys(e, q, {"name", "shape", "size", "motion", "speed", "position", "heading_deg", "waypoints", "phase", "train", "kind"});
      MovingObstacleSpec s;
      if (e["name"]) s.name = rd.string(e["name"], q + ".name");
      if (e["kind"]) s.kind = parse_moving_kind(rd.choice(e["kind"], q + ".kind", {"vehicle", "pedestrian"}));
      if (!e["shape"]) rd.fail(e, q + ".shape", "required: circle or square");
      s.shape = rd.choice(e["shape"], q + ".shape", {"circle", "square"}) == "circle" ? ObstacleShape::circle : ObstacleShape::square;
      if (!e["size"]) rd.fail(e, q + ".size", "required: radius (circle) or half side (square), m");
      s.size = rd.positive(e["size"], q + ".size");
      if (!e["motion"]) rd.fail(e, q + ".motion", "required: bounce, ping_pong or loop");
      s.motion = parse_motion_kind(rd.choice(e["motion"], q + ".motion", {"bounce", "ping_pong", "loop"}));
      if (!e["speed"]) rd.fail(e, q + ".speed", "required: m/s, or [min, max] drawn per seed");
      if (e["speed"].IsSequence()) {
        const auto v = rd.numbers(e["speed"], q + ".speed", 2);
        if (!(v[0] >= 0.0 && v[1] >= v[0])) rd.fail(e["speed"], q + ".speed", "expected [min, max] with 0 <= min <= max");
        s.speed_min = v[0];
        s.speed_max = v[1];
      } else {
        s.speed_min = s.speed_max = rd.non_negative(e["speed"], q + ".speed");
      }
      if (s.motion == MotionKind::bounce) {
        if (!e["position"]) rd.fail(e, q + ".position", "required for motion: bounce");
        if (e["waypoints"] || e["phase"] || e["train"]) rd.fail(e, q, "waypoints, phase and train are for ping_pong/loop motions");
        s.position = rd.xy(e["position"], q + ".position");
        if (const YAML::Node hd = e["heading_deg"]) {
          if (hd.IsScalar() && hd.Scalar() == "random") s.heading_rad.reset();
          else s.heading_rad = rd.number(hd, q + ".heading_deg") * std::numbers::pi / 180.0;
        }
      } else {
        if (e["position"] || e["heading_deg"]) rd.fail(e, q, "position and heading_deg are for motion: bounce");
        const YAML::Node w = e["waypoints"];
        if (!w) rd.fail(e, q + ".waypoints", "required for ping_pong/loop: [[x, y], ...]");
        if (!w.IsSequence() || w.size() < 2) rd.fail(w, q + ".waypoints", "expected at least 2 points [[x, y], ...]");
        for (std::size_t k = 0; k < w.size(); ++k) s.waypoints.push_back(rd.xy(w[k], q + ".waypoints[" + std::to_string(k) + "]"));
        if (const YAML::Node ph = e["phase"]) {
          if (ph.IsScalar() && ph.Scalar() == "random") s.phase.reset();
          else s.phase = rd.number_in(ph, q + ".phase", 0.0, std::nextafter(1.0, 0.0), "a share in [0, 1) or random");
        } else {
          s.phase = 0.0;
        }
        if (const YAML::Node tr = e["train"]) {
          rd.keys(tr, q + ".train", {"count", "spacing_m"});
          if (tr["count"]) s.train_count = static_cast<int>(rd.integer(tr["count"], q + ".train.count", 1, 100));
          if (tr["spacing_m"]) s.train_spacing_m = rd.non_negative(tr["spacing_m"], q + ".train.spacing_m");
        }
      }
      checked(rd, e, q, [&] { s.validate(); });
      // A walker's route must run through free space: a waypoint off the map or in an
      // obstacle, or a leg crossing one (a route copied to another map), is an error
      // naming the obstacle, the point and the line.
      if (s.motion != MotionKind::bounce) {
        if (!route_field) {
          truth = world.truth();
          route_field = DistanceField::compute(truth);
        }
        const GridMap& t = truth;
        const ClearanceQuery cq(t, *route_field, OutsideMap::ignored);
        const YAML::Node w = e["waypoints"];
        const std::string label = q + (s.name.empty() ? std::string() : " '" + s.name + "'");
        const std::size_t n = s.waypoints.size();
        for (std::size_t k = 0; k < n; ++k) {
          const Vec2 a = s.waypoints[k];
          const Cell c = t.world_to_cell(a);
          const std::string wq = q + ".waypoints[" + std::to_string(k) + "]";
          if (!t.in_bounds(c)) rd.fail(w[k], wq, label + ": waypoint " + point_and_cell(a, c) + " is off the map");
          if (t.blocked(c)) rd.fail(w[k], wq, label + ": waypoint " + point_and_cell(a, c) + " lies in an obstacle cell");
        }
        const std::size_t legs = s.motion == MotionKind::loop ? n : n - 1;
        for (std::size_t k = 0; k < legs; ++k) {
          const Vec2 a = s.waypoints[k], b = s.waypoints[(k + 1) % n];
          if (cq.segment(a, b, 1e-6) > 0.0) continue;
          const std::size_t kb = (k + 1) % n;
          rd.fail(w[kb], q + ".waypoints[" + std::to_string(kb) + "]",
                  label + ": the leg from (" + fmt(a.x) + ", " + fmt(a.y) + ") to (" + fmt(b.x) + ", " + fmt(b.y) +
                      ") m crosses an obstacle cell (walkers follow their waypoints straight; add a waypoint around it)");
        }
      }
      // A bounce obstacle must start clear of the true static obstacles.
      if (s.motion == MotionKind::bounce) checked(rd, e, q, [&] { const World w(world.truth(), {s}, sc.seed, eo.world); });
      world.moving.push_back(std::move(s));
    }
  }

  // 7. Start and goal free in the true world, at their lines; then the whole
  //    scenario (footprint clear, ...).
  sc.set_world(std::move(world));
  {
    const GridMap t = sc.truth();
    std::set<std::pair<int, int>> unknown_set;
    for (const Cell& c : sc.world->unknown_cells) unknown_set.insert({c.x, c.y});
    for (const auto& [pose, field] : {std::pair{&task.start, "start"}, std::pair{&task.goal, "goal"}}) {
      const Vec2 p = pose->position();
      const Cell c = t.world_to_cell(p);
      const YAML::Node at = root[field] ? root[field] : (root["barn_path"] ? root["barn_path"] : root["map"]);
      if (!t.in_bounds(c)) rd.fail(at, field, "the " + std::string(field) + " " + point_and_cell(p, c) + " lies off the map");
      if (t.blocked(c))
        rd.fail(at, field, "the " + std::string(field) + " " + point_and_cell(p, c) +
                               (unknown_set.count({c.x, c.y}) ? " lies in an unknown obstacle (unknown_obstacles)"
                                                              : " lies in an obstacle cell of the map"));
    }
  }
  try {
    sc.validate();
  } catch (const InvalidInput& e) {
    throw ParseError(name, 0, e.what());
  }
  return sc;
}

Scenario load_scenario(const std::string& path, const ScenarioLoadOptions& opt) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open the scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string base = fs::path(path).parent_path().string();
  return parse_scenario(ss.str(), path, base, opt);
}

}  // namespace chargenav
