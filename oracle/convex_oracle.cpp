// The primary ray-convex polyhedron oracle. One decision procedure, `resolve`, is
// written once over a number type N and run in three stages (filter.hpp): on
// CGAL::Interval_nt (the filter); where an interval cannot settle a sign, a comparison of
// two alphas, a rank or a margin bucket, on the lifted quantities computed exactly on the
// ring (CGAL::Mpzf) and enclosed an ulp wide; and only where those leave it open, on GMP
// rationals (mpq_class), which settle everything. t is rounded from its interval when
// both ends round to the same value, else on the ring by exact midpoint signs
// (filter::rounded_quotient), else (subnormal or huge) from the rational alpha. Contract in
// oracle/convex_verdict.hpp.
#include "oracle/convex_oracle.hpp"

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::oracle {
namespace {

using namespace filter;
using geom::Vec3;
constexpr std::size_t max_faces = geom::ConvexPolyhedron<double>::max_faces;

// |num / den| for display (every term of the margin is a magnitude).
template <class N>
double approx_magnitude(const N& num, const N& den) {
  return approx(magnitude(N(num / den)));
}

// --- The faces, lifted to N -----------------------------------------------------------
template <class N>
struct Lifted {
  std::size_t count = 0;
  std::array<Vec3<N>, max_faces> n;
  std::array<N, max_faces> s, g, w, nn;  // u.n, d - p.n, |d| + sum |p_k n_k|, n.n
  std::array<bool, max_faces> real{};    // n != 0
  N uu;
};

template <class N>
Lifted<N> lifted(const geom::Ray<double>& ray, const geom::ConvexPolyhedron<double>& poly) {
  Lifted<N> q;
  q.count = std::min(poly.count, max_faces);
  const Vec3<N> p = lift<N>(ray.origin), u = lift<N>(ray.direction);
  q.uu = dot(u, u);
  for (std::size_t i = 0; i < q.count; ++i) {
    const auto& n = poly.normal[i];
    q.real[i] = n.x != 0 || n.y != 0 || n.z != 0;
    q.n[i] = lift<N>(n);
    const N pn = dot(p, q.n[i]), d(poly.offset[i]);
    q.s[i] = dot(u, q.n[i]);
    q.g[i] = d - pn;
    q.w[i] = magnitude(d) + magnitude(p.x * q.n[i].x) + magnitude(p.y * q.n[i].y) +
             magnitude(p.z * q.n[i].z);
    q.nn[i] = dot(q.n[i], q.n[i]);
  }
  return q;
}

// Which value t (or the other end) is.
enum class End { none, zero, lo, hi };

struct Plan {
  End t = End::none, other = End::none;
  int f = -1, b = -1;
};

#define RAYROBUST_TRY(var, expr) \
  const auto var = (expr);       \
  if (!var) return false

// The rank (1, 2 or 3) of the nonzero normals in `active`; nullopt if N cannot tell.
template <class N>
std::optional<int> rank_of(const Lifted<N>& q, const std::array<int, max_faces>& active, int k) {
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b)
      for (int c = b + 1; c < k; ++c) {
        const auto sd = sign_of(dot(q.n[active[a]], cross(q.n[active[b]], q.n[active[c]])));
        if (!sd) return std::nullopt;
        if (*sd != 0) return 3;
      }
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      const Vec3<N> c = cross(q.n[active[a]], q.n[active[b]]);
      for (std::size_t j = 0; j < 3; ++j) {
        const auto sc = sign_of(c[j]);
        if (!sc) return std::nullopt;
        if (*sc != 0) return 2;
      }
    }
  return 1;
}

// The signs of s_i and g_i, I = [lo, hi] with the smallest indices attaining its ends,
// and what the parallel faces and the origin's slacks say.
template <class N>
struct Span {
  std::array<int, max_faces> ss{}, sg{};
  int f = -1, b = -1;
  N lo{0}, hi{0};
  bool violated = false, coplanar = false, origin_in = true, origin_on = false;
  int lo_vs_hi = -1;  // sign of lo - hi; -1 when either is infinite
  int hi_sign = 1;
};

// False when N cannot settle a sign or the order of two alphas.
template <class N>
bool span(const Lifted<N>& q, Span<N>& I) {
  for (std::size_t i = 0; i < q.count; ++i) {
    RAYROBUST_TRY(a, sign_of(q.s[i]));
    RAYROBUST_TRY(c, sign_of(q.g[i]));
    I.ss[i] = *a;
    I.sg[i] = *c;
  }
  for (std::size_t i = 0; i < q.count; ++i) {
    if (I.ss[i] == 0) continue;
    const N alpha = q.g[i] / q.s[i];
    if (I.ss[i] < 0) {
      if (I.f >= 0) {
        RAYROBUST_TRY(c, sign_of(alpha - I.lo));
        if (*c <= 0) continue;
      }
      I.f = static_cast<int>(i);
      I.lo = alpha;
    } else {
      if (I.b >= 0) {
        RAYROBUST_TRY(c, sign_of(alpha - I.hi));
        if (*c >= 0) continue;
      }
      I.b = static_cast<int>(i);
      I.hi = alpha;
    }
  }
  for (std::size_t i = 0; i < q.count; ++i) {
    I.violated |= I.ss[i] == 0 && I.sg[i] < 0;
    I.coplanar |= q.real[i] && I.ss[i] == 0 && I.sg[i] == 0;
    I.origin_in &= I.sg[i] >= 0;
    I.origin_on |= q.real[i] && I.sg[i] == 0;
  }
  if (I.f >= 0 && I.b >= 0) {
    RAYROBUST_TRY(c, sign_of(I.lo - I.hi));
    I.lo_vs_hi = *c;
  }
  if (I.b >= 0) {
    RAYROBUST_TRY(c, sign_of(I.hi));
    I.hi_sign = *c;
  }
  return true;
}

// The margin's terms over N; each add_ is false when N cannot settle its bucket.
template <class N>
struct Terms {
  const Lifted<N>& q;
  const Span<N>& I;
  Margin m;

  std::optional<int> sine(int i) const {  // bucket of sine_i
    return sqrt_bucket_of(N(q.s[i] * q.s[i]), N(q.uu * q.nn[i]));
  }
  double sine_value(int i) const {
    return std::sqrt(approx_magnitude(N(q.s[i] * q.s[i]), N(q.uu * q.nn[i])));
  }
  // gap = (hi - lo) / (|lo| + |hi|), or 1.
  bool add_gap() {
    if (I.f < 0 || I.b < 0) {
      m.min_with(0, 1);
      return true;
    }
    const N num = I.hi - I.lo, den = magnitude(I.lo) + magnitude(I.hi);
    RAYROBUST_TRY(bg, bucket_of(num, den));
    m.min_with(*bg, approx_magnitude(num, den));
    return true;
  }
  bool add_slack(int i) {
    RAYROBUST_TRY(bs, bucket_of(q.g[i], q.w[i]));
    m.min_with(*bs, approx_magnitude(q.g[i], q.w[i]));
    return true;
  }
  bool add_sine(int i) {
    RAYROBUST_TRY(bs, sine(i));
    m.min_with(*bs, sine_value(i));
    return true;
  }
  // A parallel face is violated: the largest slack among the violated faces.
  bool add_violations() {
    for (std::size_t i = 0; i < q.count; ++i) {
      if (I.ss[i] != 0 || I.sg[i] >= 0) continue;
      RAYROBUST_TRY(bs, bucket_of(q.g[i], q.w[i]));
      m.max_with(*bs, approx_magnitude(q.g[i], q.w[i]));
    }
    return true;
  }
  // Entering: min(gap, slack_f, sine_f, slack_b, sine_b) and, for every real face,
  // max(slack_i, sine_i) with the zero ones left out.
  bool add_entering() {
    if (!add_gap() || !add_slack(I.f) || !add_sine(I.f)) return false;
    if (I.b >= 0 && (!add_slack(I.b) || !add_sine(I.b))) return false;
    for (std::size_t i = 0; i < q.count; ++i) {
      if (!q.real[i]) continue;
      Margin larger;
      if (I.sg[i] != 0) {
        RAYROBUST_TRY(bs, bucket_of(q.g[i], q.w[i]));
        larger.max_with(*bs, approx_magnitude(q.g[i], q.w[i]));
      }
      if (I.ss[i] != 0) {
        RAYROBUST_TRY(bs, sine(static_cast<int>(i)));
        larger.max_with(*bs, sine_value(static_cast<int>(i)));
      }
      m.min_with(larger.bucket, larger.value);
    }
    return true;
  }
  // The origin strictly inside: depth, the smallest slack over the real faces (or 1).
  bool add_depth() {
    for (std::size_t i = 0; i < q.count; ++i)
      if (q.real[i] && !add_slack(static_cast<int>(i))) return false;
    if (!m.set) m.min_with(0, 1);
    return true;
  }
};

// lo == hi: the boundary the faces through p + lo u name by the rank of their normals.
template <class N>
std::optional<BoundaryKind> through_point(const Lifted<N>& q, const Span<N>& I) {
  std::array<int, max_faces> active{};
  int k = 0;
  for (std::size_t i = 0; i < q.count; ++i) {
    if (I.ss[i] == 0) continue;
    const auto c = sign_of(q.g[i] / q.s[i] - I.lo);
    if (!c) return std::nullopt;
    if (*c == 0) active[k++] = static_cast<int>(i);
  }
  const auto rank = rank_of(q, active, k);
  if (!rank) return std::nullopt;
  return *rank == 3 ? BoundaryKind::vertex
                    : (*rank == 2 ? BoundaryKind::edge : BoundaryKind::degenerate);
}

void set_margin(ConvexVerdict& out, Decision d, const Margin& m, double sign_of_margin) {
  out.decision = d;
  out.margin_bucket = m.bucket;
  out.margin = sign_of_margin * m.value;
}

void set_boundary(ConvexVerdict& out, BoundaryKind kind) {
  out.decision = Decision::boundary;
  out.boundary = kind;
}

// The decision procedure (first match, convex_verdict.hpp) for u != 0; false when N
// cannot settle it. `out` must be freshly constructed.
template <class N>
bool resolve(const Lifted<N>& q, ConvexVerdict& out, Plan& plan) {
  Span<N> I;
  if (!span(q, I)) return false;
  plan.f = I.f;
  plan.b = I.b;
  Terms<N> terms{q, I, Margin{}};
  if (I.coplanar && !I.violated && I.lo_vs_hi <= 0 && I.hi_sign > 0) {
    set_boundary(out, BoundaryKind::coplanar);
    if (I.f >= 0) {  // where it enters the closed solid, when ahead
      RAYROBUST_TRY(c, sign_of(I.lo));
      if (*c > 0) plan.t = End::lo;
    }
    return true;
  }
  if (I.origin_in && I.origin_on) {
    set_boundary(out, BoundaryKind::origin);
    plan.t = End::zero;
    return true;
  }
  if (I.violated) {
    if (!terms.add_violations()) return false;
    set_margin(out, Decision::miss, terms.m, -1);
    return true;
  }
  if (I.lo_vs_hi > 0) {
    if (!terms.add_gap() || !terms.add_sine(I.f) || !terms.add_sine(I.b)) return false;
    set_margin(out, Decision::miss, terms.m, -1);
    return true;
  }
  if (I.hi_sign < 0) {
    if (!terms.add_slack(I.b)) return false;
    set_margin(out, Decision::miss, terms.m, -1);
    return true;
  }
  if (I.lo_vs_hi == 0) {
    RAYROBUST_TRY(kind, through_point(q, I));
    set_boundary(out, *kind);
    plan.t = End::lo;
    return true;
  }
  int lo_sign = -1;
  if (I.f >= 0) {
    RAYROBUST_TRY(c, sign_of(I.lo));
    lo_sign = *c;
  }
  if (lo_sign > 0) {
    if (!terms.add_entering()) return false;
    set_margin(out, Decision::hit, terms.m, 1);
    out.entering = true;
    out.face = I.f;
    plan.t = End::lo;
    if (I.b >= 0) plan.other = End::hi;
    return true;
  }
  // The origin is strictly inside.
  if (!terms.add_depth()) return false;
  if (I.b < 0) {
    set_margin(out, Decision::miss, terms.m, -1);
    return true;
  }
  set_margin(out, Decision::hit, terms.m, 1);
  out.face = I.b;
  plan.t = End::hi;
  if (I.f >= 0) plan.other = End::lo;
  return true;
}

#undef RAYROBUST_TRY

// --- t ----------------------------------------------------------------------------------
mpq_class exact_alpha(const geom::Ray<double>& ray, const geom::ConvexPolyhedron<double>& poly,
                      int i) {
  const Vec3<mpq_class> p = lift<mpq_class>(ray.origin), u = lift<mpq_class>(ray.direction);
  const Vec3<mpq_class> n = lift<mpq_class>(poly.normal[static_cast<std::size_t>(i)]);
  return mpq_class((mpq_class(poly.offset[static_cast<std::size_t>(i)]) - dot(p, n)) / dot(u, n));
}

int face_of(const Plan& plan, End e) { return e == End::lo ? plan.f : plan.b; }

}  // namespace

ConvexVerdict judge_convex(const geom::Ray<double>& ray, const geom::ConvexPolyhedron<double>& poly,
                           const Request& request) {
  const auto& u = ray.direction;
  if (u.x == 0 && u.y == 0 && u.z == 0) return degenerate<ConvexVerdict>(request);
  constexpr std::size_t max_faces = geom::ConvexPolyhedron<double>::max_faces;
  if (!request.exact_strings && poly.count <= max_faces) {
    // The positions, u and the offsets (the normals stay): alpha and the margin's terms
    // unchanged. (The offsets past `count` are zeros or ignored.)
    const auto& o = ray.origin;
    std::array<double, 6 + max_faces> xs{o.x, o.y, o.z, u.x, u.y, u.z};
    std::copy_n(poly.offset.begin(), poly.count, xs.begin() + 6);
    if (const int k = rescaling(std::span<const double>(xs.data(), 6 + poly.count))) {
      geom::ConvexPolyhedron<double> r = poly;
      for (std::size_t i = 0; i < poly.count; ++i) r.offset[i] = std::ldexp(poly.offset[i], -k);
      return judge_convex({rescaled(o, k), rescaled(u, k)}, r, request);
    }
  }

  // Rounds the value `e` stands for: from its interval when that settles it, else on the
  // ring, else (a subnormal or huge alpha) on the rationals; returns the last stage used.
  const auto fill = [&](ConvexVerdict& v, const Plan& plan, const Lifted<Interval>* q) {
    Stage stage = Stage::interval;
    const auto round = [&](End e, double& d, float& fl, bool want_d, bool want_f) {
      if (e == End::none) return;
      if (e == End::zero) {
        if (want_d) d = 0.0;
        if (want_f) fl = 0.0f;
        return;
      }
      const int i = face_of(plan, e);
      std::optional<double> dd;
      std::optional<float> ff;
      if (q) {
        CGAL::Protect_FPU_rounding<true> protect;
        const Interval alpha =
            q->g[static_cast<std::size_t>(i)] / q->s[static_cast<std::size_t>(i)];
        dd = as_double(alpha);
        ff = as_float(alpha);
      }
      if ((want_d && !dd) || (want_f && !ff)) {
        // alpha = (d - p.n) / (u.n), exact on the ring.
        const auto k = static_cast<std::size_t>(i);
        const Vec3<Ring> p = lift<Ring>(ray.origin), uu = lift<Ring>(ray.direction),
                         n = lift<Ring>(poly.normal[k]);
        const Ring num = Ring(poly.offset[k]) - dot(p, n), den = dot(uu, n);
        if (want_d && !dd) dd = rounded_quotient<double>(num, den);
        if (want_f && !ff) ff = rounded_quotient<float>(num, den);
        stage = std::max(stage, Stage::ring);
      }
      if ((want_d && !dd) || (want_f && !ff)) {
        stage = Stage::rational;
        const mpq_class a = exact_alpha(ray, poly, i);
        if (want_d && !dd) dd = round_to_double(a);
        if (want_f && !ff) ff = round_to_float(a);
      }
      if (want_d) d = *dd;
      if (want_f) fl = *ff;
    };
    round(plan.t, v.t_double, v.t_float, request.t_double, request.t_float);
    if (v.decision == Decision::hit) round(plan.other, v.other_double, v.other_float, true, true);
    return stage;
  };
  // The ring stage's quantities, enclosed an ulp wide (rounding to nearest: filter.hpp).
  const auto enclose = [](const Lifted<Ring>& r) {
    Lifted<Interval> e;
    e.count = r.count;
    e.real = r.real;
    e.uu = enclosure(r.uu);
    for (std::size_t i = 0; i < r.count; ++i) {
      e.n[i] = {enclosure(r.n[i].x), enclosure(r.n[i].y), enclosure(r.n[i].z)};
      e.s[i] = enclosure(r.s[i]);
      e.g[i] = enclosure(r.g[i]);
      e.w[i] = enclosure(r.w[i]);
      e.nn[i] = enclosure(r.nn[i]);
    }
    return e;
  };

  return filtered_plan<ConvexVerdict, Plan>(
      request, [&]<class N>() { return lifted<N>(ray, poly); }, enclose,
      [](const auto& q, ConvexVerdict& v, Plan& plan) { return resolve(q, v, plan); }, fill,
      [&](ConvexVerdict& v, const Lifted<mpq_class>&, const Plan& plan) {
        if (plan.f >= 0) v.lo_exact = exact_alpha(ray, poly, plan.f).get_str();
        if (plan.b >= 0) v.hi_exact = exact_alpha(ray, poly, plan.b).get_str();
      });
}

}  // namespace rayrobust::oracle
