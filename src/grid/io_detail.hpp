#pragma once
/// Internals shared by the map loaders and writers (src/grid/*_io.cpp). Not
/// installed, not part of the public API.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace chargenav::detail {

/// GridMap's own limit: at most 2^30 cells including its one-cell border
/// (grid_map.cpp).
inline constexpr long long kGridMapMaxPaddedCells = 1LL << 30;

/// The whole file as bytes. Throws ParseError(path, 0, ...) when it cannot be
/// opened or read (naming the OS reason), or when it is longer than `max_bytes`
/// (MapLoadOptions::max_file_bytes): a regular file is refused before anything is
/// allocated, a pipe or a file of unknown size (/proc) once `max_bytes` have been read;
/// a device (/dev/zero) is refused before it is read.
std::string read_file_bytes(const std::string& path, std::size_t max_bytes = std::size_t{1} << 32);

/// Refuses a map of `width` x `height` cells, as declared by `fields` (e.g. "header
/// fields 'width' and 'height'") on `line` of `path`, when it exceeds `max_cells`
/// (MapLoadOptions::max_cells) or GridMap's limit, by throwing ParseError naming the
/// fields, the size and the limit. Call it before allocating anything for the map.
/// Sizes must be positive; any magnitude is handled without overflow.
void check_map_cells(const std::string& path, int line, const std::string& fields, long long width,
                     long long height, std::size_t max_cells);

/// One text line without its terminator (`\n`, `\r\n`; a lone trailing `\r` is
/// stripped too) and its 1-based number.
struct TextLine {
  std::string_view text;
  int number = 0;
};
/// Splits text into lines. A missing final newline still yields the last line;
/// a final newline does not add an empty line.
std::vector<TextLine> split_lines(std::string_view text);

/// Whole-string number parsing (std::from_chars: locale independent, exact).
/// Leading/trailing spaces and tabs are ignored; anything else left over fails.
std::optional<double> parse_double(std::string_view s);
std::optional<long long> parse_int(std::string_view s);

/// Shortest decimal text that parses back to exactly `v` (std::to_chars).
std::string format_double(double v);

/// Trims spaces, tabs and carriage returns from both ends.
std::string_view trim(std::string_view s);

/// Lower-cased extension including the dot (".yaml"), or "" when there is none.
std::string lower_extension(const std::string& path);

/// Printable form of a byte for error messages: 'x' or \xNN.
std::string describe_char(char c);

}  // namespace chargenav::detail
