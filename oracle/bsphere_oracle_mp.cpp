// The independent ray-ball oracle (contract: oracle/bsphere_verdict.hpp): the
// Boost.Multiprecision sphere oracle (oracle/sphere_oracle_mp.cpp) read for the closed
// ball, and the zero radius decided here on integers, as the sphere oracle does: the nine
// coordinates scaled by 2^-e_min are integers (oracle/mp_exact.hpp), f = p - c, a = u.u,
// h = u.f, k = f.f and w = |f x u|^2 are integers of degree two and four, and every
// quantity of the contract is of degree zero (t = -h / a, the margin w / (a k)).
#include <array>
#include <cmath>
#include <stdexcept>

#include "oracle/bsphere_verdict.hpp"
#include "oracle/mp_exact.hpp"
#include "oracle/sphere_oracle_mp.hpp"

namespace rayrobust::oracle::mp {
namespace {

using namespace detail;  // oracle/mp_exact.hpp

template <class Int>
SphereVerdict judge_point(const IntegerCase<9>& c, const Request& request) {
  std::array<Int, 9> x;
  for (std::size_t i = 0; i < 9; ++i) x[i] = scaled_integer<Int>(c.d[i], c.e_min);
  const IVec<Int> u{x[3], x[4], x[5]};
  const IVec<Int> f{x[0] - x[6], x[1] - x[7], x[2] - x[8]};
  SphereVerdict v = fresh<SphereVerdict>();
  v.filter_decided = false;
  const Int k = dot(f, f);
  if (k.is_zero()) {
    v.decision = Decision::hit;
    if (request.t_double) v.t_double = 0;
    if (request.t_float) v.t_float = 0;
    return v;
  }
  const Int h = dot(u, f);
  if (h.sign() >= 0) {
    v.margin_bucket = 0;
    v.margin = -1;
    return v;
  }
  const IVec<Int> w{f.y * u.z - f.z * u.y, f.z * u.x - f.x * u.z, f.x * u.y - f.y * u.x};
  const Int ww = dot(w, w), a = dot(u, u);
  if (ww.is_zero()) {
    v.decision = Decision::hit;
    v.root = 1;
    const Int minus_h = -h;  // > 0
    if (request.t_double) v.t_double = round_quotient<double>(false, minus_h, a);
    if (request.t_float) v.t_float = round_quotient<float>(false, minus_h, a);
    return v;
  }
  const Int ak = a * k;
  v.margin_bucket = static_cast<int>(floor_log2(ww, ak));
  v.margin = -round_quotient<double>(false, ww, ak);
  return v;
}

}  // namespace

SphereVerdict judge_bsphere(const geom::Ray<double>& ray, const geom::Sphere<double>& ball,
                            const Request& request) {
  if (!geom::all_finite(ray.origin) || !geom::all_finite(ray.direction) ||
      !geom::all_finite(ball.centre) || !std::isfinite(ball.radius))
    throw std::invalid_argument("rayrobust::oracle::mp::judge_bsphere: non-finite input");
  const auto& u = ray.direction;
  if (ball.radius != 0 || (u.x == 0 && u.y == 0 && u.z == 0))
    return ball_of(judge_sphere(ray, ball, request));
  const IntegerCase<9> c =
      integer_case(std::array<double, 9>{ray.origin.x, ray.origin.y, ray.origin.z, u.x, u.y, u.z,
                                         ball.centre.x, ball.centre.y, ball.centre.z});
  // Every integer is below 2^B: f below 2^(B+1), a, h, k below 2^(2B+4), w's components
  // below 2^(2B+3) and ww, a k below 2^(4B+10); floor_log2 and round_quotient shift them by
  // at most the width of the other (and 64 bits): 8B + 100 bits bound every intermediate.
  return 8 * c.bits + 100 <= static_cast<long>(fixed_bits) - 8 ? judge_point<FixedInt>(c, request)
                                                               : judge_point<BigInt>(c, request);
}

}  // namespace rayrobust::oracle::mp
