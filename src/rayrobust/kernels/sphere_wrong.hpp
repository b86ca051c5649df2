// Deliberately wrong ray-sphere variants. Each one carries a single defect of a kind
// found in real code; the verifier must flag every one of them by breaking the claim
// named in the registry. They are registered apart and never appear in the default
// campaign.
#pragma once

#include <cmath>

#include "rayrobust/kernels/sphere.hpp"

namespace rayrobust::kernels::wrong {

// Only the near root (-b - sqrt(disc)) / 2a is tried, as in the many renderers that
// trace only from outside: a ray starting inside, whose near root is behind it, misses.
template <class T>
constexpr SphereHit<T> sphere_naive_no_inside(const geom::Ray<T>& ray,
                                              const geom::Sphere<T>& sphere) {
  const SphereQuadratic<T> quad = textbook_quadratic(ray, sphere);
  if (!(quad.discriminant >= T(0))) return {};
  const T t = (-quad.b - std::sqrt(quad.discriminant)) / (T(2) * quad.a);
  if (!(t > T(0))) return {};
  return finite_or_miss(SphereHit<T>{true, t});
}

// The Press roots taken as if q / a were always the smaller one (it is when b > 0): for
// a sphere ahead of an outside origin (b < 0) q / a is the far root, and it is returned.
// Inside the sphere, and for spheres behind, the answer is still right.
template <class T>
constexpr SphereHit<T> sphere_press_far_root(const geom::Ray<T>& ray,
                                             const geom::Sphere<T>& sphere) {
  const SphereQuadratic<T> quad = textbook_quadratic(ray, sphere);
  if (!(quad.discriminant >= T(0))) return {};
  const T s = std::sqrt(quad.discriminant);
  const T q = -(quad.b + (quad.b < T(0) ? -s : s)) / T(2);
  if (q == T(0)) return {};
  return nearest_ahead(q / quad.a, quad.c / q);
}

// The seed's alpha = -(p - c).u transcribed without its minus sign: the "closest point"
// is the true one reflected about the ray origin, at distance
// sqrt(|f|^2 + 3 (u.f)^2 / u.u) >= |f| from the centre, so from outside every sphere
// ahead is missed.
template <class T>
constexpr SphereHit<T> sphere_buss_sign_error(const geom::Ray<T>& ray,
                                              const geom::Sphere<T>& sphere) {
  return sphere_buss<T, /*alpha_sign_error=*/true>(ray, sphere);
}

}  // namespace rayrobust::kernels::wrong
