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

struct Q {
  BigInt n, d{1};  // n / d, d > 0
};

Q exact(double x) {
  const Dyadic v = decompose(x);
  if (v.m == 0) return {};
  if (v.e >= 0) return {shifted(BigInt(v.m), v.e), BigInt(1)};
  return {BigInt(v.m), shifted(BigInt(1), -v.e)};
}
Q operator+(const Q& a, const Q& b) { return {a.n * b.d + b.n * a.d, a.d * b.d}; }
Q operator-(const Q& a, const Q& b) { return {a.n * b.d - b.n * a.d, a.d * b.d}; }
Q operator*(const Q& a, const Q& b) { return {a.n * b.n, a.d * b.d}; }
Q operator/(const Q& a, const Q& b) {  // b != 0
  return b.n.sign() < 0 ? Q{-(a.n * b.d), a.d * -b.n} : Q{a.n * b.d, a.d * b.n};
}
Q absolute(const Q& a) { return {abs(a.n), a.d}; }
int sign(const Q& a) { return a.n.sign(); }
int compare(const Q& a, const Q& b) { return sign(a - b); }

struct V3 {
  Q x, y, z;
};
V3 exact(const geom::Vec3<double>& v) { return {exact(v.x), exact(v.y), exact(v.z)}; }
Q dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// floor(log2 |a / b|), a != 0, b > 0.
long bucket(const Q& a, const Q& b) {
  const Q r = absolute(a) / b;
  return floor_log2(r.n, r.d);
}
double value(const Q& a, const Q& b) {
  const Q r = absolute(a) / b;
  return round_quotient<double>(false, r.n, r.d);
}
template <class T>
T rounded(const Q& a) {
  return round_quotient<T>(a.n.sign() < 0, BigInt(abs(a.n)), a.d);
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

  ConvexVerdict v = fresh<ConvexVerdict>();
  const auto& dir = ray.direction;
  if (dir.x == 0 && dir.y == 0 && dir.z == 0) {
    v.decision = Decision::boundary;
    v.boundary = BoundaryKind::degenerate;
    return v;
  }

  const V3 p = exact(ray.origin), u = exact(ray.direction);
  const Q uu = dot(u, u);
  std::array<V3, 16> n;
  std::array<Q, 16> s, g, w;
  std::array<bool, 16> real{};
  for (std::size_t i = 0; i < count; ++i) {
    n[i] = exact(poly.normal[i]);
    real[i] = poly.normal[i].x != 0 || poly.normal[i].y != 0 || poly.normal[i].z != 0;
    const Q pn = dot(p, n[i]), d = exact(poly.offset[i]);
    s[i] = dot(u, n[i]);
    g[i] = d - pn;
    w[i] = absolute(d) + absolute(p.x * n[i].x) + absolute(p.y * n[i].y) + absolute(p.z * n[i].z);
  }
  const auto alpha = [&](std::size_t i) { return g[i] / s[i]; };

  // I = [lo, hi]; f, b the smallest indices attaining them (-1: infinite).
  int f = -1, b = -1;
  Q lo, hi;
  bool violated = false, coplanar = false, origin_in = true, origin_on = false;
  for (std::size_t i = 0; i < count; ++i) {
    const int ss = sign(s[i]), sg = sign(g[i]);
    if (ss == 0) {
      violated = violated || sg < 0;
      coplanar = coplanar || (real[i] && sg == 0);
    } else if (ss < 0) {
      const Q a = alpha(i);
      if (f < 0 || compare(a, lo) > 0) {
        f = static_cast<int>(i);
        lo = a;
      }
    } else {
      const Q a = alpha(i);
      if (b < 0 || compare(a, hi) < 0) {
        b = static_cast<int>(i);
        hi = a;
      }
    }
    origin_in = origin_in && sg >= 0;
    origin_on = origin_on || (real[i] && sg == 0);
  }
  if (request.exact_strings) {
    if (f >= 0) v.lo_exact = fraction(lo.n, lo.d);
    if (b >= 0) v.hi_exact = fraction(hi.n, hi.d);
  }
  const bool both = f >= 0 && b >= 0;
  const int lo_hi = both ? compare(lo, hi) : -1;
  const int hi_sign = b >= 0 ? sign(hi) : 1;
  const auto fb = [](int i) { return static_cast<std::size_t>(i); };

  Margin m;
  const auto gap = [&] {
    if (!both) return m.take(0, 1.0, true);
    const Q num = hi - lo, den = absolute(lo) + absolute(hi);
    m.take(bucket(num, den), value(num, den), true);
  };
  const auto slack = [&](std::size_t i, bool smaller) {
    m.take(bucket(g[i], w[i]), value(g[i], w[i]), smaller);
  };
  const auto sine = [&](std::size_t i) {
    const Q s2 = s[i] * s[i], den = uu * dot(n[i], n[i]);
    m.take(floor_half(bucket(s2, den)), std::sqrt(value(s2, den)), true);
  };
  const auto set_t = [&](const Q& t) {
    if (request.t_double) v.t_double = rounded<double>(t);
    if (request.t_float) v.t_float = rounded<float>(t);
  };
  const auto finish = [&](Decision d, double sign_of_margin) {
    v.decision = d;
    v.margin_bucket = static_cast<int>(m.bucket);
    v.margin = sign_of_margin * m.value;
  };

  if (coplanar && !violated && lo_hi <= 0 && hi_sign > 0) {
    v.decision = Decision::boundary;
    v.boundary = BoundaryKind::coplanar;
  } else if (origin_in && origin_on) {
    v.decision = Decision::boundary;
    v.boundary = BoundaryKind::origin;
    set_t(Q{});
  } else if (violated) {
    for (std::size_t i = 0; i < count; ++i)
      if (sign(s[i]) == 0 && sign(g[i]) < 0) slack(i, false);
    finish(Decision::miss, -1);
  } else if (lo_hi > 0) {
    gap();
    sine(fb(f));
    sine(fb(b));
    finish(Decision::miss, -1);
  } else if (hi_sign < 0) {
    slack(fb(b), true);
    finish(Decision::miss, -1);
  } else if (lo_hi == 0) {
    // The faces through the point: their normals' rank names the boundary.
    std::array<std::size_t, 16> on{};
    std::size_t k = 0;
    for (std::size_t i = 0; i < count; ++i)
      if (sign(s[i]) != 0 && compare(alpha(i), lo) == 0) on[k++] = i;
    int rank = 1;
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t c = a + 1; c < k; ++c) {
        const V3 x = cross(n[on[a]], n[on[c]]);
        if (sign(x.x) != 0 || sign(x.y) != 0 || sign(x.z) != 0) rank = std::max(rank, 2);
        for (std::size_t e = c + 1; e < k; ++e)
          if (sign(dot(n[on[e]], x)) != 0) rank = 3;
      }
    v.decision = Decision::boundary;
    v.boundary = rank == 3   ? BoundaryKind::vertex
                 : rank == 2 ? BoundaryKind::edge
                             : BoundaryKind::degenerate;
    set_t(lo);
  } else if (f >= 0 && sign(lo) > 0) {
    gap();
    slack(fb(f), true);
    sine(fb(f));
    if (b >= 0) {
      slack(fb(b), true);
      sine(fb(b));
    }
    for (std::size_t i = 0; i < count; ++i) {
      if (!real[i]) continue;
      // max(slack_i, sine_i), a zero one left out (never both: that face is coplanar).
      long bk = std::numeric_limits<long>::min();
      double val = 0;
      if (sign(g[i]) != 0) {
        bk = bucket(g[i], w[i]);
        val = value(g[i], w[i]);
      }
      if (sign(s[i]) != 0) {
        const Q s2 = s[i] * s[i], den = uu * dot(n[i], n[i]);
        bk = std::max(bk, floor_half(bucket(s2, den)));
        val = std::max(val, std::sqrt(value(s2, den)));
      }
      m.take(bk, val, true);
    }
    finish(Decision::hit, 1);
    v.entering = true;
    v.face = f;
    set_t(lo);
    if (b >= 0) {
      v.other_double = rounded<double>(hi);
      v.other_float = rounded<float>(hi);
    }
  } else {  // the origin strictly inside
    for (std::size_t i = 0; i < count; ++i)
      if (real[i]) slack(i, true);
    if (!m.set) m.take(0, 1.0, true);
    if (b < 0) {
      finish(Decision::miss, -1);
    } else {
      finish(Decision::hit, 1);
      v.face = b;
      set_t(hi);
      if (f >= 0) {
        v.other_double = rounded<double>(lo);
        v.other_float = rounded<float>(lo);
      }
    }
  }
  return v;
}

}  // namespace rayrobust::oracle::mp
