// The two plane oracles, written independently (CGAL interval filter + GMP + MPFR;
// Boost.Multiprecision alone), agree on every decision, boundary kind, margin bucket,
// correctly rounded t (bit for bit, signed zeros included) and exact t*, for ray and
// line semantics, on adversarial cases: the verifier's own generators (every class,
// both families) nudged by ULP steps; exact constructions (short dyadic coordinates,
// directions exactly parallel to the plane then leaning 2^-k out of it, origins exactly
// in the plane and 2^-k off it); extreme magnitudes (log-uniform over 2^-500..2^500);
// raw finite bit patterns. The primary runs twice: through its filter and exactly.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <string>

#include "oracle/plane_oracle.hpp"
#include "oracle/plane_oracle_mp.hpp"
#include "rayrobust/verify/families/plane.hpp"
#include "tests/oracle/agreement.hpp"
#include "tests/support/test_support.hpp"

namespace {

using namespace rayrobust::oracle::test;  // tests/oracle/agreement.hpp

using Case = RayCase<rg::Plane<double>>;

void expect_agreement(const Case& k) {
  for (const auto semantics : {ro::PlaneSemantics::ray, ro::PlaneSemantics::line}) {
    // A plane oracle with this semantics, called as agreement_check calls an oracle.
    const auto with_semantics = [semantics](auto judge) {
      return [=](const auto& r, const auto& s, const ro::Request& q) {
        return judge(r, s, semantics, q);
      };
    };
    // The core fields and the exact t; the filtered path leaves t* empty.
    const auto v = agreement_check<rv::RayPlaneSpec>(
        with_semantics(ro::judge_plane), with_semantics(ro::mp::judge_plane), members(),
        members(&ro::PlaneVerdict::t_exact))(k.ray, k.shape);
    RC_ASSERT(v.filtered.t_exact.empty());
    RC_TAG(semantics == ro::PlaneSemantics::ray ? "ray" : "line");
  }
}

// A short dyadic: few mantissa bits, so sums of products stay exact in double.
double short_dyadic() { return static_cast<double>(uniform(-64, 65)) / 16; }
V short_vector() { return {short_dyadic(), short_dyadic(), short_dyadic()}; }

double step(double x, int k) {
  for (; k > 0; --k) x = std::nextafter(x, std::numeric_limits<double>::infinity());
  for (; k < 0; ++k) x = std::nextafter(x, -std::numeric_limits<double>::infinity());
  return x;
}

// A generated campaign case (either family, any class, float or double), its
// coordinates moved by a few ULPs.
Case generated_case() {
  const auto family = *rc::gen::element(std::string("plane"), std::string("line"));
  const auto cls = rv::plane_classes[uniform<std::size_t>(0, std::size(rv::plane_classes))];
  const auto seed = uniform<std::uint64_t>(0, 1000), index = uniform<std::uint64_t>(0, 100000);
  Case k;
  if (*rc::gen::element(0, 1)) {
    const auto c = family == "line" ? rv::LinePlaneSpec::generate<float>(seed, cls, index)
                                    : rv::RayPlaneSpec::generate<float>(seed, cls, index);
    const auto w = rg::convert<double>(c.ray);
    k = {w, rg::convert<double>(c.plane)};
  } else {
    const auto c = family == "line" ? rv::LinePlaneSpec::generate<double>(seed, cls, index)
                                    : rv::RayPlaneSpec::generate<double>(seed, cls, index);
    k = {c.ray, c.plane};
  }
  if (*rc::gen::element(0, 1, 2) == 0) {
    for (int i = 0; i < 3; ++i) k.ray.direction[i] = step(k.ray.direction[i], uniform(-2, 3));
    k.shape.offset = step(k.shape.offset, uniform(-2, 3));
  }
  return k;
}

// Exact constructions: u = n x w exactly parallel (short dyadics), leaning 2^-k along
// n or not; the origin in the plane (d = p.n exactly), or 2^-k off it.
Case exact_case() {
  Case k;
  k.shape.normal = short_vector();
  k.ray.origin = short_vector();
  k.ray.direction = cross(k.shape.normal, short_vector());
  if (*rc::gen::element(0, 1))
    k.ray.direction = k.ray.direction + with_random_sign(pow2(-uniform(0, 61))) * k.shape.normal;
  k.shape.offset = dot(k.ray.origin, k.shape.normal);
  if (*rc::gen::element(0, 1)) k.shape.offset += with_random_sign(pow2(-uniform(0, 61)));
  const double scale = pow2(*rc::gen::element(0, 0, 3, -3, 200, -200, 500, -500));
  k.ray.origin = scale * k.ray.origin;
  k.shape.offset *= scale;  // n unscaled: x.n = d scales with x
  return k;
}

double extreme() {
  if (uniform(0, 8) == 0) return 0.0;
  return with_random_sign(std::ldexp(
      1.0 + static_cast<double>(uniform<std::int64_t>(0, std::int64_t{1} << 52)) * pow2(-52),
      uniform(-500, 501)));
}
Case extreme_case() {
  return {{{extreme(), extreme(), extreme()}, {extreme(), extreme(), extreme()}},
          {{extreme(), extreme(), extreme()}, extreme()}};
}

Case raw_case() {
  Case k = raw_finite_case<rv::RayPlaneSpec>();
  if (*rc::gen::element(0, 1)) k.ray.direction[uniform(0, 3)] = 0;
  if (*rc::gen::element(0, 1, 2) == 0) k.shape.offset = 0;
  return k;
}

// The generators of the cases above, one test each.
const NamedGenerator<Case> generators[] = {{"GeneratedCases", generated_case},
                                           {"ExactParallelAndInPlane", exact_case},
                                           {"ExtremeMagnitudes", extreme_case},
                                           {"RawFiniteBitPatterns", raw_case}};

}  // namespace

RAYROBUST_AGREEMENT_ON_GENERATORS(PlaneOracleAgreement, Case, generators, expect_agreement);
