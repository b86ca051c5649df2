// Generators of ray-sphere cases, built in double and rounded once to the scalar
// (the oracle judges the rounded case). `grazing` and `inside_origin` draw half their
// cases from an exact stratum (dyadic radii, Pythagorean lattice points on the
// sphere, axis rays) so that exact tangents and origins exactly on the surface
// occur, and margins far below the scalar's rounding on the outer side.
#include <cmath>
#include <stdexcept>
#include <string>

#include "rayrobust/verify/adversarial.hpp"
#include "rayrobust/verify/sample/sample.hpp"
#include "rayrobust/verify/families/sphere.hpp"
#include "rayrobust/verify/strata.hpp"

namespace rayrobust::verify {
namespace {

using geom::Vec3;
using V = Vec3<double>;
using Blueprint = SphereCase<double>;
using sample::in_cube;
using sample::perpendicular;
using sample::speed;
using sample::unit_vector;

// Exact symmetries (axis permutation and sign flips) of the whole case.
void symmetry(CounterRng& rng, Blueprint& bp) {
  const auto map = sample::axis_symmetry(rng);
  bp.ray = {map(bp.ray.origin), map(bp.ray.direction)};
  bp.sphere.centre = map(bp.sphere.centre);
}

struct Placed {
  V centre;
  double radius;
};
Placed random_sphere(CounterRng& rng) {
  const double size = std::exp2(rng.uniform(-3, 3));
  return {(2 * size) * in_cube(rng), size * rng.uniform(0.25, 1)};
}

Blueprint generic(CounterRng& rng) {
  const auto [c, r] = random_sphere(rng);
  const V origin = c + (r * rng.uniform(2, 6)) * unit_vector(rng);
  const V aim = c + (1.3 * r) * in_cube(rng);
  V direction = speed(rng) * (aim - origin);
  if (rng.chance(0.1)) direction = -direction;
  return {{origin, direction}, {c, r}};
}

Blueprint grazing(CounterRng& rng) {
  const int k = static_cast<int>(rng.integer(0, 60));
  const double side = rng.sign();  // +1: just outside (miss side), -1: just inside (hit side)
  if (rng.chance(0.5)) {
    // Exact: radius 5 * 2^e, the axis ray through (3, 4 + side 2^-k) * 2^e (4^2 + 3^2 = 5^2),
    // or exactly tangent; rounding to float may snap to the exact tangent.
    const int e = static_cast<int>(rng.integer(-4, 4));
    const double scale = std::ldexp(1.0, e);
    const double y = rng.chance(0.1) ? 4.0 : 4.0 + side * std::ldexp(1.0, -k);
    Blueprint bp{{{3 * scale, y * scale, -20 * scale}, {0, 0, speed(rng)}}, {{0, 0, 0}, 5 * scale}};
    symmetry(rng, bp);
    return bp;
  }
  // General: the line's distance from the centre is r sqrt(1 - D) with D = -side 2^-k.
  const auto [c, r] = random_sphere(rng);
  const V u = unit_vector(rng);
  const double d = r * std::sqrt(1 + side * std::ldexp(1.0, -k));
  const V origin = c + d * perpendicular(rng, u) - (r * rng.uniform(2, 6)) * u;
  return {{origin, speed(rng) * u}, {c, r}};
}

Blueprint inside_origin(CounterRng& rng) {
  const double mode = rng.uniform();
  if (mode < 0.15) {
    // Exactly on the surface: (3, 4, 0) 2^e on the sphere of radius 5 2^e.
    const double scale = std::ldexp(1.0, static_cast<int>(rng.integer(-4, 4)));
    Blueprint bp{{{3 * scale, 4 * scale, 0}, speed(rng) * unit_vector(rng)},
                 {{0, 0, 0}, 5 * scale}};
    symmetry(rng, bp);
    return bp;
  }
  const auto [c, r] = random_sphere(rng);
  // Near the surface from inside (1 - 2^-k of the radius) or anywhere inside.
  const double rho = mode < 0.6 ? 1 - std::ldexp(1.0, -static_cast<int>(rng.integer(1, 60)))
                                : rng.uniform(0, 1);
  return {{c + (r * rho) * unit_vector(rng), speed(rng) * unit_vector(rng)}, {c, r}};
}

Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  const auto [c, r] = random_sphere(rng);
  const double distance = std::pow(10.0, far_origin_decade(index)) * r;
  const V origin = c + distance * unit_vector(rng);
  const V aim = c + (1.2 * r) * in_cube(rng);
  return {{origin, speed(rng) * (aim - origin)}, {c, r}};
}

template <class T>
Blueprint extreme_scale(CounterRng& rng) {
  Blueprint bp = generic(rng);
  // Mostly 2^-60 .. 2^60; one case in ten into the scalar's subnormal range.
  constexpr int subnormal_low = std::numeric_limits<T>::min_exponent - std::numeric_limits<T>::digits;
  const int e = rng.chance(0.1) ? static_cast<int>(rng.integer(subnormal_low + 4,
                                                               std::numeric_limits<T>::min_exponent))
                                : static_cast<int>(rng.integer(-60, 60));
  const auto scale = [&](const V& v) { return V{std::ldexp(v.x, e), std::ldexp(v.y, e), std::ldexp(v.z, e)}; };
  bp.ray = {scale(bp.ray.origin), scale(bp.ray.direction)};
  bp.sphere = {scale(bp.sphere.centre), std::ldexp(bp.sphere.radius, e)};
  return bp;
}

}  // namespace

template <fp::Scalar T>
SphereCase<T> generate_sphere_case(std::uint64_t seed, std::string_view cls, std::uint64_t index) {
  CounterRng rng(seed, "sphere", cls, index);
  Blueprint bp;
  if (cls == "generic") bp = generic(rng);
  else if (cls == "grazing") bp = grazing(rng);
  else if (cls == "inside_origin") bp = inside_origin(rng);
  else if (cls == "far_origin") bp = far_origin(rng, index);
  else if (cls == "extreme_scale") bp = extreme_scale<T>(rng);
  else throw std::invalid_argument("unknown sphere class: " + std::string(cls));
  return {geom::convert<T>(bp.ray), geom::convert<T>(bp.sphere)};
}

template SphereCase<float> generate_sphere_case<float>(std::uint64_t, std::string_view, std::uint64_t);
template SphereCase<double> generate_sphere_case<double>(std::uint64_t, std::string_view, std::uint64_t);

}  // namespace rayrobust::verify
