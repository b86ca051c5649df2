// Counts kept by the fuzz targets, printed by the replay driver.
#pragma once

#include <array>
#include <cstdint>

#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::fuzz {

struct Counters {
  std::uint64_t cases = 0, nonfinite_input = 0;
  std::array<std::uint64_t, verify::outcome_count> outcomes{};
};

inline Counters& counters() {
  static Counters c;
  return c;
}

}  // namespace rayrobust::fuzz
