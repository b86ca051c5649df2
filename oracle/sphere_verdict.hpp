// What an oracle says about one ray and one sphere. Both sphere oracles (primary:
// CGAL interval filter + GMP + MPFR; independent: Boost.Multiprecision) produce it.
//
// Inputs are doubles read exactly (float cases widened losslessly). Ray p + t u,
// t > 0; sphere |x - c| = r. With f = p - c:
//   a = u.u,  h = u.f  (b = 2h),  k = f.f - r^2,
//   roots t = X -+ sqrt(Z) with X = -h / a, Z = (h^2 - a k) / a^2.
// Scale-free quantities:
//   D = (h^2 - a k) / (a r^2)   normalised discriminant = 1 - (d/r)^2, d the distance
//                               from c to the line;
//   O = k / r^2                 the origin's signed distance from the surface
//                               (> 0 outside, < 0 inside).
// Decision (first match):
//   r == 0 or u == 0        -> boundary, degenerate; margin zero.
//   D < 0                   -> miss; margin -|D|.
//   O == 0                  -> boundary, origin (the origin is on the surface); t = 0.
//   D == 0, h < 0           -> boundary, tangent; t = X (the double root).
//   D == 0, h >= 0          -> miss (tangent behind the origin); margin -|O|.
//   O < 0                   -> hit, root 2 (far root: the origin is inside); margin +|O|.
//   O > 0, h < 0            -> hit, root 1 (near root); margin +min(D, O).
//   O > 0, h >= 0           -> miss (the sphere is behind); margin -O.
// The bucket is floor(log2 |margin|) computed exactly (zero_margin_bucket for zero).
#pragma once

#include <string>

#include "oracle/verdict.hpp"

namespace rayrobust::oracle {

// boundary: degenerate, origin or tangent.
// t_double, t_float: the answer's t correctly rounded (hits: its root; tangent: X;
// origin: 0), NaN for misses and degenerate cases.
// other_double, other_float: the other root, correctly rounded, whenever Z >= 0 and the
// case is not degenerate, for the scalars the request asks t for; NaN otherwise. For
// hits: the root the answer is not; for tangents and tangents behind: X; for the origin
// on the surface: 2X (the root that is not 0); for a sphere behind: the far root
// X + sqrt(Z), the one nearest t = 0, which a broken t > 0 test would return. A kernel
// whose t is nearer to it than to t has hit the wrong root. A negative radius acts as
// |r| (only r^2 is read).
struct SphereVerdict : VerdictCore {
  int root = 0;  // for hits: 1 near root X - sqrt(Z), 2 far root X + sqrt(Z)
  // Filled only when exact strings are requested: X and Z as reduced fractions
  // ("p/q", or "p" when q == 1), when Z >= 0 and not degenerate.
  std::string x_exact, z_exact;
};

}  // namespace rayrobust::oracle
