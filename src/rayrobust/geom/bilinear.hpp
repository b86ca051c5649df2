#pragma once

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The bilinear patch with corners q00, q10, q01, q11:
//   q(u, v) = (1 - v) e(u) + v f(u),  e(u) = (1 - u) q00 + u q10,  f(u) = (1 - u) q01 + u q11,
// over the closed parameter square [0, 1]^2: a hyperbolic paraboloid's piece (a plane's
// quadrilateral when the corners are coplanar; a triangle when an edge collapses). Both
// sides, the four edges and corners included. The members' order (q00, q10, q01, q11) is
// the plugin ABI's (include/rayrobust/plugin.h).
template <class T>
struct BilinearPatch {
  Vec3<T> q00, q10, q01, q11;
  friend constexpr bool operator==(const BilinearPatch&, const BilinearPatch&) = default;
};

template <class U, class T>
constexpr BilinearPatch<U> convert(const BilinearPatch<T>& b) {
  return {convert<U>(b.q00), convert<U>(b.q10), convert<U>(b.q01), convert<U>(b.q11)};
}

}  // namespace rayrobust::geom
