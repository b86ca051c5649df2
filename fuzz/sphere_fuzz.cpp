// libFuzzer target for ray-sphere: fuzz/fuzz_target.hpp decodes, runs, judges and checks;
// this file gives only what is the family's own. Structured cases also move the radius
// (PrimitiveFuzz's default: the scalar fields).
#include "fuzz/fuzz_target.hpp"
#include "oracle/sphere_oracle_mp.hpp"
#include "rayrobust/verify/families/sphere.hpp"

namespace rayrobust::fuzz {

struct SphereFuzz : PrimitiveFuzz<verify::SphereSpec, SphereFuzz> {
  static constexpr auto independent_oracle = &oracle::mp::judge_sphere;
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::SphereFuzz)
