// The primary ray-triangle oracle: an interval filter (CGAL::Interval_nt) for signs
// and margin buckets, then the ring stage (exact on CGAL::Mpzf, without division) where
// the filter cannot decide, correct rounding by exact midpoint signs (GMP rationals and
// MPFR for subnormal results), and CGAL's exact-predicate do_intersect for rays in the
// triangle's plane.
#pragma once

#include "oracle/verdict.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"

namespace rayrobust::oracle {

// Precondition: every coordinate is finite (non-finite input has no exact answer;
// callers classify it before asking).
TriangleVerdict judge_triangle(const geom::Ray<double>& ray, const geom::Triangle<double>& tri,
                               const Request& request = {});

}  // namespace rayrobust::oracle
