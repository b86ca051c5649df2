// Ray-bilinear patch kernels, for any scalar T (float and double are registered).
//
// Contract: the ray is {p + t d : t > 0}, d of any length; the patch (geom/bilinear.hpp) is
// the closed piece q([0, 1]^2) of the surface q(u, v) = (1 - v) e(u) + v f(u), e and f the
// lerps of its edges v = 0 and v = 1. The answer is the nearest hit (t and its (u, v)), or
// a miss. Bounds (kernels/bounds.hpp): a hit needs t > t_min; the edge tolerance and the
// conservative flag are not obeyed (a widened domain can make a nearer root a hit, which
// would change hits that exist without it; no policy is swept for the family). With
// Bounds{} the path is the exact contract's, bit for bit.
//
// Kernels:
//  - bilinear_reshetov: A. Reshetov, "Cool Patches: A Geometric Approach to Ray/Bilinear
//    Patch Intersections", Ray Tracing Gems, ch. 8, 2019, as pbrt-v4 structures it
//    (IntersectBilinearPatch), written here from the published formulas. For a fixed u the
//    ray meets the rule line e(u) f(u) iff the ray, e(u) - p and f(u) - e(u) are coplanar:
//    a determinant that is quadratic in u, a u^2 + b u + c = 0 with
//      a = ((q10 - q00) x (q01 - q11)) . d,  c = ((q00 - p) x d) . (q01 - q00),
//      b = ((q10 - p) x d) . (q11 - q10) - a - c
//    (Reshetov's "trivial simplifications": each coefficient one triple product of
//    differences). The roots by the stable form (no cancellation between -b and the square
//    root: q = -(b + sign(b) sqrt(b^2 - 4ac)) / 2, u1 = q / a, u2 = c / q; the linear root
//    -c / b when a == 0). For each root in [0, 1], v and t are the closest points of the
//    ray and the rule line (direction w = f(u) - e(u), n = d x w):
//      v = det(e - p, d, n) / |n|^2,  t = det(e - p, w, n) / |n|^2,
//    accepted when 0 <= v <= 1 and t > t_min; the nearer of the two is kept.
//  - bilinear_two_triangles: the patch as two triangles (q00, q10, q11) and (q00, q11, q01),
//    each by woop_watertight (kernels/triangle.hpp), the nearer hit kept, (u, v) from the
//    barycentrics. What renderers that triangulate quads do: judged against the true
//    patch, its errors on twisted patches are the cost of the chord (not a rounding).
//
// Why reshetov is accurate where it is: the coefficients are triple products of the
// inputs' differences (no cancellation beyond that of the differences themselves), the
// stable root form keeps the small root's relative accuracy, and v and t come from the
// rule line through the root, so an error in u moves the point along the surface rather
// than off it.
//
// Claims (at the end, after measuring; the reasons beside them): reshetov states the contract
// (finite_output, t_positive), generic_decisions, bilinear_nearest_root and
// bilinear_decisions; two_triangles the contract only (its chords are not the patch: a
// twisted patch crossed twice along its fold is missed whole, multiple_roots).
//
// Known failure modes (measured, not claimed): at a tangency (grazing rays along the
// saddle's silhouette) b^2 - 4ac cancels and rounds to either sign: false hits and false
// misses down to the margin where the discriminant's rounding is resolved; near the square's
// edges the rounded u or v falls on the wrong side of 0 or 1, so a ray through the edge a
// pair of patches shares can pass between them (a leak); with the origin far away the
// coefficients lose their digits to the differences q - p; the planar patch (a == 0 up to
// rounding) takes the quadratic form with a tiny a, whose far root is meaningless but whose
// near root (u2 = c / q) stays accurate.
#pragma once

#include <cmath>
#include <limits>

#include "rayrobust/geom/bilinear.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"
#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/hit.hpp"
#include "rayrobust/kernels/triangle.hpp"

namespace rayrobust::kernels {

template <class T>
struct BilinearHit {
  bool hit = false;
  T t{};
  T u{}, v{};
};

// kernels/hit.hpp's rule, with the surface parameters tested too.
template <class T>
constexpr BilinearHit<T> finite_or_miss(const BilinearHit<T>& h) {
  using std::isfinite;
  if (!(isfinite(h.t) && isfinite(h.u) && isfinite(h.v))) return {};
  return h;
}

// The deliberately wrong forms of bilinear_reshetov (kernels/bilinear_variants.hpp):
//  - no_v_test: the test 0 <= v <= 1 forgotten (the quadratic only sees u): a root whose
//    rule line the ray crosses beyond the edges v = 0 or v = 1 is a hit;
//  - first_root: the first root in the square with t > 0 kept (u1, then u2), not the nearer
//    one: a ray crossing a twisted patch twice gets the far crossing about half the time.
enum class BilinearDefect { none, no_v_test, first_root };

template <class T, BilinearDefect defect = BilinearDefect::none>
constexpr BilinearHit<T> bilinear_reshetov(const geom::Ray<T>& ray, const geom::BilinearPatch<T>& q,
                                           const Bounds<T>& bounds = {}) {
  using geom::Vec3;
  using std::copysign;
  using std::sqrt;
  const Vec3<T>& p = ray.origin;
  const Vec3<T>& d = ray.direction;
  const Vec3<T> e10 = q.q10 - q.q00, e11 = q.q11 - q.q10, e00 = q.q01 - q.q00;
  // The coplanarity of the ray with the rule line at u, a u^2 + b u + c (Reshetov's form).
  const T a = dot(cross(e10, q.q01 - q.q11), d);
  const T c = dot(cross(q.q00 - p, d), e00);
  const T b = dot(cross(q.q10 - p, d), e11) - (a + c);
  const T disc = b * b - T(4) * a * c;
  if (!(disc >= 0)) return {};  // no rule line meets the ray's line (NaN too)
  T u1, u2;
  if (a == 0) {
    // Linear in u (the ray parallel to the rules' director plane): one root.
    u1 = -c / b;
    u2 = std::numeric_limits<T>::quiet_NaN();
  } else {
    // The stable form: -b and sign(b) sqrt(disc) never cancel.
    const T half = T(-0.5) * (b + copysign(sqrt(disc), b));
    u1 = half / a;
    u2 = c / half;
  }
  BilinearHit<T> best;
  const auto consider = [&](T u) {
    if (!(u >= 0 && u <= 1)) return;
    if (defect == BilinearDefect::first_root && best.hit) return;
    // The rule line at u, and its closest point to the ray's line (where they meet).
    const Vec3<T> eu = q.q00 + u * e10;
    const Vec3<T> w = (q.q01 + u * (q.q11 - q.q01)) - eu;
    const Vec3<T> to_rule = eu - p;
    const Vec3<T> n = cross(d, w);
    const T n2 = dot(n, n);
    if (!(n2 > 0)) return;  // the ray parallel to the rule line: no single point
    const T v = dot(cross(to_rule, d), n) / n2;
    if (defect != BilinearDefect::no_v_test && !(v >= 0 && v <= 1)) return;
    const T t = dot(cross(to_rule, w), n) / n2;
    if (!(t > bounds.t_min)) return;
    if (best.hit && !(t < best.t)) return;
    best = finite_or_miss(BilinearHit<T>{true, t, u, v});
  };
  consider(u1);
  consider(u2);
  return best;
}

// The two triangles (q00, q10, q11) and (q00, q11, q01), each by woop_watertight with the
// ray's t_min only (the edge tolerance is not obeyed: see the contract); on the first
// (u, v) = (b1 + b2, b2), on the second (b1, b1 + b2), the nearer hit kept (the first on a
// tie: the diagonal they share).
template <class T>
constexpr BilinearHit<T> bilinear_two_triangles(const geom::Ray<T>& ray,
                                                const geom::BilinearPatch<T>& q,
                                                const Bounds<T>& bounds = {}) {
  Bounds<T> only_t_min;
  only_t_min.t_min = bounds.t_min;
  const auto a = woop_watertight(ray, geom::Triangle<T>{q.q00, q.q10, q.q11}, only_t_min);
  const auto b = woop_watertight(ray, geom::Triangle<T>{q.q00, q.q11, q.q01}, only_t_min);
  if (a.hit && (!b.hit || !(b.t < a.t)))
    return finite_or_miss(BilinearHit<T>{true, a.t, a.b1 + a.b2, a.b2});
  if (b.hit) return finite_or_miss(BilinearHit<T>{true, b.t, b.b1, b.b1 + b.b2});
  return {};
}

namespace claims {
// Bilinear kernels: with two crossings ahead inside the square (a twisted patch crossed
// twice, multiple_roots), the nearer is the answer. The margin (oracle/bilinear_verdict.hpp)
// includes the crossings' distance apart, so at |margin| >= 2^-10 their t differ by far more
// than rounding.
inline constexpr Claim bilinear_nearest_root{
    "bilinear_nearest_root",
    "never the farther crossing when the nearer is a hit, on multiple_roots cases with "
    "|margin| >= 2^-10",
    wrong_root, "bilinear:multiple_roots", -10};
// Bilinear kernels: decisions on the classes where the inputs stay near the patch and every
// product normal, at |margin| >= 2^-6 (the margin, oracle/bilinear_verdict.hpp, includes the
// roots' separation, the ray's distance to the coplanar case and each crossing's distance to
// the square's edges). Measured before stating (20000 cases a class, both scalars and the
// FMA build): float grazing errs up to margin 2^-9 (the discriminant b^2 - 4ac of a
// near-tangent ray cancels: its rounding is relative to b^2, the margin's term to its square
// root), near_boundary and near_corner up to 2^-16, degenerate up to 2^-23; double at most
// 2^-20. Not claimed: far_origin (float: the differences q - p lose the patch's digits, errors
// up to margin 2^-2), extreme_scale and near_overflow (the triple products of the
// coefficients underflow or overflow: false misses at any margin, and a few false hits in
// float), shared_boundary (a ray through the seam may pass between the patches: leaks,
// measured).
inline constexpr Claim bilinear_decisions{
    "bilinear_decisions",
    "no false hit, false miss or wrong root on generic, grazing, near_boundary, near_corner, "
    "multiple_roots, degenerate and grid cases with |margin| >= 2^-6",
    false_hit | false_miss | wrong_root,
    "bilinear:generic,bilinear:grazing,bilinear:near_boundary,bilinear:near_corner,"
    "bilinear:multiple_roots,bilinear:degenerate,bilinear:grid",
    -6};
}  // namespace claims

inline constexpr Claim bilinear_reshetov_claims[] = {
    claims::finite_output, claims::t_positive, claims::generic_decisions,
    claims::bilinear_nearest_root, claims::bilinear_decisions};
// The chords are not the patch: only the contract.
inline constexpr Claim bilinear_two_triangles_claims[] = {claims::finite_output,
                                                          claims::t_positive};

}  // namespace rayrobust::kernels
