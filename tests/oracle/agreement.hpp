// What the oracle agreement tests share: bit-identity of rounded values, the check that
// two verdicts agree on every VerdictCore field that is part of the contract (the
// display-only margin and the filter_decided statistic are not), the adversarial value
// generators, and the driver of the campaign generators' classes. Assertions are
// RC_ASSERT: rapidcheck prints the case each test logs before judging it.
#pragma once

#include <rapidcheck.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>

#include "oracle/verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle::test {

// Bit-identical (signed zeros told apart), or both NaN.
inline bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
inline bool same(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

inline void assert_same_core(const VerdictCore& expected, const VerdictCore& actual) {
  RC_ASSERT(expected.decision == actual.decision);
  RC_ASSERT(expected.boundary == actual.boundary);
  RC_ASSERT(expected.margin_bucket == actual.margin_bucket);
  RC_ASSERT(same(expected.t_double, actual.t_double));
  RC_ASSERT(same(expected.t_float, actual.t_float));
  RC_ASSERT(same(expected.other_double, actual.other_double));
  RC_ASSERT(same(expected.other_float, actual.other_float));
}

// `expected` against each of `others`: the core fields, then the family's own through
// `same_extras(expected, other)` (which asserts).
template <class Verdict, class SameExtras>
void assert_agreement(const Verdict& expected, std::initializer_list<const Verdict*> others,
                      SameExtras&& same_extras) {
  for (const Verdict* v : others) {
    assert_same_core(expected, *v);
    same_extras(expected, *v);
  }
}

// The request that runs an oracle exactly, filling the exact strings.
inline Request exact_request() {
  Request r;
  r.exact_strings = true;
  return r;
}

// "decision/boundary", the tag that shows the distribution of the verdicts.
inline std::string decision_tag(const VerdictCore& v) {
  return std::string(to_string(v.decision)) + "/" + to_string(v.boundary);
}

// ---- generators ----------------------------------------------------------------------

// Uniform over [lo, hi) at every RapidCheck size (gen::inRange narrows its range at
// small sizes, which would starve the far ends: large exponents, large offsets).
template <class T>
T uniform(T lo, T hi) {
  return *rc::gen::resize(rc::kNominalSize, rc::gen::inRange<T>(lo, hi));
}

inline double pow2(int k) { return std::ldexp(1.0, k); }
inline double with_random_sign(double x) { return *rc::gen::element(0, 1) ? -x : x; }

// A raw finite bit pattern: subnormals and the extremes of the range included.
inline double raw_finite() {
  for (;;) {
    const double x = std::bit_cast<double>(
        *rc::gen::resize(rc::kNominalSize, rc::gen::arbitrary<std::uint64_t>()));
    if (std::isfinite(x)) return x;
  }
}
inline geom::Vec3<double> raw_finite_vector() { return {raw_finite(), raw_finite(), raw_finite()}; }

// Zero one time in eight, else m 2^e of either sign, m a random 53-bit fraction in
// (0, 1) and e log-uniform over [-300, 300].
inline double extreme() {
  if (uniform(0, 8) == 0) return 0.0;
  const double m =
      std::ldexp(static_cast<double>(uniform<std::int64_t>(1, std::int64_t{1} << 53)), -53);
  return (uniform(0, 2) ? -1 : 1) * std::ldexp(m, uniform(-300, 301));
}
inline geom::Vec3<double> extreme_vector() { return {extreme(), extreme(), extreme()}; }

// The agreement on a campaign class `cls` of a ray family: the generated case in double
// and rounded to float, and the double one with its ray moved by up to 4 ULPs in one
// origin and one direction coordinate. The family gives
// `generate(std::type_identity<T>, seed, cls, index)` (its campaign generator),
// `shape(case)` (the case's shape) and `expect(ray, shape)` (its agreement check).
template <class Generate, class Shape, class Expect>
void expect_agreement_on_class(std::string_view cls, Generate&& generate, Shape&& shape,
                               Expect&& expect) {
  const auto seed = *rc::gen::arbitrary<std::uint32_t>();
  const auto index = uniform<std::uint64_t>(0, 1u << 20);
  const auto d = generate(std::type_identity<double>{}, seed, cls, index);
  const auto f = generate(std::type_identity<float>{}, seed, cls, index);
  expect(d.ray, shape(d));
  expect(geom::convert<double>(f.ray), convert<double>(shape(f)));  // ADL: the family's convert
  geom::Ray<double> c = d.ray;
  const auto i = static_cast<std::size_t>(uniform(0, 3)),
             j = static_cast<std::size_t>(uniform(0, 3));
  c.origin[i] = fp::step_ulps(c.origin[i], uniform(-4, 5));
  c.direction[j] = fp::step_ulps(c.direction[j], uniform(-4, 5));
  expect(c, shape(d));
}

}  // namespace rayrobust::oracle::test
