/// What the CLI says about a ROS map it loads (issue 23, point 9): the map line's
/// pixel counts, and a note on stderr when pixels lie just inside a threshold, so a
/// user sees why a path crosses what looks like unexplored space.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "cli_runner.hpp"

namespace chargenav::test {
namespace {

/// A 24 x 16 P5 map at 0.1 m: a 2-pixel exterior ring of `exterior`, free (254)
/// inside, a wall (0) across the middle with a gap at the top and bottom.
std::string write_map(const TempDir& d, unsigned char exterior) {
  constexpr int kW = 24, kH = 16;
  std::string px(static_cast<std::size_t>(kW * kH), static_cast<char>(254));
  for (int r = 0; r < kH; ++r)
    for (int c = 0; c < kW; ++c) {
      char& v = px[static_cast<std::size_t>(r * kW + c)];
      if (r < 2 || r >= kH - 2 || c < 2 || c >= kW - 2) v = static_cast<char>(exterior);
      else if (c == 12 && r >= 2 && r < kH - 2) v = 0;  // a wall from ring to ring
    }
  d.write("m.pgm", "P5\n24 16\n255\n" + px);
  d.write("m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  return "'" + (d.path / "m.yaml").string() + "'";
}

TEST(CliMapSummary, PixelsJustUnderTheFreeThresholdAreNamedAndPlannedThrough) {
  TempDir d;
  const std::string map = write_map(d, 206);  // p = 49/255 = 0.192 < 0.196: free
  // From the west to the east of the wall: the only way is through the exterior ring.
  const CliRun r = run_cli("plan " + map + " --start 0.5,0.8 --goal 2.0,0.8");
  ASSERT_EQ(r.code, 0) << r.err;
  const int ring = 2 * 2 * 24 + 2 * 2 * (16 - 4);
  EXPECT_NE(r.err.find("chargenav: note: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(std::to_string(ring) + " pixels (grey 206 of 255) lie within 0.02 of free_thresh 0.196"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("unexplored space may be read as free"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("near a threshold"), std::string::npos) << r.out;

  // The same ring in map_saver's unknown grey 205 is unknown (blocked): no note, and the
  // wall then closes the way.
  TempDir u;
  const CliRun q = run_cli("plan " + write_map(u, 205) + " --start 0.5,0.8 --goal 2.0,0.8");
  EXPECT_EQ(q.code, 3) << q.out << q.err;
  EXPECT_EQ(q.err.find("free_thresh"), std::string::npos) << q.err;
}

TEST(CliMapSummary, TheMapLineCountsTheImagesPixels) {
  const CliRun r = run_cli(std::string("plan '") + CHARGENAV_SHARED_DATA +
                           "/ros/depot.yaml' --start 2,2 --goal 28,13 --robot-radius-m 0.3");
  ASSERT_EQ(r.code, 0) << r.err;
  // depot.pgm, read here: 604 x 307 pixels of 0 (occupied), 205 and 254 (both free under
  // the depot's free_thresh 0.25: p = 0.196 and 0.004).
  const std::string pgm = read_all(std::string(CHARGENAV_SHARED_DATA) + "/ros/depot.pgm");
  const std::size_t n = 604 * 307;
  ASSERT_GE(pgm.size(), n);
  const std::string px = pgm.substr(pgm.size() - n);
  const auto occupied = static_cast<std::size_t>(std::count(px.begin(), px.end(), '\0'));
  ASSERT_GT(occupied, 0u);
  EXPECT_NE(r.out.find("image: " + std::to_string(n - occupied) + " free, " + std::to_string(occupied) +
                       " occupied, 0 unknown pixels"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.err.find("near a threshold"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("free_thresh"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace chargenav::test
