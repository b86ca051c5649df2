// libFuzzer target for ray-bilinear patch: fuzz/fuzz_target.hpp decodes, runs, judges and
// checks; this file gives only what is the family's own. Structured cases also move every
// corner of the first patch (a pair's shared edge moves with it). Both oracles are exact:
// they must agree on every field of the core (the default cross-check) on each patch of a
// case.
#include "fuzz/fuzz_target.hpp"
#include "oracle/bilinear_verdict.hpp"
#include "rayrobust/verify/families/bilinear.hpp"

namespace rayrobust::fuzz {

struct BilinearFuzz : PrimitiveFuzz<verify::BilinearSpec, BilinearFuzz> {
  template <class T>
  static void nudge_primitive(verify::BilinearCase<T>& c, Bytes& in, std::string_view&) {
    auto& q = c.surface.first;
    for (auto* p : {&q.q00, &q.q10, &q.q01, &q.q11}) nudge(*p, in);
    // A pair keeps its shared edge: the second's q00, q01 are the first's q10, q11.
    if (c.surface.pair) {
      c.surface.second.q00 = q.q10;
      c.surface.second.q01 = q.q11;
    }
  }
  static constexpr auto independent_oracle = &oracle::mp::judge_bilinear;
  template <class S, class C>
  static void cross_check(const C& c, const nlohmann::json& case_json) {
    const auto ray = geom::convert<double>(c.ray);
    const auto surface = convert<double>(c.surface);
    for (int k = 0; k < (surface.pair ? 2 : 1); ++k) {
      const auto& patch = k == 0 ? surface.first : surface.second;
      const auto a = oracle::judge_bilinear(ray, patch);
      const auto b = oracle::mp::judge_bilinear(ray, patch);
      if (!same_core(a, b))
        fail("the two oracles disagree", {{"family", "bilinear"},
                                          {"case", case_json},
                                          {"primary", core_json(a)},
                                          {"independent", core_json(b)}});
    }
  }
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::BilinearFuzz)
