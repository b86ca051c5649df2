// What an oracle says about one ray and one axis-aligned box, and the two oracles that
// say it: the primary (oracle/aabb_oracle.cpp: CGAL interval filter + GMP) and the
// independent one (oracle/aabb_oracle_mp.cpp: Boost.Multiprecision only).
//
// Inputs are doubles read exactly (float cases widened losslessly). Ray p + t u, t > 0;
// box {x : L <= x <= H}, closed. Per axis k:
//   u_k != 0: the line is inside the slab L_k <= x_k <= H_k for t between
//             (L_k - p_k) / u_k and (H_k - p_k) / u_k; near_k is the smaller, far_k the
//             larger;
//   u_k == 0: for every t when L_k <= p_k <= H_k, for none otherwise (violated).
// The line is inside on I = [lo, hi], lo the largest near_k, hi the smallest far_k (both
// finite: u != 0 has a nonzero component); f and b are the smallest axes attaining them.
//
// Scale-free terms of the margin, each in (0, 1]:
//   slack(c, k) = |c - p_k| / (|c| + |p_k|), c = L_k or H_k: the origin's relative
//                 distance from a slab plane (what rounding c - p_k is relative to),
//   depth_k     = min(slack(L_k, k), slack(H_k, k)),
//   gap         = |hi - lo| / (|lo| + |hi|): how far the near and far parameters are
//                 apart, relative to their size. A kernel's slab parameters each err by
//                 at most gamma(3) relatively (kernels/aabb.hpp), so only a gap below
//                 about 2 gamma(3) can turn its decision.
// Decision (first match):
//   u == 0, or L_k > H_k for some k (empty box)  -> boundary, degenerate; margin 0.
//   a parallel axis is violated                  -> miss; margin -max depth_k over the
//                                                   violated axes (the nearer plane).
//   hi < 0                                       -> miss (behind); margin -slack(far
//                                                   plane of b, b).
//   lo > hi                                      -> miss; margin -gap.
//   lo <= 0 <= hi and the origin is on the surface (lo == 0, hi == 0, or p_k == L_k or
//     H_k on a parallel axis)                    -> boundary, origin; t = 0; margin 0.
//   lo == hi (> 0: the line touches an edge or vertex, or crosses a flat box)
//                                                -> boundary: vertex when the point
//      p + lo u lies on the planes of 3 axes, edge when of 2, degenerate otherwise (a
//      flat box); t = lo; margin 0.
//   lo > 0                                       -> hit, entering at t = lo on axis f;
//      margin +min(gap, slack(near plane of f, f), slack(far plane of b, b), depth_k of
//      every parallel axis): a ray in a face's plane (u_k == 0, p_k == L_k or H_k) meets
//      the closed box but has margin 0, the 0 * inf case of the kernels.
//   otherwise the origin is strictly inside      -> hit, leaving at t = hi on axis b;
//      margin +min depth_k over every axis.
// The deviation from "boundary whenever lo == hi": a touch behind the origin (hi < 0) is
// a miss, as is any line that never meets the box ahead.
// The bucket is floor(log2 |margin|), exact: the minimum (or maximum) of the terms'
// buckets (floor and log2 are monotone); zero_margin_bucket for margin 0. The double
// `margin` is for display only.
#pragma once

#include "oracle/verdict.hpp"
#include "rayrobust/geom/aabb.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle {

// boundary: degenerate, origin, edge or vertex.
// t_double, t_float: the answer's t correctly rounded (hits; edge, vertex and flat-box
// points: lo; origin: 0), NaN otherwise.
// other_double, other_float: for hits, the other end of I, correctly rounded (entering:
// hi, where the ray leaves; leaving: lo, behind the origin); for an origin on the surface
// with the ray heading in (lo == 0 < hi, no axis parallel in a face's plane), hi, where
// the ray leaves (the claim grid_boundaries). A kernel whose t is nearer to it than to t
// has taken the wrong end of the interval (wrong_root).
// lo_exact, hi_exact: filled when u != 0, the box is non-empty and no parallel axis is
// violated.
struct AabbVerdict : SlabVerdict {
  int axis = -1;  // for hits: f (entering) or b (leaving); -1 otherwise
};

// The primary oracle. Precondition: every coordinate is finite.
AabbVerdict judge_aabb(const geom::Ray<double>& ray, const geom::Aabb<double>& box,
                       const Request& request = {});

namespace mp {
// The independent oracle. Precondition: every coordinate is finite (throws
// std::invalid_argument otherwise).
AabbVerdict judge_aabb(const geom::Ray<double>& ray, const geom::Aabb<double>& box,
                       const Request& request = {});
}  // namespace mp

}  // namespace rayrobust::oracle
