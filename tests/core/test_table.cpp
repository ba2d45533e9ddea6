// Tests of the one table writer (include/chargenav/core/table.hpp).
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "chargenav/core/table.hpp"

using namespace chargenav;

namespace {
std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}
/// The cells of a Markdown row "| a | b |".
std::vector<std::string> md_cells(const std::string& row) {
  std::vector<std::string> out;
  std::size_t i = row.find('|');
  while (true) {
    const std::size_t j = row.find('|', i + 1);
    if (j == std::string::npos) break;
    std::string c = row.substr(i + 1, j - i - 1);
    out.push_back(c.substr(1, c.size() - 2));  // one space each side
    i = j;
  }
  return out;
}
}  // namespace

TEST(Table, MarkdownHasTheHeaderAlignmentAndEveryCell) {
  Table t({"planner", "length m", "CR %"});
  t.row({"traditional", "21.31", "30.00"});
  t.row({"improved", "22.73", "10.00"});
  const auto l = lines(t.markdown());
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(md_cells(l[0]), (std::vector<std::string>{"planner", "length m", "CR %"}));
  EXPECT_EQ(l[1], "|---|---:|---:|");  // the first column left, numbers right
  EXPECT_EQ(md_cells(l[2]), (std::vector<std::string>{"traditional", "21.31", "30.00"}));
  EXPECT_EQ(md_cells(l[3]), (std::vector<std::string>{"improved", "22.73", "10.00"}));
}

TEST(Table, PlainTextAlignsEveryColumn) {
  Table t({"metric", "value", "x"});
  t.row({"outcome", "goal (reached)", "1"});
  t.row({"a", "2", ""});
  t.row({"short row"});
  const auto l = lines(t.str());
  ASSERT_EQ(l.size(), 5u);
  for (const auto& x : l) EXPECT_EQ(x.size(), l[0].size()) << "'" << x << "'";
  EXPECT_EQ(l[1], std::string(l[0].size(), '-'));
  // First column left-aligned, the others right-aligned.
  EXPECT_EQ(l[2].rfind("outcome", 0), 0u);
  EXPECT_EQ(l[3].rfind("a ", 0), 0u);
  const std::size_t value_end = l[2].find("goal (reached)") + std::string("goal (reached)").size();
  EXPECT_EQ(l[3][value_end - 1], '2');
  EXPECT_EQ(l[4].rfind("short row", 0), 0u);
}

TEST(Table, EmptyHeaderDoesNotUnderflow) {
  Table t({});
  EXPECT_EQ(t.str(), "\n\n");
  EXPECT_EQ(t.markdown(), "|\n|\n");
}
