// The two ray-Bezier patch oracles (oracle/bezier_verdict.hpp), written independently (the
// certified primary: exact Bernstein subdivision and Krawczyk; the independent check:
// Newton in 200 bits, Kantorovich, and cell enclosures in long double), agree on the
// decision and on t correctly rounded, bit for bit, wherever both decide: every campaign
// class, each RapidCheck case judged as generated in double, rounded to float, and with its
// ray moved by a few ULPs (tests/oracle/agreement.hpp), each patch of a pair on its own (the
// union is the same function of both). The check decides less than the primary (a root
// within its radius of the square's boundary, a tangent, what its cells cannot clear), so
// each test prints how many of its cases both decided: the property would pass vacuously if
// the check decided none, and the count shows it does not.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstdio>
#include <string>

#include "oracle/bezier_verdict.hpp"
#include "rayrobust/verify/families/bezier.hpp"
#include "tests/oracle/agreement.hpp"

namespace {

using namespace rayrobust::oracle::test;  // tests/oracle/agreement.hpp
using rayrobust::oracle::Decision;

// What a test's cases came to: judged, decided by both (and so compared), left to boundary
// by the primary, left undecided by the check (the primary decided).
struct Counts {
  long judged = 0, compared = 0, primary_boundary = 0, check_undecided = 0;
};

// The agreement on one case, counted: the request asks for t in the scalar the case is
// exact in (double cases both, float cases float).
void expect_agreement(const rg::Ray<double>& ray, const rv::BezierSurface<double>& s,
                      Counts& counts) {
  RC_PRE(finite_case<rv::BezierSpec>(ray, s));
  RC_LOG() << describe_case<rv::BezierSpec>(ray, s) << "\n";
  ro::Request q;
  q.t_float = true;
  q.t_double = true;
  ++counts.judged;
  for (int k = 0; k < (s.pair ? 2 : 1); ++k) {
    const auto& patch = k == 0 ? s.first : s.second;
    const auto a = ro::judge_bezier(ray, patch, q);
    const auto b = ro::mp::judge_bezier(ray, patch, q);
    if (a.decision == Decision::boundary) {
      ++counts.primary_boundary;
      continue;
    }
    if (!b.decided) {
      ++counts.check_undecided;
      continue;
    }
    ++counts.compared;
    RC_ASSERT(a.decision == b.decision);
    if (a.decision != Decision::hit) continue;
    RC_ASSERT(same_or_both_nan(a.t_double, b.t_double));
    RC_ASSERT(same_or_both_nan(a.t_float, b.t_float));
  }
}

class BezierOracleAgreementOnClass : public CampaignClassTest {};
TEST_P(BezierOracleAgreementOnClass, GeneratedCases) {
  const std::string cls(GetParam());
  Counts counts;
  const bool ok = rc::check("bezier agreement on " + cls, [&] {
    expect_agreement_on_spec_class<rv::BezierSpec>(
        cls, [&](const rg::Ray<double>& ray, const rv::BezierSurface<double>& s) {
          expect_agreement(ray, s, counts);
        });
  });
  EXPECT_TRUE(ok);
  // A patch counts once in `compared` and the others; a pair's two patches twice.
  std::printf(
      "bezier agreement on %s: %ld cases judged, %ld patches compared, %ld left to "
      "boundary by the primary, %ld undecided by the check\n",
      cls.c_str(), counts.judged, counts.compared, counts.primary_boundary, counts.check_undecided);
  // Most cases of every class are decided by both (the check's weakest class, grazing in
  // double, near tangent rays: about a third).
  EXPECT_GT(counts.compared, counts.judged / 4) << cls;
}
INSTANTIATE_TEST_SUITE_P(, BezierOracleAgreementOnClass,
                         ::testing::ValuesIn(rv::BezierSpec::classes), campaign_class_name);

}  // namespace
