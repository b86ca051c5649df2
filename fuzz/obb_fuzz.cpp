// libFuzzer target for ray-oriented box: fuzz/fuzz_target.hpp decodes, runs, judges and
// checks; this file gives only what is the family's own. Structured cases also move the
// centre, the axes (the rotation's rounding) and the half extents.
#include "fuzz/fuzz_target.hpp"
#include "oracle/obb_verdict.hpp"
#include "rayrobust/verify/families/obb.hpp"

namespace rayrobust::fuzz {

struct ObbFuzz : PrimitiveFuzz<verify::ObbSpec, ObbFuzz> {
  template <class T>
  static void nudge_primitive(verify::ObbCase<T>& c, Bytes& in, std::string_view&) {
    nudge(c.box.centre, in);
    for (auto& a : c.box.axis) nudge(a, in);
    nudge(c.box.half, in);
  }
  static constexpr auto independent_oracle = &oracle::mp::judge_obb;
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::ObbFuzz)
