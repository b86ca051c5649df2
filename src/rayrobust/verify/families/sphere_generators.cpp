// Generators of ray-sphere cases, built in double and rounded once to the scalar
// (the oracle judges the rounded case). `grazing` and `inside_origin` draw half their
// cases from an exact stratum (dyadic radii, Pythagorean lattice points on the
// sphere, axis rays) so that exact tangents and origins exactly on the surface
// occur, and margins far below the scalar's rounding on the outer side.
#include <array>
#include <cmath>

#include "rayrobust/verify/families/sphere.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::V;
using Blueprint = SphereCase<double>;
using sample::in_cube;
using sample::perpendicular;
using sample::speed;
using sample::unit_vector;

// Exact symmetries (axis permutation and sign flips) of the whole case.
void symmetry(CounterRng& rng, Blueprint& bp) {
  const auto map = sample::axis_symmetry(rng);
  bp.ray = map(bp.ray);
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
  return {sample::towards_or_away(rng, origin, aim), {c, r}};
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
  const double rho =
      mode < 0.6 ? 1 - std::ldexp(1.0, -static_cast<int>(rng.integer(1, 60))) : rng.uniform(0, 1);
  return {{c + (r * rho) * unit_vector(rng), speed(rng) * unit_vector(rng)}, {c, r}};
}

Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  const auto [c, r] = random_sphere(rng);
  const V origin = sample::far_origin_point(rng, c, r, index);
  const V aim = c + (1.2 * r) * in_cube(rng);
  return {sample::towards(rng, origin, aim), {c, r}};
}

// grid (sample/grid.hpp): a lattice sphere and a ray along an axis or a face diagonal
// (u . u = 1 or 2), through a lattice point c + v of the sphere (v a Pythagorean quadruple,
// |v| = r), tangent there (u . v = 0), or through c + 2v perpendicular to v (a miss).
// Exactness: the roots are t1 and t1 - 2 (u . v) / (u . u), dyadic; the discriminants are
// squares of dyadics (b^2 - 4ac = (a (t2 - t1))^2, Buss's half chord (u . v) / (u . u)),
// and every division is by u . u, 2 (u . u) or a root's numerator: each kernel's
// arithmetic is exact. t1 in [-3, 3] puts the origin ahead of, inside, on or beyond it.
template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  static constexpr std::array<std::array<double, 4>, 10> quadruples{{{0, 0, 1, 1},
                                                                     {0, 3, 4, 5},
                                                                     {1, 2, 2, 3},
                                                                     {2, 3, 6, 7},
                                                                     {1, 4, 8, 9},
                                                                     {4, 4, 7, 9},
                                                                     {2, 6, 9, 11},
                                                                     {0, 5, 12, 13},
                                                                     {3, 4, 12, 13},
                                                                     {2, 10, 11, 15}}};
  const V c = sample::lattice_point(rng, 4);
  const auto kind = rng.integer(0, 3);  // 0, 1: through a point of the sphere; 2 tangent; 3 miss
  V u{1, 0, 0}, v{0, 0, 1};
  double r = 1;
  for (int tries = 0; tries < 64; ++tries) {
    const auto& q = quadruples[std::size_t(rng.integer(0, quadruples.size() - 1))];
    const auto map = sample::axis_symmetry(rng);
    const V vv = map(V{q[0], q[1], q[2]});
    const V uu = rng.chance(0.5) ? map(V{0, 0, 1}) : sample::axis_symmetry(rng)(V{1, 1, 0});
    if ((kind >= 2) != (dot(uu, vv) == 0)) continue;
    u = uu, v = vv, r = q[3];
    break;
  }
  const V on = c + (kind == 3 ? 2.0 : 1.0) * v;
  const double t1 = double(rng.integer(-3, 3));
  const auto frame = sample::grid_frame<T>(rng, true, 4);
  Blueprint bp{frame.ray({on - t1 * u, u}), {frame.point(c), frame.length(r)}};
  return bp;
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 7> class_generators{{
    {"generic", sample::any_index<generic>},
    {"grazing", sample::any_index<grazing>},
    {"inside_origin", sample::any_index<inside_origin>},
    {"far_origin", far_origin},
    {"extreme_scale", sample::any_index<sample::uniformly_scaled<SphereSpec, T, generic>>},
    {"near_overflow", sample::any_index<sample::scaled_near_overflow<SphereSpec, T, generic>>},
    {"grid", sample::any_index<grid<T>>},
}};

}  // namespace

RAYROBUST_PRIMITIVE_GENERATE(SphereSpec, "sphere");

}  // namespace rayrobust::verify
