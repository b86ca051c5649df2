// The primary ray-convex polyhedron oracle: CGAL::Interval_nt filter for every sign,
// comparison and margin bucket, exact GMP rationals where it cannot decide, correctly
// rounded t (exact_rounding.hpp). Contract in oracle/convex_verdict.hpp.
#pragma once

#include "oracle/convex_verdict.hpp"
#include "rayrobust/geom/convex.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle {

// Precondition: every coordinate is finite.
ConvexVerdict judge_convex(const geom::Ray<double>& ray, const geom::ConvexPolyhedron<double>& poly,
                           const Request& request = {});

}  // namespace rayrobust::oracle
