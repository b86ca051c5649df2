// A campaign's checkpoint: the work finished so far, kept on disk so that a run killed at
// any point (kill -9 included) resumes and gives the results of an uninterrupted run,
// byte for byte outside timings.
//
// Why it can: a campaign is a set of numbered units (scalar, class, chunk), each a pure
// function of its number, merged into per-thread accumulators by a merge that is
// commutative and associative (campaign.hpp). So any set of finished units, merged in
// any grouping, joins the rest to the same result.
//
// On disk (DIR/.checkpoint/): campaign.json, what the campaign is (its configuration and
// the build; a resume of another campaign is refused); and snapshots, each one thread's
// accumulator together with the list of units merged into it, written whole (files.hpp)
// by the thread itself between two units, so a snapshot is always consistent. Snapshots
// carry a generation: a resumed run merges everything of the newest generation into one
// base snapshot of the next, and then writes its threads' snapshots in that generation;
// older generations are ignored and removed. A kill loses only what its threads finished
// since their last snapshot (a few seconds of work, and the units in flight).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <vector>

#include "rayrobust/verify/family.hpp"

namespace rayrobust::verify {

// One UnitResult per group (scalar, class) of a campaign, merged from any of its units.
using Accumulator = std::vector<std::optional<UnitResult>>;
// r merged into acc (a sum of counts, tallies merged, timings added).
void absorb(std::optional<UnitResult>& acc, UnitResult&& r);
// A UnitResult as JSON and back (checkpoints; worker processes, verify/isolation.hpp).
nlohmann::json unit_json(const UnitResult& r);
UnitResult unit_from(const nlohmann::json& j);

// Thrown when a checkpoint cannot be used: of another campaign or build, or unreadable.
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Checkpoint {
 public:
  // `campaign`: what identifies the campaign (compared on resume). Without `resume`, a
  // checkpoint already there is removed and a new one begun.
  // `period`: the least time between two snapshots of one thread (0: after every unit).
  Checkpoint(std::filesystem::path dir, nlohmann::json campaign, bool resume, std::size_t groups,
             std::uint64_t units, std::chrono::seconds period);

  // The units earlier runs finished (indexed by unit), and their merged results.
  const std::vector<bool>& done() const { return done_; }
  std::uint64_t done_count() const { return done_count_; }
  Accumulator take_base() { return std::move(base_); }

  // Thread t's snapshot, if `every` has passed since its last one (or `now`): the units it
  // finished in this run, and its accumulator.
  void save(unsigned t, const std::vector<std::uint64_t>& units, const Accumulator& acc,
            bool now = false);

 private:
  std::filesystem::path dir_;
  std::size_t groups_;
  std::chrono::seconds period_;
  std::uint64_t campaign_;  // the digest of its identity, in every snapshot
  std::uint64_t generation_ = 0;
  std::vector<bool> done_;
  std::uint64_t done_count_ = 0;
  Accumulator base_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::vector<std::chrono::steady_clock::time_point> last_;
};

// The checkpoint directory of an output directory.
inline std::filesystem::path checkpoint_dir(const std::filesystem::path& out) {
  return out / ".checkpoint";
}

}  // namespace rayrobust::verify
