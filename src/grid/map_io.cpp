/// Map I/O: shared helpers, the MovingAI and text-grid formats, the text writer
/// and load_map dispatch. ROS YAML+PGM lives in ros_map_io.cpp, NPY in npy_io.cpp.
/// Formats: docs/formats.md.
#include "chargenav/grid/map_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"
#include "io_detail.hpp"

namespace chargenav {
namespace detail {

std::string read_file_bytes(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ParseError(path, 0, "cannot open file: it is a directory");
  }
  // NB: a device (/dev/zero, /dev/urandom) never ends: refused before it is read.
  if (std::filesystem::is_character_file(path, ec) || std::filesystem::is_block_file(path, ec)) {
    throw ParseError(path, 0, "cannot read a device as a map file; expected a regular file");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ParseError(path, 0, std::string("cannot open file: ") +
                                  (err != 0 ? std::strerror(err) : "unknown error"));
  }
  const auto too_long = [&](const std::string& size) {
    return ParseError(path, 0,
                      "file is " + size + " than the limit of " + std::to_string(max_bytes) +
                          " bytes (MapLoadOptions::max_file_bytes)");
  };
  // NB: a regular file is read in one call into a buffer of its size (a 2.4 MB map
  // through an ostringstream costs several copies and regrowths); anything else
  // (a pipe, /dev/stdin, /dev/zero) is streamed in chunks, up to the limit.
  std::string bytes;
  if (std::filesystem::is_regular_file(path, ec)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) {
      if (size > max_bytes) throw too_long(std::to_string(size) + " bytes, larger");
      bytes.resize(static_cast<std::size_t>(size));
      in.read(bytes.data(), static_cast<std::streamsize>(size));
      if (in.bad()) throw ParseError(path, 0, "read error");
      bytes.resize(static_cast<std::size_t>(in.gcount()));
      // The file may have grown since file_size(): then the rest is read below.
      if (in.peek() == std::char_traits<char>::eof()) {
        if (in.bad()) throw ParseError(path, 0, "read error");
        return bytes;
      }
    }
  }
  std::vector<char> chunk(std::size_t{1} << 16);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got > max_bytes - bytes.size()) throw too_long("longer");
    bytes.append(chunk.data(), got);
  }
  if (in.bad()) throw ParseError(path, 0, "read error");
  return bytes;
}

void check_map_cells(const std::string& path, int line, const std::string& fields, long long width,
                     long long height, std::size_t max_cells) {
  const std::string size = std::to_string(width) + " x " + std::to_string(height) + " cells (" + fields + ")";
  const auto w = static_cast<unsigned long long>(width), h = static_cast<unsigned long long>(height);
  if (w > max_cells / h) {
    throw ParseError(path, line,
                     "map of " + size + " is larger than the limit of " + std::to_string(max_cells) +
                         " cells (MapLoadOptions::max_cells)");
  }
  constexpr auto kPadded = static_cast<unsigned long long>(kGridMapMaxPaddedCells);
  if (w > kPadded || h > kPadded || (w + 2) * (h + 2) > kPadded) {
    throw ParseError(path, line,
                     "map of " + size + " is larger than GridMap's limit of 2^30 cells including its one-cell border");
  }
}

std::vector<TextLine> split_lines(std::string_view text) {
  std::vector<TextLine> lines;
  std::size_t pos = 0;
  int number = 1;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    const bool last = end == std::string_view::npos;
    if (last) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({line, number++});
    pos = last ? text.size() : end + 1;
  }
  return lines;
}

std::string_view trim(std::string_view s) {
  const auto ws = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && ws(s.front())) s.remove_prefix(1);
  while (!s.empty() && ws(s.back())) s.remove_suffix(1);
  return s;
}

std::optional<double> parse_double(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<long long> parse_int(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string format_double(double v) { return fmt_shortest(v); }  // the one number formatter: core/format.hpp

std::string lower_extension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string describe_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x21 && u < 0x7f) return std::string("'") + c + "'";
  if (c == ' ') return "' ' (space)";
  if (c == '\t') return "'\\t' (tab)";
  char buf[8];
  std::snprintf(buf, sizeof buf, "\\x%02X", u);
  return buf;
}

}  // namespace detail

namespace {

using detail::TextLine;

/// Splits a header line into whitespace-separated words.
std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------
// MovingAI .map (Sturtevant, "Benchmarks for Grid-Based Pathfinding", 2012)
// ---------------------------------------------------------------------------

LoadedMap load_movingai_map(const std::string& path, const MapLoadOptions& opt) {
  const std::string bytes = detail::read_file_bytes(path, opt.max_file_bytes);
  if (bytes.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw ParseError(path, 0, "empty file; expected a MovingAI header starting with 'type octile'");
  }
  const std::vector<TextLine> lines = detail::split_lines(bytes);

  // 1. Header: type, height, width (either order), then "map".
  long long height = -1, width = -1;
  bool have_type = false;
  std::size_t i = 0;
  for (;; ++i) {
    if (i >= lines.size()) {
      throw ParseError(path, lines.empty() ? 0 : lines.back().number,
                       "file ends inside the header; expected a 'map' line after "
                       "'type octile', 'height H' and 'width W'");
    }
    const TextLine& ln = lines[i];
    const auto w = words(ln.text);
    if (w.size() == 1 && w[0] == "map") break;
    if (w.size() == 2 && w[0] == "type") {
      if (w[1] != "octile") {
        throw ParseError(path, ln.number,
                         "unsupported map type '" + std::string(w[1]) + "'; expected 'type octile'");
      }
      have_type = true;
      continue;
    }
    if (w.size() == 2 && (w[0] == "height" || w[0] == "width")) {
      const auto v = detail::parse_int(w[1]);
      if (!v || *v <= 0) {
        throw ParseError(path, ln.number,
                         std::string(w[0]) + " must be a positive integer, got '" +
                             std::string(w[1]) + "'");
      }
      (w[0] == "height" ? height : width) = *v;
      continue;
    }
    throw ParseError(path, ln.number,
                     "bad header line '" + std::string(ln.text) +
                         "'; expected 'type octile', 'height H', 'width W' or 'map'");
  }
  const int map_line = lines[i].number;
  if (!have_type) throw ParseError(path, map_line, "header has no 'type octile' line before 'map'");
  if (height < 0) throw ParseError(path, map_line, "header has no 'height H' line before 'map'");
  if (width < 0) throw ParseError(path, map_line, "header has no 'width W' line before 'map'");
  detail::check_map_cells(path, map_line, "header fields 'width' and 'height'", width, height, opt.max_cells);
  const int W = static_cast<int>(width), H = static_cast<int>(height);

  // 2. Exactly H rows of exactly W cell characters.
  const std::size_t first_row = i + 1;
  if (lines.size() - first_row < static_cast<std::size_t>(H)) {
    const std::size_t have = lines.size() - first_row;
    throw ParseError(path, lines.back().number,
                     "file ends after " + std::to_string(have) + " map rows; the header declares height " +
                         std::to_string(H));
  }
  GridMap grid(W, H, opt.movingai_resolution_m, {0.0, 0.0});
  for (int r = 0; r < H; ++r) {
    const TextLine& ln = lines[first_row + static_cast<std::size_t>(r)];
    if (static_cast<long long>(ln.text.size()) != width) {
      throw ParseError(path, ln.number,
                       "map row " + std::to_string(r + 1) + " has " + std::to_string(ln.text.size()) +
                           " characters; the header declares width " + std::to_string(W));
    }
    const int y = H - 1 - r;  // NB: file row 0 is the top, grid row 0 the bottom
    for (int x = 0; x < W; ++x) {
      const char c = ln.text[static_cast<std::size_t>(x)];
      switch (c) {
        case '.': case 'G': case 'S': break;
        case '@': case 'O': case 'T': case 'W': grid.set_blocked({x, y}); break;
        default:
          throw ParseError(path, ln.number,
                           "column " + std::to_string(x + 1) + ": unexpected character " +
                               detail::describe_char(c) +
                               "; expected one of . G S (passable) or @ O T W (blocked)");
      }
    }
  }
  // 3. Nothing but blank lines may follow.
  for (std::size_t k = first_row + static_cast<std::size_t>(H); k < lines.size(); ++k) {
    if (!detail::trim(lines[k].text).empty()) {
      throw ParseError(path, lines[k].number,
                       "more map rows than the declared height " + std::to_string(H));
    }
  }
  return LoadedMap{std::move(grid), std::nullopt, std::nullopt, path, {}, {}};
}

// ---------------------------------------------------------------------------
// chargenav text grid
// ---------------------------------------------------------------------------

LoadedMap parse_text_grid(const std::string& text, const std::string& name, const MapLoadOptions& opt) {
  const std::vector<TextLine> lines = detail::split_lines(text);
  double resolution = 1.0;
  Vec2 origin{0.0, 0.0};
  int resolution_line = 0, origin_line = 0;

  // 1. Header: blank lines and comment lines ("# " or "#<tab>") before the grid.
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    const TextLine& ln = lines[i];
    const std::string_view t = detail::trim(ln.text);
    if (t.empty()) continue;
    const bool comment = ln.text.size() >= 2 && ln.text[0] == '#' &&
                         (ln.text[1] == ' ' || ln.text[1] == '\t');
    if (!comment) break;
    const std::string_view body = detail::trim(ln.text.substr(1));
    const std::size_t colon = body.find(':');
    if (colon == std::string_view::npos) continue;  // plain comment
    const std::string_view key = detail::trim(body.substr(0, colon));
    const std::string_view value = detail::trim(body.substr(colon + 1));
    if (key == "resolution") {
      if (resolution_line != 0) {
        throw ParseError(name, ln.number,
                         "resolution given twice (first on line " + std::to_string(resolution_line) + ")");
      }
      const auto v = detail::parse_double(value);
      if (!v || !std::isfinite(*v) || *v <= 0.0) {
        throw ParseError(name, ln.number,
                         "resolution must be a positive number of metres per cell, got '" +
                             std::string(value) + "'");
      }
      resolution = *v;
      resolution_line = ln.number;
    } else if (key == "origin") {
      if (origin_line != 0) {
        throw ParseError(name, ln.number,
                         "origin given twice (first on line " + std::to_string(origin_line) + ")");
      }
      std::string v(value);
      std::replace(v.begin(), v.end(), ',', ' ');
      const auto w = words(v);
      const auto ox = w.size() == 2 ? detail::parse_double(w[0]) : std::nullopt;
      const auto oy = w.size() == 2 ? detail::parse_double(w[1]) : std::nullopt;
      if (!ox || !oy || !std::isfinite(*ox) || !std::isfinite(*oy)) {
        throw ParseError(name, ln.number,
                         "origin must be two finite numbers 'x y' (metres), got '" +
                             std::string(value) + "'");
      }
      origin = {*ox, *oy};
      origin_line = ln.number;
    }
    // other "key: value" comments are ignored
  }
  if (i == lines.size()) {
    throw ParseError(name, 0,
                     "empty text grid; expected rows of '.' (free), '#' (blocked), 'S', 'G'");
  }

  // 2. Grid rows: known characters (checked first, so a mistyped comment is
  //    reported where it is), equal lengths, at most one S and one G.
  std::vector<TextLine> rows;
  int blank_line = 0;  // first blank line after the grid started
  std::optional<Cell> start, goal;  // file (column, row) until the flip below
  int start_line = 0, start_col = 0, goal_line = 0, goal_col = 0;
  for (; i < lines.size(); ++i) {
    const TextLine& ln = lines[i];
    std::string_view t = ln.text;
    while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
    if (t.empty()) {
      if (blank_line == 0) blank_line = ln.number;
      continue;
    }
    if (blank_line != 0) {
      throw ParseError(name, blank_line,
                       "blank line inside the grid; rows must be contiguous (next row on line " +
                           std::to_string(ln.number) + ")");
    }
    if (t.size() >= 2 && t[0] == '#' && (t[1] == ' ' || t[1] == '\t')) {
      throw ParseError(name, ln.number,
                       "comment line after the first grid row; comments are allowed only before the grid");
    }
    const int r = static_cast<int>(rows.size());
    for (std::size_t k = 0; k < t.size(); ++k) {
      const char c = t[k];
      const int col = static_cast<int>(k) + 1;
      if (c == '.' || c == '#') continue;
      if (c == 'S' || c == 'G') {
        std::optional<Cell>& mark = c == 'S' ? start : goal;
        int& mline = c == 'S' ? start_line : goal_line;
        int& mcol = c == 'S' ? start_col : goal_col;
        if (mark) {
          throw ParseError(name, ln.number,
                           "column " + std::to_string(col) + ": second " + (c == 'S' ? "start 'S'" : "goal 'G'") +
                               "; the first is on line " + std::to_string(mline) + " column " +
                               std::to_string(mcol));
        }
        mark = Cell{col - 1, r};
        mline = ln.number;
        mcol = col;
        continue;
      }
      throw ParseError(name, ln.number,
                       "column " + std::to_string(col) + ": unexpected character " + detail::describe_char(c) +
                           "; expected '.' (free), '#' (blocked), 'S' (start) or 'G' (goal)");
    }
    if (!rows.empty() && t.size() != rows.front().text.size()) {
      throw ParseError(name, ln.number,
                       "row has " + std::to_string(t.size()) + " cells; expected " +
                           std::to_string(rows.front().text.size()) + " like the first row (line " +
                           std::to_string(rows.front().number) + ")");
    }
    rows.push_back({t, ln.number});
  }
  const long long W = static_cast<long long>(rows.front().text.size());
  const long long H = static_cast<long long>(rows.size());
  detail::check_map_cells(name, rows.front().number, "the text grid's row length and row count", W, H,
                          opt.max_cells);
  // 3. Fill the grid; file row r is grid row H-1-r (NB: top row first).
  GridMap grid(static_cast<int>(W), static_cast<int>(H), resolution, origin);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const int y = static_cast<int>(H) - 1 - static_cast<int>(r);
    for (int x = 0; x < static_cast<int>(W); ++x)
      if (rows[r].text[static_cast<std::size_t>(x)] == '#') grid.set_blocked({x, y});
  }
  const auto flip = [H](std::optional<Cell>& c) {
    if (c) c->y = static_cast<int>(H) - 1 - c->y;
  };
  flip(start);
  flip(goal);
  return LoadedMap{std::move(grid), start, goal, name, {}, {}};
}

LoadedMap load_text_grid(const std::string& path, const MapLoadOptions& opt) {
  const std::string bytes = detail::read_file_bytes(path, opt.max_file_bytes);
  return parse_text_grid(bytes, path, opt);
}

std::string format_text_grid(const LoadedMap& map) {
  const GridMap& g = map.grid;
  if (g.empty()) throw InvalidInput("format_text_grid: the map is empty (0x0)");
  const auto check = [&](const std::optional<Cell>& c, const char* what) {
    if (!c) return;
    if (!g.in_bounds(*c)) {
      throw InvalidInput(std::string("format_text_grid: ") + what + " (" + std::to_string(c->x) + "," +
                         std::to_string(c->y) + ") is outside the map");
    }
    if (g.blocked(*c)) {
      throw InvalidInput(std::string("format_text_grid: ") + what + " (" + std::to_string(c->x) + "," +
                         std::to_string(c->y) + ") is a blocked cell");
    }
  };
  check(map.start, "start");
  check(map.goal, "goal");
  if (map.start && map.goal && *map.start == *map.goal) {
    throw InvalidInput("format_text_grid: start and goal are the same cell; a text grid cannot mark both");
  }
  std::string out;
  out.reserve(g.cell_count() + static_cast<std::size_t>(g.height()) + 200);
  out += "# chargenav text grid (docs/formats.md): '.' free, '#' blocked, 'S' start, 'G' goal; top row first\n";
  out += "# resolution: " + detail::format_double(g.resolution()) + "\n";
  out += "# origin: " + detail::format_double(g.origin().x) + " " + detail::format_double(g.origin().y) + "\n";
  for (int y = g.height() - 1; y >= 0; --y) {
    for (int x = 0; x < g.width(); ++x) {
      const Cell c{x, y};
      char ch = g.blocked(c) ? '#' : '.';
      if (map.start && *map.start == c) ch = 'S';
      if (map.goal && *map.goal == c) ch = 'G';
      out += ch;
    }
    out += '\n';
  }
  return out;
}

void write_text_grid(const std::string& path, const LoadedMap& map) {
  write_file_atomic(path, format_text_grid(map));
}

// ---------------------------------------------------------------------------
// Dispatch
// ---------------------------------------------------------------------------

std::string supported_map_extensions() {
  return ".map (MovingAI), .yaml/.yml (ROS map_server YAML+PGM), .npy (BARN NumPy grid), "
         ".txt/.grid (chargenav text grid)";
}

LoadedMap load_map(const std::string& path, const MapLoadOptions& opt) {
  const std::string ext = detail::lower_extension(path);
  if (ext == ".map") return load_movingai_map(path, opt);
  if (ext == ".yaml" || ext == ".yml") return load_ros_map(path, opt);
  if (ext == ".npy") return load_npy_grid(path, opt);
  if (ext == ".txt" || ext == ".grid") return load_text_grid(path, opt);
  throw ParseError(path, 0,
                   (ext.empty() ? std::string("file name has no extension")
                                : "unsupported map extension '" + ext + "'") +
                       "; supported: " + supported_map_extensions());
}

}  // namespace chargenav
