#include "cli/output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace fs = std::filesystem;

namespace rayrobust::cli {

namespace {

constexpr const char* lock_name = ".rayrobust.lock";
// Temporary files are ".<target>.rrtmp-XXXXXX" beside their target.
constexpr const char* temp_marker = ".rrtmp-";

std::string error_text(int err) { return std::strerror(err); }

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

// What a killed writer leaves: our temporary names, and the fixed ".tmp" names that
// rayrobust used before temporary names were unique.
bool is_leftover(const fs::path& p) {
  const std::string name = p.filename().string();
  if (name.find(temp_marker) != std::string::npos && name.front() == '.') return true;
  for (const char* old : {"results.json.tmp", "report.md.tmp", "index.html.tmp", "plots.json.tmp"})
    if (name == old) return true;
  return false;
}

void remove_leftovers(const fs::path& dir) {
  std::error_code ec;
  for (const fs::path& d : {dir, dir / "plots"}) {
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_regular_file(ec) && is_leftover(it->path())) fs::remove(it->path(), ec);
    ec.clear();
  }
}

}  // namespace

OutputDir::OutputDir(const fs::path& dir) : dir_(dir.empty() ? fs::path(".") : dir) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec)
    throw std::runtime_error("cannot create the output directory " + dir_.string() + ": " +
                             ec.message());
  const fs::path lock = dir_ / lock_name;
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0)
    throw std::runtime_error("cannot write to the output directory " + dir_.string() + ": " +
                             error_text(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char holder[128] = {};
    const ssize_t n = ::pread(lock_fd_, holder, sizeof holder - 1, 0);
    std::string who = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "";
    while (!who.empty() && (who.back() == '\n' || who.back() == '\r')) who.pop_back();
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (err == EWOULDBLOCK)
      throw std::runtime_error(dir_.string() + " is being written by another rayrobust (" +
                               (who.empty() ? std::string("pid unknown") : who) +
                               "): wait for it to finish, or choose another directory");
    throw std::runtime_error("cannot lock " + lock.string() + ": " + error_text(err));
  }
  const std::string me = "pid " + std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, me.data(), me.size(), 0) < 0) {
    const int err = errno;
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw std::runtime_error("cannot write to the output directory " + dir_.string() + ": " +
                             error_text(err));
  }
  remove_leftovers(dir_);
}

OutputDir::~OutputDir() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock; the file stays, unlocked
}

void OutputDir::write(const std::vector<std::pair<std::string, std::string>>& files) const {
  std::vector<std::pair<fs::path, fs::path>> written;  // (temporary, target)
  const auto discard = [&] {
    for (const auto& [tmp, target] : written) ::unlink(tmp.c_str());
  };
  for (const auto& [name, text] : files) {
    const fs::path target = dir_ / name;
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    std::string pattern =
        (target.parent_path() / ("." + target.filename().string() + temp_marker + "XXXXXX"))
            .string();
    const int fd = ::mkostemp(pattern.data(), O_CLOEXEC);
    if (fd < 0) {
      const int err = errno;
      discard();
      throw std::runtime_error("cannot write " + target.string() + ": " + error_text(err));
    }
    written.emplace_back(pattern, target);
    const bool ok = write_all(fd, text) && ::fchmod(fd, 0644) == 0;
    const int err = errno;
    if (::close(fd) != 0 || !ok) {
      discard();
      throw std::runtime_error("cannot write " + target.string() + ": " +
                               error_text(ok ? errno : err) + " (nothing was replaced)");
    }
  }
  for (std::size_t i = 0; i < written.size(); ++i) {
    if (std::rename(written[i].first.c_str(), written[i].second.c_str()) != 0) {
      const int err = errno;
      for (std::size_t j = i; j < written.size(); ++j) ::unlink(written[j].first.c_str());
      throw std::runtime_error("cannot rename into " + written[i].second.string() + ": " +
                               error_text(err));
    }
  }
}

}  // namespace rayrobust::cli
