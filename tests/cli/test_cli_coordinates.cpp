/// Issue 9 review fault: non-finite coordinates must be refused where they are read
/// (exit 2 naming the flag), never reach the cell conversion.
#include <gtest/gtest.h>

#include <string>

#include "cli_runner.hpp"

namespace chargenav::test {
namespace {

const std::string kMap20 = "data/maps/paper_20x20.txt";

TEST(CliCoordinates, NonFiniteOrMalformedPointsAreExit2NamingTheFlag) {
  struct Case {
    std::string flags, flag;
  };
  for (const Case& c : {Case{"--start nan,1 --goal 2,2", "--start"}, Case{"--start 1,nan --goal 2,2", "--start"},
                        Case{"--start 1,1 --goal inf,2", "--goal"}, Case{"--start 1,1 --goal -inf,2", "--goal"},
                        Case{"--start 1e400,1 --goal 2,2", "--start"}, Case{"--start 1,1,1 --goal 2,2", "--start"},
                        Case{"--start 1 --goal 2,2", "--start"}, Case{"--start , --goal 2,2", "--start"}}) {
    const CliRun r = run_cli("plan " + kMap20 + " " + c.flags);
    EXPECT_EQ(r.code, 2) << c.flags << "\n" << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << c.flags << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.flags;
  }
  // Finite points outside the map: exit 2 naming the point, not a crash.
  const CliRun far = run_cli("plan " + kMap20 + " --start 1e300,1 --goal 2,2");
  EXPECT_EQ(far.code, 2) << far.err;
}

}  // namespace
}  // namespace chargenav::test
