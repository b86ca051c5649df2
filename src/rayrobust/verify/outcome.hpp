// Outcomes of one case for one kernel, and the order of their severity.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "rayrobust/kernels/claim.hpp"

namespace rayrobust::verify {

enum class Outcome : std::uint8_t {
  correct_hit,
  correct_miss,
  false_hit,
  false_miss,
  boundary,      // the exact answer is on the boundary: either answer is accepted
  nonfinite,     // a hit with NaN or infinite t or barycentrics, from finite input
  leak,          // a mesh case: the ray meets the mesh's interior, the kernel hits nothing
  wrong_root,    // a hit at the wrong intersection (e.g. the far side of a sphere)
  self_hit,      // a secondary ray: the nearest hit reported is the surface it left
  lost_contact,  // a secondary ray: a genuine hit on nearby geometry not reported
  // An iterative kernel gave up (its iteration or box budget ran out) where the exact
  // answer is a hit: a false miss the kernel knows of (the bezier family's Newton).
  no_convergence,
};

inline constexpr std::size_t outcome_count = 11;
inline constexpr std::array<std::string_view, outcome_count> outcome_names = {
    "correct_hit", "correct_miss", "false_hit", "false_miss",   "boundary",      "nonfinite",
    "leak",        "wrong_root",   "self_hit",  "lost_contact", "no_convergence"};

constexpr std::string_view to_string(Outcome o) {
  return outcome_names[static_cast<std::size_t>(o)];
}

// The claim artefact an outcome counts as (0 for accepted outcomes).
constexpr unsigned artefact_of(Outcome o) {
  switch (o) {
    case Outcome::false_hit: return kernels::false_hit;
    case Outcome::false_miss: return kernels::false_miss;
    case Outcome::nonfinite: return kernels::nonfinite;
    case Outcome::leak: return kernels::leak;
    case Outcome::wrong_root: return kernels::wrong_root;
    case Outcome::self_hit: return kernels::self_hit;
    case Outcome::lost_contact: return kernels::lost_contact;
    case Outcome::no_convergence: return kernels::no_convergence;
    default: return 0;
  }
}

// Severity rank for keeping the worst cases: higher is worse.
constexpr int severity_rank(Outcome o) {
  switch (o) {
    case Outcome::nonfinite: return 4;
    case Outcome::leak: return 3;
    case Outcome::false_hit:
    case Outcome::false_miss:
    case Outcome::wrong_root:
    case Outcome::self_hit:
    case Outcome::lost_contact:
    case Outcome::no_convergence: return 2;
    case Outcome::correct_hit: return 1;  // ranked by t error
    default: return 0;
  }
}
// The rank of a case that breaks a claim counted case by case (an accuracy bound passed,
// t_positive, grid_boundaries, tolerance_widens): above every outcome, so that a tally's
// kept worst cases hold a counterexample for each broken claim, however many false misses
// (say) it also has.
inline constexpr int claim_breach_rank = severity_rank(Outcome::nonfinite) + 1;

using OutcomeCounts = std::array<std::uint64_t, outcome_count>;

// What the checker says of one case for one kernel.
inline constexpr std::uint64_t no_param_error = UINT64_MAX;

struct CaseResult {
  Outcome outcome = Outcome::correct_miss;
  std::uint64_t ulp_error = 0;  // for correct hits
  // For correct hits of families whose answers carry surface parameters (the triangle's
  // barycentrics): their error against the exact ones correctly rounded, in ULPs of
  // max(|exact|, 2^-10), the largest over the parameters; no_param_error where not measured.
  std::uint64_t param_error = no_param_error;
};

}  // namespace rayrobust::verify
