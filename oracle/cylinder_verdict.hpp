// What an oracle says about one ray and one solid capped cylinder. Both cylinder
// oracles (primary: CGAL interval filter + GMP + MPFR; independent:
// Boost.Multiprecision) produce it.
//
// Inputs are doubles read exactly (float cases widened losslessly). Ray p + t u, t > 0;
// cylinder (geom/cylinder.hpp) with base a, axis w, radius r. With f = p - a:
//   ww = w.w, uu = u.u, uw = u.w, fw = f.w, m = f x w, n = u x w,
//   A = n.n, B = m.n, C = m.m - r^2 ww, Delta = B^2 - A C.
// The line meets the slab 0 <= fw + t uw <= ww on
//   uw != 0: [min(t0, t1), max(t0, t1)], t0 = -fw / uw (base plane), t1 = (ww - fw) / uw;
//   uw == 0: every t if 0 <= fw <= ww ("in a cap plane" if fw == 0 or fw == ww), else none;
// and the infinite solid cylinder on
//   A > 0: [X - sqrt(Z), X + sqrt(Z)], X = -B / A, Z = Delta / A^2, if Z >= 0, else none;
//   A == 0: every t if C <= 0 ("on the side surface" if C == 0), else none.
// The line meets the solid on I = [fmax, bmin] (the later front end, the earlier back
// end); a front (back) tie between the slab and the side is the rim.
// Decision (first match); r == 0, w == 0 or u == 0 is boundary, degenerate:
//   a constraint is none, or fmax > bmin      -> miss
//   bmin < 0                                  -> miss (the solid is behind)
//   fmax == 0 or bmin == 0, or the line lies in a cap plane or on the side surface with
//     fmax <= 0 <= bmin                       -> boundary, origin; t = 0
//   the line lies in a cap plane or on the side surface -> boundary, coplanar; t = fmax
//   fmax == bmin                              -> boundary, tangent if it is the side's
//                                                double root (Z == 0), else edge (the rim);
//                                                t = fmax
//   fmax > 0, a front tie                     -> boundary, edge; t = fmax
//   fmax > 0                                  -> hit, entering; t = fmax, other = bmin
//   (fmax < 0 < bmin) a back tie              -> boundary, edge; t = bmin
//   otherwise                                 -> hit, leaving (origin inside); t = bmin,
//                                                other = fmax
// Scale-free quantities (all exact rationals but S, the square root of one):
//   D   = Delta / (A r^2 ww)            normalised discriminant, 1 - (d / r)^2 with d the
//                                       distance of the line from the axis (A > 0)
//   S   = |uw| / sqrt(uu ww)            sine of the angle between the ray and the caps
//   R_j = 1 - rho_j^2 / r^2             where the line crosses cap plane j (t_j), rho_j
//                                       its distance from the axis (uw != 0)
//   H_i = min(|s_i|, |1 - s_i|)         s_i = (fw + t_i uw) / ww the axial position of
//                                       side root i, X -+ sqrt(Z) (A > 0, Z >= 0), a
//                                       number P + Q sqrt(Z)
//   O_side = -C / (r^2 ww), O_0 = fw / ww, O_1 = (ww - fw) / ww: where the origin is
//                                       (positive on the solid's side of each surface)
// Margin, signed, positive on the hit side; the quality of a crossing: side root i,
// min(D, H_i); cap j, min(S, |R_j|):
//   hit, entering through part P:   +min(quality(P), |O_P|)
//   hit, leaving through part P:    +min(quality(P), O_side, O_0, O_1)
//   miss, side none:                -|D| (A > 0) or -|O_side| (A == 0)
//   miss, slab none:                -min(|O_0|, |O_1|)   (both none: the smaller margin)
//   miss, fmax > bmin:              -min(H_1, H_2, |R_0|, |R_1|)
//   miss, behind (leaving at P):    -|O_P|
//   boundary:                       0
// The bucket is floor(log2 |margin|) computed exactly: min over the buckets of the terms
// (floor(log2) is monotone); for S, floor(floor(log2 S^2) / 2); for H_i, by exact
// comparisons of P + Q sqrt(Z) with powers of two. The double `margin` is for display.
#pragma once

#include <string>

#include "oracle/verdict.hpp"

namespace rayrobust::oracle {

// boundary: degenerate, origin, coplanar, tangent or edge.
// t_double, t_float: the answer's t correctly rounded (hits and boundaries with a point:
// origin 0, coplanar, tangent, edge); NaN for misses and degenerate cases.
// other_double, other_float: for hits only (NaN otherwise), correctly rounded, the other
// end of I (bmin when entering, fmax when leaving). A kernel whose t is nearer to it
// than to t has hit the wrong side.
struct CylinderVerdict : VerdictCore {
  int part = 0;  // for hits: 0 side, 1 base cap, 2 top cap (kernels::CylinderPart)
  // Filled only when exact strings are requested, when A > 0 and Z >= 0: the side's X
  // and Z as reduced fractions ("p/q", or "p" when q == 1).
  std::string x_exact, z_exact;
};

}  // namespace rayrobust::oracle
