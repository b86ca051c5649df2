// What an oracle says about one ray and one quadric. Both quadric oracles (primary:
// CGAL interval filter + GMP + MPFR; independent: Boost.Multiprecision) produce it.
//
// Inputs are doubles read exactly (float cases widened losslessly). Ray p + t u, t > 0;
// surface f(x) = 0 (geom/quadric.hpp). Exactly, as rationals:
//   a = f2(u), b = grad f(p) . u, c = f(p);   f(p + t u) = a t^2 + b t + c,
//   disc = b^2 - 4 a c; for a != 0 the roots are X -+ sqrt(Z), X = -b / 2a,
//   Z = disc / 4a^2 (root 1 is X - sqrt(Z), the smaller; root 2 is X + sqrt(Z)).
// Scales: S_a, S_b and S_c are the sums of the absolute values of the monomials of a, b
// and c when expanded in the inputs (S_a = |A| ux^2 + ... + |F uy uz|; S_c = |A| px^2 +
// |B| py^2 + ... + |D px py| + ... + |G px| + ... + |K|; S_b likewise for the
// 2 A px ux, D (px uy + py ux), ..., G ux terms). They are what the rounding error of a
// floating-point a, b, c is relative to.
// Scale-free quantities (invariant under scaling the coefficients and under scaling u):
//   N = disc / (b^2 + 4 |a c|)   normalised discriminant, in [-1, 1] (a != 0, c != 0);
//   O = c / S_c                  the origin's relative distance from the surface;
//   L = b / S_b                  how far the ray is from running along f = c (a == 0);
//   Q = a / S_a                  how far the direction is from one along which the
//                                quadratic part vanishes; no term when S_a == 0 (then
//                                a is zero monomial by monomial, under any rounding).
// Decision (first match), with the margin's magnitude:
//   u == 0                  -> boundary, degenerate; margin zero.
//   a == b == c == 0        -> boundary, coplanar (the whole ray lies in the surface).
//   c == 0                  -> boundary, origin (on the surface); t = 0.
//   a == b == 0             -> miss (f is a nonzero constant along the ray); margin
//                              min(|O|, |Q|), and zero when S_b != 0.
//   a == 0                  -> linear, the root -c / b: hit (root 1) if it is > 0, margin
//                              min(|O|, |L|); else miss, margin min(|O|, |L|, |Q|).
//   disc < 0                -> miss; margin min(|N|, |Q|).
//   disc == 0, X > 0        -> boundary, tangent; t = X.
//   disc == 0, X <= 0       -> miss (tangent behind); margin min(|O|, |Q|).
//   c / a < 0               -> hit, root 2 (one root on each side of the origin: for a
//                              closed quadric the origin is inside); margin |O|, or
//                              min(|O|, |Q|) unless b / a > 0.
//   c / a > 0, X > 0        -> hit, root 1; margin min(N, |O|).
//   c / a > 0, X < 0        -> miss (both roots behind); margin min(|O|, |Q|).
// Hits are positive, misses negative. The bucket is floor(log2 |margin|) computed
// exactly (zero_margin_bucket for zero); a minimum takes a term's value only when its
// bucket is strictly smaller.
// Why Q, and where. As a passes through zero at fixed b and c (b != 0), one root tends
// to -c / b and the other goes to infinity and comes back from the other side. So the
// decision turns with the sign of a exactly when the root near -c / b is not ahead:
// every quadratic miss (c / a > 0, and an a of the other sign puts one root on each
// side), the hit of root 2 unless b / a > 0, and the linear miss. There |Q| is the
// relative change of a that turns the answer, as |O| is for c: for those a float kernel
// cannot see (a rounded to zero or to the other sign) it is far below the kernel's
// epsilon. Found by the quadric fuzz target (fuzz/corpus/quadric/): a degenerate case
// with its direction nudged 1 ulp has exact a = -1.35e16 / 2^107 (Q ~ 2^-55), a hit at
// t ~ 1.4e17 that a double kernel, computing a = 0, misses; before Q its margin was
// |O| ~ 2^-3. Hits of root 1 (c / a > 0, X > 0) do not turn with a: the near root
// barely moves (class `degenerate` measures how kernels keep it).
#pragma once

#include <string>

#include "oracle/verdict.hpp"

namespace rayrobust::oracle {

// boundary: degenerate, coplanar, origin or tangent.
// t_double, t_float: the answer's t correctly rounded (hits: its root; tangent: X;
// origin: 0), NaN for misses, coplanar and degenerate cases.
// other_double, other_float: the other root, correctly rounded, NaN when there is none:
// for hits of root 1 of a quadratic, root 2; for hits of root 2, root 1; for tangents
// (also behind), X; for an origin on the surface, -b / a when a != 0; for a quadratic
// miss with real roots, root 2 (the root nearest t = 0); for a linear miss, the linear
// root. A linear hit has no other root. A kernel whose t is nearer to it than to t has
// hit the wrong root.
struct QuadricVerdict : VerdictCore {
  int root = 0;  // for hits: 1 (X - sqrt(Z), or the linear root), 2 (X + sqrt(Z))
  // Filled only when exact strings are requested: a, b, c as reduced fractions ("p/q",
  // or "p" when q == 1), unless the case is degenerate.
  std::string a_exact, b_exact, c_exact;
};

}  // namespace rayrobust::oracle
