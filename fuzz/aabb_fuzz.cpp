// libFuzzer target for ray-box: fuzz/fuzz_target.hpp decodes, runs, judges and checks;
// this file gives only what is the family's own. Structured cases also move both corners.
#include "fuzz/fuzz_target.hpp"
#include "oracle/aabb_verdict.hpp"
#include "rayrobust/verify/families/aabb.hpp"

namespace rayrobust::fuzz {

struct AabbFuzz : PrimitiveFuzz<verify::AabbSpec, AabbFuzz> {
  template <class T>
  static void nudge_primitive(verify::AabbCase<T>& c, Bytes& in, std::string_view&) {
    nudge(c.box.lo, in);
    nudge(c.box.hi, in);
  }
  static constexpr auto independent_oracle = &oracle::mp::judge_aabb;
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::AabbFuzz)
