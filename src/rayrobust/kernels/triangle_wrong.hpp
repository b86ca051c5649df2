// Deliberately wrong ray-triangle variants. Each one carries a single defect of a
// kind found in real code; the verifier must flag every one of them by breaking the
// claim named in the registry. They are registered apart and never appear in the
// default campaign.
#pragma once

#include "rayrobust/kernels/triangle.hpp"

namespace rayrobust::kernels::wrong {

// Sign error in one barycentric: u_gamma = B e1 - A e2 instead of A e2 - B e1.
template <class T>
constexpr TriangleHit<T> buss_sign_error(const geom::Ray<T>& ray, const geom::Triangle<T>& tri) {
  auto pre = buss_precompute(tri);
  pre.u_gamma = -pre.u_gamma;
  return buss_intersect(ray, pre);
}

// The parallel check dropped, with rejection tests written as `x < 0`: a NaN or
// infinite t from a zero denominator slips through every test as a "hit".
template <class T>
constexpr TriangleHit<T> buss_no_parallel_check(const geom::Ray<T>& ray,
                                                const geom::Triangle<T>& tri) {
  const auto pre = buss_precompute(tri);
  const T denom = dot(ray.direction, pre.n);
  const T t = (pre.d - dot(ray.origin, pre.n)) / denom;
  if (t <= T(0)) return {};
  const auto r = (ray.origin + t * ray.direction) - pre.v0;
  const T beta = dot(pre.u_beta, r);
  const T gamma = dot(pre.u_gamma, r);
  const T alpha = T(1) - beta - gamma;
  if (alpha < T(0) || beta < T(0) || gamma < T(0)) return {};
  return {true, t, alpha, beta, gamma};
}

// The t > 0 test forgotten: triangles behind the origin are hit.
template <class T>
constexpr TriangleHit<T> moller_trumbore_no_t_check(const geom::Ray<T>& ray,
                                                    const geom::Triangle<T>& tri) {
  geom::Ray<T> both_ways = ray;
  auto hit = moller_trumbore(both_ways, tri);
  if (hit.hit) return hit;
  both_ways.direction = -ray.direction;
  hit = moller_trumbore(both_ways, tri);
  hit.t = -hit.t;
  return hit;
}

// A strict `<= 0` where `< 0` is meant on the edge opposite v2: a ray exactly
// through that edge is rejected by both triangles that share it.
template <class T>
constexpr TriangleHit<T> woop_strict_edge(const geom::Ray<T>& ray, const geom::Triangle<T>& tri) {
  return woop_watertight<T, /*strict_edge=*/2>(ray, tri);
}

// The same strict test on the edge opposite v0 (v1 v2). A generator that always lists a
// shared edge as (v0, v1), and a fan's shared vertex as v0, never puts a shared edge
// there, so the defect could not leak (issue 11's fourth kind: a verdict that depends
// on the generator's vertex order); with the order drawn uniformly it leaks where both
// triangles list the shared edge opposite their v0.
template <class T>
constexpr TriangleHit<T> woop_strict_edge_v0(const geom::Ray<T>& ray,
                                             const geom::Triangle<T>& tri) {
  return woop_watertight<T, /*strict_edge=*/0>(ray, tri);
}

// Moller-Trumbore with the parallel test of the published code (JGT 1997: `if (det >
// -EPSILON && det < EPSILON) return 0`, EPSILON = 0.000001): an absolute threshold on a
// determinant that scales as |u| times the triangle's size squared rejects small or
// nearly parallel triangles that are well conditioned (issue 11's second kind). It
// doubles the false misses of parallel_plane, but there at margins below 2^-10 only
// (measured: parallel_decisions holds); wide_scale's small triangles break
// scaled_decisions.
template <class T>
constexpr TriangleHit<T> moller_trumbore_det_epsilon(const geom::Ray<T>& ray,
                                                     const geom::Triangle<T>& tri) {
  const auto e1 = tri.v1 - tri.v0;
  const auto e2 = tri.v2 - tri.v0;
  const auto pvec = cross(ray.direction, e2);
  const T det = dot(e1, pvec);
  if (det > T(-0.000001) && det < T(0.000001)) return {};
  return moller_trumbore(ray, tri);
}

// Moller-Trumbore with a t_min baked in (`t > 1e-4`, as renderers write it to stop
// self-intersection): a hit nearer than 1e-4 in units of the direction's length is lost,
// however well conditioned. Generators whose directions were never longer than 8 times the
// distance to the primitive (t >= 1/8) could not see it (issue 11's third kind).
template <class T>
constexpr TriangleHit<T> moller_trumbore_baked_tmin(const geom::Ray<T>& ray,
                                                    const geom::Triangle<T>& tri) {
  const auto hit = moller_trumbore(ray, tri);
  if (!(hit.t > T(0.0001))) return {};
  return hit;
}

// Barycentrics by division, t by the reciprocal, and no finite test on the result: a
// determinant below 1 / max (float: 2^-128, reached by triangles scaled by about
// 2^-43 .. 2^-50) overflows 1/det to infinity while the barycentrics stay finite, and
// the hit is reported at t = inf (issue 11's third kind: inputs the generators never
// drew).
template <class T>
constexpr TriangleHit<T> moller_trumbore_reciprocal_t(const geom::Ray<T>& ray,
                                                      const geom::Triangle<T>& tri) {
  const auto e1 = tri.v1 - tri.v0;
  const auto e2 = tri.v2 - tri.v0;
  const auto pvec = cross(ray.direction, e2);
  const T det = dot(e1, pvec);
  if (det == T(0)) return {};
  const auto tvec = ray.origin - tri.v0;
  const T b1 = dot(tvec, pvec) / det;
  if (!(b1 >= T(0) && b1 <= T(1))) return {};
  const auto qvec = cross(tvec, e1);
  const T b2 = dot(ray.direction, qvec) / det;
  if (!(b2 >= T(0) && b1 + b2 <= T(1))) return {};
  const T t = dot(e2, qvec) * (T(1) / det);
  if (!(t > T(0))) return {};
  return {true, t, T(1) - b1 - b2, b1, b2};
}

}  // namespace rayrobust::kernels::wrong
