// The two sphere oracles, written independently (CGAL interval filter + GMP + MPFR;
// Boost.Multiprecision alone), agree on every decision, boundary kind, root, margin
// bucket, correctly rounded t and other root (bit for bit, signed zeros included) and
// exact X and Z, on adversarial cases: rays aimed at tangency (offset exactly r, and
// r (1 +- 2^-k) for k up to 60), origins exactly on the surface (lattice points of
// spheres) and one ulp off it, origins inside, spheres far away (1e1..1e15), extreme
// magnitudes (log-uniform over 2^-500..2^500) and raw finite bit patterns. The primary
// runs twice: through its filter (default request) and exactly (exact strings).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include "oracle/sphere_oracle.hpp"
#include "oracle/sphere_oracle_mp.hpp"
#include "rayrobust/verify/families/sphere.hpp"
#include "tests/oracle/agreement.hpp"
#include "tests/support/test_support.hpp"

namespace {

using namespace rayrobust::oracle::test;  // tests/oracle/agreement.hpp

using Case = RayCase<rg::Sphere<double>>;

// The core fields, the root, and the exact X and Z, which the filtered path leaves empty.
void expect_agreement(const Case& k) {
  const auto v = agreement_check<rv::SphereSpec>(
      ro::judge_sphere, ro::mp::judge_sphere, members(&ro::SphereVerdict::root),
      members(&ro::SphereVerdict::x_exact, &ro::SphereVerdict::z_exact))(k.ray, k.shape);
  RC_ASSERT(v.filtered.x_exact.empty() && v.filtered.z_exact.empty());
  if (v.independent.root) RC_TAG("root" + std::to_string(v.independent.root));
}

// ---- generators ----------------------------------------------------------------------

// A double m 2^e with a random mantissa of up to `bits` bits, e in [lo, hi].
double dyadic(int bits, int lo, int hi) {
  const auto m = uniform<std::int64_t>(1, std::int64_t{1} << bits);
  return std::ldexp(static_cast<double>(m), uniform(lo, hi + 1) - bits);
}

// Unit-ish magnitudes: small exact grids (exact sums stay exact) and full mantissas.
double unitish() {
  switch (uniform(0, 3)) {
    case 0: return *rc::gen::element(1.0, 0.5, 0.75, 2.0, 3.0, 5.0, 0.375);
    case 1: return dyadic(8, -1, 2);
    default: return dyadic(53, -1, 2);
  }
}

double small_coordinate() {
  switch (uniform(0, 3)) {
    case 0: return 0.0;
    case 1: return static_cast<double>(uniform(-8, 9)) / 4;
    default: return with_random_sign(dyadic(53, -4, 4));
  }
}

V small_vector() { return {small_coordinate(), small_coordinate(), small_coordinate()}; }

// Assign (x, y, z) given along the axes (i, j, l), a permutation of (0, 1, 2).
V along(const std::array<int, 3>& axes, double x, double y, double z) {
  V v;
  v[axes[0]] = x;
  v[axes[1]] = y;
  v[axes[2]] = z;
  return v;
}

std::array<int, 3> random_axes() {
  return *rc::gen::element(std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 1},
                           std::array<int, 3>{1, 0, 2}, std::array<int, 3>{1, 2, 0},
                           std::array<int, 3>{2, 0, 1}, std::array<int, 3>{2, 1, 0});
}

// r (1 + sign 2^-k), rounded to the nearest double (exact while k is small).
double perturbed(double r, int sign, int k) { return sign == 0 ? r : r * (1 + sign * pow2(-k)); }

// Rays aimed at tangency: the line at distance exactly r from the centre, or
// r (1 +- 2^-k), along an axis or along a Pythagorean direction; starting before or
// after the tangent point (tangent behind), u of any length.
Case tangency_case() {
  Case k;
  k.shape.radius = unitish();
  const int sign = *rc::gen::element(-1, 0, 0, 1);
  const int bits = uniform(1, 61);
  const double L = with_random_sign(*rc::gen::element(1.0, 2.0, 0.5, 3.0, 1e3, 1.0 + pow2(-30)));
  const auto axes = random_axes();
  k.shape.centre = *rc::gen::element(0, 1) ? V{0, 0, 0} : small_vector();
  const double scale_u = *rc::gen::element(1.0, 2.0, 0.25, 3.0, pow2(40), pow2(-40), 0.1);
  switch (uniform(0, 3)) {
    case 0: {  // along an axis, offset along another
      const V offset = along(axes, 0, perturbed(k.shape.radius, sign, bits), 0);
      const V dir = along(axes, 1, 0, 0);
      k.ray.direction = scale_u * dir;
      k.ray.origin = k.shape.centre + (offset - L * dir);
      break;
    }
    case 1: {  // offset in two axes: |offset|^2 = r^2 (1 - 2^-i)^2 + r^2 4^-j
      const int i = uniform(1, 54), j = uniform(1, 61);
      const double x =
          *rc::gen::element(0, 1) ? k.shape.radius : k.shape.radius - k.shape.radius * pow2(-i);
      const V offset = along(axes, 0, x, k.shape.radius * pow2(-j));
      const V dir = along(axes, 0, 0, 1);
      k.ray.direction = scale_u * dir;
      k.ray.origin = k.shape.centre + (offset - L * dir);
      break;
    }
    default: {  // Pythagorean: u = (a, b) in a plane, offset (-b, a) m with r = c m
      const auto t =
          *rc::gen::element(std::array<double, 3>{3, 4, 5}, std::array<double, 3>{5, 12, 13},
                            std::array<double, 3>{8, 15, 17}, std::array<double, 3>{20, 21, 29});
      const double m = *rc::gen::element(1.0, 0.5, 3.0, 0.375, 1.0 / 1024);
      k.shape.radius = t[2] * m;
      const double s = sign == 0 ? 1 : 1 + sign * pow2(-bits);
      const V offset = along(axes, -t[1] * m * s, t[0] * m * s, 0);
      const V dir = along(axes, t[0], t[1], 0);
      k.ray.direction = scale_u * dir;
      k.ray.origin = k.shape.centre + (offset - L * dir);
      break;
    }
  }
  if (uniform(0, 4) == 0) k.ray.direction = -k.ray.direction;  // away from the sphere
  return k;
}

// Origins exactly on the surface: lattice points of integer spheres, scaled by a power
// of two, any direction (radial, along the tangent plane, random); sometimes one ulp off.
Case surface_case() {
  Case k;
  const auto t =
      *rc::gen::element(std::array<double, 4>{3, 4, 0, 5}, std::array<double, 4>{1, 2, 2, 3},
                        std::array<double, 4>{2, 3, 6, 7}, std::array<double, 4>{1, 4, 8, 9},
                        std::array<double, 4>{4, 4, 7, 9}, std::array<double, 4>{2, 6, 9, 11},
                        std::array<double, 4>{0, 0, 1, 1});
  const auto axes = random_axes();
  const double m = pow2(*rc::gen::element(0, 0, -1, 3, -30, 200, -200, 500, -500));
  V v = along(axes, with_random_sign(t[0]) * m, with_random_sign(t[1]) * m,
              with_random_sign(t[2]) * m);
  k.shape.radius = t[3] * m;
  k.shape.centre =
      *rc::gen::element(0, 1) ? V{0, 0, 0} : m * V{*rc::gen::element(0.0, 1.0, -2.0, 0.5), 0, 3};
  k.ray.origin = k.shape.centre + v;
  switch (uniform(0, 4)) {
    case 0: k.ray.direction = with_random_sign(1.0) * v; break;  // radial, in or out
    case 1: k.ray.direction = V{-v.y, v.x, 0}; break;            // h = 0 if v.z == 0
    case 2: k.ray.direction = cross(v, V{1, 2, 3}); break;       // in the tangent plane
    default: k.ray.direction = small_vector(); break;
  }
  if (uniform(0, 3) == 0) {  // one ulp in or out, in one coordinate
    const int i = uniform(0, 3);
    k.ray.origin[i] = std::nextafter(
        k.ray.origin[i], with_random_sign(1.0) * std::numeric_limits<double>::infinity());
  }
  return k;
}

// Origins inside (or on) the sphere: centre plus a fraction of r per coordinate.
Case inside_case() {
  Case k;
  k.shape.radius = unitish();
  k.shape.centre = *rc::gen::element(0, 1) ? V{0, 0, 0} : small_vector();
  const auto frac = rc::gen::map(rc::gen::resize(rc::kNominalSize, rc::gen::inRange(-4, 5)),
                                 [](int x) { return x / 8.0; });
  V off{*frac, *frac, *frac};
  if (*rc::gen::element(0, 1))
    off = V{with_random_sign(dyadic(53, -3, -1)), with_random_sign(dyadic(53, -3, -1)),
            with_random_sign(dyadic(53, -3, -1))};
  k.ray.origin = k.shape.centre + k.shape.radius * off;
  k.ray.direction = small_vector();
  if (*rc::gen::element(0, 1))
    k.ray.direction = (k.shape.centre - k.ray.origin) + k.shape.radius * V{*frac, *frac, *frac};
  return k;
}

// Spheres far away, 1e1..1e15, aimed at (and near tangency of) from near the origin.
Case far_case() {
  Case k;
  const double dist = std::pow(10.0, uniform(1, 16));
  const auto axes = random_axes();
  k.shape.radius = *rc::gen::element(1.0, 0.5, unitish(), dist * 1e-3, dist * 0.5);
  switch (uniform(0, 3)) {
    case 0: {  // on an axis, exact tangency or r (1 +- 2^-k) offsets
      k.shape.centre = along(axes, dist, 0, 0);
      const int sign = *rc::gen::element(-1, 0, 1);
      k.ray.origin = along(axes, 0, perturbed(k.shape.radius, sign, uniform(1, 61)), 0);
      k.ray.direction =
          along(axes, with_random_sign(1.0) * *rc::gen::element(1.0, 3.0, 1e-10), 0, 0);
      break;
    }
    case 1: {  // aimed from near the origin at a point about r from the centre
      k.shape.centre = dist * V{with_random_sign(unitish()), with_random_sign(unitish()),
                                with_random_sign(unitish())};
      k.ray.origin = small_vector();
      const auto frac = rc::gen::map(rc::gen::resize(rc::kNominalSize, rc::gen::inRange(-8, 9)),
                                     [](int x) { return x / 8.0; });
      k.ray.direction = (k.shape.centre + k.shape.radius * V{*frac, *frac, *frac}) - k.ray.origin;
      break;
    }
    default: {  // random direction
      k.shape.centre = dist * V{with_random_sign(unitish()), with_random_sign(unitish()),
                                with_random_sign(unitish())};
      k.ray.origin = small_vector();
      k.ray.direction = small_vector();
      break;
    }
  }
  return k;
}

// Log-uniform magnitudes over 2^-500..2^500: independent coordinates, or a unit-ish
// case of another class scaled exactly by 2^s (u by its own 2^t).
double extreme() {
  if (uniform(0, 8) == 0) return 0.0;
  return with_random_sign(std::ldexp(dyadic(53, 0, 0), uniform(-500, 501)));
}

Case extreme_case() {
  Case k;
  if (*rc::gen::element(0, 1)) {
    k.ray.origin = {extreme(), extreme(), extreme()};
    k.ray.direction = {extreme(), extreme(), extreme()};
    k.shape.centre = {extreme(), extreme(), extreme()};
    k.shape.radius = extreme();
    if (*rc::gen::element(0, 1))
      k.shape.centre = k.ray.origin + V{extreme(), extreme(), extreme()};  // mixed scales
    return k;
  }
  k = *rc::gen::element(0, 1, 2) == 0 ? tangency_case()
                                      : (*rc::gen::element(0, 1) ? surface_case() : inside_case());
  const int s = uniform(-500, 501), t = uniform(-500, 501);
  auto sc = [](const V& v, int e) {
    return V{std::ldexp(v.x, e), std::ldexp(v.y, e), std::ldexp(v.z, e)};
  };
  k.ray.origin = sc(k.ray.origin, s);
  k.shape.centre = sc(k.shape.centre, s);
  k.shape.radius = std::ldexp(k.shape.radius, s);
  k.ray.direction = sc(k.ray.direction, t);
  return k;
}

Case raw_case() {
  Case k = raw_finite_case<rv::SphereSpec>();
  switch (uniform(0, 4)) {
    case 0: k.shape.centre = k.ray.origin; break;  // origin at the centre: inside
    case 1:
      k.shape.radius = std::abs(k.ray.origin.x - k.shape.centre.x);
      break;  // the origin near the surface
    default: break;
  }
  return k;
}

// The generators of the cases above, one test each.
const NamedGenerator<Case> generators[] = {
    {"AimedAtTangency", tangency_case},  {"OriginOnTheSurface", surface_case},
    {"OriginInside", inside_case},       {"FarSpheres", far_case},
    {"ExtremeMagnitudes", extreme_case}, {"RawFiniteBitPatterns", raw_case}};

}  // namespace

RAYROBUST_AGREEMENT_ON_GENERATORS(SphereOracleAgreement, Case, generators, expect_agreement);
