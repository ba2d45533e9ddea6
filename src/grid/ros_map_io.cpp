/// ROS map_server maps: a YAML file naming a PGM image (docs/formats.md).
///
/// The thresholding follows ROS map_server exactly (ros-planning/navigation,
/// map_server/src/image_loader.cpp, loadMapFromFile; the same order in
/// nav2_map_server/src/map_io.cpp, loadMapFromFile, mode Trinary):
///   occ = negate ? v / 255 : (255 - v) / 255
///   occ > occupied_thresh -> occupied (100); else occ < free_thresh -> free (0);
///   else unknown (-1).
/// ROS 1 reads 8-bit pixels (SDL) and divides by 255; nav2 scales any depth to
/// [0, 1]. We divide by the PGM's maxval, which is the same for the usual 255.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/grid/map_io.hpp"
#include "io_detail.hpp"

namespace chargenav {
namespace {

/// A decoded greyscale image, top row first.
struct PgmImage {
  int width = 0;
  int height = 0;
  int maxval = 0;
  std::vector<std::uint16_t> pixels;  ///< row-major, row 0 = top
};

/// Cursor over PGM bytes with line tracking for header errors.
class PgmReader {
 public:
  PgmReader(const std::string& bytes, const std::string& path) : b_(bytes), path_(path) {}

  /// 1-based line of byte `pos`; at or past the end, the file's last line.
  int line_at(std::size_t pos) const {
    if (b_.empty()) return 0;
    pos = std::min(pos, b_.size() - 1);
    return 1 + static_cast<int>(std::count(b_.begin(), b_.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
  }
  [[noreturn]] void fail(std::size_t pos, const std::string& what) const {
    throw ParseError(path_, line_at(pos), what);
  }

  /// Skips whitespace and `#` comments (to the end of their line).
  void skip_space_and_comments() {
    while (pos_ < b_.size()) {
      const char c = b_[pos_];
      if (c == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n') ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
        ++pos_;
      } else {
        break;
      }
    }
  }

  /// Reads an unsigned decimal integer; `what` names it in errors.
  long long read_uint(const char* what) {
    skip_space_and_comments();
    const std::size_t b = pos_;
    long long v = 0;
    while (pos_ < b_.size() && b_[pos_] >= '0' && b_[pos_] <= '9') {
      if (v > (1LL << 40)) fail(b, std::string(what) + " is too large");
      v = v * 10 + (b_[pos_] - '0');
      ++pos_;
    }
    if (pos_ == b) {
      if (pos_ >= b_.size()) fail(pos_, std::string("file ends; expected ") + what);
      fail(pos_, std::string("expected ") + what + " (a non-negative integer), found " +
                     detail::describe_char(b_[pos_]));
    }
    return v;
  }

  std::size_t pos() const { return pos_; }
  void set_pos(std::size_t p) { pos_ = p; }
  const std::string& bytes() const { return b_; }

 private:
  const std::string& b_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

PgmImage parse_pgm(const std::string& bytes, const std::string& path, std::size_t max_cells) {
  if (bytes.empty()) throw ParseError(path, 0, "empty file; expected a PGM image (P5 or P2)");
  // 1. Magic.
  if (bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    throw ParseError(path, 1, "PNG images are not supported; expected a PGM image (P5 or P2)");
  }
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    const std::string found = bytes.size() >= 2 ? bytes.substr(0, 2) : bytes;
    const bool netpbm = bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7';
    throw ParseError(path, 1,
                     std::string("not a PGM image: expected magic 'P5' (binary) or 'P2' (ASCII)") +
                         (netpbm ? ", found '" + found + "' (another Netpbm type; convert to greyscale PGM)"
                                 : ""));
  }
  const bool binary = bytes[1] == '5';
  PgmReader rd(bytes, path);
  rd.set_pos(2);
  if (rd.pos() < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[2])) && bytes[2] != '#') {
    rd.fail(2, "expected whitespace after the magic number");
  }
  // 2. Header: width, height, maxval (with comments anywhere in between).
  rd.skip_space_and_comments();
  const std::size_t wpos = rd.pos();
  const long long w = rd.read_uint("the image width");
  const long long h = rd.read_uint("the image height");
  if (w <= 0 || h <= 0) {
    rd.fail(wpos, "image size " + std::to_string(w) + "x" + std::to_string(h) + " must be positive");
  }
  detail::check_map_cells(path, rd.line_at(wpos), "PGM header fields width and height", w, h, max_cells);
  rd.skip_space_and_comments();
  const std::size_t mpos = rd.pos();
  const long long maxval = rd.read_uint("maxval");
  if (maxval < 1 || maxval > 65535) {
    rd.fail(mpos, "bad maxval " + std::to_string(maxval) + "; expected 1..65535");
  }
  PgmImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.maxval = static_cast<int>(maxval);
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  // NB: the pixel buffer is sized only once the data is known to be there, so a
  // header claiming a huge image cannot make us allocate for it.

  if (binary) {
    // 3a. P5: exactly one whitespace byte, then n samples of 1 or 2 bytes (big-endian).
    std::size_t p = rd.pos();
    if (p >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[p]))) {
      rd.fail(p, "expected one whitespace byte after maxval, before the pixel data");
    }
    ++p;
    const std::size_t bpp = maxval < 256 ? 1 : 2;
    const std::size_t need = n * bpp;
    const std::size_t have = bytes.size() - p;
    if (have < need) {
      throw ParseError(path, 0,
                       "truncated PGM data: expected " + std::to_string(need) + " bytes of pixel data (" +
                           std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(bpp) +
                           " byte(s) per pixel), found " + std::to_string(have));
    }
    const auto* d = reinterpret_cast<const unsigned char*>(bytes.data() + p);
    img.pixels.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const unsigned v = bpp == 1 ? d[k] : (static_cast<unsigned>(d[2 * k]) << 8) | d[2 * k + 1];
      if (v > static_cast<unsigned>(maxval)) {
        throw ParseError(path, 0,
                         "pixel " + std::to_string(k) + " has value " + std::to_string(v) +
                             " above maxval " + std::to_string(maxval));
      }
      img.pixels[k] = static_cast<std::uint16_t>(v);
    }
  } else {
    // 3b. P2: n ASCII samples.
    for (std::size_t k = 0; k < n; ++k) {
      rd.skip_space_and_comments();
      if (rd.pos() >= bytes.size()) {
        rd.fail(rd.pos(), "truncated PGM data: expected " + std::to_string(n) + " pixel values, found " +
                              std::to_string(k));
      }
      const std::size_t vpos = rd.pos();
      const long long v = rd.read_uint("a pixel value");
      if (v > maxval) {
        rd.fail(vpos, "pixel value " + std::to_string(v) + " above maxval " + std::to_string(maxval));
      }
      img.pixels.push_back(static_cast<std::uint16_t>(v));
    }
  }
  return img;
}

/// The 1-based yaml line of a node, or 0 where yaml-cpp has no mark.
int yaml_line(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

/// Reads required scalar field `key` as T; `expected` describes it in errors.
template <class T>
T required(const YAML::Node& doc, const std::string& file, const char* key, const char* expected) {
  const YAML::Node n = doc[key];
  if (!n.IsDefined()) {
    throw ParseError(file, 0, std::string("missing required field '") + key + "' (" + expected + ")");
  }
  if (!n.IsScalar()) {
    throw ParseError(file, yaml_line(n), std::string("field '") + key + "' must be " + expected);
  }
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw ParseError(file, yaml_line(n),
                     std::string("field '") + key + "' must be " + expected + ", got '" + n.Scalar() + "'");
  }
}

double required_number(const YAML::Node& doc, const std::string& file, const char* key,
                       const char* expected) {
  const double v = required<double>(doc, file, key, expected);
  if (!std::isfinite(v)) {
    throw ParseError(file, yaml_line(doc[key]), std::string("field '") + key + "' must be " + expected +
                                                    ", got a non-finite value");
  }
  return v;
}

double threshold(const YAML::Node& doc, const std::string& file, const char* key) {
  const double v = required_number(doc, file, key, "a number in [0, 1]");
  if (v < 0.0 || v > 1.0) {
    throw ParseError(file, yaml_line(doc[key]),
                     std::string("field '") + key + "' must be in [0, 1], got " + detail::format_double(v));
  }
  return v;
}

/// Quotes a yaml scalar unless it is made of plainly safe characters.
std::string yaml_scalar(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/';
  });
  if (plain) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

}  // namespace

LoadedMap load_ros_map(const std::string& yaml_path, const MapLoadOptions& opt) {
  // 1. The yaml document.
  const std::string text = detail::read_file_bytes(yaml_path, opt.max_file_bytes);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw ParseError(yaml_path, 0, "empty file; expected a ROS map_server yaml (image, resolution, origin, ...)");
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParseError(yaml_path, e.mark.is_null() ? 0 : e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  if (!doc.IsMap()) {
    throw ParseError(yaml_path, yaml_line(doc),
                     "expected a YAML mapping with the fields image, resolution, origin, negate, "
                     "occupied_thresh, free_thresh");
  }

  // 2. Fields, as ROS map_server requires them.
  const std::string image = required<std::string>(doc, yaml_path, "image", "the image file name");
  const int image_line = yaml_line(doc["image"]);
  if (image.empty()) throw ParseError(yaml_path, image_line, "field 'image' is empty");
  const double resolution =
      required_number(doc, yaml_path, "resolution", "a positive number of metres per pixel");
  if (resolution <= 0.0) {
    throw ParseError(yaml_path, yaml_line(doc["resolution"]),
                     "field 'resolution' must be positive, got " + detail::format_double(resolution));
  }
  const YAML::Node on = doc["origin"];
  if (!on.IsDefined()) {
    throw ParseError(yaml_path, 0, "missing required field 'origin' ([x, y, yaw] in metres and radians)");
  }
  if (!on.IsSequence() || on.size() != 3) {
    throw ParseError(yaml_path, yaml_line(on), "field 'origin' must be a list [x, y, yaw] of 3 numbers");
  }
  double origin[3];
  for (std::size_t k = 0; k < 3; ++k) {
    try {
      origin[k] = on[k].as<double>();
    } catch (const YAML::Exception&) {
      throw ParseError(yaml_path, yaml_line(on[k]),
                       "field 'origin' element " + std::to_string(k + 1) + " must be a number");
    }
    if (!std::isfinite(origin[k])) {
      throw ParseError(yaml_path, yaml_line(on[k]),
                       "field 'origin' element " + std::to_string(k + 1) + " must be finite");
    }
  }
  if (std::abs(origin[2]) > 1e-12) {
    throw ParseError(yaml_path, yaml_line(on),
                     "origin yaw " + detail::format_double(origin[2]) +
                         " rad is not supported: chargenav grids are axis-aligned (rotate the image "
                         "instead, or set yaw to 0)");
  }
  bool negate = false;
  {
    const YAML::Node nn = doc["negate"];
    if (!nn.IsDefined()) throw ParseError(yaml_path, 0, "missing required field 'negate' (0 or 1)");
    const std::string s = nn.IsScalar() ? nn.Scalar() : std::string();
    if (s == "0" || s == "false" || s == "False") negate = false;
    else if (s == "1" || s == "true" || s == "True") negate = true;
    else throw ParseError(yaml_path, yaml_line(nn), "field 'negate' must be 0 or 1, got '" + s + "'");
  }
  const double occ_th = threshold(doc, yaml_path, "occupied_thresh");
  const double free_th = threshold(doc, yaml_path, "free_thresh");
  if (const YAML::Node mn = doc["mode"]; mn.IsDefined()) {
    const std::string mode = mn.IsScalar() ? mn.Scalar() : std::string();
    // NB: scale mode's in-between cells (ROS values 1..99) are handled like unknown
    // cells: a GridMap is binary.
    if (mode != "trinary" && mode != "scale") {
      throw ParseError(yaml_path, yaml_line(mn),
                       "field 'mode' must be 'trinary' or 'scale', got '" + mode + "' (raw is not supported)");
    }
  }

  // 3. The image, relative to the yaml's folder unless absolute.
  namespace fs = std::filesystem;
  fs::path img_path(image);
  if (img_path.is_relative()) img_path = fs::path(yaml_path).parent_path() / img_path;
  std::string img_bytes;
  try {
    img_bytes = detail::read_file_bytes(img_path.string(), opt.max_file_bytes);
  } catch (const ParseError& e) {
    // NB: nested, so a caller can tell a missing image from a bad one (Python raises
    // FileNotFoundError for the former, docs/python.md).
    std::throw_with_nested(ParseError(yaml_path, image_line,
                                      "cannot read the image '" + image + "' (resolved to '" + img_path.string() +
                                          "'): " + e.what()));
  }
  const PgmImage img = parse_pgm(img_bytes, img_path.string(), opt.max_cells);

  // 4. Threshold each pixel; image row 0 (top) becomes grid row height-1.
  GridMap grid(img.width, img.height, resolution, {origin[0], origin[1]});
  const double maxv = static_cast<double>(img.maxval);
  const bool unknown_blocked = opt.unknown == UnknownCells::blocked;
  // NB: the rule per pixel value, tabulated once (maxval + 1 <= 65536 entries), so the
  // per-pixel work is one lookup: the same doubles and comparisons as map_server.
  // Bit 0: blocked; bit 1: unknown (recorded in LoadedMap::unknown for the messages).
  std::vector<std::uint8_t> blocked_of(static_cast<std::size_t>(img.maxval) + 1);
  for (std::size_t v = 0; v < blocked_of.size(); ++v) {
    const double dv = static_cast<double>(v);
    const double occ = negate ? dv / maxv : (maxv - dv) / maxv;
    bool blocked, unknown = false;
    if (occ > occ_th) blocked = true;
    else if (occ < free_th) blocked = false;
    else blocked = unknown_blocked, unknown = true;
    blocked_of[v] = static_cast<std::uint8_t>((blocked ? 1 : 0) | (unknown ? 2 : 0));
  }
  std::vector<std::size_t> histogram(blocked_of.size(), 0);
  std::vector<std::uint8_t> unknown;
  for (int r = 0; r < img.height; ++r) {
    const int y = img.height - 1 - r;
    const std::uint16_t* row = img.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(img.width);
    for (int x = 0; x < img.width; ++x) {
      ++histogram[row[x]];
      const std::uint8_t k = blocked_of[row[x]];
      if ((k & 1) != 0) grid.set_blocked({x, y});
      if ((k & 2) != 0) {
        if (unknown.empty()) unknown.assign(grid.cell_count(), 0);
        unknown[static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)] = 1;
      }
    }
  }

  // 5. The summary: the classes by the same comparisons, and the pixels near a threshold.
  RosImageSummary sum;
  sum.free_thresh = free_th;
  sum.occupied_thresh = occ_th;
  sum.negate = negate;
  sum.maxval = static_cast<std::uint32_t>(img.maxval);
  sum.unknown_blocked = unknown_blocked;
  const auto note_near = [](std::size_t& count, std::uint32_t& lo, std::uint32_t& hi, std::uint32_t v, std::size_t n) {
    if (count == 0 || v < lo) lo = v;
    if (count == 0 || v > hi) hi = v;
    count += n;
  };
  constexpr double band = RosImageSummary::kNearBand;
  for (std::size_t v = 0; v < histogram.size(); ++v) {
    const std::size_t n = histogram[v];
    if (n == 0) continue;
    const double dv = static_cast<double>(v);
    const double occ = negate ? dv / maxv : (maxv - dv) / maxv;
    const auto grey = static_cast<std::uint32_t>(v);
    if (occ > occ_th) sum.occupied += n;
    else if (occ < free_th) sum.free += n;
    else sum.unknown += n;
    if (occ < free_th && occ >= free_th - band)
      note_near(sum.near_free, sum.near_free_grey_min, sum.near_free_grey_max, grey, n);
    if (occ <= occ_th && occ >= occ_th - band)
      note_near(sum.near_occupied, sum.near_occupied_grey_min, sum.near_occupied_grey_max, grey, n);
  }
  return LoadedMap{std::move(grid), std::nullopt, std::nullopt, yaml_path, sum, std::move(unknown)};
}

std::vector<std::string> near_threshold_notes(const RosImageSummary& s) {
  const auto grey = [&](std::uint32_t lo, std::uint32_t hi) {
    return "grey " + std::to_string(lo) + (lo == hi ? "" : ".." + std::to_string(hi)) + " of " +
           std::to_string(s.maxval);
  };
  const std::string band = detail::format_double(RosImageSummary::kNearBand);
  std::vector<std::string> out;
  if (s.near_free > 0) {
    out.push_back(std::to_string(s.near_free) + " pixels (" + grey(s.near_free_grey_min, s.near_free_grey_max) +
                  ") lie within " + band + " of free_thresh " + detail::format_double(s.free_thresh) +
                  " and are read as free: unexplored space may be read as free (map_server's rule; lower "
                  "free_thresh or paint unexplored space with map_saver's unknown grey 205, docs/real_maps.md)");
  }
  if (s.near_occupied > 0) {
    out.push_back(std::to_string(s.near_occupied) + " pixels (" +
                  grey(s.near_occupied_grey_min, s.near_occupied_grey_max) + ") lie within " + band +
                  " of occupied_thresh " + detail::format_double(s.occupied_thresh) +
                  " and are not read as occupied: faint walls may be read as free or unknown");
  }
  return out;
}

void write_ros_map(const std::string& yaml_path, const GridMap& map) {
  write_ros_map(yaml_path, map, std::vector<std::uint8_t>{});
}

void write_ros_map(const std::string& yaml_path, const GridMap& map, const std::vector<std::uint8_t>& unknown) {
  namespace fs = std::filesystem;
  // NB: an empty `unknown` comes only from the two-argument overload (no unknown cells).
  if (!unknown.empty() && unknown.size() != map.cell_count()) {
    throw InvalidInput("write_ros_map: unknown has " + std::to_string(unknown.size()) +
                       " entries; expected one per cell (" + std::to_string(map.cell_count()) + ")");
  }
  if (map.empty()) throw InvalidInput("write_ros_map: the map is empty (0x0)");
  fs::path pgm(yaml_path);
  pgm.replace_extension(".pgm");
  if (pgm == fs::path(yaml_path)) {
    throw InvalidInput("write_ros_map: the yaml path '" + yaml_path + "' must not end in .pgm");
  }
  // 1. The image: P5, 8-bit, top row first, 0 = occupied, 254 = free.
  std::string img = std::string("P5\n# chargenav map: 0 = occupied, 254 = free") +
                    (unknown.empty() ? "" : ", 205 = unknown") + "\n" + std::to_string(map.width()) + " " +
                    std::to_string(map.height()) + "\n255\n";
  img.reserve(img.size() + map.cell_count());
  for (int y = map.height() - 1; y >= 0; --y) {
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width());
    for (int x = 0; x < map.width(); ++x) {
      const bool unk = !unknown.empty() && unknown[row + static_cast<std::size_t>(x)] != 0;
      img += static_cast<char>(unk ? 205 : map.blocked({x, y}) ? 0 : 254);
    }
  }
  write_file_atomic(pgm.string(), img);
  // 2. The yaml, naming the image relative to itself.
  std::string y;
  y += "image: " + yaml_scalar(pgm.filename().string()) + "\n";
  y += "mode: trinary\n";
  y += "resolution: " + detail::format_double(map.resolution()) + "\n";
  y += "origin: [" + detail::format_double(map.origin().x) + ", " + detail::format_double(map.origin().y) +
       ", 0.0]\n";
  y += "negate: 0\n";
  y += "occupied_thresh: 0.65\n";
  y += "free_thresh: 0.196\n";
  write_file_atomic(yaml_path, y);
}

}  // namespace chargenav
