// What the kernels' derived error bounds (the accuracy claims t_accuracy and b_accuracy,
// kernels/claim.hpp) share: the standard model of floating point (Higham, "Accuracy and
// Stability of Numerical Algorithms", ch. 3: fl(a op b) = (a op b)(1 + d), |d| <= u, with
// no underflow or overflow, which is why the claims leave extreme_scale and near_overflow
// out), pbrt-v4's gamma(n) = n u / (1 - n u), terms evaluated in double with their own
// roundings taken up, and the conversion of a relative error into ULPs of T. The bounds
// themselves are beside their kernels.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "rayrobust/geom/ray.hpp"

namespace rayrobust::kernels::error_bound {

using V = geom::Vec3<double>;
template <class T>
V wide(const geom::Vec3<T>& v) {
  return {double(v.x), double(v.y), double(v.z)};
}
// The triple product a . (b x c) in double, and in `sum` the sum of its six monomials'
// absolute values.
inline double triple(const V& a, const V& b, const V& c, double& sum) {
  using std::abs;
  const V ab{abs(a.x), abs(a.y), abs(a.z)}, bb{abs(b.x), abs(b.y), abs(b.z)},
      cb{abs(c.x), abs(c.y), abs(c.z)};
  sum = dot(ab, V{bb.y * cb.z + bb.z * cb.y, bb.z * cb.x + bb.x * cb.z, bb.x * cb.y + bb.y * cb.x});
  return dot(a, cross(b, c));
}
// gamma(n) = n u / (1 - n u) of double: what evaluating a bound's terms in double costs.
inline constexpr double gd8 = 8 * 0x1p-53 / (1 - 8 * 0x1p-53);
template <class T>
constexpr double unit_roundoff = std::is_same_v<T, float> ? 0x1p-24 : 0x1p-53;
template <class T>
constexpr double gamma(int n) {
  return n * unit_roundoff<T> / (1 - n * unit_roundoff<T>);
}
// A relative error rel of a computed t, in ULPs of T from the exact t correctly rounded:
// at most 2 rel / u steps (the lower binade's ULP is at least |t| u / 2), plus one for the
// exact t's own rounding; UINT64_MAX where rel is not finite or too large to count.
template <class T>
std::uint64_t ulps_of_relative(double rel) {
  const double ulps = std::ceil(2 * rel / unit_roundoff<T> * (1 + 0x1p-40)) + 1;
  return ulps < 0x1p62 ? static_cast<std::uint64_t>(ulps) : UINT64_MAX;
}

// The parameter at which the line p + t u meets the plane x . n = d, as the plane and
// polyhedron kernels compute it, t' = fl(fl(d - fl(p . n)) / fl(u . n)): a bound on
// |t' - t| (infinity where none follows). Standard model of T:
//   |fl(p . n) - p . n| <= gamma(3) P, P = sum_k |p_k n_k| (any order of the three-term
//   sum); g' = fl(d - fl(p . n)) then has |g' - g| <= gamma(4) W, W = |d| + P, g = d - p . n;
//   s' = fl(u . n) has |s' - s| <= gamma(3) S, S = sum_k |u_k n_k|; and the division one
//   rounding more:
//     |t' / t - 1| <= (1 + gamma(4) W / |g|) (1 + u) / (1 - gamma(3) S / |s|) - 1 = rel,
//   when gamma(3) S < |s| (else the sign of u . n itself is uncertain: no bound), so
//   |t' - t| <= |g| / |s| rel. The condition is the origin's relative slack |g| / W and the
//   sine-like |s| / S: the oracle's margin terms (oracle/convex_verdict.hpp,
//   oracle/plane_verdict.hpp). P, W, S, g and s are evaluated in double, taken up (P, W, S,
//   |g| from above) or down (|g| and |s| from below) by their own roundings.
template <class T>
double half_space_parameter_error(const geom::Ray<T>& ray, const geom::Vec3<T>& normal, T offset) {
  using std::abs;
  const V p = wide(ray.origin), u = wide(ray.direction), n = wide(normal);
  const double d = offset;
  const double P = (abs(p.x * n.x) + abs(p.y * n.y) + abs(p.z * n.z)) * (1 + gd8);
  const double S = (abs(u.x * n.x) + abs(u.y * n.y) + abs(u.z * n.z)) * (1 + gd8);
  const double W = (abs(d) + P) * (1 + gd8);
  const double g = d - dot(p, n), s = dot(u, n);
  const double g_lo = abs(g) - gd8 * W, g_hi = (abs(g) + gd8 * W) * (1 + gd8);
  const double s_lo = (abs(s) - gd8 * S) * (1 - gd8);
  const double u_t = unit_roundoff<T>;
  if (!(g_lo > 0) || !(s_lo > 0) || !(gamma<T>(3) * S < s_lo) || !std::isfinite(W) ||
      !std::isfinite(S))
    return INFINITY;
  const double rel = (1 + gamma<T>(4) * W / g_lo) * (1 + u_t) / (1 - gamma<T>(3) * S / s_lo) - 1;
  return g_hi / s_lo * rel * (1 + gd8);
}

// A bound on a computed t's error in ULPs of T from an absolute bound on |t' - t|, t_exact
// the exact t rounded to T (relative error u, taken up).
template <class T>
std::uint64_t ulps_of_absolute(double error, double t_exact) {
  const double t = std::abs(t_exact) * (1 - 2 * unit_roundoff<T>);
  if (!(t > 0) || !std::isfinite(error)) return UINT64_MAX;
  return ulps_of_relative<T>(error / t);
}

}  // namespace rayrobust::kernels::error_bound
