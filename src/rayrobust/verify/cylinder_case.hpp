// Ray-cylinder cases, their generators, and the checker.
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/cylinder_verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/cylinder.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/cylinder.hpp"
#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::verify {

template <fp::Scalar T>
struct CylinderCase {
  geom::Ray<T> ray;
  geom::Cylinder<T> cylinder;
};

inline constexpr std::string_view cylinder_classes[] = {
    "generic",         // origin a few sizes away, aim in or near the cylinder
    "grazing",         // nearly tangent to the side: D in 2^-60 .. 2^0 either side, exact tangents
    "parallel_plane",  // nearly parallel to a cap: exactly parallel, in the cap's plane
    "near_edge",       // aimed exactly at a rim point, then offset
    "inside_origin",   // the origin inside, near the surface from inside, exactly on it
    "far_origin",      // the origin 10^1 .. 10^8 sizes away (strata)
    "extreme_scale",   // the case scaled by 2^-60 .. 2^60, and into the subnormals
};

template <fp::Scalar T>
CylinderCase<T> generate_cylinder_case(std::uint64_t seed, std::string_view cls, std::uint64_t index);

struct CylinderTruth {
  oracle::CylinderVerdict verdict;
  int margin_bucket = 0;
  bool filter_decided = false;
  bool input_finite = true;

  template <class T>
  T t() const {
    if constexpr (std::is_same_v<T, float>) return verdict.t_float;
    else return verdict.t_double;
  }
  template <class T>
  T other() const {
    if constexpr (std::is_same_v<T, float>) return verdict.other_float;
    else return verdict.other_double;
  }
};

template <fp::Scalar T>
CylinderTruth judge(const CylinderCase<T>& c, bool exact_strings = false);

// A hit nearer (in ULPs) to the other end of the line's chord than to the right one is a
// wrong root. The part is reported, not judged (at the rim it is ill-conditioned).
template <fp::Scalar T>
CaseResult classify(const CylinderTruth& truth, const kernels::CylinderHit<T>& answer);

}  // namespace rayrobust::verify
