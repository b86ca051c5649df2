#include "rayrobust/verify/campaign.hpp"

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/triangle_check.hpp"
#include "rayrobust_build_info.hpp"

namespace rayrobust::verify {

std::vector<const kernels::TriangleVariant*> all_variants(bool include_wrong) {
  std::vector<const kernels::TriangleVariant*> out;
  for (const auto& v : kernels::triangle_variants) out.push_back(&v);
  if (include_wrong)
    for (const auto& v : kernels::triangle_wrong_variants) out.push_back(&v);
  return out;
}

const kernels::TriangleVariant* find_variant(std::string_view name) {
  for (const auto* v : all_variants(true))
    if (v->name == name) return v;
  return nullptr;
}

namespace {

using Clock = std::chrono::steady_clock;

struct Unit {
  std::size_t scalar_index, class_index;
  std::uint64_t begin, end;
};

struct UnitResult {
  std::vector<Tally> tallies;  // one per kernel
  OracleStats oracle;
  std::vector<double> kernel_seconds;
};

// JSON has no NaN or infinity: such numbers are written as null (the hex strings
// beside them keep the exact bits).
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

template <class T>
nlohmann::json answer_json(const KernelAnswer<T>& a) {
  if (!a.hit) return {{"hit", false}};
  return {{"hit", true}, {"t", hex(a.t)}, {"t_decimal", number(static_cast<double>(a.t))},
          {"barycentric", {hex(a.b0), hex(a.b1), hex(a.b2)}}, {"triangle", a.triangle}};
}

nlohmann::json truth_json(const TriangleTruth& t, bool is_float) {
  nlohmann::json verdicts = nlohmann::json::array();
  for (std::size_t i = 0; i < t.count; ++i) {
    const auto& v = t.verdicts[i];
    verdicts.push_back({{"decision", oracle::to_string(v.decision)},
                        {"boundary", oracle::to_string(v.boundary)},
                        {"margin_bucket", bucket_key(v.margin_bucket)}});
  }
  nlohmann::json j = {{"must_hit", t.must_hit},
                      {"may_hit", t.may_hit},
                      {"margin", number(t.margin)},
                      {"margin_bucket", bucket_key(t.margin_bucket)},
                      {"verdicts", verdicts}};
  const double tt = is_float ? double(t.t_float) : t.t_double;
  if (std::isfinite(tt)) j["t"] = is_float ? hex(t.t_float) : hex(t.t_double);
  return j;
}

template <class T>
UnitResult run_unit(const CampaignConfig& cfg, const Unit& u) {
  const std::string& cls = cfg.classes[u.class_index];
  const std::size_t n = u.end - u.begin;
  UnitResult r;
  r.oracle = {std::string(fp::scalar_name<T>), cls, n, 0, 0};
  std::vector<TriangleCase<T>> cases(n);
  for (std::size_t i = 0; i < n; ++i) cases[i] = generate_triangle_case<T>(cfg.seed, cls, u.begin + i);

  std::vector<TriangleTruth> truths(n);
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < n; ++i) truths[i] = judge(cases[i]);
  r.oracle.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  for (const auto& t : truths) r.oracle.filter_decided += t.filter_decided;

  std::vector<KernelAnswer<T>> answers(n);
  for (const auto* variant : cfg.kernels) {
    const auto kernel = variant->template kernel<T>();
    const auto k0 = Clock::now();
    for (std::size_t i = 0; i < n; ++i) answers[i] = run_kernel(kernel, cases[i]);
    r.kernel_seconds.push_back(std::chrono::duration<double>(Clock::now() - k0).count());

    Tally tally;
    tally.kernel = std::string(variant->name);
    tally.scalar = fp::scalar_name<T>;
    tally.cls = cls;
    for (std::size_t i = 0; i < n; ++i) {
      const auto res = classify(truths[i], answers[i]);
      const auto& truth = truths[i];
      tally.add(res.outcome, truth.margin_bucket, res.ulp_error);
      const int rank = severity_rank(res.outcome);
      if (rank == 0 || (rank == 1 && res.ulp_error == 0)) continue;
      const std::int64_t subkey = rank == 1 ? static_cast<std::int64_t>(res.ulp_error >> 1)
                                            : static_cast<std::int64_t>(truth.margin_bucket);
      const std::uint64_t index = u.begin + i;
      tally.offer(rank, subkey, index, [&] {
        return nlohmann::json{
            {"outcome", to_string(res.outcome)},
            {"ulp_error", res.ulp_error},
            {"kernel", variant->name},
            {"input", case_to_json(cases[i], {cfg.seed, cls, index})},
            {"kernel_answer", answer_json(answers[i])},
            {"exact", truth_json(truth, std::is_same_v<T, float>)},
            {"replay", "rayrobust replay --seed " + std::to_string(cfg.seed) + " --class " + cls +
                           " --index " + std::to_string(index) + " --scalar " +
                           fp::scalar_name<T>}};
      });
    }
    r.tallies.push_back(std::move(tally));
  }
  return r;
}

}  // namespace

CampaignResult run_campaign(const CampaignConfig& cfg) {
  const auto start = Clock::now();
  std::vector<Unit> units;
  for (std::size_t s = 0; s < cfg.scalars.size(); ++s)
    for (std::size_t c = 0; c < cfg.classes.size(); ++c)
      for (std::uint64_t b = cfg.first_case; b < cfg.first_case + cfg.cases_per_class; b += cfg.chunk)
        units.push_back({s, c, b, std::min(b + cfg.chunk, cfg.first_case + cfg.cases_per_class)});

  std::vector<UnitResult> results(units.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::uint64_t> done{0};
  const std::uint64_t total = cfg.cases_per_class * cfg.classes.size() * cfg.scalars.size();
  std::mutex progress_mutex;
  std::exception_ptr failure;
  const auto worker = [&] {
    try {
      for (std::size_t i; (i = next.fetch_add(1)) < units.size();) {
        const auto& u = units[i];
        results[i] = cfg.scalars[u.scalar_index] == "float" ? run_unit<float>(cfg, u)
                                                            : run_unit<double>(cfg, u);
        const auto d = done.fetch_add(u.end - u.begin) + (u.end - u.begin);
        if (cfg.progress) {
          std::lock_guard lock(progress_mutex);
          cfg.progress(d, total);
        }
      }
    } catch (...) {
      std::lock_guard lock(progress_mutex);
      if (!failure) failure = std::current_exception();
      next = units.size();
    }
  };
  const unsigned threads = cfg.threads ? cfg.threads : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  // Merge in unit order: (scalar, class) groups are contiguous.
  CampaignResult out;
  std::map<std::tuple<std::size_t, std::size_t>, std::size_t> group_of;
  for (std::size_t i = 0; i < units.size(); ++i) {
    const auto key = std::make_tuple(units[i].scalar_index, units[i].class_index);
    auto& r = results[i];
    const auto found = group_of.find(key);
    if (found == group_of.end()) {
      group_of[key] = out.oracle.size();
      out.oracle.push_back(r.oracle);
      for (std::size_t k = 0; k < r.tallies.size(); ++k) {
        out.kernel_timings.push_back({r.tallies[k].kernel, r.tallies[k].scalar, r.tallies[k].cls,
                                      r.kernel_seconds[k], r.tallies[k].cases});
        out.tallies.push_back(std::move(r.tallies[k]));
      }
      continue;
    }
    const std::size_t g = found->second;
    auto& o = out.oracle[g];
    o.cases += r.oracle.cases;
    o.filter_decided += r.oracle.filter_decided;
    o.seconds += r.oracle.seconds;
    const std::size_t nk = r.tallies.size();
    for (std::size_t k = 0; k < nk; ++k) {
      out.tallies[g * nk + k].merge(r.tallies[k]);
      out.kernel_timings[g * nk + k].seconds += r.kernel_seconds[k];
      out.kernel_timings[g * nk + k].cases += r.tallies[k].cases;
    }
  }
  out.claims = evaluate_claims(out.tallies, cfg.kernels);
  out.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

namespace {
bool class_in(std::string_view classes, std::string_view cls) {
  if (classes == "*") return true;
  while (!classes.empty()) {
    const auto comma = classes.find(',');
    if (classes.substr(0, comma) == cls) return true;
    if (comma == std::string_view::npos) break;
    classes.remove_prefix(comma + 1);
  }
  return false;
}
}  // namespace

std::vector<ClaimResult> evaluate_claims(const std::vector<Tally>& tallies,
                                         const std::vector<const kernels::TriangleVariant*>& kernels) {
  std::vector<ClaimResult> out;
  for (const auto* v : kernels) {
    for (const char* scalar : {"float", "double"}) {
      for (const auto& claim : v->claims) {
        ClaimResult r{std::string(v->name), scalar, std::string(claim.name),
                      std::string(claim.statement), 0, 0, nullptr};
        bool any = false;
        for (const auto& t : tallies) {
          if (t.kernel != v->name || t.scalar != scalar || !class_in(claim.classes, t.cls)) continue;
          any = true;
          for (const auto& [bucket, counts] : t.by_bucket) {
            if (bucket < claim.min_margin_log2) continue;
            for (std::size_t o = 0; o < outcome_count; ++o) {
              r.tried += counts[o];
              if (artefact_of(static_cast<Outcome>(o)) & claim.forbidden) r.broken += counts[o];
            }
          }
          if (r.broken && r.counterexample.is_null()) {
            for (const auto& w : t.worst) {
              const auto outcome = w.record.at("outcome").get<std::string>();
              const int bucket = bucket_from_key(w.record.at("exact").at("margin_bucket").get<std::string>());
              for (std::size_t o = 0; o < outcome_count; ++o)
                if (outcome == outcome_names[o] &&
                    (artefact_of(static_cast<Outcome>(o)) & claim.forbidden) &&
                    bucket >= claim.min_margin_log2) {
                  r.counterexample = w.record;
                  break;
                }
              if (!r.counterexample.is_null()) break;
            }
          }
        }
        if (any) out.push_back(std::move(r));
      }
    }
  }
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
          {"fma_contraction", false},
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

nlohmann::json results_json(const CampaignConfig& cfg, const CampaignResult& r) {
  nlohmann::json j;
  j["schema_version"] = 1;
  j["seed"] = cfg.seed;
  j["cases_per_class"] = cfg.cases_per_class;
  j["first_case"] = cfg.first_case;
  j["environment"] = environment_json();
  nlohmann::json kernels_json = nlohmann::json::array();
  for (const auto* v : cfg.kernels) {
    nlohmann::json k = {{"name", v->name}, {"deliberately_wrong", v->deliberately_wrong()}};
    if (v->deliberately_wrong())
      k.update({{"imitates", v->imitates}, {"defect", v->defect}, {"breaks", v->breaks}});
    kernels_json.push_back(k);
  }
  j["kernels"] = kernels_json;
  j["classes"] = cfg.classes;
  j["scalars"] = cfg.scalars;
  nlohmann::json tallies = nlohmann::json::array();
  for (const auto& t : r.tallies) tallies.push_back(t.to_json());
  j["tallies"] = tallies;
  nlohmann::json oracle = nlohmann::json::array();
  for (const auto& o : r.oracle)
    oracle.push_back({{"family", "triangle"}, {"scalar", o.scalar}, {"class", o.cls},
                      {"cases", o.cases}, {"filter_decided", o.filter_decided},
                      {"exact_fallbacks", o.cases - o.filter_decided}});
  j["oracle"] = oracle;
  nlohmann::json claims = nlohmann::json::array();
  for (const auto& c : r.claims)
    claims.push_back({{"kernel", c.kernel}, {"scalar", c.scalar}, {"claim", c.claim},
                      {"statement", c.statement}, {"held", c.broken == 0}, {"tried", c.tried},
                      {"broken", c.broken}, {"counterexample", c.counterexample}});
  j["claims"] = claims;
  // Timings vary run to run; everything above does not.
  nlohmann::json timings;
  timings["wall_seconds"] = r.wall_seconds;
  timings["threads"] = cfg.threads ? cfg.threads : std::thread::hardware_concurrency();
  nlohmann::json ot = nlohmann::json::array();
  for (const auto& o : r.oracle)
    ot.push_back({{"scalar", o.scalar}, {"class", o.cls},
                  {"ns_per_case", o.cases ? 1e9 * o.seconds / double(o.cases) : 0.0}});
  timings["oracle"] = ot;
  nlohmann::json kt = nlohmann::json::array();
  for (const auto& k : r.kernel_timings)
    kt.push_back({{"kernel", k.kernel}, {"scalar", k.scalar}, {"class", k.cls},
                  {"ns_per_case", k.cases ? 1e9 * k.seconds / double(k.cases) : 0.0}});
  timings["kernels"] = kt;
  j["timings"] = timings;
  return j;
}

}  // namespace rayrobust::verify
