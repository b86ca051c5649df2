// The exact judge of a ray against a set of slabs with arbitrary normals, written once for
// every bounding volume whose faces come in parallel pairs off the axes: the oriented box
// (oracle/obb_verdict.hpp: its three axes about its centre) and the k-DOP
// (oracle/kdop_verdict.hpp: its fixed small-integer normals about the coordinate origin).
// Two oracles state it: the primary (oracle/slab_set_oracle.cpp: CGAL interval filter, then
// GMP) and the independent one (oracle/slab_set_oracle_mp.cpp: Boost.Multiprecision only,
// sharing no code with the primary). The families' oracles only map their primitive to a
// SlabSet (no arithmetic: the set's definition).
//
// Inputs are doubles read exactly. Ray p + t u, t > 0; the closed set
//   S = {x : lo_j <= n_j . (x - a) <= hi_j, j < count},
// a the anchor. Per slab: q_j = n_j . (p - a) (the origin's coordinate), s_j = n_j . u;
//   s_j != 0: the line is inside the slab for t between (lo_j - q_j) / s_j and
//             (hi_j - q_j) / s_j; near_j the smaller, far_j the larger;
//   s_j == 0: for every t when lo_j <= q_j <= hi_j, for none otherwise (violated); in the
//             slab's plane when q_j == lo_j or hi_j.
// The line is inside on I = [lo, hi], lo the largest near_j, hi the smallest far_j; f and b
// the smallest slabs attaining them. (With normals of rank 3 and u != 0 some s_j != 0.)
//
// Scale-free terms of the margin, each in (0, 1]:
//   slack_j(c) = |c - q_j| / (|c| + sum_k |n_jk (p_k - a_k)|), c = lo_j or hi_j: the
//                origin's relative distance from the plane, against the magnitudes a kernel
//                rounds q_j in,
//   depth_j    = min(slack_j(lo_j), slack_j(hi_j)),
//   cond_j     = |s_j| / sum_k |n_jk u_k| (s_j != 0): how well the rounded s_j keeps its
//                sign and size (1 on an axis),
//   gap        = |hi - lo| / (|lo| + |hi|).
// Decision (first match), after kernels/aabb's (oracle/aabb_verdict.hpp), which it is on
// the axes except for the rank-based boundary kind:
//   u == 0, lo_j > hi_j for some j (empty), normals of rank < 3, or count == 0
//                                                -> boundary, degenerate; margin 0.
//   a parallel slab is violated                  -> miss; margin -max depth_j over the
//                                                   violated slabs.
//   hi < 0                                       -> miss (behind); margin
//                                                   -min(slack_b(far plane), cond_b).
//   lo > hi                                      -> miss; margin -min(gap, slack_f(near
//                                                   plane), cond_f, slack_b(far plane), cond_b).
//   lo <= 0 <= hi and the origin is on the surface (lo == 0, hi == 0, or a parallel slab
//     has it in a plane)                         -> boundary, origin; t = 0; margin 0.
//   lo == hi (> 0)                               -> boundary: vertex when the normals of the
//      planes through p + lo u (near_j or far_j == lo, or parallel slabs in a plane) have
//      rank 3, edge when rank 2, degenerate otherwise (a flat slab); t = lo; margin 0.
//   lo > 0                                       -> hit, entering at t = lo through f;
//      margin +min(gap, slack_f(near plane), cond_f, slack_b(far plane), cond_b, depth_j of
//      every parallel slab, max(cond_j, depth_j) of every other slab): a ray in a face's plane
//      meets the closed set at margin 0; a slab nearly parallel to the ray whose planes nearly
//      pass through the origin has parameters of unknown size.
//   otherwise the origin is strictly inside      -> hit, leaving at t = hi through b;
//      margin +min depth_j over every slab.
// The bucket is floor(log2 |margin|), exact. t_double, t_float: the answer's t correctly
// rounded (hits; boundary points: lo; origin: 0), NaN otherwise. other_double, other_float:
// for hits the other end of I, correctly rounded; for an origin on the surface heading in
// (lo == 0 < hi, no parallel slab in a plane) hi. lo_exact, hi_exact: filled with exact
// strings when I is (u != 0, non-degenerate, no parallel slab violated).
#pragma once

#include <array>
#include <cstddef>

#include "oracle/verdict.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle {

struct SlabSet {
  static constexpr std::size_t max_slabs = 13;
  geom::Vec3<double> anchor{};
  std::array<geom::Vec3<double>, max_slabs> normal{};
  std::array<double, max_slabs> lo{}, hi{};
  std::size_t count = 0;
};

struct SlabSetVerdict : SlabVerdict {
  int slab = -1;  // for hits: f (entering) or b (leaving); -1 otherwise
};

// The primary judge. Precondition: every coordinate is finite.
SlabSetVerdict judge_slab_set(const geom::Ray<double>& ray, const SlabSet& set,
                              const Request& request);

namespace mp {
// The independent judge. Throws std::invalid_argument for a non-finite coordinate.
SlabSetVerdict judge_slab_set(const geom::Ray<double>& ray, const SlabSet& set,
                              const Request& request);
}  // namespace mp

}  // namespace rayrobust::oracle
