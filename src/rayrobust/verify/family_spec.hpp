// A family spec: everything the drivers (campaign and replay through FamilyImpl, the
// ULP maps, the fuzz target template, the report) need to know of one kernel family, as
// one public struct of types and static functions, checked by the concept below. Each
// family has one, in verify/families/<family>.hpp, and a line in cmake/Families.cmake
// (CONTRIBUTING.md walks through adding one).
//
// Required:
//   name, classes                      the family's name and its generated classes
//   Case<T>, Truth, Answer<T>          one case in T; the exact answer (computed once per
//                                      case, shared by every kernel); a kernel's answer
//   variants, wrong_variants           the kernel lists (kernels/<family>_variants.hpp)
//   generate<T>(seed, cls, index)      case `index` of class `cls`: a pure function
//   judge(case, exact_strings)         the oracle's truth (exact strings for replay)
//   run(variant, case)                 a variant's answer
//   classify(truth, answer)            the outcome and the t error
//   case_to_json(case, origin), case_from_json(json), answer_json(answer),
//   truth_json<T>(truth), describe(case, truth, out)
// Optional:
//   policy_applies(kind, cls), run_bounded(v, case, policy)
//                                      the epsilon policies that apply, and how
//   Surface                            the secondary-ray hook (verify/secondary/)
//   accuracy_checks_for<T>(variant)    the accuracy claims' measures of the kernel a
//                                      variant is (AccuracyHook below)
//   same_part(truth, answer)           whether a hit names the oracle's part of the surface
//                                      (exact_measure below)
#pragma once

#include <algorithm>
#include <array>
#include <concepts>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/variant.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/oracle_stats.hpp"
#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::verify {

// An accuracy claim's measure of one correct hit (kernels::Claim::counter): its error and
// the kernel's derived bound on it, both in the claim's units; bound == no_bound where the
// case yields none (the hit is then not counted). Exceeded when error > bound.
inline constexpr std::uint64_t no_bound = UINT64_MAX;
struct AccuracyMeasure {
  std::uint64_t error = 0, bound = no_bound;
};
// A spec's measure for the claim whose counter is `counter` (null: the kernel has no
// derived bound for it).
template <class Case, class Truth, class Answer>
struct AccuracyHook {
  std::string_view counter;
  AccuracyMeasure (*measure)(const Case&, const Truth&, const Answer&, const CaseResult&) = nullptr;
};

// The measure of the claims whose bound is exactness (kernels::claims::grid_values), the
// same in every family: a correct hit's t error and, where the family measures them, its
// surface parameters' error, against a bound of 0 ULPs; and, where the family's answers
// name the part of the surface hit (a polyhedron's face, a cylinder's side or cap), the
// oracle's part, which the spec's same_part(truth, answer) compares (a wrong part counts
// as an error of 1).
template <class Case, class Truth, class Answer>
AccuracyMeasure exact_measure(const Case&, const Truth& truth, const Answer& a,
                              const CaseResult& r) {
  std::uint64_t error =
      r.param_error == no_param_error ? r.ulp_error : std::max(r.ulp_error, r.param_error);
  if constexpr (requires { Truth::Spec::same_part(truth, a); }) {
    if (!Truth::Spec::same_part(truth, a)) error = std::max<std::uint64_t>(error, 1);
  }
  return {error, 0};
}

template <class S, class T>
concept FamilySpecIn = requires(const typename S::template Case<T>& c,
                                const typename S::template Answer<T>& a,
                                const typename S::Truth& truth, const nlohmann::json& j,
                                std::ostream& out) {
  {
    S::template generate<T>(std::uint64_t{}, std::string{}, std::uint64_t{})
    } -> std::same_as<typename S::template Case<T>>;
  { S::judge(c, bool{}) } -> std::same_as<typename S::Truth>;
  { S::run(S::variants[0], c) } -> std::same_as<typename S::template Answer<T>>;
  { S::classify(truth, a) } -> std::same_as<CaseResult>;
  { S::case_to_json(c, CaseOrigin{}) } -> std::same_as<nlohmann::json>;
  { S::answer_json(a) } -> std::same_as<nlohmann::json>;
  { S::template truth_json<T>(truth) } -> std::same_as<nlohmann::json>;
  S::describe(c, truth, out);
};

template <class S>
concept FamilySpec = requires(const nlohmann::json& j) {
  { S::name } -> std::convertible_to<std::string_view>;
  { S::classes[0] } -> std::convertible_to<std::string_view>;
  { S::variants[0].info() } -> std::same_as<kernels::VariantInfo>;
  { S::wrong_variants[0].info() } -> std::same_as<kernels::VariantInfo>;
  {
    S::case_from_json(j)
    } -> std::same_as<
        std::variant<typename S::template Case<float>, typename S::template Case<double>>>;
  // The truth's scale-free margin bucket and the stages of the oracle that settled it.
  requires std::same_as<decltype(std::declval<typename S::Truth>().margin_bucket), int>;
  requires std::same_as<decltype(std::declval<typename S::Truth>().stages), CaseStages>;
  requires std::same_as<decltype(std::declval<typename S::Truth>().input_finite), bool>;
}
&&FamilySpecIn<S, float>&& FamilySpecIn<S, double>;

}  // namespace rayrobust::verify

namespace rayrobust::verify {

// A family's generated classes, then `secondary`: the rays spawned from its kernels'
// hit points (verify/secondary/), which have a driver of their own.
template <auto& generated>
inline constexpr auto with_secondary = []<std::size_t... I>(std::index_sequence<I...>) {
  return std::array<std::string_view, sizeof...(I) + 1>{generated[I]..., "secondary"};
}
(std::make_index_sequence<std::size(generated)>{});

// The classes a family's generator draws: `generated_classes` where the spec adds
// classes with drivers of their own (secondary), else all its classes.
template <class S>
constexpr auto& generated_classes() {
  if constexpr (requires { S::generated_classes; }) {
    return S::generated_classes;
  } else {
    return S::classes;
  }
}

// The free forms the drivers and tests call, found from the case's or the truth's Spec.
template <class Case>
auto judge(const Case& c, bool exact_strings = false)
    -> decltype(Case::Spec::judge(c, exact_strings)) {
  return Case::Spec::judge(c, exact_strings);
}
template <class Truth, class Answer>
auto classify(const Truth& truth, const Answer& a) -> decltype(Truth::Spec::classify(truth, a)) {
  return Truth::Spec::classify(truth, a);
}
template <class Case>
auto case_to_json(const Case& c, const CaseOrigin& origin)
    -> decltype(Case::Spec::case_to_json(c, origin)) {
  return Case::Spec::case_to_json(c, origin);
}

}  // namespace rayrobust::verify
