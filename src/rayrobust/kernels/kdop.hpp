// Ray-k-DOP kernels, for any scalar T (float and double are registered).
//
// Contract: the ray is {p + t u : t > 0}, u of any length; the k-DOP is the closed set
// {x : lo_j <= n_j . x <= hi_j, j < k / 2} over the fixed normals of geom/kdop.hpp (k = 14,
// 18 or 26). The result is the nearest t > 0 at which the ray meets its surface. The exact
// semantics every kernel is judged by are in oracle/kdop_verdict.hpp.
//
// Kernels:
//  - slab: the slab test over k / 2 slab pairs (Kay and Kajiya 1986, as Klosowski et al.
//    1998 use it for k-DOPs): per slab q = n_j . p, s = n_j . u, t0 = (lo_j - q) / s,
//    t1 = (hi_j - q) / s, swapped by the sign of s, the largest near and the smallest far
//    kept (a NaN, 0 / 0 for a ray in a slab's plane, skipped: kernels/aabb.hpp's argument).
//    On the axes q and s are exact; on the diagonals (+-1 components) they are sums of two
//    or three coordinates, each rounded: a ray exactly in a diagonal face's plane gets an s a
//    few ULPs from 0 (or exactly 0 with q a few ULPs off the plane), and the touches where
//    two slabs' parameters meet are pulled apart. Bounds: t_min and Ize's far factor, as
//    aabb.slab (which covers the division, not the rounded sums).
//  - robust: q and s enclosed (kernels/slab_enclosure.hpp: gamma(10) of the sum of the
//    terms' magnitudes, their evaluation included) and every slab's parameters bounded
//    outwards; claims conservative. Its wrong twin kdop.wrong.unrounded_diagonals takes the
//    computed q and s as exact.
//
// Claims (at the end): finite_output, generic_decisions, inside_origin, nearest_root and
// t_positive for all; the grid claims for slab (lattice k-DOPs and rays: every sum exact,
// every parameter one division of small integers); conservative for robust. Not claimed:
// t_accuracy, parallel_decisions (a diagonal face nearly parallel to the ray has an s whose
// sign the rounding decides).
//
// Known failure modes (measured): the diagonal face-plane and edge rays above; overflow of
// the sums near the largest T (a miss, as finite_or_miss makes every non-finite t).
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include "rayrobust/geom/kdop.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/hit.hpp"
#include "rayrobust/kernels/slab_enclosure.hpp"

namespace rayrobust::kernels {

template <class T>
using KdopHit = ParameterHit<T>;

// The slab test above. With Bounds{} the exact contract's code path, bit for bit.
template <class T>
constexpr KdopHit<T> kdop_slab(const geom::Ray<T>& ray, const geom::Kdop<T>& dop,
                               const Bounds<T>& bounds = {}) {
  constexpr T infinity = std::numeric_limits<T>::infinity();
  const std::size_t slabs = geom::kdop_slab_count(dop.k);
  if (slabs == 0) return {};
  T t_near = -infinity, t_far = infinity;
  for (std::size_t j = 0; j < slabs; ++j) {
    const geom::Vec3<T> n = geom::kdop_normal<T>(dop.k, j);
    const T q = dot(n, ray.origin), s = dot(n, ray.direction);
    T t0 = (dop.lo[j] - q) / s;
    T t1 = (dop.hi[j] - q) / s;
    if (std::signbit(s)) {  // by the sign: s == -0 swaps, a NaN does not decide
      const T swap = t0;
      t0 = t1;
      t1 = swap;
    }
    if (t0 > t_near) t_near = t0;  // a NaN compares false: skipped
    if (t1 < t_far) t_far = t1;
  }
  if (!(t_far > bounds.t_min && t_near <= t_far * far_scale(bounds))) return {};
  return finite_or_miss(KdopHit<T>{true, t_near > bounds.t_min ? t_near : t_far});
}

// The robust form (above); `enclose` is dot_enclosure, or dot_as_exact for the wrong twin.
template <class T, auto enclose>
KdopHit<T> kdop_enclosed(const geom::Ray<T>& ray, const geom::Kdop<T>& dop) {
  const std::size_t slabs = geom::kdop_slab_count(dop.k);
  if (slabs == 0) return {};
  EnclosedInterval<T> interval;
  for (std::size_t j = 0; j < slabs; ++j) {
    const geom::Vec3<T> n = geom::kdop_normal<T>(dop.k, j);
    narrow_by_slab(interval, enclose(n, ray.origin, 0), enclose(n, ray.direction, 0), dop.lo[j],
                   dop.hi[j]);
  }
  return enclosed_answer(interval);
}
template <class T>
KdopHit<T> kdop_robust(const geom::Ray<T>& ray, const geom::Kdop<T>& dop) {
  return kdop_enclosed<T, &dot_enclosure<T>>(ray, dop);
}
template <class T>
KdopHit<T> kdop_robust_unrounded_diagonals(const geom::Ray<T>& ray, const geom::Kdop<T>& dop) {
  return kdop_enclosed<T, &dot_as_exact<T>>(ray, dop);
}

}  // namespace rayrobust::kernels
