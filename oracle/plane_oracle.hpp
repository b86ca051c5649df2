// The primary ray-plane / line-plane oracle: CGAL::Interval_nt filter for the signs and
// margin buckets, exact GMP rationals where it cannot decide, and correct rounding of
// t* = g / s (from the interval when it settles it, otherwise exactly through MPFR).
// Contract in oracle/plane_verdict.hpp.
#pragma once

#include "oracle/plane_verdict.hpp"
#include "rayrobust/geom/plane.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle {

// Precondition: every coordinate is finite.
PlaneVerdict judge_plane(const geom::Ray<double>& ray, const geom::Plane<double>& plane,
                         PlaneSemantics semantics, const Request& request = {});

}  // namespace rayrobust::oracle
