// Ray-Bezier patch kernels, for patches of any degree m x n (geom/bezier.hpp: 1 <= m, n <= 7,
// bicubic by default) and any scalar T (float and double are registered).
//
// Contract: the ray is {p + t u : t > 0}, u of any length; the patch is the closed set
// q([0, 1]^2) of geom/bezier.hpp. The result is the nearest t > 0 with q(u, v) = p + t d
// for some (u, v) in [0, 1]^2, with that (u, v). No epsilon is applied. A ray and a patch of
// degree m x n meet at the common roots of two polynomials of bidegree (m, n) (the patch in
// two planes through the ray), up to 2mn of them (the bihomogeneous Bezout number: 18 for a
// bicubic patch, Kajiya 1982; 2 for a bilinear one, a quadratic); no kernel here is exact, and
// none claims to find every root. A patch whose degrees are out of range is a miss (its net
// would be read past its storage). The exact semantics every kernel is judged by are in
// oracle/bezier_verdict.hpp.
//
// Bicubic patches are the reference: every kernel gives them, bit for bit, the results it
// gave before other degrees existed, in the normal build and the @fma one (the cubic
// Bernstein weights keep their closed forms, evaluate and de Casteljau their cubic code, and
// the loops over the net run in the same order). A direction of degree 1 is a straight line
// between its two rows of control points: de Casteljau halves it exactly in exact arithmetic,
// and clipping's hull along it is the segment between its two columns.
//
// Kernels:
//  - bezier_newton: the seed's method (slide 25), Newton's method on
//    F(u, v, t) = q(u, v) - (p + t d) = 0, the same 3 x 3 system at every degree, solved by
//    Cramer's rule at each step. Started from each of the 3 x 3 parameter points
//    (1/6, 1/2, 5/6)^2 whatever the degree (a patch of high degree can have more roots than
//    starts), t from the projection of q there on the ray (the coarse-grid guess); at most
//    newton_iterations steps; converged when a step moves u and v by at most
//    newton_tolerance<T> (2^6 unit roundoffs) and t by at most that relative to |t|. A
//    converged root is kept when it lies in [0, 1]^2 (closed) with t > 0; the nearest kept
//    root is the answer. `work` is the number of Newton steps over all starts; `gave_up` is
//    set when no start converged at all (the outcome no_convergence where the exact answer
//    is a hit).
//  - bezier_subdivision: recursive subdivision at u = v = 1/2 (de Casteljau), after the
//    seed; each sub-patch is culled by the bounding box of its (m + 1)(n + 1) control points
//    in ray space (the two coordinates across the ray, through two planes containing it, and
//    the one along it), which contains the sub-patch (convex hull property); nearest first, a
//    box whose least t is beyond the best hit is dropped. A sub-patch is final when its
//    control net is flat (every control point within subdivision_flatness<T> of the
//    bilinear interpolation of its corners, relative to the patch's size; a bilinear patch's
//    net is its corners, flat at once) or at subdivision_depth<T>; its final step is Newton
//    from its centre, then its corners (final_step). Both directions are halved at every
//    level, a straight one (degree 1) too. `work` is the depth of the deepest sub-patch
//    visited; `gave_up` is set when subdivision_box_budget sub-patches were visited.
//  - bezier_clipping: Bezier clipping (Nishita, Sederberg, Kakimoto 1990), below at the
//    kernel: the parameter square clipped along u and v in ray space (the hull of the points
//    (i / m, e_ij) along u, (j / n, e_ij) along v), split where a clip keeps over 80% of a
//    side, final at clipping_width<T> with subdivision's final step (and, where its Newton
//    does not converge by the step test, a root accepted by its residual).
//  - bezier_tessellate<N>: what many renderers do: the patch evaluated on an (N + 1)^2
//    grid, each of the N^2 quads two triangles, tested with woop_watertight (watertight
//    between the quads: neighbours share bit-identical grid points). Judged against the
//    true patch, so its false hits and misses are what the tessellation costs.
//
// Claims (at the end): finite_output, t_positive everywhere; bezier_domain for Newton and
// subdivision (no hit outside the square); the rest measured, with reasons beside the lists.
//
// Known failure modes (measured on bicubic patches, not claimed):
//  - Newton converges to a root outside the square, or to none, near silhouettes (grazing)
//    and where the Jacobian is singular (collapsed edges, degenerate); from 9 starts it can
//    miss the nearest of several roots (multiple_roots).
//  - Subdivision's culling is exact only in exact arithmetic: the ray-space box is rounded
//    (a root within rounding of a box's edge, near silhouettes and boundaries, can be culled),
//    and the final Newton can converge outside the widened square near silhouettes.
//  - Tessellation hits the chords' surface, not the patch's: false hits and misses within
//    the chord error (about 1/N^2 of the curvature) of the silhouette and the boundary.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <type_traits>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/bezier.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/hit.hpp"
#include "rayrobust/kernels/triangle.hpp"

namespace rayrobust::kernels {

template <class T>
struct BezierHit {
  bool hit = false;
  T t{};
  T u{}, v{};
  // Newton steps, or the deepest subdivision level, spent on the case (verify keeps their
  // distribution); whether the kernel gave up (its budget ran out without an answer).
  int work = 0;
  bool gave_up = false;
};

// A hit whose t, u or v is not finite is a miss (kernels/hit.hpp's rule), keeping the work.
template <class T>
constexpr BezierHit<T> finite_or_miss(const BezierHit<T>& h) {
  using std::isfinite;
  if (!(isfinite(h.t) && isfinite(h.u) && isfinite(h.v)))
    return {false, T(0), T(0), T(0), h.work, h.gave_up};
  return h;
}

namespace bezier_detail {

using geom::Vec3;

inline constexpr int max_degree = geom::BezierPatch<float>::max_degree;
// Weights per control point along one direction: B^k_0 .. B^k_k, zero past k.
template <class T>
using Weights = std::array<T, max_degree + 1>;

// Whether both degrees are in 1 .. max_degree: the kernels read the net through them.
template <class T>
constexpr bool valid_degrees(const geom::BezierPatch<T>& b) {
  return geom::BezierPatch<T>::valid_degree(b.degree_u) &&
         geom::BezierPatch<T>::valid_degree(b.degree_v);
}

// The cubic Bernstein weights at s, (1 - s)^3, 3 s (1 - s)^2, 3 s^2 (1 - s), s^3, and their
// derivatives 3 (B^2_(i-1) - B^2_i) expanded: the closed forms the bicubic results are
// pinned to, bit for bit.
template <class T>
constexpr std::array<T, 4> cubic_bernstein(T s) {
  const T r = T(1) - s;
  return {r * r * r, T(3) * s * r * r, T(3) * s * s * r, s * s * s};
}
template <class T>
constexpr std::array<T, 4> cubic_bernstein_derivative(T s) {
  const T r = T(1) - s;
  return {T(-3) * r * r, T(3) * r * (r - T(2) * s), T(3) * s * (T(2) * r - s), T(3) * s * s};
}

// The cubic's four weights as Weights, zero past them.
template <class T>
constexpr Weights<T> padded(const std::array<T, 4>& c) {
  Weights<T> w{};
  std::copy(c.begin(), c.end(), w.begin());
  return w;
}

// The Bernstein weights of degree k (0 .. max_degree) at s: cubic, the closed forms; other
// degrees, the triangle of the recurrence B^d_i = (1 - s) B^(d-1)_i + s B^(d-1)_(i-1) from
// B^0_0 = 1 (de Casteljau's, Farin, "Curves and Surfaces for CAGD", ch. 5), in place from
// the top. For s in [0, 1] every step is a convex combination of nonnegative terms (no
// cancellation), and at s = 0 or 1 the weights are exactly a unit vector, at every degree:
// a boundary curve evaluates from its own row or column alone.
template <class T>
constexpr Weights<T> bernstein(int k, T s) {
  if (k == 3) return padded(cubic_bernstein(s));
  Weights<T> w{};
  const T r = T(1) - s;
  w[0] = T(1);
  for (int d = 1; d <= k; ++d) {
    w[std::size_t(d)] = s * w[std::size_t(d - 1)];
    for (int i = d - 1; i >= 1; --i)
      w[std::size_t(i)] = r * w[std::size_t(i)] + s * w[std::size_t(i - 1)];
    w[0] = r * w[0];
  }
  return w;
}
// Their derivatives, k (B^(k-1)_(i-1) - B^(k-1)_i) (B^(k-1)_(-1) = B^(k-1)_k = 0); cubic, the
// closed forms.
template <class T>
constexpr Weights<T> bernstein_derivative(int k, T s) {
  if (k == 3) return padded(cubic_bernstein_derivative(s));
  Weights<T> w{};
  const Weights<T> b = bernstein(k - 1, s);
  w[0] = T(-k) * b[0];
  for (int i = 1; i < k; ++i)
    w[std::size_t(i)] = T(k) * (b[std::size_t(i - 1)] - b[std::size_t(i)]);
  w[std::size_t(k)] = T(k) * b[std::size_t(k - 1)];
  return w;
}

// q(u, v) and its partial derivatives. The degrees must be valid (valid_degrees).
template <class T>
struct Evaluation {
  Vec3<T> q, qu, qv;
};
// The sums over the net, i = 0 .. m (weights bu, du along u) by j = 0 .. n (bv, dv along
// v), row by row.
template <class T, class W>
constexpr Evaluation<T> weigh(const geom::BezierPatch<T>& b, int m, int n, const W& bu, const W& du,
                              const W& bv, const W& dv) {
  Evaluation<T> e{};
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= n; ++j) {
      const Vec3<T>& p = b.point(i, j);
      e.q = e.q + (bu[std::size_t(i)] * bv[std::size_t(j)]) * p;
      e.qu = e.qu + (du[std::size_t(i)] * bv[std::size_t(j)]) * p;
      e.qv = e.qv + (bu[std::size_t(i)] * dv[std::size_t(j)]) * p;
    }
  return e;
}
template <class T>
constexpr Evaluation<T> evaluate(const geom::BezierPatch<T>& b, T u, T v) {
  // Bicubic: fixed bounds and the closed forms' own arrays, the code the bicubic results
  // were made with. Under contraction (the @fma build) the compiler's choice of which
  // product to fuse follows the code's shape, so only that shape keeps those results too.
  if (b.bicubic())
    return weigh(b, 3, 3, cubic_bernstein(u), cubic_bernstein_derivative(u), cubic_bernstein(v),
                 cubic_bernstein_derivative(v));
  const int m = b.degree_u, n = b.degree_v;
  return weigh(b, m, n, bernstein(m, u), bernstein_derivative(m, u), bernstein(n, v),
               bernstein_derivative(n, v));
}

// One Newton step on q(u, v) - p - t d = 0: the 3 x 3 system [qu qv -d] (du dv dt)^T = -F,
// by Cramer's rule. False where the Jacobian's determinant is zero or not finite.
template <class T>
constexpr bool newton_step(const geom::Ray<T>& ray, const geom::BezierPatch<T>& b, T& u, T& v, T& t,
                           T& du, T& dv, T& dt) {
  const auto e = evaluate(b, u, v);
  const Vec3<T> f = e.q - (ray.origin + t * ray.direction);
  const Vec3<T> m = -ray.direction;
  const T det = dot(e.qu, cross(e.qv, m));
  if (!(det != T(0)) || !std::isfinite(det)) return false;
  du = -dot(f, cross(e.qv, m)) / det;
  dv = -dot(e.qu, cross(f, m)) / det;
  dt = -dot(e.qu, cross(e.qv, f)) / det;
  u += du;
  v += dv;
  t += dt;
  return std::isfinite(u) && std::isfinite(v) && std::isfinite(t);
}

// Newton's convergence test: steps of at most 2^6 unit roundoffs.
template <class T>
constexpr T newton_tolerance = T(64) * std::numeric_limits<T>::epsilon() / T(2);
inline constexpr int newton_iterations = 24;

enum class NewtonResult { inside, outside, none };

// Newton from (u, v) with t from the projection of q(u, v) on the ray: converged inside
// [0, 1]^2 with t > 0 (`keep_outside`: anywhere with t > 0), converged elsewhere, or not
// converged within `iterations` steps. Counts its steps into `work`.
template <class T>
constexpr NewtonResult newton_from(const geom::Ray<T>& ray, const geom::BezierPatch<T>& b, T& u,
                                   T& v, T& t, int iterations, int& work, bool keep_outside) {
  const T dd = dot(ray.direction, ray.direction);
  t = dot(ray.direction, evaluate(b, u, v).q - ray.origin) / dd;
  for (int k = 0; k < iterations; ++k) {
    T du{}, dv{}, dt{};
    ++work;
    if (!newton_step(ray, b, u, v, t, du, dv, dt)) return NewtonResult::none;
    const T tol = newton_tolerance<T>;
    if (std::abs(du) <= tol && std::abs(dv) <= tol && std::abs(dt) <= tol * std::abs(t)) {
      const bool in_square = u >= T(0) && u <= T(1) && v >= T(0) && v <= T(1);
      return t > T(0) && (in_square || keep_outside) ? NewtonResult::inside : NewtonResult::outside;
    }
  }
  return NewtonResult::none;
}

}  // namespace bezier_detail

// bezier_newton's deliberate defect (bezier.wrong.newton_outside_domain): a converged root
// is kept wherever its (u, v) lies, a root of the polynomial surface beyond the patch.
enum class BezierNewtonDefect { none, outside_domain };

template <class T, BezierNewtonDefect defect = BezierNewtonDefect::none>
constexpr BezierHit<T> bezier_newton(const geom::Ray<T>& ray, const geom::BezierPatch<T>& b) {
  using namespace bezier_detail;
  if (!valid_degrees(b)) return {};
  constexpr T starts[3] = {T(1) / T(6), T(0.5), T(5) / T(6)};
  BezierHit<T> best;
  bool converged = false;
  for (const T u0 : starts)
    for (const T v0 : starts) {
      T u = u0, v = v0, t{};
      const auto r = newton_from(ray, b, u, v, t, newton_iterations, best.work,
                                 defect == BezierNewtonDefect::outside_domain);
      converged = converged || r != NewtonResult::none;
      if (r == NewtonResult::inside && (!best.hit || t < best.t)) {
        best.hit = true;
        best.t = t;
        best.u = u;
        best.v = v;
      }
    }
  best.gave_up = !converged;
  return finite_or_miss(best);
}

// Subdivision's parameters: depth 14 (float) or 22 (double) halvings per direction, a
// flatness of 2^-12 (float) or 2^-24 (double) of the patch's size (Newton from a sub-patch
// that flat converges in a few steps), at most 8 final Newton steps, and a budget of 4096
// sub-patches.
template <class T>
inline constexpr int subdivision_depth = std::is_same_v<T, float> ? 14 : 22;
template <class T>
inline constexpr T subdivision_flatness = std::is_same_v<T, float> ? T(0x1p-12) : T(0x1p-24);
inline constexpr int polish_iterations = 8;
inline constexpr int subdivision_box_budget = 4096;

// bezier_subdivision's deliberate defect (bezier.wrong.corner_bbox): sub-patches culled by
// the box of their four corners only, which a bulging patch leaves.
enum class BezierSubdivisionDefect { none, corner_bbox };

namespace bezier_detail {

// A sub-patch: its control points and its parameter square [u0, u0 + w] x [v0, v0 + w].
template <class T>
struct SubPatch {
  geom::BezierPatch<T> b;
  T u0, v0, w;
  int depth;
};

// de Casteljau at s along u (along_u) or v: the parts over [0, s] and [s, 1], of b's degrees.
// Each row across is a curve of degree k along the split; level l of its triangle,
// x^l_i = (1 - s) x^(l-1)_i + s x^(l-1)_(i+1), gives lo its l-th point (x^l_0) and hi its
// (k - l)-th (x^l_(k-l)). Cubic: the triangle unrolled (b0 .. d0), as the bicubic results
// were made (the same operations as the loop; kept for the @fma build, as evaluate's). lo
// and hi must be zero past b's points (default or copies of b): they stay so.
template <class T>
constexpr void split_at(const geom::BezierPatch<T>& b, bool along_u, T s, geom::BezierPatch<T>& lo,
                        geom::BezierPatch<T>& hi) {
  const T a = T(1) - s;
  const int k = along_u ? b.degree_u : b.degree_v, across = along_u ? b.degree_v : b.degree_u;
  lo.degree_u = hi.degree_u = b.degree_u, lo.degree_v = hi.degree_v = b.degree_v;
  for (int r = 0; r <= across; ++r) {
    auto at = [&](const geom::BezierPatch<T>& x, int i) -> const Vec3<T>& {
      return along_u ? x.point(i, r) : x.point(r, i);
    };
    auto set = [&](geom::BezierPatch<T>& x, int i, const Vec3<T>& p) {
      (along_u ? x.point(i, r) : x.point(r, i)) = p;
    };
    if (k == 3) {
      const Vec3<T> a0 = at(b, 0), a1 = at(b, 1), a2 = at(b, 2), a3 = at(b, 3);
      const Vec3<T> b0 = a * a0 + s * a1, b1 = a * a1 + s * a2, b2 = a * a2 + s * a3;
      const Vec3<T> c0 = a * b0 + s * b1, c1 = a * b1 + s * b2;
      const Vec3<T> d0 = a * c0 + s * c1;
      set(lo, 0, a0), set(lo, 1, b0), set(lo, 2, c0), set(lo, 3, d0);
      set(hi, 0, d0), set(hi, 1, c1), set(hi, 2, b2), set(hi, 3, a3);
      continue;
    }
    std::array<Vec3<T>, max_degree + 1> x;
    for (int i = 0; i <= k; ++i) x[std::size_t(i)] = at(b, i);
    set(lo, 0, x[0]), set(hi, k, x[std::size_t(k)]);
    for (int l = 1; l <= k; ++l) {
      for (int i = 0; i + l <= k; ++i)
        x[std::size_t(i)] = a * x[std::size_t(i)] + s * x[std::size_t(i + 1)];
      set(lo, l, x[0]), set(hi, k - l, x[std::size_t(k - l)]);
    }
  }
}
// The two halves.
template <class T>
constexpr void split(const geom::BezierPatch<T>& b, bool along_u, geom::BezierPatch<T>& lo,
                     geom::BezierPatch<T>& hi) {
  split_at(b, along_u, T(0.5), lo, hi);
}

// The ray's frame: two vectors across d (n1 = d x e_k for the axis e_k least along d, and
// n2 = d x n1), so that a point x is on the ray's line iff n1.(x - p) = n2.(x - p) = 0. Made
// from d scaled by a power of two (exact) to a largest component in [1, 2): n2 grows as
// |d|^2, and products of distances (clipping's) square that again, past a float's range
// from |d| = 2^32 on (measured: clipping's false misses on generic float, |d| = 2^46). The
// scale changes no sign of a distance (every one is scaled alike).
template <class T>
struct RayFrame {
  Vec3<T> n1, n2;
  explicit constexpr RayFrame(Vec3<T> d) {
    if (const T m = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
        m > T(0) && std::isfinite(m)) {
      const int k = std::ilogb(m);
      d = {std::ldexp(d.x, -k), std::ldexp(d.y, -k), std::ldexp(d.z, -k)};
    }
    const T ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    const Vec3<T> e = ax <= ay && ax <= az ? Vec3<T>{1, 0, 0}
                      : ay <= az           ? Vec3<T>{0, 1, 0}
                                           : Vec3<T>{0, 0, 1};
    n1 = cross(d, e);
    n2 = cross(d, n1);
  }
};

// Whether the box in ray space of `points` (each as n1.(x - p), n2.(x - p), d.(x - p))
// contains a point of the ray's line with d.(x - p) in (0, best_h): the cull test.
template <class T>
constexpr bool ray_box_meets(const geom::Ray<T>& ray, const RayFrame<T>& f,
                             std::span<const Vec3<T>> points, T best_h) {
  T lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<T>::infinity(), hi[k] = -lo[k];
  for (const auto& x : points) {
    const Vec3<T> r = x - ray.origin;
    const T c[3] = {dot(f.n1, r), dot(f.n2, r), dot(ray.direction, r)};
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
  }
  // NaN bounds compare false: such a box is kept, and its final step answers.
  return !(lo[0] > T(0) || hi[0] < T(0) || lo[1] > T(0) || hi[1] < T(0) || hi[2] <= T(0) ||
           lo[2] >= best_h);
}

// Whether every control point P_ij is within `tolerance` (per coordinate) of the bilinear
// interpolation of the corners at its parameter point (i / m, j / n), where a degree-1 net
// with those corners would put it (a bilinear patch is flat at once).
template <class T>
constexpr bool flat(const geom::BezierPatch<T>& b, T tolerance) {
  const int m = b.degree_u, n = b.degree_v;
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= n; ++j) {
      const T s = T(i) / T(m), r = T(j) / T(n);
      const Vec3<T> bilinear = ((T(1) - s) * (T(1) - r)) * b.point(0, 0) +
                               (s * (T(1) - r)) * b.point(m, 0) + ((T(1) - s) * r) * b.point(0, n) +
                               (s * r) * b.point(m, n);
      const Vec3<T> e = b.point(i, j) - bilinear;
      if (!(std::max({std::abs(e.x), std::abs(e.y), std::abs(e.z)}) <= tolerance)) return false;
    }
  return true;
}

// The patch's size: its control points' largest coordinate extent.
template <class T>
constexpr T size_of(const geom::BezierPatch<T>& b) {
  T extent = 0;
  for (int k = 0; k < 3; ++k) {
    T lo = b.net[0][k], hi = lo;
    for (const auto& p : b.used()) lo = std::min(lo, p[k]), hi = std::max(hi, p[k]);
    extent = std::max(extent, hi - lo);
  }
  return extent;
}

// A quad's two triangles are (c00, c10, c11) and (c00, c11, c01); a hit on triangle k with
// barycentrics b1, b2 (of its second and third vertices) is at the quad's (u, v).
template <class T>
constexpr std::array<T, 2> quad_parameters(int k, const TriangleHit<T>& h) {
  return k == 0 ? std::array<T, 2>{h.b1 + h.b2, h.b2} : std::array<T, 2>{h.b1, h.b1 + h.b2};
}

// The final step on a flat sub-patch: Newton on the whole patch (at most polish_iterations
// steps, newton_tolerance's test) from the sub-patch's centre, then, if that did not
// converge within the sub-patch's square widened by a quarter of its width on each side, from
// its four corners; the first root found in that window is the answer, else the nearest
// root found elsewhere in [0, 1]^2 (with t > 0 both: a genuine root either way). Newton
// rather than the corners' two triangles: sub-patches flattened at different depths meet at
// T-junctions, whose triangles leave cracks (measured: 8 false misses in 2000 float generic
// cases); the corners: between two close roots Newton from each centre can converge to the
// other's (measured: 9 false misses in 2000 double generic cases from the centre alone).
template <class T>
constexpr BezierHit<T> final_step(const geom::Ray<T>& ray, const geom::BezierPatch<T>& whole,
                                  const SubPatch<T>& s, int& work) {
  const T starts[5][2] = {{s.u0 + s.w / T(2), s.v0 + s.w / T(2)},
                          {s.u0, s.v0},
                          {s.u0 + s.w, s.v0},
                          {s.u0, s.v0 + s.w},
                          {s.u0 + s.w, s.v0 + s.w}};
  const T slack = s.w / T(4);
  BezierHit<T> elsewhere;
  for (const auto& start : starts) {
    T u = start[0], v = start[1], t{};
    if (newton_from(ray, whole, u, v, t, polish_iterations, work, false) != NewtonResult::inside)
      continue;
    if (u >= s.u0 - slack && u <= s.u0 + s.w + slack && v >= s.v0 - slack &&
        v <= s.v0 + s.w + slack)
      return {true, t, u, v};
    if (!elsewhere.hit || t < elsewhere.t) elsewhere = {true, t, u, v};
  }
  return elsewhere;
}

}  // namespace bezier_detail

template <class T, BezierSubdivisionDefect defect = BezierSubdivisionDefect::none>
constexpr BezierHit<T> bezier_subdivision(const geom::Ray<T>& ray, const geom::BezierPatch<T>& b) {
  using namespace bezier_detail;
  if (!valid_degrees(b)) return {};
  const RayFrame<T> frame(ray.direction);
  const T tolerance = subdivision_flatness<T> * size_of(b);
  const T dd = dot(ray.direction, ray.direction);
  BezierHit<T> best;
  T best_h = std::numeric_limits<T>::infinity();
  // Depth first, the nearer half first; the stack holds at most 3 per level.
  std::array<SubPatch<T>, 3 * 2 * subdivision_depth<T> + 4> stack;
  std::size_t top = 0;
  stack[top++] = {b, T(0), T(0), T(1), 0};
  int visited = 0;
  while (top > 0) {
    // Read in place (a sub-patch of degree 7 is 64 points): the children below are made
    // from s before the first of them is pushed over its slot.
    const SubPatch<T>& s = stack[--top];
    if (++visited > subdivision_box_budget) {
      best.gave_up = !best.hit;
      break;
    }
    best.work = std::max(best.work, s.depth);
    const int m = s.b.degree_u, n = s.b.degree_v;
    const std::array<Vec3<T>, 4> corners{s.b.point(0, 0), s.b.point(m, 0), s.b.point(0, n),
                                         s.b.point(m, n)};
    const bool culled = defect == BezierSubdivisionDefect::corner_bbox
                            ? !ray_box_meets<T>(ray, frame, corners, best_h)
                            : !ray_box_meets(ray, frame, s.b.used(), best_h);
    if (culled) continue;
    if (s.depth >= subdivision_depth<T> || flat(s.b, tolerance)) {
      int polish = 0;
      const auto h = final_step(ray, b, s, polish);
      if (h.hit && (!best.hit || h.t < best.t)) {
        best = {true, h.t, h.u, h.v, best.work, false};
        best_h = h.t * dd;
      }
      continue;
    }
    // Four children: split along u, then each half along v.
    const T w = s.w * T(0.5);
    SubPatch<T> kids[4] = {{{}, s.u0, s.v0, w, s.depth + 1},
                           {{}, s.u0, s.v0 + w, w, s.depth + 1},
                           {{}, s.u0 + w, s.v0, w, s.depth + 1},
                           {{}, s.u0 + w, s.v0 + w, w, s.depth + 1}};
    {
      geom::BezierPatch<T> lo, hi;
      split(s.b, true, lo, hi);
      split(lo, false, kids[0].b, kids[1].b);
      split(hi, false, kids[2].b, kids[3].b);
    }
    // Pushed farthest first (by the least d.(x - p) of each child's control points), so the
    // nearest is taken next.
    T key[4];
    for (int k = 0; k < 4; ++k) {
      key[k] = std::numeric_limits<T>::infinity();
      for (const auto& p : kids[k].b.used())
        key[k] = std::min(key[k], dot(ray.direction, p - ray.origin));
    }
    int order[4] = {0, 1, 2, 3};
    std::sort(order, order + 4, [&](int x, int y) { return key[x] > key[y]; });
    for (const int k : order) stack[top++] = kids[k];
  }
  return finite_or_miss(best);
}

// Bezier clipping's parameters: a sub-patch is final when its parameter square is at most
// clipping_width<T> wide in both directions (2^-12 float, 2^-24 double: Newton from there
// converges in a step or two); a clip that keeps over 80% of a side splits the sub-patch in
// two along it (Nishita, Sederberg, Kakimoto 1990, sec. 4); at most clipping_budget clips.
template <class T>
inline constexpr T clipping_width = std::is_same_v<T, float> ? T(0x1p-12) : T(0x1p-24);
inline constexpr int clipping_budget = 4096;

namespace bezier_detail {

// The sub-patch of b over [s0, s1] along u (along_u) or v, s0 < s1 in [0, 1]: de Casteljau
// at s1, then at s0 / s1 of the lower part.
template <class T>
constexpr geom::BezierPatch<T> restrict_to(const geom::BezierPatch<T>& b, bool along_u, T s0,
                                           T s1) {
  geom::BezierPatch<T> lo = b, hi = b, rest = b;
  if (s1 < T(1)) split_at(b, along_u, s1, lo, rest);
  if (!(s0 > T(0))) return lo;
  split_at(lo, along_u, s0 / s1, rest, hi);
  return hi;
}

// The clip along u (along_u) or v of a patch of degrees m x n given in ray space by its
// control points' (n1.(x - p), n2.(x - p)) (row by row, as the net): the distances e_ij of
// the points from the line through the origin along the patch's other direction (the sum of
// its two boundary chords that way), and the part [lo, hi] of [0, 1] where the convex hull
// of the points (i / k, e_ij) meets e = 0, i = 0 .. k the index along the clip, k its degree
// (the hull of the graphs of e over every fixed other parameter: e along the clip is a
// polynomial of degree k with Bernstein coefficients e_ij). The hull's meet with
// the axis is spanned by the points on it and the crossings of segments between points of
// opposite signs; per abscissa only the least and the greatest e count. False where every
// e has one strict sign (no root) or a distance is not finite.
// `error`: a bound on the error of each ray-space coordinate (one per coordinate: the
// frame's two normals differ in length by a factor |d|); each distance
// is widened by its own (its products and sum, and the coordinates' error), so a root within
// rounding of the hull's edge is kept (after Efremov, Havran, Seidel 2005, who widen the
// clip for the same reason).
template <class T>
constexpr bool clip(std::span<const std::array<T, 2>> ray_space, int m, int n, bool along_u,
                    const std::array<T, 2>& error, T& lo, T& hi) {
  // pt(i, j): i along the clip (0 .. k), j across it (0 .. c).
  const int k = along_u ? m : n, c = along_u ? n : m;
  const auto pt = [&](int i, int j) -> const std::array<T, 2>& {
    return ray_space[std::size_t(along_u ? (n + 1) * i + j : (n + 1) * j + i)];
  };
  // The other direction: from the first to the last control point across, on both borders;
  // and the clipped one, the same way.
  const T lx = pt(0, c)[0] - pt(0, 0)[0] + pt(k, c)[0] - pt(k, 0)[0];
  const T ly = pt(0, c)[1] - pt(0, 0)[1] + pt(k, c)[1] - pt(k, 0)[1];
  const T ax = pt(k, 0)[0] - pt(0, 0)[0] + pt(k, c)[0] - pt(0, c)[0];
  const T ay = pt(k, 0)[1] - pt(0, 0)[1] + pt(k, c)[1] - pt(0, c)[1];
  // The line's normal (-ly, lx). Where the other direction is short beside the clipped one
  // (a strip, narrow across: its chords are mostly rounding), the clipped direction itself,
  // so the distance still follows the clipped parameter; where both are zero, the first axis.
  const T ll = std::abs(lx) + std::abs(ly), la = std::abs(ax) + std::abs(ay);
  const bool strip = ll <= T(0x1p-8) * la;
  T nx = strip ? ax : -ly, ny = strip ? ay : lx;
  if (nx == T(0) && ny == T(0)) nx = T(1);
  T emin[max_degree + 1], emax[max_degree + 1];
  for (int i = 0; i <= k; ++i) {
    emin[i] = std::numeric_limits<T>::infinity(), emax[i] = -emin[i];
    for (int j = 0; j <= c; ++j) {
      const T a = nx * pt(i, j)[0], b = ny * pt(i, j)[1];
      const T e = a + b;
      if (!std::isfinite(e)) return false;
      constexpr T u = std::numeric_limits<T>::epsilon() / 2;
      const T widen = std::abs(nx) * error[0] + std::abs(ny) * error[1] +
                      T(4) * u * (std::abs(a) + std::abs(b));
      emin[i] = std::min(emin[i], e - widen), emax[i] = std::max(emax[i], e + widen);
    }
  }
  lo = std::numeric_limits<T>::infinity(), hi = -lo;
  const auto take = [&](T s) { lo = std::min(lo, s), hi = std::max(hi, s); };
  for (int i = 0; i <= k; ++i)
    if (emin[i] <= T(0) && emax[i] >= T(0)) take(T(i) / T(k));
  for (int i = 0; i <= k; ++i)
    for (int l = i + 1; l <= k; ++l)
      for (const T a : {emin[i], emax[i]})
        for (const T b : {emin[l], emax[l]})
          if ((a < T(0) && b > T(0)) || (a > T(0) && b < T(0))) {
            const T s = (T(i) + T(l - i) * (a / (a - b))) / T(k);
            take(std::clamp(s, T(i) / T(k), T(l) / T(k)));
          }
  if (!(lo <= hi)) return false;
  // The hull's crossings are rounded: widened by a few ulps of 1, inside [0, 1].
  const T slack = T(8) * std::numeric_limits<T>::epsilon();
  lo = std::max(T(0), lo - slack), hi = std::min(T(1), hi + slack);
  return true;
}

// Whether (u, v, t), finite, is in [0, 1]^2 with t > 0 and its residual q(u, v) - (p + t d) is
// within rounding: each coordinate at most 16 unit roundoffs of the magnitudes that make it
// (the patch's largest coordinate, the origin's, and |t| times the direction's).
template <class T>
constexpr bool within_rounding(const geom::Ray<T>& ray, const geom::BezierPatch<T>& b, T u, T v,
                               T t) {
  if (!(u >= T(0) && u <= T(1) && v >= T(0) && v <= T(1) && t > T(0) && std::isfinite(t)))
    return false;
  const auto largest = [](const Vec3<T>& x) {
    return std::max({std::abs(x.x), std::abs(x.y), std::abs(x.z)});
  };
  T pmax = 0;
  for (const auto& q : b.used()) pmax = std::max(pmax, largest(q));
  constexpr T unit = std::numeric_limits<T>::epsilon() / 2;
  const T floor =
      T(16) * unit * (pmax + largest(ray.origin) + std::abs(t) * largest(ray.direction));
  return largest(evaluate(b, u, v).q - (ray.origin + t * ray.direction)) <= floor;
}

}  // namespace bezier_detail

// Bezier clipping (T. Nishita, T. W. Sederberg, M. Kakimoto, "Ray tracing trimmed rational
// surface patches", SIGGRAPH 1990): the patch is taken into ray space (its control points'
// distances from two planes through the ray, RayFrame), where a hit is a zero of both
// coordinates; each step clips the parameter square along u, then along v, to the part
// where the convex hull of the control points' distances from a line through the origin
// (along the patch's other direction) meets zero (clip), and a clip that keeps over 80% of
// a side splits the sub-patch in two instead (several roots, or a silhouette; along the
// side that keeps more of the square). Nearest
// first (by the least d.(x - p) of a sub-patch's control points); a sub-patch whose every
// control point is behind the origin or beyond the best hit is dropped. A sub-patch at most
// clipping_width<T> wide both ways, or within rounding of the ray everywhere, is final:
// subdivision's final_step on the square holding it (Newton on the whole patch from its
// centre, then its corners), and where that does not converge by its step test, Newton from
// the rectangle's centre with the root accepted by its residual (within rounding, in the
// square). Rounding is absorbed by widening each distance by its error bound, in the spirit
// of Efremov, Havran and Seidel 2005 (not their scheme). `work` is the number of clips;
// `gave_up` when the budget ran out with no hit.
template <class T>
constexpr BezierHit<T> bezier_clipping(const geom::Ray<T>& ray, const geom::BezierPatch<T>& b) {
  using namespace bezier_detail;
  if (!valid_degrees(b)) return {};
  const RayFrame<T> frame(ray.direction);
  const T dd = dot(ray.direction, ray.direction);
  BezierHit<T> best;
  T best_h = std::numeric_limits<T>::infinity();
  struct Part {
    geom::BezierPatch<T> b;
    T u0, u1, v0, v1;
    int steps;  // de Casteljau restrictions and halvings that made b from the patch
  };
  // The patch's largest coordinate, and the frame's normals' sizes (1-norms).
  T pmax = 0;
  for (const auto& q : b.used())
    pmax = std::max({pmax, std::abs(q.x), std::abs(q.y), std::abs(q.z)});
  const auto norm1 = [](const Vec3<T>& n) { return std::abs(n.x) + std::abs(n.y) + std::abs(n.z); };
  const T n_size[2] = {norm1(frame.n1), norm1(frame.n2)};
  // Depth first; each split pushes two.
  std::array<Part, 2 * 64 + 4> stack;
  std::size_t top = 0;
  stack[top++] = {b, T(0), T(1), T(0), T(1), 0};
  while (top > 0) {
    Part s = stack[--top];
    bool dropped = false, split_it = false;
    bool split_u = false;
    for (int pass = 0; pass < 64 && !dropped && !split_it; ++pass) {
      if (best.work >= clipping_budget) {
        best.gave_up = !best.hit;
        return finite_or_miss(best);
      }
      // Ray space, and the cull by t.
      // The coordinates' error: each control point off its exact value by about 4 unit
      // roundoffs of pmax per step that made it (de Casteljau's convex combinations), the
      // difference from the origin and the dot product by 4 of their magnitude.
      constexpr T unit = std::numeric_limits<T>::epsilon() / 2;
      // (Every sub-patch has the patch's degrees: rs holds its (m + 1)(n + 1) points.)
      std::array<std::array<T, 2>, geom::BezierPatch<T>::capacity> storage{};
      const std::span<std::array<T, 2>> rs(storage.data(), b.count());
      T magnitude = 0;
      T hmin = std::numeric_limits<T>::infinity(), hmax = -hmin;
      for (std::size_t k = 0; k < rs.size(); ++k) {
        const Vec3<T> r = s.b.net[k] - ray.origin;
        magnitude = std::max({magnitude, std::abs(r.x), std::abs(r.y), std::abs(r.z)});
        rs[k] = {dot(frame.n1, r), dot(frame.n2, r)};
        const T h = dot(ray.direction, r);
        hmin = std::min(hmin, h), hmax = std::max(hmax, h);
      }
      if (hmax <= T(0) || hmin >= best_h) {
        dropped = true;
        break;
      }
      if (s.u1 - s.u0 <= clipping_width<T> && s.v1 - s.v0 <= clipping_width<T>) break;
      std::array<T, 2> error{};
      for (int k = 0; k < 2; ++k)
        error[k] = n_size[k] * unit * (T(4) * T(s.steps + 1) * pmax + T(4) * (magnitude + pmax));
      // A sub-patch within 64 times that of the ray everywhere is as small as clipping can
      // tell (far origins): final.
      bool within = true;
      for (const auto& x : rs)
        within = within && std::abs(x[0]) <= T(64) * error[0] && std::abs(x[1]) <= T(64) * error[1];
      if (within) break;
      // The ray-space box first: a sub-patch off to one side of the ray in either
      // coordinate (beyond the error) is dropped whatever the clips' lines.
      {
        T lo0 = rs[0][0], hi0 = lo0, lo1 = rs[0][1], hi1 = lo1;
        for (const auto& x : rs)
          lo0 = std::min(lo0, x[0]), hi0 = std::max(hi0, x[0]), lo1 = std::min(lo1, x[1]),
          hi1 = std::max(hi1, x[1]);
        if (lo0 > error[0] || hi0 < -error[0] || lo1 > error[1] || hi1 < -error[1]) {
          dropped = true;
          break;
        }
      }
      ++best.work;
      // Along u, then v; a side already narrow enough is not clipped. Where neither clip
      // keeps under 80% of its side, the split is along the side that keeps more of the
      // parameter square (a clip across a narrow strip says little: the strip's curvature
      // along its length swamps it).
      T kept_most = 0;
      for (const bool along_u : {true, false}) {
        const T width = along_u ? s.u1 - s.u0 : s.v1 - s.v0;
        if (width <= clipping_width<T>) continue;
        T lo{}, hi{};
        if (!clip<T>(rs, b.degree_u, b.degree_v, along_u, error, lo, hi)) {
          dropped = true;
          break;
        }
        if (hi - lo > T(0.8)) {
          if ((hi - lo) * width > kept_most) kept_most = (hi - lo) * width, split_u = along_u;
          split_it = true;
          continue;
        }
        s.b = restrict_to(s.b, along_u, lo, hi);
        s.steps += 2;
        T& a = along_u ? s.u0 : s.v0;
        T& z = along_u ? s.u1 : s.v1;
        const T a0 = a;
        a = a0 + lo * width, z = a0 + hi * width;
        split_it = false;
        // The other side's distances move with the restriction: recomputed next pass.
        break;
      }
    }
    if (dropped) continue;
    if (split_it) {
      geom::BezierPatch<T> lo, hi;
      split(s.b, split_u, lo, hi);
      Part a = s, z = s;
      a.b = lo, z.b = hi;
      ++a.steps, ++z.steps;
      if (split_u) {
        a.u1 = z.u0 = (s.u0 + s.u1) / T(2);
      } else {
        a.v1 = z.v0 = (s.v0 + s.v1) / T(2);
      }
      if (top + 2 > stack.size()) {  // deeper than the stack: given up
        best.gave_up = !best.hit;
        return finite_or_miss(best);
      }
      // The nearer half (by its control points' least d.(x - p)) taken first.
      const auto key = [&](const Part& x) {
        T k = std::numeric_limits<T>::infinity();
        for (const auto& q : x.b.used()) k = std::min(k, dot(ray.direction, q - ray.origin));
        return k;
      };
      if (key(a) <= key(z)) std::swap(a, z);
      stack[top++] = a;
      stack[top++] = z;
      continue;
    }
    // Final: subdivision's final step (Newton on the whole patch from the centre, then the
    // corners) on the square that holds the sub-patch's rectangle.
    int polish = 0;
    const SubPatch<T> square{s.b, s.u0, s.v0, std::max(s.u1 - s.u0, s.v1 - s.v0), 0};
    BezierHit<T> h = final_step(ray, b, square, polish);
    if (!h.hit) {
      // Newton did not converge from there by its test (steps of 2^6 unit roundoffs, finer
      // than a patch far from the origin, or at large coordinates, can be evaluated to): Newton
      // from the rectangle's centre again, its last iterate taken where it is in the square
      // and within rounding of the ray (within_rounding), as a root there is.
      T u = (s.u0 + s.u1) / T(2), v = (s.v0 + s.v1) / T(2), t{};
      const NewtonResult r = newton_from(ray, b, u, v, t, polish_iterations, polish, false);
      if (r == NewtonResult::inside ||
          (r == NewtonResult::none && within_rounding(ray, b, u, v, t)))
        h = {true, t, u, v};
    }
    if (h.hit && (!best.hit || h.t < best.t)) {
      best.hit = true, best.t = h.t, best.u = h.u, best.v = h.v;
      best_h = h.t * dd;
    }
  }
  return finite_or_miss(best);
}

// Tessellation into N x N quads, two triangles each, tested with woop_watertight.
template <class T, int N>
constexpr BezierHit<T> bezier_tessellate(const geom::Ray<T>& ray, const geom::BezierPatch<T>& b) {
  using bezier_detail::evaluate;
  if (!bezier_detail::valid_degrees(b)) return {};
  std::array<geom::Vec3<T>, std::size_t((N + 1) * (N + 1))> grid;
  for (int i = 0; i <= N; ++i)
    for (int j = 0; j <= N; ++j)
      grid[std::size_t(i * (N + 1) + j)] = evaluate(b, T(i) / T(N), T(j) / T(N)).q;
  auto at = [&](int i, int j) { return grid[std::size_t(i * (N + 1) + j)]; };
  BezierHit<T> best;
  best.work = 2 * N * N;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const geom::Triangle<T> tris[2] = {{at(i, j), at(i + 1, j), at(i + 1, j + 1)},
                                         {at(i, j), at(i + 1, j + 1), at(i, j + 1)}};
      for (int k = 0; k < 2; ++k) {
        const auto h = woop_watertight(ray, tris[k]);
        if (!h.hit || (best.hit && h.t >= best.t)) continue;
        const auto [lu, lv] = bezier_detail::quad_parameters(k, h);
        best.hit = true;
        best.t = h.t;
        best.u = (T(i) + lu) / T(N);
        best.v = (T(j) + lv) / T(N);
      }
    }
  return finite_or_miss(best);
}

namespace claims {
// Newton and subdivision: no hit whose exact answer is a miss on the near_boundary and
// near_corner classes, where the ray meets the polynomial surface just beyond the square,
// at |margin| >= 2^-11 (the margin there is the root's distance to the square,
// oracle/bezier_verdict.hpp). Both test the converged (u, v) against [0, 1]^2, so only the
// error of the converged root can carry it across: the step tolerance (2^6 unit roundoffs)
// times the system's conditioning. Scoped after measuring: first at 2^-16 from seed 1
// (float false hits up to 2^-18 in 2000 cases per class), which seeds 7 and 11 broke in
// float for all three kernels (6000 cases per class: false hits up to 2^-13, one or two a
// seed; none in double); 2^-11 keeps two binades of room over them.
inline constexpr Claim bezier_domain{
    "bezier_domain",
    "no false hit on near_boundary and near_corner cases with |margin| >= 2^-11 (a root of "
    "the surface beyond the patch's square is not a hit)",
    false_hit, "near_boundary,near_corner", -11};
// Subdivision with the control points' box: no false miss on generic and multiple_roots
// cases at |margin| >= 2^-8: the box contains the sub-patch, so a sub-patch holding a root is
// culled only by the rounding of its ray-space coordinates, and the final Newton of a flat
// sub-patch holding a root converges from its centre or a corner. Scoped after measuring:
// in float 2 of 3952 generic hits were missed at 2^-9 (a root 2^-9 from the boundary beside
// a second root: each sub-patch's Newton converged to the other root or out of the square),
// none above; double none (2000 cases per class).
inline constexpr Claim bezier_no_cull_miss{
    "bezier_no_cull_miss",
    "no false miss on generic and multiple_roots cases with |margin| >= 2^-8 (no sub-patch "
    "holding a root is culled)",
    false_miss, "generic,multiple_roots", -8};
}  // namespace claims

inline constexpr Claim bezier_newton_claims[] = {claims::finite_output, claims::t_positive,
                                                 claims::bezier_domain};
inline constexpr Claim bezier_subdivision_claims[] = {
    claims::finite_output, claims::t_positive, claims::bezier_domain, claims::bezier_no_cull_miss};
// Tessellation: its hits are on the chords, not the patch: only the contract is claimed.
// Its triangles are crack-free across a pair sharing a boundary curve, of one degree n along
// it (the curve's grid points q(1, j / N) and q(0, j / N) come from the same n + 1 control
// points with the weights (0, .., 0, 1) and (1, 0, .., 0), exact at any degree (bernstein),
// the same sums in the same order, bit for bit), but
// against the true surface a ray through the seam can still pass beyond the chords
// (measured: 2 leaks in 2000 shared_boundary cases at N = 4, float and double): no
// watertightness is claimed against the patch.
inline constexpr Claim bezier_tessellate_claims[] = {claims::finite_output, claims::t_positive};
// Clipping: the contract, bezier_domain (its hits are final_step's Newton, tested against
// the square, as subdivision's) and bezier_no_cull_miss (no clip drops the part holding a
// root: the hull is widened by the distances' rounding). Measured (`rayrobust run --kernels
// 'bezier.clipping,bezier.subdivision' --policies none --cases 1500 --no-maps`, seed 1):
// no false miss on generic, multiple_roots, grid and shared_boundary in float or double, and
// none on far_origin in double (subdivision: 83); the nearest root on multiple_roots holds in
// double (no false miss, no wrong root), in float 2 wrong roots in 1500: not claimed. Seed 7,
// 6000 cases per class: no false miss on generic and multiple_roots either.
inline constexpr Claim bezier_clipping_claims[] = {
    claims::finite_output, claims::t_positive, claims::bezier_domain, claims::bezier_no_cull_miss};

}  // namespace rayrobust::kernels
