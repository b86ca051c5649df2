// Hand-made exact cases for the ray-convex polyhedron oracle (the contract is
// oracle/convex_verdict.hpp): every decision and boundary kind, exact margin buckets
// and correctly rounded t. Compiled twice: for the primary oracle, and, with
// RAYROBUST_CONVEX_MP defined (convex_oracle_mp_test.cpp), for the independent one.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/oracle/hand_cases.hpp"

#ifdef RAYROBUST_CONVEX_MP
#include "oracle/convex_oracle_mp.hpp"
namespace judge_ns = rayrobust::oracle::mp;
#else
#include "oracle/convex_oracle.hpp"
namespace judge_ns = rayrobust::oracle;
#endif

namespace {

using namespace rayrobust;
using oracle::BoundaryKind;
using oracle::Decision;
using V = geom::Vec3<double>;
using Poly = geom::ConvexPolyhedron<double>;

Poly box(double lo, double hi) {
  Poly p;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    V n{};
    n[axis] = 1;
    p.normal[p.count] = n;
    p.offset[p.count++] = hi;
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {
    V n{};
    n[axis] = -1;
    p.normal[p.count] = n;
    p.offset[p.count++] = -lo;
  }
  return p;
}

oracle::ConvexVerdict judge(V p, V u, const Poly& poly) {
  oracle::Request r;
  r.exact_strings = true;
  return judge_ns::judge_convex({p, u}, poly, r);
}

// The hits, as a table (tests/oracle/hand_cases.hpp): the core fields, and the face the
// ray meets at t and whether it enters there.
struct ConvexHit {
  int face;
  bool entering;
};
std::vector<oracle::test::HandCase<Poly, ConvexHit>> hand_hits() {
  return {
      // Through the -x face (3) at t = 1 and out at 2: the gap (2 - 1) / 3, slack_f
      // 2 / (1 + 3), sines 1, and the parallel faces' slacks 0.75 / 1.25 and 0.5 / 1.5:
      // the minimum is 1/3, bucket -2.
      {"entering_hit",
       {{-3, 0.25, 0.5}, {2, 0, 0}},
       box(-1, 1),
       {3, true},
       {Decision::hit, BoundaryKind::none, -2, 1, 1, 2}},
      // From inside, out through +z (2) at t = 1/6, correctly rounded. The depth: the
      // slack of +z, 0.5 / 1.5.
      {"leaving_hit",
       {{0, 0, 0.5}, {0, 0, 3}},
       box(-1, 1),
       {2, false},
       {Decision::hit, BoundaryKind::none, -2, 1.0 / 6, 1.0f / 6}},
  };
}

TEST(ConvexOracle, EnteringAndLeavingHits) {
  oracle::test::for_each_hand_case(
      hand_hits(), {true},
      [](const auto& c, const oracle::Request& r) {
        return judge_ns::judge_convex(c.ray, c.shape, r);
      },
      [](const auto& c, const oracle::ConvexVerdict& v, bool) {
        oracle::test::expect_core(c.expected, v);
        EXPECT_EQ(v.face, c.extra.face);
        EXPECT_EQ(v.entering, c.extra.entering);
      });
  // The exact ends of the entering hit's interval.
  const auto v = judge({-3, 0.25, 0.5}, {2, 0, 0}, box(-1, 1));
  EXPECT_EQ(v.lo_exact, "1");
  EXPECT_EQ(v.hi_exact, "2");
}

TEST(ConvexOracle, Misses) {
  const Poly p = box(-1, 1);
  const auto behind = judge({3, 0, 0}, {1, 0, 0}, p);
  EXPECT_EQ(behind.decision, Decision::miss);
  EXPECT_EQ(behind.margin_bucket, -1);  // slack_b = 2 / 4
  const auto beside = judge({-3, 0, 0}, {1, 2, 0}, p);
  EXPECT_EQ(beside.decision, Decision::miss);
  EXPECT_LT(beside.margin, 0);
  const auto parallel = judge({-3, 2, 0}, {1, 0, 0}, p);
  EXPECT_EQ(parallel.decision, Decision::miss);
  EXPECT_EQ(parallel.margin_bucket, -2);  // 1 / (1 + 2)
  Poly half;
  half.normal[0] = {0, 0, 1};
  half.offset[0] = 1;
  half.count = 1;
  EXPECT_EQ(judge({0, 0, 0}, {0, 0, -1}, half).decision, Decision::miss);  // never leaves
  EXPECT_EQ(judge({0, 0, 0}, {0, 0, 1}, Poly{}).decision, Decision::miss);
}

TEST(ConvexOracle, BoundaryKinds) {
  const Poly p = box(-1, 1);
  EXPECT_EQ(judge({0, 0, 0}, {0, 0, 0}, p).boundary, BoundaryKind::degenerate);
  const auto edge = judge({-2, 0, 0}, {1, 0, 1}, p);  // through (-1, 0, 1) only
  EXPECT_EQ(edge.boundary, BoundaryKind::edge);
  EXPECT_EQ(edge.t_double, 1.0);
  EXPECT_EQ(judge({-2, 0, 0}, {1, 1, 0}, p).boundary, BoundaryKind::edge);
  // Entering through an edge is an ordinary hit: the interval [1, 3] is not a point.
  EXPECT_EQ(judge({-2, 2, 0}, {1, -1, 0}, p).decision, Decision::hit);
  EXPECT_EQ(judge({-2, 0, 2}, {1, 1, -1}, p).boundary, BoundaryKind::vertex);  // (-1, 1, 1)
  EXPECT_EQ(judge({-3, 1, 0}, {1, 0, 0}, p).boundary, BoundaryKind::coplanar);
  const auto origin = judge({1, 0, 0}, {-1, 0, 0}, p);
  EXPECT_EQ(origin.boundary, BoundaryKind::origin);
  EXPECT_EQ(origin.t_double, 0.0);
  Poly flat = p;  // the slab -1 <= z <= -1
  flat.offset[2] = -1;
  EXPECT_EQ(judge({0, 0, -3}, {0, 0, 1}, flat).boundary, BoundaryKind::degenerate);
}

TEST(ConvexOracle, TIsCorrectlyRounded) {
  const auto v = judge({-4, 0, 0}, {3, 0, 0}, box(-1, 1));  // t = 1
  EXPECT_EQ(v.t_double, 1.0);
  const auto w = judge({-2, 0, 0}, {3, 0, 0}, box(-1, 1));  // t = 1/3
  EXPECT_EQ(w.t_double, 1.0 / 3);
  EXPECT_EQ(w.t_float, 1.0f / 3);
  EXPECT_EQ(w.lo_exact, "1/3");
}

TEST(ConvexOracle, NearlyParallelFacesLowerTheMargin) {
  // Face +y tilted by 2^-40 towards the ray, the origin 2^-30 inside its plane.
  Poly p = box(-1, 1);
  const auto v = judge({-3, 1 - std::ldexp(1.0, -30), 0}, {1, std::ldexp(1.0, -40), 0}, p);
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_LE(v.margin_bucket, -30);
}

}  // namespace
