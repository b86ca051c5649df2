// The one implementation of Family, over a family's traits:
//   Traits::name, Traits::classes, Traits::variants, Traits::wrong_variants
//   (the FMA twins of Traits::variants come from fma::twins, fma/fma_twins.hpp)
//   Traits::Case<T>, Traits::Truth, Traits::Answer<T>
//   Traits::generate<T>(seed, cls, index) -> Case<T>
//   Traits::run<T>(variant, case) -> Answer<T>
//   judge(case, exact_strings) -> Truth and classify(truth, answer) -> CaseResult, free
//   functions found by argument-dependent lookup (Truth has margin_bucket and
//   filter_decided); a family whose judge needs more declares Traits::judge instead.
//   Traits::case_to_json<T>(case, origin), Traits::case_from_json(json) -> variant of cases
//   Traits::truth_json<T>(truth), Traits::answer_json<T>(answer)
//   Traits::describe<T>(case, truth, out): the exact answer, in words, for replay
#pragma once

#include <chrono>
#include <ostream>
#include <variant>

#include "rayrobust/fma/fma_twins.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family.hpp"
#include "rayrobust/verify/outcome.hpp"
#include "rayrobust/verify/strata.hpp"

namespace rayrobust::verify {

template <class Traits>
class FamilyImpl final : public Family {
 public:
  std::string_view name() const override { return Traits::name; }
  std::span<const std::string_view> classes() const override { return Traits::classes; }

  std::vector<kernels::VariantInfo> variants() const override {
    std::vector<kernels::VariantInfo> out;
    for (const auto& v : Traits::variants) out.push_back(v.info());
    if (fma::available())
      for (const auto& v : fma_variants) out.push_back(v.info());
    for (const auto& v : Traits::wrong_variants) out.push_back(v.info());
    return out;
  }

  UnitResult run_unit(std::uint64_t seed, const std::string& scalar, const std::string& cls,
                      std::uint64_t begin, std::uint64_t end, const std::vector<std::string>& names,
                      const std::vector<policy::Kind>& kinds,
                      std::uint64_t policy_cases) const override {
    const auto points = policies(cls, scalar, kinds);
    if constexpr (has_secondary) {
      if (cls == "secondary") return Traits::run_secondary(seed, scalar, begin, end, names, points);
    }
    return scalar == "float" ? run<float>(seed, cls, begin, end, names, points, policy_cases)
                             : run<double>(seed, cls, begin, end, names, points, policy_cases);
  }

  std::vector<policy::Policy> policies(const std::string& cls, const std::string& scalar,
                                       const std::vector<policy::Kind>& kinds) const override {
    std::vector<policy::Kind> applicable;
    for (const auto k : kinds) {
      if constexpr (requires { Traits::policy_applies(k, cls); }) {
        if (Traits::policy_applies(k, cls)) applicable.push_back(k);
      }
    }
    return policy::sweep(applicable, scalar == "float");
  }

  nlohmann::json case_json(std::uint64_t seed, const std::string& cls, std::uint64_t index,
                           const std::string& scalar) const override {
    if constexpr (has_secondary) {
      if (cls == "secondary") return Traits::secondary_case_json(seed, index, scalar);
    }
    if (scalar == "float")
      return Traits::case_to_json(Traits::template generate<float>(seed, cls, index), {seed, cls, index});
    return Traits::case_to_json(Traits::template generate<double>(seed, cls, index), {seed, cls, index});
  }

  void replay(const nlohmann::json& file, std::ostream& out) const override {
    if constexpr (has_secondary) {
      if (Traits::is_secondary_case(file)) return Traits::replay_secondary(file, out);
    }
    std::visit([&](const auto& c) { replay_case(c, out); }, Traits::case_from_json(file));
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr bool has_secondary = requires { Traits::secondary; };

  static const auto* bounded_variant(std::string_view name) {
    if constexpr (requires { Traits::bounded_variants; }) {
      for (const auto& v : Traits::bounded_variants)
        if (v.name == name) return &v;
      return static_cast<decltype(&Traits::bounded_variants[0])>(nullptr);
    } else {
      return static_cast<const void*>(nullptr);
    }
  }
  static constexpr auto& fma_variants = fma::twins<Traits::variants>;

  template <class C>
  static auto judge_case(const C& c, bool exact_strings) {
    if constexpr (requires { Traits::judge(c, exact_strings); }) {
      return Traits::judge(c, exact_strings);
    } else {
      return judge(c, exact_strings);
    }
  }

  static const auto* variant(std::string_view name) {
    for (const auto& v : Traits::variants)
      if (v.name == name) return &v;
    if (fma::available())
      for (const auto& v : fma_variants)
        if (v.name == name) return &v;
    for (const auto& v : Traits::wrong_variants)
      if (v.name == name) return &v;
    return static_cast<decltype(&Traits::variants[0])>(nullptr);
  }

  template <class T>
  static UnitResult run(std::uint64_t seed, const std::string& cls, std::uint64_t begin,
                        std::uint64_t end, const std::vector<std::string>& names,
                        const std::vector<policy::Policy>& points, std::uint64_t policy_cases) {
    const std::size_t n = end - begin;
    UnitResult r;
    r.oracle = {std::string(Traits::name), std::string(fp::scalar_name<T>), cls, n, 0, 0};
    std::vector<typename Traits::template Case<T>> cases(n);
    for (std::size_t i = 0; i < n; ++i) cases[i] = Traits::template generate<T>(seed, cls, begin + i);

    std::vector<typename Traits::Truth> truths(n);
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < n; ++i) truths[i] = judge_case(cases[i], false);
    r.oracle.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    for (const auto& t : truths) r.oracle.filter_decided += t.filter_decided;

    std::vector<typename Traits::template Answer<T>> answers(n);
    for (const auto& name : names) {
      const auto* v = variant(name);
      const auto k0 = Clock::now();
      for (std::size_t i = 0; i < n; ++i) answers[i] = Traits::run(*v, cases[i]);
      r.kernel_seconds.push_back(std::chrono::duration<double>(Clock::now() - k0).count());

      Tally tally;
      tally.kernel = name;
      tally.scalar = fp::scalar_name<T>;
      tally.cls = cls;
      for (std::size_t i = 0; i < n; ++i) {
        const auto res = classify(truths[i], answers[i]);
        tally.add(res.outcome, truths[i].margin_bucket, res.ulp_error, stratum_of(cls, begin + i));
        const int rank = severity_rank(res.outcome);
        if (rank == 0 || (rank == 1 && res.ulp_error == 0)) continue;
        const std::int64_t subkey = rank == 1 ? static_cast<std::int64_t>(res.ulp_error >> 1)
                                              : static_cast<std::int64_t>(truths[i].margin_bucket);
        const std::uint64_t index = begin + i;
        tally.offer(rank, subkey, index, [&] {
          return nlohmann::json{
              {"outcome", to_string(res.outcome)},
              {"ulp_error", res.ulp_error},
              {"kernel", name},
              {"input", Traits::case_to_json(cases[i], {seed, cls, index})},
              {"kernel_answer", Traits::answer_json(answers[i])},
              {"exact", Traits::template truth_json<T>(truths[i])},
              {"replay", "rayrobust replay --family " + std::string(Traits::name) + " --seed " +
                             std::to_string(seed) + " --class " + cls + " --index " +
                             std::to_string(index) + " --scalar " + fp::scalar_name<T>}};
        });
      }
      r.tallies.push_back(std::move(tally));
    }
    // Policy sweeps: the same cases and truths, the first policy_cases of the class.
    if constexpr (requires { Traits::bounded_variants; }) {
      const std::size_t m = begin < policy_cases ? std::min(end, policy_cases) - begin : 0;
      for (const auto& name : names) {
        const auto* bv = bounded_variant(name);
        if (!bv) continue;  // every unit emits the same tallies, empty or not: they merge by position
        for (const auto& p : points) {
          Tally tally;
          tally.kernel = name;
          tally.scalar = fp::scalar_name<T>;
          tally.cls = cls;
          tally.policy = std::string(policy::name(p.kind));
          tally.param = p.param;
          tally.worst_limit = 1;
          const auto k0 = Clock::now();
          for (std::size_t i = 0; i < m; ++i) {
            const auto a = Traits::run_bounded(*bv, cases[i], p);
            const auto res = classify(truths[i], a);
            tally.add(res.outcome, truths[i].margin_bucket, res.ulp_error, stratum_of(cls, begin + i));
            const int rank = severity_rank(res.outcome);
            if (rank < 2) continue;
            const std::uint64_t index = begin + i;
            tally.offer(rank, static_cast<std::int64_t>(truths[i].margin_bucket), index, [&] {
              return nlohmann::json{
                  {"outcome", to_string(res.outcome)},
                  {"kernel", name},
                  {"policy", policy::label(p)},
                  {"input", Traits::case_to_json(cases[i], {seed, cls, index})},
                  {"kernel_answer", Traits::answer_json(a)},
                  {"exact", Traits::template truth_json<T>(truths[i])},
                  {"replay", "rayrobust replay --family " + std::string(Traits::name) + " --seed " +
                                 std::to_string(seed) + " --class " + cls + " --index " +
                                 std::to_string(index) + " --scalar " + fp::scalar_name<T>}};
            });
          }
          r.kernel_seconds.push_back(std::chrono::duration<double>(Clock::now() - k0).count());
          r.tallies.push_back(std::move(tally));
        }
      }
    }
    return r;
  }

  template <class T>
  static void replay_case(const typename Traits::template Case<T>& c, std::ostream& out) {
    out << Traits::case_to_json(c, {}).dump() << "\n";
    const auto truth = judge_case(c, true);
    Traits::describe(c, truth, out);
    const auto show = [&](const auto& v) {
      const auto a = Traits::run(v, c);
      out << (v.deliberately_wrong() ? "  " : "") << v.name << ": " << Traits::answer_json(a).dump();
      if (truth.input_finite) {
        const auto r = classify(truth, a);
        out << "  -> " << to_string(r.outcome);
        if (r.outcome == Outcome::correct_hit) out << ", " << r.ulp_error << " ulp";
      }
      out << "\n";
    };
    for (const auto& v : Traits::variants) show(v);
    if (fma::available())
      for (const auto& v : fma_variants) show(v);
    for (const auto& v : Traits::wrong_variants) show(v);
  }
};

}  // namespace rayrobust::verify
