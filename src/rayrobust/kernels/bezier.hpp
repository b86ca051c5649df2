// Ray-bicubic Bezier patch kernels, for any scalar T (float and double are registered).
//
// Contract: the ray is {p + t u : t > 0}, u of any length; the patch is the closed set
// q([0, 1]^2) of geom/bezier.hpp. The result is the nearest t > 0 with q(u, v) = p + t d
// for some (u, v) in [0, 1]^2, with that (u, v). No epsilon is applied. A ray and a bicubic
// patch meet at the roots of a polynomial system of degree 18; no kernel here is exact, and
// none claims to find every root. The exact semantics every kernel is judged by are in
// oracle/bezier_verdict.hpp.
//
// Kernels:
//  - bezier_newton: the seed's method (slide 25), Newton's method on
//    F(u, v, t) = q(u, v) - (p + t d) = 0, a 3 x 3 system solved by Cramer's rule at each
//    step. Started from each of the 3 x 3 parameter points (1/6, 1/2, 5/6)^2, t from the
//    projection of q there on the ray (the coarse-grid guess); at most newton_iterations
//    steps; converged when a step moves u and v by at most newton_tolerance<T> (2^6 unit
//    roundoffs) and t by at most that relative to |t|. A converged root is kept when it lies
//    in [0, 1]^2 (closed) with t > 0; the nearest kept root is the answer. `work` is the
//    number of Newton steps over all starts; `gave_up` is set when no start converged at
//    all (the outcome no_convergence where the exact answer is a hit).
//  - bezier_subdivision: recursive subdivision at u = v = 1/2 (de Casteljau), after the
//    seed; each sub-patch is culled by the bounding box of its 16 control points in ray
//    space (the two coordinates across the ray, through two planes containing it, and the
//    one along it), which contains the sub-patch (convex hull property); nearest first, a
//    box whose least t is beyond the best hit is dropped. A sub-patch is final when its
//    control net is flat (every control point within subdivision_flatness<T> of the
//    bilinear interpolation of its corners, relative to the patch's size) or at
//    subdivision_depth<T>; its final step is Newton from its centre, then its corners
//    (final_step). `work` is the depth of the
//    deepest sub-patch visited;
//    `gave_up` is set when subdivision_box_budget sub-patches were visited.
//  - bezier_tessellate<N>: what many renderers do: the patch evaluated on an (N + 1)^2
//    grid, each of the N^2 quads two triangles, tested with woop_watertight (watertight
//    between the quads: neighbours share bit-identical grid points). Judged against the
//    true patch, so its false hits and misses are what the tessellation costs.
//
// Claims (at the end): finite_output, t_positive everywhere; bezier_domain for Newton and
// subdivision (no hit outside the square); the rest measured, with reasons beside the lists.
//
// Known failure modes (measured, not claimed):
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

// The cubic Bernstein weights at s.
template <class T>
constexpr std::array<T, 4> bernstein(T s) {
  const T r = T(1) - s;
  return {r * r * r, T(3) * s * r * r, T(3) * s * s * r, s * s * s};
}
// Their derivatives: 3 (B^2_{k-1} - B^2_k).
template <class T>
constexpr std::array<T, 4> bernstein_derivative(T s) {
  const T r = T(1) - s;
  return {T(-3) * r * r, T(3) * r * (r - T(2) * s), T(3) * s * (T(2) * r - s), T(3) * s * s};
}

// q(u, v) and its partial derivatives.
template <class T>
struct Evaluation {
  Vec3<T> q, qu, qv;
};
template <class T>
constexpr Evaluation<T> evaluate(const geom::BezierPatch<T>& b, T u, T v) {
  const auto bu = bernstein(u), bv = bernstein(v);
  const auto du = bernstein_derivative(u), dv = bernstein_derivative(v);
  Evaluation<T> e{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const Vec3<T>& p = b.point(i, j);
      e.q = e.q + (bu[i] * bv[j]) * p;
      e.qu = e.qu + (du[i] * bv[j]) * p;
      e.qv = e.qv + (bu[i] * dv[j]) * p;
    }
  return e;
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

// de Casteljau at s = 1/2 along u (along_u) or v: the two halves.
template <class T>
constexpr void split(const geom::BezierPatch<T>& b, bool along_u, geom::BezierPatch<T>& lo,
                     geom::BezierPatch<T>& hi) {
  for (int r = 0; r < 4; ++r) {
    auto at = [&](const geom::BezierPatch<T>& x, int k) -> const Vec3<T>& {
      return along_u ? x.point(k, r) : x.point(r, k);
    };
    auto set = [&](geom::BezierPatch<T>& x, int k, const Vec3<T>& p) {
      (along_u ? x.point(k, r) : x.point(r, k)) = p;
    };
    const T h = T(0.5);
    const Vec3<T> a0 = at(b, 0), a1 = at(b, 1), a2 = at(b, 2), a3 = at(b, 3);
    const Vec3<T> b0 = h * (a0 + a1), b1 = h * (a1 + a2), b2 = h * (a2 + a3);
    const Vec3<T> c0 = h * (b0 + b1), c1 = h * (b1 + b2);
    const Vec3<T> d0 = h * (c0 + c1);
    set(lo, 0, a0), set(lo, 1, b0), set(lo, 2, c0), set(lo, 3, d0);
    set(hi, 0, d0), set(hi, 1, c1), set(hi, 2, b2), set(hi, 3, a3);
  }
}

// The ray's frame: two vectors across d (n1 = d x e_k for the axis e_k least along d, and
// n2 = d x n1), so that a point x is on the ray's line iff n1.(x - p) = n2.(x - p) = 0.
template <class T>
struct RayFrame {
  Vec3<T> n1, n2;
  explicit constexpr RayFrame(const Vec3<T>& d) {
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
template <class T, std::size_t N>
constexpr bool ray_box_meets(const geom::Ray<T>& ray, const RayFrame<T>& f,
                             const std::array<Vec3<T>, N>& points, T best_h) {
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

// Whether every control point is within `tolerance` (per coordinate) of the bilinear
// interpolation of the corners.
template <class T>
constexpr bool flat(const geom::BezierPatch<T>& b, T tolerance) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const T s = T(i) / T(3), r = T(j) / T(3);
      const Vec3<T> bilinear = ((T(1) - s) * (T(1) - r)) * b.point(0, 0) +
                               (s * (T(1) - r)) * b.point(3, 0) + ((T(1) - s) * r) * b.point(0, 3) +
                               (s * r) * b.point(3, 3);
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
    T lo = b.points[0][k], hi = lo;
    for (const auto& p : b.points) lo = std::min(lo, p[k]), hi = std::max(hi, p[k]);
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
    const SubPatch<T> s = stack[--top];
    if (++visited > subdivision_box_budget) {
      best.gave_up = !best.hit;
      break;
    }
    best.work = std::max(best.work, s.depth);
    const bool culled =
        defect == BezierSubdivisionDefect::corner_bbox
            ? !ray_box_meets(ray, frame,
                             std::array<Vec3<T>, 4>{s.b.point(0, 0), s.b.point(3, 0),
                                                    s.b.point(0, 3), s.b.point(3, 3)},
                             best_h)
            : !ray_box_meets(ray, frame, s.b.points, best_h);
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
    geom::BezierPatch<T> lo, hi, c[4];
    split(s.b, true, lo, hi);
    split(lo, false, c[0], c[1]);
    split(hi, false, c[2], c[3]);
    const T w = s.w * T(0.5);
    const SubPatch<T> kids[4] = {{c[0], s.u0, s.v0, w, s.depth + 1},
                                 {c[1], s.u0, s.v0 + w, w, s.depth + 1},
                                 {c[2], s.u0 + w, s.v0, w, s.depth + 1},
                                 {c[3], s.u0 + w, s.v0 + w, w, s.depth + 1}};
    // Pushed farthest first (by the least d.(x - p) of each child's corners), so the
    // nearest is taken next.
    T key[4];
    for (int k = 0; k < 4; ++k) {
      key[k] = std::numeric_limits<T>::infinity();
      for (const auto& p : kids[k].b.points)
        key[k] = std::min(key[k], dot(ray.direction, p - ray.origin));
    }
    int order[4] = {0, 1, 2, 3};
    std::sort(order, order + 4, [&](int x, int y) { return key[x] > key[y]; });
    for (const int k : order) stack[top++] = kids[k];
  }
  return finite_or_miss(best);
}

// Tessellation into N x N quads, two triangles each, tested with woop_watertight.
template <class T, int N>
constexpr BezierHit<T> bezier_tessellate(const geom::Ray<T>& ray, const geom::BezierPatch<T>& b) {
  using bezier_detail::evaluate;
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
// at |margin| >= 2^-16 (the margin there is the root's distance to the square,
// oracle/bezier_verdict.hpp). Both test the converged (u, v) against [0, 1]^2, so only the
// error of the converged root can carry it across: the step tolerance (2^6 unit roundoffs)
// times the system's conditioning. Scoped after measuring: in float the false hits reach
// margins of 2^-18 (near_corner; 2^-45 in double), none at 2^-17 or above in 2000 cases
// per class; 2^-16 keeps a binade of room.
inline constexpr Claim bezier_domain{
    "bezier_domain",
    "no false hit on near_boundary and near_corner cases with |margin| >= 2^-16 (a root of "
    "the surface beyond the patch's square is not a hit)",
    false_hit, "near_boundary,near_corner", -16};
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
// Its triangles are crack-free across a pair sharing a boundary curve (the curve's grid
// points q(1, j / N) and q(0, j / N) come from the same four control points with the
// weights (0, 0, 0, 1) and (1, 0, 0, 0), the same sums in the same order, bit for bit), but
// against the true surface a ray through the seam can still pass beyond the chords
// (measured: 2 leaks in 2000 shared_boundary cases at N = 4, float and double): no
// watertightness is claimed against the patch.
inline constexpr Claim bezier_tessellate_claims[] = {claims::finite_output, claims::t_positive};

}  // namespace rayrobust::kernels
