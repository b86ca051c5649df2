// What an oracle says about one ray (or line) and one plane. Both plane oracles
// (primary: CGAL interval filter + GMP; independent: Boost.Multiprecision) produce it,
// for the `plane` family (ray semantics) and the `line` family (line semantics).
//
// Inputs are doubles read exactly (float cases widened losslessly). Ray p + t u with
// t > 0, or line p + t u with t real; plane {x : x.n = d}. With
//   s = u.n,  g = d - p.n,  t* = g / s  (when s != 0),
// the scale-free quantities are kept as squares, so that they stay rational:
//   S^2 = s^2 / (|u|^2 |n|^2)            S the sine of the angle between u and the plane;
//   O^2 = g^2 / (|p|^2 |n|^2 + d^2)      O the origin's distance to the plane, |g| / |n|,
//                                        relative to sqrt(|p|^2 + (d / |n|)^2), the size
//                                        of the origin and of the plane's point nearest
//                                        the coordinate origin: the scale of the
//                                        rounding error of g.
// Decision (first match):
//   n == 0 or u == 0          -> boundary, degenerate; margin zero.
//   s == 0, g == 0            -> boundary, coplanar (the line lies in the plane).
//   s == 0, g != 0            -> miss (parallel, off the plane); margin -O.
//   line:                     -> hit at t*; margin +S.
//   ray, g == 0               -> boundary, origin (t* = 0, excluded by t > 0); t = 0.
//   ray, sign(g) == sign(s)   -> hit at t* > 0; margin +min(S, O).
//   ray, otherwise            -> miss (t* < 0, the plane is behind); margin -min(S, O).
// The bucket is floor(log2 |margin|) computed exactly: floor(floor(log2 M^2) / 2) for a
// margin M (zero_margin_bucket when zero); the double `margin` is for display only.
// t is t* correctly rounded to double and to float (to nearest, ties to even, with
// gradual underflow and overflow to infinity) for hits and the origin boundary; NaN
// otherwise.
#pragma once

#include <string>

#include "oracle/verdict.hpp"

namespace rayrobust::oracle {

enum class PlaneSemantics { ray, line };

// boundary: degenerate, coplanar or origin. A plane has one crossing, no other root:
// other_double and other_float stay NaN.
struct PlaneVerdict : VerdictCore {
  // Filled only when exact strings are requested: t* = g / s as a reduced fraction
  // ("p/q", or "p" when q == 1), whenever s != 0 and the case is not degenerate.
  std::string t_exact;
};

}  // namespace rayrobust::oracle
