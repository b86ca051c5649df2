// The two convex oracles, written independently (CGAL interval filter + GMP;
// Boost.Multiprecision alone), agree on every decision, boundary kind, face, margin
// bucket, correctly rounded t and other end (bit for bit) and exact lo and hi, on the
// verifier's adversarial generators (every class, exact grazes of edges and vertices,
// exactly parallel rays, origins on faces), on those cases moved by a few ULPs, and on
// raw finite bit patterns. The primary runs twice: through its filter and exactly.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <string>

#include "oracle/convex_oracle.hpp"
#include "oracle/convex_oracle_mp.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/verify/families/convex.hpp"
#include "tests/oracle/agreement.hpp"

namespace {

using namespace rayrobust;

// The core fields, the face and whether it enters, and the exact ends of the interval.
void expect_agreement(const verify::ConvexCase<double>& c) {
  using oracle::ConvexVerdict;
  using namespace oracle::test;  // tests/oracle/agreement.hpp
  agreement_check<verify::ConvexSpec>(oracle::judge_convex, oracle::mp::judge_convex,
                                      members(&ConvexVerdict::face, &ConvexVerdict::entering),
                                      members(&ConvexVerdict::lo_exact, &ConvexVerdict::hi_exact))(
      c.ray, c.poly);
}

template <class T>
verify::ConvexCase<double> generated(bool nudge) {
  const auto cls =
      verify::convex_classes[*rc::gen::inRange<std::size_t>(0, std::size(verify::convex_classes))];
  const auto seed = *rc::gen::arbitrary<std::uint32_t>();
  const auto index = *rc::gen::inRange<std::uint64_t>(0, 1u << 20);
  auto c = verify::ConvexSpec::generate<T>(seed, cls, index);
  if (nudge) {
    const auto step = [](T x) { return fp::step_ulps(x, *rc::gen::inRange(-2, 3)); };
    for (std::size_t i = 0; i < 3; ++i) c.ray.origin[i] = step(c.ray.origin[i]);
    for (std::size_t i = 0; i < 3; ++i) c.ray.direction[i] = step(c.ray.direction[i]);
    if (c.poly.count > 0) c.poly.offset[0] = step(c.poly.offset[0]);
  }
  return {geom::convert<double>(c.ray), geom::convert<double>(c.poly)};
}

RC_GTEST_PROP(ConvexOracleAgreement, OnGeneratedDoubleCases, ()) {
  expect_agreement(generated<double>(false));
}
RC_GTEST_PROP(ConvexOracleAgreement, OnGeneratedFloatCases, ()) {
  expect_agreement(generated<float>(false));
}
RC_GTEST_PROP(ConvexOracleAgreement, OnNudgedCases, ()) {
  expect_agreement(*rc::gen::element(0, 1) ? generated<double>(true) : generated<float>(true));
}

RC_GTEST_PROP(ConvexOracleAgreement, OnRawBitPatterns, ()) {
  const auto bits = [] { return std::bit_cast<double>(*rc::gen::arbitrary<std::uint64_t>()); };
  const auto small = [] { return static_cast<double>(*rc::gen::inRange(-4, 5)); };
  const auto value = [&] { return *rc::gen::element(0, 1, 2) == 0 ? bits() : small(); };
  verify::ConvexCase<double> c;
  c.ray = {{value(), value(), value()}, {value(), value(), value()}};
  c.poly.count = *rc::gen::inRange<std::size_t>(0, 17);
  for (std::size_t i = 0; i < c.poly.count; ++i) {
    c.poly.normal[i] = {value(), value(), value()};
    c.poly.offset[i] = value();
  }
  expect_agreement(c);
}

}  // namespace
