#include "cli/output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "rayrobust/verify/checkpoint.hpp"
#include "rayrobust/verify/files.hpp"

namespace fs = std::filesystem;

namespace rayrobust::cli {

namespace {

constexpr const char* lock_name = ".rayrobust.lock";

std::string error_text(int err) { return std::strerror(err); }

void remove_leftovers(const fs::path& dir) {
  std::error_code ec;
  for (const fs::path& d : {dir, dir / "plots", verify::checkpoint_dir(dir)}) {
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_regular_file(ec) && verify::is_temporary_leftover(it->path()))
        fs::remove(it->path(), ec);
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
  try {
    for (const auto& [name, text] : files)
      written.emplace_back(verify::write_temporary(dir_ / name, text), dir_ / name);
  } catch (...) {
    for (const auto& w : written) ::unlink(w.first.c_str());
    throw;
  }
  for (std::size_t i = 0; i < written.size(); ++i) {
    try {
      verify::commit_temporary(written[i].first, written[i].second);
    } catch (...) {
      for (std::size_t j = i + 1; j < written.size(); ++j) ::unlink(written[j].first.c_str());
      throw;
    }
  }
}

}  // namespace rayrobust::cli
