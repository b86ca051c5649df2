#include <cmath>

#include "oracle/quadric_oracle.hpp"
#include "rayrobust/verify/quadric_case.hpp"

namespace rayrobust::verify {

template <fp::Scalar T>
QuadricTruth judge(const QuadricCase<T>& c, bool exact_strings) {
  QuadricTruth truth;
  bool finite = geom::all_finite(c.ray.origin) && geom::all_finite(c.ray.direction);
  for (std::size_t i = 0; i < geom::Quadric<T>::size; ++i) finite = finite && std::isfinite(c.quadric[i]);
  if (!finite) {
    truth.input_finite = false;
    return truth;
  }
  oracle::Request request;
  request.t_double = std::is_same_v<T, double>;
  request.t_float = std::is_same_v<T, float>;
  request.exact_strings = exact_strings;
  truth.verdict = oracle::judge_quadric(geom::convert<double>(c.ray),
                                        geom::convert<double>(c.quadric), request);
  truth.margin_bucket = truth.verdict.margin_bucket;
  truth.filter_decided = truth.verdict.filter_decided;
  return truth;
}

template <fp::Scalar T>
CaseResult classify(const QuadricTruth& truth, const kernels::QuadricHit<T>& a) {
  if (a.hit && !std::isfinite(a.t)) return {Outcome::nonfinite};
  switch (truth.verdict.decision) {
    case oracle::Decision::boundary:
      return {Outcome::boundary};
    case oracle::Decision::miss:
      return {a.hit ? Outcome::false_hit : Outcome::correct_miss};
    case oracle::Decision::hit: {
      // A hit whose exact t rounds to infinity in T (a nearly vanishing a sends the far
      // root beyond the largest T) has no finite answer: finite_or_miss makes every
      // kernel report a miss, and either answer is accepted.
      if (!std::isfinite(truth.template t<T>())) return {Outcome::boundary};
      if (!a.hit) return {Outcome::false_miss};
      const auto error = fp::ulp_distance(a.t, truth.template t<T>());
      const T other = truth.template other<T>();
      if (std::isfinite(other) && fp::ulp_distance(a.t, other) < error) return {Outcome::wrong_root};
      return {Outcome::correct_hit, error};
    }
  }
  return {Outcome::correct_miss};
}

template QuadricTruth judge<float>(const QuadricCase<float>&, bool);
template QuadricTruth judge<double>(const QuadricCase<double>&, bool);
template CaseResult classify<float>(const QuadricTruth&, const kernels::QuadricHit<float>&);
template CaseResult classify<double>(const QuadricTruth&, const kernels::QuadricHit<double>&);

}  // namespace rayrobust::verify
