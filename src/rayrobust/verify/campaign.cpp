#include "rayrobust/verify/campaign.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "rayrobust/fma/fma_twins.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/checkpoint.hpp"
#include "rayrobust/verify/claim_check.hpp"
#include "rayrobust/verify/families/triangle.hpp"
#include "rayrobust/verify/isolation.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/parallel.hpp"
#include "rayrobust/verify/secondary/strata.hpp"
#include "rayrobust/verify/strata.hpp"
#include "rayrobust_build_info.hpp"

namespace rayrobust::verify {

namespace {

// A kernel's family: its name up to the first '.' ("sphere.press": "sphere").
std::string_view family_of(std::string_view kernel) { return kernel.substr(0, kernel.find('.')); }

using Clock = std::chrono::steady_clock;

// A (family, scalar, class) group and the selected variants of that family.
struct Group {
  const Family* family;
  std::string scalar, cls;
  std::vector<std::string> kernels;
  std::uint64_t cases;    // cases of this group: [first_case, first_case + cases)
  bool isolated = false;  // a kernel comes from a plugin: units run in worker processes
};

struct Unit {
  std::size_t group;
  std::uint64_t begin, end;
};

}  // namespace

std::vector<std::string> split_globs(const std::string& globs) {
  std::vector<std::string> out;
  std::stringstream in(globs);
  for (std::string part; std::getline(in, part, ',');)
    if (!part.empty()) out.push_back(part);
  return out;
}

bool matches_any(const std::vector<std::string>& globs, std::string_view name) {
  const std::string n(name);
  for (const auto& g : globs)
    if (fnmatch(g.c_str(), n.c_str(), 0) == 0) return true;
  return false;
}

std::vector<std::string> select_kernels(const KernelSelection& s) {
  const bool want_wrong = s.include_wrong || s.globs.find("wrong") != std::string::npos;
  const bool want_fma = s.include_fma || s.globs.find(fma::name_suffix) != std::string::npos;
  if (want_fma && !fma::available()) throw SelectionError(fma::unavailable_reason());
  std::vector<std::string> names;
  for (const auto& v : all_variants(want_wrong, want_fma)) names.emplace_back(v.name);
  return select_names("--kernels", s.globs, names);
}

std::vector<std::string> select_names(const std::string& flag, const std::string& globs,
                                      const std::vector<std::string>& names) {
  const auto patterns = split_globs(globs);
  for (const auto& glob : patterns) {
    if (std::any_of(names.begin(), names.end(),
                    [&](const std::string& n) { return matches_any({glob}, n); }))
      continue;
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw SelectionError(flag + ": \"" + glob + "\" matches nothing (there are: " + known + ")");
  }
  std::vector<std::string> out;
  for (const auto& n : names)
    if (matches_any(patterns, n)) out.push_back(n);
  if (out.empty()) throw SelectionError(flag + " \"" + globs + "\" selects nothing");
  return out;
}

namespace {

std::vector<policy::Kind> policy_kinds(const std::vector<std::string>& names) {
  std::vector<policy::Kind> kinds;
  for (const auto& name : names) {
    policy::Kind k;
    if (!policy::parse(name, k)) throw std::invalid_argument("unknown policy \"" + name + "\"");
    kinds.push_back(k);
  }
  return kinds;
}

// The (family, scalar, class) groups with a selected variant; the secondary class runs
// only on the policy points [first_case, policy_end).
std::vector<Group> campaign_groups(const CampaignConfig& cfg,
                                   const std::vector<policy::Kind>& kinds,
                                   std::uint64_t policy_end) {
  std::vector<Group> group_list;
  for (const auto* family : families()) {
    std::vector<std::string> selected;
    for (const auto& v : family->variants())
      if (std::find(cfg.kernels.begin(), cfg.kernels.end(), v.name) != cfg.kernels.end())
        selected.emplace_back(v.name);
    if (selected.empty()) continue;
    for (const auto& scalar : cfg.scalars) {
      // A plugin's kernel may have one scalar only.
      std::vector<std::string> in_scalar;
      for (const auto& v : family->variants())
        if (v.has_scalar(scalar) &&
            std::find(selected.begin(), selected.end(), v.name) != selected.end())
          in_scalar.emplace_back(v.name);
      if (in_scalar.empty()) continue;
      for (const auto& cls : cfg.classes) {
        if (!family->has_class(cls)) continue;
        if (cls == "secondary") {
          if (kinds.empty() || family->policies(cls, scalar, kinds).empty() ||
              policy_end == cfg.first_case)
            continue;
          group_list.push_back({family, scalar, cls, in_scalar, policy_end - cfg.first_case,
                                has_isolated_kernel(*family, in_scalar)});
        } else {
          const std::uint64_t cases = cfg.family_case_limits && family->default_cases()
                                          ? std::min(cfg.cases_per_class, family->default_cases())
                                          : cfg.cases_per_class;
          group_list.push_back(
              {family, scalar, cls, in_scalar, cases, has_isolated_kernel(*family, in_scalar)});
        }
      }
    }
  }
  return group_list;
}

// Policy points run on the case indices below policy_cases (absolute, so shards of the
// index range split them as they split everything else); the secondary class has only those.
std::uint64_t policy_end_of(const CampaignConfig& cfg) {
  return std::max(cfg.first_case, std::min(cfg.policy_cases, cfg.first_case + cfg.cases_per_class));
}

// Units: each group's chunks, group after group (unit i is a function of i alone).
struct Units {
  const std::vector<Group>& groups;
  std::uint64_t first_case, chunk;
  std::vector<std::uint64_t> first_unit;
  std::uint64_t total = 0;  // cases over all groups

  Units(const std::vector<Group>& g, std::uint64_t first, std::uint64_t chunk_size)
      : groups(g), first_case(first), chunk(chunk_size), first_unit(g.size() + 1, 0) {
    for (std::size_t k = 0; k < g.size(); ++k) {
      first_unit[k + 1] = first_unit[k] + (g[k].cases + chunk - 1) / chunk;
      total += g[k].cases;
    }
  }
  std::uint64_t count() const { return first_unit.back(); }
  Unit operator[](std::uint64_t i) const {
    const auto g = static_cast<std::size_t>(
        std::upper_bound(first_unit.begin(), first_unit.end(), i) - first_unit.begin() - 1);
    const std::uint64_t b = first_case + (i - first_unit[g]) * chunk;
    return Unit{g, b, std::min(b + chunk, first_case + groups[g].cases)};
  }
};

// Runs every unit on `threads` threads, each into its own accumulator, after those that
// the checkpoint holds (their merged results come last, as one more accumulator).
std::vector<Accumulator> run_units(const CampaignConfig& cfg, const Units& units,
                                   const std::vector<policy::Kind>& kinds, std::uint64_t policy_end,
                                   unsigned threads) {
  const std::uint64_t unit_count = units.count();
  std::optional<Checkpoint> checkpoint;
  if (!cfg.checkpoint.empty())
    checkpoint.emplace(cfg.checkpoint, campaign_identity(cfg), cfg.resume, units.groups.size(),
                       unit_count, std::chrono::seconds(cfg.checkpoint_seconds));
  std::vector<Accumulator> per_thread(threads, Accumulator(units.groups.size()));
  std::atomic<std::uint64_t> next{0}, done{0}, units_done{0};
  std::atomic<bool> stopped{false};
  std::mutex progress_mutex;
  const auto worker = [&](unsigned t) {
    std::vector<std::uint64_t> mine;  // the units merged into per_thread[t]
    for (std::uint64_t i; (i = next.fetch_add(1)) < unit_count;) {
      const Unit u = units[i];
      if (i % cfg.shard_count != cfg.shard_index) continue;  // another shard's
      if (!checkpoint || !checkpoint->done()[i]) {
        const auto& g = units.groups[u.group];
        // Kernels from plugins run in worker processes (isolation.hpp).
        absorb(per_thread[t][u.group],
               g.isolated ? run_unit_isolated(*g.family, cfg.seed, g.scalar, g.cls, u.begin, u.end,
                                              g.kernels, kinds, policy_end)
                          : g.family->run_unit(cfg.seed, g.scalar, g.cls, u.begin, u.end, g.kernels,
                                               kinds, policy_end));
        mine.push_back(i);
        if (checkpoint) checkpoint->save(t, mine, per_thread[t]);
      }
      ++units_done;
      const auto d = done.fetch_add(u.end - u.begin) + (u.end - u.begin);
      if (cfg.progress) {
        std::lock_guard lock(progress_mutex);
        cfg.progress(d, units.total);
      }
      if (cfg.interrupted && cfg.interrupted()) {
        stopped = true;
        next = unit_count;
      }
    }
    if (checkpoint && !mine.empty()) checkpoint->save(t, mine, per_thread[t], /*now=*/true);
  };
  run_on_threads(threads, worker, [&] { next = unit_count; });
  if (stopped) throw CampaignInterrupted(units_done, unit_count);
  if (checkpoint) per_thread.push_back(checkpoint->take_base());
  return per_thread;
}

// The threads' accumulators merged group by group.
Accumulator merged(std::vector<Accumulator>& per_thread, std::size_t groups) {
  Accumulator out(groups);
  for (std::size_t g = 0; g < groups; ++g)
    for (auto& thread_acc : per_thread)
      if (thread_acc[g]) absorb(out[g], std::move(*thread_acc[g]));
  return out;
}

// The groups' results into the result's lists, in group order.
void collect(Accumulator&& groups, CampaignResult& out) {
  for (auto& acc : groups) {
    if (!acc) continue;
    out.oracle.push_back(acc->oracle);
    for (std::size_t k = 0; k < acc->tallies.size(); ++k) {
      out.kernel_timings.push_back({acc->tallies[k].kernel, acc->tallies[k].scalar,
                                    acc->tallies[k].cls, acc->kernel_seconds[k],
                                    acc->tallies[k].cases, acc->tallies[k].policy,
                                    acc->tallies[k].param});
      out.tallies.push_back(std::move(acc->tallies[k]));
    }
  }
}

}  // namespace

CampaignResult run_campaign(const CampaignConfig& cfg) {
  const auto start = Clock::now();
  // Units are (scalar, class, chunk), numbered so that unit i is computed from i
  // alone. Each thread merges its units into its own accumulator per (scalar,
  // class) group; accumulators merge at the end. Tally merging is commutative and
  // associative (counts add; the worst lists keep a total order), so the result does
  // not depend on which thread ran which unit, and memory does not grow with N.
  const std::vector<policy::Kind> kinds = policy_kinds(cfg.policies);
  const std::uint64_t policy_end = policy_end_of(cfg);
  const std::vector<Group> group_list = campaign_groups(cfg, kinds, policy_end);
  const Units units(group_list, cfg.first_case, std::max<std::uint64_t>(1, cfg.chunk));
  if (cfg.threads > max_threads)
    throw std::invalid_argument("at most " + std::to_string(max_threads) + " threads, not " +
                                std::to_string(cfg.threads));
  const unsigned threads =
      cfg.threads ? cfg.threads : std::max(1u, std::thread::hardware_concurrency());
  if (cfg.shard_count == 0 || cfg.shard_index >= cfg.shard_count)
    throw std::invalid_argument("shard " + std::to_string(cfg.shard_index + 1) + " of " +
                                std::to_string(cfg.shard_count) + " does not exist");
  std::vector<Accumulator> per_thread = run_units(cfg, units, kinds, policy_end, threads);

  Accumulator groups = merged(per_thread, group_list.size());
  const bool sharded = cfg.sharded;
  CampaignResult out = result_from_groups(cfg, sharded ? Accumulator(groups) : std::move(groups));
  if (sharded) out.groups = std::move(groups);
  if (cfg.ulp_maps && cfg.shard_index == 0) {
    const auto m0 = Clock::now();
    out.ulp_maps = compute_ulp_maps(cfg.kernels, cfg.scalars, threads, &out.ulp_map_failures);
    out.ulp_map_seconds = std::chrono::duration<double>(Clock::now() - m0).count();
  }
  if (cfg.meshes && cfg.shard_index + 1 == cfg.shard_count) {
    MeshLevelConfig m;
    m.seed = cfg.seed;
    m.rays = cfg.mesh_rays;
    m.image = cfg.mesh_image;
    m.scalars = cfg.scalars;
    m.threads = threads;
    for (const auto& k : cfg.kernels) {
      if (k.find(':') != std::string::npos && k.find('@') == std::string::npos)
        if (const auto* v = find_variant(k); v && v->scene && v->family() == "triangle")
          m.library_kernels.push_back(k);
      if (k.find('@') != std::string::npos || k.find(':') != std::string::npos) continue;
      if (family_of(k) == "aabb") m.box_tests.push_back(k);
      if (family_of(k) == "triangle" && mesh_level_judges(k)) m.triangle_kernels.push_back(k);
      if (k.find(".wrong.") != std::string::npos) m.include_wrong = true;
    }
    const bool correct_kernel =
        std::any_of(m.triangle_kernels.begin(), m.triangle_kernels.end(),
                    [](const std::string& k) { return k.find(".wrong.") == std::string::npos; });
    if (!m.box_tests.empty() && correct_kernel) {
      std::vector<Scene> scenes = default_scenes();
      for (const auto& f : cfg.mesh_files) scenes.push_back(scene_from_file(f));
      out.meshes = run_mesh_level(m, scenes);
    }
  }
  out.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

std::size_t campaign_group_count(const CampaignConfig& cfg) {
  return campaign_groups(cfg, policy_kinds(cfg.policies), policy_end_of(cfg)).size();
}

CampaignResult result_from_groups(const CampaignConfig& cfg, Accumulator&& groups) {
  CampaignResult out;
  collect(std::move(groups), out);
  out.claims = evaluate_claims(out.tallies, cfg.kernels);
  return out;
}

namespace {

// The least margin bucket a claim covers on tally t: min_margin_log2, raised for a claim
// scaled by its policy's parameter to the least k with 2^k >= param_margin * param.
int claim_min_bucket(const Tally& t, const kernels::Claim& claim) {
  if (claim.param_margin <= 0 || !(t.param > 0)) return claim.min_margin_log2;
  const int k = static_cast<int>(std::ceil(std::log2(claim.param_margin * t.param)));
  return std::max(claim.min_margin_log2, k);
}

// The claim's tried and broken counts from a tally's buckets at or above its margin.
void count_outcomes(const Tally& t, const kernels::Claim& claim, ClaimResult& r) {
  const int least = claim_min_bucket(t, claim);
  for (const auto& [bucket, counts] : t.by_bucket) {
    if (bucket < least) continue;
    for (std::size_t o = 0; o < outcome_count; ++o) {
      r.tried += counts[o];
      if (artefact_of(static_cast<Outcome>(o)) & claim.forbidden) r.broken += counts[o];
    }
  }
}

// An accuracy claim's tried and broken counts from a tally's counters (Claim::counter),
// and the first kept worst case past the bound as its counterexample.
void count_accuracy(const Tally& t, const kernels::Claim& claim, ClaimResult& r) {
  const std::string key(claim.counter);
  const auto count = [&](const std::string& name) {
    const auto it = t.counters.find(key + name);
    return it == t.counters.end() ? std::uint64_t(0) : it->second;
  };
  r.tried += count(".checked");
  r.broken += count(".exceeded");
  if (!r.broken || !r.counterexample.is_null()) return;
  for (const auto& w : t.worst) {
    const auto bound = w.record.find(key + "_bound"), error = w.record.find(key + "_error");
    if (bound != w.record.end() && error != w.record.end() &&
        error->get<std::uint64_t>() > bound->get<std::uint64_t>()) {
      r.counterexample = w.record;
      return;
    }
  }
}

bool forbidden_outcome(const nlohmann::json& record, unsigned forbidden) {
  const auto outcome = record.at("outcome").get<std::string>();
  for (std::size_t o = 0; o < outcome_count; ++o)
    if (outcome == outcome_names[o] && (artefact_of(static_cast<Outcome>(o)) & forbidden))
      return true;
  return false;
}

// A variant's own claims on the tallies without a policy, per scalar.
void kernel_claims(const std::vector<Tally>& tallies, const std::vector<std::string>& kernels,
                   std::vector<ClaimResult>& out) {
  for (const auto& name : kernels) {
    const auto* v = find_variant(name);
    if (!v) continue;
    for (const char* scalar : {"float", "double"}) {
      for (const auto& claim : v->claims) {
        ClaimResult r{std::string(v->name),
                      scalar,
                      std::string(claim.name),
                      std::string(claim.statement),
                      "",
                      0,
                      0,
                      nullptr};
        bool any = false;
        for (const auto& t : tallies) {
          if (t.kernel != v->name || t.scalar != scalar || t.policy != "none" ||
              !claim_covers_class(claim.classes, t.cls, v->family()))
            continue;
          any = true;
          if (!claim.counter.empty()) {
            count_accuracy(t, claim, r);
            continue;
          }
          count_outcomes(t, claim, r);
          if (!r.broken || !r.counterexample.is_null()) continue;
          for (const auto& w : t.worst) {
            const int bucket =
                bucket_from_key(w.record.at("exact").at("margin_bucket").get<std::string>());
            if (forbidden_outcome(w.record, claim.forbidden) && bucket >= claim.min_margin_log2) {
              r.counterexample = w.record;
              break;
            }
          }
        }
        // A kernel that crashed or hung on a case breaks every claim it makes: the case is
        // the counterexample (verify/isolation.hpp).
        for (const auto& t : tallies) {
          if (t.kernel != v->name || t.scalar != scalar || t.policy != "none") continue;
          r.tried += t.crashed;
          r.broken += t.crashed;
          if (r.counterexample.is_null() && !t.crashes.empty()) {
            r.counterexample = t.crashes.begin()->second;
            r.counterexample["class"] = t.cls;
            r.counterexample["outcome"] = "crashed";
          }
        }
        if (any) out.push_back(std::move(r));
      }
    }
  }
}

// A policy claim's results per (kernel, scalar), over the tallies the claim covers.
using PerKernel = std::map<std::pair<std::string, std::string>, ClaimResult>;

template <class Claim>
ClaimResult& entry(PerKernel& per, const Tally& t, const Claim& claim, policy::Kind kind) {
  auto [it, fresh] = per.try_emplace({t.kernel, t.scalar});
  if (fresh)
    it->second = {t.kernel,
                  t.scalar,
                  std::string(claim.name),
                  std::string(claim.statement),
                  std::string(policy::name(kind)),
                  0,
                  0,
                  nullptr};
  return it->second;
}

bool covers(const Tally& t, std::string_view classes, policy::Kind kind) {
  return t.policy == policy::name(kind) && claim_covers_class(classes, t.cls, family_of(t.kernel));
}

// Kernels in the order asked, then scalars.
void append_in_kernel_order(PerKernel& per, const std::vector<std::string>& kernels,
                            std::vector<ClaimResult>& out) {
  for (const auto& name : kernels)
    for (const char* scalar : {"float", "double"}) {
      const auto it = per.find({name, scalar});
      if (it != per.end()) out.push_back(std::move(it->second));
    }
}

// A policy's claims on the outcomes: for each kernel and scalar, over all its points.
void policy_claims(policy::Kind kind, const std::vector<Tally>& tallies,
                   const std::vector<std::string>& kernels, std::vector<ClaimResult>& out) {
  for (const auto& claim : policy::claims_of(kind)) {
    PerKernel per;
    for (const auto& t : tallies) {
      if (!covers(t, claim.classes, kind)) continue;
      auto& r = entry(per, t, claim, kind);
      count_outcomes(t, claim, r);
      if (r.broken && r.counterexample.is_null())
        for (const auto& w : t.worst) {
          const int bucket =
              bucket_from_key(w.record.at("exact").at("margin_bucket").get<std::string>());
          if (r.counterexample.is_null() && forbidden_outcome(w.record, claim.forbidden) &&
              bucket >= claim_min_bucket(t, claim))
            r.counterexample = w.record;
        }
    }
    append_in_kernel_order(per, kernels, out);
  }
}

// A policy's claims on the counters the secondary class keeps.
void counter_claims(policy::Kind kind, const std::vector<Tally>& tallies,
                    const std::vector<std::string>& kernels, std::vector<ClaimResult>& out) {
  for (const auto& claim : policy::counter_claims_of(kind)) {
    PerKernel per;
    for (const auto& t : tallies) {
      if (!covers(t, claim.classes, kind)) continue;
      auto& r = entry(per, t, claim, kind);
      const auto count = [&](std::string_view name) {
        const auto c = t.counters.find(std::string(name));
        return c == t.counters.end() ? std::uint64_t(0) : c->second;
      };
      r.tried += claim.tried.empty() ? t.cases : count(claim.tried);
      r.broken += count(claim.broken);
      // A kept case that the family marked as breaking the claim (by its name) is its
      // counterexample.
      if (r.broken && r.counterexample.is_null())
        for (const auto& w : t.worst)
          if (w.record.contains(std::string(claim.name))) {
            r.counterexample = w.record;
            break;
          }
    }
    append_in_kernel_order(per, kernels, out);
  }
}

}  // namespace

std::vector<ClaimResult> evaluate_claims(const std::vector<Tally>& tallies,
                                         const std::vector<std::string>& kernels) {
  std::vector<ClaimResult> out;
  kernel_claims(tallies, kernels, out);
  for (const auto kind : policy::all_kinds) {
    policy_claims(kind, tallies, kernels, out);
    counter_claims(kind, tallies, kernels, out);
  }
  return out;
}

std::vector<std::string> all_policies(bool include_wrong) {
  std::vector<std::string> out;
  for (const auto k : policy::all_kinds)
    if (include_wrong || !policy::deliberately_wrong(k)) out.emplace_back(policy::name(k));
  return out;
}

nlohmann::json environment_json() {
  std::string cpu = "unknown";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  return {{"compiler", build_info::compiler},
          {"build_type", build_info::build_type},
          {"cxx_flags", build_info::cxx_flags},
          {"kernel_fp_flags", build_info::kernel_fp_flags},
          // The kernels above are never contracted; the FMA build (the @fma twins) is.
          {"fma_contraction",
           {{"kernels", false},
            {"fma_variants", fma::built()},
            {"fma_flags", build_info::kernel_fma_fp_flags},
            {"cpu_has_fma", fma::cpu_has_fma()}}},
          {"cpu", cpu},
          {"git_commit", build_info::git_commit},
          {"libraries",
           {{"cgal", build_info::cgal_version},
            {"boost", build_info::boost_version},
            {"gmp", build_info::gmp_version},
            {"mpfr", build_info::mpfr_version},
            {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                                  std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                                  std::to_string(NLOHMANN_JSON_VERSION_PATCH)}}}};
}

namespace {

nlohmann::json kernels_json(const std::vector<std::string>& kernels) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& name : kernels) {
    const auto* v = find_variant(name);
    if (!v) continue;
    nlohmann::json k = {{"name", v->name},
                        {"family", v->family()},
                        {"build", v->build},
                        {"deliberately_wrong", v->deliberately_wrong()}};
    if (v->deliberately_wrong())
      k.update({{"imitates", v->imitates}, {"defect", v->defect}, {"breaks", v->breaks}});
    if (!v->plugin.empty()) {
      k["plugin"] = v->plugin;  // the path given to --plugin
      k["plugin_version"] = v->plugin_version;
    }
    out.push_back(k);
  }
  return out;
}

// Policies: the kinds swept, their grids per scalar.
nlohmann::json policies_json(const std::vector<std::string>& policies) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& name : policies) {
    policy::Kind k;
    if (!policy::parse(name, k)) continue;
    nlohmann::json pj = {
        {"name", name},
        {"has_parameter", policy::has_parameter(k)},
        {"deliberately_wrong", policy::deliberately_wrong(k)},
        {"grid", {{"float", policy::grid(k, true)}, {"double", policy::grid(k, false)}}}};
    if (policy::deliberately_wrong(k))
      pj.update({{"imitates", "offset_error_bound"},
                 {"defect", "the offset along the wrong side of the normal"},
                 {"breaks", "no_self_hit"}});
    out.push_back(pj);
  }
  return out;
}

// What the strata keys mean, class by class.
nlohmann::json strata_json() {
  nlohmann::json out = nlohmann::json::object();
  for (int d = 1; d <= far_origin_decades; ++d)
    out["far_origin"][std::to_string(d)] = {{"distance_log10", d}};
  for (int k = 1; k <= secondary_strata; ++k) {
    const auto st = secondary_stratum_info(k);
    out["secondary"][std::to_string(k)] = {{"scale_log2", st.scale_log2},
                                           {"distance_log2", st.distance_log2}};
  }
  return out;
}

nlohmann::json claims_json(const std::vector<ClaimResult>& claims) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : claims)
    out.push_back(claim_json({{"kernel", c.kernel}, {"policy", c.policy}}, c.scalar, c.claim,
                             c.statement, c.tried, c.broken, c.counterexample));
  return out;
}

// Timings vary run to run; everything else in the results does not.
nlohmann::json timings_json(const CampaignConfig& cfg, const CampaignResult& r) {
  nlohmann::json timings;
  timings["wall_seconds"] = r.wall_seconds;
  {
    const std::time_t now = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    timings["date"] = date;
  }
  timings["ulp_maps_seconds"] = r.ulp_map_seconds;
  timings["threads"] = cfg.threads ? cfg.threads : std::thread::hardware_concurrency();
  nlohmann::json ot = nlohmann::json::array();
  for (const auto& o : r.oracle) ot.push_back(o.timings_json());
  timings["oracle"] = ot;
  // The kernels' ns per case, one per tally in the tallies' order (schema 5: the tally names
  // the kernel, scalar, class and policy), to 4 significant digits.
  if (r.kernel_timings.size() != r.tallies.size())
    throw std::logic_error("kernel timings and tallies differ in number");
  nlohmann::json ns = nlohmann::json::array();
  for (std::size_t i = 0; i < r.tallies.size(); ++i) {
    const auto& k = r.kernel_timings[i];
    const auto& t = r.tallies[i];
    if (k.kernel != t.kernel || k.scalar != t.scalar || k.cls != t.cls || k.policy != t.policy)
      throw std::logic_error("kernel timing " + std::to_string(i) + " is not its tally's");
    ns.push_back(timing_digits(k.cases ? 1e9 * k.seconds / double(k.cases) : 0.0));
  }
  timings["kernels"] = {{"ns_per_case", ns}};
  if (r.meshes) timings["meshes"] = mesh_level_timings_json(*r.meshes);
  return timings;
}

}  // namespace

nlohmann::json campaign_identity(const CampaignConfig& cfg) {
  nlohmann::json j = {{"schema_version", results_schema_version},
                      {"seed", cfg.seed},
                      {"cases_per_class", cfg.cases_per_class},
                      {"family_case_limits", cfg.family_case_limits},
                      {"first_case", cfg.first_case},
                      {"chunk", cfg.chunk},
                      {"kernels", cfg.kernels},
                      {"classes", cfg.classes},
                      {"scalars", cfg.scalars},
                      {"policies", cfg.policies},
                      {"policy_cases", cfg.policy_cases},
                      {"ulp_maps", cfg.ulp_maps},
                      {"meshes", cfg.meshes},
                      {"mesh_rays", cfg.mesh_rays},
                      {"mesh_image", cfg.mesh_image},
                      {"mesh_files", cfg.mesh_files},
                      {"environment", environment_json()}};
  if (cfg.sharded) j["shard"] = {{"index", cfg.shard_index + 1}, {"count", cfg.shard_count}};
  return j;
}

CampaignConfig campaign_from_identity(const nlohmann::json& j) {
  CampaignConfig cfg;
  cfg.seed = whole_at<std::uint64_t>(j, "seed");
  cfg.cases_per_class = whole_at<std::uint64_t>(j, "cases_per_class");
  cfg.family_case_limits = j.value("family_case_limits", false);
  cfg.first_case = whole_at<std::uint64_t>(j, "first_case");
  cfg.chunk = whole_at<std::uint64_t>(j, "chunk");
  cfg.kernels = j.at("kernels").get<std::vector<std::string>>();
  cfg.classes = j.at("classes").get<std::vector<std::string>>();
  cfg.scalars = j.at("scalars").get<std::vector<std::string>>();
  cfg.policies = j.at("policies").get<std::vector<std::string>>();
  cfg.policy_cases = whole_at<std::uint64_t>(j, "policy_cases");
  cfg.ulp_maps = j.at("ulp_maps").get<bool>();
  cfg.meshes = j.at("meshes").get<bool>();
  cfg.mesh_rays = whole_at<std::uint64_t>(j, "mesh_rays");
  cfg.mesh_image = whole_at<int>(j, "mesh_image");
  cfg.mesh_files = j.at("mesh_files").get<std::vector<std::string>>();
  if (j.contains("shard")) {
    cfg.sharded = true;
    cfg.shard_count = whole_at<std::uint64_t>(j.at("shard"), "count");
    cfg.shard_index = whole_at<std::uint64_t>(j.at("shard"), "index") - 1;
  }
  return cfg;
}

bool reported_before(const WorstCase& a, const WorstCase& b) {
  if (a.rank != b.rank) return a.rank > b.rank;
  return a.subkey > b.subkey;
}

bool lists_worst_cases(const Tally& t) { return t.policy == "none" || t.cls == "secondary"; }

namespace {

// Per tally, the positions in its worst list of the cases the report lists: per kernel and
// scalar, the first worst_reported of its tallies' worst cases, in tally order, stably sorted
// by reported_before (the report's own order).
std::vector<std::vector<bool>> reported_worst(const std::vector<Tally>& tallies) {
  struct Entry {
    const WorstCase* w;
    std::size_t tally, position;
  };
  std::map<std::pair<std::string, std::string>, std::vector<Entry>> per;
  std::vector<std::vector<bool>> keep(tallies.size());
  for (std::size_t i = 0; i < tallies.size(); ++i) {
    keep[i].assign(tallies[i].worst.size(), false);
    if (!lists_worst_cases(tallies[i])) continue;
    auto& list = per[{tallies[i].kernel, tallies[i].scalar}];
    for (std::size_t k = 0; k < tallies[i].worst.size(); ++k)
      list.push_back({&tallies[i].worst[k], i, k});
  }
  for (auto& [key, list] : per) {
    std::stable_sort(list.begin(), list.end(),
                     [](const Entry& a, const Entry& b) { return reported_before(*a.w, *b.w); });
    for (std::size_t k = 0; k < list.size() && k < worst_reported; ++k)
      keep[list[k].tally][list[k].position] = true;
  }
  return keep;
}

}  // namespace

std::string results_text(const nlohmann::json& results) {
  std::string out = "{";
  bool first = true;
  for (const auto& [key, value] : results.items()) {
    out += first ? "\n" : ",\n";
    first = false;
    out += nlohmann::json(key).dump() + ":";
    if (!value.is_array() || value.empty()) {
      out += value.dump();
      continue;
    }
    out += "[";
    for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ",\n" : "\n") + value[i].dump();
    out += "\n]";
  }
  return out + "\n}\n";
}

nlohmann::json results_json(const CampaignConfig& cfg, const CampaignResult& r) {
  nlohmann::json j;
  j["schema_version"] = results_schema_version;
  j["seed"] = cfg.seed;
  j["cases_per_class"] = cfg.cases_per_class;
  j["first_case"] = cfg.first_case;
  j["environment"] = environment_json();
  j["kernels"] = kernels_json(cfg.kernels);
  j["policies"] = policies_json(cfg.policies);
  j["policy_cases"] = cfg.policy_cases;
  j["strata"] = strata_json();
  j["classes"] = cfg.classes;
  j["scalars"] = cfg.scalars;
  nlohmann::json tallies = nlohmann::json::array();
  const auto keep = reported_worst(r.tallies);
  for (std::size_t i = 0; i < r.tallies.size(); ++i) {
    auto t = r.tallies[i].to_json();
    nlohmann::json kept = nlohmann::json::array();
    for (std::size_t k = 0; k < keep[i].size(); ++k)
      if (keep[i][k]) kept.push_back(t["worst"][k]);
    t["worst"] = kept;
    tallies.push_back(t);
  }
  j["tallies"] = tallies;
  nlohmann::json oracle = nlohmann::json::array();
  for (const auto& o : r.oracle) oracle.push_back(o.results_json());
  j["oracle"] = oracle;
  j["claims"] = claims_json(r.claims);
  nlohmann::json maps = nlohmann::json::array();
  for (const auto& m : r.ulp_maps) maps.push_back(ulp_map_json(m));
  j["ulp_maps"] = maps;
  if (!r.ulp_map_failures.empty()) {
    nlohmann::json failed = nlohmann::json::array();
    for (const auto& f : r.ulp_map_failures)
      failed.push_back({{"kernel", f.kernel}, {"failure", f.failure}});
    j["ulp_map_failures"] = failed;
  }
  if (r.meshes) j["meshes"] = mesh_level_json(*r.meshes);
  j["timings"] = timings_json(cfg, r);
  return j;
}

}  // namespace rayrobust::verify
