// Tests of the report drift checks (include/chargenav/experiments/report_check.hpp):
// hand-made reports, then seeded random reports edited cell by cell.
#include <gtest/gtest.h>

#include "chargenav/core/random.hpp"
#include "chargenav/experiments/report_check.hpp"

using namespace chargenav;

namespace {

const char* kReport = R"(# Title

## Section A

### Table 1

<!-- drift-check: length m | CR % -->
| planner | time s | length m | CR % |
|---|---:|---:|---:|
| traditional | 1e-06 | 24.80 | 8.43 |
| improved | 7e-06 | 25.97 | 0.00 |

| unmarked | x |
|---|---|
| a | 1 |

### Table 2

<!-- drift-check: v -->
| k | v |
|---|---|
| r | 1 |
| r | 2 |
)";

std::string replace(std::string s, const std::string& a, const std::string& b) {
  const auto i = s.find(a);
  EXPECT_NE(i, std::string::npos) << a;
  return s.replace(i, a.size(), b);
}

}  // namespace

TEST(ReportCheck, ParsesTablesHeadingsAndMarkers) {
  const auto t = parse_markdown_tables(kReport);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].heading, "Table 1");
  EXPECT_TRUE(t[0].marked);
  EXPECT_EQ(t[0].checked_columns, (std::vector<std::string>{"length m", "CR %"}));
  EXPECT_EQ(t[0].header.size(), 4u);
  ASSERT_EQ(t[0].rows.size(), 2u);
  EXPECT_EQ(t[0].rows[1][2], "25.97");
  EXPECT_FALSE(t[1].marked);
  EXPECT_EQ(t[1].ordinal, 1);
  EXPECT_EQ(t[2].heading, "Table 2");
  EXPECT_EQ(markdown_headings(kReport),
            (std::vector<std::string>{"Title", "Section A", "Table 1", "Table 2"}));
  EXPECT_EQ(drift_marker({"a", "b c"}), "<!-- drift-check: a | b c -->");
}

TEST(ReportCheck, SameReportHasNoDriftAndTimingsMayDiffer) {
  const ReportDrift d = compare_reports(kReport, kReport);
  EXPECT_TRUE(d.ok());
  EXPECT_EQ(d.tables, 2u);
  EXPECT_EQ(d.values, 6u);
  const std::string fresh = replace(replace(kReport, "7e-06", "9e-06"), "| a | 1 |", "| a | 5 |");
  EXPECT_TRUE(compare_reports(kReport, fresh).ok());
}

TEST(ReportCheck, AnEditedValueIsNamedWithItsTableRowAndColumn) {
  const std::string edited = replace(kReport, "25.97", "25.98");
  const ReportDrift d = compare_reports(edited, kReport);
  ASSERT_EQ(d.differences.size(), 1u);
  const std::string& m = d.differences[0];
  EXPECT_NE(m.find("Table 1"), std::string::npos) << m;
  EXPECT_NE(m.find("row 'improved'"), std::string::npos) << m;
  EXPECT_NE(m.find("column 'length m'"), std::string::npos) << m;
  EXPECT_NE(m.find("committed '25.98', fresh '25.97'"), std::string::npos) << m;
  // Repeated first cells are matched in order.
  const ReportDrift r = compare_reports(kReport, replace(kReport, "| r | 2 |", "| r | 3 |"));
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_NE(r.differences[0].find("row 'r #1'"), std::string::npos) << r.differences[0];
}

TEST(ReportCheck, MissingTablesRowsAndColumnsAreDifferences) {
  EXPECT_FALSE(compare_reports(kReport, replace(kReport, "### Table 2", "### Table 3")).ok());
  EXPECT_FALSE(compare_reports(kReport, replace(kReport, "| improved | 7e-06 | 25.97 | 0.00 |\n", "")).ok());
  EXPECT_FALSE(compare_reports(kReport, replace(kReport, "| planner | time s | length m | CR % |",
                                                "| planner | time s | length | CR % |"))
                   .ok());
  // A row the fresh run has and the committed report lacks: the report is stale.
  EXPECT_FALSE(compare_reports(kReport, replace(kReport, "| r | 2 |\n", "| r | 2 |\n| s | 9 |\n")).ok());
}

// Random reports: every edit of a checked cell is found, no edit of an unchecked one is.
TEST(ReportCheck, RandomReportsFindExactlyTheCheckedEdits) {
  Rng rng(17);
  for (int k = 0; k < 200; ++k) {
    const int cols = static_cast<int>(rng.uniform_int(2, 6)), rows = static_cast<int>(rng.uniform_int(1, 8));
    std::vector<bool> checked(static_cast<std::size_t>(cols), false);
    std::vector<std::string> names;
    for (int c = 1; c < cols; ++c) {
      checked[static_cast<std::size_t>(c)] = rng.bernoulli(0.5);
      if (checked[static_cast<std::size_t>(c)]) names.push_back("c" + std::to_string(c));
    }
    auto build = [&](int er, int ec) {
      std::string s = "## Random " + std::to_string(k) + "\n\n" + drift_marker(names) + "\n|";
      for (int c = 0; c < cols; ++c) s += " c" + std::to_string(c) + " |";
      s += "\n|";
      for (int c = 0; c < cols; ++c) s += "---|";
      s += "\n";
      for (int r = 0; r < rows; ++r) {
        s += "| row" + std::to_string(r) + " |";
        for (int c = 1; c < cols; ++c) s += " " + std::to_string(r * 10 + c + (r == er && c == ec ? 1000 : 0)) + " |";
        s += "\n";
      }
      return s;
    };
    const std::string base = build(-1, -1);
    if (names.empty()) continue;
    const int er = static_cast<int>(rng.uniform_int(0, rows - 1)), ec = static_cast<int>(rng.uniform_int(1, cols - 1));
    const ReportDrift d = compare_reports(base, build(er, ec));
    EXPECT_EQ(d.differences.size(), checked[static_cast<std::size_t>(ec)] ? 1u : 0u) << base;
    EXPECT_EQ(d.values, names.size() * static_cast<std::size_t>(rows));
  }
}
