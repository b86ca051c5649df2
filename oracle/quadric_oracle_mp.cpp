// The Boost.Multiprecision ray-quadric oracle (see quadric_oracle_mp.hpp; the contract
// is oracle/quadric_verdict.hpp).
//
// Method. Every double is m * 2^e exactly; with E the smallest e over the sixteen
// inputs, each input is x = w 2^E with an integer w. A monomial of degree d in the
// inputs (a's have degree 3; b's 3 or 2; c's 3, 2 or 1) is 2^(dE) times the same
// product of the w. The equation a t^2 + b t + c is multiplied by
// 2^(3 max(E, 0) - 3E), which leaves its roots and every normalised ratio of the
// contract unchanged and turns a monomial of degree d into its w-product shifted left by
// (d - 3) E + 3 max(E, 0) >= 0 bits: a, b, c, S_a, S_b and S_c become integers (`lift`).
// Signs and buckets come from these integers (exact floor(log2) of integer ratios), and
// the roots from detail::round_root / round_quotient (integer square roots and exact
// comparisons, no floating point between the exact value and the result).
#include "oracle/quadric_oracle_mp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "oracle/mp_exact.hpp"

namespace rayrobust::oracle::mp {
namespace {

using namespace detail;  // oracle/mp_exact.hpp
using Int = BigInt;

struct Lifted {
  Int a, b, c, s_a, s_b, s_c;
};

Lifted lift(const std::array<Dyadic, 16>& d, long e_min) {
  std::array<Int, 16> w;
  for (std::size_t k = 0; k < 16; ++k) {
    w[k] = scaled_integer<Int>(d[k], e_min);
  }
  // Shift of a monomial of degree d: (3 - d) * (-E) + 3 * max(E, 0) >= 0.
  const auto shift = [&](int degree) { return (3 - degree) * (-e_min) + 3 * std::max(e_min, 0L); };
  const auto term = [&](const Int& product, int degree) { return shifted(product, shift(degree)); };
  const Int &px = w[0], &py = w[1], &pz = w[2], &ux = w[3], &uy = w[4], &uz = w[5];
  const Int &A = w[6], &B = w[7], &C = w[8], &D = w[9], &E = w[10], &F = w[11];
  const Int &G = w[12], &H = w[13], &J = w[14], &K = w[15];
  Lifted l;
  const std::array<Int, 6> a3 = {A * ux * ux, B * uy * uy, C * uz * uz,
                                 D * ux * uy, E * ux * uz, F * uy * uz};
  const std::array<Int, 12> b3 = {2 * A * px * ux, 2 * B * py * uy, 2 * C * pz * uz, D * px * uy,
                                  D * py * ux,     E * px * uz,     E * pz * ux,     F * py * uz,
                                  F * pz * uy,     Int(0),          Int(0),          Int(0)};
  const std::array<Int, 3> b2 = {G * ux, H * uy, J * uz};
  const std::array<Int, 6> c3 = {A * px * px, B * py * py, C * pz * pz,
                                 D * px * py, E * px * pz, F * py * pz};
  const std::array<Int, 3> c2 = {G * px, H * py, J * pz};
  const auto add = [&](Int& sum, Int& scale, const auto& terms, int degree) {
    for (const Int& t : terms) {
      const Int v = term(t, degree);
      sum += v;
      scale += abs(v);
    }
  };
  add(l.a, l.s_a, a3, 3);
  add(l.b, l.s_b, b3, 3);
  add(l.b, l.s_b, b2, 2);
  add(l.c, l.s_c, c3, 3);
  add(l.c, l.s_c, c2, 2);
  const Int k = term(K, 1);
  l.c += k;
  l.s_c += abs(k);
  return l;
}

template <class T>
T nan() {
  return std::numeric_limits<T>::quiet_NaN();
}

// The sixteen inputs, in the order of `lift`.
std::array<double, 16> inputs(const geom::Ray<double>& ray, const geom::Quadric<double>& quadric) {
  return {ray.origin.x,    ray.origin.y,    ray.origin.z, ray.direction.x,
          ray.direction.y, ray.direction.z, quadric.A,    quadric.B,
          quadric.C,       quadric.D,       quadric.E,    quadric.F,
          quadric.G,       quadric.H,       quadric.J,    quadric.K};
}

// The values a t or other root can take, rounded.
enum class Root { none, zero, x, minus_b_over_a, linear, near, far };

// The verdict being written from the lifted a, b, c (u != 0).
struct Judgement {
  const Lifted& l;
  const Request& request;
  QuadricVerdict verdict = fresh<QuadricVerdict>();
  const Int &a = l.a, &b = l.b, &c = l.c;
  const Int four_ac = 4 * a * c;
  const Int disc = b * b - four_ac;
  const Int disc_scale = b * b + abs(four_ac);
  const int sa = a.sign(), sb = b.sign(), sc = c.sign();
  // Roots (A -+ sqrt(disc)) / (2|a|) with A = -b sign(a): the smaller first.
  const Int signed_minus_b = sa < 0 ? b : Int(-b);
  const Int two_abs_a = 2 * abs(a);

  Judgement(const Lifted& lifted, const Request& r) : l(lifted), request(r) {}

  static int bucket(const Int& num, const Int& den) {
    return static_cast<int>(floor_log2(Int(abs(num)), den));
  }
  static double value(const Int& num, const Int& den) {
    return round_quotient<double>(false, Int(abs(num)), den);
  }
  void set_margin(int sign, const Int& num, const Int& den) {
    verdict.margin_bucket = bucket(num, den);
    verdict.margin = sign * value(num, den);
  }
  void zero_margin(int sign) {
    verdict.margin_bucket = zero_margin_bucket;
    verdict.margin = sign * 0.0;
  }
  // For a decision that turns with the sign of a: the margin set so far, replaced by
  // |Q| = |a| / S_a when that is strictly smaller in bucket (zero when a == 0 and
  // S_a != 0; nothing when S_a == 0).
  void fold_a_term(int sign) {
    if (l.s_a.is_zero()) return;
    if (sa == 0) return zero_margin(sign);
    if (bucket(a, l.s_a) < verdict.margin_bucket) set_margin(sign, a, l.s_a);
  }
  void boundary(BoundaryKind kind) {
    verdict.decision = Decision::boundary;
    verdict.boundary = kind;
  }
  void hit(int root) {
    verdict.decision = Decision::hit;
    verdict.root = root;
  }

  template <class T>
  T rounded(Root which) const {
    switch (which) {
      case Root::none: return nan<T>();
      case Root::zero: return T(0);
      case Root::x:
        return round_quotient<T>(signed_minus_b.sign() < 0, abs(signed_minus_b), two_abs_a);
      case Root::minus_b_over_a:
        return round_quotient<T>(signed_minus_b.sign() < 0, abs(signed_minus_b), two_abs_a, 1);
      case Root::linear:  // -c / b
        return round_quotient<T>(c.sign() * b.sign() > 0, abs(c), abs(b));
      case Root::near: return round_root<T>(signed_minus_b, -1, disc, two_abs_a);
      case Root::far: return round_root<T>(signed_minus_b, +1, disc, two_abs_a);
    }
    return nan<T>();
  }
  void set(Root t, Root other) {
    if (t != Root::none && request.t_double) verdict.t_double = rounded<double>(t);
    if (t != Root::none && request.t_float) verdict.t_float = rounded<float>(t);
    if (other != Root::none) {
      verdict.other_double = rounded<double>(other);
      verdict.other_float = rounded<float>(other);
    }
  }

  // a == 0, b != 0: the root -c / b.
  void linear() {
    const bool ahead = sb != sc;
    const int bo = bucket(c, l.s_c), bl = bucket(b, l.s_b);
    if (bo <= bl) {
      set_margin(ahead ? 1 : -1, c, l.s_c);
    } else {
      set_margin(ahead ? 1 : -1, b, l.s_b);
    }
    if (!ahead) fold_a_term(-1);
    if (ahead) {
      hit(1);
      set(Root::linear, Root::none);
    } else {
      set(Root::none, Root::linear);
    }
  }

  // a != 0, c != 0, disc >= 0: the two real roots against the origin.
  void real_roots() {
    const int sx = -sb * sa;
    if (disc.is_zero()) {
      if (sx > 0) {
        boundary(BoundaryKind::tangent);
        set(Root::x, Root::x);
      } else {
        set_margin(-1, c, l.s_c);
        fold_a_term(-1);
        set(Root::none, Root::x);
      }
    } else if (sc * sa < 0) {  // one root on each side of the origin
      hit(2);
      set_margin(1, c, l.s_c);
      if (sb * sa <= 0) fold_a_term(1);  // unless b / a > 0
      set(Root::far, Root::near);
    } else if (sx > 0) {  // both ahead
      hit(1);
      if (bucket(disc, disc_scale) < bucket(c, l.s_c)) {
        set_margin(1, disc, disc_scale);
      } else {
        set_margin(1, c, l.s_c);
      }
      set(Root::near, Root::far);
    } else {  // both behind
      set_margin(-1, c, l.s_c);
      fold_a_term(-1);
      set(Root::none, Root::far);
    }
  }

  // The decision, first match (oracle/quadric_verdict.hpp).
  void decide() {
    if (sa == 0 && sb == 0 && sc == 0) {  // the ray lies in the surface
      boundary(BoundaryKind::coplanar);
    } else if (sc == 0) {  // the origin is on the surface
      boundary(BoundaryKind::origin);
      set(Root::zero, sa != 0 ? Root::minus_b_over_a : Root::none);
    } else if (sa == 0 && sb == 0) {  // f is a nonzero constant along the ray
      set_margin(-1, c, l.s_c);
      if (!l.s_b.is_zero()) zero_margin(-1);  // a b of either sign: a root ahead
      fold_a_term(-1);
    } else if (sa == 0) {
      linear();
    } else if (disc.sign() < 0) {
      set_margin(-1, disc, disc_scale);
      fold_a_term(-1);
    } else {
      real_roots();
    }
  }
};

// a, b, c as exact fractions: the lifted a, b, c share one power-of-two factor 2^s with
// the true ones; it is recovered from the shift of a degree-3 monomial:
// a_true = a 2^(3E) / 2^(shift3).
void write_exact_strings(const Lifted& l, long e_min, QuadricVerdict& verdict) {
  const long s = 3 * e_min - 3 * std::max(e_min, 0L);
  const auto exact = [&](const Int& v) {
    return s >= 0 ? fraction(shifted(v, s), Int(1)) : fraction(v, shifted(Int(1), -s));
  };
  verdict.a_exact = exact(l.a);
  verdict.b_exact = exact(l.b);
  verdict.c_exact = exact(l.c);
}

}  // namespace

QuadricVerdict judge_quadric(const geom::Ray<double>& ray, const geom::Quadric<double>& quadric,
                             const Request& request) {
  const std::array<double, 16> x = inputs(ray, quadric);
  for (double v : x) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument("rayrobust::oracle::mp::judge_quadric: non-finite input");
    }
  }
  const auto& u = ray.direction;
  if (u.x == 0 && u.y == 0 && u.z == 0) {
    return degenerate<QuadricVerdict>();
  }

  std::array<Dyadic, 16> d{};
  long e_min = std::numeric_limits<long>::max();
  for (std::size_t k = 0; k < 16; ++k) {
    d[k] = decompose(x[k]);
    if (d[k].m != 0) e_min = std::min(e_min, d[k].e);
  }
  const Lifted l = lift(d, e_min);
  Judgement j(l, request);
  if (request.exact_strings) write_exact_strings(l, e_min, j.verdict);
  j.decide();
  return j.verdict;
}

}  // namespace rayrobust::oracle::mp
