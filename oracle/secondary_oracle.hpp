// Exact questions about spawned (secondary) rays that the verdicts of a single
// ray-primitive pair do not answer: which side of a triangle's plane a point lies on,
// and whether an error box around a computed hit point contains the exact hit point
// (or meets the plane at all). Inputs are doubles read exactly.
#pragma once

#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::oracle {

// Sign of n . (q - v0), n = (v1 - v0) x (v2 - v0): +1 on the side n points to, 0 on
// the plane. Exact (CGAL's filtered orientation predicate).
int plane_side(const geom::Triangle<double>& tri, const geom::Vec3<double>& q);

struct BoxCheck {
  bool plane_hit = false;       // the ray's line meets the plane at one point x*
  bool contains_hit = false;    // x* lies in the box [p - err, p + err]
  bool meets_plane = false;     // the box meets the plane
};

// For the ray's exact plane hit x* = o + t* d (any t*), with the box's corners read
// exactly as p - err and p + err (err >= 0). Exact rationals (GMP).
BoxCheck check_error_box(const geom::Ray<double>& ray, const geom::Triangle<double>& tri,
                         const geom::Vec3<double>& p, const geom::Vec3<double>& err);

}  // namespace rayrobust::oracle
