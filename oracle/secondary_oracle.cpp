#include "oracle/secondary_oracle.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gmpxx.h>

#include <array>

#include "oracle/filter.hpp"

namespace rayrobust::oracle {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Rational = mpq_class;
using RVec = std::array<Rational, 3>;

Point point(const geom::Vec3<double>& v) { return {v.x, v.y, v.z}; }
RVec exact(const geom::Vec3<double>& v) { return {Rational(v.x), Rational(v.y), Rational(v.z)}; }
RVec sub(const RVec& a, const RVec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Rational dot(const RVec& a, const RVec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
RVec cross(const RVec& a, const RVec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

int plane_side(const geom::Triangle<double>& tri, const geom::Vec3<double>& q) {
  // CGAL::orientation(p, q, r, s) is the sign of det(q - p, r - p, s - p), which is
  // ((q - p) x (r - p)) . (s - p).
  const auto o = CGAL::orientation(point(tri.v0), point(tri.v1), point(tri.v2), point(q));
  return o == CGAL::POSITIVE ? 1 : (o == CGAL::NEGATIVE ? -1 : 0);
}

BoxCheck check_error_box(const geom::Ray<double>& ray, const geom::Triangle<double>& tri,
                         const geom::Vec3<double>& p, const geom::Vec3<double>& err) {
  BoxCheck out;
  const RVec v0 = exact(tri.v0);
  const RVec n = cross(sub(exact(tri.v1), v0), sub(exact(tri.v2), v0));
  const RVec o = exact(ray.origin), d = exact(ray.direction);
  const RVec P = exact(p), E = exact(err);
  // The box meets the plane n . (x - v0) = 0 iff the range of n . (x - v0) over the box,
  // n . (p - v0) -+ sum |n_i| err_i, contains 0.
  const Rational centre = dot(n, sub(P, v0));
  Rational reach = 0;
  for (int i = 0; i < 3; ++i) reach += abs(n[i]) * E[i];
  out.meets_plane = centre - reach <= 0 && 0 <= centre + reach;
  const Rational nd = dot(n, d);
  if (sgn(nd) == 0) return out;  // parallel (or degenerate): no single hit point
  out.plane_hit = true;
  const Rational t = dot(n, sub(v0, o)) / nd;
  bool inside = true;
  for (int i = 0; i < 3 && inside; ++i) {
    const Rational x = o[i] + t * d[i];
    inside = P[i] - E[i] <= x && x <= P[i] + E[i];
  }
  out.contains_hit = inside;
  return out;
}

int sphere_side(const geom::Sphere<double>& sphere, const geom::Vec3<double>& q) {
  {
    // The filter: |q - c|^2 - r^2 in interval arithmetic; its sign is certain unless the
    // interval contains 0.
    using filter::Interval;
    CGAL::Protect_FPU_rounding<true> protect;
    const Interval dx = Interval(q.x) - sphere.centre.x, dy = Interval(q.y) - sphere.centre.y,
                   dz = Interval(q.z) - sphere.centre.z, r = Interval(sphere.radius);
    const Interval v = dx * dx + dy * dy + dz * dz - r * r;
    if (const auto s = filter::sign_of(v)) return *s;
  }
  const RVec d = sub(exact(q), exact(sphere.centre));
  const Rational r(sphere.radius);
  return sgn(dot(d, d) - r * r);
}

bool error_box_meets_sphere(const geom::Sphere<double>& sphere, const geom::Vec3<double>& p,
                            const geom::Vec3<double>& err) {
  const RVec c = exact(sphere.centre), P = exact(p), E = exact(err);
  const Rational r(sphere.radius);
  // Per coordinate, over [lo, hi]: the nearest value to c_i is c_i clamped to the
  // interval, the farthest one of the two ends.
  Rational near_sq = 0, far_sq = 0;
  for (int i = 0; i < 3; ++i) {
    const Rational lo = P[i] - E[i], hi = P[i] + E[i];
    const Rational a = lo - c[i], b = hi - c[i];
    const Rational nearest = sgn(a) > 0 ? a : (sgn(b) < 0 ? b : Rational(0));
    near_sq += nearest * nearest;
    const Rational a_sq = a * a, b_sq = b * b;
    far_sq += a_sq > b_sq ? a_sq : b_sq;
  }
  const Rational r_sq = r * r;
  return near_sq <= r_sq && r_sq <= far_sq;
}

}  // namespace rayrobust::oracle
