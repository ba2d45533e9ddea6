/// The commands the documentation tells a user to type: every CMake configure command
/// sets the build type (issue 23, point 10: docs/embedding.md's built the examples
/// unoptimised), and none reads data outside the repository (issue 23, "Self-contained":
/// the benchmark data is data/third_party, not ../shared/data beside the clone).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace chargenav::test {
namespace {

namespace fs = std::filesystem;

/// README.md and docs/*.md (not docs/results/: the generated report).
std::vector<fs::path> user_docs() {
  const fs::path root = CHARGENAV_SOURCE_DIR;
  std::vector<fs::path> out{root / "README.md", root / "data" / "third_party" / "README.md"};
  for (const auto& e : fs::directory_iterator(root / "docs"))
    if (e.is_regular_file() && e.path().extension() == ".md") out.push_back(e.path());
  return out;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(DocsCommands, EveryConfigureCommandSetsTheBuildType) {
  int commands = 0;
  for (const fs::path& doc : user_docs()) {
    const std::vector<std::string> lines = lines_of(doc);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (lines[i].find("cmake -S") == std::string::npos) continue;
      // The command with its continuation lines (a trailing backslash).
      std::string cmd = lines[i];
      for (std::size_t k = i; k + 1 < lines.size() && !lines[k].empty() && lines[k].back() == '\\'; ++k)
        cmd += "\n" + lines[k + 1];
      ++commands;
      EXPECT_NE(cmd.find("-DCMAKE_BUILD_TYPE="), std::string::npos)
          << doc.string() << ":" << i + 1 << ": a configure command without -DCMAKE_BUILD_TYPE:\n" << cmd;
    }
  }
  // README's scripts configure for it; the docs hold at least embedding.md's two,
  // performance.md's, fields.md's, search.md's and reliability.md's.
  EXPECT_GE(commands, 6);
}

TEST(DocsCommands, NoneReadsOutsideTheRepository) {
  int docs = 0;
  for (const fs::path& doc : user_docs()) {
    ++docs;
    const std::vector<std::string> lines = lines_of(doc);
    for (std::size_t i = 0; i < lines.size(); ++i)
      for (const char* outside : {"../shared", "/work/"})
        EXPECT_EQ(lines[i].find(outside), std::string::npos)
            << doc.string() << ":" << i + 1 << " names '" << outside << "', outside the repository:\n" << lines[i];
  }
  EXPECT_GE(docs, 10);
}

}  // namespace
}  // namespace chargenav::test
