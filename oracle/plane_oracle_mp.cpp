// The Boost.Multiprecision ray-plane / line-plane oracle (see plane_oracle_mp.hpp; the
// contract is oracle/plane_verdict.hpp).
//
// Method. Every double is m 2^e with an integer m, read exactly into a rational
// (boost::multiprecision::cpp_rational). s = u.n, g = d - p.n and the denominators of
// S^2 and O^2 are computed in rationals; signs come from them, buckets from exact
// floor(log2) of numerator over denominator (mp_exact.hpp), and t* = g / s is rounded
// by detail::round_quotient straight from its integers. Nothing is shared with the
// primary oracle but the contract.
#include "oracle/plane_oracle_mp.hpp"

#include <algorithm>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "oracle/mp_exact.hpp"

namespace rayrobust::oracle::mp {
namespace {

using namespace detail;  // oracle/mp_exact.hpp
struct RVec {
  Rational x, y, z;
};
RVec exactly(const geom::Vec3<double>& v) { return {rational(v.x), rational(v.y), rational(v.z)}; }
Rational dot(const RVec& a, const RVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

BigInt num_of(const Rational& q) { return BigInt(bmp::numerator(q)); }
BigInt den_of(const Rational& q) { return BigInt(bmp::denominator(q)); }

// floor(log2 sqrt(q)) for q > 0: floor(floor(log2 q) / 2).
int sqrt_bucket(const Rational& q) {
  return static_cast<int>(floor_half(floor_log2(num_of(q), den_of(q))));
}
// sqrt(q) for display, q > 0.
double display_sqrt(const Rational& q) { return sqrt_ratio(num_of(q), den_of(q)); }

template <class T>
T rounded(const Rational& q) {
  return round_quotient<T>(q.sign() < 0, BigInt(abs(num_of(q))), den_of(q));
}

}  // namespace

PlaneVerdict judge_plane(const geom::Ray<double>& ray, const geom::Plane<double>& plane,
                         PlaneSemantics semantics, const Request& request) {
  if (!geom::all_finite(ray.origin) || !geom::all_finite(ray.direction) ||
      !geom::all_finite(plane.normal) || !std::isfinite(plane.offset)) {
    throw std::invalid_argument("rayrobust::oracle::mp::judge_plane: non-finite input");
  }
  PlaneVerdict verdict = fresh<PlaneVerdict>();

  const RVec p = exactly(ray.origin), u = exactly(ray.direction), n = exactly(plane.normal);
  const Rational d = rational(plane.offset);
  const Rational nn = dot(n, n), uu = dot(u, u);
  if (nn.is_zero() || uu.is_zero()) {
    return degenerate<PlaneVerdict>();
  }

  const Rational s = dot(u, n);
  const Rational g = d - dot(p, n);
  const auto set_t = [&](const Rational& t) {
    if (request.t_double) verdict.t_double = rounded<double>(t);
    if (request.t_float) verdict.t_float = rounded<float>(t);
  };
  if (!s.is_zero() && request.exact_strings) {
    const Rational t = g / s;  // Rational keeps lowest terms
    verdict.t_exact = fraction(num_of(t), den_of(t));
  }

  if (s.is_zero()) {  // parallel
    if (g.is_zero()) {
      verdict.decision = Decision::boundary;
      verdict.boundary = BoundaryKind::coplanar;
    } else {
      const Rational o2 = g * g / (dot(p, p) * nn + d * d);
      verdict.margin_bucket = sqrt_bucket(o2);
      verdict.margin = -display_sqrt(o2);
    }
    return verdict;
  }
  const Rational s2 = s * s / (uu * nn);
  if (semantics == PlaneSemantics::line) {  // every t is on the line
    verdict.decision = Decision::hit;
    verdict.margin_bucket = sqrt_bucket(s2);
    verdict.margin = display_sqrt(s2);
    set_t(g / s);
    return verdict;
  }
  if (g.is_zero()) {  // the origin is on the plane: t* = 0
    verdict.decision = Decision::boundary;
    verdict.boundary = BoundaryKind::origin;
    set_t(Rational(0));
    return verdict;
  }
  const Rational o2 = g * g / (dot(p, p) * nn + d * d);
  const bool ahead = g.sign() == s.sign();
  verdict.margin_bucket = std::min(sqrt_bucket(s2), sqrt_bucket(o2));
  const double m = std::min(display_sqrt(s2), display_sqrt(o2));
  verdict.margin = ahead ? m : -m;
  if (ahead) {
    verdict.decision = Decision::hit;
    set_t(g / s);
  }
  return verdict;
}

}  // namespace rayrobust::oracle::mp
