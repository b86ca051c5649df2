// Ray-oriented box kernels, for any scalar T (float and double are registered).
//
// Contract: the ray is {p + t u : t > 0}, u of any length; the box is the closed set
// {x : |a_i . (x - c)| <= e_i} of its axes a_i as given (geom/obb.hpp: rounded axes are not
// exactly orthonormal, and the box judged is the one they define). The result is the
// nearest t > 0 at which the ray meets the box's surface. The exact semantics every kernel
// is judged by are in oracle/obb_verdict.hpp.
//
// Kernels:
//  - slab: the textbook form (C. Ericson, "Real-Time Collision Detection", 2005, sec. 5.3.3:
//    "transform the ray into the box's frame, then intersect the AABB"): p' = R (p - c),
//    u' = R u, the rows of R the axes, then the slab test of kernels/aabb.hpp (aabb_slab,
//    reused as it is) against [-e, e]. The rotation rounds: p'_i carries the rounding of
//    p - c and of a three-term dot product, an absolute error of up to gamma(4) sum_k
//    |a_ik (p_k - c_k)| that no relative bound on the slab parameters covers. A ray lying
//    exactly in a face's plane (a_i . u == 0, a_i . (p - c) == e_i) comes out with
//    u'_i a few ULPs from 0 and p'_i a few ULPs off e_i: on the wrong side, a false miss at
//    any length. Its Bounds are aabb_slab's, applied in the box's frame (Ize's factor there
//    does not cover the rotation).
//  - projected: the form of T. Akenine-Moller, E. Haines, N. Hoffman, "Real-Time Rendering",
//    3rd ed., 2008, sec. 16.7.1 (after Kay and Kajiya's slabs): per axis e = a_i . (c - p),
//    f = a_i . u, and, when |f| > epsilon, t = (e +- h_i) / f; else the ray is taken as
//    parallel and rejected when -e - h_i > 0 or -e + h_i < 0. Its epsilon is absolute (the
//    book's 10^-20, in T): a ray nearly parallel to a face with |f| below it, whose origin is
//    outside the slab, is rejected although it enters at a great t, and a tiny u is
//    "parallel" on every axis.
//  - robust: the textbook's steps with every rounding of the rotation enclosed
//    (kernels/slab_enclosure.hpp: p - c within gamma(1) per component, the dot products
//    within gamma(2 k + 10) of the sums of their terms' magnitudes) and each slab's
//    parameters bounded outwards; claims conservative. Its wrong twin
//    obb.wrong.unrotated_error takes the rotated ray as exact (only the slab division's
//    rounding is covered, as Ize's factor covers it for the axis-aligned box).
//
// Claims (at the end): finite_output, generic_decisions, inside_origin and nearest_root for
// all, t_positive for slab and robust; conservative for robust; the grid claims for slab, whose
// grid boxes have signed permutations for axes (every rotation exact). Not claimed: t_accuracy (the
// rotation's error is not relative to t), parallel_decisions (a near-parallel face's
// parameter is as wrong as the rotation's rounding of u . a_i is large).
//
// Known failure modes (measured, not claimed): the face-plane false miss above; rays
// through an edge or a vertex of a rotated box, whose near and far parameters meet exactly
// and are pulled apart by rounding (false misses of slab and projected); coordinates far
// from the origin (p - c cancels; its rounding is absolute in the box's frame); overflow of
// the rotation near the largest T, which aabb_slab then reports as a miss.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "rayrobust/geom/obb.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/aabb.hpp"
#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/hit.hpp"
#include "rayrobust/kernels/slab_enclosure.hpp"

namespace rayrobust::kernels {

template <class T>
using ObbHit = ParameterHit<T>;

// The ray in the box's frame, as computed: p' = R (p - c), u' = R u.
template <class T>
constexpr geom::Ray<T> obb_local_ray(const geom::Ray<T>& ray, const geom::Obb<T>& box) {
  const geom::Vec3<T> w = ray.origin - box.centre;
  const auto& a = box.axis;
  return {{dot(a[0], w), dot(a[1], w), dot(a[2], w)},
          {dot(a[0], ray.direction), dot(a[1], ray.direction), dot(a[2], ray.direction)}};
}

// Bounds: aabb_slab's, in the box's frame (t_min, the conservative far parameter). With
// Bounds{} the exact contract's code path, bit for bit.
template <class T>
constexpr ObbHit<T> obb_slab(const geom::Ray<T>& ray, const geom::Obb<T>& box,
                             const Bounds<T>& bounds = {}) {
  const geom::Vec3<T> e = box.half;
  return aabb_slab<T>(obb_local_ray(ray, box), geom::Aabb<T>{-e, e}, bounds);
}

// Real-Time Rendering's form (above), its parallel epsilon the book's 10^-20.
template <class T>
constexpr ObbHit<T> obb_projected(const geom::Ray<T>& ray, const geom::Obb<T>& box) {
  constexpr T epsilon = T(1e-20);
  T t_min = -std::numeric_limits<T>::infinity(), t_max = std::numeric_limits<T>::infinity();
  const geom::Vec3<T> to_centre = box.centre - ray.origin;
  for (std::size_t i = 0; i < 3; ++i) {
    const T e = dot(box.axis[i], to_centre), f = dot(box.axis[i], ray.direction);
    const T h = box.half[i];
    if (std::abs(f) > epsilon) {
      T t1 = (e + h) / f, t2 = (e - h) / f;
      if (t1 > t2) {
        const T swap = t1;
        t1 = t2;
        t2 = swap;
      }
      if (t1 > t_min) t_min = t1;
      if (t2 < t_max) t_max = t2;
      if (t_min > t_max || t_max < 0) return {};
    } else if (-e - h > 0 || -e + h < 0) {
      return {};
    }
  }
  return detail::slab_answer(t_min, t_max);
}

// The robust form (above); `Enclose` is dot_enclosure, or dot_as_exact for the wrong twin.
template <class T, auto enclose>
ObbHit<T> obb_enclosed(const geom::Ray<T>& ray, const geom::Obb<T>& box) {
  // p - c is one rounding per component: within gamma(1) of the exact difference.
  const geom::Vec3<T> w = ray.origin - box.centre;
  EnclosedInterval<T> interval;
  for (std::size_t i = 0; i < 3; ++i) {
    const Enclosure<T> q = enclose(box.axis[i], w, 1), s = enclose(box.axis[i], ray.direction, 0);
    narrow_by_slab(interval, q, s, -box.half[i], box.half[i]);
  }
  return enclosed_answer(interval);
}
template <class T>
ObbHit<T> obb_robust(const geom::Ray<T>& ray, const geom::Obb<T>& box) {
  return obb_enclosed<T, &dot_enclosure<T>>(ray, box);
}
template <class T>
ObbHit<T> obb_robust_unrotated_error(const geom::Ray<T>& ray, const geom::Obb<T>& box) {
  return obb_enclosed<T, &dot_as_exact<T>>(ray, box);
}

// Real-Time Rendering's form rejects only t_max < 0: from an origin on the surface heading
// out it reports t_max = 0 (as published): t_positive is not its claim.
inline constexpr Claim obb_projected_claims[] = {claims::finite_output, claims::generic_decisions,
                                                 claims::inside_origin, claims::nearest_root};
}  // namespace rayrobust::kernels
