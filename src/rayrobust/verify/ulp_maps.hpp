// ULP-grid maps, after L. Kettner, K. Mehlhorn, S. Pion, S. Schirra, C. Yap,
// "Classroom Examples of Robustness Problems in Geometric Computations", CGTA 40(1),
// 2008: a ray aimed at a knife-edge (an edge, a vertex, a sphere's tangency) and its
// direction moved over a 256 x 256 grid of one-ULP steps; each cell records the
// kernel's answer against the exact one, so the shape of each kernel's failure region
// is visible, not only its rate.
//
// The configurations are fixed constants (ulp_maps.cpp), not drawn from the campaign
// seed: every campaign shows the same maps, and each was checked to have the exact
// boundary cross its grid. Cell (i, j), i, j in [0, n) (n = 256; 64 for the Bezier patch's
// silhouette), is the base direction with its two components other than the largest moved
// by i - n/2 and j - n/2 ULPs of themselves (in index order: the first of the two is
// `i_axis`). Each cell is judged once per scalar by the family's spec (judge / classify of
// verify/families/, on a one-triangle, one-sphere or one-patch case), and that truth is
// shared by every kernel mapped.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::verify {

inline constexpr int ulp_map_size = 256;  // cells per side, of every map but the patch's
inline constexpr int ulp_map_centre = ulp_map_size / 2;

// The maps, in the order results.json lists them.
inline constexpr std::string_view ulp_map_names[] = {"triangle_edge", "triangle_vertex",
                                                     "sphere_grazing", "bezier_silhouette"};
// Cells per side of a map (0 for a name that is none): 256, and 64 for bezier_silhouette,
// whose certified oracle takes about a millisecond a cell at a silhouette (the 64 x 64 map of
// five kernels in float and double: 10 s on 2 threads; 256 x 256 would be 16 times that).
int ulp_map_size_of(std::string_view map);

// One digit per cell: the outcome's index in this legend.
inline constexpr std::array<Outcome, 8> ulp_map_legend = {
    Outcome::correct_miss, Outcome::correct_hit, Outcome::false_hit, Outcome::false_miss,
    Outcome::boundary,     Outcome::wrong_root,  Outcome::nonfinite, Outcome::no_convergence};

struct UlpMap {
  std::string map, kernel, scalar;
  int size = ulp_map_size;  // cells per side (ulp_map_size_of(map))
  // size^2 digits, row-major: codes[j * size + i], row j = step j - size / 2.
  std::string codes;
  std::string i_axis, j_axis;  // "x", "y" or "z"
  nlohmann::json base_case;    // cell (128, 128), a replayable case file
  std::string step;            // what one step changes, in words
};

// Every map for the selected kernels of the triangle, sphere and bezier families (in the
// order of their variant lists, correct then wrong, then the plugins') and each scalar it has,
// ordered by (map, kernel, scalar). Rows are computed on `threads` threads (0: all cores); each row
// is a pure function of its position, so the maps do not depend on the count. A plugin's kernel is
// mapped in a child process (verify/isolation.hpp): if it crashes or hangs there, its maps are left
// out and the failure goes into `failures` (or, without one, is thrown).
struct UlpMapFailure {
  std::string kernel, failure;
};
std::vector<UlpMap> compute_ulp_maps(const std::vector<std::string>& kernels,
                                     const std::vector<std::string>& scalars, unsigned threads,
                                     std::vector<UlpMapFailure>* failures = nullptr);

// {"map", "kernel", "scalar", "width", "height", "legend", "runs", "counts",
//  "base_case", "i_axis", "j_axis", "step"}: "runs" is the codes run-length encoded
// (ulp_map_runs).
nlohmann::json ulp_map_json(const UlpMap& m);
// Its inverse: std::invalid_argument naming the field for malformed runs or a map of
// another size.
UlpMap ulp_map_from_json(const nlohmann::json& j);

// The codes in runs, row-major: each run its length in decimal and its code as a letter,
// 'a' for legend[0], 'b' for legend[1], ... ("3a2c" is "00022"). A map is mostly long
// runs, so this is some 20 times smaller than the digits.
std::string ulp_map_runs(const std::string& codes);
// Its inverse; std::invalid_argument for anything but runs of codes of the legend adding up
// to `cells`.
// `legend`: how many codes there are (the mesh level's images have their own legend).
std::string ulp_map_codes(const std::string& runs, std::size_t cells,
                          std::size_t legend = ulp_map_legend.size());

}  // namespace rayrobust::verify
