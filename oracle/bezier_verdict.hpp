// What an oracle says about one ray and one Bezier patch of degree m x n (geom/bezier.hpp:
// 1 <= m, n <= 7; bicubic by default), and the
// two oracles that say it: the certified primary (oracle/bezier_oracle.cpp) and the
// independent check (oracle/bezier_oracle_mp.cpp).
//
// Inputs are doubles read exactly (float cases widened losslessly). Ray p + t d, t > 0;
// the patch q([0, 1]^2), closed. The hits are the (u, v) in [0, 1]^2 with q(u, v) on the
// ray: with two vectors n1, n2 across d (n1 = d x e_k, e_k the axis least along d, and
// n2 = d x n1), the common zeros of the degree m x n polynomials f = n1.(q - p) and
// g = n2.(q - p), with t = h / d.d, h = d.(q - p).
//
// Decision procedure of the primary (certified: every step is exact or rigorous):
//  1. f, g and h in the Bernstein basis, exactly, as integers with one power of two per
//     case (every input is a dyadic rational).
//  2. Exact de Casteljau subdivision at 1/2 (sums of integers: the halving is a common
//     power of two, 2^m or 2^n a split); a box is excluded when every Bernstein coefficient of f or
//     of g has one strict sign, or the origin is outside the convex hull of the points (f_ij, g_ij)
//     (a separating direction found in floating point, checked exactly: the convex hull property,
//     no zero there), or every coefficient of h is negative (the patch is behind the origin there).
//  3. A box not excluded is tested by Krawczyk's operator (R. Krawczyk 1969; R. E. Moore,
//     "A test for existence of solutions to nonlinear systems", SIAM J. Numer. Anal. 1977)
//     on the box widened by a quarter of its width on each side, in outward-rounded double
//     intervals (CGAL::Interval_nt) over the box's exact coefficients scaled to 52 bits:
//     K(X) inside X proves that X holds exactly one root of (f, g). Otherwise the box is
//     split, down to a width of 2^-62, within a budget of bezier_box_budget boxes.
//  4. Each root found is refined: the exact coefficients restricted to a dyadic box B
//     around it (blossoming, exact), Krawczyk again in B's own coordinates (a gain of about
//     50 bits a step), until its side of the square's boundary, the sign of t, t correctly
//     rounded to the scalars asked for, and the bucket of its distance to the boundary are
//     decided by exact comparisons over B, or B is narrower than 2^-64 (within 2^-60 of the
//     boundary: `boundary`).
//  5. Decision (first match):
//       d == 0, or f or g identically 0 on a box left (the ray lies in the surface, or the
//       patch is planar with the ray in its plane) -> boundary, degenerate / coplanar;
//       a box left undecided at the width limit or the budget (a tangent, a double root,
//       a singular point; with the budget spent, `unresolved`)
//                                                 -> boundary, tangent; margin 0;
//       a root whose side of the boundary is undecided at 2^-64, t > 0, nearer than the
//       nearest hit                               -> boundary, edge (vertex: both u and v),
//                                                    with its t where it was rounded;
//       a root inside with t undecided at 0       -> boundary, origin;
//       roots inside with t > 0                   -> hit, the nearest (two roots whose t
//                                                    cannot be told apart: boundary, vertex);
//       otherwise                                 -> miss.
// Margin (scale-free, signed, positive inside):
//   hit:  min(delta, s, delta_o) with delta = min(u, 1 - u, v, 1 - v) of the nearest root
//         (exact bucket), s = |d.(q_u x q_v)| / (|d| |q_u| |q_v|) there (the sine of the
//         angle between the ray and the surface: the Jacobian's conditioning; its bucket from
//         a long double evaluation at the root, which may be one off where s is within a
//         rounding of a power of two), and delta_o the distance to the square of any root
//         just outside it nearer along the ray;
//   miss: -min(delta_o, w) with delta_o the least distance to the square of the roots found
//         just outside it ahead, and w the width of the narrowest box the exclusion needed:
//         how near in (u, v) the exclusion had to look (a grazing miss needs narrow boxes).
//         w is a property of the procedure, not of the geometry alone; it is a power of two
//         (its bucket is exact) and decreases as the ray nears the patch.
//   boundary: 0.
// Stages: the primary is exact throughout (decided_by ring: the exact integer
// coefficients, no division), its roundings rational (rounded_by rational).
// The independent check (bezier_oracle_mp.cpp) shares none of this (see there).
#pragma once

#include <string>

#include "oracle/verdict.hpp"
#include "rayrobust/geom/bezier.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle {

inline constexpr int bezier_box_budget = 600;

struct BezierVerdict : VerdictCore {
  // The nearest hit's (u, v) (display; NaN without a hit), the number of roots of (f, g)
  // the primary certified in and around the square, and its work: boxes visited, deepest
  // level, refinement steps.
  double u = 0, v = 0;
  int roots = 0;
  int boxes = 0, depth = 0, refinements = 0;
  // Whether the answer was decided (false: the independent check could not decide; the
  // primary then says boundary).
  bool decided = true;
  // The primary's boundary came from its box budget (bezier_box_budget), not the width
  // limit: a case it could not decide (most are rays within about 2^-20 of tangency, whose
  // near-roots fill a thin region of the square, about 2^(k / 2) boxes at level k), counted
  // apart from the exact boundaries and the width limit's tangents.
  bool unresolved = false;
  // A pair's hit within 2^-20 of its shared curve, well conditioned
  // (verify/families/bezier.hpp).
  bool through_seam = false;
  // The hit margin's terms (buckets): the root's distance to the boundary (delta) and the
  // sine of the ray's angle to the surface (s); zero_margin_bucket without a hit.
  int delta_bucket = zero_margin_bucket, sine_bucket = zero_margin_bucket;
  std::string t_exact;  // the exact t's enclosure, when asked for (display)
};

// The primary oracle. Precondition: every coordinate is finite. Throws std::invalid_argument
// for a degree outside 1 .. geom::BezierPatch::max_degree.
BezierVerdict judge_bezier(const geom::Ray<double>& ray, const geom::BezierPatch<double>& patch,
                           const Request& request = {});

namespace mp {
// The independent check. Precondition: every coordinate is finite (throws
// std::invalid_argument otherwise, and for a degree outside 1 .. max_degree).
BezierVerdict judge_bezier(const geom::Ray<double>& ray, const geom::BezierPatch<double>& patch,
                           const Request& request = {});
}  // namespace mp

}  // namespace rayrobust::oracle
