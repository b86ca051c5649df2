// What an oracle says about one ray and one oriented box, and the two oracles that say it:
// the box {x : |a_i . (x - c)| <= e_i} is the slab set (oracle/slab_set.hpp) of its three
// axes as normals, anchored at its centre, with lo = -e and hi = e. The verdict, its
// decision procedure and margin are the slab set's; `slab` names the axis of a hit's face.
// Both oracles judge the axes exactly as given (a rounded rotation's parallelepiped);
// linearly dependent axes are degenerate, a negative half extent empty (degenerate too).
#pragma once

#include "oracle/slab_set.hpp"
#include "rayrobust/geom/obb.hpp"

namespace rayrobust::oracle {

using ObbVerdict = SlabSetVerdict;

// The box as a slab set: its definition, no arithmetic (-e is exact).
inline SlabSet slab_set_of(const geom::Obb<double>& box) {
  SlabSet s;
  s.anchor = box.centre;
  s.count = 3;
  for (std::size_t i = 0; i < 3; ++i) {
    s.normal[i] = box.axis[i];
    s.lo[i] = -box.half[i];
    s.hi[i] = box.half[i];
  }
  return s;
}

// The primary oracle (obb_oracle.cpp, over slab_set_oracle.cpp). Precondition: every coordinate is
// finite.
ObbVerdict judge_obb(const geom::Ray<double>& ray, const geom::Obb<double>& box,
                     const Request& request = {});

namespace mp {
// The independent oracle (obb_oracle_mp.cpp, over slab_set_oracle_mp.cpp); throws
// std::invalid_argument for a non-finite coordinate.
ObbVerdict judge_obb(const geom::Ray<double>& ray, const geom::Obb<double>& box,
                     const Request& request = {});
}  // namespace mp

}  // namespace rayrobust::oracle
