// The first filter's error bounds (oracle/bounded.hpp, oracle/double_word.hpp) against exact
// rationals: on random inputs of mixed signs and magnitudes, chosen to cancel often, every
// bound holds (the exact value lies within e of v), every sign and bucket it settles is the
// exact one, and every rounding it settles is the correct one.
#include "oracle/bounded.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "oracle/double_word.hpp"
#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"

namespace ro = rayrobust::oracle;
namespace rb = rayrobust::oracle::bounded;

namespace {

// A double within [2^-100, 2^100] or zero, often near a few others (cancellation).
rc::Gen<double> input() {
  return rc::gen::oneOf(
      rc::gen::just(0.0),
      rc::gen::map(rc::gen::pair(rc::gen::inRange(-(1 << 20), 1 << 20), rc::gen::inRange(-30, 30)),
                   [](std::pair<int, int> p) { return std::ldexp(double(p.first), p.second); }),
      rc::gen::map(rc::gen::inRange(-1000000, 1000000),
                   [](int k) { return 1.0 + double(k) * 0x1p-40; }));
}

// The exact value of a double.
mpq_class exact(double x) { return mpq_class(x); }

// A long double (or double) exactly: its leading 53 bits and the rest, each a double.
mpq_class to_mpq(long double x) {
  const double hi = static_cast<double>(x);
  return mpq_class(hi) + mpq_class(static_cast<double>(x - hi));  // x - hi: exact, 11 bits
}

template <class F>
void expect_within(const rb::Bounded<F>& b, const mpq_class& x) {
  RC_ASSERT(std::isfinite(static_cast<double>(b.e)));
  RC_ASSERT(abs(to_mpq(b.v) - x) <= to_mpq(b.e));
}

// delta = (u.f)^2 - (u.u)(f.f - r^2), with f = o - c: the sphere's discriminant.
struct Case {
  double o[3], c[3], u[3], r;
};
template <class N>
N delta_of(const Case& k) {
  N h(0.0), a(0.0), ff(0.0);
  for (int i = 0; i < 3; ++i) {
    using ro::filter::input_difference;  // or N's own, found by argument-dependent lookup
    const N f = input_difference(N(k.o[i]), N(k.c[i]));
    const N u(k.u[i]);
    h = h + u * f;
    a = a + u * u;
    ff = ff + f * f;
  }
  const N r(k.r);
  return h * h - a * (ff - r * r);
}

Case any_case() {
  Case k;
  for (double& x : k.o) x = *input();
  for (double& x : k.c) x = *input();
  for (double& x : k.u) x = *input();
  k.r = *input();
  return k;
}

}  // namespace

RC_GTEST_PROP(Bounded, StaticDoubleBoundsHoldAndSignsAreExact, ()) {
  const Case k = any_case();
  const auto s = delta_of<rb::Static<double>>(k);
  const mpq_class x = delta_of<mpq_class>(k);
  expect_within(rb::bounded(s), x);
  if (const auto sign = sign_of(s)) RC_ASSERT(*sign == sgn(x));
}

RC_GTEST_PROP(Bounded, LongDoubleBoundsHold, ()) {
  const Case k = any_case();
  const auto b = delta_of<rb::Bounded<long double>>(k);
  expect_within(b, delta_of<mpq_class>(k));
}

RC_GTEST_PROP(Bounded, QuotientsRootsBucketsAndRoundingsAreExact, ()) {
  const double a = *input(), b = *input(), c = *input();
  RC_PRE(b != 0.0 && a != 0.0);
  using B = rb::Bounded<long double>;
  // q = (a + c) / b, and sqrt(|a| b^2): a sum with error, a quotient, a root.
  const B q = (B(a) + B(c)) / B(b);
  const mpq_class xq = (exact(a) + exact(c)) / exact(b);
  expect_within(q, xq);
  if (const auto bucket = rb::bucket_of(q)) RC_ASSERT(*bucket == ro::floor_log2(xq));
  if (const auto d = rb::rounded<double>(q)) RC_ASSERT(*d == ro::round_to_double(xq));
  if (const auto f = rb::rounded<float>(q)) RC_ASSERT(*f == ro::round_to_float(xq));
  const B s = sqrt(B(std::abs(a)) * B(b) * B(b));
  // sqrt(|a|) |b| exactly: compare squares with the bound.
  const mpq_class lo = to_mpq(s.v) - to_mpq(s.e), hi = to_mpq(s.v) + to_mpq(s.e);
  const mpq_class square = abs(exact(a)) * exact(b) * exact(b);
  RC_ASSERT(lo <= 0 || lo * lo <= square);
  RC_ASSERT(hi >= 0 && hi * hi >= square);
}

// A double word's exact value.
mpq_class to_mpq(const rb::BoundedWord& x) { return exact(x.v.hi) + exact(x.v.lo); }

// The magnitude of delta_of: the same polynomial on absolute values, every - read as +.
double magnitude_of_delta(const Case& k) {
  double h = 0, a = 0, ff = 0;
  for (int i = 0; i < 3; ++i) {
    const double f = std::abs(k.o[i]) + std::abs(k.c[i]), u = std::abs(k.u[i]);
    h += u * f;
    a += u * u;
    ff += f * f;
  }
  return h * h + a * (ff + k.r * k.r);
}

RC_GTEST_PROP(Bounded, DoubleWordBoundsHoldAndAreNear2ToMinus100OfTheMagnitude, ()) {
  const Case k = any_case();
  const rb::BoundedWord w = delta_of<rb::BoundedWord>(k);
  const mpq_class x = delta_of<mpq_class>(k);
  RC_ASSERT(std::isfinite(w.e));
  RC_ASSERT(abs(to_mpq(w) - x) <= exact(w.e));
  // What the stage is for: about 100 bits of the magnitude, not 53 (a bound that only held
  // would not be worth the work; this fails for a bound loosened to a double's).
  RC_ASSERT(w.e <= 0x1p-98 * magnitude_of_delta(k));
  // Carried to long doubles, the bound still holds; a sign settled there is the exact one.
  const rb::Bounded<long double> l = rb::to_long_double(w);
  expect_within(l, x);
  if (const auto sign = rb::sign_of(l)) RC_ASSERT(*sign == sgn(x));
}

RC_GTEST_PROP(Bounded, DoubleWordInputDifferencesAreExact, ()) {
  const double a = *input(), b = *input();
  const rb::BoundedWord d = input_difference(rb::BoundedWord(a), rb::BoundedWord(b));
  RC_ASSERT(d.e == 0.0);
  RC_ASSERT(to_mpq(d) == exact(a) - exact(b));
}

// An origin 2^-20 inside a sphere of radius 1: k = |o - c|^2 - r^2 cancels by 20 bits. The
// near root, about k / 2h, needs k to better than 2^-53 of itself to be rounded to double: a
// long double's k is bounded to about 2^-44 of itself, a double word's to below 2^-70 (and
// to 2^-64 once carried to long double).
TEST(Bounded, DoubleWordKeepsACancelledSphereK) {
  const double c[3] = {0.3, -0.7, 0.1}, r = 1.0;
  const double o[3] = {c[0] + (r - 0x1p-20), c[1], c[2]};  // exact: 0.3 + (1 - 2^-20)
  using W = rb::BoundedWord;
  using L = rb::Bounded<long double>;
  W wff(0.0);
  L lff(0.0);
  mpq_class xff = 0;
  for (int i = 0; i < 3; ++i) {
    const W f = input_difference(W(o[i]), W(c[i]));
    wff = wff + f * f;
    const L g = L(o[i]) - L(c[i]);
    lff = lff + g * g;
    xff += (exact(o[i]) - exact(c[i])) * (exact(o[i]) - exact(c[i]));
  }
  const mpq_class xk = xff - exact(r) * exact(r);
  ASSERT_LT(xk, 0);
  const W k = wff - W(r) * W(r);
  const L wk = rb::to_long_double(k), lk = lff - L(r) * L(r);
  EXPECT_LE(abs(to_mpq(wk.v) - xk), to_mpq(wk.e));
  EXPECT_LE(abs(to_mpq(lk.v) - xk), to_mpq(lk.e));
  EXPECT_LE(k.e, 0x1p-70 * std::abs(k.v.hi));
  EXPECT_LE(wk.e, 0x1p-62L * std::abs(wk.v));  // with the long double's own rounding
  EXPECT_GE(lk.e, 0x1p-53L * std::abs(lk.v));
}

RC_GTEST_PROP(Bounded, BinadeFromTheBitsIsIlogb, ()) {
  const double a = *input(), b = *input();
  RC_PRE(a != 0.0 && b != 0.0);
  const long double x = std::abs(static_cast<long double>(a) * b / 3);  // 64 bits in use
  RC_ASSERT(rb::detail::binade(x) == std::ilogb(x));
  RC_ASSERT(rb::detail::binade(std::abs(a)) == std::ilogb(a));
}
