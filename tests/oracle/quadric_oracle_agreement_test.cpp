// The two quadric oracles, written independently (CGAL interval filter + GMP + MPFR;
// Boost.Multiprecision alone), agree on every decision, boundary kind, root, margin
// bucket, correctly rounded t and other root (bit for bit, signed zeros included) and
// exact a, b, c, on adversarial cases: every class of the campaign generators (exact
// tangents, origins on the surface, rays in the surface, a == 0, far origins, extreme
// and subnormal scales), nudged by ULP steps of the coefficients and coordinates, and
// random small integer quadrics (where exact degeneracies are frequent) at random
// power-of-two scales. The primary runs twice: through its filter and exactly.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <string>

#include "oracle/quadric_oracle.hpp"
#include "oracle/quadric_oracle_mp.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/families/quadric.hpp"
#include "tests/oracle/agreement.hpp"

namespace {

using namespace rayrobust::oracle::test;  // tests/oracle/agreement.hpp

// The core fields, the root, and the exact coefficients a, b, c of the equation in t.
using Verdict = ro::QuadricVerdict;
const auto expect_agreement = agreement_check<rv::QuadricSpec>(
    ro::judge_quadric, ro::mp::judge_quadric, members(&Verdict::root),
    members(&Verdict::a_exact, &Verdict::b_exact, &Verdict::c_exact));

template <class T>
void generated_case() {
  const auto cls = rv::quadric_classes[uniform<std::size_t>(0, std::size(rv::quadric_classes))];
  auto c = rv::QuadricSpec::generate<T>(uniform<std::uint32_t>(0, 1000), cls,
                                        uniform<std::uint32_t>(0, 100000));
  RC_CLASSIFY(true, std::string(cls));
  if (*rc::gen::element(0, 1)) {
    for (std::size_t i = 0; i < rg::Quadric<T>::size; ++i)
      c.quadric[i] = rayrobust::fp::step_ulps(c.quadric[i], uniform<int>(-2, 3));
    for (int i = 0; i < 3; ++i)
      c.ray.origin[i] = rayrobust::fp::step_ulps(c.ray.origin[i], uniform<int>(-2, 3));
  }
  expect_agreement(rg::convert<double>(c.ray), rg::convert<double>(c.quadric));
}

RC_GTEST_PROP(QuadricOracleAgreement, GeneratedFloatCases, ()) { generated_case<float>(); }
RC_GTEST_PROP(QuadricOracleAgreement, GeneratedDoubleCases, ()) { generated_case<double>(); }

// Small integers (zeros frequent) at power-of-two scales: a == 0, b == 0, c == 0 and
// disc == 0 occur often and exactly.
RC_GTEST_PROP(QuadricOracleAgreement, SmallIntegerQuadrics, ()) {
  const auto small = [] { return static_cast<double>(uniform<int>(-3, 4)); };
  const int e = *rc::gen::element(0, 0, -30, 45, -600, 500);
  const int g = *rc::gen::element(0, 0, -200, 300);
  rg::Ray<double> ray{{small(), small(), small()}, {small(), small(), small()}};
  rg::Quadric<double> q;
  for (std::size_t i = 0; i < rg::Quadric<double>::size; ++i) q[i] = small();
  for (int i = 0; i < 3; ++i) {
    ray.origin[i] = std::ldexp(ray.origin[i], e);
    ray.direction[i] = std::ldexp(ray.direction[i], uniform<int>(-3, 4) + e);
  }
  for (std::size_t i = 0; i < 6; ++i) q[i] = std::ldexp(q[i], g - 2 * e);
  for (std::size_t i = 6; i < 9; ++i) q[i] = std::ldexp(q[i], g - e);
  q.K = std::ldexp(q.K, g);
  expect_agreement(ray, q);
}

}  // namespace
