// What the oracle tests' tables of hand-made cases share: a case (a ray, a shape, the
// family's own inputs and expectations, and the expected values of the fields every
// verdict has, oracle/verdict.hpp), the check of those fields, and the driver that runs
// a table on one oracle through each path asked for. Each family's table is written
// once and run on both of its oracles, so the independent oracle is checked against
// the same hand-computed values as the primary, never against the primary itself.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "oracle/verdict.hpp"
#include "rayrobust/geom/ray.hpp"
#include "tests/support/test_support.hpp"

namespace rayrobust::oracle::test {

// The core fields of a verdict, worked out by hand: NaN for a t that does not exist;
// `other` and `other_float` unset where the family's table does not state them.
struct ExpectedCore {
  Decision decision;
  BoundaryKind boundary;
  int bucket;  // zero_margin_bucket: a zero margin
  double t;
  float t_float;
  std::optional<double> other = std::nullopt;
  std::optional<float> other_float = std::nullopt;
};

// One hand case: `extra` holds what only its family has (inputs such as the plane's
// semantics, expectations such as the quadric's root).
template <class Shape, class Extra>
struct HandCase {
  std::string name;
  geom::Ray<double> ray;
  Shape shape;
  Extra extra;
  ExpectedCore expected;
};

// The verdict's core fields are the expected ones, rounded values bit for bit (signed
// zeros told apart).
inline void expect_core(const ExpectedCore& e, const VerdictCore& v) {
  using rayrobust::test::same_or_both_nan;
  EXPECT_EQ(v.decision, e.decision);
  EXPECT_EQ(v.boundary, e.boundary);
  EXPECT_EQ(v.margin_bucket, e.bucket) << "margin " << v.margin;
  EXPECT_TRUE(same_or_both_nan(v.t_double, e.t)) << v.t_double << " vs " << e.t;
  EXPECT_TRUE(same_or_both_nan(v.t_float, e.t_float)) << v.t_float << " vs " << e.t_float;
  if (e.other) {
    EXPECT_TRUE(same_or_both_nan(v.other_double, *e.other)) << v.other_double << " vs " << *e.other;
  }
  if (e.other_float) {
    EXPECT_TRUE(same_or_both_nan(v.other_float, *e.other_float))
        << v.other_float << " vs " << *e.other_float;
  }
}

// The two paths of an oracle: `exact` false is the default request (the primary's
// interval filter), true requests the exact strings (exact rationals throughout).
inline constexpr std::initializer_list<bool> both_paths = {false, true};

// Every case of `cases` through each path of `paths`: `judge(case, request)` gives the
// verdict, `check(case, verdict, exact)` makes the assertions, traced with the case's
// name and the path.
template <class Case, class Judge, class Check>
void for_each_hand_case(const std::vector<Case>& cases, std::initializer_list<bool> paths,
                        Judge&& judge, Check&& check) {
  for (const auto& c : cases) {
    for (const bool exact : paths) {
      SCOPED_TRACE(c.name + (exact ? " (exact strings)" : " (default request)"));
      Request request;
      request.exact_strings = exact;
      check(c, judge(c, request), exact);
    }
  }
}

}  // namespace rayrobust::oracle::test
