// The second ray-triangle oracle, written independently of the primary (CGAL) one so
// that it can cross-check it: Boost.Multiprecision integers only (no CGAL, GMP or
// MPFR), no filter, its own correct rounding.
//
// It implements the shared contract of oracle/verdict.hpp: every input double is read
// exactly; the whole case is scaled by one power of two so that every coordinate is an
// integer (t, the barycentrics and every margin term are invariant under that scaling),
// and all signs, buckets, roundings and the coplanar meet test are computed exactly on
// cpp_int.
#pragma once

#include "oracle/verdict.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"

namespace rayrobust::oracle::mp {

// Precondition: every coordinate is finite; throws std::invalid_argument otherwise
// (non-finite input has no exact answer). filter_decided is always false.
TriangleVerdict judge_triangle(const geom::Ray<double>& ray, const geom::Triangle<double>& tri,
                               const Request& request = {});

}  // namespace rayrobust::oracle::mp
