// The first filter's error bounds (oracle/bounded.hpp) against exact rationals: on random
// inputs of mixed signs and magnitudes, chosen to cancel often, every bound holds (the
// exact value lies within e of v), every sign and bucket it settles is the exact one, and
// every rounding it settles is the correct one.
#include "oracle/bounded.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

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
    const N f = ro::filter::input_difference(N(k.o[i]), N(k.c[i]));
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
