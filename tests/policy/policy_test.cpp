// The policy layer: the spawn offsets (Waechter-Binder's integer-ULP offset and
// pbrt-v4's error-bound offset), the sweep grids, and the kernels' Bounds (t_min and
// edge tolerance), against the kernels without Bounds.
#include "rayrobust/policy/policy.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "rayrobust/kernels/triangle_variants.hpp"
#include "rayrobust/policy/offset.hpp"
#include "rayrobust/verify/adversarial.hpp"
#include "rayrobust/verify/families/triangle.hpp"
#include "support/bounds_properties.hpp"

namespace rp = rayrobust::policy;
namespace rk = rayrobust::kernels;
namespace rv = rayrobust::verify;
namespace rf = rayrobust::fp;
namespace rt = rayrobust::test;
using V = rayrobust::geom::Vec3<float>;

TEST(OffsetUlp, WaechterBinderConstantsAwayFromTheOrigin) {
  // int_scale 256: a unit normal along +x moves x by 256 ULPs up, whatever x's sign.
  const V p{1.0f, -2.0f, 3.0f};
  const auto q = rp::offset_ulp(p, V{1, 0, 0}, 256);
  EXPECT_EQ(q.x, rf::step_ulps(1.0f, 256));
  EXPECT_EQ(q.y, -2.0f);  // int(256 * 0) = 0: unchanged
  EXPECT_EQ(q.z, 3.0f);
  const auto r = rp::offset_ulp(V{-1.0f, 0.5f, 0.5f}, V{1, 0, 0}, 256);
  EXPECT_EQ(r.x, rf::step_ulps(-1.0f, 256));  // towards zero: up
  EXPECT_GT(r.x, -1.0f);
  const auto s = rp::offset_ulp(V{-1.0f, 0.5f, 0.5f}, V{-1, 0, 0}, 256);
  EXPECT_EQ(s.x, rf::step_ulps(-1.0f, -256));  // away from zero: down
  // A component truncates: int(256 * 0.6) = 153.
  const auto t = rp::offset_ulp(V{1.0f, 1.0f, 1.0f}, V{0.6f, 0.8f, 0}, 256);
  EXPECT_EQ(t.x, rf::step_ulps(1.0f, 153));
  EXPECT_EQ(t.y, rf::step_ulps(1.0f, 204));
}

TEST(OffsetUlp, NearTheOriginTheFloatScaleIsUsed) {
  // |p_i| < 1/32: p_i + float_scale n_i with float_scale = 1/65536 at int_scale 256.
  const auto q = rp::offset_ulp(V{0.0f, 0.01f, -0.01f}, V{0, 0.6f, 0.8f}, 256);
  EXPECT_EQ(q.x, 0.0f);
  EXPECT_EQ(q.y, 0.01f + (1.0f / 65536) * 0.6f);
  EXPECT_EQ(q.z, -0.01f + (1.0f / 65536) * 0.8f);
}

RC_GTEST_PROP(OffsetUlp, StepUlpsFastAgreesWithSteppingOneByOne, ()) {
  const float x = *rc::gen::inRange(-1000000, 1000000) * 0x1p-10f;
  const auto k = *rc::gen::inRange<std::int64_t>(-3000, 3000);
  RC_ASSERT(rp::step_ulps_fast(x, k) == rf::step_ulps(x, k));
  const double y = *rc::gen::inRange(-1000000, 1000000) * 0x1p-30;
  RC_ASSERT(rp::step_ulps_fast(y, k) == rf::step_ulps(y, k));
}

RC_GTEST_PROP(OffsetErrorBound, MovesEachCoordinateAtLeastOneUlpAlongTheOffset, ()) {
  const V p{*rc::gen::inRange(-1000, 1000) * 0.37f, *rc::gen::inRange(-1000, 1000) * 0.11f,
            *rc::gen::inRange(-1000, 1000) * 0.05f};
  const V n = [] {
    V v{*rc::gen::inRange(-100, 100) * 1.0f, *rc::gen::inRange(-100, 100) * 1.0f, 1.0f};
    return (1.0f / std::sqrt(dot(v, v))) * v;
  }();
  const V err{std::abs(p.x) * 1e-6f, std::abs(p.y) * 1e-6f, std::abs(p.z) * 1e-6f + 1e-30f};
  const auto q = rp::offset_error_bound(p, err, n);
  const float d = std::abs(n.x) * err.x + std::abs(n.y) * err.y + std::abs(n.z) * err.z;
  for (std::size_t i = 0; i < 3; ++i) {
    const float off = d * n[i];
    if (off > 0) RC_ASSERT(q[i] > p[i]);
    if (off < 0) RC_ASSERT(q[i] < p[i]);
    if (off == 0) RC_ASSERT(q[i] == p[i]);
  }
}

TEST(Policy, GridsLabelsAndParsing) {
  EXPECT_EQ(rp::grid(rp::Kind::tmin_abs, false).size(), 12u);  // 1e-1 .. 1e-12
  EXPECT_EQ(rp::grid(rp::Kind::tmin_abs, false).back(), 1e-12);
  EXPECT_EQ(rp::grid(rp::Kind::offset_ulp, true),
            (std::vector<double>{16, 64, 256, 1024, 4096}));  // around Waechter-Binder's 256
  EXPECT_EQ(rp::label({rp::Kind::tmin_abs, 1e-4}), "tmin_abs(1e-04)");
  EXPECT_EQ(rp::label({rp::Kind::offset_ulp, 256}), "offset_ulp(256)");
  EXPECT_EQ(rp::label({rp::Kind::offset_error_bound, 0}), "offset_error_bound");
  for (const auto k : rp::all_kinds) {
    rp::Kind back = rp::Kind::none;
    EXPECT_TRUE(rp::parse(rp::name(k), back));
    EXPECT_EQ(back, k);
  }
  rp::Kind unused;
  EXPECT_FALSE(rp::parse("tmin", unused));
  EXPECT_FALSE(rp::claims_of(rp::Kind::wrong_offset_side).empty());
}

// Bounds: the default is the exact contract bit for bit; t_min rejects exactly the
// hits at t <= t_min; an edge tolerance only adds hits.
namespace {
template <class T>
void check_bounds(std::uint64_t seed, std::uint64_t index, double t_min, double edge) {
  const auto cls =
      *rc::gen::element<std::string>("generic", "near_edge", "near_vertex", "parallel_plane");
  const auto c = rv::TriangleSpec::generate<T>(seed, cls, index);
  rt::default_bounds_is_plain(rk::triangle_variants, c.ray, c.triangles[0]);
  for (const auto& v : rk::triangle_variants) {
    const auto a = v.template kernel<T>()(c.ray, c.triangles[0]);
    const auto bounded = v.template bounded<T>();
    const auto m = bounded(c.ray, c.triangles[0], rk::Bounds<T>{T(t_min), T(0)});
    RC_ASSERT(m.hit == (a.hit && a.t > T(t_min)));
    if (m.hit) RC_ASSERT(m.t == a.t);
    const auto e = bounded(c.ray, c.triangles[0], rk::Bounds<T>{T(0), T(edge)});
    if (a.hit) RC_ASSERT(e.hit);
  }
}
}  // namespace

RC_GTEST_PROP(Bounds, DefaultIsExactTminRejectsExactlyEdgeToleranceAdds, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto index = *rc::gen::inRange<std::uint64_t>(0, 1u << 20);
  const double t_min = std::exp2(*rc::gen::inRange(-12, 3));
  const double edge = std::exp2(*rc::gen::inRange(-50, -3));
  check_bounds<float>(seed, index, t_min, edge);
  check_bounds<double>(seed, index, t_min, edge);
}
