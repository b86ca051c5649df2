// The primary ray-cylinder oracle: CGAL::Interval_nt filter for the signs and margin
// buckets, exact GMP rationals where it cannot decide or where a t is needed, correct
// rounding of rationals and of X -+ sqrt(Z) (exact_rounding.hpp). Contract in
// oracle/cylinder_verdict.hpp.
#pragma once

#include "oracle/cylinder_verdict.hpp"
#include "rayrobust/geom/cylinder.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle {

// Precondition: every coordinate is finite.
CylinderVerdict judge_cylinder(const geom::Ray<double>& ray, const geom::Cylinder<double>& cylinder,
                               const Request& request = {});

}  // namespace rayrobust::oracle
