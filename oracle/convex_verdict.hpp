// What an oracle says about one ray and one convex polyhedron. Both convex oracles
// (primary: CGAL interval filter + GMP; independent: Boost.Multiprecision) produce it.
//
// Inputs are doubles read exactly (float cases widened losslessly). Ray p + t u, t > 0;
// polyhedron {x : x.n_i <= d_i, i < count} (count clamped to 16), closed. Per face:
//   s_i = u.n_i,  g_i = d_i - p.n_i  (the origin's slack: >= 0 inside the half-space),
//   alpha_i = g_i / s_i for s_i != 0: front faces (s_i < 0) hold for t >= alpha_i,
//   back faces (s_i > 0) for t <= alpha_i, parallel faces (s_i == 0) for every t when
//   g_i >= 0 and for none when g_i < 0 (violated).
// The line is inside on I = [lo, hi], lo the largest front alpha (-inf without front
// faces), hi the smallest back alpha (+inf without back faces); f and b are the smallest
// indices attaining lo and hi. A face with n_i = 0 is parallel to every ray and is never
// part of the surface ("a real face" below: n_i != 0).
//
// Scale-free terms of the margin, each in (0, 1]:
//   slack_i = |g_i| / w_i,  w_i = |d_i| + |p_x n_ix| + |p_y n_iy| + |p_z n_iz|:
//                                          the origin's relative slack (the cancellation
//                                          in d_i - p.n_i, sum of four products),
//   sine_i  = |s_i| / (|u| |n_i|)          sine of the angle between ray and face,
//   gap     = (hi - lo) / (|lo| + |hi|)    when lo and hi are finite, else 1,
//   depth   = min of slack_i over real faces (1 without real faces).
// Decision (first match):
//   u == 0                                          -> boundary, degenerate; margin 0.
//   a real face has s_i == g_i == 0, no parallel face is violated, lo <= hi and hi > 0
//                                                   -> boundary, coplanar (the ray runs
//                                                      in a face's plane); margin 0; t = lo
//                                                      when a front face gives lo > 0 (where
//                                                      it enters the closed solid), else no t.
//   every g_i >= 0 and a real face has g_i == 0     -> boundary, origin (on the surface);
//                                                      t = 0; margin 0.
//   a parallel face is violated                     -> miss; margin -max slack_i over
//                                                      the violated faces.
//   lo > hi                                         -> miss; margin -min(gap, sine_f, sine_b).
//   hi < 0                                          -> miss (behind); margin -slack_b.
//   lo == hi                                        -> boundary: vertex when the faces
//      through the point p + lo u (alpha_i == lo) have normals of rank 3, edge when of
//      rank 2, degenerate when of rank 1 (a flat polyhedron); t = lo; margin 0.
//   lo > 0                                          -> hit, entering at t = lo through f;
//      margin +min(gap, slack_f, sine_f, slack_b and sine_b when b exists, and
//      max(slack_i, sine_i) for every real face i (sine_i = 0 when parallel, slack_i = 0
//      when the origin is in its plane)): a face nearly parallel to the ray whose plane
//      nearly passes through the origin has an alpha of unknown size, wherever it is.
//   otherwise the origin is strictly inside: with b -> hit, leaving at t = hi through b,
//      margin +depth; without b -> miss (the ray never leaves), margin -depth.
// The bucket is floor(log2 |margin|), exact: the minimum (or maximum) of the terms'
// buckets, a sine's through floor(floor(log2 sine^2) / 2); zero_margin_bucket for
// boundaries. The double `margin` is for display only.
#pragma once

#include "oracle/verdict.hpp"

namespace rayrobust::oracle {

// boundary: degenerate, coplanar, origin, edge or vertex.
// t_double, t_float: the answer's t correctly rounded (hits; edge, vertex and degenerate
// points: lo; coplanar rays entering ahead: lo; origin: 0), NaN otherwise.
// other_double, other_float: for hits, the other end of I when finite, correctly rounded
// (entering: hi, the leaving point; leaving: lo, behind the origin), NaN otherwise. A
// kernel whose t is nearer to it than to t has taken the wrong end of the interval.
// lo_exact, hi_exact: empty when infinite (no such face) or when u == 0.
struct ConvexVerdict : SlabVerdict {
  int face = -1;  // for hits: f (entering) or b (leaving); -1 otherwise
};

}  // namespace rayrobust::oracle
