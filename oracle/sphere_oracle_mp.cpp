// The Boost.Multiprecision ray-sphere oracle (see sphere_oracle_mp.hpp; the contract is
// oracle/sphere_verdict.hpp).
//
// Method. As in triangle_oracle_mp.cpp: every double is m * 2^e with an integer m; scaled
// by 2^-E, E the smallest e over the ten coordinates, the case has integer coordinates.
// a = u.u, h = u.f, k = f.f - r^2 and the discriminant Q = h^2 - a k are then integers
// (all of degree two or four), and every quantity of the contract is of degree zero:
//   D = Q / (a r^2),  O = k / r^2,  X = -h / a,  Z = Q / a^2,  X -+ sqrt(Z) = (-h -+ sqrt Q) / a.
// Signs and buckets come from the integers; the roots are rounded exactly by
// detail::round_root (integer square roots and exact comparisons, no floating point
// between the exact value and the result).
#include "oracle/sphere_oracle_mp.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "oracle/mp_exact.hpp"

namespace rayrobust::oracle::mp {
namespace {

using namespace detail;  // oracle/mp_exact.hpp

// The quantities of the contract on integers: a = u.u, h = u.f, k = f.f - r^2 and
// disc = h^2 - a k, with f = p - c.
template <class Int>
struct Quantities {
  Int r2, a, h, k, disc, ar2;
};

// From the integer coordinates: p, u, c (three each), then r.
template <class Int>
Quantities<Int> quantities(const std::array<Dyadic, 10>& d, long e_min) {
  std::array<Int, 10> w;
  for (std::size_t k = 0; k < 10; ++k) w[k] = scaled_integer<Int>(d[k], e_min);
  const IVec<Int> u{w[3], w[4], w[5]};
  const IVec<Int> f{w[0] - w[6], w[1] - w[7], w[2] - w[8]};  // p - c
  Quantities<Int> q;
  q.r2 = w[9] * w[9];
  q.a = dot(u, u);                 // > 0
  q.h = dot(u, f);                 // b = 2h
  q.k = dot(f, f) - q.r2;          // sign of O
  q.disc = q.h * q.h - q.a * q.k;  // sign of D; Z = disc / a^2
  q.ar2 = q.a * q.r2;
  return q;
}

template <class Int>
int bucket(const Int& num, const Int& den) {  // floor(log2 |num| / den), num != 0
  return static_cast<int>(floor_log2(Int(abs(num)), den));
}
template <class Int>
double value(const Int& num, const Int& den) {  // |num| / den for display
  return round_quotient<double>(false, Int(abs(num)), den);
}

// The values a t or other root can take, roots (A -+ sqrt(disc)) / a with A = -h.
enum class Root { near, far, x, twice_x, zero };

template <class T, class Int>
T rounded(const Quantities<Int>& q, Root which) {
  const Int A = -q.h;
  switch (which) {
    case Root::near: return round_root<T>(A, -1, q.disc, q.a);
    case Root::far: return round_root<T>(A, +1, q.disc, q.a);
    case Root::x: return round_quotient<T>(A.sign() < 0, Int(abs(A)), q.a);
    case Root::twice_x: return round_quotient<T>(A.sign() < 0, Int(abs(A)), q.a, 1);
    case Root::zero: break;
  }
  return T(0);
}

// The Request's scalars gate t and the other root alike.
template <class Int>
void set_roots(const Quantities<Int>& q, const Request& request, Root t, Root other,
               SphereVerdict& verdict) {
  const bool has_t = verdict.decision != Decision::miss;
  if (has_t && request.t_double) verdict.t_double = rounded<double>(q, t);
  if (has_t && request.t_float) verdict.t_float = rounded<float>(q, t);
  if (request.t_double) verdict.other_double = rounded<double>(q, other);
  if (request.t_float) verdict.other_float = rounded<float>(q, other);
}

template <class Int>
SphereVerdict judge_exact(const std::array<Dyadic, 10>& d, long e_min, const Request& request) {
  const Quantities<Int> q = quantities<Int>(d, e_min);
  const Int &a = q.a, &h = q.h, &k = q.k, &disc = q.disc, &r2 = q.r2, &ar2 = q.ar2;
  SphereVerdict verdict = fresh<SphereVerdict>();
  if (disc.sign() < 0) {  // D < 0: the line misses the sphere; Z < 0, no roots
    verdict.margin_bucket = bucket(disc, ar2);
    verdict.margin = -value(disc, ar2);
    return verdict;
  }

  // Z >= 0 from here on: both roots are real.
  if (request.exact_strings) {
    verdict.x_exact = fraction(Int(-h), a);
    verdict.z_exact = fraction(disc, Int(a * a));
  }
  const auto set = [&](Root t, Root other) { set_roots(q, request, t, other, verdict); };
  if (k.is_zero()) {  // O == 0: the origin is on the sphere; the roots are 0 and 2X
    verdict.decision = Decision::boundary;
    verdict.boundary = BoundaryKind::origin;
    set(Root::zero, Root::twice_x);
  } else if (disc.is_zero()) {  // D == 0: the line touches the sphere at t = X
    if (h.sign() < 0) {
      verdict.decision = Decision::boundary;
      verdict.boundary = BoundaryKind::tangent;
    } else {  // touching behind the origin
      verdict.margin_bucket = bucket(k, r2);
      verdict.margin = -value(k, r2);
    }
    set(Root::x, Root::x);
  } else if (k.sign() < 0) {  // inside: the far root is the only positive one
    verdict.decision = Decision::hit;
    verdict.root = 2;
    verdict.margin_bucket = bucket(k, r2);
    verdict.margin = value(k, r2);
    set(Root::far, Root::near);
  } else if (h.sign() < 0) {  // outside, moving towards it: both roots positive
    verdict.decision = Decision::hit;
    verdict.root = 1;
    // floor(log2) is monotone: the bucket of min(D, O) is the smaller bucket.
    verdict.margin_bucket = std::min(bucket(disc, ar2), bucket(k, r2));
    verdict.margin = std::min(value(disc, ar2), value(k, r2));
    set(Root::near, Root::far);
  } else {  // outside, moving away: both roots negative
    verdict.margin_bucket = bucket(k, r2);
    verdict.margin = -value(k, r2);
    // No t. The contract names no other root here: the far root X + sqrt(Z), the one
    // nearest t = 0 (the root a faulty t > 0 test would take), as the primary does.
    set(Root::far, Root::far);
  }
  return verdict;
}

}  // namespace

SphereVerdict judge_sphere(const geom::Ray<double>& ray, const geom::Sphere<double>& sphere,
                           const Request& request) {
  if (!geom::all_finite(ray.origin) || !geom::all_finite(ray.direction) ||
      !geom::all_finite(sphere.centre) || !std::isfinite(sphere.radius)) {
    throw std::invalid_argument("rayrobust::oracle::mp::judge_sphere: non-finite input");
  }

  const auto& u = ray.direction;
  if (sphere.radius == 0 || (u.x == 0 && u.y == 0 && u.z == 0)) {
    return degenerate<SphereVerdict>();
  }

  const std::array<double, 10> x = {
      ray.origin.x,    ray.origin.y,    ray.origin.z,    u.x,          u.y, u.z,
      sphere.centre.x, sphere.centre.y, sphere.centre.z, sphere.radius};
  const IntegerCase<10> c = integer_case(x);

  // Bit bound: every integer coordinate is below 2^B. Then f < 2^(B+1), a < 2^(2B+2),
  // |h| < 2^(2B+3), |k| < 2^(2B+4), |Q| < 2^(4B+7). A nonzero root is above 2^-(4B+7)
  // (|A^2 - Q| >= 1 when it cancels) and below 2^(2B+5), so round_root shifts Q by at
  // most 2 (4B + 59) bits: its integers stay below 2^(12B+127), and the exponent search
  // and the buckets below that. 12B + 160 bits are enough for every intermediate.
  const long B = c.bits;
  SphereVerdict verdict = 12 * B + 160 <= static_cast<long>(fixed_bits) - 8
                              ? judge_exact<FixedInt>(c.d, c.e_min, request)
                              : judge_exact<BigInt>(c.d, c.e_min, request);
  verdict.filter_decided = false;
  return verdict;
}

}  // namespace rayrobust::oracle::mp
