// The primary ray-triangle oracle. One decision procedure, `resolve`, is written
// once over a number type N and run in stages (filter.hpp): first on CGAL::Interval_nt;
// where an interval cannot settle a sign or a margin bucket, on the ring stage (the
// volumes, t's numerator and the rest exact on CGAL::Mpzf, enclosed in intervals an ulp
// wide, and as exact ring fractions where even those leave a bucket open); the double
// roundings of t and the barycentrics by exact midpoint signs on the ring; GMP rationals
// only for what the ring cannot round (subnormal results) and for exact strings. The
// rate of each stage is a figure of the report.
#include "oracle/triangle_oracle.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>

#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"
#include "oracle/fixed_ring.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::oracle {
namespace {

using namespace filter;
using Rational = mpq_class;
using geom::Vec3;

// --- Comparisons the filter does not need elsewhere ------------------------------
Rational min_of(const Rational& a, const Rational& b) { return a < b ? a : b; }
Interval min_of(const Interval& a, const Interval& b) {
  return Interval(std::min(a.inf(), b.inf()), std::min(a.sup(), b.sup()));
}
Rational max_of(const Rational& a, const Rational& b) { return a < b ? b : a; }
Ring max_of(const Ring& a, const Ring& b) { return a < b ? b : a; }
RingFraction min_of(const RingFraction& a, const RingFraction& b) { return a < b ? a : b; }
Interval max_of(const Interval& a, const Interval& b) {
  return Interval(std::max(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}

// --- The exact quantities -------------------------------------------------------
template <class N>
struct Quantities {
  Vec3<N> n;    // (v1 - v0) x (v2 - v0)
  N volume[3];  // V_i = u . ((v_j - p) x (v_k - p)), i, j, k cyclic (Pluecker)
  N sum;        // V0 + V1 + V2 = u . n
  N num;        // n . (v0 - p); t = num / sum
  N u2, n2, longest_edge2;
};

// On intervals, n and t's numerator from the edges (short differences keep them
// narrow when the origin is far); on an exact ring, from the cross products the volumes
// share: with c_i = a_j x a_k, V_i = u . c_i, n = c_0 + c_1 + c_2 and
// n . a_0 = a_0 . (a_1 x a_2) = a_0 . c_0 (the other terms are determinants with a
// repeated row). `full` false leaves out u2, n2 and the longest edge (what a rounding
// of t and the barycentrics does not need).
template <class N>
Quantities<N> quantities_of(const Vec3<N>& p, const Vec3<N>& u, const Vec3<N> (&v)[3],
                            bool full = true) {
  Quantities<N> q;
  const Vec3<N> a[3] = {v[0] - p, v[1] - p, v[2] - p};
  if constexpr (std::is_same_v<N, Interval>) {
    for (int i = 0; i < 3; ++i) q.volume[i] = dot(u, cross(a[(i + 1) % 3], a[(i + 2) % 3]));
    q.n = cross(v[1] - v[0], v[2] - v[0]);
    q.num = dot(q.n, a[0]);
  } else {
    const Vec3<N> c[3] = {cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1])};
    for (int i = 0; i < 3; ++i) q.volume[i] = dot(u, c[i]);
    q.num = dot(a[0], c[0]);
    if (full) q.n = c[0] + c[1] + c[2];
  }
  q.sum = q.volume[0] + q.volume[1] + q.volume[2];
  if (!full) return q;
  const Vec3<N> e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  q.u2 = dot(u, u);
  q.n2 = dot(q.n, q.n);
  q.longest_edge2 = max_of(max_of(dot(e[0], e[0]), dot(e[1], e[1])), dot(e[2], e[2]));
  return q;
}
template <class N>
Quantities<N> quantities(const geom::Ray<double>& ray, const geom::Triangle<double>& tri) {
  const Vec3<N> v[3] = {lift<N>(tri.v0), lift<N>(tri.v1), lift<N>(tri.v2)};
  return quantities_of(lift<N>(ray.origin), lift<N>(ray.direction), v);
}

// The quantities on the fixed-point ring, with the scale 2^E of the inputs; nullopt
// where the case's coordinates span too many bits.
struct FixedQuantities {
  Quantities<fixed::Int> q;
  int e;  // the inputs' exponent E: a degree-k quantity is the integer times 2^(k E)
};
std::optional<FixedQuantities> fixed_quantities(const geom::Ray<double>& ray,
                                                const geom::Triangle<double>& tri,
                                                bool full = true) {
  fixed::Scale scale;
  for (const Vec3<double>* w : {&ray.origin, &ray.direction, &tri.v0, &tri.v1, &tri.v2})
    for (int i = 0; i < 3; ++i) scale.add((*w)[i]);
  if (!scale.fits()) return std::nullopt;
  // As quantities_of on a ring, on fixed-width integers (fixed::Exact), then as Ints.
  const auto p = scale.lift(ray.origin), u = scale.lift(ray.direction);
  const decltype(p) v[3] = {scale.lift(tri.v0), scale.lift(tri.v1), scale.lift(tri.v2)};
  const auto a0 = fixed::difference(v[0], p), a1 = fixed::difference(v[1], p),
             a2 = fixed::difference(v[2], p);
  const auto c0 = fixed::cross(a1, a2), c1 = fixed::cross(a2, a0), c2 = fixed::cross(a0, a1);
  const auto w0 = fixed::dot(u, c0), w1 = fixed::dot(u, c1), w2 = fixed::dot(u, c2);
  FixedQuantities f{{}, scale.exponent()};
  Quantities<fixed::Int>& q = f.q;
  q.volume[0] = fixed::to_int(w0);
  q.volume[1] = fixed::to_int(w1);
  q.volume[2] = fixed::to_int(w2);
  q.sum = fixed::to_int(w0 + w1 + w2);
  q.num = fixed::to_int(fixed::dot(a0, c0));
  if (!full) return f;
  const auto n = fixed::sum(fixed::sum(c0, c1), c2);
  q.n = {fixed::to_int(n.x), fixed::to_int(n.y), fixed::to_int(n.z)};
  q.u2 = fixed::to_int(fixed::dot(u, u));
  q.n2 = fixed::to_int(fixed::dot(n, n));
  const auto e0 = fixed::difference(v[1], v[0]), e1 = fixed::difference(v[2], v[1]),
             e2 = fixed::difference(v[0], v[2]);
  const auto l0 = fixed::dot(e0, e0), l1 = fixed::dot(e1, e1), l2 = fixed::dot(e2, e2);
  q.longest_edge2 = fixed::to_int(l0 < l1 ? (l1 < l2 ? l2 : l1) : (l0 < l2 ? l2 : l0));
  return f;
}

// The ring's exact quantities enclosed in intervals an ulp wide.
Quantities<Interval> enclosed(const Quantities<Ring>& r) {
  Quantities<Interval> q;
  q.n = {enclosure(r.n.x), enclosure(r.n.y), enclosure(r.n.z)};
  for (int i = 0; i < 3; ++i) q.volume[i] = enclosure(r.volume[i]);
  q.sum = enclosure(r.sum);
  q.num = enclosure(r.num);
  q.u2 = enclosure(r.u2);
  q.n2 = enclosure(r.n2);
  q.longest_edge2 = enclosure(r.longest_edge2);
  return q;
}

// The same from the fixed-point ring; nullopt where a quantity leaves the normal doubles.
std::optional<Quantities<Interval>> enclosed(const FixedQuantities& f) {
  const int e = f.e;
  bool ok = true;
  const auto at = [&](const fixed::Int& x, int degree) {
    const auto i = fixed::enclosure(x, degree * e);
    ok = ok && i.has_value();
    return i ? *i : Interval(0.0);
  };
  Quantities<Interval> q;
  const auto& r = f.q;
  q.n = {at(r.n.x, 2), at(r.n.y, 2), at(r.n.z, 2)};
  for (int i = 0; i < 3; ++i) q.volume[i] = at(r.volume[i], 3);
  q.sum = at(r.sum, 3);
  q.num = at(r.num, 3);
  q.u2 = at(r.u2, 2);
  q.n2 = at(r.n2, 4);
  q.longest_edge2 = at(r.longest_edge2, 2);
  if (!ok) return std::nullopt;
  return q;
}

// The same as exact fractions (what the enclosures leave open).
Quantities<RingFraction> as_fractions(const Quantities<Ring>& r) {
  Quantities<RingFraction> q;
  q.n = {r.n.x, r.n.y, r.n.z};
  for (int i = 0; i < 3; ++i) q.volume[i] = r.volume[i];
  q.sum = r.sum;
  q.num = r.num;
  q.u2 = r.u2;
  q.n2 = r.n2;
  q.longest_edge2 = r.longest_edge2;
  return q;
}

// Rays in the triangle's plane, and zero directions: CGAL's exact predicates on an
// exact-construction kernel (with Epick, the ray's second point p + u would be
// rounded, and the answer with it).
bool coplanar_ray_meets(const geom::Ray<double>& ray, const geom::Triangle<double>& tri) {
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  const auto pt = [](const Vec3<double>& v) { return K::Point_3(v.x, v.y, v.z); };
  const K::Triangle_3 t(pt(tri.v0), pt(tri.v1), pt(tri.v2));
  const auto& d = ray.direction;
  if (d.x == 0 && d.y == 0 && d.z == 0) return t.has_on(pt(ray.origin));
  return CGAL::do_intersect(K::Ray_3(pt(ray.origin), K::Vector_3(d.x, d.y, d.z)), t);
}

// o: the origin's distance to the plane relative to the longest edge (squared).
template <class N>
std::optional<int> bucket_o(const Quantities<N>& q) {
  return sqrt_bucket_of(N(q.num * q.num), N(q.n2 * q.longest_edge2));
}
template <class N>
double approx_o(const Quantities<N>& q) {
  return std::sqrt(approx(q.num * q.num / (q.n2 * q.longest_edge2)));
}

// Parallel to the plane (u . n == 0): a miss by o off the plane, else the coplanar test.
template <class N>
bool resolve_parallel(const geom::Ray<double>& ray, const geom::Triangle<double>& tri,
                      const Quantities<N>& q, int s_num, TriangleVerdict& out) {
  if (s_num != 0) {
    const auto bo = bucket_o(q);
    if (!bo) return false;
    out.decision = Decision::miss;
    out.margin_bucket = *bo;
    out.margin = -approx_o(q);
    return true;
  }
  const bool zero_direction = ray.direction.x == 0 && ray.direction.y == 0 && ray.direction.z == 0;
  if (coplanar_ray_meets(ray, tri)) {
    out.decision = Decision::boundary;
    out.boundary = zero_direction ? BoundaryKind::degenerate : BoundaryKind::coplanar;
  }
  return true;  // a coplanar miss: margin zero
}

// The ray crosses the plane: the barycentrics of the plane hit, the decision and its
// margin. `has_point` says whether the answer has a t (hits and boundaries).
template <class N>
bool resolve_crossing(const Quantities<N>& q, int s_sum, int s_num, TriangleVerdict& out,
                      bool& has_point) {
  N b[3] = {q.volume[0] / q.sum, q.volume[1] / q.sum, q.volume[2] / q.sum};
  int zeros = 0, s_min = 1;
  for (int i = 0; i < 3; ++i) {
    const auto s = sign_of(q.volume[i]);
    if (!s) return false;
    const int sb = *s * s_sum;
    zeros += (sb == 0);
    s_min = std::min(s_min, sb);
    out.barycentric[i] = approx(b[i]);
  }
  const N b_min = min_of(min_of(b[0], b[1]), b[2]);
  const auto bucket_b = [&]() { return bucket_of(magnitude(b_min)); };
  const auto bucket_s = [&]() { return sqrt_bucket_of(N(q.sum * q.sum), N(q.u2 * q.n2)); };
  const double approx_b = std::abs(approx(b_min));
  const double approx_s = std::sqrt(approx(q.sum * q.sum / (q.u2 * q.n2)));
  const int s_t = s_num * s_sum;

  std::optional<int> bucket;
  if (s_t > 0) {  // the plane hit lies ahead: its conditioning (tolerance_widens)
    const auto bo = bucket_o(q), bs = bucket_s();
    if (!bo || !bs) return false;
    out.crosses_ahead = true;
    out.origin_bucket = *bo;
    out.sine_bucket = *bs;
  }
  if (s_t > 0 && s_min > 0) {
    out.decision = Decision::hit;
    const auto bb = bucket_b();
    if (bb) bucket = std::min({*bb, out.origin_bucket, out.sine_bucket});
    out.margin = std::min({approx_b, approx_o(q), approx_s});
    has_point = true;
  } else if (s_t >= 0 && s_min >= 0) {  // on an edge or vertex, or the origin on the triangle
    out.decision = Decision::boundary;
    out.boundary =
        s_t == 0 ? BoundaryKind::origin : (zeros >= 2 ? BoundaryKind::vertex : BoundaryKind::edge);
    bucket = zero_margin_bucket;
    has_point = true;
  } else if (s_t >= 0) {  // plane hit (or the origin) outside the triangle
    out.decision = Decision::miss;
    const auto bb = bucket_b();
    const auto bs = s_t > 0 ? std::optional<int>(out.sine_bucket) : bucket_s();
    if (bb && bs) bucket = std::min(*bb, *bs);
    out.margin = -std::min(approx_b, approx_s);
  } else {  // the plane is behind the origin
    out.decision = Decision::miss;
    auto violated = bucket_o(q);
    double approx_violated = approx_o(q);
    if (s_min < 0 && violated) {
      const auto bb = bucket_b();
      violated = bb ? std::optional<int>(std::max(*violated, *bb)) : std::nullopt;
      approx_violated = std::max(approx_violated, approx_b);
    }
    const auto bs = bucket_s();
    if (violated && bs) bucket = std::min(*violated, *bs);
    out.margin = -std::min(approx_violated, approx_s);
  }
  if (!bucket) return false;
  out.margin_bucket = *bucket;
  return true;
}

// t = num / sum and the barycentrics b_i = V_i / sum, rounded where N pins the rounding.
template <class N>
bool round_t(const Quantities<N>& q, const Request& request, TriangleVerdict& out) {
  const N t = q.num / q.sum;
  if (request.t_double) {
    const auto td = as_double(t);
    if (!td) return false;
    out.t_double = *td;
  }
  if (request.t_float) {
    const auto tf = as_float(t);
    if (!tf) return false;
    out.t_float = *tf;
  }
  for (int i = 0; i < 3; ++i) {
    const N b = q.volume[i] / q.sum;
    if (request.t_double) {
      const auto bd = as_double(b);
      if (!bd) return false;
      out.b_double[i] = *bd;
    }
    if (request.t_float) {
      const auto bf = as_float(b);
      if (!bf) return false;
      out.b_float[i] = *bf;
    }
  }
  return true;
}

// The decision procedure (verdict.hpp states it); false when N cannot settle it.
// `out` must be freshly constructed.
template <class N>
bool resolve(const geom::Ray<double>& ray, const geom::Triangle<double>& tri,
             const Quantities<N>& q, const Request& request, TriangleVerdict& out) {
  out.barycentric = {nan_double, nan_double, nan_double};

  // Degenerate triangle: n == 0.
  const auto nx = sign_of(q.n.x), ny = sign_of(q.n.y), nz = sign_of(q.n.z);
  if (!nx || !ny || !nz) return false;
  if (*nx == 0 && *ny == 0 && *nz == 0) {
    out.decision = Decision::boundary;
    out.boundary = BoundaryKind::degenerate;
    return true;
  }

  const auto s_sum = sign_of(q.sum), s_num = sign_of(q.num);
  if (!s_sum || !s_num) return false;
  out.facing = *s_sum;
  if (*s_sum == 0) return resolve_parallel(ray, tri, q, *s_num, out);

  bool has_point = false;
  if (!resolve_crossing(q, *s_sum, *s_num, out, has_point)) return false;
  return !has_point || round_t(q, request, out);
}

std::string exact_string(const Rational& x) { return x.get_str(); }

// The double roundings left after a decision on intervals: t = n.(v0 - p) / u.n and
// b_i = V_i / u.n from the ring's exact quantities (the origin boundary has t = 0).
// Returns the stage that finished them.
template <class N, class Round>
Stage round_doubles(const Quantities<N>& r, TriangleVerdict& v, Round&& round) {
  Stage stage = Stage::ring;
  for (int i = 0; i < 3; ++i) v.b_double[i] = round(r.volume[i], r.sum, stage);
  if (v.boundary == BoundaryKind::origin)
    v.t_double = 0;
  else
    v.t_double = round(r.num, r.sum, stage);
  return stage;
}
Stage round_doubles(const Quantities<Ring>& r, TriangleVerdict& v) {
  return round_doubles(r, v, [](const Ring& x, const Ring& y, Stage& stage) {
    return round_quotient<double>(x, y, stage);
  });
}
Stage round_doubles(const FixedQuantities& f, TriangleVerdict& v) {
  return round_doubles(f.q, v, [](const fixed::Int& x, const fixed::Int& y, Stage& stage) {
    if (const auto r = fixed::rounded_quotient<double>(x, y)) return *r;
    stage = Stage::rational;
    return round_to_double(fixed::rational_quotient(x, y));
  });
}
// On the fixed-point ring where the case fits, else on Mpzf.
Stage round_doubles(const geom::Ray<double>& ray, const geom::Triangle<double>& tri,
                    TriangleVerdict& v) {
  if (const auto f = fixed_quantities(ray, tri, false)) return round_doubles(*f, v);
  return round_doubles(quantities<Ring>(ray, tri), v);
}

}  // namespace

TriangleVerdict judge_triangle(const geom::Ray<double>& ray, const geom::Triangle<double>& tri,
                               const Request& request) {
  Request interval_request = request;
  interval_request.t_double = false;  // a double interval never pins a double rounding
  // Whether the answer has double roundings left (they need the ring).
  const auto wants_doubles = [&](const TriangleVerdict& v) {
    return request.t_double &&
           (v.decision == Decision::hit || v.boundary == BoundaryKind::edge ||
            v.boundary == BoundaryKind::vertex || v.boundary == BoundaryKind::origin);
  };
  const auto on_intervals = [&](TriangleVerdict& v) -> std::optional<Stage> {
    {
      CGAL::Protect_FPU_rounding<true> protect;  // directed rounding for the intervals
      if (!resolve(ray, tri, quantities<Interval>(ray, tri), interval_request, v))
        return std::nullopt;
    }
    if (!wants_doubles(v)) return Stage::interval;
    return round_doubles(ray, tri, v);
  };
  const auto on_ring = [&](TriangleVerdict& v) -> std::optional<Stage> {
    // The fixed-point ring first: its enclosures, and its roundings.
    if (const auto f = fixed_quantities(ray, tri)) {
      if (const auto q = enclosed(*f)) {
        bool settled;
        {
          CGAL::Protect_FPU_rounding<true> protect;
          settled = resolve(ray, tri, *q, interval_request, v);
        }
        if (settled) return wants_doubles(v) ? round_doubles(*f, v) : Stage::ring;
        v = fresh<TriangleVerdict>();
      }
    }
    // Mpzf: its enclosures, then exact fractions.
    const auto r = quantities<Ring>(ray, tri);
    const auto q = enclosed(r);  // to nearest: Mpzf's enclosure sets its own rounding
    bool settled;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      settled = resolve(ray, tri, q, interval_request, v);
    }
    if (!settled) {
      v = fresh<TriangleVerdict>();
      if (!resolve(ray, tri, as_fractions(r), interval_request, v)) return std::nullopt;
    }
    return wants_doubles(v) ? round_doubles(r, v) : Stage::ring;
  };

  const auto exactly = [&](TriangleVerdict& v) {
    const auto q = quantities<Rational>(ray, tri);
    resolve(ray, tri, q, request, v);
    if (!request.exact_strings) return;
    const bool has_point = v.decision == Decision::hit || v.boundary == BoundaryKind::edge ||
                           v.boundary == BoundaryKind::vertex || v.boundary == BoundaryKind::origin;
    if (has_point) v.t_exact = exact_string(Rational(q.num / q.sum));
    if (sgn(q.sum) != 0 && v.boundary != BoundaryKind::degenerate) {
      for (int i = 0; i < 3; ++i)
        v.barycentric_exact[i] = exact_string(Rational(q.volume[i] / q.sum));
    }
  };
  return filtered<TriangleVerdict>(request, on_intervals, on_ring, exactly);
}

}  // namespace rayrobust::oracle
