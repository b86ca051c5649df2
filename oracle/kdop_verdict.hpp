// What an oracle says about one ray and one k-DOP, and the two oracles that say it: the
// k-DOP {x : lo_j <= n_j . x <= hi_j} is the slab set (oracle/slab_set.hpp) of its fixed
// normals (geom/kdop.hpp), anchored at the coordinate origin. The verdict, its decision
// procedure and margin are the slab set's; `slab` names the slab j of a hit's face. A k
// other than 14, 18 or 26 has no slabs: degenerate.
#pragma once

#include "oracle/slab_set.hpp"
#include "rayrobust/geom/kdop.hpp"

namespace rayrobust::oracle {

using KdopVerdict = SlabSetVerdict;

// The k-DOP as a slab set: its definition, no arithmetic.
inline SlabSet slab_set_of(const geom::Kdop<double>& dop) {
  SlabSet s;
  s.count = geom::kdop_slab_count(dop.k);
  for (std::size_t j = 0; j < s.count; ++j) {
    s.normal[j] = geom::kdop_normal<double>(dop.k, j);
    s.lo[j] = dop.lo[j];
    s.hi[j] = dop.hi[j];
  }
  return s;
}

// The primary oracle (kdop_oracle.cpp, over slab_set_oracle.cpp). Precondition: every coordinate is
// finite.
KdopVerdict judge_kdop(const geom::Ray<double>& ray, const geom::Kdop<double>& dop,
                       const Request& request = {});

namespace mp {
// The independent oracle (kdop_oracle_mp.cpp, over slab_set_oracle_mp.cpp); throws
// std::invalid_argument for a non-finite coordinate.
KdopVerdict judge_kdop(const geom::Ray<double>& ray, const geom::Kdop<double>& dop,
                       const Request& request = {});
}  // namespace mp

}  // namespace rayrobust::oracle
