#include <cmath>

#include "oracle/cylinder_oracle.hpp"
#include "rayrobust/verify/cylinder_case.hpp"

namespace rayrobust::verify {

template <fp::Scalar T>
CylinderTruth judge(const CylinderCase<T>& c, bool exact_strings) {
  CylinderTruth truth;
  if (!geom::all_finite(c.ray.origin) || !geom::all_finite(c.ray.direction) ||
      !geom::all_finite(c.cylinder.base) || !geom::all_finite(c.cylinder.axis) ||
      !std::isfinite(c.cylinder.radius)) {
    truth.input_finite = false;
    return truth;
  }
  oracle::Request request;
  request.t_double = std::is_same_v<T, double>;
  request.t_float = std::is_same_v<T, float>;
  request.exact_strings = exact_strings;
  truth.verdict = oracle::judge_cylinder(geom::convert<double>(c.ray), geom::convert<double>(c.cylinder), request);
  truth.margin_bucket = truth.verdict.margin_bucket;
  truth.filter_decided = truth.verdict.filter_decided;
  return truth;
}

template <fp::Scalar T>
CaseResult classify(const CylinderTruth& truth, const kernels::CylinderHit<T>& a) {
  if (a.hit && !std::isfinite(a.t)) return {Outcome::nonfinite};
  switch (truth.verdict.decision) {
    case oracle::Decision::boundary:
      return {Outcome::boundary};
    case oracle::Decision::miss:
      return {a.hit ? Outcome::false_hit : Outcome::correct_miss};
    case oracle::Decision::hit: {
      if (!a.hit) return {Outcome::false_miss};
      const auto error = fp::ulp_distance(a.t, truth.template t<T>());
      const T other = truth.template other<T>();
      if (std::isfinite(other) && fp::ulp_distance(a.t, other) < error) return {Outcome::wrong_root};
      return {Outcome::correct_hit, error};
    }
  }
  return {Outcome::correct_miss};
}

template CylinderTruth judge<float>(const CylinderCase<float>&, bool);
template CylinderTruth judge<double>(const CylinderCase<double>&, bool);
template CaseResult classify<float>(const CylinderTruth&, const kernels::CylinderHit<float>&);
template CaseResult classify<double>(const CylinderTruth&, const kernels::CylinderHit<double>&);

}  // namespace rayrobust::verify
