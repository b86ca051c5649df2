// What the obb and kdop oracle tests share: their verdict is the slab set's
// (oracle/slab_set.hpp), so a hand case states the slab of a hit and whether it enters, and
// one driver runs a table on the primary (through its filter and exactly) and on the
// independent oracle, each against the hand-computed values.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "oracle/slab_set.hpp"
#include "tests/oracle/hand_cases.hpp"

namespace rayrobust::oracle::test {

struct SlabHit {
  int slab;
  bool entering;
};

template <class Shape, class Primary, class Independent>
void check_slab_hand_cases(const std::vector<HandCase<Shape, SlabHit>>& cases, Primary primary,
                           Independent independent) {
  const auto on = [](auto judge) {
    return [=](const auto& c, const Request& r) { return judge(c.ray, c.shape, r); };
  };
  const auto check = [](const auto& c, const SlabSetVerdict& v, bool) {
    expect_core(c.expected, v);
    if (v.decision == Decision::hit) {
      EXPECT_EQ(v.slab, c.extra.slab);
      EXPECT_EQ(v.entering, c.extra.entering);
    }
  };
  for_each_hand_case(cases, both_paths, on(primary), check);
  for_each_hand_case(cases, {true}, on(independent), check);
}

}  // namespace rayrobust::oracle::test
