#include <cmath>

#include "oracle/plane_oracle.hpp"
#include "rayrobust/verify/plane_case.hpp"

namespace rayrobust::verify {

template <fp::Scalar T>
PlaneTruth judge(const PlaneCase<T>& c, oracle::PlaneSemantics semantics, bool exact_strings) {
  PlaneTruth truth;
  if (!geom::all_finite(c.ray.origin) || !geom::all_finite(c.ray.direction) ||
      !geom::all_finite(c.plane.normal) || !std::isfinite(c.plane.offset)) {
    truth.input_finite = false;
    return truth;
  }
  oracle::Request request;
  request.t_double = std::is_same_v<T, double>;
  request.t_float = std::is_same_v<T, float>;
  request.exact_strings = exact_strings;
  truth.verdict = oracle::judge_plane(geom::convert<double>(c.ray), geom::convert<double>(c.plane),
                                      semantics, request);
  truth.margin_bucket = truth.verdict.margin_bucket;
  truth.filter_decided = truth.verdict.filter_decided;
  return truth;
}

template <fp::Scalar T>
CaseResult classify(const PlaneTruth& truth, const kernels::PlaneHit<T>& a) {
  if (a.hit && !std::isfinite(a.t)) return {Outcome::nonfinite};
  switch (truth.verdict.decision) {
    case oracle::Decision::boundary:
      return {Outcome::boundary};
    case oracle::Decision::miss:
      return {a.hit ? Outcome::false_hit : Outcome::correct_miss};
    case oracle::Decision::hit: {
      if (!a.hit) return {Outcome::false_miss};
      const T t = truth.template t<T>();
      // t / t* in [1/2, 2], without dividing (t* may be infinite: then no finite t is).
      const bool same_point = t == T(0) || (std::signbit(a.t) == std::signbit(t) &&
                                            std::abs(a.t) >= std::abs(t) / 2 &&
                                            std::abs(a.t) / 2 <= std::abs(t));
      if (!same_point) return {Outcome::wrong_root};
      return {Outcome::correct_hit, fp::ulp_distance(a.t, t)};
    }
  }
  return {Outcome::correct_miss};
}

template PlaneTruth judge<float>(const PlaneCase<float>&, oracle::PlaneSemantics, bool);
template PlaneTruth judge<double>(const PlaneCase<double>&, oracle::PlaneSemantics, bool);
template CaseResult classify<float>(const PlaneTruth&, const kernels::PlaneHit<float>&);
template CaseResult classify<double>(const PlaneTruth&, const kernels::PlaneHit<double>&);

}  // namespace rayrobust::verify
