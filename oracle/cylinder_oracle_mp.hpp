// The independent ray-cylinder oracle: Boost.Multiprecision only (no CGAL, GMP or
// MPFR), written apart from the primary one to cross-check it. Contract in
// oracle/cylinder_verdict.hpp.
#pragma once

#include "oracle/cylinder_verdict.hpp"
#include "rayrobust/geom/cylinder.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle::mp {

// Precondition: every coordinate is finite (throws std::invalid_argument otherwise).
CylinderVerdict judge_cylinder(const geom::Ray<double>& ray, const geom::Cylinder<double>& cylinder,
                               const Request& request = {});

}  // namespace rayrobust::oracle::mp
