// The two oracles, written independently (CGAL + GMP + MPFR; Boost.Multiprecision
// alone), agree on every decision, boundary kind, facing, margin bucket, correctly
// rounded t and exact t, on adversarial cases: every generated class (exact strata
// included, so exact degeneracies occur), ULP neighbours of them, and raw bit
// patterns restricted to finite values.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstring>

#include "oracle/triangle_oracle.hpp"
#include "oracle/triangle_oracle_mp.hpp"
#include "rayrobust/verify/adversarial.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/families/triangle.hpp"
#include "tests/oracle/agreement.hpp"

namespace ro = rayrobust::oracle;
namespace rv = rayrobust::verify;
namespace rg = rayrobust::geom;

namespace {

void expect_agreement(const rg::Ray<double>& ray, const rg::Triangle<double>& tri) {
  rv::TriangleCase<double> c;
  c.ray = ray;
  c.triangles[0] = tri;
  RC_LOG() << rv::case_to_json(c, {}).dump() << "\n";
  using ro::TriangleVerdict;
  const auto v = ro::test::judge_three_ways(ray, tri, ro::judge_triangle, ro::mp::judge_triangle,
                                            ro::test::members(&TriangleVerdict::facing));
  ro::test::assert_same_members(
      v.exact, v.independent,
      ro::test::members(&TriangleVerdict::t_exact, &TriangleVerdict::barycentric_exact));
  // The correctly rounded barycentrics, bit for bit (NaN where there is no point).
  const auto same_bits = [](const auto& x, const auto& y) {
    return std::memcmp(&x, &y, sizeof x) == 0;
  };
  for (const auto* w : {&v.filtered, &v.ring, &v.exact}) {
    RC_ASSERT(same_bits(v.independent.b_double, w->b_double));
    RC_ASSERT(same_bits(v.independent.b_float, w->b_float));
  }
  RC_CLASSIFY(v.exact.decision == ro::Decision::boundary, "boundary");
  RC_CLASSIFY(v.exact.decision == ro::Decision::hit, "hit");
}

template <class T>
void check_generated(std::uint64_t seed, std::size_t cls_index, std::uint64_t index, int nudge) {
  const auto cls = rv::triangle_classes[cls_index % std::size(rv::triangle_classes)];
  auto c = rv::TriangleSpec::generate<T>(seed, cls, index);
  if (nudge) {
    rv::CounterRng rng(seed, "agreement", cls, index);
    for (int i = 0; i < 3; ++i) c.ray.origin[i] = rv::ulp_neighbour(rng, c.ray.origin[i], nudge);
  }
  RC_TAG(std::string(cls));
  for (const auto& t : c.mesh())
    expect_agreement(rg::convert<double>(c.ray), rg::convert<double>(t));
}

}  // namespace

// The ring stage is what the agreement above judges from `ring_request()` only if it
// decides there: on every one-triangle class, in float and double, it settles the
// decision of at least 99% of the cases that reach it (the rest go on to the rationals),
// and the roundings of at least 99% of those. A regression that sent everything on to
// the rationals would pass the agreement and fail here.
TEST(TriangleOracleStages, TheRingDecidesWhatTheIntervalsCannot) {
  for (const char* cls : {"generic", "near_edge", "near_vertex", "parallel_plane", "far_origin"}) {
    for (const bool single : {true, false}) {
      int decided = 0, rounded = 0;
      std::string passed_on;  // the first cases the ring passed on, for the message
      constexpr int n = 2000;
      for (int i = 0; i < n; ++i) {
        const auto c = single ? [&] {
          const auto f = rv::TriangleSpec::generate<float>(7, cls, i);
          return std::pair{rg::convert<double>(f.ray), rg::convert<double>(f.triangles[0])};
        }()
                              : [&] {
                                  const auto d = rv::TriangleSpec::generate<double>(7, cls, i);
                                  return std::pair{d.ray, d.triangles[0]};
                                }();
        const auto v = ro::judge_triangle(c.first, c.second, ro::test::ring_request());
        decided += v.decided_by == ro::Stage::ring;
        rounded += v.rounded_by == ro::Stage::ring;
        if (v.rounded_by != ro::Stage::ring && passed_on.size() < 400)
          passed_on += " " + std::to_string(i) + ":" + ro::test::decision_tag(v) + "/" +
                       std::to_string(v.margin_bucket);
      }
      EXPECT_GE(decided, n * 99 / 100) << cls << (single ? " float" : " double") << passed_on;
      EXPECT_GE(rounded, n * 99 / 100) << cls << (single ? " float" : " double") << passed_on;
    }
  }
}

RC_GTEST_PROP(OracleAgreement, GeneratedFloatCases, ()) {
  check_generated<float>(*rc::gen::arbitrary<std::uint32_t>(), *rc::gen::inRange<std::size_t>(0, 7),
                         *rc::gen::inRange<std::uint64_t>(0, 1u << 20), *rc::gen::inRange(0, 4));
}

RC_GTEST_PROP(OracleAgreement, GeneratedDoubleCases, ()) {
  check_generated<double>(*rc::gen::arbitrary<std::uint32_t>(),
                          *rc::gen::inRange<std::size_t>(0, 7),
                          *rc::gen::inRange<std::uint64_t>(0, 1u << 20), *rc::gen::inRange(0, 4));
}

// Raw bit patterns: any finite double, subnormals and huge values included.
RC_GTEST_PROP(OracleAgreement, RawFiniteBitPatterns, ()) {
  rv::CounterRng rng(*rc::gen::arbitrary<std::uint64_t>(), "agreement", "raw", 0);
  const auto value = [&] {
    for (;;) {
      const double x = rv::raw_bits<double>(rng);
      if (std::isfinite(x)) return x;
    }
  };
  const auto vec = [&] { return rg::Vec3<double>{value(), value(), value()}; };
  expect_agreement({vec(), vec()}, {vec(), vec(), vec()});
}

// Exact degeneracies at any scale: the ray in the triangle's plane (z = c), or its
// origin on that plane, with coordinates log-uniform over 2^-60 .. 2^60.
RC_GTEST_PROP(OracleAgreement, CoplanarAndOriginOnPlaneAtWideSpread, ()) {
  rv::CounterRng rng(*rc::gen::arbitrary<std::uint64_t>(), "agreement", "coplanar", 0);
  const double c = rv::short_dyadic(rng, 4, -2);
  const auto coord = [&] { return rv::log_uniform(rng, -60, 60, true); };
  const auto in_plane = [&] { return rg::Vec3<double>{coord(), coord(), c}; };
  const bool origin_only = *rc::gen::arbitrary<bool>();
  const rg::Vec3<double> u = origin_only ? rg::Vec3<double>{coord(), coord(), coord()}
                                         : rg::Vec3<double>{coord(), coord(), 0};
  RC_TAG(origin_only ? "origin on the plane" : "ray in the plane");
  expect_agreement({in_plane(), u}, {in_plane(), in_plane(), in_plane()});
}
