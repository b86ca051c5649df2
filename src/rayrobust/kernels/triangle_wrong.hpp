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

// The edge functions written as the textbook orientation test of the origin against each
// edge from its first vertex, (b - a) x (0 - a), equal to a x b in exact arithmetic: a shared
// edge is walked from a different vertex in each of its two triangles, so its two computed
// edge functions are no longer exact negatives, and a ray passing within rounding of the edge
// can be outside both (a crack: the mesh leaks).
template <class T>
constexpr TriangleHit<T> woop_edge_from_vertex(const geom::Ray<T>& ray,
                                               const geom::Triangle<T>& tri) {
  return woop_watertight<T, /*strict_edge=*/-1, /*from_vertex=*/true>(ray, tri);
}

}  // namespace rayrobust::kernels::wrong
