// Exact questions about spawned (secondary) rays that the verdicts of a single
// ray-primitive pair do not answer: which side of a triangle's plane a point lies on,
// and whether an error box around a computed hit point contains the exact hit point
// (or meets the plane at all); for spheres, which side of the surface a point lies on
// and whether an error box meets the surface. Inputs are doubles read exactly.
#pragma once

#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/sphere.hpp"
#include "rayrobust/geom/triangle.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::oracle {

// Sign of n . (q - v0), n = (v1 - v0) x (v2 - v0): +1 on the side n points to, 0 on
// the plane. Exact (CGAL's filtered orientation predicate).
int plane_side(const geom::Triangle<double>& tri, const geom::Vec3<double>& q);

struct BoxCheck {
  bool plane_hit = false;     // the ray's line meets the plane at one point x*
  bool contains_hit = false;  // x* lies in the box [p - err, p + err]
  bool meets_plane = false;   // the box meets the plane
};

// For the ray's exact plane hit x* = o + t* d (any t*), with the box's corners read
// exactly as p - err and p + err (err >= 0). Exact rationals (GMP).
BoxCheck check_error_box(const geom::Ray<double>& ray, const geom::Triangle<double>& tri,
                         const geom::Vec3<double>& p, const geom::Vec3<double>& err);

// Sign of |q - c|^2 - r^2: +1 outside the sphere, -1 inside, 0 on it. Exact (interval
// filter, then GMP rationals).
int sphere_side(const geom::Sphere<double>& sphere, const geom::Vec3<double>& q);

// Whether the box [p - err, p + err] (corners read exactly, err >= 0) meets the sphere's
// surface: min over the box of |x - c|^2 <= r^2 <= max over the box of |x - c|^2 (the
// box is connected and |x - c|^2 continuous). Exact rationals (GMP).
bool error_box_meets_sphere(const geom::Sphere<double>& sphere, const geom::Vec3<double>& p,
                            const geom::Vec3<double>& err);

}  // namespace rayrobust::oracle
