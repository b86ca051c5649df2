// libFuzzer target for ray-bounding-sphere: fuzz/fuzz_target.hpp decodes, runs, judges and
// checks; this file gives only what is the family's own. Structured cases also move the
// centre and the radius.
#include "fuzz/fuzz_target.hpp"
#include "oracle/bsphere_verdict.hpp"
#include "rayrobust/verify/families/bsphere.hpp"

namespace rayrobust::fuzz {

struct BsphereFuzz : PrimitiveFuzz<verify::BsphereSpec, BsphereFuzz> {
  template <class T>
  static void nudge_primitive(verify::BsphereCase<T>& c, Bytes& in, std::string_view&) {
    nudge(c.ball.centre, in);
    nudge(c.ball.radius, in);
  }
  static constexpr auto independent_oracle = &oracle::mp::judge_bsphere;
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::BsphereFuzz)
