// The report cannot drift (docs/reproduction.md): CTest runs `chargenav reproduce
// --quick` once into a temporary folder (fixture reproduce_quick, tests/CMakeLists.txt);
// these tests check that report's sections and tables, and compare the deterministic
// tables of the committed docs/results/report.md with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>

#include "chargenav/experiments/report_check.hpp"

using namespace chargenav;

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kFresh = std::string(CHARGENAV_REPRODUCE_QUICK_DIR) + "/report.md";
const std::string kCommitted = std::string(CHARGENAV_SOURCE_DIR) + "/docs/results/report.md";
constexpr const char* kRegenerate =
    "The code changed a deterministic value of the report (or the report was edited by hand). Regenerate it: "
    "`cmake --build build --target chargenav_cli && build/chargenav reproduce --out docs/results` (from the "
    "repository root; about 3 minutes), check the diff of docs/results/report.md, and commit docs/results.";

const MarkdownTable* table_under(const std::vector<MarkdownTable>& t, const std::string& heading_prefix) {
  for (const MarkdownTable& x : t)
    if (x.heading.rfind(heading_prefix, 0) == 0) return &x;
  return nullptr;
}

/// Every section with its table, the claims with verdicts, the figures: of `path`.
void check_sections(const std::string& path) {
  SCOPED_TRACE(path);
  const std::string md = read(path);
  const std::vector<MarkdownTable> t = parse_markdown_tables(md);
  // Each section, the table under it and the rows it must have at least.
  const std::pair<const char*, std::size_t> sections[] = {
      {"Table 1: evaluation functions on the 20x20 map", 3},
      {"Table 2: length m and search time s", 3},
      {"Table 3: collision rate %", 3},
      {"Table 4: the 45x45 map", 4},
      {"Timings", 4},
      {"Ablation on the 10x10 paper map", 24},
      {"Ablation on the 20x20 paper map", 24},
      {"Ablation on the 45x45 paper map", 24},
      {"Ablation over a sweep", 24},
      {"Table 5 over", 2},
      {"The improved DWA's additions, each off in turn", 4},
      {"Table 5 and Figure 9 at one seed", 2},
      {"Figure 8 at one seed", 2},
      {"Robustness conditions", 9},
      {"Robustness on parking_garage", 9},
      {"Resolution study", 15},
      {"The paper's claims, judged", 12},
  };
  for (const auto& [heading, rows] : sections) {
    const MarkdownTable* x = table_under(t, heading);
    ASSERT_NE(x, nullptr) << "no table under a heading starting with '" << heading << "' in " << kFresh;
    EXPECT_GE(x->rows.size(), rows) << heading;
    for (const auto& r : x->rows)
      for (const std::string& c : r) EXPECT_EQ(c.find("nan"), std::string::npos) << heading << ": " << c;
  }
  // Every claim has a verdict and its numbers.
  const MarkdownTable* claims = table_under(t, "The paper's claims, judged");
  ASSERT_NE(claims, nullptr);
  ASSERT_EQ(claims->header.size(), 7u);
  for (const auto& r : claims->rows) {
    ASSERT_EQ(r.size(), 7u);
    EXPECT_TRUE(r[5] == "**supported**" || r[5] == "**contradicted**" || r[5] == "**not testable**") << r[1];
    EXPECT_FALSE(r[2].empty()) << r[1];
    EXPECT_FALSE(r[3].empty()) << r[1];
  }
  // The CR columns print the segment rate beside it (docs/metrics.md).
  const MarkdownTable* t1 = table_under(t, "Table 1: evaluation functions");
  ASSERT_NE(t1, nullptr);
  EXPECT_NE(std::find(t1->header.begin(), t1->header.end(), "segment CR %"), t1->header.end());
  // Figures the report links.
  for (const char* f : {"figures/ablation_sweep.png", "figures/resolution.png", "figures/table5_clearance.png",
                        "figures/fig9b.png", "figures/robustness.png"})
    EXPECT_NE(md.find(f), std::string::npos) << f;
}

}  // namespace

// The fresh quick run and the committed report both have every section.
TEST(ReproduceReport, QuickRunHasEverySectionAndTable) {
  check_sections(kFresh);
  check_sections(kCommitted);
}

TEST(ReproduceReport, CommittedReportMatchesAFreshRun) {
  const std::string committed = read(kCommitted);
  const ReportDrift d = compare_reports(committed, read(kFresh));
  std::string all;
  for (const std::string& x : d.differences) all += "  " + x + "\n";
  EXPECT_TRUE(d.ok()) << kCommitted << " differs from a fresh run (" << kFresh << "):\n" << all << kRegenerate;
  // The check must have something to check: Tables 1-4, the ablation on the four paper
  // maps, the single-seed fused runs and the resolution study.
  EXPECT_GE(d.tables, 11u) << "the committed report has too few drift-checked tables; " << kRegenerate;
  EXPECT_GE(d.values, 500u) << kRegenerate;
  std::cout << "compared " << d.values << " values in " << d.tables << " tables\n";
}
