#include "rayrobust/verify/shard.hpp"

#include <algorithm>
#include <charconv>
#include <set>
#include <utility>

#include "rayrobust/verify/checkpoint.hpp"
#include "rayrobust/verify/json_util.hpp"

using nlohmann::json;

namespace rayrobust::verify {

namespace {

std::uint64_t whole_number(std::string_view text, const std::string& what) {
  std::uint64_t v = 0;
  const auto* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || p != end)
    throw std::invalid_argument(what + " is not a whole number in decimal digits");
  return v;
}

// The identity without what may differ between the shards of one campaign: the shard's
// number and the CPU of the machine it ran on.
json comparable(json identity) {
  identity.erase("shard");
  if (identity.contains("environment") && identity["environment"].is_object())
    identity["environment"].erase("cpu");
  return identity;
}

// The first field (a dotted path) in which a and b differ, with both values, for messages.
std::string first_difference(const json& a, const json& b, const std::string& path = "") {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const auto& k : keys) {
      const std::string sub = path.empty() ? k : path + "." + k;
      if (!a.contains(k) || !b.contains(k)) return "\"" + sub + "\" is in one only";
      if (a[k] != b[k]) return first_difference(a[k], b[k], sub);
    }
    return "";
  }
  const auto shown = [](const json& v) {
    std::string s = v.dump();
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
  };
  return (path.empty() ? std::string("it") : "\"" + path + "\"") + " is " + shown(a) +
         " there, " + shown(b);
}

const json& field(const json& j, const char* key, const std::string& name) {
  if (!j.contains(key)) throw MergeError("merge: " + name + " has no \"" + key + "\"");
  return j[key];
}

}  // namespace

void parse_shard(const std::string& text, CampaignConfig& cfg) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw std::invalid_argument("\"" + text + "\" is not I/N (shard I of N, from 1)");
  const auto i = whole_number(std::string_view(text).substr(0, slash), "I of I/N");
  const auto n = whole_number(std::string_view(text).substr(slash + 1), "N of I/N");
  if (n < 1 || n > max_shards)
    throw std::invalid_argument("N of I/N is 1 to " + std::to_string(max_shards) + ", not " +
                                std::to_string(n));
  if (i < 1 || i > n)
    throw std::invalid_argument("I of I/N is 1 to N (" + std::to_string(n) + "), not " +
                                std::to_string(i));
  cfg.shard_index = i - 1;
  cfg.shard_count = n;
  cfg.sharded = true;
}

json shard_json(const CampaignConfig& cfg, const CampaignResult& r, const json& plugins) {
  json groups = json::array();
  for (const auto& g : r.groups) groups.push_back(g ? unit_json(*g) : json(nullptr));
  // The maps and the mesh level as results.json has them (results_json of this shard).
  const json whole = results_json(cfg, r);
  json j = {{"rayrobust_shard", shard_format_version},
            {"identity", campaign_identity(cfg)},
            {"shard", cfg.shard_index + 1},
            {"of", cfg.shard_count},
            {"plugins", plugins},
            {"groups", groups},
            {"wall_seconds", r.wall_seconds}};
  if (cfg.shard_index == 0) {
    j["ulp_maps"] = whole.at("ulp_maps");
    if (whole.contains("ulp_map_failures")) j["ulp_map_failures"] = whole["ulp_map_failures"];
    j["ulp_maps_seconds"] = r.ulp_map_seconds;
  }
  if (whole.contains("meshes")) {
    j["meshes"] = whole["meshes"];
    j["mesh_timings"] = whole.at("timings").at("meshes");
  }
  return j;
}

void check_shard_header(const json& shard, const std::string& name) {
  if (!shard.is_object() || !shard.contains("rayrobust_shard"))
    throw MergeError("merge: " + name +
                     " is not a rayrobust shard (no \"rayrobust_shard\"; write shards with "
                     "rayrobust run --shard I/N)");
  if (shard["rayrobust_shard"] != shard_format_version)
    throw MergeError("merge: " + name + " is a shard of format " +
                     shard["rayrobust_shard"].dump() + "; this rayrobust merges format " +
                     std::to_string(shard_format_version));
}

void ShardMerger::add(json&& shard, const std::string& name) {
  check_shard_header(shard, name);
  const json& identity = field(shard, "identity", name);
  std::uint64_t index = 0, count = 0;
  try {
    index = whole_at<std::uint64_t>(shard, "shard");
    count = whole_at<std::uint64_t>(shard, "of");
  } catch (const std::exception& e) {
    throw MergeError("merge: " + name + ": " + e.what());
  }
  if (count < 1 || count > max_shards || index < 1 || index > count)
    throw MergeError("merge: " + name + " names shard " + std::to_string(index) + " of " +
                     std::to_string(count) + ", which does not exist");
  if (names_.empty()) {
    identity_ = comparable(identity);
    // This rayrobust evaluates the claims and writes the file: it must be the shards' build.
    json here = comparable({{"environment", environment_json()}});
    json there = {{"environment", identity_.value("environment", json())}};
    if (here != there)
      throw MergeError("merge: " + name + " is from another build of rayrobust than this one (" +
                       first_difference(there, here) + " here)");
    if (identity_.value("schema_version", json()) != results_schema_version)
      throw MergeError("merge: " + name + " is of results schema " +
                       identity_.value("schema_version", json()).dump() + ", this rayrobust writes " +
                       std::to_string(results_schema_version));
    try {
      cfg_ = campaign_from_identity(identity);
    } catch (const std::exception& e) {
      throw MergeError("merge: " + name + ": a malformed campaign: " + e.what());
    }
    cfg_.sharded = false;
    cfg_.shard_index = 0;
    cfg_.shard_count = 1;
    count_ = count;
    names_.assign(count, std::string());
    first_name_ = name;
    plugins_ = field(shard, "plugins", name);
    try {
      groups_.assign(campaign_group_count(cfg_), std::nullopt);
    } catch (const std::exception& e) {
      throw MergeError("merge: " + name + ": " + e.what());
    }
  } else {
    const json mine = comparable(identity);
    if (mine != identity_) {
      const bool build = mine.value("environment", json()) != identity_.value("environment", json());
      throw MergeError("merge: " + name + " is " +
                       (build ? "from another build of rayrobust than " : "of another campaign than ") +
                       first_name_ + " (" + first_difference(mine, identity_) + " in " +
                       first_name_ + ")");
    }
    if (count != count_)
      throw MergeError("merge: " + name + " is a shard of " + std::to_string(count) + ", " +
                       first_name_ + " of " + std::to_string(count_));
    if (field(shard, "plugins", name) != plugins_)
      throw MergeError("merge: " + name + " ran other plugins (or another build of one) than " +
                       first_name_ + " (" + first_difference(shard["plugins"], plugins_) + ")");
  }
  auto& slot = names_[std::size_t(index - 1)];
  if (!slot.empty())
    throw MergeError("merge: shard " + std::to_string(index) + " of " + std::to_string(count) +
                     " is given twice (" + slot + " and " + name + ")");
  slot = name;
  const json& groups = field(shard, "groups", name);
  if (!groups.is_array() || groups.size() != groups_.size())
    throw MergeError("merge: " + name + " holds " +
                     std::to_string(groups.is_array() ? groups.size() : 0) +
                     " groups; the campaign has " + std::to_string(groups_.size()));
  try {
    for (std::size_t g = 0; g < groups.size(); ++g)
      if (!groups[g].is_null()) absorb(groups_[g], unit_from(groups[g]));
  } catch (const std::exception& e) {
    throw MergeError("merge: " + name + ": a malformed group: " + e.what());
  }
  if (index == 1) {
    maps_ = field(shard, "ulp_maps", name);
    if (shard.contains("ulp_map_failures")) map_failures_ = shard["ulp_map_failures"];
    map_seconds_ = shard.value("ulp_maps_seconds", 0.0);
  }
  if (index == count && shard.contains("meshes")) {
    meshes_ = std::move(shard["meshes"]);
    mesh_timings_ = shard.value("mesh_timings", json());
  }
  wall_seconds_ += shard.value("wall_seconds", 0.0);
  const std::string cpu = identity.value("environment", json()).value("cpu", std::string());
  if (std::find(cpus_.begin(), cpus_.end(), cpu) == cpus_.end()) cpus_.push_back(cpu);
}

json ShardMerger::results() {
  if (names_.empty()) throw MergeError("merge: no shard given");
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i].empty()) missing.push_back(std::to_string(i + 1));
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 8; ++i)
      list += (i ? ", " : "") + missing[i];
    if (missing.size() > 8) list += ", ... (" + std::to_string(missing.size()) + " in all)";
    throw MergeError("merge: " + std::string(missing.size() == 1 ? "shard " : "shards ") + list +
                     " of " + std::to_string(count_) + (missing.size() == 1 ? " is" : " are") +
                     " missing");
  }
  CampaignResult r = result_from_groups(cfg_, std::move(groups_));
  r.ulp_map_seconds = map_seconds_;
  r.wall_seconds = wall_seconds_;
  json j = results_json(cfg_, r);
  j["ulp_maps"] = maps_;
  if (!map_failures_.is_null()) j["ulp_map_failures"] = map_failures_;
  if (!meshes_.is_null()) {
    j["meshes"] = std::move(meshes_);
    j["timings"]["meshes"] = mesh_timings_;
  }
  // The machine is the merge's; where shards ran on others, their CPUs too.
  const std::string here = j["environment"].value("cpu", std::string());
  if (cpus_.size() > 1 || (cpus_.size() == 1 && cpus_[0] != here)) j["environment"]["shard_cpus"] = cpus_;
  j["timings"]["shards"] = count_;
  j["timings"]["wall_seconds_summed_over_shards"] = wall_seconds_;
  return j;
}

}  // namespace rayrobust::verify
