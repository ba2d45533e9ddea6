// Limits before allocation (docs/reliability.md, "Limits"): a header that claims
// more cells than MapLoadOptions::max_cells (or GridMap's 2^30 with its border), an
// .npy shape of 10^12, a PGM shorter than its header, a file longer than
// MapLoadOptions::max_file_bytes: each is refused with a ParseError naming the file,
// the field and the limit, from a file of a few bytes, so nothing large is allocated.
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/map_io.hpp"
#include "grid_test_util.hpp"

using namespace chargenav;

namespace {

using test::TempDir;

/// Runs f, expects a ParseError whose message contains every needle; returns it.
std::string parse_error(const std::function<void()>& f, std::initializer_list<std::string> needles) {
  try {
    f();
  } catch (const ParseError& e) {
    const std::string m = e.what();
    for (const std::string& n : needles) EXPECT_NE(m.find(n), std::string::npos) << "'" << m << "' lacks '" << n << "'";
    return m;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ParseError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected a ParseError, nothing was thrown";
  return {};
}

std::string npy_file(const std::string& dict, const std::string& data) {
  std::string h = dict;
  while ((10 + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\0';
  out += static_cast<char>(h.size() & 0xff);
  out += static_cast<char>((h.size() >> 8) & 0xff);
  return out + h + data;
}

std::string ros_yaml(const std::string& image) {
  return "image: " + image +
         "\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

const std::string kDefaultLimit = std::to_string(MapLoadOptions::kDefaultMaxCells);

}  // namespace

TEST(MapLimits, DefaultsAreDocumented) {
  EXPECT_EQ(MapLoadOptions::kDefaultMaxCells, (std::size_t{1} << 30) - (std::size_t{1} << 20));
  EXPECT_EQ(MapLoadOptions::kDefaultMaxFileBytes, std::size_t{1} << 32);
  const MapLoadOptions o;
  EXPECT_EQ(o.max_cells, MapLoadOptions::kDefaultMaxCells);
  EXPECT_EQ(o.max_file_bytes, MapLoadOptions::kDefaultMaxFileBytes);
}

TEST(MapLimits, MovingAiHeaderOfTenToTheTwelveCells) {
  TempDir d("chargenav_limits");
  const auto p = d.write("huge.map", "type octile\nheight 1000000\nwidth 1000000\nmap\n....\n");
  const std::string m = parse_error([&] { load_movingai_map(p); },
                                    {p + ":4:", "1000000 x 1000000 cells", "header fields 'width' and 'height'",
                                     "limit of " + kDefaultLimit + " cells (MapLoadOptions::max_cells)"});
  // also when the height alone is absurd (no overflow in the check)
  const auto q = d.write("long.map", "type octile\nheight 9223372036854775807\nwidth 9223372036854775807\nmap\n");
  parse_error([&] { load_map(q); }, {"9223372036854775807 x 9223372036854775807 cells", "MapLoadOptions::max_cells"});
}

TEST(MapLimits, MaxCellsCanBeLoweredAndRaisedUpToGridMapsLimit) {
  TempDir d("chargenav_limits");
  const auto p = d.write("m.map", "type octile\nheight 3\nwidth 4\nmap\n@..T\n.GS.\nW..O\n");
  MapLoadOptions o;
  o.max_cells = 11;
  parse_error([&] { load_movingai_map(p, o); }, {"4 x 3 cells", "limit of 11 cells (MapLoadOptions::max_cells)"});
  o.max_cells = 12;
  EXPECT_EQ(load_movingai_map(p, o).grid.obstacle_count(), 4u);
  // Raised past GridMap's own limit, that one still refuses, with its own message:
  // a thin 1 x 2^29 map has 3 x (2^29 + 2) > 2^30 cells with its border.
  o.max_cells = std::size_t{1} << 40;
  const auto thin = d.write("thin.map", "type octile\nheight 536870912\nwidth 1\nmap\n.\n");
  parse_error([&] { load_movingai_map(thin, o); },
              {"1 x 536870912 cells", "GridMap's limit of 2^30 cells including its one-cell border"});
  parse_error([&] { load_movingai_map(thin); }, {"1 x 536870912 cells", "GridMap's limit"});
}

TEST(MapLimits, TextGridHonoursMaxCells) {
  MapLoadOptions o;
  o.max_cells = 5;
  parse_error([&] { parse_text_grid("S..\n..G\n", "t.txt", o); },
              {"t.txt:1:", "3 x 2 cells (the text grid's row length and row count)", "limit of 5 cells"});
  o.max_cells = 6;
  EXPECT_EQ(parse_text_grid("S..\n..G\n", "t.txt", o).grid.width(), 3);
}

TEST(MapLimits, PgmHeaderOfTenToTheTwelvePixels) {
  TempDir d("chargenav_limits");
  const auto yaml = d.write("m.yaml", ros_yaml("m.pgm"));
  const auto pgm = d.write("m.pgm", std::string("P5\n1000000 1000000\n255\n\x00\x01", 24));
  parse_error([&] { load_ros_map(yaml); },
              {pgm + ":2:", "1000000 x 1000000 cells (PGM header fields width and height)",
               "limit of " + kDefaultLimit + " cells (MapLoadOptions::max_cells)"});
  d.write("m.pgm", "P2\n1000000 1000000\n65535\n0 1\n");
  parse_error([&] { load_map(yaml); }, {"m.pgm:2:", "PGM header fields width and height", "MapLoadOptions::max_cells"});
}

TEST(MapLimits, PgmDataShorterThanItsHeader) {
  TempDir d("chargenav_limits");
  const auto yaml = d.write("m.yaml", ros_yaml("m.pgm"));
  // 30000 x 30000 is within the limit, but only 10 of its 9 * 10^8 bytes are there.
  const auto pgm = d.write("m.pgm", "P5\n30000 30000\n255\n0123456789");
  parse_error([&] { load_ros_map(yaml); },
              {pgm + ":", "truncated PGM data: expected 900000000 bytes of pixel data (30000x30000, 1 byte(s) per pixel), found 10"});
  d.write("m.pgm", "P5\n30000 30000\n65535\n0123456789");
  parse_error([&] { load_ros_map(yaml); }, {"expected 1800000000 bytes", "2 byte(s) per pixel", "found 10"});
  d.write("m.pgm", "P2\n30000 30000\n255\n1 2 3\n");
  parse_error([&] { load_ros_map(yaml); }, {"truncated PGM data: expected 900000000 pixel values, found 3"});
}

TEST(MapLimits, NpyShapeOfTenToTheTwelve) {
  TempDir d("chargenav_limits");
  const auto dict = [](const std::string& shape) {
    return "{'descr': '|u1', 'fortran_order': False, 'shape': " + shape + ", }";
  };
  const auto p = d.write("a.npy", npy_file(dict("(1000000000000, 1)"), "\x01"));
  parse_error([&] { load_npy_grid(p); },
              {p + ":", "NPY header field 'shape': dimension 1000000000000",
               "limit of " + kDefaultLimit + " elements (MapLoadOptions::max_cells)"});
  // each dimension within the limit, their product not
  const auto q = d.write("b.npy", npy_file(dict("(1000000, 1000000)"), "\x01"));
  parse_error([&] { load_npy_grid(q); },
              {"NPY header field 'shape' (1000000, 1000000) has more than the limit of " + kDefaultLimit});
  // digits beyond any integer type
  const auto r = d.write("c.npy", npy_file(dict("(123456789012345678901234567890, 2)"), ""));
  parse_error([&] { load_npy_grid(r); }, {"dimension 123456789012345678901234567890", "MapLoadOptions::max_cells"});
  parse_error([&] { load_barn_path(r, 30); }, {"dimension 123456789012345678901234567890"});
  // lowered: a 2 x 3 grid refused at 5 cells
  const auto s = d.write("s.npy", npy_file(dict("(2, 3)"), std::string(6, '\0')));
  MapLoadOptions o;
  o.max_cells = 5;
  parse_error([&] { load_npy_grid(s, o); }, {"(2, 3) has more than the limit of 5 elements"});
  o.max_cells = 6;
  EXPECT_EQ(load_npy_grid(s, o).grid.width(), 3);
  // a path file of 2 x 10^9 elements is refused too
  const auto t = d.write("t.npy", npy_file("{'descr': '<i8', 'fortran_order': False, 'shape': (1000000000, 2), }", ""));
  parse_error([&] { load_barn_path(t, 30); }, {"(1000000000, 2) has more than the limit of " + kDefaultLimit});
}

TEST(MapLimits, FilesLongerThanMaxFileBytes) {
  TempDir d("chargenav_limits");
  const auto p = d.write("m.map", "type octile\nheight 3\nwidth 4\nmap\n@..T\n.GS.\nW..O\n");
  MapLoadOptions o;
  o.max_file_bytes = 10;
  parse_error([&] { load_map(p, o); },
              {p + ":", "file is 48 bytes, larger than the limit of 10 bytes (MapLoadOptions::max_file_bytes)"});
  o.max_file_bytes = 48;
  EXPECT_NO_THROW(load_map(p, o));
  // A yaml naming an endless device: refused before anything is read.
  const auto yaml = d.write("z.yaml", ros_yaml("/dev/zero"));
  parse_error([&] { load_ros_map(yaml); }, {"/dev/zero", "cannot read a device as a map file"});
  // A file whose size is not known in advance (/proc reports 0) is streamed, up to the limit.
  o.max_file_bytes = 10;
  parse_error([&] { load_text_grid("/proc/self/maps", o); },
              {"/proc/self/maps: file is longer than the limit of 10 bytes (MapLoadOptions::max_file_bytes)"});
}
