// libFuzzer target for ray-cylinder: fuzz/fuzz_target.hpp decodes, runs, judges and checks;
// this file gives only what is the family's own. Structured cases also move the radius
// (PrimitiveFuzz's default: the scalar fields).
#include "fuzz/fuzz_target.hpp"
#include "oracle/cylinder_oracle_mp.hpp"
#include "rayrobust/verify/families/cylinder.hpp"

namespace rayrobust::fuzz {

struct CylinderFuzz : PrimitiveFuzz<verify::CylinderSpec, CylinderFuzz> {
  static constexpr auto independent_oracle = &oracle::mp::judge_cylinder;
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::CylinderFuzz)
