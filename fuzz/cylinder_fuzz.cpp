// libFuzzer target for ray-cylinder: fuzz/fuzz_target.hpp decodes, runs, judges and checks;
// this file gives only what is the family's own. Structured cases also move the radius.
#include "fuzz/fuzz_target.hpp"
#include "oracle/cylinder_oracle_mp.hpp"
#include "rayrobust/verify/families/cylinder.hpp"

namespace rayrobust::fuzz {

struct CylinderFuzz : PrimitiveFuzz<verify::CylinderSpec, CylinderFuzz> {
  template <class T>
  static void nudge_primitive(verify::CylinderCase<T>& c, Bytes& in, std::string_view&) {
    nudge(c.cylinder.radius, in);
  }
  template <class>
  static auto independent(const geom::Ray<double>& r, const geom::Cylinder<double>& s,
                          const oracle::Request& q) {
    return oracle::mp::judge_cylinder(r, s, q);
  }
  static auto decided(const oracle::CylinderVerdict& v) { return v.part; }
  static auto exact_strings(const oracle::CylinderVerdict& v) {
    return std::tuple(v.x_exact, v.z_exact);
  }
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::CylinderFuzz)
