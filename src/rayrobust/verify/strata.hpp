// Strata: sub-populations of a class kept apart in its tallies. `far_origin` cases
// cycle through the distances 10^1 .. 10^8 (times the primitive's size), so a
// report can show how each kernel's t error grows with distance.
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>

namespace rayrobust::verify {

inline constexpr int far_origin_decades = 8;

// Case i of far_origin sits at 10^(1 + i mod 8) sizes from the coordinate origin.
constexpr int far_origin_decade(std::uint64_t index) {
  return 1 + static_cast<int>(index % far_origin_decades);
}

// How far case i of far_origin sits from its primitive of the given size.
inline double far_origin_distance(std::uint64_t index, double size) {
  return std::pow(10.0, far_origin_decade(index)) * size;
}

// The stratum of a case (0: none).
constexpr int stratum_of(std::string_view cls, std::uint64_t index) {
  return cls == "far_origin" ? far_origin_decade(index) : 0;
}

}  // namespace rayrobust::verify
