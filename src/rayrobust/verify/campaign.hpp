// Campaigns: every selected kernel, in float and double, over every selected class,
// on cases 0..N-1 of each class. Work is cut into fixed chunks, run on any number of
// threads and merged in chunk order, so the results never depend on the thread count.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rayrobust/verify/family.hpp"
#include "rayrobust/verify/mesh_level.hpp"
#include "rayrobust/verify/tally.hpp"
#include "rayrobust/verify/ulp_maps.hpp"

namespace rayrobust::verify {

// The schema of the results.json this version writes (reports/results.schema.json); the
// report reads only this version.
// Schema 3 left zero counts out and wrote counts by margin bucket, ULP bin and stratum as
// runs (Tally::to_json), ULP maps run-length encoded, at most Tally::crash_examples crashed
// cases per tally beside their count, and the worst cases the report shows (results_json);
// schema 4 counts the oracle's cases by the stage that settled their decision and their t
// (OracleStats, verify/oracle_stats.hpp) instead of by "filter_decided".
// "meshes", the mesh level (verify/mesh_level.hpp), is an optional part of schema 5: a
// reader that does not know it misreads nothing.
inline constexpr int results_schema_version = 5;

// Per kernel and scalar, the most severe cases the report lists, over its tallies without a
// policy and those of the secondary class (any policy): the worst cases results.json keeps.
inline constexpr std::size_t worst_reported = 3;

// The default campaign: seed 1, every correct kernel, every class, both scalars, and
// this many cases per class and scalar (about a minute on 2 cores).
inline constexpr std::uint64_t default_seed = 1;
inline constexpr std::uint64_t default_cases_per_class = 100000;
// Policy sweeps run every point of every swept policy on the cases with index below
// this, in each class they apply to; the `secondary` class has only those cases.
inline constexpr std::uint64_t default_policy_cases = 6000;

struct CampaignConfig {
  std::uint64_t seed = default_seed;
  std::uint64_t cases_per_class = default_cases_per_class;
  // Whether a family whose spec states default_cases (a slow oracle's: the bezier family's)
  // runs at most that many cases per class and scalar: the default campaign's rule, off
  // when cases_per_class was asked for (rayrobust run --cases).
  bool family_case_limits = false;
  unsigned threads = 0;              // 0: hardware concurrency
  std::vector<std::string> kernels;  // variant names, any families
  std::vector<std::string> classes;  // each family runs those it has
  std::vector<std::string> scalars = {"float", "double"};
  // Policy kinds swept (policy::name); empty: none, and no `secondary` class.
  std::vector<std::string> policies;
  std::uint64_t policy_cases = default_policy_cases;
  // Index range [first_case, first_case + cases_per_class).
  std::uint64_t first_case = 0;
  std::uint64_t chunk = 1024;
  // Shard shard_index (from 0) of shard_count: the units whose number is shard_index modulo
  // shard_count, the ULP maps in shard 0 and the mesh level in the last (verify/shard.hpp).
  // `sharded`: the run is a shard (rayrobust run --shard I/N, N = 1 included), and keeps its
  // groups whole for merge (CampaignResult::groups).
  std::uint64_t shard_index = 0, shard_count = 1;
  bool sharded = false;
  // ULP-grid maps (ulp_maps.hpp) of the selected triangle and sphere kernels.
  bool ulp_maps = true;
  // The mesh level (mesh_level.hpp): the selected aabb box tests and correct triangle kernels
  // through acceleration structures over the default scenes and these OFF files. Off unless
  // asked for (`rayrobust run` asks, unless --no-meshes).
  bool meshes = false;
  std::uint64_t mesh_rays = default_mesh_rays;
  int mesh_image = default_mesh_image;
  std::vector<std::string> mesh_files;
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
  // The checkpoint (checkpoint.hpp): its directory (empty: none), and whether to resume
  // from what it holds rather than start afresh.
  std::filesystem::path checkpoint;
  bool resume = false;
  unsigned checkpoint_seconds = 5;  // the least time between two snapshots of a thread
  // Polled between units: true stops the run, its checkpoint kept (CampaignInterrupted).
  std::function<bool()> interrupted;
};

// A run stopped by CampaignConfig::interrupted, with how far it had come.
struct CampaignInterrupted : std::runtime_error {
  std::uint64_t units_done, units;
  CampaignInterrupted(std::uint64_t done, std::uint64_t total)
      : std::runtime_error("interrupted"), units_done(done), units(total) {}
};

// What identifies a campaign for its checkpoint: everything the results depend on (the
// configuration and the build).
nlohmann::json campaign_identity(const CampaignConfig& config);
// The configuration an identity describes (its inverse; throws nlohmann::json::exception
// on a malformed one).
CampaignConfig campaign_from_identity(const nlohmann::json& identity);

// Comma-separated shell patterns ("triangle.*,sphere.naive") and whether a name matches one.
std::vector<std::string> split_globs(const std::string& globs);
bool matches_any(const std::vector<std::string>& globs, std::string_view name);

// Which kernels a campaign runs. Deliberately wrong variants and FMA twins (`name@fma`) are
// never in the default selection: the wrong ones only with include_wrong or when a pattern
// contains "wrong", the twins only with include_fma or when a pattern contains "@fma".
struct KernelSelection {
  std::string globs = "*";
  bool include_wrong = false;
  bool include_fma = false;
};

// Thrown with a one-line message: nothing matches, or the FMA twins are asked for where
// they cannot run (fma::unavailable_reason()).
struct SelectionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The selected variant names, in all_variants order.
std::vector<std::string> select_kernels(const KernelSelection& selection);
// The names that the comma-separated `globs` select, in `names`' order. Every glob must
// select at least one: a typo among good names is refused (SelectionError, naming `flag`
// and listing `names`), not dropped.
std::vector<std::string> select_names(const std::string& flag, const std::string& globs,
                                      const std::vector<std::string>& names);

struct KernelTiming {
  std::string kernel, scalar, cls;
  double seconds = 0;
  std::uint64_t cases = 0;
  std::string policy = "none";
  double param = 0;
};

struct ClaimResult {
  std::string kernel, scalar, claim, statement;
  std::string policy;  // "" for a kernel's own claim; a policy kind for a policy's
  std::uint64_t tried = 0, broken = 0;
  nlohmann::json counterexample;  // null when held or none kept
};

struct CampaignResult {
  std::vector<Tally> tallies;
  std::vector<OracleStats> oracle;
  std::vector<KernelTiming> kernel_timings;
  std::vector<ClaimResult> claims;
  std::vector<UlpMap> ulp_maps;
  std::vector<UlpMapFailure> ulp_map_failures;  // plugin kernels whose maps crashed or hung
  double wall_seconds = 0;
  double ulp_map_seconds = 0;             // included in wall_seconds
  std::optional<MeshLevelResult> meshes;  // when run
  // A shard's (CampaignConfig::sharded) merged units per (scalar, class) group,
  // whole: what verify/shard.hpp writes and merges. Empty for an unsharded run.
  std::vector<std::optional<UnitResult>> groups;
};

CampaignResult run_campaign(const CampaignConfig& config);

// The number of (scalar, class) groups the campaign has: the size of CampaignResult::groups.
std::size_t campaign_group_count(const CampaignConfig& config);
// The result of a campaign whose units are merged into `groups` (one per group, in group
// order): its tallies, oracle statistics, kernel timings and claims, as run_campaign gives
// them (no ULP maps, no mesh level).
CampaignResult result_from_groups(const CampaignConfig& config,
                                  std::vector<std::optional<UnitResult>>&& groups);

// Claims of each variant, evaluated on the tallies.
// Policy claims are evaluated for every kernel run under the policy.
std::vector<ClaimResult> evaluate_claims(const std::vector<Tally>& tallies,
                                         const std::vector<std::string>& kernels);

// Every policy kind a campaign can sweep: the correct ones, then, if asked, the
// deliberately wrong ones.
std::vector<std::string> all_policies(bool include_wrong);

// results.json: everything but `timings` depends only on the configuration. Its tallies keep
// all their counts; of their worst cases (claims and checkpoints use them all) only those the
// report lists: per kernel and scalar, over the tallies lists_worst_cases accepts, the
// worst_reported first in the order of reported_before.
nlohmann::json results_json(const CampaignConfig& config, const CampaignResult& result);

// The order in which the report lists a kernel's worst cases: by severity, ties in tally order.
bool reported_before(const WorstCase& a, const WorstCase& b);
// Whether the report's worst-case section draws on this tally.
bool lists_worst_cases(const Tally& t);

// The results as results.json holds them: compact JSON, one line per element of the top-level
// arrays (a tally, a claim, a map), so that the file is small and still reads line by line.
std::string results_text(const nlohmann::json& results);

// What every results file records about the build and the machine.
nlohmann::json environment_json();

}  // namespace rayrobust::verify
