// The Boost.Multiprecision ray-triangle oracle (see triangle_oracle_mp.hpp).
//
// Method. Every double is m * 2^e with an integer m; with E the smallest such e over the
// fifteen coordinates, the case scaled by 2^-E has integer coordinates only. Every
// quantity of the contract is homogeneous of degree zero in that scaling (t = num / S
// and b_i = V_i / S are ratios of cubics, s2 and o2 ratios of sextics), so the whole
// verdict is computed on integers: signs, floor_log2 by bit lengths and one comparison,
// correct rounding by one integer division. No rational normalisation (gcd) is needed
// except for the optional exact strings. The integers are a fixed-width cpp_int when a
// bit-length bound proves it cannot overflow (the common case, no allocation), else
// the unbounded cpp_int. The shared integer helpers are in oracle/mp_exact.hpp.
#include "oracle/triangle_oracle_mp.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "oracle/mp_exact.hpp"

namespace rayrobust::oracle::mp {
namespace {

using namespace detail;  // oracle/mp_exact.hpp

template <class Int>
IVec<Int> operator-(const IVec<Int>& a, const IVec<Int>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}

template <class Int>
IVec<Int> cross(const IVec<Int>& a, const IVec<Int>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <class Int>
bool is_zero(const IVec<Int>& a) {
  return a.x.is_zero() && a.y.is_zero() && a.z.is_zero();
}

template <class Int>
const Int& component(const IVec<Int>& a, int i) {
  return i == 0 ? a.x : (i == 1 ? a.y : a.z);
}

// ---- rays in the triangle's plane ----------------------------------------------------

template <class Int>
struct I2 {
  Int x, y;
};

template <class Int>
I2<Int> operator-(const I2<Int>& a, const I2<Int>& b) {
  return {a.x - b.x, a.y - b.y};
}
template <class Int>
Int cross2(const I2<Int>& a, const I2<Int>& b) {
  return a.x * b.y - a.y * b.x;
}
template <class Int>
Int dot2(const I2<Int>& a, const I2<Int>& b) {
  return a.x * b.x + a.y * b.y;
}

// Does the closed ray {p + t d : t >= 0}, d != 0, meet the closed segment [a, b]?
template <class Int>
bool ray_meets_segment(const I2<Int>& p, const I2<Int>& d, const I2<Int>& a, const I2<Int>& b) {
  const I2<Int> pa = a - p, pb = b - p;
  const int oa = cross2(d, pa).sign(), ob = cross2(d, pb).sign();
  if (oa * ob > 0) return false;  // both ends strictly on one side of the line
  if (oa == 0 && ob == 0) {       // the segment lies on the ray's line
    return dot2(d, pa).sign() >= 0 || dot2(d, pb).sign() >= 0;
  }
  // One crossing point p + t d of the line with the segment:
  // t cross(d, b - a) = cross(a - p, b - a), where cross(d, b - a) = cross(d, pb) -
  // cross(d, pa) != 0 (the two are not both zero and not of one strict sign).
  const I2<Int> ab = b - a;
  return cross2(pa, ab).sign() * cross2(d, ab).sign() >= 0;
}

// The ray p + t u lies in the plane of the non-degenerate triangle (u . n == 0 and
// n . (v0 - p) == 0): does the closed ray from p meet the closed triangle? In 2D after
// dropping the coordinate of n's largest component (the projection is then one to one
// on the plane and keeps the triangle non-degenerate).
template <class Int>
bool coplanar_meets(const IVec<Int>& p, const IVec<Int>& u, const IVec<Int>& v0,
                    const IVec<Int>& v1, const IVec<Int>& v2, const IVec<Int>& n) {
  const Int ax = abs(n.x), ay = abs(n.y), az = abs(n.z);
  const int drop = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
  const int i = (drop + 1) % 3, j = (drop + 2) % 3;
  auto project = [&](const IVec<Int>& v) { return I2<Int>{component(v, i), component(v, j)}; };
  const I2<Int> P = project(p), d = project(u), A = project(v0), B = project(v1), C = project(v2);

  const int s0 = cross2(B - A, P - A).sign();
  const int s1 = cross2(C - B, P - B).sign();
  const int s2 = cross2(A - C, P - C).sign();
  if ((s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0)) return true;
  if (d.x.is_zero() && d.y.is_zero()) return false;  // u == 0: the ray is {p}
  // p is outside a convex closed set: the ray meets it iff it meets its boundary.
  return ray_meets_segment(P, d, A, B) || ray_meets_segment(P, d, B, C) ||
         ray_meets_segment(P, d, C, A);
}

// The case on integers: p, u and the vertices, with the plane's quantities.
template <class Int>
struct Case {
  IVec<Int> p, u, v0, v1, v2;
  IVec<Int> e01, e02, n;  // the edges from v0, n = e01 x e02
  IVec<Int> a;            // v0 - p
  Int num, S, nn;         // t = num / S, S = u.n, nn = n.n

  // o2 = num^2 / (|n|^2 L2): its numerator and denominator.
  std::pair<Int, Int> o_terms() const {
    const IVec<Int> e12 = v2 - v1;
    const Int L2 = std::max({dot(e01, e01), dot(e02, e02), dot(e12, e12)});
    return {num * num, nn * L2};
  }
  // s2 = S^2 / (|u|^2 |n|^2).
  std::pair<Int, Int> s_terms() const { return {S * S, dot(u, u) * nn}; }
};

template <class Int>
Case<Int> integer_triangle(const std::array<Dyadic, 15>& d, long e_min) {
  std::array<IVec<Int>, 5> w;
  for (std::size_t k = 0; k < 15; ++k) {
    IVec<Int>& v = w[k / 3];
    (k % 3 == 0 ? v.x : (k % 3 == 1 ? v.y : v.z)) = scaled_integer<Int>(d[k], e_min);
  }
  Case<Int> c{w[0], w[1], w[2], w[3], w[4], {}, {}, {}, {}, {}, {}, {}};
  c.e01 = c.v1 - c.v0;
  c.e02 = c.v2 - c.v0;
  c.n = cross(c.e01, c.e02);
  c.a = c.v0 - c.p;
  c.num = dot(c.n, c.a);
  c.S = dot(c.u, c.n);
  c.nn = dot(c.n, c.n);
  return c;
}

template <class Int>
long bucket_of(const std::pair<Int, Int>& x) {
  return floor_half(floor_log2(x.first, x.second));
}
template <class Int>
double value_of(const std::pair<Int, Int>& x) {
  return sqrt_ratio(x.first, x.second);
}

// S == 0: parallel to the plane (or u == 0).
template <class Int>
void judge_parallel(const Case<Int>& c, TriangleVerdict& verdict) {
  if (!c.num.is_zero()) {
    const auto o = c.o_terms();
    verdict.decision = Decision::miss;
    verdict.margin_bucket = static_cast<int>(bucket_of(o));
    verdict.margin = -value_of(o);
    return;
  }
  verdict.decision =
      coplanar_meets(c.p, c.u, c.v0, c.v1, c.v2, c.n) ? Decision::boundary : Decision::miss;
  // A zero direction makes the "ray" the point p: a degenerate ray, not a coplanar one.
  const bool zero_direction = is_zero(c.u);
  verdict.boundary = verdict.decision != Decision::boundary ? BoundaryKind::none
                     : zero_direction                       ? BoundaryKind::degenerate
                                                            : BoundaryKind::coplanar;
}

// S != 0: the signed volumes V_i (b_i = V_i / S), the smallest b and the signs.
template <class Int>
struct Crossing {
  std::array<Int, 3> V;
  Int absS;
  int kmin = 0, zeros = 0, b_sign = 0, t_sign = 0;

  long bucket_b() const { return floor_log2(abs(V[kmin]), absS); }
  double abs_b() const { return round_quotient<double>(false, abs(V[kmin]), absS); }
};

template <class Int>
Crossing<Int> crossing(const Case<Int>& c) {
  Crossing<Int> x;
  // Signed volumes; V0 + V1 + V2 == S.
  const IVec<Int> pb = c.v1 - c.p, pc = c.v2 - c.p;
  x.V[0] = dot(c.u, cross(pb, pc));
  x.V[1] = dot(c.u, cross(pc, c.a));
  x.V[2] = c.S - x.V[0] - x.V[1];
  // Signs relative to S > 0: b_i has the sign of sS * V_i, t that of sS * num.
  const int sS = c.S.sign();
  x.absS = abs(c.S);
  for (int k = 0; k < 3; ++k) {
    if (x.V[k].is_zero()) ++x.zeros;
    // b_k < b_kmin  <=>  sS * V_k < sS * V_kmin
    if (sS * x.V[k].compare(x.V[x.kmin]) < 0) x.kmin = k;
  }
  x.b_sign = sS * x.V[x.kmin].sign();
  x.t_sign = sS * c.num.sign();
  return x;
}

// The decision from the signs of t and of the smallest b; true when the answer has a
// point (hits and boundaries at t >= 0).
template <class Int>
bool judge_crossing(const Case<Int>& c, const Crossing<Int>& x, TriangleVerdict& verdict) {
  const auto miss_by_b = [&] {
    const auto s = c.s_terms();
    verdict.decision = Decision::miss;
    verdict.margin_bucket = static_cast<int>(std::min(x.bucket_b(), bucket_of(s)));
    verdict.margin = -std::min(x.abs_b(), value_of(s));
  };
  if (x.t_sign > 0) {
    if (x.b_sign > 0) {
      const auto o = c.o_terms(), s = c.s_terms();
      verdict.decision = Decision::hit;
      verdict.margin_bucket =
          static_cast<int>(std::min({x.bucket_b(), bucket_of(o), bucket_of(s)}));
      verdict.margin = std::min({x.abs_b(), value_of(o), value_of(s)});
    } else if (x.b_sign == 0) {
      verdict.decision = Decision::boundary;
      verdict.boundary = x.zeros >= 2 ? BoundaryKind::vertex : BoundaryKind::edge;
    } else {
      miss_by_b();
    }
    return verdict.decision != Decision::miss;
  }
  if (x.t_sign == 0) {
    if (x.b_sign >= 0) {
      verdict.decision = Decision::boundary;
      verdict.boundary = BoundaryKind::origin;
      return true;
    }
    miss_by_b();
    return false;
  }
  // Behind the origin: o is violated, and |b| too when b < 0.
  const auto o = c.o_terms(), s = c.s_terms();
  long violated = bucket_of(o);
  double violated_value = value_of(o);
  if (x.b_sign < 0) {
    violated = std::max(violated, x.bucket_b());
    violated_value = std::max(violated_value, x.abs_b());
  }
  verdict.decision = Decision::miss;
  verdict.margin_bucket = static_cast<int>(std::min(violated, bucket_of(s)));
  verdict.margin = -std::min(violated_value, value_of(s));
  return false;
}

// The verdict from the integer coordinates: all of the contract's arithmetic.
template <class Int>
TriangleVerdict judge_exact(const std::array<Dyadic, 15>& d, long e_min, const Request& request) {
  const Case<Int> c = integer_triangle<Int>(d, e_min);
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  TriangleVerdict verdict = fresh<TriangleVerdict>();
  verdict.barycentric = {nan, nan, nan};
  if (is_zero(c.n)) {
    verdict.decision = Decision::boundary;
    verdict.boundary = BoundaryKind::degenerate;
    return verdict;
  }
  verdict.facing = c.S.sign();  // 0 when parallel (and, above, when degenerate)
  if (c.S.is_zero()) {
    judge_parallel(c, verdict);
    return verdict;
  }

  const Crossing<Int> x = crossing(c);
  for (int k = 0; k < 3; ++k) verdict.barycentric[k] = round_ratio<double>(x.V[k], c.S);
  if (request.exact_strings) {
    for (int k = 0; k < 3; ++k) verdict.barycentric_exact[k] = fraction(x.V[k], c.S);
  }
  if (judge_crossing(c, x, verdict)) {
    // t = num / S >= 0 (exactly 0 for the origin kind).
    const Int abs_num = abs(c.num);
    if (request.t_double) verdict.t_double = round_quotient<double>(false, abs_num, x.absS);
    if (request.t_float) verdict.t_float = round_quotient<float>(false, abs_num, x.absS);
    for (int k = 0; k < 3; ++k) {
      if (request.t_double) verdict.b_double[k] = round_ratio<double>(x.V[k], c.S);
      if (request.t_float) verdict.b_float[k] = round_ratio<float>(x.V[k], c.S);
    }
    if (request.exact_strings) verdict.t_exact = fraction(c.num, c.S);
  }
  return verdict;
}

}  // namespace

TriangleVerdict judge_triangle(const geom::Ray<double>& ray, const geom::Triangle<double>& tri,
                               const Request& request) {
  const std::array<const geom::Vec3<double>*, 5> points = {&ray.origin, &ray.direction, &tri.v0,
                                                           &tri.v1, &tri.v2};
  for (const auto* v : points) {
    if (!geom::all_finite(*v)) {
      throw std::invalid_argument("rayrobust::oracle::mp::judge_triangle: non-finite input");
    }
  }

  // Every coordinate as m 2^e; the case scaled by 2^-e_min has integer coordinates.
  std::array<double, 15> x{};
  for (std::size_t k = 0; k < 15; ++k) x[k] = (*points[k / 3])[k % 3];
  const IntegerCase<15> c = integer_case(x);

  // Bit bound: every integer coordinate is below 2^B. Differences are below 2^(B+1),
  // n and the cross products below 2^(2B+3), num, S and V_i below 2^(3B+6), the four
  // sextics of s2 and o2 below 2^(6B+12); floor_log2 and the rounding shift an operand
  // by at most the other's length plus 55 bits, and the coplanar test stays below
  // 2^(2B+4). So 6B + 80 bits are enough for every intermediate.
  const long B = c.bits;
  if (6 * B + 80 <= static_cast<long>(fixed_bits) - 8)
    return judge_exact<FixedInt>(c.d, c.e_min, request);
  return judge_exact<BigInt>(c.d, c.e_min, request);
}

}  // namespace rayrobust::oracle::mp
