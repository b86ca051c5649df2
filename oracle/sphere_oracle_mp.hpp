// The independent ray-sphere oracle: Boost.Multiprecision only (no CGAL, GMP or MPFR),
// written apart from the primary one to cross-check it. Contract in
// oracle/sphere_verdict.hpp.
#pragma once

#include "oracle/sphere_verdict.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/sphere.hpp"

namespace rayrobust::oracle::mp {

// Precondition: every coordinate is finite (throws std::invalid_argument otherwise).
SphereVerdict judge_sphere(const geom::Ray<double>& ray, const geom::Sphere<double>& sphere,
                           const Request& request = {});

}  // namespace rayrobust::oracle::mp
