// The primary ray-ball oracle (contract: oracle/bsphere_verdict.hpp): the primary sphere
// oracle (oracle/sphere_oracle.cpp) read for the closed ball, and the zero radius, which
// the sphere contract leaves degenerate, decided here on CGAL::Interval_nt first and on
// GMP rationals where the intervals cannot tell (oracle/filter.hpp).
#include <CGAL/Interval_nt.h>
#include <gmpxx.h>

#include <cmath>
#include <optional>

#include "oracle/bsphere_verdict.hpp"
#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"
#include "oracle/sphere_oracle.hpp"

namespace rayrobust::oracle {
namespace {

using filter::Interval;

// The point c (a zero radius), over N: false where N cannot settle the decision, the
// bucket or the rounding of t (intervals); rationals settle everything.
template <class N>
bool judge_point(const geom::Ray<double>& ray, const geom::Vec3<double>& c, const Request& request,
                 SphereVerdict& v) {
  const auto u = filter::lift<N>(ray.direction);
  const auto f = filter::input_difference(filter::lift<N>(ray.origin), filter::lift<N>(c));
  const N k = dot(f, f);
  const auto sk = filter::sign_of(k);
  if (!sk) return false;
  if (*sk == 0) {  // the origin is the point
    v.decision = Decision::hit;
    if (request.t_double) v.t_double = 0;
    if (request.t_float) v.t_float = 0;
    return true;
  }
  const N h = dot(u, f);
  const auto sh = filter::sign_of(h);
  if (!sh) return false;
  if (*sh >= 0) {  // not ahead
    v.margin_bucket = 0;
    v.margin = -1;
    return true;
  }
  const auto fu = cross(f, u);
  const N w = dot(fu, fu);
  const auto sw = filter::sign_of(w);
  if (!sw) return false;
  if (*sw == 0) {  // through the point at t = -h / a: exact only (w's interval holds 0)
    if constexpr (std::is_same_v<N, mpq_class>) {
      const mpq_class t = -h / dot(u, u);
      v.decision = Decision::hit;
      v.root = 1;
      if (request.t_double) v.t_double = round_to_double(t);
      if (request.t_float) v.t_float = round_to_float(t);
      return true;
    }
    return false;
  }
  const N ak = dot(u, u) * k;
  const auto bucket = filter::bucket_of(w, ak);
  if (!bucket) return false;
  v.margin_bucket = *bucket;
  v.margin = -filter::approx(w, ak);
  return true;
}

}  // namespace

SphereVerdict judge_bsphere(const geom::Ray<double>& ray, const geom::Sphere<double>& ball,
                            const Request& request) {
  const auto& u = ray.direction;
  if (ball.radius != 0 || (u.x == 0 && u.y == 0 && u.z == 0))
    return ball_of(judge_sphere(ray, ball, request));
  const auto on_intervals = [&](SphereVerdict& v) -> std::optional<Stage> {
    CGAL::Protect_FPU_rounding<true> protect;
    if (!judge_point<Interval>(ray, ball.centre, request, v)) return std::nullopt;
    return Stage::interval;
  };
  const auto no_ring = [](SphereVerdict&) -> std::optional<Stage> { return std::nullopt; };
  const auto exactly = [&](SphereVerdict& v) {
    judge_point<mpq_class>(ray, ball.centre, request, v);
  };
  return filter::filtered<SphereVerdict>(request, on_intervals, no_ring, exactly);
}

}  // namespace rayrobust::oracle
