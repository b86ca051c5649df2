// The triangle family's secondary class: the claims of the spawn policies as
// properties over generated cases (every correct kernel, both scalars, every scale,
// distance and spawn kind), the deliberately wrong policy flagged, and the two exact
// checks it adds (plane side, error box) against an independent Boost.Multiprecision
// computation.
#include "rayrobust/verify/secondary/triangle.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <boost/multiprecision/cpp_int.hpp>

#include "oracle/secondary_oracle.hpp"
#include "rayrobust/kernels/triangle_variants.hpp"
#include "rayrobust/verify/adversarial.hpp"
#include "verify/secondary/secondary_test_util.hpp"

using namespace rayrobust::verify::secondary::testing;  // rv, rs, rk, ro, rp, rg and helpers
using Triangle = rs::TriangleSurface;
using Q = boost::multiprecision::cpp_rational;

namespace {

template <class T>
void offset_error_bound_claims(std::uint64_t seed, std::uint64_t index) {
  const auto c = rv::secondary::generate<rv::secondary::TriangleSurface, T>(seed, index);
  RC_LOG() << rv::secondary::case_to_json(c, {seed, "secondary", index}).dump() << "\n";
  for (const auto& v : rayrobust::kernels::triangle_variants) {
    const auto s = rs::spawn(c, v.name);
    if (!s.primary_hit) continue;
    const auto r = rs::defend(c, s, v.name, {rp::Kind::offset_error_bound, 0});
    RC_ASSERT(r.outcome != rv::Outcome::self_hit);  // no_self_hit
    RC_ASSERT(r.origin_side == 1);                  // origin_past_plane
    const auto box =
        ro::check_error_box(rg::convert<double>(c.primary), rg::convert<double>(c.surface),
                            rg::convert<double>(s.boxed.p), rg::convert<double>(s.err));
    RC_ASSERT(box.meets_plane);  // error_box_meets_plane
    // The wrong side: the origin is never strictly past the plane.
    const auto w = rs::defend(c, s, v.name, {rp::Kind::wrong_offset_side, 0});
    RC_ASSERT(w.origin_side <= 0);
  }
}

}  // namespace

RC_GTEST_PROP(Secondary, OffsetErrorBoundHoldsItsClaimsOnFlatPrimitives, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto index = *rc::gen::inRange<std::uint64_t>(0, 1u << 24);
  offset_error_bound_claims<float>(seed, index);
  offset_error_bound_claims<double>(seed, index);
}

// The deliberately wrong policy is caught: within a few hundred cases, some ray spawned
// on the wrong side of the normal hits the triangle it left.
TEST(Secondary, WrongOffsetSideSelfHits) {
  for (const char* kernel :
       {"triangle.moller_trumbore", "triangle.woop_watertight", "triangle.buss"}) {
    const auto [spawned, self_hits] =
        rs::testing::count_self_hits<Triangle>(7, 300, kernel, {rp::Kind::wrong_offset_side, 0});
    EXPECT_GT(spawned, 250u) << kernel;
    EXPECT_GT(self_hits, spawned / 2) << kernel;
  }
}

// Without a policy, about half the computed hit points land behind the surface, and
// small fixed epsilons do not help at large scales: self-hits are found.
TEST(Secondary, NoPolicySelfHits) {
  EXPECT_GT(
      rs::testing::count_self_hits<Triangle>(3, 300, "triangle.moller_trumbore", {}).self_hits,
      50u);
}

// Generation is a pure function of (seed, index), and the case file replays the case.
RC_GTEST_PROP(Secondary, CasesAreDeterministicAndReplayable, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto index = *rc::gen::inRange<std::uint64_t>(0, 1u << 30);
  const auto a = rv::secondary::case_to_json(
      rv::secondary::generate<rv::secondary::TriangleSurface, float>(seed, index), {});
  const auto b = rv::secondary::case_to_json(
      rv::secondary::generate<rv::secondary::TriangleSurface, float>(seed, index), {});
  RC_ASSERT(a == b);
  const auto out = rs::testing::replayed<Triangle>(a);
  // Every kernel's line: the policies it ran, or why nothing was spawned (a corner case
  // aimed closer to the edge than the kernel resolves).
  RC_ASSERT(out.find("offset_error_bound") != std::string::npos ||
            out.find("the primary ray misses") != std::string::npos);
}

// The exact checks against an independent computation in Boost rationals.
namespace {
Q q(double x) { return Q(x); }
rg::Vec3<double> random_point(rv::CounterRng& rng, double scale) {
  return {rng.uniform(-1, 1) * scale, rng.uniform(-1, 1) * scale, rng.uniform(-1, 1) * scale};
}
}  // namespace

RC_GTEST_PROP(Secondary, ExactChecksAgreeWithBoostRationals, ()) {
  rv::CounterRng rng(*rc::gen::arbitrary<std::uint64_t>(), "test", "secondary", 0);
  const double scale = std::exp2(*rc::gen::inRange(-30, 30));
  const rg::Triangle<double> tri{random_point(rng, scale), random_point(rng, scale),
                                 random_point(rng, scale)};
  const rg::Ray<double> ray{random_point(rng, scale), random_point(rng, 1)};
  // A point near the plane hit, and an error box of random size around it.
  const auto& [v0, v1, v2] = tri;
  const Q n[3] = {
      (q(v1.y) - q(v0.y)) * (q(v2.z) - q(v0.z)) - (q(v1.z) - q(v0.z)) * (q(v2.y) - q(v0.y)),
      (q(v1.z) - q(v0.z)) * (q(v2.x) - q(v0.x)) - (q(v1.x) - q(v0.x)) * (q(v2.z) - q(v0.z)),
      (q(v1.x) - q(v0.x)) * (q(v2.y) - q(v0.y)) - (q(v1.y) - q(v0.y)) * (q(v2.x) - q(v0.x))};
  const auto dotn = [&](const Q& x, const Q& y, const Q& z) {
    return n[0] * x + n[1] * y + n[2] * z;
  };
  const Q nd = dotn(q(ray.direction.x), q(ray.direction.y), q(ray.direction.z));
  RC_PRE(nd != 0);
  const Q t =
      dotn(q(v0.x) - q(ray.origin.x), q(v0.y) - q(ray.origin.y), q(v0.z) - q(ray.origin.z)) / nd;
  Q x[3];
  rg::Vec3<double> p, err;
  for (int i = 0; i < 3; ++i) {
    x[i] = q(ray.origin[i]) + t * q(ray.direction[i]);
    const double xd = static_cast<double>(x[i]);
    p[i] = xd * (1 + rng.uniform(-1, 1) * std::exp2(*rc::gen::inRange(-60, -20)));
    err[i] = std::abs(xd) * std::exp2(*rc::gen::inRange(-56, -20));
  }
  const auto box = ro::check_error_box(ray, tri, p, err);
  RC_ASSERT(box.plane_hit);
  bool inside = true;
  for (int i = 0; i < 3; ++i)
    inside = inside && q(p[i]) - q(err[i]) <= x[i] && x[i] <= q(p[i]) + q(err[i]);
  RC_ASSERT(box.contains_hit == inside);
  const Q centre = dotn(q(p.x) - q(v0.x), q(p.y) - q(v0.y), q(p.z) - q(v0.z));
  Q reach = 0;
  for (int i = 0; i < 3; ++i) reach += abs(n[i]) * q(err[i]);
  RC_ASSERT(box.meets_plane == (centre - reach <= 0 && 0 <= centre + reach));
  const int side = ro::plane_side(tri, p);
  RC_ASSERT(side == (centre > 0 ? 1 : centre < 0 ? -1 : 0));
  RC_TAG(inside ? "contains" : "does not contain");
}
