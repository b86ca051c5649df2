#include <algorithm>
#include <cmath>

#include "oracle/convex_oracle.hpp"
#include "rayrobust/verify/convex_case.hpp"

namespace rayrobust::verify {

template <fp::Scalar T>
ConvexTruth judge(const ConvexCase<T>& c, bool exact_strings) {
  ConvexTruth truth;
  bool finite = geom::all_finite(c.ray.origin) && geom::all_finite(c.ray.direction);
  const std::size_t count = std::min(c.poly.count, c.poly.normal.size());
  for (std::size_t i = 0; i < count; ++i)
    finite = finite && geom::all_finite(c.poly.normal[i]) && std::isfinite(c.poly.offset[i]);
  if (!finite) {
    truth.input_finite = false;
    return truth;
  }
  oracle::Request request;
  request.t_double = std::is_same_v<T, double>;
  request.t_float = std::is_same_v<T, float>;
  request.exact_strings = exact_strings;
  truth.verdict = oracle::judge_convex(geom::convert<double>(c.ray), geom::convert<double>(c.poly), request);
  truth.margin_bucket = truth.verdict.margin_bucket;
  truth.filter_decided = truth.verdict.filter_decided;
  return truth;
}

template <fp::Scalar T>
CaseResult classify(const ConvexTruth& truth, const kernels::ConvexHit<T>& a) {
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

template ConvexTruth judge<float>(const ConvexCase<float>&, bool);
template ConvexTruth judge<double>(const ConvexCase<double>&, bool);
template CaseResult classify<float>(const ConvexTruth&, const kernels::ConvexHit<float>&);
template CaseResult classify<double>(const ConvexTruth&, const kernels::ConvexHit<double>&);

}  // namespace rayrobust::verify
