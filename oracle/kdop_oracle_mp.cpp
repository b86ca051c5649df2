// The independent ray-kdop oracle: the independent slab-set judge (oracle/slab_set_oracle_mp.cpp)
// on the kdop's slab set (oracle/kdop_verdict.hpp).
#include "oracle/kdop_verdict.hpp"

namespace rayrobust::oracle::mp {

KdopVerdict judge_kdop(const geom::Ray<double>& ray, const geom::Kdop<double>& dop,
                       const Request& request) {
  return mp::judge_slab_set(ray, slab_set_of(dop), request);
}

}  // namespace rayrobust::oracle::mp
