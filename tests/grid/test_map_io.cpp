// Map loaders and writers (grid/map_io.hpp): the shared benchmark files, every
// documented error on small malformed inputs, round trips, and the paper maps.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <string>
#include <vector>

#include "grid_test_util.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/grid/random_map.hpp"

using namespace chargenav;
namespace fs = std::filesystem;

namespace {

const fs::path kShared = CHARGENAV_SHARED_DATA;
const fs::path kSource = CHARGENAV_SOURCE_DIR;

using test::TempDir;

/// Runs f, expects a ParseError, checks its line (-1: any) and that the message
/// contains `needle`; returns the message.
std::string expect_parse_error(const std::function<void()>& f, int line, const std::string& needle) {
  try {
    f();
  } catch (const ParseError& e) {
    if (line >= 0) EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' lacks '" << needle << "'";
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ParseError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected ParseError containing '" << needle << "', nothing was thrown";
  return {};
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Fails the test (never skips) when the third-party data is missing.
#define REQUIRE_SHARED(rel)                                                                 \
  ASSERT_TRUE(fs::exists(kShared / (rel)))                                                  \
      << "third-party benchmark data missing: " << (kShared / (rel)).string()               \
      << " (the repository's data/third_party, or CHARGENAV_SHARED_DATA; see its README.md)"

const int kBarnIds[] = {0, 15, 30, 45, 60, 75, 90, 105, 120, 135};

// ---- independent raw readers used to cross-check the loaders ----

struct RawMovingAi {
  int width = 0, height = 0;
  std::vector<std::string> rows;  // top row first
};

RawMovingAi read_movingai_raw(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  RawMovingAi r;
  std::string line;
  bool in_map = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!in_map) {
      std::istringstream ss(line);
      std::string key;
      ss >> key;
      if (key == "height") ss >> r.height;
      if (key == "width") ss >> r.width;
      if (key == "map") in_map = true;
    } else if (!line.empty()) {
      r.rows.push_back(line);
    }
  }
  return r;
}

/// int64 little-endian 2-D NPY v1 (the BARN files), read by hand.
struct RawNpy {
  long long rows = 0, cols = 0;
  std::vector<long long> v;
};
RawNpy read_barn_npy_raw(const fs::path& p) {
  const std::string b = read_bytes(p);
  RawNpy r;
  const std::size_t hl = static_cast<unsigned char>(b[8]) | (static_cast<unsigned char>(b[9]) << 8);
  const std::string header = b.substr(10, hl);
  const std::size_t lp = header.find("'shape': (");
  std::sscanf(header.c_str() + lp + 10, "%lld, %lld", &r.rows, &r.cols);
  const std::size_t n = static_cast<std::size_t>(r.rows * r.cols);
  r.v.resize(n);
  std::memcpy(r.v.data(), b.data() + 10 + hl, n * 8);  // NB: host is little-endian
  return r;
}

std::string npy_file(int major, const std::string& dict, const std::string& data) {
  std::string h = dict;
  const std::size_t pre = major == 1 ? 10 : 12;
  while ((pre + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(major);
  out += '\0';
  const std::size_t len = h.size();
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>((len >> 8) & 0xff);
  if (major != 1) {
    out += static_cast<char>((len >> 16) & 0xff);
    out += static_cast<char>((len >> 24) & 0xff);
  }
  return out + h + data;
}

std::string ros_yaml(const std::string& image, const std::string& extra = "") {
  return "image: " + image +
         "\nresolution: 0.5\norigin: [1.5, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" +
         extra;
}

}  // namespace

// ===========================================================================
// MovingAI
// ===========================================================================

TEST(MovingAi, LoadsEverySharedMapAndAgreesWithTheRawText) {
  REQUIRE_SHARED("movingai");
  int maps = 0;
  for (const auto& e : fs::directory_iterator(kShared / "movingai")) {
    if (e.path().extension() != ".map") continue;
    ++maps;
    SCOPED_TRACE(e.path().string());
    const RawMovingAi raw = read_movingai_raw(e.path());
    const LoadedMap m = load_movingai_map(e.path().string());
    ASSERT_EQ(m.grid.width(), raw.width);
    ASSERT_EQ(m.grid.height(), raw.height);
    ASSERT_EQ(static_cast<int>(raw.rows.size()), raw.height);
    EXPECT_DOUBLE_EQ(m.grid.resolution(), 1.0);
    std::size_t blocked = 0;
    bool all_agree = true;
    for (int r = 0; r < raw.height; ++r)
      for (int c = 0; c < raw.width; ++c) {
        const bool b = std::strchr("@OTW", raw.rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]) != nullptr;
        blocked += b;
        all_agree &= m.grid.blocked({c, raw.height - 1 - r}) == b;  // NB: file row 0 = top
      }
    EXPECT_TRUE(all_agree);
    EXPECT_EQ(m.grid.obstacle_count(), blocked);
    EXPECT_GT(blocked, 0u);
  }
  EXPECT_EQ(maps, 9) << "expected the 9 MovingAI maps listed in the shared README";
}

TEST(MovingAi, BerlinHasCrlfAndNoFinalNewline) {
  REQUIRE_SHARED("movingai/Berlin_0_256.map");
  const std::string b = read_bytes(kShared / "movingai/Berlin_0_256.map");
  ASSERT_NE(b.find("\r\n"), std::string::npos);
  ASSERT_NE(b.back(), '\n');
  const LoadedMap m = load_movingai_map((kShared / "movingai/Berlin_0_256.map").string());
  EXPECT_EQ(m.grid.width(), 256);
  EXPECT_EQ(m.grid.height(), 256);
}

TEST(MovingAi, SmallMapRowFlipAndCharacters) {
  TempDir d("chargenav_map_io");
  // top row "@.T", bottom row "GSW"; CRLF everywhere and no final newline
  const auto p = d.write("a.map", "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n@.T\r\nGSW");
  const LoadedMap m = load_movingai_map(p);
  ASSERT_EQ(m.grid.width(), 3);
  ASSERT_EQ(m.grid.height(), 2);
  EXPECT_TRUE(m.grid.blocked({0, 1}));
  EXPECT_FALSE(m.grid.blocked({1, 1}));
  EXPECT_TRUE(m.grid.blocked({2, 1}));
  EXPECT_FALSE(m.grid.blocked({0, 0}));
  EXPECT_FALSE(m.grid.blocked({1, 0}));
  EXPECT_TRUE(m.grid.blocked({2, 0}));
  MapLoadOptions o;
  o.movingai_resolution_m = 0.25;
  EXPECT_DOUBLE_EQ(load_movingai_map(p, o).grid.resolution(), 0.25);
  // width before height, trailing blank lines are fine
  const auto q = d.write("b.map", "type octile\nwidth 2\nheight 1\nmap\n.@\n\n\n");
  EXPECT_EQ(load_movingai_map(q).grid.obstacle_count(), 1u);
}

TEST(MovingAi, Errors) {
  TempDir d("chargenav_map_io");
  const auto load = [&](const std::string& name, const std::string& text) {
    const auto p = d.write(name, text);
    return [p] { load_movingai_map(p); };
  };
  expect_parse_error([&] { load_movingai_map((d.path() / "missing.map").string()); }, 0, "cannot open");
  expect_parse_error(load("empty.map", ""), 0, "empty file");
  expect_parse_error(load("blank.map", "\n  \r\n"), 0, "empty file");
  expect_parse_error(load("type.map", "type tile\nheight 1\nwidth 1\nmap\n.\n"), 1, "expected 'type octile'");
  expect_parse_error(load("hdr.map", "type octile\nheigth 1\nwidth 1\nmap\n.\n"), 2, "bad header line");
  expect_parse_error(load("notype.map", "height 1\nwidth 1\nmap\n.\n"), 3, "no 'type octile'");
  expect_parse_error(load("nowidth.map", "type octile\nheight 1\nmap\n.\n"), 3, "no 'width W'");
  expect_parse_error(load("nomap.map", "type octile\nheight 1\nwidth 1\n"), 3, "file ends inside the header");
  expect_parse_error(load("zero.map", "type octile\nheight 0\nwidth 3\nmap\n"), 2, "positive integer");
  expect_parse_error(load("neg.map", "type octile\nheight 2\nwidth -3\nmap\n"), 3, "positive integer");
  expect_parse_error(load("nan.map", "type octile\nheight x\nwidth 3\nmap\n"), 2, "positive integer");
  expect_parse_error(load("huge.map", "type octile\nheight 100000\nwidth 100000\nmap\n"), 4, "larger than");
  expect_parse_error(load("fewer.map", "type octile\nheight 3\nwidth 2\nmap\n..\n..\n"), 6, "ends after 2 map rows");
  expect_parse_error(load("more.map", "type octile\nheight 1\nwidth 2\nmap\n..\n..\n"), 6, "more map rows");
  expect_parse_error(load("short.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n"), 6, "has 2 characters");
  expect_parse_error(load("long.map", "type octile\nheight 2\nwidth 3\nmap\n....\n...\n"), 5, "has 4 characters");
  const std::string msg =
      expect_parse_error(load("char.map", "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n"), 6, "column 2");
  EXPECT_NE(msg.find("'x'"), std::string::npos) << msg;
}

// ===========================================================================
// Text grid
// ===========================================================================

TEST(TextGrid, ParsesHeaderStartGoalAndFlipsRows) {
  const LoadedMap m = parse_text_grid(
      "# a comment: with a colon\n# resolution: 0.5\n# origin: -1.25, 3\n#\tanother comment\n\n"
      "S.#\r\n.#G\n#..  \n",
      "t.txt");
  ASSERT_EQ(m.grid.width(), 3);
  ASSERT_EQ(m.grid.height(), 3);
  EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.5);
  EXPECT_EQ(m.grid.origin(), (Vec2{-1.25, 3.0}));
  ASSERT_TRUE(m.start && m.goal);
  EXPECT_EQ(*m.start, (Cell{0, 2}));
  EXPECT_EQ(*m.goal, (Cell{2, 1}));
  EXPECT_TRUE(m.grid.blocked({2, 2}));
  EXPECT_TRUE(m.grid.blocked({1, 1}));
  EXPECT_TRUE(m.grid.blocked({0, 0}));
  EXPECT_EQ(m.grid.obstacle_count(), 3u);
  EXPECT_EQ(m.source, "t.txt");
  // no header, no S/G, a 1-wide map whose rows start with '#'
  const LoadedMap n = parse_text_grid("#\n.\n#");
  EXPECT_EQ(n.grid.width(), 1);
  EXPECT_EQ(n.grid.height(), 3);
  EXPECT_EQ(n.grid.obstacle_count(), 2u);
  EXPECT_FALSE(n.start || n.goal);
  EXPECT_DOUBLE_EQ(n.grid.resolution(), 1.0);
}

TEST(TextGrid, Errors) {
  const auto parse = [](const std::string& t) { return [t] { parse_text_grid(t, "g.txt"); }; };
  expect_parse_error(parse(""), 0, "empty text grid");
  expect_parse_error(parse("# resolution: 2\n\n"), 0, "empty text grid");
  expect_parse_error(parse("...\n..\n"), 2, "row has 2 cells; expected 3");
  expect_parse_error(parse("...\n....\n"), 2, "row has 4 cells");
  const std::string m1 = expect_parse_error(parse("...\n.a.\n"), 2, "column 2: unexpected character 'a'");
  expect_parse_error(parse("..\n .\n.."), 2, "column 1: unexpected character ' '");
  expect_parse_error(parse("S.\n.S\n"), 2, "column 2: second start 'S'; the first is on line 1 column 1");
  expect_parse_error(parse("G.\n.G\n"), 2, "second goal 'G'");
  expect_parse_error(parse("# resolution: 0\n..\n"), 1, "positive");
  expect_parse_error(parse("# resolution: -1\n..\n"), 1, "positive");
  expect_parse_error(parse("# resolution: abc\n..\n"), 1, "positive");
  expect_parse_error(parse("# resolution: 1\n# resolution: 2\n..\n"), 2, "given twice");
  expect_parse_error(parse("# origin: 1\n..\n"), 1, "origin must be two finite numbers");
  expect_parse_error(parse("# origin: 1 2 3\n..\n"), 1, "origin must be two");
  expect_parse_error(parse("..\n\n..\n"), 2, "blank line inside the grid");
  expect_parse_error(parse("..\n# late\n..\n"), 2, "comments are allowed only before");
  expect_parse_error(parse("#resolution: 1\n..\n"), 1, "unexpected character 'r'");
  TempDir d("chargenav_map_io");
  expect_parse_error([&] { load_text_grid((d.path() / "nope.txt").string()); }, 0, "cannot open");
  expect_parse_error([&] { load_text_grid(d.write("e.txt", "")); }, 0, "empty text grid");
  expect_parse_error([&] { load_text_grid(d.path().string()); }, 0, "directory");
}

TEST(TextGrid, FormatParseRoundTripOnRandomMaps) {
  Rng rng(7);
  for (int i = 0; i < 40; ++i) {
    RandomMapOptions o;
    o.width = static_cast<int>(rng.uniform_int(1, 30));
    o.height = static_cast<int>(rng.uniform_int(1, 30));
    o.obstacle_ratio = rng.uniform(0.0, 0.6);
    o.seed = static_cast<std::uint64_t>(i);
    o.resolution = rng.uniform(0.01, 3.0);  // arbitrary doubles must survive exactly
    const GridMap r = make_random_map(o);
    // the same cells with an arbitrary (negative, non-round) origin
    GridMap g(r.width(), r.height(), r.resolution(), {rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0)});
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) g.set_blocked({x, y}, r.blocked({x, y}));
    LoadedMap m{g, std::nullopt, std::nullopt, ""};
    if (auto pr = pick_connected_pair(m.grid, rng)) {
      m.start = pr->first;
      m.goal = pr->second;
    }
    const std::string text = format_text_grid(m);
    const LoadedMap back = parse_text_grid(text);
    EXPECT_EQ(back.grid, m.grid) << text;
    EXPECT_EQ(back.start, m.start);
    EXPECT_EQ(back.goal, m.goal);
  }
  GridMap g(4, 3, 0.1 + 0.2, {-1.0 / 3.0, 1e-7});
  g.set_blocked({3, 2});
  const LoadedMap m{g, Cell{0, 0}, Cell{2, 2}, ""};
  TempDir d("chargenav_map_io");
  const std::string p = (d.path() / "rt.grid").string();
  write_text_grid(p, m);
  const LoadedMap back = load_map(p);
  EXPECT_EQ(back.grid, g);
  EXPECT_EQ(back.start, m.start);
  EXPECT_EQ(back.goal, m.goal);
  EXPECT_EQ(d.entries(), std::vector<std::string>{"rt.grid"});  // no temp file left
}

TEST(TextGrid, FormatRejectsUnrepresentableStartGoal) {
  GridMap g(3, 3);
  g.set_blocked({1, 1});
  EXPECT_THROW(format_text_grid({g, Cell{1, 1}, std::nullopt, ""}), InvalidInput);
  EXPECT_THROW(format_text_grid({g, Cell{5, 0}, std::nullopt, ""}), InvalidInput);
  EXPECT_THROW(format_text_grid({g, Cell{0, 0}, Cell{0, 0}, ""}), InvalidInput);
  EXPECT_THROW(format_text_grid({GridMap(), std::nullopt, std::nullopt, ""}), InvalidInput);
}

// ===========================================================================
// Atomic writes
// ===========================================================================

TEST(AtomicWrite, FailuresLeaveNoTargetAndNoTempFile) {
  TempDir d("chargenav_map_io");
  const LoadedMap m{GridMap(2, 2), std::nullopt, std::nullopt, ""};
  // 1. missing folder: refused before anything is created
  expect_parse_error([&] { write_text_grid((d.path() / "no/such/dir/x.txt").string(), m); }, 0,
                     "does not exist");
  EXPECT_TRUE(d.entries().empty());
  // 2. the target is a directory: refused, no temporary file left
  fs::create_directory(d.path() / "target.txt");
  expect_parse_error([&] { write_text_grid((d.path() / "target.txt").string(), m); }, 0, "is a folder");
  EXPECT_EQ(d.entries(), std::vector<std::string>{"target.txt"});
  expect_parse_error([&] { write_ros_map((d.path() / "target.txt").string(), m.grid); }, 0, "is a folder");
  // the PGM (written first) succeeded; the yaml failed and left no temp file
  EXPECT_EQ(d.entries(), (std::vector<std::string>{"target.pgm", "target.txt"}));
  // 3. overwriting an existing file replaces it completely
  const std::string p = d.write("over.txt", std::string(10000, 'x'));
  write_text_grid(p, m);
  EXPECT_EQ(read_bytes(p), format_text_grid(m));
  EXPECT_THROW(write_ros_map((d.path() / "a.pgm").string(), m.grid), InvalidInput);
}

// ===========================================================================
// ROS map_server YAML + PGM
// ===========================================================================

TEST(RosMap, LoadsTheBarnYamlPgmMaps) {
  REQUIRE_SHARED("barn/map_files");
  for (int id : kBarnIds) {
    const fs::path yaml = kShared / "barn/map_files" / ("yaml_" + std::to_string(id) + ".yaml");
    SCOPED_TRACE(yaml.string());
    ASSERT_TRUE(fs::exists(yaml));
    const std::string ytext = read_bytes(yaml);
    EXPECT_NE(ytext.back(), '\n') << "the BARN yaml files end without a newline";
    const LoadedMap m = load_ros_map(yaml.string());
    ASSERT_EQ(m.grid.width(), 30);
    ASSERT_EQ(m.grid.height(), 66);
    EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.15);
    EXPECT_EQ(m.grid.origin(), (Vec2{-4.5, 0.0}));
    // independent decode of the P5 image: 0 = occupied, 255 = free, top row first
    const std::string pgm = read_bytes(kShared / "barn/map_files" / ("map_pgm_" + std::to_string(id) + ".pgm"));
    const std::string pixels = pgm.substr(pgm.size() - 30 * 66);
    bool agree = true;
    for (int r = 0; r < 66; ++r)
      for (int c = 0; c < 30; ++c)
        agree &= m.grid.blocked({c, 65 - r}) == (static_cast<unsigned char>(pixels[static_cast<std::size_t>(r * 30 + c)]) < 128);
    EXPECT_TRUE(agree);
    // the bottom PGM row is a wall; the top three rows (the exit) are open
    for (int x = 0; x < 30; ++x) {
      EXPECT_TRUE(m.grid.blocked({x, 0}));
      EXPECT_FALSE(m.grid.blocked({x, 65}));
    }
  }
}

TEST(RosMap, BarnPgmIsTheNpyGridTransposedAndShifted) {
  // docs/formats.md: npy grid[r][c] (r lateral, c along travel) is PGM pixel
  // (row 32 - c, column r); in loaded cells: npy Cell{c, 29 - r} == ros Cell{r, 33 + c}.
  REQUIRE_SHARED("barn/grid_files");
  REQUIRE_SHARED("barn/map_files");
  for (int id : kBarnIds) {
    SCOPED_TRACE(id);
    const LoadedMap g = load_npy_grid((kShared / "barn/grid_files" / ("grid_" + std::to_string(id) + ".npy")).string());
    const LoadedMap p = load_ros_map((kShared / "barn/map_files" / ("yaml_" + std::to_string(id) + ".yaml")).string());
    int mismatches = 0;
    for (int r = 0; r < 30; ++r)
      for (int c = 0; c < 30; ++c) mismatches += g.grid.blocked({c, 29 - r}) != p.grid.blocked({r, 33 + c});
    EXPECT_EQ(mismatches, 0);
  }
}

TEST(RosMap, TrinaryThresholdsNegateAndUnknown) {
  TempDir d("chargenav_map_io");
  // P2 with comments, maxval 255: 0 -> p=1 occupied, 255 -> p=0 free, 128 -> p=0.498 unknown
  d.write("img.pgm", "P2\n# a comment\n3 # inline comment\n2\n255\n0 255 128\n# between\n255 0 255\n");
  d.write("a.yaml", ros_yaml("img.pgm"));
  const LoadedMap m = load_ros_map((d.path() / "a.yaml").string());
  ASSERT_EQ(m.grid.width(), 3);
  ASSERT_EQ(m.grid.height(), 2);
  EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.5);
  EXPECT_EQ(m.grid.origin(), (Vec2{1.5, -2.0}));
  EXPECT_TRUE(m.grid.blocked({0, 1}));   // 0
  EXPECT_FALSE(m.grid.blocked({1, 1}));  // 255
  EXPECT_TRUE(m.grid.blocked({2, 1}));   // unknown -> blocked by default
  EXPECT_FALSE(m.grid.blocked({0, 0}));
  EXPECT_TRUE(m.grid.blocked({1, 0}));
  MapLoadOptions free_unknown;
  free_unknown.unknown = UnknownCells::free;
  EXPECT_FALSE(load_ros_map((d.path() / "a.yaml").string(), free_unknown).grid.blocked({2, 1}));
  // negate: p = v / maxval, so white is occupied
  d.write("n.yaml", ros_yaml("img.pgm").replace(ros_yaml("img.pgm").find("negate: 0"), 9, "negate: 1"));
  const LoadedMap n = load_ros_map((d.path() / "n.yaml").string());
  EXPECT_FALSE(n.grid.blocked({0, 1}));
  EXPECT_TRUE(n.grid.blocked({1, 1}));
  EXPECT_TRUE(n.grid.blocked({2, 1}));  // 128/255 = 0.502: between the thresholds
  // strict comparisons as map_server: with equal thresholds 0.5 (BARN), p == 0.5 is unknown
  d.write("half.pgm", "P2 3 1 2\n0 1 2\n");
  d.write("h.yaml", "image: half.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: false\n"
                    "occupied_thresh: 0.5\nfree_thresh: 0.5\nmode: trinary");
  const LoadedMap h = load_ros_map((d.path() / "h.yaml").string());
  EXPECT_TRUE(h.grid.blocked({0, 0}));   // p = 1
  EXPECT_TRUE(h.grid.blocked({1, 0}));   // p = 0.5: unknown -> blocked
  EXPECT_FALSE(h.grid.blocked({2, 0}));  // p = 0
  EXPECT_FALSE(load_ros_map((d.path() / "h.yaml").string(), free_unknown).grid.blocked({1, 0}));
}

// Issue 23, point 9: a hand-made map whose exterior is grey 206, one level lighter than
// map_server's free threshold 0.196 (p = 49/255 = 0.192), is free by map_server's rule,
// so unexplored space is planned through; the load summary counts those pixels (and a
// faint wall just under occupied_thresh) so a user sees why. The expected counts come
// from the image as built here, not from the loader's classification.
TEST(RosMap, SummaryCountsPixelsNearTheThresholds) {
  TempDir d("chargenav_map_io");
  constexpr int kW = 24, kH = 16;
  const auto image = [&](unsigned char exterior) {
    std::vector<unsigned char> px(static_cast<std::size_t>(kW * kH), 254);   // free
    for (int r = 0; r < kH; ++r)
      for (int c = 0; c < kW; ++c) {
        unsigned char& v = px[static_cast<std::size_t>(r * kW + c)];
        if (r < 2 || r >= kH - 2 || c < 2 || c >= kW - 2) v = exterior;    // a 2-pixel ring outside
        else if (c == 6 && r >= 4 && r < 12) v = 0;                         // a wall
        else if (c == 12 && r >= 4 && r < 12) v = 90;                       // p = 0.647: a faint wall
        else if (r == 3 && c >= 16 && c < 20) v = 205;                      // map_saver's unknown
      }
    return px;
  };
  const auto write = [&](const std::string& name, const std::vector<unsigned char>& px) {
    d.write(name + ".pgm", "P5\n" + std::to_string(kW) + " " + std::to_string(kH) + "\n255\n" +
                               std::string(px.begin(), px.end()));
    d.write(name + ".yaml", "image: " + name + ".pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    return load_ros_map((d.path() / (name + ".yaml")).string());
  };
  const auto count = [](const std::vector<unsigned char>& px, unsigned char v) {
    return static_cast<std::size_t>(std::count(px.begin(), px.end(), v));
  };

  const std::vector<unsigned char> px = image(206);
  const LoadedMap m = write("grey206", px);
  ASSERT_TRUE(m.ros_image.has_value());
  const RosImageSummary& s = *m.ros_image;
  const std::size_t ring = count(px, 206);
  ASSERT_EQ(ring, static_cast<std::size_t>(2 * 2 * kW + 2 * 2 * (kH - 4)));
  EXPECT_EQ(s.free, ring + count(px, 254));
  EXPECT_EQ(s.occupied, count(px, 0));
  EXPECT_EQ(s.unknown, count(px, 90) + count(px, 205));
  EXPECT_EQ(s.free + s.occupied + s.unknown, static_cast<std::size_t>(kW * kH));
  EXPECT_EQ(s.near_free, ring);
  EXPECT_EQ(s.near_free_grey_min, 206u);
  EXPECT_EQ(s.near_free_grey_max, 206u);
  EXPECT_EQ(s.near_occupied, count(px, 90));
  EXPECT_EQ(s.near_occupied_grey_min, 90u);
  EXPECT_FALSE(m.grid.blocked({0, 0}));  // the exterior is free, as map_server reads it
  const std::vector<std::string> notes = near_threshold_notes(s);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_NE(notes[0].find(std::to_string(ring) + " pixels (grey 206 of 255) lie within 0.02 of free_thresh 0.196"),
            std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("unexplored space may be read as free"), std::string::npos) << notes[0];
  EXPECT_NE(notes[1].find(std::to_string(count(px, 90)) + " pixels (grey 90 of 255)"), std::string::npos) << notes[1];
  EXPECT_NE(notes[1].find("occupied_thresh 0.65"), std::string::npos) << notes[1];

  // The exterior painted with map_saver's unknown grey 205 (p = 0.196078, just above
  // free_thresh) is unknown: nothing near the free threshold, only the faint wall.
  const std::vector<unsigned char> px205 = image(205);
  const LoadedMap u = write("grey205", px205);
  ASSERT_TRUE(u.ros_image.has_value());
  EXPECT_EQ(u.ros_image->near_free, 0u);
  EXPECT_EQ(u.ros_image->unknown, count(px205, 205) + count(px205, 90));
  EXPECT_TRUE(u.grid.blocked({0, 0}));
  EXPECT_EQ(near_threshold_notes(*u.ros_image).size(), 1u);
  // Other formats carry no image summary.
  EXPECT_FALSE(parse_text_grid("..\n.#\n").ros_image.has_value());
}

// The shipped ROS maps: the summary's classes agree with the grid (unknown read as
// blocked: blocked cells = occupied + unknown pixels), and none has pixels near a
// threshold, so loading them prints no note.
TEST(RosMap, SummaryOfTheSharedMapsAgreesWithTheGrid) {
  for (const char* name : {"depot", "tb3_sandbox", "map_circular", "smoothers_world"}) {
    const fs::path yaml = kShared / "ros" / (std::string(name) + ".yaml");
    REQUIRE_SHARED(fs::path("ros") / (std::string(name) + ".yaml"));
    SCOPED_TRACE(yaml.string());
    const LoadedMap m = load_ros_map(yaml.string());
    ASSERT_TRUE(m.ros_image.has_value());
    const RosImageSummary& s = *m.ros_image;
    EXPECT_EQ(s.free + s.occupied + s.unknown, m.grid.cell_count());
    std::size_t blocked = 0;
    for (int y = 0; y < m.grid.height(); ++y)
      for (int x = 0; x < m.grid.width(); ++x) blocked += m.grid.blocked({x, y}) ? 1 : 0;
    EXPECT_EQ(blocked, s.occupied + s.unknown);
    EXPECT_TRUE(near_threshold_notes(s).empty());
  }
}

TEST(RosMap, SixteenBitP5AndImagePaths) {
  TempDir d("chargenav_map_io");
  std::string px;
  for (unsigned v : {0u, 65535u, 40000u, 1000u}) {  // big-endian samples
    px += static_cast<char>(v >> 8);
    px += static_cast<char>(v & 0xff);
  }
  d.write("sub/deep.pgm", "P5\n# 16-bit\n2 2\n65535\n" + px);
  d.write("a.yaml", ros_yaml("sub/deep.pgm"));  // relative to the yaml's folder
  const LoadedMap m = load_ros_map((d.path() / "a.yaml").string());
  EXPECT_TRUE(m.grid.blocked({0, 1}));   // 0: p = 1
  EXPECT_FALSE(m.grid.blocked({1, 1}));  // 65535: p = 0
  EXPECT_TRUE(m.grid.blocked({0, 0}));   // 40000: p = 0.39 unknown -> blocked
  EXPECT_TRUE(m.grid.blocked({1, 0}));   // 1000: p = 0.985 occupied
  // an absolute image path; the yaml in another folder
  d.write("other/b.yaml", ros_yaml((d.path() / "sub/deep.pgm").string()));
  EXPECT_EQ(load_map((d.path() / "other/b.yaml").string()).grid, m.grid);
}

TEST(RosMap, WriteLoadRoundTrip) {
  TempDir d("chargenav_map_io");
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    RandomMapOptions o;
    o.width = static_cast<int>(3 + seed * 5 % 37);
    o.height = static_cast<int>(2 + seed * 7 % 29);
    o.obstacle_ratio = 0.05 * static_cast<double>(seed);
    o.seed = seed;
    o.resolution = 0.05 * static_cast<double>(seed) + 0.01;
    const GridMap g0 = make_random_map(o);
    GridMap g(g0.width(), g0.height(), g0.resolution(), {-3.7 * static_cast<double>(seed), 0.1 * static_cast<double>(seed)});
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) g.set_blocked({x, y}, g0.blocked({x, y}));
    const std::string yaml = (d.path() / ("m" + std::to_string(seed) + ".yaml")).string();
    write_ros_map(yaml, g);
    EXPECT_EQ(load_ros_map(yaml).grid, g);
    EXPECT_TRUE(fs::exists(d.path() / ("m" + std::to_string(seed) + ".pgm")));
  }
  for (const auto& e : d.entries()) EXPECT_EQ(e.find(".tmp."), std::string::npos) << e;
}

TEST(RosMap, YamlErrors) {
  TempDir d("chargenav_map_io");
  d.write("ok.pgm", "P2 2 1 255 0 255\n");
  const auto yaml = [&](const std::string& name, const std::string& text) {
    const auto p = d.write(name, text);
    return [p] { load_ros_map(p); };
  };
  const std::string good = ros_yaml("ok.pgm");
  const auto without = [&](const std::string& key) {
    std::istringstream in(good);
    std::string out, line;
    while (std::getline(in, line))
      if (line.rfind(key + ":", 0) != 0) out += line + "\n";
    return out;
  };
  EXPECT_NO_THROW(load_ros_map(d.write("good.yaml", good)));
  expect_parse_error([&] { load_ros_map((d.path() / "none.yaml").string()); }, 0, "cannot open");
  expect_parse_error(yaml("empty.yaml", ""), 0, "empty file");
  expect_parse_error(yaml("syntax.yaml", "image: ok.pgm\nresolution: [1, 2\n"), -1, "YAML syntax error");
  expect_parse_error(yaml("list.yaml", "- 1\n- 2\n"), -1, "expected a YAML mapping");
  for (const char* key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    SCOPED_TRACE(key);
    expect_parse_error(yaml(std::string("no_") + key + ".yaml", without(key)), 0,
                       std::string("missing required field '") + key + "'");
  }
  // ill-typed fields name the field and the yaml line
  expect_parse_error(yaml("res.yaml", "image: ok.pgm\nresolution: abc\norigin: [0, 0, 0]\nnegate: 0\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                     2, "field 'resolution' must be");
  expect_parse_error(yaml("res0.yaml", "image: ok.pgm\nresolution: 0\norigin: [0, 0, 0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                     2, "must be positive");
  expect_parse_error(yaml("resneg.yaml", "image: ok.pgm\nresolution: -0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                     2, "must be positive");
  expect_parse_error(yaml("org2.yaml", "image: ok.pgm\nresolution: 1\norigin: [0, 0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                     3, "3 numbers");
  expect_parse_error(yaml("orgs.yaml", "image: ok.pgm\nresolution: 1\norigin: [0, x, 0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                     3, "element 2 must be a number");
  expect_parse_error(yaml("yaw.yaml", "image: ok.pgm\nresolution: 1\norigin: [0, 0, 0.3]\nnegate: 0\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                     3, "yaw 0.3 rad is not supported");
  expect_parse_error(yaml("neg.yaml", "image: ok.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 2\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                     4, "'negate' must be 0 or 1");
  expect_parse_error(yaml("th.yaml", "image: ok.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
                                     "occupied_thresh: 1.5\nfree_thresh: 0.196\n"),
                     5, "must be in [0, 1]");
  expect_parse_error(yaml("mode.yaml", good + "mode: raw\n"), 7, "'mode' must be 'trinary' or 'scale'");
  expect_parse_error(yaml("img.yaml", "image: [a]\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                     1, "field 'image' must be");
  expect_parse_error(yaml("missing_img.yaml", ros_yaml("nothere.pgm")), 1, "cannot read the image 'nothere.pgm'");
}

TEST(RosMap, PgmErrors) {
  TempDir d("chargenav_map_io");
  d.write("a.yaml", ros_yaml("x.pgm"));
  const std::string yaml = (d.path() / "a.yaml").string();
  const auto with_image = [&](const std::string& bytes) {
    d.write("x.pgm", bytes);
    return [yaml] { load_ros_map(yaml); };
  };
  expect_parse_error(with_image(""), 0, "empty file");
  expect_parse_error(with_image("P6\n1 1\n255\n\xff\xff\xff"), 1, "not a PGM image");
  expect_parse_error(with_image("\x89PNG\r\n\x1a\n...."), 1, "PNG images are not supported");
  expect_parse_error(with_image("GIF89a"), 1, "expected magic 'P5'");
  expect_parse_error(with_image("P5\n0 2\n255\n"), 2, "must be positive");
  expect_parse_error(with_image("P5\n2 x\n255\n"), 2, "expected the image height");
  expect_parse_error(with_image("P5\n2 2\n"), 2, "file ends; expected maxval");
  expect_parse_error(with_image("P5\n2 2\n0\n...."), 3, "bad maxval 0");
  expect_parse_error(with_image("P5\n# c\n2 2\n70000\n...."), 4, "bad maxval 70000");
  expect_parse_error(with_image("P5\n2 2\n255\n\x01\x02\x03"), 0, "truncated PGM data: expected 4 bytes");
  expect_parse_error(with_image("P5\n2 2\n65535\n\x01\x02\x03\x04\x05"), 0, "expected 8 bytes");
  expect_parse_error(with_image("P5\n2 1\n255"), 3, "expected one whitespace byte");
  expect_parse_error(with_image("P5\n2 1\n100\n\x10\xff"), 0, "above maxval");
  expect_parse_error(with_image("P2\n2 2\n255\n1 2\n3\n"), 5, "truncated PGM data: expected 4 pixel values, found 3");
  expect_parse_error(with_image("P2\n2 1\n255\n1 x\n"), 4, "expected a pixel value");
  expect_parse_error(with_image("P2\n2 1\n15\n1 16\n"), 4, "above maxval 15");
}

// ===========================================================================
// NPY (BARN)
// ===========================================================================

TEST(Npy, LoadsTheBarnGridsAndAgreesWithTheRawBytes) {
  REQUIRE_SHARED("barn/grid_files");
  for (int id : kBarnIds) {
    const fs::path p = kShared / "barn/grid_files" / ("grid_" + std::to_string(id) + ".npy");
    SCOPED_TRACE(p.string());
    ASSERT_TRUE(fs::exists(p));
    const RawNpy raw = read_barn_npy_raw(p);
    ASSERT_EQ(raw.rows, 30);
    ASSERT_EQ(raw.cols, 30);
    const LoadedMap m = load_npy_grid(p.string());
    ASSERT_EQ(m.grid.width(), 30);
    ASSERT_EQ(m.grid.height(), 30);
    EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.15);
    std::size_t blocked = 0;
    bool agree = true;
    for (int r = 0; r < 30; ++r)
      for (int c = 0; c < 30; ++c) {
        const bool b = raw.v[static_cast<std::size_t>(r * 30 + c)] != 0;
        blocked += b;
        agree &= m.grid.blocked({c, 29 - r}) == b;
      }
    EXPECT_TRUE(agree);
    EXPECT_EQ(m.grid.obstacle_count(), blocked);
    for (int x = 0; x < 30; ++x) {  // array rows 0 and 29 are walls
      EXPECT_TRUE(m.grid.blocked({x, 0}));
      EXPECT_TRUE(m.grid.blocked({x, 29}));
    }
    MapLoadOptions o;
    o.npy_resolution_m = 0.5;
    EXPECT_DOUBLE_EQ(load_map(p.string(), o).grid.resolution(), 0.5);
  }
}

TEST(Npy, BarnPathsAreFreeEightConnectedAndSpanTheGrid) {
  REQUIRE_SHARED("barn/path_files");
  for (int id : kBarnIds) {
    SCOPED_TRACE(id);
    const fs::path pp = kShared / "barn/path_files" / ("path_" + std::to_string(id) + ".npy");
    const LoadedMap g = load_npy_grid((kShared / "barn/grid_files" / ("grid_" + std::to_string(id) + ".npy")).string());
    const RawNpy raw = read_barn_npy_raw(pp);
    ASSERT_EQ(raw.cols, 2);
    ASSERT_GE(raw.rows, 2);
    EXPECT_EQ(raw.v[0], raw.v[2]);  // the duplicated first point
    EXPECT_EQ(raw.v[1], raw.v[3]);
    const std::vector<Cell> path = load_barn_path(pp.string(), 30);
    std::size_t dups = 0;
    for (long long i = 1; i < raw.rows; ++i)
      dups += raw.v[static_cast<std::size_t>(2 * i)] == raw.v[static_cast<std::size_t>(2 * i - 2)] &&
              raw.v[static_cast<std::size_t>(2 * i + 1)] == raw.v[static_cast<std::size_t>(2 * i - 1)];
    EXPECT_EQ(path.size(), static_cast<std::size_t>(raw.rows) - dups);
    EXPECT_EQ(path.front(), (Cell{static_cast<int>(raw.v[1]), 29 - static_cast<int>(raw.v[0])}));
    EXPECT_EQ(path.front().x, 0);
    EXPECT_EQ(path.back().x, 29);
    for (std::size_t i = 0; i < path.size(); ++i) {
      EXPECT_TRUE(g.grid.is_free(path[i])) << "(" << path[i].x << "," << path[i].y << ")";
      if (i > 0) {
        EXPECT_EQ(std::max(std::abs(path[i].x - path[i - 1].x), std::abs(path[i].y - path[i - 1].y)), 1);
      }
    }
  }
}

TEST(Npy, DtypesVersionsAndOrders) {
  TempDir d("chargenav_map_io");
  // 2x3 array [[1,0,0],[0,0,2]] in several encodings
  const auto check = [](const LoadedMap& m) {
    ASSERT_EQ(m.grid.width(), 3);
    ASSERT_EQ(m.grid.height(), 2);
    EXPECT_TRUE(m.grid.blocked({0, 1}));
    EXPECT_TRUE(m.grid.blocked({2, 0}));
    EXPECT_EQ(m.grid.obstacle_count(), 2u);
  };
  const std::string i4 = std::string("\x01\0\0\0\0\0\0\0\0\0\0\0", 12) + std::string("\0\0\0\0\0\0\0\0\x02\0\0\0", 12);
  check(load_npy_grid(d.write("i4.npy", npy_file(1, "{'descr': '<i4', 'fortran_order': False, 'shape': (2, 3), }", i4))));
  check(load_npy_grid(d.write("u1.npy", npy_file(2, "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3)}",
                                                 std::string("\x01\0\0\0\0\xff", 6)))));
  check(load_npy_grid(d.write("b1.npy", npy_file(1, "{\"descr\": \"|b1\", \"fortran_order\": False, \"shape\": (2,3)}",
                                                 std::string("\x01\0\0\0\0\x01", 6)))));
  check(load_npy_grid(d.write("be.npy", npy_file(1, "{'descr': '>i2', 'fortran_order': False, 'shape': (2, 3)}",
                                                 std::string("\0\x01\0\0\0\0\0\0\0\0\x01\0", 12)))));
  // Fortran order: column-major storage of the same array
  check(load_npy_grid(d.write("f.npy", npy_file(1, "{'descr': '|u1', 'fortran_order': True, 'shape': (2, 3)}",
                                                std::string("\x01\0\0\0\0\x07", 6)))));
  // a BARN-like path with duplicates, int32
  std::string pts;
  for (int v : {1, 0, 1, 0, 2, 1, 2, 1, 2, 2}) pts += std::string(reinterpret_cast<const char*>(&v), 4);
  const auto path = load_barn_path(d.write("p.npy", npy_file(1, "{'descr': '<i4', 'fortran_order': False, 'shape': (5, 2)}", pts)), 4);
  EXPECT_EQ(path, (std::vector<Cell>{{0, 2}, {1, 1}, {2, 1}}));
}

TEST(Npy, Errors) {
  TempDir d("chargenav_map_io");
  const auto npy = [&](const std::string& name, const std::string& bytes) {
    const auto p = d.write(name, bytes);
    return [p] { load_npy_grid(p); };
  };
  const std::string data6(6, '\0');
  const auto dict = [](const std::string& descr, const std::string& shape, const std::string& order = "False") {
    return "{'descr': '" + descr + "', 'fortran_order': " + order + ", 'shape': " + shape + ", }";
  };
  expect_parse_error([&] { load_npy_grid((d.path() / "none.npy").string()); }, 0, "cannot open");
  expect_parse_error(npy("empty.npy", ""), 0, "empty file");
  expect_parse_error(npy("magic.npy", std::string("\x93NUMPZ\x01\0\0\0", 10)), 0, "bad NPY magic");
  expect_parse_error(npy("short.npy", "\x93NUMPY\x01"), 0, "too short");
  expect_parse_error(npy("ver.npy", std::string("\x93NUMPY\x04\0\x02\0{}", 12)), 0, "unsupported NPY version 4.0");
  expect_parse_error(npy("hlen.npy", std::string("\x93NUMPY\x01\0\xff\x00{'descr'", 18)), 0, "runs past the end");
  expect_parse_error(npy("dict.npy", npy_file(1, "['descr']", data6)), 0, "bad NPY header: expected '{'");
  expect_parse_error(npy("key.npy", npy_file(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3), 'x': 1}", data6)),
                     0, "unexpected key 'x'");
  expect_parse_error(npy("miss.npy", npy_file(1, "{'descr': '|u1', 'shape': (2, 3)}", data6)), 0, "missing key 'fortran_order'");
  expect_parse_error(npy("bool.npy", npy_file(1, "{'descr': '|u1', 'fortran_order': maybe, 'shape': (2, 3)}", data6)),
                     0, "expected True or False");
  expect_parse_error(npy("f8.npy", npy_file(1, dict("<f8", "(2, 3)"), std::string(48, '\0'))), 0, "unsupported NPY dtype '<f8'");
  expect_parse_error(npy("i3.npy", npy_file(1, dict("<i3", "(2, 3)"), std::string(18, '\0'))), 0, "unsupported NPY dtype");
  expect_parse_error(npy("rec.npy", npy_file(1, "{'descr': [('a', '<i4')], 'fortran_order': False, 'shape': (2,)}", data6)),
                     0, "structured dtypes");
  expect_parse_error(npy("shape.npy", npy_file(1, dict("|u1", "(2, x)"), data6)), 0, "non-negative integer");
  expect_parse_error(npy("1d.npy", npy_file(1, dict("|u1", "(6,)"), data6)), 0, "must be 2-D");
  expect_parse_error(npy("3d.npy", npy_file(1, dict("|u1", "(1, 2, 3)"), data6)), 0, "must be 2-D");
  expect_parse_error(npy("zero.npy", npy_file(1, dict("|u1", "(0, 5)"), "")), 0, "zero size");
  expect_parse_error(npy("trunc.npy", npy_file(1, dict("<i8", "(2, 3)"), std::string(47, '\0'))), 0,
                     "truncated NPY data: expected 48 bytes");
  expect_parse_error(npy("trail.npy", npy_file(1, dict("|u1", "(2, 3)"), std::string(7, '\0'))), 0, "1 bytes after");
  // BARN path files
  const auto path3 = d.write("p3.npy", npy_file(1, dict("|u1", "(2, 3)"), data6));
  expect_parse_error([&] { load_barn_path(path3, 30); }, 0, "shape (N, 2)");
  std::string far(16, '\0');
  far[0] = 40;  // row 40 of a 30-row grid
  const auto pfar = d.write("pfar.npy", npy_file(1, dict("<i8", "(1, 2)"), far));
  expect_parse_error([&] { load_barn_path(pfar, 30); }, 0, "outside a grid of height 30");
  EXPECT_THROW(load_barn_path(pfar, 0), InvalidInput);
}

// ===========================================================================
// Dispatch
// ===========================================================================

TEST(LoadMap, DispatchesOnTheExtension) {
  TempDir d("chargenav_map_io");
  const auto a = d.write("x.MAP", "type octile\nheight 1\nwidth 2\nmap\n@.\n");
  EXPECT_EQ(load_map(a).grid.obstacle_count(), 1u);
  const auto t = d.write("x.txt", "S#G\n");
  EXPECT_EQ(load_map(t).start, (Cell{0, 0}));
  const auto n = d.write("x.npy", npy_file(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (1, 2), }",
                                           std::string("\x01\0", 2)));
  EXPECT_EQ(load_map(n).grid.obstacle_count(), 1u);
  d.write("x.pgm", "P2 1 1 255 0\n");
  const auto y = d.write("x.yml", ros_yaml("x.pgm"));
  EXPECT_EQ(load_map(y).grid.obstacle_count(), 1u);
  const std::string msg = expect_parse_error([&] { load_map(d.write("x.png", "")); }, 0, "unsupported map extension '.png'");
  for (const char* ext : {".map", ".yaml", ".yml", ".npy", ".txt", ".grid"})
    EXPECT_NE(msg.find(ext), std::string::npos) << msg;
  expect_parse_error([&] { load_map((d.path() / "noext").string()); }, 0, "no extension");
  expect_parse_error([&] { load_map((d.path() / "dir.d/noext").string()); }, 0, "no extension");
}

// ===========================================================================
// The paper's maps (data/maps, docs/paper_maps.md)
// ===========================================================================

namespace {

/// Diagonal rules: any = a diagonal needs only a free target; one_side = at least
/// one of the two side cells free (grazing a corner); none = both sides free.
enum class Diagonal { any, one_side, none };

/// Dijkstra over the 8-neighbourhood, unit/sqrt(2) costs; `allowed` (if non-empty)
/// restricts the cells a path may use. Returns per-cell distance (inf = unreached).
std::vector<double> dijkstra(const GridMap& g, Cell s, Diagonal rule, const std::vector<char>& allowed = {}) {
  const int W = g.width();
  const auto id = [W](Cell c) { return static_cast<std::size_t>(c.y * W + c.x); };
  std::vector<double> dist(g.cell_count(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  dist[id(s)] = 0.0;
  pq.push({0.0, static_cast<int>(id(s))});
  while (!pq.empty()) {
    const auto [d, k] = pq.top();
    pq.pop();
    if (d > dist[static_cast<std::size_t>(k)]) continue;
    const Cell c{k % W, k / W};
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        if (dx == 0 && dy == 0) continue;
        const Cell n{c.x + dx, c.y + dy};
        if (g.blocked(n)) continue;
        if (!allowed.empty() && !allowed[id(n)]) continue;
        if (dx != 0 && dy != 0) {
          const bool a = g.is_free({c.x + dx, c.y}), b = g.is_free({c.x, c.y + dy});
          if (rule == Diagonal::none && !(a && b)) continue;
          if (rule == Diagonal::one_side && !(a || b)) continue;
        }
        const double nd = d + ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        if (nd < dist[id(n)] - 1e-12) {
          dist[id(n)] = nd;
          pq.push({nd, static_cast<int>(id(n))});
        }
      }
  }
  return dist;
}

/// Cells with >= 1 cell of clearance: free, with no obstacle among their 8
/// neighbours inside the map (the map edge is not an obstacle); plus s and g.
std::vector<char> clearance_cells(const GridMap& g, Cell s, Cell goal) {
  std::vector<char> ok(g.cell_count(), 0);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      bool clear = g.is_free({x, y});
      for (int dx = -1; dx <= 1 && clear; ++dx)
        for (int dy = -1; dy <= 1 && clear; ++dy) {
          const Cell n{x + dx, y + dy};
          if (g.in_bounds(n) && g.blocked(n)) clear = false;
        }
      ok[static_cast<std::size_t>(y * g.width() + x)] = clear;
    }
  ok[static_cast<std::size_t>(s.y * g.width() + s.x)] = 1;
  ok[static_cast<std::size_t>(goal.y * g.width() + goal.x)] = 1;
  return ok;
}

struct PaperMap {
  const char* file;
  int size;
  std::size_t obstacles;
  Cell start, goal;  // paper (x, y) -> Cell{x-1, y-1}
  // documented shortest lengths a + b*sqrt(2) (docs/paper_maps.md)
  int cut_a, cut_b, nocut_a, nocut_b, safe_a, safe_b;
};

const PaperMap kPaperMaps[] = {
    {"paper_10x10.txt", 10, 22, {0, 9}, {9, 0}, 6, 6, 10, 4, 16, 1},
    {"paper_15x15.txt", 15, 68, {14, 8}, {1, 5}, 6, 7, 8, 6, 8, 7},
    {"paper_20x20.txt", 20, 140, {17, 18}, {2, 0}, 5, 14, 9, 12, 15, 9},
    {"paper_45x45.txt", 45, 608, {0, 0}, {44, 44}, 32, 34, 50, 25, 70, 17},
};

}  // namespace

TEST(PaperMaps, SizeCoverageStartGoalAndConnectivity) {
  for (const PaperMap& pm : kPaperMaps) {
    SCOPED_TRACE(pm.file);
    const LoadedMap m = load_map((kSource / "data/maps" / pm.file).string());
    const GridMap& g = m.grid;
    ASSERT_EQ(g.width(), pm.size);
    ASSERT_EQ(g.height(), pm.size);
    EXPECT_DOUBLE_EQ(g.resolution(), 1.0);
    EXPECT_EQ(g.origin(), (Vec2{0.0, 0.0}));
    EXPECT_EQ(g.obstacle_count(), pm.obstacles);
    ASSERT_TRUE(m.start && m.goal);
    EXPECT_EQ(*m.start, pm.start);
    EXPECT_EQ(*m.goal, pm.goal);
    EXPECT_TRUE(g.is_free(*m.start));
    EXPECT_TRUE(g.is_free(*m.goal));
    const std::size_t gi = static_cast<std::size_t>(pm.goal.y * g.width() + pm.goal.x);
    const double r2 = std::sqrt(2.0);
    const double cut = dijkstra(g, pm.start, Diagonal::any)[gi];
    const double one = dijkstra(g, pm.start, Diagonal::one_side)[gi];
    const double nocut = dijkstra(g, pm.start, Diagonal::none)[gi];
    const double safe = dijkstra(g, pm.start, Diagonal::none, clearance_cells(g, pm.start, pm.goal))[gi];
    // connected under every diagonal rule, and with clearance
    ASSERT_TRUE(std::isfinite(cut) && std::isfinite(one) && std::isfinite(nocut) && std::isfinite(safe));
    // every shortest path that may graze corners does graze one (strictly shorter
    // than without corner cutting), and a clearance >= 1 path exists but is longer
    EXPECT_LT(one, nocut - 1e-9);
    EXPECT_LT(nocut, safe + 1e-9);
    EXPECT_LT(cut, safe - 1e-9);
    // the documented lengths
    EXPECT_NEAR(cut, pm.cut_a + pm.cut_b * r2, 1e-9);
    EXPECT_NEAR(one, pm.cut_a + pm.cut_b * r2, 1e-9);
    EXPECT_NEAR(nocut, pm.nocut_a + pm.nocut_b * r2, 1e-9);
    EXPECT_NEAR(safe, pm.safe_a + pm.safe_b * r2, 1e-9);
    // coverage as stated (22/30/35 %; 45x45: our chosen 30 %), rounded like make_random_map
    const double stated[] = {0.22, 0.30, 0.35, 0.30};
    const double ratio = stated[&pm - kPaperMaps];
    EXPECT_EQ(static_cast<long long>(pm.obstacles), std::llround(ratio * pm.size * pm.size));
  }
}

TEST(PaperMaps, TenByTenGrazesTheVerticesNamedInThePaper) {
  // Sec. 5.1: the traditional A* path "passes through the vertices of the
  // obstacles (e.g. the vertices at (2, 9) and (5, 7) in Figure 4a)".
  const LoadedMap m = load_map((kSource / "data/maps/paper_10x10.txt").string());
  const GridMap& g = m.grid;
  const auto at = [&](const std::vector<double>& d, Cell c) { return d[static_cast<std::size_t>(c.y * 10 + c.x)]; };
  const auto ds = dijkstra(g, *m.start, Diagonal::one_side);
  const auto dg = dijkstra(g, *m.goal, Diagonal::one_side);
  const double L = at(ds, *m.goal);
  const Cell a{1, 8}, b{4, 6};  // paper (2,9) and (5,7)
  const auto da = dijkstra(g, a, Diagonal::one_side);
  // one shortest path passes through both cells
  EXPECT_NEAR(at(ds, a) + at(da, b) + at(dg, b), L, 1e-9);
  // at each, a diagonal step of a shortest path passes an obstacle's corner
  const auto grazes = [&](Cell p) {
    for (int dx : {-1, 1})
      for (int dy : {-1, 1}) {
        const Cell q{p.x + dx, p.y + dy};
        if (g.blocked(q)) continue;
        const bool on_path = std::abs(at(ds, p) + at(dg, p) - L) < 1e-9 && std::abs(at(ds, q) + at(dg, q) - L) < 1e-9;
        const bool step = std::abs(std::abs(at(ds, q) - at(ds, p)) - std::sqrt(2.0)) < 1e-9;
        if (on_path && step && (g.blocked({p.x + dx, p.y}) || g.blocked({p.x, p.y + dy}))) return true;
      }
    return false;
  };
  EXPECT_TRUE(grazes(a));
  EXPECT_TRUE(grazes(b));
}

TEST(PaperMaps, TwentyByTwentyClearancePathCanTurnAtFigure6Points) {
  // Sec. 5.1: in Fig. 6b the improved path turns at (5, 5) and (7, 8).
  const LoadedMap m = load_map((kSource / "data/maps/paper_20x20.txt").string());
  const GridMap& g = m.grid;
  const auto ok = clearance_cells(g, *m.start, *m.goal);
  const auto at = [&](const std::vector<double>& d, Cell c) { return d[static_cast<std::size_t>(c.y * 20 + c.x)]; };
  const auto ds = dijkstra(g, *m.start, Diagonal::none, ok);
  const auto dg = dijkstra(g, *m.goal, Diagonal::none, ok);
  const Cell p78{6, 7}, p55{4, 4};
  const double L = at(ds, *m.goal);
  EXPECT_NEAR(at(ds, p78) + at(dg, p78), L, 1e-9);
  EXPECT_NEAR(at(ds, p55) + at(dg, p55), L, 1e-9);
}

// ===========================================================================
// Robustness: seeded byte mutations of valid files never crash, hang or throw
// anything but ParseError / InvalidInput.
// ===========================================================================

TEST(MapIoRobustness, MutatedFilesFailCleanly) {
  TempDir d("chargenav_map_io");
  const std::string pgm = "P5\n# c\n4 3\n255\n" + std::string("\x00\xff\x80\x10\xfe\x00\x01\x02\x03\x04\x05\x06", 12);
  d.write("m.pgm", pgm);
  const std::vector<std::pair<std::string, std::string>> seeds = {
      {"m.map", "type octile\nheight 3\nwidth 4\nmap\n@..T\n.GS.\nW..O\n"},
      {"m.txt", "# resolution: 0.5\n# origin: 1 2\nS..#\n.##.\n...G\n"},
      {"m.yaml", ros_yaml("m.pgm")},
      {"m.npy", npy_file(1, "{'descr': '<i8', 'fortran_order': False, 'shape': (2, 3), }", std::string(48, '\x01'))},
      {"p.pgm", pgm},
  };
  Rng rng(2024);
  int parsed = 0, rejected = 0;
  for (const auto& [name, good] : seeds) {
    for (int i = 0; i < 200; ++i) {
      std::string b = good;
      const int edits = static_cast<int>(rng.uniform_int(1, 4));
      for (int e = 0; e < edits; ++e) {
        const auto pos = static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(b.size()) - 1));
        switch (rng.uniform_int(0, 3)) {
          case 0: b[pos] = static_cast<char>(rng.uniform_int(0, 255)); break;
          case 1: b.erase(pos, 1); break;
          case 2: b.insert(pos, 1, "\n\r #:.-09@SG\x93"[rng.uniform_int(0, 13)]); break;
          default: b.resize(pos); break;  // truncate
        }
        if (b.empty()) break;
      }
      // a mutated PGM is loaded through a valid yaml naming it; fresh file names
      // (no truncation of an existing file) keep this fast on a busy disk
      const bool image = name == "p.pgm";
      const std::string tag = std::to_string(i) + "_";
      const std::string path = d.write(tag + (image ? "p.pgm" : name), b);
      if (image) d.write(tag + "p.yaml", ros_yaml(tag + "p.pgm"));
      try {
        load_map(image ? (d.path() / (tag + "p.yaml")).string() : path);
        ++parsed;
      } catch (const ParseError&) {
        ++rejected;
      } catch (const InvalidInput&) {
        ++rejected;
      }
    }
  }
  EXPECT_GT(parsed, 0);
  EXPECT_GT(rejected, 400);
}
