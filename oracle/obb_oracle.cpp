// The primary ray-obb oracle: the primary slab-set judge (oracle/slab_set_oracle.cpp) on the
// obb's slab set (oracle/obb_verdict.hpp).
#include "oracle/obb_verdict.hpp"

namespace rayrobust::oracle {

ObbVerdict judge_obb(const geom::Ray<double>& ray, const geom::Obb<double>& box,
                     const Request& request) {
  return oracle::judge_slab_set(ray, slab_set_of(box), request);
}

}  // namespace rayrobust::oracle
