// Generators of ray-ball cases. Every class but `degenerate` is the sphere family's
// (sphere_generators.cpp), bit for bit: its strata already put rays on the ball's
// boundaries (exact tangents from Pythagorean strata, origins exactly on the surface,
// inside it by 2^-60 .. 2^-1 of the radius), and the same cases judged as a surface and as
// a ball can be read side by side. Its grid class is exact for the bsphere kernels too:
// the kernels form f = p - c, f.f, r^2, f.u, u.u (lattice values, at most degree two),
// f.f - r^2, (f.u)^2 and u.u (f.f - r^2) (degree four, which the sphere's grid frame
// allows for), f x u and its square (degree four), and projected's f.u / u.u, a division
// by a power of two (u.u is 1 or 2 times a power of four) then one product and a
// difference of dyadics of a few bits; the robust form's bounds only widen tests whose
// margins there are of order one.
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "rayrobust/verify/families/bsphere.hpp"
#include "rayrobust/verify/families/sphere.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::V;
using Blueprint = BsphereCase<double>;

// degenerate: the ball of radius zero (+0, or -0 one time in eight) at a lattice point c,
// and a direction u of integer components below 2^m (m drawn up to 10 in float, 24 in
// double) so that p = c -+ t1 u (t1 = 1 .. 8) is exact in the scalar while f.f, (f.u)^2 and
// u.u f.f round: a ray exactly through the point (40%), along its line with the point
// behind (15%), the first moved off the line by 2^-k |f| (k = 0 .. 60; 30%), a generic ray
// aimed near the point from a few sizes away (10%), or from the point itself (5%); all
// scaled by 2^e, e = -4 .. 4, exactly. Draws: the radius's sign chance, the mode, m, u's
// three components, c, t1, then the mode's own (k and a perpendicular; a unit vector, a
// speed, an aim and a towards_or_away chance; a unit vector and a speed), then e.
template <fp::Scalar T>
Blueprint degenerate(CounterRng& rng) {
  constexpr int widest = std::is_same_v<T, float> ? 10 : 24;
  const double radius = rng.chance(0.125) ? -0.0 : 0.0;
  const double mode = rng.uniform();
  const double span = std::ldexp(1.0, static_cast<int>(rng.integer(1, widest)));
  V u{std::round(rng.uniform(-span, span)), 0, 0};
  u.y = std::round(rng.uniform(-span, span));
  u.z = std::round(rng.uniform(-span, span));
  if (u == V{0, 0, 0}) u = {1, 0, 0};
  const V c = sample::lattice_point(rng, 16);
  const double t1 = double(rng.integer(1, 8));
  geom::Ray<double> ray{c - t1 * u, u};
  if (mode < 0.4) {
    // exactly through the point
  } else if (mode < 0.55) {
    ray.origin = c + t1 * u;
  } else if (mode < 0.85) {
    const int k = static_cast<int>(rng.integer(0, 60));
    const double length = t1 * std::sqrt(dot(u, u));
    const V side = sample::perpendicular(rng, (1.0 / std::sqrt(dot(u, u))) * u);
    ray.origin = ray.origin + (std::ldexp(length, -k)) * side;
  } else if (mode < 0.95) {
    const double size = std::sqrt(dot(u, u));
    const V origin = c + (size * rng.uniform(2, 6)) * sample::unit_vector(rng);
    ray = sample::towards_or_away(rng, origin, c + (0.3 * size) * sample::in_cube(rng));
  } else {
    ray = {c, sample::speed(rng) * sample::unit_vector(rng)};
  }
  Blueprint bp{ray, {c, radius}};
  sample::scale_lengths<BsphereSpec>(bp, static_cast<int>(rng.integer(-4, 4)));
  return bp;
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 1> own_generators{{
    {"degenerate", sample::any_index<degenerate<T>>},
}};

}  // namespace

template <fp::Scalar T>
BsphereSpec::Case<T> BsphereSpec::generate(std::uint64_t seed, std::string_view cls,
                                           std::uint64_t index) {
  if (std::ranges::find(bsphere_classes, cls) == std::end(bsphere_classes))
    throw std::invalid_argument("unknown bsphere class: " + std::string(cls));
  if (cls == own_generators<T>[0].name)
    return sample::generate_case<BsphereSpec, T>(own_generators<T>, "bsphere", seed, cls, index);
  const auto c = SphereSpec::generate<T>(seed, cls, index);
  return {c.ray, c.sphere};
}
RAYROBUST_GENERATE_INSTANCES(BsphereSpec);

}  // namespace rayrobust::verify
