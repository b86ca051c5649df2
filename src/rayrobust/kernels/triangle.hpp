// Ray-triangle kernels, for any scalar T (float and double are registered).
//
// Contract shared by every kernel here: the ray is {o + t d : t > 0} with d of any
// length; the triangle is closed. The result says whether the ray hits (the
// decision) and, if so, where (t and barycentrics b0, b1, b2 with respect to
// v0, v1, v2): a wrong decision and an inaccurate t are different severities.
// No epsilon is applied by default; each kernel also takes Bounds (kernels/bounds.hpp):
// a hit needs t > t_min, and a barycentric coordinate down to -edge is accepted. With
// the default Bounds{} the code path is the exact contract's (x >= -0 is x >= 0).
//
// Kernels:
//  - buss: the seed's method (S. R. Buss, "3D Computer Graphics", 2003, ch. on ray
//    tracing): hit the plane, then barycentrics from precomputed u_beta, u_gamma.
//  - moller_trumbore: T. Moller, B. Trumbore, "Fast, Minimum Storage Ray/Triangle
//    Intersection", JGT 1997.
//  - woop_watertight: S. Woop, C. Benthin, I. Wald, "Watertight Ray/Triangle
//    Intersection", JCGT 2(1), 2013; structured as in pbrt-v4's IntersectTriangle.
//
// Known failure modes (measured, not claimed): buss and moller_trumbore decide
// each triangle on its own rounded barycentrics, so a ray through a shared edge can
// be rejected by both triangles (a leak); all three lose t accuracy far from the
// origin, and near-parallel rays amplify the rounding of the plane hit.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"
#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/error_bound.hpp"
#include "rayrobust/kernels/hit.hpp"
#include "rayrobust/kernels/running_error.hpp"

namespace rayrobust::kernels {

template <class T>
struct TriangleHit {
  bool hit = false;
  T t{};
  T b0{}, b1{}, b2{};
};

// kernels/hit.hpp's rule with the barycentrics tested too: coordinates near the largest
// float, or a determinant near the subnormal range, overflow them (found by fuzzing,
// pinned in fuzz/corpus/triangle/).
template <class T>
constexpr TriangleHit<T> finite_or_miss(const TriangleHit<T>& h) {
  using std::isfinite;
  if (!(isfinite(h.t) && isfinite(h.b0) && isfinite(h.b1) && isfinite(h.b2))) return {};
  return h;
}

// ---------------------------------------------------------------------------
// Buss: plane hit, then barycentric coordinates by dot products with the
// precomputed vectors u_beta and u_gamma (the seed, slides 12-16).
template <class T>
struct BussTriangle {
  geom::Vec3<T> v0, n, u_beta, u_gamma;
  T d;  // plane: x . n = d
};

template <class T>
constexpr BussTriangle<T> buss_precompute(const geom::Triangle<T>& tri) {
  const auto e1 = tri.v1 - tri.v0;
  const auto e2 = tri.v2 - tri.v0;
  const auto n = cross(e1, e2);
  const T a = dot(e1, e1), b = dot(e1, e2), c = dot(e2, e2);
  const T det = a * c - b * b;  // Gram determinant; zero only for degenerate triangles
  const T A = a / det, B = b / det, C = c / det;
  return {tri.v0, n, C * e1 - B * e2, A * e2 - B * e1, dot(n, tri.v0)};
}

template <class T>
constexpr TriangleHit<T> buss_intersect(const geom::Ray<T>& ray, const BussTriangle<T>& pre,
                                        const Bounds<T>& bounds = {}) {
  const T denom = dot(ray.direction, pre.n);
  if (denom == T(0)) return {};  // parallel to the plane: the seed reports no hit
  const T t = (pre.d - dot(ray.origin, pre.n)) / denom;
  if (!(t > bounds.t_min)) return {};  // written so that a NaN t is a miss
  const auto q = ray.origin + t * ray.direction;
  const auto r = q - pre.v0;
  const T beta = dot(pre.u_beta, r);
  const T gamma = dot(pre.u_gamma, r);
  const T alpha = T(1) - beta - gamma;
  const T low = -bounds.edge;
  if (!(alpha >= low && beta >= low && gamma >= low)) return {};
  return finite_or_miss(TriangleHit<T>{true, t, alpha, beta, gamma});
}

template <class T>
constexpr TriangleHit<T> buss(const geom::Ray<T>& ray, const geom::Triangle<T>& tri,
                              const Bounds<T>& bounds = {}) {
  return buss_intersect(ray, buss_precompute(tri), bounds);
}

// buss's t and barycentric errors, derived (the claims t_accuracy_running and
// b_accuracy_running): its running error bounds (kernels/running_error.hpp), the kernel
// itself evaluated on Running along its own path, for the build of evaluation E. They take
// up what a closed form would have to: the plane offset n . v0 - n . o, which cancels by the
// origin's distance from the coordinate origin rather than from the triangle; the normal, a
// cross product of rounded edges; the hit point q = o + t d, which carries t's error into the
// barycentrics; and the Gram inverse (a / det, b / det, c / det), whose condition is
// 1 / sin^2 of the angle at v0. In ULPs of T from the exact t rounded (UINT64_MAX where none
// follows), and absolutely per barycentric (infinite where none follows).
template <class T, error_bound::Evaluation E = error_bound::Evaluation::as_written>
std::uint64_t buss_t_error_ulps(const geom::Ray<T>& ray, const geom::Triangle<T>& tri,
                                double t_exact) {
  using R = error_bound::Running<T, E>;
  const error_bound::PathCheck path;
  const TriangleHit<R> h = buss(geom::convert<R>(ray), geom::convert<R>(tri));
  if (!h.hit || !path.certain()) return UINT64_MAX;
  return error_bound::ulps_of_absolute<T>(h.t.distance_bound(), t_exact);
}
template <class T, error_bound::Evaluation E = error_bound::Evaluation::as_written>
std::array<double, 3> buss_b_error_bounds(const geom::Ray<T>& ray, const geom::Triangle<T>& tri,
                                          const std::array<double, 3>&) {
  using R = error_bound::Running<T, E>;
  const error_bound::PathCheck path;
  const TriangleHit<R> h = buss(geom::convert<R>(ray), geom::convert<R>(tri));
  if (!h.hit || !path.certain()) return {INFINITY, INFINITY, INFINITY};
  return {h.b0.distance_bound(), h.b1.distance_bound(), h.b2.distance_bound()};
}

// ---------------------------------------------------------------------------
// Moller-Trumbore: Cramer's rule on o + t d = v0 + b1 e1 + b2 e2, with the
// determinant as a scalar triple product; no plane equation is stored.

// Single defects the deliberately wrong variants switch on (triangle_wrong.hpp says what
// each breaks); `none` is the kernel, bit for bit.
enum class MollerTrumboreDefect {
  none,
  // The published parallel test (JGT 1997: `if (det > -EPSILON && det < EPSILON) return 0`,
  // EPSILON = 0.000001): an absolute threshold on a determinant that scales as |u| times
  // the triangle's size squared rejects small triangles, and tiny directions, that are well
  // conditioned. It doubles the false misses of parallel_plane, but there at margins below
  // 2^-10 only (parallel_decisions holds for it); it breaks scaled_decisions (wide_scale's
  // small triangles) and generic_decisions (directions of length 2^-40). Issue 11's second
  // kind of escape.
  det_epsilon,
  // A t_min baked in (`t > 1e-4`, as renderers write it against self-intersection): a hit
  // nearer than 1e-4 in units of the direction's length is lost, however well conditioned.
  // Generators whose directions were never longer than 8 times the distance aimed over
  // (every exact t >= 1/16) could not see it; it breaks generic_decisions. Issue 11's third
  // kind (regions the generators never reached).
  baked_tmin,
  // Barycentrics by division, t by the reciprocal, and no finite test on the result: a
  // determinant below 1 / max (float: 2^-128, reached by triangles scaled by about 2^-43 ..
  // 2^-50, extreme_scale) overflows 1/det to infinity while the barycentrics stay finite,
  // and the hit is reported at t = inf; it breaks finite_output. Issue 11's third kind.
  reciprocal_t,
  // t multiplied by 1 + 1e-6 (float) or 1 + 1e-12 (double): decisions right, t off (a
  // kernel that returns t from a second, less accurate formula). Issue 11's first kind
  // (accuracy-only defects); it breaks t_accuracy in double, where 1e-12 is about 4500
  // ULPs, beyond the bound of every well-conditioned case. In float 1e-6 is 8.4 ULPs, within
  // the worst-case bound of every case (at least 35 ULPs): no derived bound can see it.
  t_scaled,
  // The barycentrics returned in the wrong order ({b1, b0, b2}: b0 taken as v1's weight),
  // t and the decisions right. Issue 11's first kind (accuracy-only defects, where only
  // finite barycentrics were checked); it breaks b_accuracy.
  b_order,
};

template <class T, MollerTrumboreDefect defect = MollerTrumboreDefect::none>
constexpr TriangleHit<T> moller_trumbore(const geom::Ray<T>& ray, const geom::Triangle<T>& tri,
                                         const Bounds<T>& bounds = {}) {
  using enum MollerTrumboreDefect;
  const T low = -bounds.edge, high = T(1) + bounds.edge;
  const auto e1 = tri.v1 - tri.v0;
  const auto e2 = tri.v2 - tri.v0;
  const auto pvec = cross(ray.direction, e2);
  const T det = dot(e1, pvec);
  if constexpr (defect == det_epsilon) {
    if (det > T(-0.000001) && det < T(0.000001)) return {};
  } else {
    if (det == T(0)) return {};  // ray parallel to the plane (or a degenerate triangle)
  }
  const T inv_det = T(1) / det;
  // b * inv_det, or b / det for the defect that divides.
  const auto scaled = [&](T b) { return defect == reciprocal_t ? b / det : b * inv_det; };
  const auto tvec = ray.origin - tri.v0;
  const T b1 = scaled(dot(tvec, pvec));
  // No early b1 <= high: under an edge tolerance e it would cut the widened triangle
  // {b_i >= -e} at v1's corner (b1 in (1 + e, 1 + 2 e], b0 and b2 in [-e, 0)) and not at
  // v2's, a tolerance that depends on the vertex order. Without one it is redundant (b1 > 1
  // and b2 >= 0 give fl(b1 + b2) >= b1 > 1 below): the same answers, bit for bit.
  if (!(b1 >= low)) return {};
  const auto qvec = cross(tvec, e1);
  const T b2 = scaled(dot(ray.direction, qvec));
  if (!(b2 >= low && b1 + b2 <= high)) return {};
  T t = dot(e2, qvec) * inv_det;
  if constexpr (defect == t_scaled) t = t * T(std::is_same_v<T, float> ? 1 + 1e-6 : 1 + 1e-12);
  if (!(t > (defect == baked_tmin ? std::max(bounds.t_min, T(0.0001)) : bounds.t_min))) return {};
  const T b0 = T(1) - b1 - b2;
  const TriangleHit<T> hit =
      defect == b_order ? TriangleHit<T>{true, t, b1, b0, b2} : TriangleHit<T>{true, t, b0, b1, b2};
  if constexpr (defect == reciprocal_t) {
    return hit;
  } else {
    return finite_or_miss(hit);
  }
}

// moller_trumbore's t error, derived (the claim t_accuracy): a bound in ULPs of T on the
// distance between the kernel's t and the exact t correctly rounded, for one case, or
// UINT64_MAX where none follows. Standard model of T (u = 2^-p, no underflow or overflow:
// the claim leaves extreme_scale out), after Higham, "Accuracy and Stability of Numerical
// Algorithms", ch. 3, and pbrt-v4's gamma(n) = n u / (1 - n u):
//   t = N / D with N = e2 . ((o - v0) x e1) and D = e1 . (d x e2), e1 = v1 - v0, e2 = v2 - v0.
//   Each of the six monomials of N, written over the exact differences, picks up at most
//   8 roundings: one in each of its three differences, the product and the subtraction of
//   the cross product, the product and two additions of the dot product. So
//   |N' - N| <= gamma(8) S_N, S_N the sum of the monomials' absolute values; D has an
//   exact d, so |D' - D| <= gamma(7) S_D. t' = N' * fl(1 / D') has two roundings more:
//     |t' / t - 1| <= (1 + gamma(8) S_N / |N|) (1 + u)^2 / (1 - gamma(7) S_D / |D|) - 1 = rel,
//   when gamma(7) S_D < |D| (else the determinant's sign itself is uncertain: no bound).
//   In ULPs: a relative error rel is at most 2 rel / u steps of T (the lower binade's ULP is
//   at least |t| u / 2), plus one for the exact t's rounding.
// S_N, S_D and D are evaluated in double: the differences and products there carry their
// own roundings (at most 8 per monomial, gamma_d(8)), so S is taken up and |D| down by
// them; |N| = |t| |D| with t_exact the exact t rounded to T (relative error 2u).
namespace error_bound {
// Moller-Trumbore's determinant D = e1 . (d x e2) in double: a lower bound on |D| (0 where
// none follows) and S_D, the sum of its monomials (taken up by the double roundings).
template <class T>
double mt_determinant(const geom::Ray<T>& ray, const geom::Triangle<T>& tri, double& s_d) {
  const V e1 = wide(tri.v1) - wide(tri.v0), e2 = wide(tri.v2) - wide(tri.v0);
  const double det = triple(e1, wide(ray.direction), e2, s_d);
  s_d *= 1 + gd8;
  return std::max(0.0, std::abs(det) - gd8 * s_d);
}
inline constexpr std::array<double, 3> none = {INFINITY, INFINITY, INFINITY};
}  // namespace error_bound

template <class T>
std::uint64_t moller_trumbore_t_error_ulps(const geom::Ray<T>& ray, const geom::Triangle<T>& tri,
                                           double t_exact) {
  using namespace error_bound;
  const V e1 = wide(tri.v1) - wide(tri.v0), e2 = wide(tri.v2) - wide(tri.v0);
  const V s = wide(ray.origin) - wide(tri.v0);
  double s_n = 0, s_d = 0;
  (void)triple(e2, s, e1, s_n);
  s_n *= 1 + gd8;
  const double abs_d = mt_determinant(ray, tri, s_d);
  const double u = unit_roundoff<T>;
  const double abs_n = std::abs(t_exact) * (1 - 4 * u) * abs_d;
  if (!(abs_d > 0) || !(abs_n > 0) || !(gamma<T>(7) * s_d < abs_d)) return UINT64_MAX;
  const double rel =
      (1 + gamma<T>(8) * s_n / abs_n) * (1 + u) * (1 + u) / (1 - gamma<T>(7) * s_d / abs_d) - 1;
  return ulps_of_relative<T>(rel);
}

// moller_trumbore's barycentric errors, derived (the claim b_accuracy): bounds on
// |b_i' - b_i|, the kernel's b_i against the exact b_i, absolutely, for one case (infinity
// where none follows). Standard model of T, as for t above; b_exact are the exact
// barycentrics rounded to T (relative error u, taken up below).
//   b1 = N1 / D, N1 = (o - v0) . (d x e2); b2 = N2 / D, N2 = d . ((o - v0) x e1). Each
//   monomial of N1 and N2 picks up at most 7 roundings (two differences, or one and the
//   exact d; the cross product's product and subtraction; the dot product's product and
//   two additions), as does D: |N' - N| <= gamma(7) S_N, |D' - D| <= gamma(7) S_D. Then
//     |N' / D' - N / D| <= (gamma(7) S_N + |b| gamma(7) S_D) / (|D| - gamma(7) S_D) = A,
//   and b' = N' * fl(1 / D') adds two roundings: |b' - b| <= A + (|b| + A) gamma(2).
//   b0' = fl(fl(1 - b1') - b2'): |b0' - b0| <= db1 + db2 + (1 + |b1'|) gamma(2) + |b2'| u.
template <class T>
std::array<double, 3> moller_trumbore_b_error_bounds(const geom::Ray<T>& ray,
                                                     const geom::Triangle<T>& tri,
                                                     const std::array<double, 3>& b_exact) {
  using namespace error_bound;
  const V e1 = wide(tri.v1) - wide(tri.v0), e2 = wide(tri.v2) - wide(tri.v0);
  const V s = wide(ray.origin) - wide(tri.v0), d = wide(ray.direction);
  double s_d = 0, s_1 = 0, s_2 = 0;
  const double abs_d = mt_determinant(ray, tri, s_d);
  (void)triple(s, d, e2, s_1);
  (void)triple(d, s, e1, s_2);
  const double u = unit_roundoff<T>, g7 = gamma<T>(7), g2 = gamma<T>(2);
  if (!(abs_d > 0) || !(g7 * s_d < abs_d)) return none;
  const double den = (abs_d - g7 * s_d) * (1 - gd8);
  const auto db = [&](double s_n, double b) {
    b = std::abs(b) * (1 + 2 * u);
    const double a = (g7 * s_n * (1 + gd8) + b * g7 * s_d) / den;
    return (a + (b + a) * g2) * (1 + gd8);
  };
  const double db1 = db(s_1, b_exact[1]), db2 = db(s_2, b_exact[2]);
  const double b1 = std::abs(b_exact[1]) * (1 + 2 * u) + db1,
               b2 = std::abs(b_exact[2]) * (1 + 2 * u) + db2;
  const double db0 = (db1 + db2 + (1 + b1) * g2 + b2 * u) * (1 + gd8);
  return {db0, db1, db2};
}

// ---------------------------------------------------------------------------
// Woop-Benthin-Wald watertight test.
//
// Watertightness argument (JCGT 2013, sec. 3): after translating by the origin,
// permuting so that the largest direction component is z, and shearing so the ray
// becomes the +z axis, each edge function is the 2D determinant of the edge's two
// transformed vertices. A vertex is transformed the same way in every triangle
// that uses it, and a*b - c*d computed as fl(fl(a b) - fl(c d)) is exactly
// antisymmetric in its two vertices, so a shared edge gets the same edge function
// with opposite signs in its two triangles. Rounding is monotone, so the computed
// sign is never flipped, only possibly lost to zero; at zero the determinant is
// recomputed with its sign exact (in double for float, by error-free products for
// double). Hence the axis lies in one of the two triangles or on their common edge,
// which both accept.
// Precondition of the claim: the transformed coordinates and their products neither
// overflow nor become subnormal (then the exact fallback is no longer exact); and no
// contraction (the kernels' floating-point model): fused, a*b - c*d is
// fma(a, b, -fl(c d)), not antisymmetric, and the FMA build's woop_watertight@fma leaks
// on shared edges in float (measured; README, "Comparing with the FMA build").
// `strict_edge` (the index i of one edge function e_i, tested with <= 0 instead of < 0)
// exists only for the deliberately wrong variants woop_strict_edge and
// woop_strict_edge_v0; `from_vertex` (each edge function as the orientation of the origin
// against the edge from its first vertex, (b - a) x (0 - a): equal in exact arithmetic,
// but a shared edge is then computed from a different vertex in each of its triangles, and
// the two roundings differ) only for woop_edge_from_vertex.
//
// Bounds: with an edge tolerance the sign test becomes e_i / det >= -edge for all i
// (the barycentric form; watertightness is kept, since it only accepts more); t > 0 is
// tested without dividing, as before, and t > t_min on the t returned.
template <class T, int strict_edge = -1, bool from_vertex = false>
constexpr TriangleHit<T> woop_watertight(const geom::Ray<T>& ray, const geom::Triangle<T>& tri,
                                         const Bounds<T>& bounds = {}) {
  using geom::Vec3;
  // Degenerate triangles have no interior and are rejected. pbrt-v4 tests the squared
  // length of the cross product, a fourth power of the triangle's size, which underflows
  // to zero for triangles that are not degenerate (float: sizes below about 2^-32,
  // double 2^-256; measured on wide_scale); the cross product itself, a square, is zero
  // only where that test would be zero for a reason other than underflow.
  const auto area = cross(tri.v2 - tri.v0, tri.v1 - tri.v0);
  if (area.x == T(0) && area.y == T(0) && area.z == T(0)) return {};

  // Translate to the ray origin; permute so that z is the largest direction component.
  const std::size_t kz = geom::max_dimension(ray.direction);
  const std::size_t kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  const Vec3<T> d = geom::permute(ray.direction, kx, ky, kz);
  Vec3<T> p0 = geom::permute(tri.v0 - ray.origin, kx, ky, kz);
  Vec3<T> p1 = geom::permute(tri.v1 - ray.origin, kx, ky, kz);
  Vec3<T> p2 = geom::permute(tri.v2 - ray.origin, kx, ky, kz);

  // Shear x and y so that the ray direction becomes (0, 0, 1).
  const T sx = -d.x / d.z, sy = -d.y / d.z, sz = T(1) / d.z;
  for (Vec3<T>* p : {&p0, &p1, &p2}) {
    p->x = p->x + sx * p->z;
    p->y = p->y + sy * p->z;
  }

  // Edge functions; e_i is the edge opposite vertex i.
  const auto edge = [](const Vec3<T>& a, const Vec3<T>& b) {
    if constexpr (from_vertex) {
      return (b.x - a.x) * -a.y - (b.y - a.y) * -a.x;
    } else {
      return a.x * b.y - a.y * b.x;
    }
  };
  T e0 = edge(p1, p2);
  T e1 = edge(p2, p0);
  T e2 = edge(p0, p1);
  // A zero edge function may be a lost sign: recompute with the sign exact.
  if (e0 == T(0) || e1 == T(0) || e2 == T(0)) {
    e0 = fp::difference_of_products_exact(p1.x, p2.y, p1.y, p2.x);
    e1 = fp::difference_of_products_exact(p2.x, p0.y, p2.y, p0.x);
    e2 = fp::difference_of_products_exact(p0.x, p1.y, p0.y, p1.x);
  }

  // Inside iff no two edge functions have opposite signs (zero is on the edge).
  const auto below = [](int i, T e) { return i == strict_edge ? e <= T(0) : e < T(0); };
  const auto above = [](int i, T e) { return i == strict_edge ? e >= T(0) : e > T(0); };
  const T det = e0 + e1 + e2;
  if (bounds.edge > T(0)) {
    if (det == T(0)) return {};
    const T low = -bounds.edge * (det < T(0) ? -det : det);
    const T s = det < T(0) ? T(-1) : T(1);
    if (!(s * e0 >= low && s * e1 >= low && s * e2 >= low)) return {};
  } else {
    if ((below(0, e0) || below(1, e1) || below(2, e2)) &&
        (above(0, e0) || above(1, e1) || above(2, e2)))
      return {};
    if (det == T(0)) return {};  // the ray lies in the triangle's plane
  }

  // Scaled hit distance: t = t_scaled / det, tested for t > 0 without dividing.
  p0.z = sz * p0.z;
  p1.z = sz * p1.z;
  p2.z = sz * p2.z;
  const T t_scaled = e0 * p0.z + e1 * p1.z + e2 * p2.z;
  if (det < T(0) ? !(t_scaled < T(0)) : !(t_scaled > T(0))) return {};

  const T inv_det = T(1) / det;
  const T t = t_scaled * inv_det;
  // t > t_min (>= 0) tested on the t returned, also without a t_min: t_scaled's sign test
  // does not ensure t > 0 where the determinant overflows although every edge function is
  // finite (det = inf, 1 / det = 0 and t = t_scaled * 0 = 0: a hit at t = 0 with
  // barycentrics 0, 0, 0 for a triangle 2^-22 ahead; found by the near-overflow stratum of
  // extreme_scale, pinned in tests/kernels/triangle_test.cpp), nor where t underflows.
  if (!(t > bounds.t_min)) return {};
  // A determinant near the subnormal range overflows 1/det although the input is
  // finite (found by fuzzing: fuzz/corpus/triangle/woop_subnormal_determinant).
  return finite_or_miss(TriangleHit<T>{true, t, e0 * inv_det, e1 * inv_det, e2 * inv_det});
}

// woop_watertight's barycentric errors, derived (the claim b_accuracy), as for
// moller_trumbore_b_error_bounds. In the kernel's frame (translated by o, permuted so that z
// is d's largest component), the exact shear X = P.x + S_x P.z, Y = P.y + S_y P.z, with
// S_x = -d_x / d_z and S_y likewise, maps the ray onto the z axis; the exact barycentrics are
// b_i = E_i / E, E_i the 2D determinant of the other two vertices' (X, Y) and E = E_0 + E_1 +
// E_2 (a parallel projection keeps barycentrics).
//   Computed, p.x' = fl(P.x' + fl(s_x' P.z')), with one rounding in each of P.x', P.z' and
//   s_x': |p.x' - X| <= gamma(2) |P.x| + gamma(4) |S_x P.z| = dX; likewise dY.
//   e_i' = fl(fl(x_j' y_k') - fl(y_j' x_k')), or its sign-exact recomputation, which rounds
//   once: |e_i' - E_i| <= dX_j |Y_k| + |X_j| dY_k + dX_j dY_k + (the same for y_j x_k) +
//   gamma(2) (|x_j' y_k'| + |y_j' x_k'|) = dE_i.
//   det' = fl(fl(e_0' + e_1') + e_2'): |det' - E| <= sum dE_i + gamma(2) sum |e_i'| = dE,
//   and b_i' = e_i' * fl(1 / det'):
//     |b_i' - b_i| <= (dE_i + |b_i| dE) / (|E| - dE) + gamma(2) (|b_i| + that).
//   E is the sheared triangle's area: the z component of the sheared normal, (d . n) / d_z,
//   so |E| = |D| / |d_z| with |D| bounded below as for Moller-Trumbore's determinant.
namespace error_bound {
// What woop_watertight's bounds share, in the kernel's frame (see below): upper bounds on
// the exact edge functions |E_i| and on their computed errors dE_i, on the error of
// det' = fl(fl(e_0' + e_1') + e_2'), d_E, a lower bound on |E| (0 where none follows),
// and upper bounds on the exact Z_i = P_i.z / d_z, the sheared heights.
struct WoopTerms {
  std::array<double, 3> e_hi{}, de{}, z_hi{};
  double d_e = 0, e_lo = 0;
};
template <class T>
WoopTerms woop_terms(const geom::Ray<T>& ray, const geom::Triangle<T>& tri) {
  using std::abs;
  WoopTerms w;
  const V d = wide(ray.direction);
  const std::size_t kz = geom::max_dimension(ray.direction), kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  const double dz = abs(d[kz]);
  if (!(dz > 0)) return w;
  const double sx = abs(d[kx]) / dz * (1 + gd8), sy = abs(d[ky]) / dz * (1 + gd8);
  const double g2 = gamma<T>(2), g4 = gamma<T>(4);
  const V o = wide(ray.origin);
  const V p[3] = {wide(tri.v0) - o, wide(tri.v1) - o, wide(tri.v2) - o};
  double x[3], y[3], dx[3], dy[3];  // upper bounds on |X|, |Y|, dX, dY
  for (std::size_t i = 0; i < 3; ++i) {
    const double px = abs(p[i][kx]), py = abs(p[i][ky]), pz = abs(p[i][kz]);
    x[i] = (px + sx * pz) * (1 + gd8);
    y[i] = (py + sy * pz) * (1 + gd8);
    dx[i] = (g2 * px + g4 * sx * pz) * (1 + gd8);
    dy[i] = (g2 * py + g4 * sy * pz) * (1 + gd8);
    w.z_hi[i] = pz / dz * (1 + gd8);
  }
  double sum_de = 0, sum_e = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::size_t j = (i + 1) % 3, k = (i + 2) % 3;
    const double products = (x[j] + dx[j]) * (y[k] + dy[k]) + (y[j] + dy[j]) * (x[k] + dx[k]);
    w.de[i] = (dx[j] * y[k] + x[j] * dy[k] + dx[j] * dy[k] + dy[j] * x[k] + y[j] * dx[k] +
               dy[j] * dx[k] + g2 * products) *
              (1 + gd8);
    w.e_hi[i] = (x[j] * y[k] + y[j] * x[k]) * (1 + gd8);
    sum_de += w.de[i];
    sum_e += products * (1 + g2);
  }
  w.d_e = (sum_de + g2 * sum_e) * (1 + gd8);
  double s_d = 0;
  w.e_lo = mt_determinant(ray, tri, s_d) / dz * (1 - gd8);
  return w;
}
}  // namespace error_bound

template <class T>
std::array<double, 3> woop_watertight_b_error_bounds(const geom::Ray<T>& ray,
                                                     const geom::Triangle<T>& tri,
                                                     const std::array<double, 3>& b_exact) {
  using namespace error_bound;
  using std::abs;
  const WoopTerms w = woop_terms(ray, tri);
  const double u = unit_roundoff<T>, g2 = gamma<T>(2);
  if (!(w.e_lo > w.d_e)) return none;
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double b = abs(b_exact[i]) * (1 + 2 * u);
    const double a = (w.de[i] + b * w.d_e) / ((w.e_lo - w.d_e) * (1 - gd8));
    out[i] = (a + (b + a) * g2) * (1 + gd8);
  }
  return out;
}

// woop_watertight's t error, derived (the claim t_accuracy), in ULPs of T from the exact t
// correctly rounded, or UINT64_MAX where none follows. In the kernel's frame, as for its
// barycentrics above: t = T_s / E with T_s = sum E_i Z_i, Z_i = P_i.z / d_z.
//   z_i' = fl(fl(1 / d_z) fl(P_i.z)) = Z_i (1 + theta), |theta| <= gamma(3) (P_i.z' is one
//   rounded difference); t_scaled' = fl(fl(fl(e_0' z_0') + fl(e_1' z_1')) + fl(e_2' z_2'))
//   = sum e_i' z_i' (1 + theta_i), |theta_i| <= gamma(3); so
//     |t_scaled' - T_s| <= sum_i [dE_i |z_i'| + |E_i| gamma(3) |Z_i| + gamma(3) |e_i' z_i'|]
//   with |z_i'| <= |Z_i| (1 + gamma(3)) and |e_i'| <= |E_i| + dE_i; |T_s| = |t| |E|;
//   det' has |det' - E| <= d_E; and t' = t_scaled' * fl(1 / det') two roundings more:
//     |t' / t - 1| <= (1 + err / |T_s|) (1 + u)^2 / (1 - d_E / |E|) - 1,
//   when d_E < |E|.
template <class T>
std::uint64_t woop_watertight_t_error_ulps(const geom::Ray<T>& ray, const geom::Triangle<T>& tri,
                                           double t_exact) {
  using namespace error_bound;
  const WoopTerms w = woop_terms(ray, tri);
  const double u = unit_roundoff<T>, g3 = gamma<T>(3);
  if (!(w.e_lo > w.d_e)) return UINT64_MAX;
  double err = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double z = w.z_hi[i] * (1 + g3);
    err += w.de[i] * z + w.e_hi[i] * g3 * w.z_hi[i] + g3 * (w.e_hi[i] + w.de[i]) * z;
  }
  err *= 1 + gd8;
  const double ts = std::abs(t_exact) * (1 - 2 * u) * w.e_lo;
  if (!(ts > 0)) return UINT64_MAX;
  const double rel = (1 + err / ts) * (1 + u) * (1 + u) / (1 - w.d_e / w.e_lo) - 1;
  return ulps_of_relative<T>(rel * (1 + gd8));
}

// Claims, checked by property tests, fuzz targets and every campaign. moller_trumbore and
// woop_watertight claim t_accuracy and b_accuracy (their closed-form bounds above); buss
// claims t_accuracy_running and b_accuracy_running (its running error bounds, after its
// kernel). buss does not claim scaled_decisions: its Gram determinant a c - b^2 is a fourth power
// of the scale, which over- and underflows within wide_scale (measured: false hits and false misses
// at margins up to 1, in both scalars).
inline constexpr Claim buss_claims[] = {
    claims::finite_output,   claims::generic_decisions,  claims::parallel_decisions,
    claims::t_positive,      claims::grid_decisions,     claims::grid_values,
    claims::grid_boundaries, claims::t_accuracy_running, claims::b_accuracy_running};
inline constexpr Claim moller_trumbore_claims[] = {
    claims::finite_output,    claims::generic_decisions, claims::parallel_decisions,
    claims::scaled_decisions, claims::t_accuracy,        claims::b_accuracy,
    claims::t_positive,       claims::grid_decisions,    claims::grid_values,
    claims::grid_boundaries};
inline constexpr Claim woop_watertight_claims[] = {
    claims::finite_output,    claims::generic_decisions, claims::parallel_decisions,
    claims::scaled_decisions, claims::watertight,        claims::b_accuracy,
    claims::t_accuracy,       claims::t_positive,        claims::grid_decisions,
    claims::grid_values,      claims::grid_boundaries,   claims::axis_decisions};

}  // namespace rayrobust::kernels
