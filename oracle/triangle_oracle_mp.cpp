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
struct IVec {
  Int x, y, z;
};

template <class Int>
IVec<Int> operator-(const IVec<Int>& a, const IVec<Int>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}

template <class Int>
IVec<Int> cross(const IVec<Int>& a, const IVec<Int>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <class Int>
Int dot(const IVec<Int>& a, const IVec<Int>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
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

// The verdict from the integer coordinates: all of the contract's arithmetic.
template <class Int>
TriangleVerdict judge_exact(const std::array<Dyadic, 15>& d, long e_min, const Request& request) {
  std::array<IVec<Int>, 5> w;
  for (std::size_t k = 0; k < 15; ++k) {
    Int value = d[k].m == 0 ? Int(0) : shifted(Int(d[k].m), d[k].e - e_min);
    IVec<Int>& v = w[k / 3];
    (k % 3 == 0 ? v.x : (k % 3 == 1 ? v.y : v.z)) = std::move(value);
  }
  const IVec<Int>&p = w[0], &u = w[1], &v0 = w[2], &v1 = w[3], &v2 = w[4];

  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  TriangleVerdict verdict = fresh<TriangleVerdict>();
  verdict.barycentric = {nan, nan, nan};

  const IVec<Int> e01 = v1 - v0, e02 = v2 - v0;
  const IVec<Int> n = cross(e01, e02);
  if (is_zero(n)) {
    verdict.decision = Decision::boundary;
    verdict.boundary = BoundaryKind::degenerate;
    return verdict;
  }

  const IVec<Int> a = v0 - p;
  const Int num = dot(n, a);  // t = num / S
  const Int S = dot(u, n);
  const Int nn = dot(n, n);
  verdict.facing = S.sign();  // 0 when parallel (and, above, when degenerate)

  // o2 = num^2 / (|n|^2 L2): its bucket and its display value.
  auto o_terms = [&] {
    const IVec<Int> e12 = v2 - v1;
    const Int L2 = std::max({dot(e01, e01), dot(e02, e02), dot(e12, e12)});
    return std::pair<Int, Int>{num * num, nn * L2};
  };

  if (S.is_zero()) {  // parallel to the plane (or u == 0)
    if (!num.is_zero()) {
      const auto [o_num, o_den] = o_terms();
      verdict.decision = Decision::miss;
      verdict.margin_bucket = static_cast<int>(floor_half(floor_log2(o_num, o_den)));
      verdict.margin = -sqrt_ratio(o_num, o_den);
    } else {
      verdict.decision = coplanar_meets(p, u, v0, v1, v2, n) ? Decision::boundary : Decision::miss;
      // A zero direction makes the "ray" the point p: a degenerate ray, not a coplanar one.
      const bool zero_direction = u.x.is_zero() && u.y.is_zero() && u.z.is_zero();
      verdict.boundary = verdict.decision != Decision::boundary ? BoundaryKind::none
                         : zero_direction                       ? BoundaryKind::degenerate
                                                                : BoundaryKind::coplanar;
    }
    return verdict;
  }

  // Signed volumes; V0 + V1 + V2 == S.
  const IVec<Int> pb = v1 - p, pc = v2 - p;
  std::array<Int, 3> V;
  V[0] = dot(u, cross(pb, pc));
  V[1] = dot(u, cross(pc, a));
  V[2] = S - V[0] - V[1];

  for (int k = 0; k < 3; ++k) verdict.barycentric[k] = round_ratio<double>(V[k], S);
  if (request.exact_strings) {
    for (int k = 0; k < 3; ++k) verdict.barycentric_exact[k] = fraction(V[k], S);
  }

  // Signs relative to S > 0: b_i has the sign of sS * V_i, t that of sS * num.
  const int sS = S.sign();
  const Int absS = abs(S);
  int kmin = 0, zeros = 0;
  for (int k = 0; k < 3; ++k) {
    if (V[k].is_zero()) ++zeros;
    // b_k < b_kmin  <=>  sS * V_k < sS * V_kmin
    if (sS * V[k].compare(V[kmin]) < 0) kmin = k;
  }
  const int b_sign = sS * V[kmin].sign();
  const int t_sign = sS * num.sign();

  auto bucket_b = [&] { return floor_log2(abs(V[kmin]), absS); };
  auto abs_b = [&] { return round_quotient<double>(false, abs(V[kmin]), absS); };
  auto s_terms = [&] { return std::pair<Int, Int>{S * S, dot(u, u) * nn}; };
  auto bucket_of = [](const std::pair<Int, Int>& x) {
    return floor_half(floor_log2(x.first, x.second));
  };
  auto value_of = [](const std::pair<Int, Int>& x) { return sqrt_ratio(x.first, x.second); };

  bool has_point = false;
  if (t_sign > 0) {
    if (b_sign > 0) {
      const auto o = o_terms(), s = s_terms();
      verdict.decision = Decision::hit;
      verdict.margin_bucket = static_cast<int>(std::min({bucket_b(), bucket_of(o), bucket_of(s)}));
      verdict.margin = std::min({abs_b(), value_of(o), value_of(s)});
    } else if (b_sign == 0) {
      verdict.decision = Decision::boundary;
      verdict.boundary = zeros >= 2 ? BoundaryKind::vertex : BoundaryKind::edge;
    } else {
      const auto s = s_terms();
      verdict.decision = Decision::miss;
      verdict.margin_bucket = static_cast<int>(std::min(bucket_b(), bucket_of(s)));
      verdict.margin = -std::min(abs_b(), value_of(s));
    }
    has_point = verdict.decision != Decision::miss;
  } else if (t_sign == 0) {
    if (b_sign >= 0) {
      verdict.decision = Decision::boundary;
      verdict.boundary = BoundaryKind::origin;
      has_point = true;
    } else {
      const auto s = s_terms();
      verdict.decision = Decision::miss;
      verdict.margin_bucket = static_cast<int>(std::min(bucket_b(), bucket_of(s)));
      verdict.margin = -std::min(abs_b(), value_of(s));
    }
  } else {  // behind the origin: o is violated, and |b| too when b < 0
    const auto o = o_terms(), s = s_terms();
    long violated = bucket_of(o);
    double violated_value = value_of(o);
    if (b_sign < 0) {
      violated = std::max(violated, bucket_b());
      violated_value = std::max(violated_value, abs_b());
    }
    verdict.decision = Decision::miss;
    verdict.margin_bucket = static_cast<int>(std::min(violated, bucket_of(s)));
    verdict.margin = -std::min(violated_value, value_of(s));
  }

  if (has_point) {
    // t = num / S >= 0 (exactly 0 for the origin kind).
    const Int abs_num = abs(num);
    if (request.t_double) verdict.t_double = round_quotient<double>(false, abs_num, absS);
    if (request.t_float) verdict.t_float = round_quotient<float>(false, abs_num, absS);
    if (request.exact_strings) verdict.t_exact = fraction(num, S);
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
