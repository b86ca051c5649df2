// Ray-convex polyhedron cases, their generators, and the checker.
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/convex_verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/convex.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/convex.hpp"
#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::verify {

template <fp::Scalar T>
struct ConvexCase {
  geom::Ray<T> ray;
  geom::ConvexPolyhedron<T> poly;
};

inline constexpr std::string_view convex_classes[] = {
    "generic",         // random polyhedra of 4..16 faces, origin a few sizes away
    "parallel_plane",  // rays 2^-60 .. 2^0 off a face's plane, exactly in it, parallel
    "near_edge",       // lattice polyhedra, aimed 2^-60 .. 2^0 off a point on an edge
    "near_vertex",     // ... off a vertex (exact hits on them included)
    "inside_origin",   // the origin inside, 2^-60 .. 2^0 inside a face, or on it
    "far_origin",      // the origin 10^1 .. 10^8 sizes away (strata)
    "extreme_scale",   // generic cases scaled by 2^-60 .. 2^60, and into the subnormals
};

template <fp::Scalar T>
ConvexCase<T> generate_convex_case(std::uint64_t seed, std::string_view cls, std::uint64_t index);

struct ConvexTruth {
  oracle::ConvexVerdict verdict;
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
ConvexTruth judge(const ConvexCase<T>& c, bool exact_strings = false);

// A hit nearer (in ULPs) to the other end of the line's interval than to t has taken
// the wrong end: a wrong root.
template <fp::Scalar T>
CaseResult classify(const ConvexTruth& truth, const kernels::ConvexHit<T>& answer);

}  // namespace rayrobust::verify
