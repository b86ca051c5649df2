// Ray-sphere cases, their generators, and the checker.
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/sphere_verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/sphere.hpp"
#include "rayrobust/kernels/sphere.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::verify {

template <fp::Scalar T>
struct SphereCase {
  geom::Ray<T> ray;
  geom::Sphere<T> sphere;
};

inline constexpr std::string_view sphere_classes[] = {
    "generic",        // origin a few radii away, aim in or near the sphere
    "grazing",        // normalised discriminant 2^-60 .. 2^0 either side, exact tangents
    "inside_origin",  // the origin inside, near the surface from inside, exactly on it
    "far_origin",     // the origin 10^1 .. 10^8 radii from the sphere (strata)
    "extreme_scale",  // the case scaled by 2^-60 .. 2^60, and into the subnormals
};

template <fp::Scalar T>
SphereCase<T> generate_sphere_case(std::uint64_t seed, std::string_view cls, std::uint64_t index);

// A case as a replayable case file (case_io.hpp).
template <fp::Scalar T>
nlohmann::json case_to_json(const SphereCase<T>& c, const CaseOrigin& origin);

struct SphereTruth {
  oracle::SphereVerdict verdict;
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
SphereTruth judge(const SphereCase<T>& c, bool exact_strings = false);

// A hit nearer (in ULPs) to the other root than to the right one is a wrong root.
template <fp::Scalar T>
CaseResult classify(const SphereTruth& truth, const kernels::SphereHit<T>& answer);

}  // namespace rayrobust::verify
