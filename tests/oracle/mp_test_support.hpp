// What the hand-case and property tests of the independent (Boost.Multiprecision)
// oracles share: the request that asks for every value, bit patterns and powers of two
// for hand-made cases, and the cpp_rational vocabulary of their plain exact references
// (which use Boost.Multiprecision only, like the oracles, never the primary's CGAL/GMP).
#pragma once

#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <string>

#include "oracle/verdict.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/vec3.hpp"
#include "tests/support/test_support.hpp"

namespace rayrobust::oracle::mp_test {

using geom::Ray;
using geom::Vec3;
using oracle::BoundaryKind;
using oracle::Decision;
using oracle::Request;
using oracle::zero_margin_bucket;
using rayrobust::test::bits;
using V = Vec3<double>;

// Every value of the contract: both rounded scalars and the exact strings.
inline constexpr Request all{.t_double = true, .t_float = true, .exact_strings = true};

// 2^k as a double (exact over the whole range, subnormals included).
inline double p2(int k) { return std::ldexp(1.0, k); }

// Exact rationals and integers.
using Q = boost::multiprecision::cpp_rational;
using I = boost::multiprecision::cpp_int;

// 2^k exactly, for any k.
inline Q pow2q(long k) { return k >= 0 ? Q(I(1) << k) : Q(1) / Q(I(1) << -k); }

// A reduced fraction as the oracles write their exact strings: "p/q", or "p" when q == 1.
inline std::string qstr(const Q& q) {
  const I den = boost::multiprecision::denominator(q);
  const I num = boost::multiprecision::numerator(q);
  return den == 1 ? num.str() : num.str() + "/" + den.str();
}

// Rational vectors: a double vector read exactly, and the dot product.
struct Q3 {
  Q x, y, z;
};
inline Q3 q3(const V& v) { return {Q(v.x), Q(v.y), Q(v.z)}; }
inline Q dot(const Q3& a, const Q3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

}  // namespace rayrobust::oracle::mp_test
