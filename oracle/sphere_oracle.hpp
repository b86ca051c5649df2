// The primary ray-sphere oracle: CGAL::Interval_nt filter for the signs and margin
// buckets, exact GMP rationals where it cannot decide, and correct rounding of
// X -+ sqrt(Z) (an MPFR candidate, fixed up by exact comparisons with the midpoints
// between floats). Contract in oracle/sphere_verdict.hpp.
#pragma once

#include "oracle/sphere_verdict.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/sphere.hpp"

namespace rayrobust::oracle {

// Precondition: every coordinate is finite.
SphereVerdict judge_sphere(const geom::Ray<double>& ray, const geom::Sphere<double>& sphere,
                           const Request& request = {});

}  // namespace rayrobust::oracle
