// What an oracle says about one ray and one bounding sphere (a closed ball), and the two
// oracles that say it: the primary (oracle/bsphere_oracle.cpp, over the primary sphere
// oracle) and the independent one (oracle/bsphere_oracle_mp.cpp, over the
// Boost.Multiprecision sphere oracle). The ball question is the sphere's with its
// boundaries read for a closed solid, so the verdict is the sphere's (sphere_verdict.hpp,
// its fields and margins D and O) under the mapping below; only the zero radius, which the
// sphere contract leaves degenerate, is decided here, by each oracle on its own arithmetic.
//
// Inputs are doubles read exactly (float cases widened losslessly). Ray p + t u, t >= 0;
// ball |x - c| <= |r|, closed. Decision (first match):
//   u == 0                        -> boundary, degenerate (as the sphere's); margin 0.
//   r != 0: the sphere verdict, with
//     boundary, origin (O == 0)   -> hit: the origin is on the ball; margin 0.
//     boundary, tangent (D == 0, the touch ahead)
//                                 -> hit: the ray touches the ball; margin 0.
//     every other verdict as it is: a miss (D < 0, the sphere behind, a tangent behind the
//     origin), or a hit (the origin inside, root 2; the ball ahead, root 1), with its
//     margin (-|D|, -O, +|O|, +min(D, O)), t and other root (the surface's: for display,
//     kernels report no t).
//   r == 0 (the point c), with f = p - c, a = u.u, h = u.f, k = f.f and w = |f x u|^2 (so
//   w / (a k) is the squared sine of the angle between u and c - p):
//     k == 0                      -> hit: the origin is the point; t = 0; margin 0.
//     h >= 0                      -> miss: the point is not ahead (at least a right angle
//                                    off the ray); margin -1.
//     w == 0                      -> hit: the ray passes through the point (a double root,
//                                    the tangent of a zero radius), t = -h / a; margin 0.
//     otherwise                   -> miss; margin -w / (a k).
// The bucket is floor(log2 |margin|) computed exactly (zero_margin_bucket for zero). A
// hit at margin 0 is a meet, not a boundary: a conservative test must keep it (the claim
// conservative counts every hit), an exact test keeps it (grid_decisions).
#pragma once

#include "oracle/sphere_verdict.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/sphere.hpp"

namespace rayrobust::oracle {

// The sphere verdict of a case with r != 0 read for the closed ball (the mapping above):
// the contract, written once for both oracles.
inline SphereVerdict ball_of(SphereVerdict v) {
  if (v.decision == Decision::boundary &&
      (v.boundary == BoundaryKind::origin || v.boundary == BoundaryKind::tangent)) {
    v.root = v.boundary == BoundaryKind::tangent ? 1 : 0;  // the double root; none at t = 0
    v.decision = Decision::hit;
    v.boundary = BoundaryKind::none;
  }
  return v;
}

// The primary oracle. Precondition: every coordinate is finite.
SphereVerdict judge_bsphere(const geom::Ray<double>& ray, const geom::Sphere<double>& ball,
                            const Request& request = {});

namespace mp {
// The independent oracle. Precondition: every coordinate is finite (throws
// std::invalid_argument otherwise).
SphereVerdict judge_bsphere(const geom::Ray<double>& ray, const geom::Sphere<double>& ball,
                            const Request& request = {});
}  // namespace mp

}  // namespace rayrobust::oracle
