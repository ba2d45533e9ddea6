#pragma once
/// Map loaders and writers. Every loader throws ParseError naming the file, the
/// line (where there is one) and what was expected; none returns a half-read map.
/// The formats, their quirks and the row flips are documented in docs/formats.md.
///
/// NB: every top-down file format (MovingAI, PGM, BARN npy, text grid) stores its
/// top row first; the loaders flip it so that grid row 0 is the *bottom* row
/// (grid_map.hpp conventions): file row r becomes grid row height-1-r.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "chargenav/grid/grid_map.hpp"

namespace chargenav {

/// How cells that are neither free nor occupied (ROS "unknown") are treated.
enum class UnknownCells { blocked, free };

struct MapLoadOptions {
  /// Default of max_cells: 2^30 - 2^20 cells (GridMap adds a one-cell border and
  /// holds at most 2^30 cells with it; grid_map.hpp).
  static constexpr std::size_t kDefaultMaxCells = (std::size_t{1} << 30) - (std::size_t{1} << 20);
  /// Default of max_file_bytes: 4 GiB.
  static constexpr std::size_t kDefaultMaxFileBytes = std::size_t{1} << 32;

  UnknownCells unknown = UnknownCells::blocked;  ///< ROS maps: unknown cells are blocked by default
  double npy_resolution_m = 0.15;                 ///< BARN .npy grids carry no resolution; BARN's is 0.15 m
  double movingai_resolution_m = 1.0;             ///< MovingAI maps: 1 m per cell
  /// Largest map accepted, in cells (width x height, or the product of an .npy
  /// shape). Every loader checks the size its header declares (MovingAI
  /// width/height, PGM width/height, .npy shape, the text grid's rows) against it
  /// before allocating anything for the map, and throws ParseError naming the file,
  /// the field and the limit. May be lowered freely; above the default GridMap's own
  /// limit (2^30 cells with the border) still applies. docs/reliability.md.
  std::size_t max_cells = kDefaultMaxCells;
  /// Largest file (map, yaml or image) a loader reads, in bytes; checked before the
  /// file is read (regular files) or while it is read (pipes, devices). ParseError
  /// names the file and the limit. Raise it for int64 .npy grids above 2^29 cells.
  std::size_t max_file_bytes = kDefaultMaxFileBytes;
};

/// MovingAI `.map` (Sturtevant 2012): header `type octile`, `height H`, `width W`
/// (either order), `map`, then H rows of W characters; `.` `G` `S` passable,
/// `@` `O` `T` `W` blocked. File row 0 (top) becomes grid row height-1. CRLF and a
/// missing final newline load; trailing blank lines are ignored.
/// Resolution: opt.movingai_resolution_m, origin (0, 0).
LoadedMap load_movingai_map(const std::string& path, const MapLoadOptions& opt = {});

/// ROS map_server YAML + PGM (P5 or P2, maxval 1..65535). Required fields (as ROS
/// map_server): image, resolution, origin [x, y, yaw], negate, occupied_thresh,
/// free_thresh; optional mode (trinary, the default, or scale). The image path is
/// relative to the yaml's folder unless absolute. Occupancy p = (maxval - v)/maxval
/// (v/maxval with negate), then, as map_server does: p > occupied_thresh -> blocked,
/// else p < free_thresh -> free, else unknown (opt.unknown). A nonzero yaw is
/// rejected (GridMap is axis-aligned). Image row 0 (top) becomes grid row height-1.
/// LoadedMap::ros_image says how many pixels were free, occupied and unknown and how
/// many lie near a threshold (RosImageSummary).
LoadedMap load_ros_map(const std::string& yaml_path, const MapLoadOptions& opt = {});

/// One sentence per kind of pixel near a threshold in `s` (none when there is none):
/// how many, their grey values and what it may mean, e.g. "412 pixels (grey 206 of 255)
/// lie within 0.02 of free_thresh 0.196 and are read as free: unexplored space may be
/// read as free ...". The CLI prints them as notes when it loads a map.
std::vector<std::string> near_threshold_notes(const RosImageSummary& s);

/// NPY v1/v2/v3 2-D array (BARN grids: int64, 30x30, C order); integer or bool
/// dtypes (`<i8` `<i4` `<i2` `|i1` `|u1` `<u2` `<u4` `<u8` `|b1`, either byte order),
/// C or Fortran order; nonzero = obstacle. Array row 0 becomes grid row height-1;
/// array column c becomes grid column c. Resolution opt.npy_resolution_m, origin (0, 0).
LoadedMap load_npy_grid(const std::string& path, const MapLoadOptions& opt = {});

/// BARN path file (`path_files/path_i.npy`): an integer (N, 2) array of
/// (row, col) cells of the matching grid. Returns Cell{col, grid_height-1-row}
/// in order, with consecutive duplicates dropped (BARN duplicates the first
/// point). Throws ParseError for a bad file or a row outside [0, grid_height)
/// or a negative column, InvalidInput for grid_height <= 0. `opt`: max_cells
/// (bounds the number of array elements) and max_file_bytes apply.
std::vector<Cell> load_barn_path(const std::string& path, int grid_height, const MapLoadOptions& opt = {});

/// chargenav's text grid (docs/formats.md): optional header lines before the
/// grid (`# resolution: 0.5`, `# origin: x y`, other `# ` comments), then rows
/// top to bottom of `.` free, `#` blocked, `S` start (free), `G` goal (free), at
/// most one S and one G. Rows must have equal length. `opt`: only max_cells and
/// max_file_bytes apply.
LoadedMap load_text_grid(const std::string& path, const MapLoadOptions& opt = {});
/// Parses text-grid content from a string (for tests and embedded maps); `name`
/// is the file name used in error messages and stored in LoadedMap::source.
LoadedMap parse_text_grid(const std::string& text, const std::string& name = "<string>",
                          const MapLoadOptions& opt = {});

/// The map file extensions load_map understands, with the format of each.
std::string supported_map_extensions();
/// Dispatches on the (case-insensitive) extension: .map, .yaml/.yml, .npy,
/// .txt/.grid. An unknown extension throws ParseError listing the supported ones.
LoadedMap load_map(const std::string& path, const MapLoadOptions& opt = {});

/// Writers. They write to a temporary file beside the target
/// (`target.tmp.XXXXXX`) and rename it, so a failure never leaves a half-written
/// file under the target's name; on failure the temporary file is removed and
/// ParseError(target, 0, reason) is thrown.
///
/// Text grid with `# resolution:` and `# origin:` header lines (shortest exact
/// decimal form, so load_text_grid(write_text_grid(m)) == m) and S/G marks.
/// Throws InvalidInput if the start or goal is outside the map, blocked, or
/// both are the same cell.
void write_text_grid(const std::string& path, const LoadedMap& map);
std::string format_text_grid(const LoadedMap& map);
/// Writes `yaml_path` and a P5 PGM beside it (same stem, .pgm), 0 = occupied,
/// 254 = free, thresholds 0.65 / 0.196 (the ROS map_saver conventions). The PGM is
/// written first, so the yaml never names a missing image.
void write_ros_map(const std::string& yaml_path, const GridMap& map);
/// The same with unknown cells: `unknown` has one byte per cell, row-major from
/// row 0 (the bottom), nonzero = unknown, written as 205 (the ROS map_saver value:
/// p = 50/255 = 0.196078 lies between free_thresh 0.196 and occupied_thresh 0.65, so
/// map_server and load_ros_map read it as unknown). Unknown wins over blocked; load
/// with UnknownCells::blocked gives back `map` when every unknown cell is blocked in
/// it. Throws InvalidInput unless unknown.size() == map.cell_count().
void write_ros_map(const std::string& yaml_path, const GridMap& map, const std::vector<std::uint8_t>& unknown);

}  // namespace chargenav
