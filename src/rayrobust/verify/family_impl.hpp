// The one implementation of Family, over a family spec (family_spec.hpp): the campaign's
// units (generate, judge once, run every variant, classify, tally, keep the worst cases,
// then the policy sweeps on the same cases), case files and replay. The FMA twins of the
// spec's variants come from fma::twins (fma/fma_twins.hpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <stdexcept>
#include <variant>
#include <vector>

#include "rayrobust/fma/fma_twins.hpp"
#include "rayrobust/kernels/extra_variants.hpp"
#include "rayrobust/policy/apply.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/claim_check.hpp"
#include "rayrobust/verify/family.hpp"
#include "rayrobust/verify/family_spec.hpp"
#include "rayrobust/verify/outcome.hpp"
#include "rayrobust/verify/progress.hpp"
#include "rayrobust/verify/secondary/secondary.hpp"
#include "rayrobust/verify/strata.hpp"

namespace rayrobust::verify {

template <FamilySpec Spec>
class FamilyImpl final : public Family {
  using VariantT = std::remove_cvref_t<decltype(Spec::variants[0])>;

 public:
  // Correct variants, their FMA twins where they may run, the deliberately wrong ones, then
  // the variants added at run time under this family's name (kernels::extra_variants): a
  // list of values, so that variants from elsewhere join the same drivers.
  FamilyImpl() {
    entries_.assign(std::begin(Spec::variants), std::end(Spec::variants));
    if (fma::available()) entries_.insert(entries_.end(), fma_variants.begin(), fma_variants.end());
    entries_.insert(entries_.end(), std::begin(Spec::wrong_variants),
                    std::end(Spec::wrong_variants));
    sync();
  }

  std::string_view name() const override { return Spec::name; }
  std::span<const std::string_view> classes() const override { return Spec::classes; }

  std::vector<kernels::VariantInfo> variants() const override {
    std::vector<kernels::VariantInfo> out;
    sync();
    for (const auto& v : entries_) out.push_back(v.info());
    return out;
  }

  UnitResult run_unit(std::uint64_t seed, const std::string& scalar, const std::string& cls,
                      std::uint64_t begin, std::uint64_t end, const std::vector<std::string>& names,
                      const std::vector<policy::Kind>& kinds,
                      std::uint64_t policy_cases) const override {
    const auto points = policies(cls, scalar, kinds);
    if constexpr (has_secondary) {
      if (cls == "secondary") {
        // Rays are spawned from the variants that have bounded forms (a policy's t_min);
        // the deliberately wrong ones have none.
        std::vector<std::string> spawning;
        for (const auto& n : names)
          if (bounded_variant(n)) spawning.push_back(n);
        return secondary::run_unit<typename Spec::Surface>(seed, scalar, begin, end, spawning,
                                                           points);
      }
    }
    return scalar == "float" ? run<float>(seed, cls, begin, end, names, points, policy_cases)
                             : run<double>(seed, cls, begin, end, names, points, policy_cases);
  }

  std::vector<policy::Policy> policies(const std::string& cls, const std::string& scalar,
                                       const std::vector<policy::Kind>& kinds) const override {
    std::vector<policy::Kind> applicable;
    for (const auto k : kinds) {
      if constexpr (requires { Spec::policy_applies(k, cls); }) {
        if (Spec::policy_applies(k, cls)) applicable.push_back(k);
      }
    }
    return policy::sweep(applicable, scalar == "float");
  }

  nlohmann::json case_json(std::uint64_t seed, const std::string& cls, std::uint64_t index,
                           const std::string& scalar) const override {
    if constexpr (has_secondary) {
      if (cls == "secondary")
        return secondary::case_json<typename Spec::Surface>(seed, index, scalar);
    }
    const CaseOrigin o{seed, cls, index};
    if (scalar == "float")
      return Spec::case_to_json(Spec::template generate<float>(seed, cls, index), o);
    return Spec::case_to_json(Spec::template generate<double>(seed, cls, index), o);
  }

  CaseHistograms case_histograms(std::uint64_t seed, const std::string& scalar,
                                 const std::string& cls, std::uint64_t cases) const override {
    return scalar == "float" ? histograms<float>(seed, cls, cases)
                             : histograms<double>(seed, cls, cases);
  }

  std::uint64_t default_cases() const override {
    if constexpr (requires { Spec::default_cases; }) {
      return Spec::default_cases;
    } else {
      return 0;
    }
  }
  const secondary::Counters* secondary_counters() const override {
    if constexpr (has_secondary) {
      return &Spec::Surface::counters;
    } else {
      return nullptr;
    }
  }

  void replay(const nlohmann::json& file, std::ostream& out) const override {
    const bool says_secondary = file.is_object() && file.contains("class") &&
                                file["class"].is_string() && file["class"] == "secondary";
    if constexpr (has_secondary) {
      if (secondary::is_case<typename Spec::Surface>(file) || says_secondary)
        return secondary::replay<typename Spec::Surface>(file, out);
    }
    if (says_secondary)
      throw CaseFormatError(std::string("the family ") + std::string(Spec::name) +
                            " has no secondary class");
    // The case printed is the case run, with where it came from (seed, class, index).
    const CaseOrigin origin = case_header(file).origin;
    std::visit([&](const auto& c) { replay_case(c, origin, out); }, Spec::case_from_json(file));
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr bool has_secondary = requires { typename Spec::Surface; };
  static constexpr auto& fma_variants = fma::twins<Spec::variants>;

  mutable std::vector<VariantT> entries_;
  mutable std::size_t extras_seen_ = 0;

  // Takes in the variants added at run time since (a user's kernel given to a judge after the
  // families were made, rayrobust/judge.hpp). Not while a campaign runs: variants are added
  // before, and from one thread.
  void sync() const {
    const auto& extra = kernels::extra_variants<VariantT>();
    for (; extras_seen_ < extra.size(); ++extras_seen_)
      if (extra[extras_seen_].info().family() == Spec::name)
        entries_.push_back(extra[extras_seen_]);
  }

  const VariantT* variant(std::string_view name) const {
    sync();
    for (const auto& v : entries_)
      if (v.name == name) return &v;
    return nullptr;
  }
  // The named variant if it has a bounded form (what policies run), else null.
  const VariantT* bounded_variant(std::string_view name) const {
    const auto* v = variant(name);
    return v && v->has_bounded() ? v : nullptr;
  }

  // A worst case kept whole: the case, both answers and its replay command (with the
  // plugin of a kernel that comes from one).
  template <class T, class Answer>
  static nlohmann::json worst_case_json(const typename Spec::template Case<T>& c,
                                        const typename Spec::Truth& truth, const Answer& a,
                                        const CaseOrigin& o, std::string_view plugin) {
    return {{"input", Spec::case_to_json(c, o)},
            {"kernel_answer", Spec::answer_json(a)},
            {"exact", Spec::template truth_json<T>(truth)},
            {"replay", replay_command(Spec::name, o, fp::scalar_name<T>, plugin)}};
  }

  template <class T>
  static CaseHistograms histograms(std::uint64_t seed, const std::string& cls,
                                   std::uint64_t cases) {
    CaseHistograms h;
    for (std::uint64_t i = 0; i < cases; ++i) {
      const auto c = Spec::template generate<T>(seed, cls, i);
      ++h.cases;
      const auto& d = c.ray.direction;
      const T longest = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
      if (longest > T(0) && std::isfinite(longest)) {
        ++h.direction_log2[std::ilogb(longest)];
      } else {
        ++h.zero_directions;
      }
      const auto truth = Spec::judge(c, false);
      const double t = truth.template t<T>();
      if (truth.input_finite && std::isfinite(t) && t > 0) {
        ++h.with_t;
        ++h.t_log2[std::ilogb(t)];
      }
    }
    return h;
  }

  // A variant's accuracy claims (kernels::Claim::counter) on class `cls`, each with the
  // kernel's derived bound (Spec::accuracy_checks_for: the measure of an answer, its error
  // and bound in the claim's units), resolved once per tally; the counts go into the
  // tally's counters once, after its cases.
  template <class T>
  struct AccuracyChecks {
    using Hook = AccuracyHook<typename Spec::template Case<T>, typename Spec::Truth,
                              typename Spec::template Answer<T>>;
    struct Check {
      const kernels::Claim* claim;
      Hook hook;
      std::uint64_t checked = 0, exceeded = 0;
    };
    static constexpr std::size_t most = 4;
    std::array<Check, most> checks{};
    std::size_t count = 0;
    // The measures of the last case checked, for its worst-case record.
    std::array<AccuracyMeasure, most> last{};
    bool past_bound = false;

    template <class Variant>
    AccuracyChecks(const Variant& v, const std::string& cls) {
      if constexpr (requires { Spec::template accuracy_checks_for<T>(v); }) {
        for (const Hook& h : Spec::template accuracy_checks_for<T>(v)) {
          if (!h.measure) continue;
          for (const auto& c : v.claims) {
            if (c.counter != h.counter || !claim_covers_class(c.classes, cls, Spec::name)) continue;
            if (count == most)
              throw std::logic_error("more accuracy claims than AccuracyChecks::most");
            checks[count++] = {&c, h};
          }
        }
      }
      // Exactness is measured alike in every family.
      for (const auto& c : v.claims) {
        if (c.counter != kernels::claims::grid_values.counter ||
            !claim_covers_class(c.classes, cls, Spec::name))
          continue;
        if (count == most) throw std::logic_error("more accuracy claims than AccuracyChecks::most");
        checks[count++] = {
            &c,
            Hook{c.counter, &exact_measure<typename Spec::template Case<T>, typename Spec::Truth,
                                           typename Spec::template Answer<T>>}};
      }
    }
    // Measures a correct hit at each claim's margin; past_bound says whether one exceeds.
    void check(const typename Spec::template Case<T>& c, const typename Spec::Truth& truth,
               const typename Spec::template Answer<T>& a, const CaseResult& res) {
      past_bound = false;
      for (std::size_t i = 0; i < count; ++i) {
        last[i] = {};
        auto& k = checks[i];
        if (res.outcome != Outcome::correct_hit || truth.margin_bucket < k.claim->min_margin_log2)
          continue;
        last[i] = k.hook.measure(c, truth, a, res);
        if (last[i].bound == no_bound) continue;
        ++k.checked;
        const bool over = last[i].error > last[i].bound;
        k.exceeded += over;
        past_bound = past_bound || over;
      }
    }
    // The last case's measures in its record: <counter>_error and <counter>_bound.
    void annotate(nlohmann::json& j) const {
      for (std::size_t i = 0; i < count; ++i) {
        if (last[i].bound == no_bound) continue;
        const std::string key(checks[i].claim->counter);
        j[key + "_error"] = last[i].error;
        j[key + "_bound"] = last[i].bound;
      }
    }
    void record(Tally& tally) const {
      for (std::size_t i = 0; i < count; ++i)
        tally.count_claim(checks[i].claim->counter, checks[i].checked, checks[i].exceeded);
    }
  };

  // A claim checked case by case on what the kernel answered, whatever the outcome
  // (t_positive, grid_boundaries; kernels/claim.hpp), for a variant that states it for
  // class `cls`: each case's verdict is none (not a case the claim speaks of), or whether
  // the answer breaks it. With `measure_all`, the counters are kept for every variant and
  // class (a measure), and only a stated claim is broken.
  struct CaseClaim {
    const kernels::Claim& claim;
    bool stated = false, measured = false;
    std::uint64_t checked = 0, exceeded = 0;
    template <class Variant>
    CaseClaim(const kernels::Claim& c, const Variant& v, const std::string& cls,
              bool measure_all = false)
        : claim(c),
          stated(states_claim(v.claims, c.counter, cls, Spec::name)),
          measured(stated || measure_all) {}
    // Counts one verdict; whether the answer breaks the claim.
    bool check(std::optional<bool> breaks) {
      if (!measured || !breaks) return false;
      ++checked;
      exceeded += *breaks;
      return stated && *breaks;
    }
    // A broken case's record names the claim: <counter>_error 1 against _bound 0.
    void annotate(nlohmann::json& j) const {
      j[std::string(claim.counter) + "_error"] = 1;
      j[std::string(claim.counter) + "_bound"] = 0;
    }
    void record(Tally& tally) const { tally.count_claim(claim.counter, checked, exceeded); }
  };
  static constexpr bool measures_culling() {
    if constexpr (requires { Spec::measures_culling; }) {
      return Spec::measures_culling;
    } else {
      return false;
    }
  }
  // t_positive: every hit's t > 0, whatever the exact answer (verify::breaks_t_positive).
  template <class Answer>
  static std::optional<bool> t_positive_verdict(const Answer& a, const typename Spec::Truth& truth,
                                                const CaseResult& res) {
    using T = decltype(a.t);
    if (!a.hit) return std::nullopt;
    return breaks_t_positive(a.hit, a.t, res.outcome, truth.template t<T>());
  }
  // grid_boundaries: where the exact answer is a boundary that the kernels' convention hits
  // (the truth's boundary_hit), the kernel hits it at that exact t.
  template <class Answer>
  static std::optional<bool> convention_verdict(const Answer& a, const typename Spec::Truth& truth,
                                                const CaseResult& res) {
    using T = decltype(a.t);
    if (res.outcome != Outcome::boundary) return std::nullopt;
    const T want = truth.template boundary_hit<T>();
    if (std::isnan(want)) return std::nullopt;
    return !(a.hit && a.t == want);
  }

  template <class T>
  static Tally new_tally(const std::string& name, const std::string& cls) {
    Tally tally;
    tally.kernel = name;
    tally.scalar = fp::scalar_name<T>;
    tally.cls = cls;
    return tally;
  }

  template <class T>
  UnitResult run(std::uint64_t seed, const std::string& cls, std::uint64_t begin, std::uint64_t end,
                 const std::vector<std::string>& names, const std::vector<policy::Policy>& points,
                 std::uint64_t policy_cases) const {
    const std::size_t n = end - begin;
    UnitResult r;
    r.oracle.family = Spec::name;
    r.oracle.scalar = fp::scalar_name<T>;
    r.oracle.cls = cls;
    std::vector<typename Spec::template Case<T>> cases(n);
    for (std::size_t i = 0; i < n; ++i) cases[i] = Spec::template generate<T>(seed, cls, begin + i);

    // Each case's oracle call timed by the stage that settled it: one clock reading per
    // call, the run's CPU time shared out in proportion (OracleStats::add_time).
    std::vector<typename Spec::Truth> truths(n);
    std::array<double, stage_count> wall{};
    const double cpu0 = thread_cpu_seconds();
    auto before = Clock::now();
    for (std::size_t i = 0; i < n; ++i) {
      truths[i] = Spec::judge(cases[i], false);
      const auto after = Clock::now();
      const double call = std::chrono::duration<double>(after - before).count();
      wall[stage_index(truths[i].stages.settled)] += call;
      r.oracle.add_call(call);
      before = after;
      r.oracle.count(truths[i].stages);
    }
    r.oracle.add_time(thread_cpu_seconds() - cpu0, wall);

    std::vector<typename Spec::template Answer<T>> answers(n);
    for (const auto& name : names) {
      const auto* v = variant(name);
      const auto k0 = Clock::now();
      // A case on which the kernel failed (verify/progress.hpp) goes into the tally's crashes;
      // one it does not take (a plugin's RAYROBUST_UNSUPPORTED), into none of its outcomes,
      // counted as "unsupported".
      std::map<std::size_t, std::string> failed;
      std::set<std::size_t> unsupported;
      for (std::size_t i = 0; i < n; ++i) {
        progress::at_case(begin + i);
        try {
          answers[i] = Spec::run(*v, cases[i]);
        } catch (const progress::Unsupported&) {
          unsupported.insert(i);
        } catch (const progress::KernelFailure& e) {
          failed[i] = e.what();
        }
      }
      r.kernel_seconds.push_back(std::chrono::duration<double>(Clock::now() - k0).count());

      auto tally = new_tally<T>(name, cls);
      AccuracyChecks<T> accuracy(*v, cls);
      CaseClaim contract(kernels::claims::t_positive, *v, cls);
      CaseClaim convention(kernels::claims::grid_boundaries, *v, cls);
      // A bounding-volume family (Spec::measures_culling) counts conservative's cases for
      // every kernel and class (conservative.checked / .exceeded: the rays that meet the
      // closed primitive ahead, those of them missed), a measure where it is not claimed.
      CaseClaim culling(kernels::claims::conservative, *v, cls, measures_culling());
      for (const auto& [i, failure] : failed)
        tally.crash(begin + i, crash_json(Spec::name, {seed, cls, begin + i}, fp::scalar_name<T>,
                                          v->plugin, failure));
      if (!unsupported.empty()) tally.counters["unsupported"] += unsupported.size();
      for (std::size_t i = 0; i < n; ++i) {
        if (!failed.empty() && failed.count(i)) continue;
        if (!unsupported.empty() && unsupported.count(i)) continue;
        auto res = Spec::classify(truths[i], answers[i]);
        if (!v->reports_parameters) res.param_error = no_param_error;  // not the kernel's
        tally.add(res.outcome, truths[i].margin_bucket, res.ulp_error, stratum_of(cls, begin + i),
                  res.param_error);
        accuracy.check(cases[i], truths[i], answers[i], res);
        // An iterative family's kernels report their work (Newton steps, subdivision depth):
        // its distribution, as counters work.<n>.
        if constexpr (requires { Spec::work(answers[i]); })
          ++tally.counters["work." + std::to_string(Spec::work(answers[i]))];
        const bool behind = contract.check(t_positive_verdict(answers[i], truths[i], res));
        const bool unconventional =
            convention.check(convention_verdict(answers[i], truths[i], res));
        const bool lost = culling.check(conservative_verdict(truths[i], answers[i], res.outcome));
        // A case that breaks a claim counted here (a hit past an accuracy bound, outside
        // (0, inf) whatever its outcome, or against the boundary convention) ranks above
        // every outcome, so the claim's counterexample is kept; among them the largest t
        // errors first.
        const bool breach = accuracy.past_bound || behind || unconventional || lost;
        const int rank = breach ? claim_breach_rank : severity_rank(res.outcome);
        if (rank == 0 || (rank == 1 && res.ulp_error == 0)) continue;
        const std::int64_t subkey = rank == 1 || breach
                                        ? static_cast<std::int64_t>(res.ulp_error >> 1)
                                        : static_cast<std::int64_t>(truths[i].margin_bucket);
        const CaseOrigin o{seed, cls, begin + i};
        tally.offer(rank, subkey, o.index, [&] {
          auto j = worst_case_json<T>(cases[i], truths[i], answers[i], o, v->plugin);
          j["outcome"] = to_string(res.outcome);
          j["ulp_error"] = res.ulp_error;
          if (res.param_error != no_param_error) j["param_error"] = res.param_error;
          accuracy.annotate(j);
          if (behind) contract.annotate(j);
          if (unconventional) convention.annotate(j);
          if (lost) culling.annotate(j);
          j["kernel"] = name;
          return j;
        });
      }
      accuracy.record(tally);
      contract.record(tally);
      convention.record(tally);
      culling.record(tally);
      r.tallies.push_back(std::move(tally));
    }
    if constexpr (VariantT::boundable)
      run_policies<T>(seed, cls, begin, end, names, points, policy_cases, cases, truths, r);
    return r;
  }

  // Policy sweeps: the same cases and truths, the first policy_cases of the class.
  template <class T>
  void run_policies(std::uint64_t seed, const std::string& cls, std::uint64_t begin,
                    std::uint64_t end, const std::vector<std::string>& names,
                    const std::vector<policy::Policy>& points, std::uint64_t policy_cases,
                    const std::vector<typename Spec::template Case<T>>& cases,
                    const std::vector<typename Spec::Truth>& truths, UnitResult& r) const {
    const std::size_t m = begin < policy_cases ? std::min(end, policy_cases) - begin : 0;
    // What an edge tolerance must add (policy::claims::tolerance_widens), where the family's
    // spec says which rays it must accept: per point and case, once for every kernel (the
    // cylinder's and the polyhedron's check runs the oracle), outside the kernels' timing.
    constexpr bool has_widening = requires {
      Spec::tolerance_requires_hit(cases[0], truths[0], 0.0);
    };
    // And what it must not add (policy::claims::tolerance_contained), where the spec says
    // which rays it must reject.
    constexpr bool has_containment = requires {
      Spec::tolerance_forbids_hit(cases[0], truths[0], 0.0);
    };
    std::vector<std::vector<char>> required(points.size()), forbidden(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto& p = points[k];
      if (p.kind != policy::Kind::edge_tolerance || !tolerance_claimed<T>(p.param)) continue;
      if constexpr (has_widening) {
        required[k].resize(m);
        for (std::size_t i = 0; i < m; ++i)
          required[k][i] = Spec::tolerance_requires_hit(cases[i], truths[i], p.param);
      }
      if constexpr (has_containment) {
        forbidden[k].resize(m);
        for (std::size_t i = 0; i < m; ++i)
          forbidden[k][i] = Spec::tolerance_forbids_hit(cases[i], truths[i], p.param);
      }
    }
    for (const auto& name : names) {
      const auto* bv = bounded_variant(name);
      if (!bv) continue;  // every unit emits the same tallies, empty or not: they merge by position
      for (std::size_t k = 0; k < points.size(); ++k) {
        const auto& p = points[k];
        // A kernel that sees only the ray (a plugin's) is not asked to change its tests; it
        // skips those points in every unit alike.
        if (bv->t_min_only && policy::changes_kernel_tests(p.kind)) continue;
        const auto& must_hit = required[k];  // empty: the claim is not checked at this point
        const auto& must_miss = forbidden[k];
        auto tally = new_tally<T>(name, cls);
        tally.policy = std::string(policy::name(p.kind));
        tally.param = p.param;
        tally.worst_limit = 1;
        // The t_min contract (policy::claims::tmin_respected): no hit at t <= t_min.
        const bool has_t_min = policy::sets_t_min(p.kind);
        std::uint64_t t_min_checked = 0, t_min_violated = 0;
        std::uint64_t widen_checked = 0, widen_missed = 0, contain_checked = 0, contain_hit = 0;
        const auto k0 = Clock::now();
        for (std::size_t i = 0; i < m; ++i) {
          progress::at_case(begin + i);
          typename Spec::template Answer<T> a;
          try {
            a = Spec::run_bounded(*bv, cases[i], p);
          } catch (const progress::Unsupported&) {
            ++tally.counters["unsupported"];
            continue;
          } catch (const progress::KernelFailure& e) {
            tally.crash(begin + i, crash_json(Spec::name, {seed, cls, begin + i},
                                              fp::scalar_name<T>, bv->plugin, e.what()));
            continue;
          }
          const auto res = Spec::classify(truths[i], a);
          tally.add(res.outcome, truths[i].margin_bucket, res.ulp_error,
                    stratum_of(cls, begin + i));
          if (has_t_min && a.hit && !std::isnan(a.t)) {
            ++t_min_checked;
            t_min_violated += breaks_t_min(
                a.t, policy::bounds_for<T>(p, [&] { return Spec::magnitude(cases[i]); }).t_min);
          }
          const bool missed_required = !must_hit.empty() && must_hit[i] && !a.hit;
          widen_checked += !must_hit.empty() && must_hit[i];
          widen_missed += missed_required;
          const bool hit_forbidden = !must_miss.empty() && must_miss[i] && a.hit;
          contain_checked += !must_miss.empty() && must_miss[i];
          contain_hit += hit_forbidden;
          // A required hit missed, or a forbidden one made, ranks above every outcome, so the
          // claim's counterexample is kept.
          const int rank =
              missed_required || hit_forbidden ? claim_breach_rank : severity_rank(res.outcome);
          if (rank < 2) continue;
          const CaseOrigin o{seed, cls, begin + i};
          tally.offer(rank, static_cast<std::int64_t>(truths[i].margin_bucket), o.index, [&] {
            auto j = worst_case_json<T>(cases[i], truths[i], a, o, bv->plugin);
            j["outcome"] = to_string(res.outcome);
            j["kernel"] = name;
            j["policy"] = policy::label(p);
            if (missed_required) j[std::string(policy::claims::tolerance_widens.name)] = "missed";
            if (hit_forbidden) j[std::string(policy::claims::tolerance_contained.name)] = "hit";
            return j;
          });
        }
        r.kernel_seconds.push_back(std::chrono::duration<double>(Clock::now() - k0).count());
        tally.count_claim(policy::claims::tmin_respected.name, t_min_checked, t_min_violated);
        tally.count_claim(policy::claims::tolerance_widens.name, widen_checked, widen_missed);
        tally.count_claim(policy::claims::tolerance_contained.name, contain_checked, contain_hit);
        r.tallies.push_back(std::move(tally));
      }
    }
  }

  template <class T>
  void replay_case(const typename Spec::template Case<T>& c, const CaseOrigin& origin,
                   std::ostream& out) const {
    out << Spec::case_to_json(c, origin).dump() << "\n";
    const auto truth = Spec::judge(c, true);
    Spec::describe(c, truth, out);
    for (const auto& v : entries_) {
      if (!v.template kernel<T>()) continue;  // a plugin's kernel in the other scalar only
      typename Spec::template Answer<T> a;
      try {
        a = Spec::run(v, c);
      } catch (const progress::Unsupported& e) {
        out << (v.deliberately_wrong() ? "  " : "") << v.name << ": unsupported (" << e.what()
            << ")\n";
        continue;
      }
      out << (v.deliberately_wrong() ? "  " : "") << v.name << ": " << Spec::answer_json(a).dump();
      if (truth.input_finite) {
        const auto r = Spec::classify(truth, a);
        out << "  -> " << to_string(r.outcome);
        if (r.outcome == Outcome::correct_hit) out << ", " << r.ulp_error << " ulp";
      }
      out << "\n";
    }
  }
};

}  // namespace rayrobust::verify
