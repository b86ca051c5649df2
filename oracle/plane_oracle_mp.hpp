// The independent ray-plane / line-plane oracle: Boost.Multiprecision only (no CGAL,
// GMP or MPFR), written apart from the primary one to cross-check it. Contract in
// oracle/plane_verdict.hpp.
#pragma once

#include "oracle/plane_verdict.hpp"
#include "rayrobust/geom/plane.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle::mp {

// Precondition: every coordinate is finite (throws std::invalid_argument otherwise).
PlaneVerdict judge_plane(const geom::Ray<double>& ray, const geom::Plane<double>& plane,
                         PlaneSemantics semantics, const Request& request = {});

}  // namespace rayrobust::oracle::mp
