// Shards and merge: one campaign run as N disjoint parts, anywhere, and added back into the
// results.json of the unsharded run, byte for byte outside `timings`.
//
// Why it can: a campaign is a set of numbered units, each a pure function of its number, and
// the merge of their results is commutative and associative (checkpoint.hpp says the same of
// a resumed run). Shard I of N (from 1) runs the units whose number is I - 1 modulo N, the ULP
// maps in shard 1 and the mesh level in shard N, and writes DIR/shard.json: the campaign's
// identity (configuration and build), its groups' merged units whole (every worst case, as
// a checkpoint keeps them: the claims and the reported worst cases are chosen only after the
// merge) and the maps' and the mesh level's results as results.json writes them. Merge checks
// that the shards belong together, adds their groups and writes what the unsharded run writes.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rayrobust/verify/campaign.hpp"

namespace rayrobust::verify {

// The version of the shard file's layout; merge reads only this one.
inline constexpr int shard_format_version = 1;

// "I/N", 1 <= I <= N <= max_shards, into cfg's shard fields (index from 0). Throws
// std::invalid_argument with the reason.
inline constexpr std::uint64_t max_shards = 1u << 20;
void parse_shard(const std::string& text, CampaignConfig& cfg);

// DIR/shard.json of a shard's run. `plugins`: what the CLI loaded, [{"path", "name",
// "version", "digest"}], compared by merge.
nlohmann::json shard_json(const CampaignConfig& cfg, const CampaignResult& r,
                          const nlohmann::json& plugins);

// A refusal of merge, one line naming the file and what does not match.
struct MergeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The header fields of a shard file checked before anything is loaded: throws MergeError
// unless `shard` is a shard file of this format. `name` names it in messages.
void check_shard_header(const nlohmann::json& shard, const std::string& name);

// Adds shards one at a time (memory stays that of one shard and the sums), then writes the
// results. The first shard added fixes the campaign; every later one must be of the same
// campaign and build (its identity equal but for its shard number and the machine's CPU),
// with the same plugins, and no shard number may come twice. The build of this rayrobust
// must be the shards' (it evaluates the claims). Plugins the shards name must be loaded
// before the first add (the campaign's groups depend on their kernels).
class ShardMerger {
 public:
  void add(nlohmann::json&& shard, const std::string& name);
  // The merged results.json; throws MergeError if a shard is missing.
  nlohmann::json results();

 private:
  nlohmann::json identity_;  // the first shard's, without its shard number and CPU
  std::string first_name_;
  CampaignConfig cfg_;
  std::uint64_t count_ = 0;
  std::vector<std::string> names_;  // by shard index ("" for not yet given)
  std::vector<std::optional<UnitResult>> groups_;
  nlohmann::json plugins_, maps_, map_failures_, meshes_, mesh_timings_;
  double map_seconds_ = 0, wall_seconds_ = 0;
  std::vector<std::string> cpus_;
};

}  // namespace rayrobust::verify
