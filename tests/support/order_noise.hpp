// The check both generator-order tests (triangle vertex order, convex face order) make:
// over the same cases, a fixed relabelling changes an outcome's count by (after - before)
// of its discordant cases. When the generator draws the order uniformly, a fixed
// relabelling leaves the order's distribution as it is and the expected change is zero:
// within 5 standard deviations (at most sqrt(before + after), the discordant cases being
// independent), plus a few for counts near zero.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

namespace rayrobust::test {

// For one outcome kind: the cases that have it as generated only, and relabelled only.
struct Discordant {
  std::uint64_t before = 0, after = 0;
  void add(bool as_generated, bool relabelled) {
    before += as_generated && !relabelled;
    after += !as_generated && relabelled;
  }
};

inline void expect_within_noise(const Discordant& d, const std::string& what) {
  const double change = std::abs(double(d.after) - double(d.before));
  EXPECT_LE(change, 5 * std::sqrt(double(d.before + d.after)) + 4)
      << what << ": " << d.before << " cases lose it, " << d.after << " gain it";
}

}  // namespace rayrobust::test
