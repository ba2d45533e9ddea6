#pragma once
/// Shared pieces of the libFuzzer targets (docs/reliability.md): a scratch folder
/// for the loaders that read files, and the rule every target checks: a reader
/// either returns a value or throws one of chargenav's documented errors
/// (ParseError, InvalidInput). Any other exception escapes LLVMFuzzerTestOneInput,
/// which libFuzzer reports as a crash, as it does for every sanitizer report.
#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <string_view>

#include "chargenav/core/error.hpp"

namespace chargenav::fuzz {

/// A folder of this process for the files a target writes; it and the files in it
/// are removed at exit.
class Scratch {
 public:
  Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    dir_ = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/chargenav-fuzz-XXXXXX";
    if (::mkdtemp(dir_.data()) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
  }
  ~Scratch() {
    for (const std::string& p : files_) ::unlink(p.c_str());
    ::rmdir(dir_.c_str());
  }
  /// Writes `bytes` to dir/name (replacing it) and returns the path.
  std::string write(const std::string& name, std::string_view bytes) {
    const std::string path = dir_ + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
      std::perror(path.c_str());
      std::abort();
    }
    if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) std::abort();
    if (std::fclose(f) != 0) std::abort();
    files_.insert(path);
    return path;
  }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::set<std::string> files_;
};

inline Scratch& scratch() {
  static Scratch s;
  return s;
}
inline std::string write_file(const std::string& name, std::string_view bytes) {
  return scratch().write(name, bytes);
}

/// Runs `f`; the documented errors are normal results of bad input.
template <class F>
void expect_documented_errors(F&& f) {
  try {
    f();
  } catch (const ParseError&) {
  } catch (const InvalidInput&) {
  }
}

}  // namespace chargenav::fuzz
