// Double-word ("double-double") arithmetic with a bound on its error: the filter stage
// between the error-bounded long doubles of bounded.hpp (64 bits) and the exact ring. A
// value is the unevaluated sum hi + lo of two doubles (about 106 bits), made from the inputs
// by error-free transformations: Knuth's TwoSum (a + b = s + e exactly) and Dekker's product
// (a b = p + e exactly, by Veltkamp's splitting; no FMA needed). Where a quantity cancels, as
// k = |o - c|^2 - r^2 does for an origin near a sphere or the discriminant h^2 - a k for a
// grazing ray, 53 or 64 bits leave its sign, its margin bucket or the rounding of a root
// open; 106 bits settle all but the quantities within about 2^-100 of their magnitude of
// zero, and of a rounding midpoint.
//
// BoundedWord holds v = hi + lo and e with |v - x| <= e for the exact value x. Each
// operation's own rounding error, derived below from |fl(s) - s| <= u |s| (u = 2^-53, round
// to nearest; Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed., Thm 2.3) and
// |lo| <= u |hi| for every normalised word, is bounded by the operands' magnitudes rather
// than the result's, as bounded::Static's are: that is the "sloppy" double-word sum (Dekker
// 1971; Joldes, Muller and Popescu, "Tight and rigorous error bounds for basic building blocks
// of double-word arithmetic", ACM TOMS 44(2), 2017, analyse it and the accurate one), whose
// error relative to a cancelled result is unbounded but relative to the operands is 3 u^2.
// The bounds are computed in double, to nearest, and scaled up by 1 + 2^-40 as in
// bounded.hpp.
//
// Range: inputs within [2^-100, 2^100] or zero (bounded::liftable). Then the quantities up to
// degree 4 and their low words stay normal, so TwoSum and Dekker's product are exact and no
// bound underflows. Requires round to nearest and no contraction into FMA (the oracle library
// is built with -ffp-contract=off), as every error-free transformation does. Checked against
// exact rationals in tests/oracle/bounded_test.cpp.
#pragma once

#include <cmath>

#include "oracle/bounded.hpp"

namespace rayrobust::oracle::bounded {

// hi + lo with |lo| <= u |hi| (the result of a TwoSum).
struct DoubleWord {
  double hi = 0, lo = 0;
};

namespace detail {
// Knuth's TwoSum: s + e == a + b exactly, s = fl(a + b) (Knuth, TAOCP vol. 2, 4.2.2).
[[gnu::always_inline]] inline DoubleWord two_sum(double a, double b) {
  const double s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  return {s, (a - av) + (b - bv)};
}
// Veltkamp's splitting: a == hi + lo exactly, each of at most 26 significant bits.
[[gnu::always_inline]] inline void split(double a, double& hi, double& lo) {
  const double c = 134217729.0 * a;  // (2^27 + 1) a
  hi = c - (c - a);
  lo = a - hi;
}
// Dekker's product: p + e == a b exactly, p = fl(a b) (Dekker, "A floating-point technique
// for extending the available precision", Numer. Math. 18, 1971).
[[gnu::always_inline]] inline DoubleWord two_product(double a, double b) {
  const double p = a * b;
  double ah, al, bh, bl;
  split(a, ah, al);
  split(b, bh, bl);
  return {p, ((ah * bh - p) + ah * bl + al * bh) + al * bl};
}
}  // namespace detail

struct BoundedWord {
  DoubleWord v;
  double e = 0;
  BoundedWord() = default;
  explicit BoundedWord(double x) : v{x, 0} {}  // exact
  BoundedWord(DoubleWord value, double error) : v(value), e(error) {}
};

[[gnu::always_inline]] inline BoundedWord operator-(const BoundedWord& a) {
  return {{-a.v.hi, -a.v.lo}, a.e};
}
// (s, t) = TwoSum(a.hi, b.hi), w = fl(a.lo + b.lo), result TwoSum(s, fl(t + w)). Roundings:
// w's at most u (|a.lo| + |b.lo|) <= u^2 (|a.hi| + |b.hi|); fl(t + w)'s at most
// u (|t| + |w|) <= u (u |s| + (1 + u) u (|a.hi| + |b.hi|)), with |s| <= (1 + u)(|a.hi| + |b.hi|).
// In all at most (3 + 4u) u^2 (|a.hi| + |b.hi|); 4 u^2 = 2^-104 is allowed.
[[gnu::always_inline]] inline BoundedWord operator+(const BoundedWord& a, const BoundedWord& b) {
  const DoubleWord s = detail::two_sum(a.v.hi, b.v.hi);
  const double w = a.v.lo + b.v.lo;
  const DoubleWord r = detail::two_sum(s.hi, s.lo + w);
  return {r, (a.e + b.e + 0x1p-104 * (std::abs(a.v.hi) + std::abs(b.v.hi))) * up<double>};
}
[[gnu::always_inline]] inline BoundedWord operator-(const BoundedWord& a, const BoundedWord& b) {
  return a + (-b);
}
// (p, q) = Dekker(a.hi, b.hi), c = fl(fl(a.hi b.lo) + fl(a.lo b.hi)), result TwoSum(p,
// fl(q + c)), a.lo b.lo dropped. With P = |a.hi b.hi|: the dropped term at most u^2 P, the two
// products' roundings u^2 P each, c's u (2 u P)(1 + u), fl(q + c)'s u (u |p| + 2 u P (1 + u)^2)
// with |p| <= (1 + u) P: at most (8 + 10 u) u^2 P, and 16 u^2 = 2^-102 of |p| >= (1 - u) P is
// allowed. The operands' errors by the first-order rule and its second-order term (|a| <=
// |a.hi| (1 + u), absorbed by the factor 1 + 2^-40).
[[gnu::always_inline]] inline BoundedWord operator*(const BoundedWord& a, const BoundedWord& b) {
  const DoubleWord p = detail::two_product(a.v.hi, b.v.hi);
  const double c = a.v.hi * b.v.lo + a.v.lo * b.v.hi;
  const DoubleWord r = detail::two_sum(p.hi, p.lo + c);
  return {
      r, (std::abs(a.v.hi) * b.e + std::abs(b.v.hi) * a.e + a.e * b.e + 0x1p-102 * std::abs(p.hi)) *
             up<double>};
}
// a - b for two inputs, exactly (TwoSum): the difference of an origin and a centre costs no
// error here, however far apart their magnitudes.
[[gnu::always_inline]] inline BoundedWord input_difference(const BoundedWord& a,
                                                           const BoundedWord& b) {
  if (a.e != 0 || b.e != 0 || a.v.lo != 0 || b.v.lo != 0) return a - b;
  return {detail::two_sum(a.v.hi, -b.v.hi), 0};
}

// The same value on long doubles (bounded.hpp), where quotients, square roots and the
// roundings of roots are taken: hi + lo rounded once (at most 2^-64 of itself) and the bound
// carried over. A quantity accurate to 2^-100 of its magnitude keeps 64 good bits after
// cancelling up to about 36 bits.
[[gnu::always_inline]] inline Bounded<long double> to_long_double(const BoundedWord& x) {
  const long double v = static_cast<long double>(x.v.hi) + static_cast<long double>(x.v.lo);
  return {v, (static_cast<long double>(x.e) + unit<long double> * std::abs(v)) * up<long double>};
}

}  // namespace rayrobust::oracle::bounded
