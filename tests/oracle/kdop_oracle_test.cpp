// The two ray-k-DOP oracles (the slab-set judges of oracle/slab_set.hpp on a k-DOP,
// oracle/kdop_verdict.hpp): hand cases on the cube's k-DOPs on both oracles (decisions,
// boundary kinds by the rank of the planes through a touch, exact buckets and t), then the
// two oracles' agreement on every kdop class, on extreme magnitudes and on raw finite bit
// patterns.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "oracle/kdop_verdict.hpp"
#include "rayrobust/verify/families/kdop.hpp"
#include "tests/oracle/agreement.hpp"
#include "tests/oracle/hand_cases.hpp"
#include "tests/oracle/slab_set_hand_cases.hpp"
#include "tests/support/test_support.hpp"

namespace ro = rayrobust::oracle;
namespace rg = rayrobust::geom;
namespace rv = rayrobust::verify;

namespace {

using ro::BoundaryKind;
using ro::Decision;
using namespace ro::test;  // tests/oracle/agreement.hpp
using Dop = rg::Kdop<double>;
constexpr int zero = ro::zero_margin_bucket;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr float nanf = std::numeric_limits<float>::quiet_NaN();

// The cube's k-DOP with its edge diagonals' slabs at +-edge (2: tight; 1.5: bevelled).
Dop cube(int k, double edge = 2) {
  Dop d;
  d.k = k;
  for (std::size_t j = 0; j < rg::kdop_slab_count(k); ++j) {
    const auto n = rg::kdop_normal<double>(k, j);
    const double extent = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
    d.hi[j] = extent == 2 ? edge : extent;
    d.lo[j] = -d.hi[j];
  }
  return d;
}

std::vector<HandCase<Dop, SlabHit>> hand_cases() {
  Dop bad = cube(26);
  bad.k = 12;
  Dop empty = cube(14);
  empty.lo[3] = 1;
  empty.hi[3] = -1;
  // x in [-1, 1] and x + y + z in [5, 6] with |y|, |z| <= 1: no point at all.
  Dop inconsistent = cube(14);
  inconsistent.lo[3] = 5;
  inconsistent.hi[3] = 6;
  return {
      // Into x = -1 at t = 2, out at 4; the gap 2 / 6 and z's depth 0.5 / 1.5: bucket -2.
      {"entering",
       {{-3, 0.25, 0.5}, {1, 0, 0}},
       cube(26),
       {0, true},
       {Decision::hit, BoundaryKind::none, -2, 2, 2.0f, 4.0}},
      // The bevel x - y = -1.5 of the 18-DOP (slab 4) at t = 2.375, out through the bevel
      // x + y = 1.5 at 3.625; y's depth 0.125 / 1.875: bucket -4.
      {"bevel",
       {{-3, 0.875, 0}, {1, 0, 0}},
       cube(18, 1.5),
       {4, true},
       {Decision::hit, BoundaryKind::none, -4, 2.375, 2.375f, 3.625}},
      // In the bevel's plane (n . u == 0, n . p == lo): met on [1.5, 2] at margin 0.
      {"diagonal_face_plane",
       {{-2.5, -1, 0}, {1, 1, 0}},
       cube(18, 1.5),
       {0, true},
       {Decision::hit, BoundaryKind::none, zero, 1.5, 1.5f, 2.0}},
      // Through the cube's vertex (-1, -1, -1), grazing (into x, out of y, in the planes
      // z = -1 and x + y + z = -3): the planes through it have rank 3.
      {"vertex_touch",
       {{-3, 1, -1}, {1, -1, 0}},
       cube(26),
       {-1, false},
       {Decision::boundary, BoundaryKind::vertex, zero, 2, 2.0f}},
      // Grazing the edge where the face x = -1 meets the bevel x - y = -1.5, at
      // (-1, 0.5, 0): into x, out of the bevel, at t = 2; rank 2.
      {"edge_touch",
       {{-3, -3.5, 0}, {1, 2, 0}},
       cube(18, 1.5),
       {-1, false},
       {Decision::boundary, BoundaryKind::edge, zero, 2, 2.0f}},
      {"unknown_k",
       {{-3, 0, 0}, {1, 0, 0}},
       bad,
       {-1, false},
       {Decision::boundary, BoundaryKind::degenerate, zero, nan, nanf}},
      {"empty_slab",
       {{-3, 0, 0}, {1, 0, 0}},
       empty,
       {-1, false},
       {Decision::boundary, BoundaryKind::degenerate, zero, nan, nanf}},
      // Inconsistent slabs: I is empty for every ray (here lo = 8 > hi = 4: gap 4 / 12).
      {"inconsistent",
       {{-3, 0, 0}, {1, 0, 0}},
       inconsistent,
       {-1, false},
       {Decision::miss, BoundaryKind::none, -2, nan, nanf}},
  };
}

TEST(KdopOracle, HandCasesOnBothOracles) {
  check_slab_hand_cases(hand_cases(), ro::judge_kdop, ro::mp::judge_kdop);
}

const auto expect_agreement = agreement_check<rv::KdopSpec>(
    ro::judge_kdop, ro::mp::judge_kdop, members(&ro::KdopVerdict::slab, &ro::KdopVerdict::entering),
    members(&ro::KdopVerdict::lo_exact, &ro::KdopVerdict::hi_exact));

Dop raw_dop() {
  Dop d;
  static constexpr int ks[3] = {14, 18, 26};
  d.k = ks[uniform(0, 3)];
  for (std::size_t j = 0; j < rg::kdop_slab_count(d.k); ++j) {
    const double a = raw_finite(), b = raw_finite();
    d.lo[j] = std::min(a, b);
    d.hi[j] = std::max(a, b);
  }
  return d;
}

}  // namespace

RAYROBUST_AGREEMENT_ON_CAMPAIGN_CLASSES(KdopOracleAgreementOnClass, rv::KdopSpec, expect_agreement);

RC_GTEST_PROP(KdopOracleAgreement, ExtremeMagnitudes, ()) {
  Dop d = cube(26);
  for (std::size_t j = 0; j < 13; ++j) {
    const double a = extreme(), b = extreme();
    d.lo[j] = std::min(a, b);
    d.hi[j] = std::max(a, b);
  }
  expect_agreement({extreme_vector(), extreme_vector()}, d);
}

RC_GTEST_PROP(KdopOracleAgreement, RawFiniteBitPatterns, ()) {
  V u = raw_finite_vector();
  if (uniform(0, 2) == 0) u[static_cast<std::size_t>(uniform(0, 3))] = 0;
  expect_agreement({raw_finite_vector(), u}, raw_dop());
}
