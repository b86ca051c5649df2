// Generators of ray-cylinder cases, built in double and rounded once to the scalar (the
// oracle judges the rounded case). `grazing`, `parallel_plane`, `near_edge` and
// `inside_origin` draw half their cases from an exact stratum: the axis-aligned
// cylinder of radius 5 2^e and height 8 2^e, rays along coordinate axes, rim points
// (3, 4) 2^e, origins on lattice points of the surface, under exact symmetries (axis
// permutations and sign flips), so that exact tangents, rays in a cap's plane, rays
// through the rim and origins on the surface occur.
#include <array>
#include <cmath>

#include "rayrobust/verify/adversarial.hpp"
#include "rayrobust/verify/families/cylinder.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::V;
using Blueprint = CylinderCase<double>;
using sample::in_cube;
using sample::perpendicular;
using sample::speed;
using sample::unit_vector;

double p2(int k) { return std::ldexp(1.0, k); }

// Exact symmetries (axis permutation and sign flips) of the whole case.
void symmetry(CounterRng& rng, Blueprint& bp) {
  const auto map = sample::axis_symmetry(rng);
  bp.ray = map(bp.ray);
  bp.cylinder = {map(bp.cylinder.base), map(bp.cylinder.axis), bp.cylinder.radius};
}

// The exact frame: base 0, axis (0, 0, 8) 2^e, radius 5 2^e.
struct Frame {
  double scale;
  geom::Cylinder<double> cylinder() const { return {{0, 0, 0}, {0, 0, 8 * scale}, 5 * scale}; }
};
Frame frame(CounterRng& rng) { return {p2(static_cast<int>(rng.integer(-4, 4)))}; }

// A random cylinder, its unit axis and a perpendicular unit vector.
struct Placed {
  geom::Cylinder<double> cylinder;
  V axis_unit, across;
  double size;
  V centre() const { return cylinder.base + 0.5 * cylinder.axis; }
  V point(double axial, double radial, const V& dir) const {  // base + axial w + radial dir
    return cylinder.base + axial * cylinder.axis + radial * dir;
  }
};
Placed random_cylinder(CounterRng& rng) {
  const double size = std::exp2(rng.uniform(-3, 3));
  const V axis_unit = unit_vector(rng);
  const V axis = (size * rng.uniform(0.5, 2)) * axis_unit;
  const V base = (2 * size) * in_cube(rng) - 0.5 * axis;
  return {
      {base, axis, size * rng.uniform(0.25, 1)}, axis_unit, perpendicular(rng, axis_unit), size};
}

Blueprint generic(CounterRng& rng) {
  const Placed c = random_cylinder(rng);
  const V origin = c.centre() + (c.size * rng.uniform(2, 6)) * unit_vector(rng);
  const V aim = c.centre() + rng.uniform(-0.7, 0.7) * c.cylinder.axis +
                (1.3 * c.cylinder.radius) * in_cube(rng);
  return {sample::towards_or_away(rng, origin, aim), c.cylinder};
}

Blueprint grazing(CounterRng& rng) {
  const int k = static_cast<int>(rng.integer(0, 60));
  const double side = rng.sign();  // +1: outside (miss side), -1: inside (hit side)
  if (rng.chance(0.5)) {
    // Exact: the line x = 5 (1 + side 2^-k) 2^e in a plane tangent to the side (exactly
    // tangent one time in ten, or when 2^-k is below the double's resolution).
    const Frame fr = frame(rng);
    const double x = rng.chance(0.1) ? 5.0 : 5.0 + side * 5.0 * p2(-k);
    const double z = 8 * rng.uniform(0.1, 0.9);
    const double tilt = rng.chance(0.5) ? 0.0 : short_dyadic(rng, 3, -4);
    Blueprint bp{{{x * fr.scale, -20 * fr.scale, z * fr.scale}, {0, speed(rng), tilt}},
                 fr.cylinder()};
    symmetry(rng, bp);
    return bp;
  }
  // General: the line at distance r sqrt(1 + side 2^-k) from the axis (D = -side 2^-k),
  // its closest point to the axis between the caps.
  const Placed c = random_cylinder(rng);
  const V e2 = cross(c.axis_unit, c.across);
  const double d = c.cylinder.radius * std::sqrt(1 + side * p2(-k));
  const V closest = c.point(rng.uniform(0.2, 0.8), d, c.across);
  const double tilt = rng.uniform(-0.3, 0.3);
  const V direction = std::sqrt(1 - tilt * tilt) * e2 + tilt * c.axis_unit;
  return {{closest - (c.size * rng.uniform(2, 6)) * direction, speed(rng) * direction}, c.cylinder};
}

Blueprint parallel_plane(CounterRng& rng) {
  const int k = static_cast<int>(rng.integer(0, 60));
  if (rng.chance(0.5)) {
    // Exact: along y at height z0 (a cap plane, or 2^-k off it), rising by 0 or 2^-j.
    const Frame fr = frame(rng);
    const double cap = rng.chance(0.5) ? 0.0 : 8.0;
    const double mode = rng.uniform();
    const double z0 = mode < 0.4 ? cap : cap + rng.sign() * 8 * p2(-std::min(k, 50));
    const double dz = rng.chance(0.4) ? 0.0 : rng.sign() * p2(-k);
    const double x0 = 0.5 * static_cast<double>(rng.integer(-12, 12));
    Blueprint bp{{{x0 * fr.scale, -20 * fr.scale, z0 * fr.scale}, {0, speed(rng), dz}},
                 fr.cylinder()};
    symmetry(rng, bp);
    return bp;
  }
  // General: crossing a cap plane at angle asin(+-2^-k), near or in the disc.
  const Placed c = random_cylinder(rng);
  const double sine = rng.sign() * p2(-k);
  const V direction = std::sqrt(1 - sine * sine) * c.across + sine * c.axis_unit;
  const V crossing = c.point(rng.chance(0.5) ? 0.0 : 1.0, c.cylinder.radius * rng.uniform(0, 1.2),
                             perpendicular(rng, c.axis_unit));
  return {{crossing - (c.size * rng.uniform(2, 6)) * direction, speed(rng) * direction},
          c.cylinder};
}

Blueprint near_edge(CounterRng& rng) {
  const int k = static_cast<int>(rng.integer(1, 60));
  if (rng.chance(0.5)) {
    // Exact: through the rim point (3, 4, 0 or 8) 2^e from 2^j d, d a small integer
    // vector; then, half the time, the origin moved by 2^-k 2^e in one coordinate.
    const Frame fr = frame(rng);
    const V rim{3, 4, rng.chance(0.5) ? 0.0 : 8.0};
    V d{};
    while (d == V{}) {
      d = {static_cast<double>(rng.integer(-3, 3)), static_cast<double>(rng.integer(-3, 3)),
           static_cast<double>(rng.integer(-3, 3))};
    }
    V origin = rim - p2(static_cast<int>(rng.integer(0, 3))) * d;
    if (rng.chance(0.5))
      origin[static_cast<std::size_t>(rng.integer(0, 2))] += rng.sign() * p2(-std::min(k, 48));
    Blueprint bp{{fr.scale * origin, speed(rng) * d}, fr.cylinder()};
    symmetry(rng, bp);
    return bp;
  }
  // General: aimed at a rim point, the origin then moved by 2^-k sizes.
  const Placed c = random_cylinder(rng);
  const V rim =
      c.point(rng.chance(0.5) ? 0.0 : 1.0, c.cylinder.radius, perpendicular(rng, c.axis_unit));
  const V direction = unit_vector(rng);
  const V origin =
      rim - (c.size * rng.uniform(2, 6)) * direction + (c.size * p2(-k)) * unit_vector(rng);
  return {{origin, speed(rng) * direction}, c.cylinder};
}

Blueprint inside_origin(CounterRng& rng) {
  const double mode = rng.uniform();
  if (mode < 0.15) {
    // Exactly on the surface: (3, 4, z) on the side, or (x, y, 0 or 8) on a cap.
    const Frame fr = frame(rng);
    const V on = rng.chance(0.5)
                     ? V{3, 4, static_cast<double>(rng.integer(0, 8))}
                     : V{static_cast<double>(rng.integer(-3, 3)),
                         static_cast<double>(rng.integer(-3, 3)), rng.chance(0.5) ? 0.0 : 8.0};
    Blueprint bp{{fr.scale * on, speed(rng) * unit_vector(rng)}, fr.cylinder()};
    symmetry(rng, bp);
    return bp;
  }
  const Placed c = random_cylinder(rng);
  double axial = rng.uniform(0, 1), radial = rng.uniform(0, 1);
  if (mode < 0.6) {  // near the surface from inside: the side, or a cap
    const double near = 1 - p2(-static_cast<int>(rng.integer(1, 60)));
    if (rng.chance(0.5))
      radial = near;
    else
      axial = rng.chance(0.5) ? near : 1 - near;
  }
  const V origin = c.point(axial, c.cylinder.radius * radial, perpendicular(rng, c.axis_unit));
  return {{origin, speed(rng) * unit_vector(rng)}, c.cylinder};
}

Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  const Placed c = random_cylinder(rng);
  const V origin = sample::far_origin_point(rng, c.centre(), c.size, index);
  const V aim = c.centre() + rng.uniform(-0.6, 0.6) * c.cylinder.axis +
                (1.2 * c.cylinder.radius) * in_cube(rng);
  return {sample::towards(rng, origin, aim), c.cylinder};
}

// grid (sample/grid.hpp): a lattice cylinder along an axis (w = h e_k before the
// symmetry) with a radius from a Pythagorean pair, and a ray through a lattice point
// H = base + s w + v of its infinite side (|v| = r, v . w = 0; s from -1 to 2, so H lies on
// the finite side, its rim, or beyond a cap), tangent there one time in four (in a cap
// plane when H is on the rim and u . w = 0); or, one time in eight, a ray along the axis,
// half of them on the side surface. Exactness: the side's quadratic a t^2 + 2 b t + c has
// integer coefficients and the integer root t1, so its discriminant b^2 - a c is a perfect
// square and each side root (-b -+ s) / a is one division; each slab parameter is one
// division; all are exact small rationals correctly rounded, which never round together:
// decisions exact, t correctly rounded. In float the ranges are narrower, so that every
// integer the kernel forms fits 24 bits: |f_i| <= 16 (s h <= 4, |v_i| <= 4, |t1 u_i| <= 8),
// cross products with w at most 32 and 8, b <= 512, b^2 and a c <= 2^18 (double: halves of
// s, h to 4, r to 13, u to 3, b^2 within 2^30).
template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  constexpr bool narrow = std::is_same_v<T, float>;
  static constexpr std::array<std::array<double, 3>, 6> pairs{
      {{0, 1, 1}, {0, 2, 2}, {0, 3, 3}, {3, 4, 5}, {6, 8, 10}, {5, 12, 13}}};
  const V base = sample::lattice_point(rng, 4);
  const double h = double(rng.integer(1, narrow ? 2 : 4));
  const V w{0, 0, h};
  const auto& pr = pairs[std::size_t(rng.integer(0, narrow ? 3 : 5))];
  const double sx = rng.sign(), sy = rng.sign();
  const V v = rng.chance(0.5) ? V{sx * pr[0], sy * pr[1], 0} : V{sy * pr[1], sx * pr[0], 0};
  Blueprint bp;
  if (rng.chance(0.125)) {  // along the axis, inside, on or outside the side
    V o = base +
          V{double(rng.integer(-6, 6)), double(rng.integer(-6, 6)), double(rng.integer(-8, 8))};
    if (rng.chance(0.5)) o = base + v + V{0, 0, double(rng.integer(-8, 8))};  // on the side
    bp = {{o, V{0, 0, rng.sign() * double(rng.integer(1, 2))}}, {base, w, pr[2]}};
  } else {
    const double s = narrow ? double(rng.integer(-1, 2)) : 0.5 * double(rng.integer(-2, 4));
    const V on = base + s * w + v;
    V u = sample::lattice_point(rng, narrow ? 1 : 3);
    if (rng.chance(0.25)) u = V{-v.y, v.x, double(rng.integer(-1, 1))};  // tangent
    if (u.x == 0 && u.y == 0) u.x = 1;
    const double t1 = double(narrow ? rng.integer(-1, 2) : rng.integer(-2, 3));
    bp = {{on - t1 * u, u}, {base, w, pr[2]}};
  }
  const auto frame = sample::grid_frame<T>(rng, true, 8);
  bp.ray = frame.ray(bp.ray);
  bp.cylinder = {frame.point(bp.cylinder.base),
                 sample::ldexp(bp.cylinder.axis, frame.position_exponent),
                 frame.length(bp.cylinder.radius)};
  symmetry(rng, bp);
  return bp;
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 9> class_generators{{
    {"generic", sample::any_index<generic>},
    {"grazing", sample::any_index<grazing>},
    {"parallel_plane", sample::any_index<parallel_plane>},
    {"near_edge", sample::any_index<near_edge>},
    {"inside_origin", sample::any_index<inside_origin>},
    {"far_origin", far_origin},
    {"extreme_scale", sample::any_index<sample::uniformly_scaled<CylinderSpec, T, generic>>},
    {"near_overflow", sample::any_index<sample::scaled_near_overflow<CylinderSpec, T, generic>>},
    {"grid", sample::any_index<grid<T>>},
}};

}  // namespace

RAYROBUST_PRIMITIVE_GENERATE(CylinderSpec, "cylinder");

}  // namespace rayrobust::verify
