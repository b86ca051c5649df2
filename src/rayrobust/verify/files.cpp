#include "rayrobust/verify/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace fs = std::filesystem;

namespace rayrobust::verify {

namespace {

constexpr const char* temp_marker = ".rrtmp-";

// Writes all of `text` to fd and flushes it to disk; false (errno set) on failure.
bool write_all(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return ::fsync(fd) == 0;
}

}  // namespace

fs::path write_temporary(const fs::path& target, const std::string& text) {
  std::error_code ec;
  if (!target.parent_path().empty()) fs::create_directories(target.parent_path(), ec);
  std::string pattern =
      (target.parent_path() / ("." + target.filename().string() + temp_marker + "XXXXXX")).string();
  const int fd = ::mkostemp(pattern.data(), O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error("cannot write " + target.string() + ": " + std::strerror(errno));
  const bool ok = write_all(fd, text) && ::fchmod(fd, 0644) == 0;
  const int err = errno;
  const bool closed = ::close(fd) == 0;
  if (!ok || !closed) {
    const int why = ok ? errno : err;
    ::unlink(pattern.c_str());
    throw std::runtime_error("cannot write " + target.string() + ": " + std::strerror(why) +
                             " (nothing was replaced)");
  }
  return pattern;
}

void commit_temporary(const fs::path& temporary, const fs::path& target) {
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(temporary.c_str());
    throw std::runtime_error("cannot rename into " + target.string() + ": " + std::strerror(err));
  }
}

void write_file_atomically(const fs::path& target, const std::string& text) {
  commit_temporary(write_temporary(target, text), target);
}

bool is_temporary_leftover(const fs::path& p) {
  const std::string name = p.filename().string();
  if (!name.empty() && name.front() == '.' && name.find(temp_marker) != std::string::npos)
    return true;
  for (const char* old : {"results.json.tmp", "report.md.tmp", "index.html.tmp", "plots.json.tmp"})
    if (name == old) return true;
  return false;
}

}  // namespace rayrobust::verify
