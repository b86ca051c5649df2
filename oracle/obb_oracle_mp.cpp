// The independent ray-obb oracle: the independent slab-set judge (oracle/slab_set_oracle_mp.cpp) on
// the obb's slab set (oracle/obb_verdict.hpp).
#include "oracle/obb_verdict.hpp"

namespace rayrobust::oracle::mp {

ObbVerdict judge_obb(const geom::Ray<double>& ray, const geom::Obb<double>& box,
                     const Request& request) {
  return mp::judge_slab_set(ray, slab_set_of(box), request);
}

}  // namespace rayrobust::oracle::mp
