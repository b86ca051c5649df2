// Whether one judged case breaks a claim: the outcome is forbidden by the claim, the
// case's class is one the claim speaks of, and its margin is at least the claim's.
// Campaigns evaluate claims on tallies (campaign.cpp); fuzz targets, case by case,
// with this.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string_view>

#include "oracle/verdict.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::verify {

// Whether a claim's classes (kernels::Claim::classes: "cls", "family:cls" or "*") cover
// class `cls` of family `family` (a "family:cls" entry never covers a class whose family
// is not given).
constexpr bool claim_covers_class(std::string_view classes, std::string_view cls,
                                  std::string_view family = {}) {
  if (classes == "*") return true;
  while (!classes.empty()) {
    const auto comma = classes.find(',');
    const auto entry = classes.substr(0, comma);
    const auto colon = entry.find(':');
    if (colon == std::string_view::npos
            ? entry == cls
            : !family.empty() && entry.substr(0, colon) == family && entry.substr(colon + 1) == cls)
      return true;
    if (comma == std::string_view::npos) break;
    classes.remove_prefix(comma + 1);
  }
  return false;
}

constexpr bool breaks_claim(const kernels::Claim& claim, std::string_view cls, Outcome outcome,
                            int margin_bucket) {
  return (artefact_of(outcome) & claim.forbidden) && claim_covers_class(claim.classes, cls) &&
         margin_bucket >= claim.min_margin_log2;
}

// The contract claim t_positive (kernels/claim.hpp) on one answer: broken by a hit at
// t <= 0 (or NaN), unless it is a correct hit whose exact t, rounded to T, is 0.
template <class T>
constexpr bool breaks_t_positive(bool hit, T t, Outcome outcome, T exact_t) {
  return hit && !(t > T(0)) && !(outcome == Outcome::correct_hit && exact_t == T(0));
}
// The culling claim conservative (kernels/claim.hpp) on one answer: counted where the ray
// meets the closed primitive ahead (the exact answer a hit, or a boundary the kernels'
// convention hits: the truth's boundary_hit), broken there by a miss; nullopt elsewhere.
template <class Truth, class Answer>
std::optional<bool> conservative_verdict(const Truth& truth, const Answer& a, Outcome outcome) {
  using T = decltype(a.t);
  if (outcome == Outcome::boundary) {
    if (std::isnan(truth.template boundary_hit<T>())) return std::nullopt;
    return !a.hit;
  }
  if constexpr (requires { truth.verdict.decision; }) {
    if (truth.verdict.decision == oracle::Decision::hit) return !a.hit;
  }
  return std::nullopt;
}
// Whether `claims` state the claim counted as `counter` for class `cls`.
inline bool states_claim(std::span<const kernels::Claim> claims, std::string_view counter,
                         std::string_view cls, std::string_view family = {}) {
  for (const auto& c : claims)
    if (c.counter == counter && claim_covers_class(c.classes, cls, family)) return true;
  return false;
}
inline bool states_t_positive(std::span<const kernels::Claim> claims, std::string_view cls,
                              std::string_view family = {}) {
  return states_claim(claims, kernels::claims::t_positive.counter, cls, family);
}
// The t_min contract (policy::claims::tmin_respected) on one hit's t: the ray is
// {t > t_min}.
template <class T>
constexpr bool breaks_t_min(T t, T t_min) {
  return !(t > t_min);
}

// Where the policy claim tolerance_widens is checked: an edge tolerance of at least 2^14
// unit roundoffs of T, so that a ray eps / 2 inside the widened test is beyond the
// kernels' rounding (at the sines and distances the family's check asks for).
template <class T>
bool tolerance_claimed(double eps) {
  return eps >= std::ldexp(1.0, 14 - std::numeric_limits<T>::digits);
}

}  // namespace rayrobust::verify
