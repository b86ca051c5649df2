// The primary ray-kdop oracle: the primary slab-set judge (oracle/slab_set_oracle.cpp) on the
// kdop's slab set (oracle/kdop_verdict.hpp).
#include "oracle/kdop_verdict.hpp"

namespace rayrobust::oracle {

KdopVerdict judge_kdop(const geom::Ray<double>& ray, const geom::Kdop<double>& dop,
                       const Request& request) {
  return oracle::judge_slab_set(ray, slab_set_of(dop), request);
}

}  // namespace rayrobust::oracle
