// Spawning a secondary ray: where its origin goes, by policy. Header-only, depends on
// fp and geom only, so a renderer can use it as it is.
#pragma once

#include <cmath>
#include <cstdint>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::policy {

using geom::Vec3;

// x moved by k representable values, k of any size, in O(1) (fp::step_ulps loops).
// Saturates at the largest finite value instead of stepping into infinities.
template <fp::Scalar T>
T step_ulps_fast(T x, std::int64_t k) {
  if (!std::isfinite(x) || k == 0) return x;
  const std::int64_t top = fp::ordered(std::numeric_limits<T>::max());
  std::int64_t i = fp::ordered(x) + k;
  if (i > top) i = top;
  if (i < -top) i = -top;
  return fp::from_ordered<T>(i);
}

// C. Waechter, N. Binder, "A Fast and Robust Method for Avoiding Self-Intersection",
// Ray Tracing Gems, ch. 6, 2019: each coordinate moved along the normal n (unit length,
// pointing to the side the new ray leaves for) by int_scale * n_i ULPs of itself; near
// the coordinate origin, where ULPs shrink to nothing, by float_scale * n_i instead.
// Their constants (float): origin threshold 1/32, float_scale 1/65536, int_scale 256.
// `int_scale` is the swept parameter; float_scale keeps their ratio to it
// (float_scale = int_scale 2^-24), and for double the same counts of ULPs are used
// (float_scale = int_scale 2^-53): a hit point's error, in ULPs of its coordinates,
// does not depend on the precision.
template <fp::Scalar T>
Vec3<T> offset_ulp(const Vec3<T>& p, const Vec3<T>& n, double int_scale) {
  constexpr T origin = T(1) / T(32);
  const T float_scale = static_cast<T>(int_scale * (std::is_same_v<T, float> ? 0x1p-24 : 0x1p-53));
  Vec3<T> out;
  for (std::size_t i = 0; i < 3; ++i) {
    // int(int_scale * n_i), truncated toward zero as their C code.
    const auto of = static_cast<std::int64_t>(int_scale * double(n[i]));
    // Their integer add on the bit pattern moves a negative p_i toward zero for a
    // positive offset: in both signs, p_i moves by `of` ULPs in the direction of n_i.
    const T moved = step_ulps_fast(p[i], of);
    out[i] = std::abs(p[i]) < origin ? p[i] + float_scale * n[i] : moved;
  }
  return out;
}

// pbrt-v4's OffsetRayOrigin (Pharr, Jakob, Humphreys, "Physically Based Rendering",
// 4th ed., sec. 6.8.6): the hit point p lies within the box p +- err of the exact one;
// moving it along the normal by d = |n| . err puts it past the box's extent along n,
// and one more ULP away in each coordinate absorbs the rounding of p + d n. `n` is any
// normal of the surface pointing to the side the new ray leaves for (unit length here).
template <fp::Scalar T>
Vec3<T> offset_error_bound(const Vec3<T>& p, const Vec3<T>& err, const Vec3<T>& n) {
  const T d = std::abs(n.x) * err.x + std::abs(n.y) * err.y + std::abs(n.z) * err.z;
  const Vec3<T> offset = d * n;
  Vec3<T> po = p + offset;
  for (std::size_t i = 0; i < 3; ++i) {
    if (offset[i] > T(0))
      po[i] = fp::next_up(po[i]);
    else if (offset[i] < T(0))
      po[i] = fp::next_down(po[i]);
  }
  return po;
}

// The triangle's hit point from its barycentrics and pbrt-v4's bound on its rounding
// error (Triangle::InteractionFromIntersection): gamma(7) (|b0 v0| + |b1 v1| + |b2 v2|).
template <fp::Scalar T>
struct BoundedPoint {
  Vec3<T> p, err;
};

template <fp::Scalar T>
BoundedPoint<T> barycentric_point(const Vec3<T>& v0, const Vec3<T>& v1, const Vec3<T>& v2, T b0,
                                  T b1, T b2) {
  const Vec3<T> a = b0 * v0, b = b1 * v1, c = b2 * v2;
  const Vec3<T> sum = a + b + c;
  const auto abs3 = [](const Vec3<T>& v) {
    return Vec3<T>{std::abs(v.x), std::abs(v.y), std::abs(v.z)};
  };
  return {sum, fp::gamma<T>(7) * (abs3(a) + abs3(b) + abs3(c))};
}

}  // namespace rayrobust::policy
