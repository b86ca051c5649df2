// What an oracle says about one ray and one bilinear patch (geom/bilinear.hpp), and the two
// oracles that say it: the primary (oracle/bilinear_oracle.cpp: GMP rationals and
// Q(sqrt D), solved in u) and the independent one (oracle/bilinear_oracle_mp.cpp:
// Boost.Multiprecision, solved in v).
//
// Inputs are doubles read exactly (float cases widened losslessly). Ray p + t d, t > 0; the
// patch q([0, 1]^2), closed. The ray's line meets the rule line e(u) f(u) (u fixed) iff
//   g(u) = det(e(u) - p, f(u) - p, d) = 0,
// and the rule line q(., v) (v fixed, from e'(v) = lerp(v, q00, q01) to
// f'(v) = lerp(v, q10, q11)) iff h(v) = det(e'(v) - p, f'(v) - p, d) = 0; g and h are
// quadratics whose coefficients are integer polynomials (degree 3) of the inputs. A root of
// either is an intersection point unless the ray is parallel to that rule line (then the
// point is at infinity) or the rule is a single point off the ray. The intersection points
// of the ray's line and the surface (u, v) in R^2 are then 0, 1 or 2 (a double point: the
// ray is tangent), each with its exact (u, v, t), all in one quadratic field Q(sqrt D).
// Let L^2 = the sum of the four edges' squared lengths, and for a point
//   delta = min(u, 1 - u, v, 1 - v)   (signed: >= 0 on the patch),
//   tau   = |t| |d| / L               (the origin's distance along the ray, relative).
// Decision (first match):
//   d == 0, or L == 0 (the four corners one point)      -> boundary, degenerate;
//   g or h identically 0 (the ray's line meets every rule of one ruling: it lies in the
//   surface, in a planar patch's plane, or passes through a collapsed edge's point)
//                                                       -> boundary, coplanar; no t;
//   among the points on the patch (delta >= 0) with t >= 0, the nearest, if any:
//     t == 0                                            -> boundary, origin; t = 0;
//     a double point (the ray tangent there)            -> boundary, tangent; its t;
//     delta == 0                                        -> boundary, edge (vertex where two
//                                                          of u, v are 0 or 1); its t;
//     otherwise                                         -> hit; its t;
//   no such point                                       -> miss.
// (The "points" are parameter pairs (u, v): a planar patch's map to its plane is two to
// one, so the ray's one point of the plane has two (u, v), at one t.)
// Margin (scale-free, signed, positive on the hit side; every term capped at 1), with
// Delta = (t1 - t2)^2 |d|^2 / L^2 for two points (their distance apart, relative, squared;
// negative for a conjugate pair of complex points, which a ray that misses the surface
// has; no term where Delta == 0: one space point) and, per point, its distance to becoming
// a hit
//   rho = max(-delta if delta < 0, tau if t < 0)  (0 otherwise):
// and gamma, the ray's distance to meeting every rule of a ruling (the coplanar boundary;
// g_i, h_i the quadratics' coefficients, of degree 3: |d| and two lengths across the ray;
// r the distance of q00 from the ray's line),
//   gamma = min(max |g_i|, max |h_i|) / (|d| sqrt(r^2 + L^2) L):
//   hit:   +min(1, delta_h, tau_h, gamma, sqrt|Delta| where Delta != 0, rho of the other
//          point if its t < t_h);
//   miss:  -min(1, gamma, rho of each point, sqrt|Delta| where Delta != 0);
//   boundary: 0.
// The bucket floor(log2 |margin|) is exact: the minimum of the terms' exact buckets (a
// square root's from its square's, floor(b / 2)).
// t_double, t_float: the answer's t correctly rounded (NaN without one). other_double,
// other_float: for hits, the other point's t (of any sign, on the patch or not), correctly
// rounded; NaN otherwise.
// Stages: the primary is exact throughout (decided_by and rounded_by rational).
#pragma once

#include <string>

#include "oracle/verdict.hpp"
#include "rayrobust/geom/bilinear.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle {

struct BilinearVerdict : VerdictCore {
  // The answer's (u, v) correctly rounded to double (NaN without a point; the shared_boundary
  // union's seam rule reads them) and the number of intersection
  // points of the ray's line with the surface (0, 1 or 2; a double point counts twice).
  double u = 0, v = 0;
  int points = 0;
  // A pair's hit within 2^-20 of its shared edge, well conditioned
  // (verify/families/bilinear.hpp): there a miss is a leak.
  bool through_seam = false;
  // The hit margin's term delta's bucket (the root's distance to the square's boundary);
  // zero_margin_bucket without a hit.
  int delta_bucket = zero_margin_bucket;
};

// The primary oracle. Precondition: every coordinate is finite.
BilinearVerdict judge_bilinear(const geom::Ray<double>& ray,
                               const geom::BilinearPatch<double>& patch,
                               const Request& request = {});

namespace mp {
// The independent oracle. Precondition: every coordinate is finite (throws
// std::invalid_argument otherwise).
BilinearVerdict judge_bilinear(const geom::Ray<double>& ray,
                               const geom::BilinearPatch<double>& patch,
                               const Request& request = {});
}  // namespace mp

}  // namespace rayrobust::oracle
