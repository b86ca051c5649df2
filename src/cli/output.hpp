// The command line's output: a directory that one rayrobust process writes at a time, and
// files that appear whole, together, or not at all.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rayrobust::cli {

// An output directory held for writing: created if missing, checked writable, and locked
// (flock on DIR/.rayrobust.lock, which names the holder) for as long as the object
// lives, so that two runs or reports into one directory are serialised: the second is
// refused with the first one's pid instead of interleaving their files. The kernel drops
// the lock when the holder exits, kill -9 included, so a lock is never stale. Taking it
// removes the temporary files that a killed writer left behind.
class OutputDir {
 public:
  explicit OutputDir(const std::filesystem::path& dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::filesystem::path& path() const { return dir_; }

  // Writes every (name, contents) pair into the directory, all or nothing: each to a
  // temporary file of a unique name beside its target, and only once all of them are
  // written and flushed to disk are they renamed over their targets. On any failure the
  // temporary files are removed and no target is touched.
  void write(const std::vector<std::pair<std::string, std::string>>& files) const;

 private:
  std::filesystem::path dir_;
  int lock_fd_ = -1;
};

}  // namespace rayrobust::cli
