// libFuzzer target for ray-quadric: fuzz/fuzz_target.hpp decodes, runs, judges and checks;
// this file gives only what is the family's own.
// Structured cases also move every coefficient; a moved surface is one the class's
// generator never draws (a == 0 becomes a == 2 denorm_min, say), so the case keeps only
// the claims over every class.
#include "fuzz/fuzz_target.hpp"
#include "oracle/quadric_oracle_mp.hpp"
#include "rayrobust/verify/families/quadric.hpp"

namespace rayrobust::fuzz {

struct QuadricFuzz : PrimitiveFuzz<verify::QuadricSpec, QuadricFuzz> {
  template <class T>
  static void nudge_primitive(verify::QuadricCase<T>& c, Bytes& in, std::string_view& cls) {
    const auto before = c.quadric;
    for (std::size_t i = 0; i < geom::Quadric<T>::size; ++i) nudge(c.quadric[i], in);
    if (!(c.quadric == before)) cls = {};
  }
  static constexpr auto independent_oracle = &oracle::mp::judge_quadric;
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::QuadricFuzz)
