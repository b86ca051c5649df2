// The independent ray-convex polyhedron oracle: Boost.Multiprecision only (no CGAL, GMP
// or MPFR), written apart from the primary one to cross-check it. Contract in
// oracle/convex_verdict.hpp.
#pragma once

#include "oracle/convex_verdict.hpp"
#include "rayrobust/geom/convex.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle::mp {

// Precondition: every coordinate is finite (throws std::invalid_argument otherwise).
ConvexVerdict judge_convex(const geom::Ray<double>& ray, const geom::ConvexPolyhedron<double>& poly,
                           const Request& request = {});

}  // namespace rayrobust::oracle::mp
