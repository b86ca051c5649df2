// libFuzzer target for ray-Bezier patch: fuzz/fuzz_target.hpp decodes, runs, judges and
// checks; this file gives only what is the family's own. Structured cases also move every
// control point of the first patch (a pair's shared curve moves with it). The independent check
// decides fewer cases than the certified primary (bezier_oracle_mp.cpp): the two are compared where
// both decided, on decision and t.
#include "fuzz/fuzz_target.hpp"
#include "oracle/bezier_verdict.hpp"
#include "rayrobust/verify/families/bezier.hpp"

namespace rayrobust::fuzz {

struct BezierFuzz : PrimitiveFuzz<verify::BezierSpec, BezierFuzz> {
  template <class T>
  static void nudge_primitive(verify::BezierCase<T>& c, Bytes& in, std::string_view&) {
    for (auto& p : c.surface.first.used()) nudge(p, in);
    // A pair keeps its shared curve: the second patch's row 0 is the first's last row.
    if (c.surface.pair)
      for (int j = 0; j <= c.surface.first.degree_v; ++j)
        c.surface.second.point(0, j) = c.surface.first.point(c.surface.first.degree_u, j);
  }
  static constexpr auto independent_oracle = &oracle::mp::judge_bezier;
  template <class S, class C>
  static void cross_check(const C& c, const nlohmann::json& case_json) {
    const auto ray = geom::convert<double>(c.ray);
    const auto surface = convert<double>(c.surface);
    for (int k = 0; k < (surface.pair ? 2 : 1); ++k) {
      const auto& patch = k == 0 ? surface.first : surface.second;
      const auto a = oracle::judge_bezier(ray, patch);
      const auto b = oracle::mp::judge_bezier(ray, patch);
      if (a.decision == oracle::Decision::boundary || !b.decided) continue;
      if (a.decision != b.decision || !same(a.t_double, b.t_double) || !same(a.t_float, b.t_float))
        fail("the two oracles disagree", {{"family", "bezier"},
                                          {"case", case_json},
                                          {"primary", core_json(a)},
                                          {"independent", core_json(b)}});
    }
  }
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::BezierFuzz)
