// Ray-quadric cases, their generators, and the checker.
#pragma once

#include <cstdint>
#include <string_view>
#include <type_traits>

#include "oracle/quadric_verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/quadric.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/quadric.hpp"
#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::verify {

template <fp::Scalar T>
struct QuadricCase {
  geom::Ray<T> ray;
  geom::Quadric<T> quadric;
};

inline constexpr std::string_view quadric_classes[] = {
    "generic",        // ellipsoids, hyperboloids, cones, paraboloids, planes; aim near them
    "grazing",        // normalised discriminant 2^-60 .. 2^0 either side, exact tangents
    "inside_origin",  // the origin inside an ellipsoid, near its surface, exactly on it
    "far_origin",     // the origin 10^1 .. 10^8 sizes from the quadric (strata)
    "extreme_scale",  // coordinates and coefficients scaled by 2^-60 .. 2^60, subnormals
    "degenerate",     // a == 0 exactly, a tiny, rays along cylinders and cone generators
};

template <fp::Scalar T>
QuadricCase<T> generate_quadric_case(std::uint64_t seed, std::string_view cls, std::uint64_t index);

struct QuadricTruth {
  oracle::QuadricVerdict verdict;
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
  template <class T>
  T other() const {
    if constexpr (std::is_same_v<T, float>) {
      return verdict.other_float;
    } else {
      return verdict.other_double;
    }
  }
};

template <fp::Scalar T>
QuadricTruth judge(const QuadricCase<T>& c, bool exact_strings = false);

// A hit nearer (in ULPs) to the other root than to the right one is a wrong root. An
// exact hit whose t rounds to infinity in T is a boundary outcome (no finite answer
// exists; every kernel reports it as a miss).
template <fp::Scalar T>
CaseResult classify(const QuadricTruth& truth, const kernels::QuadricHit<T>& answer);

}  // namespace rayrobust::verify
