// The independent ray-quadric oracle: Boost.Multiprecision only (no CGAL, GMP or MPFR),
// written apart from the primary one to cross-check it. Contract in
// oracle/quadric_verdict.hpp.
#pragma once

#include "oracle/quadric_verdict.hpp"
#include "rayrobust/geom/quadric.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle::mp {

// Precondition: every coordinate and coefficient is finite (throws
// std::invalid_argument otherwise).
QuadricVerdict judge_quadric(const geom::Ray<double>& ray, const geom::Quadric<double>& quadric,
                             const Request& request = {});

}  // namespace rayrobust::oracle::mp
