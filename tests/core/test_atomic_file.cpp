/// core/atomic_file.hpp: all or nothing, with the system's reason in the error.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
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

/// Lowers RLIMIT_FSIZE (which binds root too) for the scope, so a write past
/// `bytes` fails with EFBIG; SIGXFSZ is ignored meanwhile so the write returns the
/// error instead of killing the test.
struct FileSizeLimit {
  rlimit old{};
  void (*old_handler)(int) = nullptr;
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &old);
    old_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit now = old;
    now.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &now);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, old_handler);
  }
};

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

// A reader never sees a half-written file: while one thread rewrites the target
// 80 times with two contents of different lengths, every read of it by another
// thread is exactly one of them (a truncating writer shows empty or partial files).
TEST(AtomicFile, ReadersSeeTheOldOrTheCompleteNewContent) {
  Scratch d;
  const std::string p = (d.path / "report.md").string();
  const std::string a(200000, 'a'), b(120000, 'b');
  write_file_atomic(p, a);
  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, torn{0};
  std::thread reader([&] {
    while (!done.load()) {
      const std::string got = slurp(p);
      if (got != a && got != b) ++torn;
      ++reads;
    }
  });
  for (int i = 0; i < 80; ++i) write_file_atomic(p, i % 2 ? a : b);
  // NB: at least a few reads overlap the writes (each write is 120-200 kB and fsync'd).
  while (reads.load() < 20) std::this_thread::yield();
  done = true;
  reader.join();
  EXPECT_EQ(torn.load(), 0) << "of " << reads.load() << " reads";
  EXPECT_EQ(slurp(p), a);
  EXPECT_EQ(d.entries(), std::vector<std::string>{"report.md"});
}

// A write that fails halfway (the file-size limit: EFBIG, as a full disk would)
// leaves the old target as it was and no temporary, and the error names the target
// and the system's reason.
TEST(AtomicFile, FailedWriteKeepsTheOldTargetAndLeavesNoTemporary) {
  Scratch d;
  const std::string p = (d.path / "trace.json").string();
  write_file_atomic(p, "old content");
  std::string msg;
  {
    FileSizeLimit limit(4096);
    msg = error_of(p, std::string(100000, 'n'));
  }
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot write the temporary file"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(EFBIG)), std::string::npos) << msg;
  EXPECT_EQ(slurp(p), "old content");
  EXPECT_EQ(d.entries(), std::vector<std::string>{"trace.json"});
  // And with no old target: nothing at all.
  const std::string q = (d.path / "new.json").string();
  {
    FileSizeLimit limit(4096);
    (void)error_of(q, std::string(100000, 'n'));
  }
  EXPECT_FALSE(fs::exists(q));
  EXPECT_EQ(d.entries(), std::vector<std::string>{"trace.json"});
}

}  // namespace
}  // namespace chargenav
