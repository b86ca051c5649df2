// The primary ray-quadric oracle: CGAL::Interval_nt filter for the signs and margin
// buckets, exact GMP rationals where it cannot decide, and correct rounding of the
// roots (QuadraticSurd: an MPFR candidate fixed up by exact comparisons). Contract in
// oracle/quadric_verdict.hpp.
#pragma once

#include "oracle/quadric_verdict.hpp"
#include "rayrobust/geom/quadric.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle {

// Precondition: every coordinate and coefficient is finite.
QuadricVerdict judge_quadric(const geom::Ray<double>& ray, const geom::Quadric<double>& quadric,
                             const Request& request = {});

}  // namespace rayrobust::oracle
