// The two plane oracles, written independently (CGAL interval filter + GMP + MPFR;
// Boost.Multiprecision alone), agree on every decision, boundary kind, margin bucket,
// correctly rounded t (bit for bit, signed zeros included) and exact t*, for ray and
// line semantics, on adversarial cases: the verifier's own generators (every class,
// both families) nudged by ULP steps; exact constructions (short dyadic coordinates,
// directions exactly parallel to the plane then leaning 2^-k out of it, origins exactly
// in the plane and 2^-k off it); extreme magnitudes (log-uniform over 2^-500..2^500);
// raw finite bit patterns. The primary runs twice: through its filter and exactly.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <string>

#include "oracle/plane_oracle.hpp"
#include "oracle/plane_oracle_mp.hpp"
#include "rayrobust/verify/families/plane.hpp"
#include "tests/oracle/agreement.hpp"
#include "tests/support/test_support.hpp"

namespace ro = rayrobust::oracle;
namespace rg = rayrobust::geom;
namespace rv = rayrobust::verify;

namespace {

using rayrobust::test::hex;
using namespace ro::test;  // tests/oracle/agreement.hpp
using V = rg::Vec3<double>;

struct Case {
  V p, u, n;
  double d = 0;
};

void expect_agreement(const Case& k) {
  RC_PRE(rg::all_finite(k.p) && rg::all_finite(k.u) && rg::all_finite(k.n) && std::isfinite(k.d));
  RC_LOG() << "p=" << hex(k.p) << " u=" << hex(k.u) << " n=" << hex(k.n) << " d=" << hex(k.d)
           << "\n";
  const rg::Ray<double> ray{k.p, k.u};
  const rg::Plane<double> plane{k.n, k.d};
  const ro::Request exact = ro::test::exact_request();
  for (const auto semantics : {ro::PlaneSemantics::ray, ro::PlaneSemantics::line}) {
    const auto a = ro::judge_plane(ray, plane, semantics, exact);
    const auto f = ro::judge_plane(ray, plane, semantics);
    const auto b = ro::mp::judge_plane(ray, plane, semantics, exact);
    ro::test::assert_agreement(b, {&f, &a}, [](const auto&, const auto&) {});
    RC_ASSERT(a.t_exact == b.t_exact);
    RC_ASSERT(f.t_exact.empty());
    RC_TAG(std::string(semantics == ro::PlaneSemantics::ray ? "ray/" : "line/") +
           ro::to_string(b.decision) + "/" + ro::to_string(b.boundary));
  }
}

// A short dyadic: few mantissa bits, so sums of products stay exact in double.
double short_dyadic() { return static_cast<double>(uniform(-64, 65)) / 16; }
V short_vector() { return {short_dyadic(), short_dyadic(), short_dyadic()}; }

double step(double x, int k) {
  for (; k > 0; --k) x = std::nextafter(x, std::numeric_limits<double>::infinity());
  for (; k < 0; ++k) x = std::nextafter(x, -std::numeric_limits<double>::infinity());
  return x;
}

// A generated campaign case (either family, any class, float or double), its
// coordinates moved by a few ULPs.
Case generated_case() {
  const auto family = *rc::gen::element(std::string("plane"), std::string("line"));
  const auto cls = rv::plane_classes[uniform<std::size_t>(0, std::size(rv::plane_classes))];
  const auto seed = uniform<std::uint64_t>(0, 1000), index = uniform<std::uint64_t>(0, 100000);
  Case k;
  if (*rc::gen::element(0, 1)) {
    const auto c = rv::generate_plane_case<float>(family, seed, cls, index);
    const auto w = rg::convert<double>(c.ray);
    k = {w.origin, w.direction, rg::convert<double>(c.plane.normal), c.plane.offset};
  } else {
    const auto c = rv::generate_plane_case<double>(family, seed, cls, index);
    k = {c.ray.origin, c.ray.direction, c.plane.normal, c.plane.offset};
  }
  if (*rc::gen::element(0, 1, 2) == 0) {
    for (int i = 0; i < 3; ++i) k.u[i] = step(k.u[i], uniform(-2, 3));
    k.d = step(k.d, uniform(-2, 3));
  }
  return k;
}

// Exact constructions: u = n x w exactly parallel (short dyadics), leaning 2^-k along
// n or not; the origin in the plane (d = p.n exactly), or 2^-k off it.
Case exact_case() {
  Case k;
  k.n = short_vector();
  k.p = short_vector();
  k.u = cross(k.n, short_vector());
  if (*rc::gen::element(0, 1)) k.u = k.u + with_random_sign(pow2(-uniform(0, 61))) * k.n;
  k.d = dot(k.p, k.n);
  if (*rc::gen::element(0, 1)) k.d += with_random_sign(pow2(-uniform(0, 61)));
  const double scale = pow2(*rc::gen::element(0, 0, 3, -3, 200, -200, 500, -500));
  k.p = scale * k.p;
  k.d *= scale;  // n unscaled: x.n = d scales with x
  return k;
}

double extreme() {
  if (uniform(0, 8) == 0) return 0.0;
  return with_random_sign(std::ldexp(
      1.0 + static_cast<double>(uniform<std::int64_t>(0, std::int64_t{1} << 52)) * pow2(-52),
      uniform(-500, 501)));
}
Case extreme_case() {
  return {{extreme(), extreme(), extreme()},
          {extreme(), extreme(), extreme()},
          {extreme(), extreme(), extreme()},
          extreme()};
}

Case raw_case() {
  Case k{raw_finite_vector(), raw_finite_vector(), raw_finite_vector(), raw_finite()};
  if (*rc::gen::element(0, 1)) k.u[uniform(0, 3)] = 0;
  if (*rc::gen::element(0, 1, 2) == 0) k.d = 0;
  return k;
}

}  // namespace

RC_GTEST_PROP(PlaneOracleAgreement, GeneratedCases, ()) { expect_agreement(generated_case()); }

RC_GTEST_PROP(PlaneOracleAgreement, ExactParallelAndInPlane, ()) { expect_agreement(exact_case()); }

RC_GTEST_PROP(PlaneOracleAgreement, ExtremeMagnitudes, ()) { expect_agreement(extreme_case()); }

RC_GTEST_PROP(PlaneOracleAgreement, RawFiniteBitPatterns, ()) { expect_agreement(raw_case()); }
