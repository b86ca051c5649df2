// Deliberately wrong ray-plane and line-plane variants. Each carries a single defect
// of a kind found in real code (two of them printed in the seed's slides); the verifier
// must flag each by breaking the claim named in the registry. They are registered apart
// and never appear in the default campaign.
#pragma once

#include "rayrobust/kernels/plane.hpp"

namespace rayrobust::kernels::wrong {

// The seed's printed ray version puts the hit `q1 = q - a u` inside the alpha < 0
// branch: a plane behind the origin is reported as a hit (at its negative t).
template <class T>
constexpr PlaneHit<T> plane_stray_branch(const geom::Ray<T>& ray, const geom::Plane<T>& plane) {
  const T s = dot(ray.direction, plane.normal);
  if (!crosses(s)) return {};
  const T t = (plane.offset - dot(ray.origin, plane.normal)) / s;
  if (t < T(0)) return finite_or_miss(PlaneHit<T>{true, t});  // the stray branch
  if (!(t > T(0))) return {};
  return finite_or_miss(PlaneHit<T>{true, t});
}

// The parallel test dropped, and with it the guard: g / 0 is an infinite t, and
// +inf > 0 passes the t > 0 test, so a ray parallel to the plane "hits" at infinity.
template <class T>
constexpr PlaneHit<T> plane_no_parallel_check(const geom::Ray<T>& ray,
                                              const geom::Plane<T>& plane) {
  const T t = (plane.offset - dot(ray.origin, plane.normal)) / dot(ray.direction, plane.normal);
  if (!(t > T(0))) return {};
  return {true, t};
}

// The line treated as a ray: intersections behind the origin are dropped.
template <class T>
constexpr PlaneHit<T> line_as_ray(const geom::Ray<T>& line, const geom::Plane<T>& plane) {
  return plane_ray(line, plane);
}

// The offset with the wrong sign, as for a plane written x.n + d = 0 read as x.n = d:
// t = (-d - p.n) / s, the intersection with the mirror plane x.n = -d.
template <class T>
constexpr PlaneHit<T> line_offset_sign(const geom::Ray<T>& line, const geom::Plane<T>& plane) {
  return line_plane(line, geom::Plane<T>{plane.normal, -plane.offset});
}

}  // namespace rayrobust::kernels::wrong
