/// core/atomic_file.hpp: all or nothing, with the system's reason in the error.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path path;
  Scratch() {
    char tmpl[] = "/tmp/chargenav-atomic-XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(path)) v.push_back(e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string error_of(const std::string& path, const std::string& content) {
  try {
    write_file_atomic(path, content);
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path);
    return e.what();
  }
  ADD_FAILURE() << "no error writing " << path;
  return {};
}

TEST(AtomicFile, WritesReplacesAndLeavesNoTemporary) {
  Scratch d;
  const std::string p = (d.path / "a.json").string();
  write_file_atomic(p, "first, longer content");
  write_file_atomic(p, "second");
  EXPECT_EQ(slurp(p), "second");
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  EXPECT_EQ(d.entries(), std::vector<std::string>{"a.json"});
  // Empty content and binary bytes.
  const std::string bin("\0\x01\xff", 3);
  write_file_atomic(p, bin);
  EXPECT_EQ(slurp(p), bin);
  write_file_atomic(p, "");
  EXPECT_EQ(slurp(p), "");
}

TEST(AtomicFile, MissingFolderOrFolderTargetIsRefusedWithoutATrace) {
  Scratch d;
  EXPECT_NE(error_of((d.path / "no/such/x.json").string(), "x").find("does not exist"), std::string::npos);
  fs::create_directory(d.path / "taken");
  EXPECT_NE(error_of((d.path / "taken").string(), "x").find("is a folder"), std::string::npos);
  EXPECT_EQ(d.entries(), std::vector<std::string>{"taken"});
  EXPECT_NE(error_of("", "x").find("empty file name"), std::string::npos);
}

// NB: the tests run as root in CI, where chmod cannot make a folder unwritable;
// /sys refuses new files even to root (sysfs), a real unwritable folder.
TEST(AtomicFile, UnwritableFolderNamesTheReason) {
  if (!fs::is_directory("/sys")) GTEST_SKIP() << "no /sys";
  const std::string msg = error_of("/sys/chargenav_out.json", "x");
  EXPECT_NE(msg.find("cannot create a temporary file in '/sys'"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists("/sys/chargenav_out.json"));
}

// A full disk: /dev/full is written in place (a rename would replace the device
// node) and fails with ENOSPC, reported; the device stays a device.
TEST(AtomicFile, FullDeviceIsAnErrorAndStaysADevice) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string msg = error_of("/dev/full", std::string(100000, 'x'));
  EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
}

}  // namespace
}  // namespace chargenav
