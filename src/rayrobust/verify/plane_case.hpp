// Ray-plane and line-plane cases (one case type for the `plane` and `line` families),
// their generators, and the checker.
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/plane_verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/plane.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/plane.hpp"
#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::verify {

// For the line family, `ray` is read as the whole line {origin + t direction : t real}.
template <fp::Scalar T>
struct PlaneCase {
  geom::Ray<T> ray;
  geom::Plane<T> plane;
};

inline constexpr std::string_view plane_classes[] = {
    "generic",         // origin a few sizes off the plane (never within a tenth of that of
                       // it), aimed near the plane's reference point; one in ten reversed
    "parallel_plane",  // sine 2^-60 .. 2^0 either side; exact strata: exactly parallel,
                       // and exactly parallel with the origin exactly in the plane
    "far_origin",      // the origin 10^1 .. 10^8 sizes from the plane's reference point
                       // (strata), aimed near it
    "extreme_scale",   // generic scaled by 2^-60 .. 2^60 (origin, direction and normal
                       // apart), and into the subnormals
};

// `family` ("plane" or "line") keys the counter-based generator: the two families draw
// different cases from one generator.
template <fp::Scalar T>
PlaneCase<T> generate_plane_case(std::string_view family, std::uint64_t seed, std::string_view cls,
                                 std::uint64_t index);

struct PlaneTruth {
  oracle::PlaneVerdict verdict;
  int margin_bucket = 0;
  bool filter_decided = false;
  bool input_finite = true;

  template <class T>
  T t() const {
    if constexpr (std::is_same_v<T, float>) {
      return verdict.t_float;
    } else {
      return verdict.t_double;
    }
  }
};

template <fp::Scalar T>
PlaneTruth judge(const PlaneCase<T>& c, oracle::PlaneSemantics semantics, bool exact_strings = false);

// A hit whose t is not within a factor of two of the exact t* (when t* rounds to a
// nonzero T) is a wrong_root: a different point than the plane's intersection (the
// wrong sign of t, the mirror plane, ...). Otherwise its error is counted in ULPs.
template <fp::Scalar T>
CaseResult classify(const PlaneTruth& truth, const kernels::PlaneHit<T>& answer);

}  // namespace rayrobust::verify
