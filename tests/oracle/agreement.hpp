// What the oracle agreement tests share: bit-identity of rounded values, the check that
// two verdicts agree on every VerdictCore field that is part of the contract (the
// display-only margin and the filter_decided statistic are not) and on the family's own
// fields and exact strings, named as pointers to members; agreement_check, which runs
// both oracles on a case (the primary twice, through its filter and exactly) and makes
// those checks, so that each family's test states only what it compares; the
// adversarial value generators; and the drivers that make one GoogleTest test of each
// campaign class or each case generator. Assertions are RC_ASSERT: rapidcheck prints
// the case each test logs before judging it.
#pragma once

#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "oracle/verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/ray.hpp"
#include "tests/support/test_support.hpp"

namespace rayrobust::verify {}

namespace rayrobust::oracle::test {

// The short names the agreement tests write (ro::judge_sphere, rg::Ray, rv::SphereSpec),
// which `using namespace rayrobust::oracle::test` brings in with the rest.
namespace ro = rayrobust::oracle;
namespace rg = rayrobust::geom;
namespace rv = rayrobust::verify;

// Bit-identical (signed zeros told apart), or both NaN.
using rayrobust::test::same_or_both_nan;

// The vocabulary every agreement test uses: double vectors, and the hexadecimal
// renderings its logged cases are written in (so that a failure replays bit for bit).
using rayrobust::test::hex;
using V = geom::Vec3<double>;

inline void assert_same_core(const VerdictCore& expected, const VerdictCore& actual) {
  RC_ASSERT(expected.decision == actual.decision);
  RC_ASSERT(expected.boundary == actual.boundary);
  RC_ASSERT(expected.margin_bucket == actual.margin_bucket);
  RC_ASSERT(same_or_both_nan(expected.t_double, actual.t_double));
  RC_ASSERT(same_or_both_nan(expected.t_float, actual.t_float));
  RC_ASSERT(same_or_both_nan(expected.other_double, actual.other_double));
  RC_ASSERT(same_or_both_nan(expected.other_float, actual.other_float));
}

// Pointers to members of a family's verdict, as a list: the fields its agreement
// compares besides the core, or its exact strings.
template <class... Members>
constexpr std::tuple<Members...> members(Members... m) {
  return {m...};
}

// Every member of `fields` is the same in `a` and `b`.
template <class Verdict, class... Members>
void assert_same_members(const Verdict& a, const Verdict& b, const std::tuple<Members...>& fields) {
  std::apply([&](auto... m) { ([&] { RC_ASSERT((a.*m) == (b.*m)); }(), ...); }, fields);
}

// `expected` against each of `others`: the core fields, then the family's own `fields`.
template <class Verdict, class Fields>
void assert_agreement(const Verdict& expected, std::initializer_list<const Verdict*> others,
                      const Fields& fields) {
  for (const Verdict* v : others) {
    assert_same_core(expected, *v);
    assert_same_members(expected, *v, fields);
  }
}

// The request that runs an oracle exactly, filling the exact strings.
inline Request exact_request() {
  Request r;
  r.exact_strings = true;
  return r;
}

// A generated case of a ray family: the ray and the family's shape (geom::Sphere, ...).
template <class Shape>
struct RayCase {
  geom::Ray<double> ray;
  Shape shape;
};

// The shape of the family `Spec` (rayrobust/verify/families/): geom::Sphere<double>, ...
template <class Spec>
using ShapeOf = std::remove_cvref_t<decltype(Spec::primitive(
    std::declval<typename Spec::template Case<double>&>()))>;

// Whether every coordinate of a case is finite (the oracles' domain), and the case in
// hex for the log. The shape's fields are those its family spec's `Spec::fields(shape,
// f)` names, so one definition serves every family.
template <class Spec>
bool finite_case(const geom::Ray<double>& ray, const ShapeOf<Spec>& shape) {
  bool finite = geom::all_finite(ray.origin) && geom::all_finite(ray.direction);
  Spec::for_each_scalar(shape, [&](double x) { finite = finite && std::isfinite(x); });
  return finite;
}
template <class Spec>
std::string describe_case(const geom::Ray<double>& ray, const ShapeOf<Spec>& shape) {
  std::string s = "p=" + hex(ray.origin) + " u=" + hex(ray.direction);
  Spec::fields(shape, [&](std::string_view name, const auto& x) {
    s += " " + std::string(name) + "=" + hex(x);
  });
  return s;
}

// The verdicts of one case: the primary oracle exactly (`exact`), through its whole
// filter (`filtered`) and from its ring stage on (`ring`: filter.hpp; the same as
// `exact` for an oracle without one), and the independent oracle exactly
// (`independent`).
template <class Verdict>
struct ThreeVerdicts {
  Verdict exact, filtered, ring, independent;
};

// The request that starts an oracle at its ring stage.
inline Request ring_request() {
  Request r;
  r.from = Stage::ring;
  return r;
}

// Runs `primary` three times and `independent` once on `ray` and `shape` (each oracle
// called as `oracle(ray, shape, request)`), and asserts that the independent verdict
// agrees with every primary one on the core and on `fields` (assert_agreement).
template <class Shape, class Primary, class Independent, class Fields>
auto judge_three_ways(const geom::Ray<double>& ray, const Shape& shape, Primary&& primary,
                      Independent&& independent, const Fields& fields) {
  const Request exact = exact_request();
  ThreeVerdicts<decltype(primary(ray, shape, exact))> v{
      primary(ray, shape, exact), primary(ray, shape, Request{}),
      primary(ray, shape, ring_request()), independent(ray, shape, exact)};
  assert_agreement(v.independent, {&v.filtered, &v.ring, &v.exact}, fields);
  return v;
}

// "decision/boundary", the tag that shows the distribution of the verdicts.
inline std::string decision_tag(const VerdictCore& v) {
  return std::string(to_string(v.decision)) + "/" + to_string(v.boundary);
}

// The agreement check of the family `Spec`, called as `check(ray, shape)`: it requires
// the case finite (RC_PRE discards the others) and logs it, runs judge_three_ways with
// the family's `fields`, asserts that the two exact verdicts have the same
// `exact_strings`, and tags the decision. It returns the three verdicts, for the
// family's own further checks.
template <class Spec, class Primary, class Independent, class Fields, class Strings>
auto agreement_check(Primary primary, Independent independent, Fields fields,
                     Strings exact_strings) {
  return [=](const geom::Ray<double>& ray, const ShapeOf<Spec>& shape) {
    RC_PRE(finite_case<Spec>(ray, shape));
    RC_LOG() << describe_case<Spec>(ray, shape) << "\n";
    const auto v = judge_three_ways(ray, shape, primary, independent, fields);
    assert_same_members(v.exact, v.independent, exact_strings);
    RC_TAG(decision_tag(v.independent));
    return v;
  };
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

// A raw finite bit pattern in every coordinate of a case of the family `Spec`: the ray's,
// then the shape's in the order of its fields.
template <class Spec>
RayCase<ShapeOf<Spec>> raw_finite_case() {
  RayCase<ShapeOf<Spec>> k{{raw_finite_vector(), raw_finite_vector()}, {}};
  Spec::for_each_scalar(k.shape, [](double& x) { x = raw_finite(); });
  return k;
}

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

// The same on a class of a family whose spec (rayrobust/verify/families/) gives its
// generator, `Spec::generate<T>(seed, cls, index)`, and its shape, `Spec::primitive(c)`.
template <class Spec, class Expect>
void expect_agreement_on_spec_class(std::string_view cls, Expect&& expect) {
  expect_agreement_on_class(
      cls,
      [](auto type, std::uint64_t seed, std::string_view c, std::uint64_t index) {
        return Spec::template generate<typename decltype(type)::type>(seed, std::string(c), index);
      },
      [](const auto& c) { return Spec::primitive(c); }, expect);
}

// The fixture of an agreement test parametrised by a campaign class (one GoogleTest test
// a class, named after it), and the name it gives the test.
class CampaignClassTest : public ::testing::TestWithParam<std::string_view> {};
inline std::string campaign_class_name(const ::testing::TestParamInfo<std::string_view>& info) {
  return std::string(info.param);
}

// expect_agreement_on_spec_class as a RapidCheck property, with the full number of cases
// of RC_PARAMS (like RC_GTEST_PROP), failing the current GoogleTest test if it fails.
template <class Spec, class Expect>
void check_agreement_on_spec_class(std::string_view cls, Expect&& expect) {
  EXPECT_TRUE(rc::check(std::string(Spec::name) + " agreement on " + std::string(cls),
                        [&] { expect_agreement_on_spec_class<Spec>(cls, expect); }));
}

// A generator of a test's agreement cases, with the name of its GoogleTest test.
template <class Case>
struct NamedGenerator {
  const char* name;
  Case (*generate)();
};
template <class Case>
std::string generator_name(const ::testing::TestParamInfo<NamedGenerator<Case>>& info) {
  return info.param.name;
}

}  // namespace rayrobust::oracle::test

// One GoogleTest test a generator of `generators` (NamedGenerator<Case>s),
// Suite.Cases/<name>: the RapidCheck property expect(generate()), with the full number
// of cases of RC_PARAMS (like RC_GTEST_PROP), failing the test if it fails.
#define RAYROBUST_AGREEMENT_ON_GENERATORS(Suite, Case, generators, expect)                         \
  class Suite : public ::testing::TestWithParam<::rayrobust::oracle::test::NamedGenerator<Case>> { \
  };                                                                                               \
  TEST_P(Suite, Cases) {                                                                           \
    const auto generate = GetParam().generate;                                                     \
    EXPECT_TRUE(rc::check(GetParam().name, [&] { expect(generate()); }));                          \
  }                                                                                                \
  INSTANTIATE_TEST_SUITE_P(, Suite, ::testing::ValuesIn(generators),                               \
                           ::rayrobust::oracle::test::generator_name<Case>)

// One GoogleTest test a campaign class of the family `Spec`, Suite.GeneratedCases/<class>:
// check_agreement_on_spec_class<Spec>(class, expect).
#define RAYROBUST_AGREEMENT_ON_CAMPAIGN_CLASSES(Suite, Spec, expect)                    \
  class Suite : public ::rayrobust::oracle::test::CampaignClassTest {};                 \
  TEST_P(Suite, GeneratedCases) {                                                       \
    ::rayrobust::oracle::test::check_agreement_on_spec_class<Spec>(GetParam(), expect); \
  }                                                                                     \
  INSTANTIATE_TEST_SUITE_P(, Suite, ::testing::ValuesIn(Spec::classes),                 \
                           ::rayrobust::oracle::test::campaign_class_name)
