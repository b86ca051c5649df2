// Deliberately wrong ray-quadric variants. Each one carries a single defect of a kind
// found in real code; the verifier must flag every one of them by breaking the claim
// named in the registry. They are registered apart and never appear in the default
// campaign.
#pragma once

#include <cmath>

#include "rayrobust/kernels/quadric.hpp"

namespace rayrobust::kernels::wrong {

// The textbook roots with no a == 0 branch: for a plane (or any direction in which the
// quadratic part vanishes) the roots are (-b -+ |b|) / 0, an infinity and a NaN, and
// the guard turns both into a miss: every plane is missed.
template <class T>
constexpr QuadricHit<T> quadric_naive_no_linear(const geom::Ray<T>& ray,
                                                const geom::Quadric<T>& quadric) {
  return quadric_textbook_roots(quadric_equation(ray, quadric));
}

// The Press roots taken as if q / a were always the smaller one: for a surface ahead
// with the origin outside, the far root is returned.
template <class T>
constexpr QuadricHit<T> quadric_stable_far_root(const geom::Ray<T>& ray,
                                                const geom::Quadric<T>& quadric) {
  return quadric_stable<T, /*far_root=*/true>(ray, quadric);
}

// b = -grad f(p) . u, a sign slip in the substitution: every root is negated, so
// surfaces behind the ray are hit and those ahead (from outside) missed.
template <class T>
constexpr QuadricHit<T> quadric_naive_b_sign(const geom::Ray<T>& ray,
                                             const geom::Quadric<T>& quadric) {
  const QuadricEquation<T> e = quadric_equation<T, /*b_sign_error=*/true>(ray, quadric);
  if (e.a == T(0)) return quadric_linear_root(e);
  return quadric_textbook_roots(e);
}

}  // namespace rayrobust::kernels::wrong
