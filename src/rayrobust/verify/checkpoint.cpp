#include "rayrobust/verify/checkpoint.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

#include "rayrobust/verify/files.hpp"
#include "rayrobust/verify/json_util.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace rayrobust::verify {

void absorb(std::optional<UnitResult>& acc, UnitResult&& r) {
  if (!acc) {
    acc = std::move(r);
    return;
  }
  acc->oracle.merge(r.oracle);
  for (std::size_t k = 0; k < r.tallies.size(); ++k) {
    acc->tallies[k].merge(r.tallies[k]);
    acc->kernel_seconds[k] += r.kernel_seconds[k];
  }
}

json unit_json(const UnitResult& r) {
  json tallies = json::array();
  for (const auto& t : r.tallies) tallies.push_back(t.to_json());
  return {{"tallies", tallies},
          {"oracle", r.oracle.checkpoint_json()},
          {"kernel_seconds", r.kernel_seconds}};
}

UnitResult unit_from(const json& j) {
  UnitResult r;
  for (const auto& t : j.at("tallies")) r.tallies.push_back(Tally::from_json(t));
  r.oracle = OracleStats::from_checkpoint(j.at("oracle"));
  r.kernel_seconds = j.at("kernel_seconds").get<std::vector<double>>();
  return r;
}

namespace {

// FNV-1a of the campaign's identity: every snapshot names the campaign it belongs to, so
// that snapshots are never merged into another campaign's (an edited campaign.json).
std::uint64_t digest(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325u;
  for (const unsigned char c : text) h = (h ^ c) * 0x100000001b3u;
  return h;
}

// A snapshot's generation is in its file's name (snapshot_path), not repeated inside.
json snapshot_json(std::uint64_t campaign, const std::vector<std::uint64_t>& units,
                   const Accumulator& acc) {
  json groups = json::array();
  for (const auto& g : acc) groups.push_back(g ? unit_json(*g) : json(nullptr));
  return {{"campaign", campaign}, {"units", units}, {"groups", groups}};
}

json read_json_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw CheckpointError("cannot read " + p.string());
  try {
    return json::parse(std::string{std::istreambuf_iterator<char>(in), {}});
  } catch (const json::exception& e) {
    throw CheckpointError(p.string() + " is not a checkpoint: " + e.what());
  }
}

// "gen-<G>-<who>.json": G, or nullopt for another name.
std::optional<std::uint64_t> generation_of(const fs::path& p) {
  const std::string n = p.filename().string();
  if (n.rfind("gen-", 0) != 0 || p.extension() != ".json") return std::nullopt;
  try {
    std::size_t used = 0;
    const auto g = std::stoull(n.substr(4), &used);
    if (n.substr(4 + used, 1) != "-") return std::nullopt;
    return g;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

fs::path snapshot_path(const fs::path& dir, std::uint64_t generation, const std::string& who) {
  return dir / ("gen-" + std::to_string(generation) + "-" + who + ".json");
}

}  // namespace

Checkpoint::Checkpoint(fs::path dir, json campaign, bool resume, std::size_t groups,
                       std::uint64_t units, std::chrono::seconds period)
    : dir_(std::move(dir)),
      groups_(groups),
      period_(period),
      campaign_(digest(campaign.dump())),
      done_(units, false),
      base_(groups) {
  std::error_code ec;
  const fs::path identity = dir_ / "campaign.json";
  if (!resume) {
    fs::remove_all(dir_, ec);
    fs::create_directories(dir_, ec);
    if (ec) throw CheckpointError("cannot create " + dir_.string() + ": " + ec.message());
    write_file_atomically(identity, campaign.dump() + "\n");
    return;
  }
  if (!fs::exists(identity))
    throw CheckpointError("no checkpoint to resume in " + dir_.parent_path().string());
  if (read_json_file(identity).dump() != campaign.dump())
    throw CheckpointError("the checkpoint in " + dir_.parent_path().string() +
                          " is of another campaign or another build of rayrobust");
  // The newest generation: its base (if any) and its threads' snapshots.
  std::vector<fs::path> files;
  std::uint64_t newest = 0;
  for (const auto& e : fs::directory_iterator(dir_, ec))
    if (const auto g = generation_of(e.path())) {
      files.push_back(e.path());
      newest = std::max(newest, *g);
    }
  for (const auto& f : files) {
    if (generation_of(f) != newest) continue;
    const json s = read_json_file(f);
    try {
      if (whole_at<std::uint64_t>(s, "campaign") != campaign_)
        throw CheckpointError("the checkpoint in " + dir_.parent_path().string() +
                              " is of another campaign (" + f.filename().string() + ")");
      for (const auto& u : s.at("units")) {
        const auto i = whole<std::uint64_t>(u, "units");
        if (i >= done_.size() || done_[i])
          throw CheckpointError(f.string() + ": unit " + std::to_string(i) + " out of place");
        done_[i] = true;
        ++done_count_;
      }
      const auto& g = s.at("groups");
      if (g.size() != groups_) throw CheckpointError(f.string() + ": of another campaign");
      for (std::size_t k = 0; k < groups_; ++k)
        if (!g[k].is_null()) absorb(base_[k], unit_from(g[k]));
    } catch (const json::exception& e) {
      throw CheckpointError(f.string() + " is not a checkpoint: " + e.what());
    } catch (const std::invalid_argument& e) {
      throw CheckpointError(f.string() + " is not a checkpoint: " + e.what());
    }
  }
  // Everything so far becomes the next generation's base; then the older files go.
  generation_ = newest + 1;
  std::vector<std::uint64_t> all;
  for (std::uint64_t i = 0; i < done_.size(); ++i)
    if (done_[i]) all.push_back(i);
  write_file_atomically(snapshot_path(dir_, generation_, "base"),
                        snapshot_json(campaign_, all, base_).dump());
  for (const auto& f : files) fs::remove(f, ec);
}

void Checkpoint::save(unsigned t, const std::vector<std::uint64_t>& units, const Accumulator& acc,
                      bool now) {
  const auto clock = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex_);
    if (last_.size() <= t) last_.resize(t + 1, start_);  // the first one a period in
    if (!now && clock - last_[t] < period_) return;
    last_[t] = clock;
  }
  write_file_atomically(snapshot_path(dir_, generation_, "thread-" + std::to_string(t)),
                        snapshot_json(campaign_, units, acc).dump());
}

}  // namespace rayrobust::verify
