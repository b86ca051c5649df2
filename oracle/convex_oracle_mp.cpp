// The Boost.Multiprecision ray-convex polyhedron oracle (see convex_oracle_mp.hpp; the
// contract is oracle/convex_verdict.hpp).
//
// Method. Every double is m 2^e, read exactly as a fraction of big integers; sums,
// products and quotients of fractions are kept unreduced (denominators > 0), signs and
// comparisons come from integer products, buckets from detail::floor_log2 of integer
// pairs, roundings from detail::round_quotient. No floating-point format sits between
// an exact value and its rounded result; nothing is shared with the primary oracle.
#include "oracle/convex_oracle_mp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "oracle/mp_exact.hpp"

namespace rayrobust::oracle::mp {
namespace {

using namespace detail;  // oracle/mp_exact.hpp
using detail::exact;     // overloaded below for vectors

struct V3 {
  Fraction x, y, z;
};
V3 exact(const geom::Vec3<double>& v) { return {exact(v.x), exact(v.y), exact(v.z)}; }
Fraction dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// floor(log2 |a / b|), a != 0, b > 0.
long bucket(const Fraction& a, const Fraction& b) {
  const Fraction r = absolute(a) / b;
  return floor_log2(r.n, r.d);
}
double value(const Fraction& a, const Fraction& b) {
  const Fraction r = absolute(a) / b;
  return round_quotient<double>(false, r.n, r.d);
}
// A margin: the min (or max) of terms, as an exact bucket and a display value.
struct Margin {
  bool set = false;
  long bucket = 0;
  double value = 0;
  void take(long b, double v, bool smaller) {
    if (!set) {
      bucket = b;
      value = v;
    } else if (smaller) {
      bucket = std::min(bucket, b);
      value = std::min(value, v);
    } else {
      bucket = std::max(bucket, b);
      value = std::max(value, v);
    }
    set = true;
  }
};

// Per face i < count: n_i, s_i = u.n_i, g_i = d_i - p.n_i, w_i (slack_i's scale) and
// whether n_i != 0 (a real face).
struct Faces {
  std::size_t count = 0;
  Fraction uu;  // |u|^2
  std::array<V3, 16> n;
  std::array<Fraction, 16> s, g, w;
  std::array<bool, 16> real{};

  Fraction alpha(std::size_t i) const { return g[i] / s[i]; }
};

Faces read_faces(const geom::Ray<double>& ray, const geom::ConvexPolyhedron<double>& poly,
                 std::size_t count) {
  Faces q;
  q.count = count;
  const V3 p = exact(ray.origin), u = exact(ray.direction);
  q.uu = dot(u, u);
  for (std::size_t i = 0; i < count; ++i) {
    q.n[i] = exact(poly.normal[i]);
    q.real[i] = poly.normal[i].x != 0 || poly.normal[i].y != 0 || poly.normal[i].z != 0;
    const Fraction pn = dot(p, q.n[i]), d = exact(poly.offset[i]);
    q.s[i] = dot(u, q.n[i]);
    q.g[i] = d - pn;
    q.w[i] = absolute(d) + absolute(p.x * q.n[i].x) + absolute(p.y * q.n[i].y) +
             absolute(p.z * q.n[i].z);
  }
  return q;
}

// I = [lo, hi]; f, b the smallest indices attaining them (-1: infinite); and what the
// parallel faces and the origin's slacks say.
struct Span {
  int f = -1, b = -1;
  Fraction lo, hi;
  bool violated = false, coplanar = false, origin_in = true, origin_on = false;
};

Span span(const Faces& q) {
  Span I;
  for (std::size_t i = 0; i < q.count; ++i) {
    const int ss = sign(q.s[i]), sg = sign(q.g[i]);
    if (ss == 0) {
      I.violated = I.violated || sg < 0;
      I.coplanar = I.coplanar || (q.real[i] && sg == 0);
    } else if (ss < 0) {
      const Fraction a = q.alpha(i);
      if (I.f < 0 || compare(a, I.lo) > 0) {
        I.f = static_cast<int>(i);
        I.lo = a;
      }
    } else {
      const Fraction a = q.alpha(i);
      if (I.b < 0 || compare(a, I.hi) < 0) {
        I.b = static_cast<int>(i);
        I.hi = a;
      }
    }
    I.origin_in = I.origin_in && sg >= 0;
    I.origin_on = I.origin_on || (q.real[i] && sg == 0);
  }
  return I;
}

// lo == hi: the faces through the point p + lo u; their normals' rank names the boundary.
BoundaryKind through_point(const Faces& q, const Fraction& lo) {
  std::array<std::size_t, 16> on{};
  std::size_t k = 0;
  for (std::size_t i = 0; i < q.count; ++i)
    if (sign(q.s[i]) != 0 && compare(q.alpha(i), lo) == 0) on[k++] = i;
  int rank = 1;
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t c = a + 1; c < k; ++c) {
      const V3 x = cross(q.n[on[a]], q.n[on[c]]);
      if (sign(x.x) != 0 || sign(x.y) != 0 || sign(x.z) != 0) rank = std::max(rank, 2);
      for (std::size_t e = c + 1; e < k; ++e)
        if (sign(dot(q.n[on[e]], x)) != 0) rank = 3;
    }
  return rank == 3   ? BoundaryKind::vertex
         : rank == 2 ? BoundaryKind::edge
                     : BoundaryKind::degenerate;
}

// The verdict being written, with the margin's terms and the t's roundings.
struct Judgement {
  const Faces& q;
  const Span& I;
  const Request& request;
  ConvexVerdict v = fresh<ConvexVerdict>();
  Margin m;

  static std::size_t face(int i) { return static_cast<std::size_t>(i); }
  void gap() {
    if (I.f < 0 || I.b < 0) return m.take(0, 1.0, true);
    const Fraction num = I.hi - I.lo, den = absolute(I.lo) + absolute(I.hi);
    m.take(bucket(num, den), value(num, den), true);
  }
  void slack(std::size_t i, bool smaller) {
    m.take(bucket(q.g[i], q.w[i]), value(q.g[i], q.w[i]), smaller);
  }
  void sine(std::size_t i) {
    const Fraction s2 = q.s[i] * q.s[i], den = q.uu * dot(q.n[i], q.n[i]);
    m.take(floor_half(bucket(s2, den)), std::sqrt(value(s2, den)), true);
  }
  void set_t(const Fraction& t) {
    if (request.t_double) v.t_double = rounded<double>(t);
    if (request.t_float) v.t_float = rounded<float>(t);
  }
  void set_other(const Fraction& t) {
    v.other_double = rounded<double>(t);
    v.other_float = rounded<float>(t);
  }
  void finish(Decision d, double sign_of_margin) {
    v.decision = d;
    v.margin_bucket = static_cast<int>(m.bucket);
    v.margin = sign_of_margin * m.value;
  }
  void boundary(BoundaryKind kind) {
    v.decision = Decision::boundary;
    v.boundary = kind;
  }

  // lo > 0: the hit entering through f.
  void entering() {
    gap();
    slack(face(I.f), true);
    sine(face(I.f));
    if (I.b >= 0) {
      slack(face(I.b), true);
      sine(face(I.b));
    }
    for (std::size_t i = 0; i < q.count; ++i) {
      if (!q.real[i]) continue;
      // max(slack_i, sine_i), a zero one left out (never both: that face is coplanar).
      long bk = std::numeric_limits<long>::min();
      double val = 0;
      if (sign(q.g[i]) != 0) {
        bk = bucket(q.g[i], q.w[i]);
        val = value(q.g[i], q.w[i]);
      }
      if (sign(q.s[i]) != 0) {
        const Fraction s2 = q.s[i] * q.s[i], den = q.uu * dot(q.n[i], q.n[i]);
        bk = std::max(bk, floor_half(bucket(s2, den)));
        val = std::max(val, std::sqrt(value(s2, den)));
      }
      m.take(bk, val, true);
    }
    finish(Decision::hit, 1);
    v.entering = true;
    v.face = I.f;
    set_t(I.lo);
    if (I.b >= 0) set_other(I.hi);
  }

  // The origin strictly inside: the hit leaving through b, or a miss without b.
  void from_inside() {
    for (std::size_t i = 0; i < q.count; ++i)
      if (q.real[i]) slack(i, true);
    if (!m.set) m.take(0, 1.0, true);
    if (I.b < 0) return finish(Decision::miss, -1);
    finish(Decision::hit, 1);
    v.face = I.b;
    set_t(I.hi);
    if (I.f >= 0) set_other(I.lo);
  }

  // The decision, first match (oracle/convex_verdict.hpp).
  void decide() {
    const int lo_hi = I.f >= 0 && I.b >= 0 ? compare(I.lo, I.hi) : -1;
    const int hi_sign = I.b >= 0 ? sign(I.hi) : 1;
    if (I.coplanar && !I.violated && lo_hi <= 0 && hi_sign > 0) {
      boundary(BoundaryKind::coplanar);
      if (I.f >= 0 && sign(I.lo) > 0) set_t(I.lo);  // where it enters the closed solid
    } else if (I.origin_in && I.origin_on) {
      boundary(BoundaryKind::origin);
      set_t(Fraction{});
    } else if (I.violated) {
      for (std::size_t i = 0; i < q.count; ++i)
        if (sign(q.s[i]) == 0 && sign(q.g[i]) < 0) slack(i, false);
      finish(Decision::miss, -1);
    } else if (lo_hi > 0) {
      gap();
      sine(face(I.f));
      sine(face(I.b));
      finish(Decision::miss, -1);
    } else if (hi_sign < 0) {
      slack(face(I.b), true);
      finish(Decision::miss, -1);
    } else if (lo_hi == 0) {
      boundary(through_point(q, I.lo));
      set_t(I.lo);
    } else if (I.f >= 0 && sign(I.lo) > 0) {
      entering();
    } else {
      from_inside();
    }
  }
};

}  // namespace

ConvexVerdict judge_convex(const geom::Ray<double>& ray, const geom::ConvexPolyhedron<double>& poly,
                           const Request& request) {
  const std::size_t count = std::min(poly.count, poly.normal.size());
  bool finite_input = geom::all_finite(ray.origin) && geom::all_finite(ray.direction);
  for (std::size_t i = 0; i < count; ++i)
    finite_input =
        finite_input && geom::all_finite(poly.normal[i]) && std::isfinite(poly.offset[i]);
  if (!finite_input)
    throw std::invalid_argument("rayrobust::oracle::mp::judge_convex: non-finite input");

  const auto& dir = ray.direction;
  if (dir.x == 0 && dir.y == 0 && dir.z == 0) {
    return degenerate<ConvexVerdict>();
  }

  const Faces q = read_faces(ray, poly, count);
  const Span I = span(q);
  Judgement j{q, I, request, fresh<ConvexVerdict>(), Margin{}};
  if (request.exact_strings) {
    if (I.f >= 0) j.v.lo_exact = fraction(I.lo.n, I.lo.d);
    if (I.b >= 0) j.v.hi_exact = fraction(I.hi.n, I.hi.d);
  }
  j.decide();
  return j.v;
}

}  // namespace rayrobust::oracle::mp
