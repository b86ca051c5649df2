// What the `secondary` classes of all surfaces share: the spawn kinds, the kinds of
// nearby surface, and the strata (scene scale and distance from the coordinate origin).
// The triangle's (secondary/triangle.hpp) and the sphere's (secondary/sphere.hpp) cases
// are stratified alike, so their tallies and results' strata legend are one.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace rayrobust::verify {

enum class SpawnKind { reflect, shadow, transmit };
// parallel, corner, shell: the triangle's (secondary/triangle.hpp); shell and enclosing:
// the sphere's concentric shells, inside and outside (secondary/sphere.hpp).
enum class NearbyKind { none, parallel, corner, shell, enclosing };
std::string_view to_string(SpawnKind k);
std::string_view to_string(NearbyKind k);
// The kinds from their names in a case file; throw CaseFormatError (case_io.hpp) naming
// the names allowed. A family accepts only the nearby kinds it generates.
SpawnKind spawn_from_name(const std::string& name);
NearbyKind nearby_from_name(const std::string& name, std::span<const NearbyKind> allowed);

// Strata of the secondary class: case i has scale 2^secondary_scales[i mod 6] and sits
// 2^secondary_distances[(i / 6) mod 3] scene sizes from the coordinate origin (0: within
// one size of it).
inline constexpr int secondary_scales[] = {-20, -10, 0, 10, 20, 30};
inline constexpr int secondary_distances[] = {0, 8, 16};
inline constexpr int secondary_deltas[] = {-2, -5, -8, -11, -14, -17, -20};  // log2(delta / scale)

constexpr int secondary_stratum(std::uint64_t index) {
  return 1 + static_cast<int>(index % 6) + 6 * static_cast<int>((index / 6) % 3);
}
struct SecondaryStratum {
  int scale_log2, distance_log2;
};
constexpr SecondaryStratum secondary_stratum_info(int key) {
  return {secondary_scales[(key - 1) % 6], secondary_distances[(key - 1) / 6]};
}
inline constexpr int secondary_strata = 18;

}  // namespace rayrobust::verify
