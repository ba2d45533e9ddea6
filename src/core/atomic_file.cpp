#include "chargenav/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"

namespace chargenav {

namespace {

std::string sys_error(int err) { return std::strerror(err); }

/// Writes all of `content` to fd; returns 0 or the errno of the failure.
int write_all(int fd, std::string_view content) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return 0;
}

std::string parent_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) {
  if (path.empty()) throw ParseError(path, 0, "cannot write: empty file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw ParseError(path, 0, "cannot write: the path is a folder");
    if (!S_ISREG(st.st_mode)) {
      // 0. A device or FIFO: written in place (a rename would replace the node itself).
      const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd < 0) throw ParseError(path, 0, "cannot open for writing: " + sys_error(errno));
      int err = write_all(fd, content);
      if (::close(fd) != 0 && err == 0) err = errno;
      if (err != 0) throw ParseError(path, 0, "cannot write: " + sys_error(err));
      return;
    }
  }
  const std::string folder = parent_of(path);
  struct stat ft {};
  if (::stat(folder.c_str(), &ft) != 0 || !S_ISDIR(ft.st_mode)) {
    throw ParseError(path, 0, "cannot write: the folder '" + folder + "' does not exist");
  }
  // 1. The temporary file beside the target.
  std::vector<char> name(path.begin(), path.end());
  const std::string suffix = ".tmp.XXXXXX";
  name.insert(name.end(), suffix.begin(), suffix.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    throw ParseError(path, 0, "cannot create a temporary file in '" + folder + "': " + sys_error(errno));
  }
  const std::string tmp(name.data());
  const auto fail = [&](const std::string& what, int err) {
    ::unlink(tmp.c_str());
    throw ParseError(path, 0, what + ": " + sys_error(err));
  };
  // 2. Every byte, durable, readable like an ordinary file (mkstemp uses 0600).
  if (const int err = write_all(fd, content); err != 0) {
    ::close(fd);
    fail("cannot write the temporary file " + tmp, err);
  }
  if (::fchmod(fd, 0644) != 0) {
    const int err = errno;
    ::close(fd);
    fail("cannot set the permissions of " + tmp, err);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail("cannot flush " + tmp, err);
  }
  if (::close(fd) != 0) fail("cannot close " + tmp, errno);
  // 3. Atomically replace the target.
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename " + tmp + " onto the target", errno);
}

}  // namespace chargenav
