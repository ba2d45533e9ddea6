// Limits before allocation, as a CLI user sees them (docs/reliability.md, "Limits"):
// a map whose header claims more cells than the limit, an .npy shape of 10^12, a
// PGM shorter than its header: exit 2 and one line naming the file, the field and
// the limit, at once (nothing large is allocated).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "cli_runner.hpp"

using chargenav::test::run_cli;
using chargenav::test::TempDir;

namespace {

void expect_refused(const std::string& args, std::initializer_list<std::string> needles) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.code, 2) << args << "\nstderr: " << r.err;
  EXPECT_EQ(r.err.rfind("chargenav: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line expected: " << r.err;
  for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << r.err << "' lacks '" << n << "'";
}

std::string npy_file(const std::string& shape) {
  std::string h = "{'descr': '|u1', 'fortran_order': False, 'shape': " + shape + ", }";
  while ((10 + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\0';
  out += static_cast<char>(h.size() & 0xff);
  out += static_cast<char>((h.size() >> 8) & 0xff);
  return out + h + "\x01";
}

const char* kRosYaml =
    "image: m.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

}  // namespace

TEST(CliLimits, MovingAiHeaderClaimingTenToTheTwelveCells) {
  TempDir d;
  const auto p = d.write("huge.map", "type octile\nheight 1000000\nwidth 1000000\nmap\n....\n");
  expect_refused("plan '" + p.string() + "' --cells --start 0,0 --goal 1,1",
                 {p.string() + ":4:", "1000000 x 1000000 cells (header fields 'width' and 'height')",
                  "larger than the limit of 1072693248 cells (MapLoadOptions::max_cells)"});
}

TEST(CliLimits, NpyShapeOfTenToTheTwelve) {
  TempDir d;
  const auto p = d.write("huge.npy", npy_file("(1000000000000, 1000000000000)"));
  expect_refused("plan '" + p.string() + "' --cells --start 0,0 --goal 1,1",
                 {p.string() + ": ", "NPY header field 'shape': dimension 1000000000000",
                  "limit of 1072693248 elements (MapLoadOptions::max_cells)"});
  const auto q = d.write("wide.npy", npy_file("(1000000, 1000000)"));
  expect_refused("compare '" + q.string() + "' --cells --start 0,0 --goal 1,1",
                 {"NPY header field 'shape' (1000000, 1000000) has more than the limit of 1072693248 elements"});
}

TEST(CliLimits, PgmHeaderTooLargeAndPgmDataShorterThanItsHeader) {
  TempDir d;
  const auto yaml = d.write("m.yaml", kRosYaml);
  const auto pgm = d.write("m.pgm", "P5\n1000000 1000000\n255\n0123");
  expect_refused("plan '" + yaml.string() + "' --start 0.1,0.1 --goal 0.2,0.2",
                 {pgm.string() + ":2:", "1000000 x 1000000 cells (PGM header fields width and height)",
                  "limit of 1072693248 cells (MapLoadOptions::max_cells)"});
  d.write("m.pgm", "P5\n30000 30000\n255\n0123");
  expect_refused("plan '" + yaml.string() + "' --start 0.1,0.1 --goal 0.2,0.2",
                 {pgm.string() + ": ", "truncated PGM data: expected 900000000 bytes of pixel data", "found 4"});
}
