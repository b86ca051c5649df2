// libFuzzer target for ray-Bezier patch: fuzz/fuzz_target.hpp decodes, runs, judges and
// checks; this file gives only what is the family's own. Structured cases also move every
// control point. The independent check decides fewer cases than the certified primary
// (bezier_oracle_mp.cpp): the two are compared where both decided, on decision and t.
#include "fuzz/fuzz_target.hpp"
#include "oracle/bezier_verdict.hpp"
#include "rayrobust/verify/families/bezier.hpp"

namespace rayrobust::fuzz {

struct BezierFuzz : PrimitiveFuzz<verify::BezierSpec, BezierFuzz> {
  template <class T>
  static void nudge_primitive(verify::BezierCase<T>& c, Bytes& in, std::string_view&) {
    for (auto& p : c.patch.points) nudge(p, in);
  }
  static constexpr auto independent_oracle = &oracle::mp::judge_bezier;
  template <class S, class C>
  static void cross_check(const C& c, const nlohmann::json& case_json) {
    const auto ray = geom::convert<double>(c.ray);
    const auto patch = geom::convert<double>(c.patch);
    const auto a = oracle::judge_bezier(ray, patch);
    const auto b = oracle::mp::judge_bezier(ray, patch);
    if (a.decision == oracle::Decision::boundary || !b.decided) return;
    if (a.decision != b.decision || !same(a.t_double, b.t_double) || !same(a.t_float, b.t_float))
      fail("the two oracles disagree",
           {{"family", "bezier"}, {"case", case_json}, {"primary", core_json(a)},
            {"independent", core_json(b)}});
  }
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::BezierFuzz)
