// Geometric sampling for the case generators: random directions, frames, axis
// symmetries and knife-edge offsets, written once for every family and the secondary
// rays. All in double (the generators build cases in double and round once).
//
// The contract every function keeps: its draws from the CounterRng are part of the
// campaign's definition (case i is a pure function of seed, family, class and i), so
// each function documents the draws it makes, in order, and must never change them; a
// change renumbers every case of every generator that calls it. Where the copies these
// replace differed (the hemisphere's tries), the difference is a parameter.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/vec3.hpp"
#include "rayrobust/verify/counter_rng.hpp"

namespace rayrobust::verify::sample {

using V = geom::Vec3<double>;

// A point uniform in the cube [-1, 1)^3. Draws: x, y, z.
inline V in_cube(CounterRng& rng) {
  return {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
}

// A unit vector, uniform on the sphere: a point of the cube rejected unless it lies in
// the unit ball and away from the centre (so normalising it is accurate). Draws: one
// in_cube per try, at most 64 tries (each is accepted with probability pi / 6 ~ 0.52,
// so the fallback (0, 0, 1) comes once in 2^67).
inline V unit_vector(CounterRng& rng) {
  for (int tries = 0; tries < 64; ++tries) {
    const V v = in_cube(rng);
    const double l2 = dot(v, v);
    if (l2 > 1e-4 && l2 <= 1) return (1.0 / std::sqrt(l2)) * v;
  }
  return {0, 0, 1};
}

// A unit vector w with n . w >= min_cos, for the unit vector n: a unit_vector, flipped
// when its opposite qualifies. Draws: one unit_vector per try, at most `tries` tries
// (the secondary rays' triangle draws 256, the sphere 1024: their copies differed, and
// each keeps its own count so its cases stay the same); falls back to n.
inline V hemisphere(CounterRng& rng, const V& n, double min_cos, int tries) {
  for (int k = 0; k < tries; ++k) {
    const V w = unit_vector(rng);
    const double c = dot(w, n);
    if (c >= min_cos) return w;
    if (-c >= min_cos) return -1.0 * w;
  }
  return n;
}

// A unit vector perpendicular to the unit vector u: u x w for a unit_vector w, kept when
// the cross product is long enough to normalise accurately. Draws: one unit_vector per
// try, at most 64 tries; falls back to a fixed perpendicular.
inline V perpendicular(CounterRng& rng, const V& u) {
  for (int tries = 0; tries < 64; ++tries) {
    const V w = cross(u, unit_vector(rng));
    const double l2 = dot(w, w);
    if (l2 > 1e-4) return (1.0 / std::sqrt(l2)) * w;
  }
  return std::abs(u.x) < 0.9 ? V{0, -u.z, u.y} : V{-u.z, 0, u.x};
}

// A random right-handed orthonormal frame {x, y, z}: z a unit_vector, x along
// z x (a unit_vector), y = z x x. Draws: two unit_vectors (a degenerate cross product
// falls back to z x e_x, then z x e_y, without drawing).
inline std::array<V, 3> random_frame(CounterRng& rng) {
  const V z = unit_vector(rng);
  V x = cross(z, unit_vector(rng));
  if (dot(x, x) < 1e-6) x = cross(z, V{1, 0, 0});
  if (dot(x, x) < 1e-6) x = cross(z, V{0, 1, 0});
  x = (1.0 / std::sqrt(dot(x, x))) * x;
  return {x, cross(z, x), z};
}

// a x + b y + c z in the frame f = {x, y, z}.
inline V in_frame(const std::array<V, 3>& f, double a, double b, double c) {
  return a * f[0] + b * f[1] + c * f[2];
}

// The widest |k| of a direction's length 2^k (speed).
inline constexpr int widest_speed_exponent = 40;

// A direction's length: 2^k, exactly scaled, so kernels meet directions that are not of
// unit length, as renderers pass them (transformed rays, unnormalised light vectors): k
// uniform in [-3, 3] three times in four, else in [-40, 40], so that a ray aimed at a
// primitive a few sizes away meets it at an exact t from about 2^-40 to 2^40 (a t_min
// baked into a kernel then shows as false misses at full margin). Draws: one chance,
// then one integer.
inline double speed(CounterRng& rng) {
  const int widest = rng.chance(0.25) ? widest_speed_exponent : 3;
  return std::ldexp(1.0, static_cast<int>(rng.integer(-widest, widest)));
}

// A ray from `origin` towards `aim`, its direction aim - origin times a speed. Draws: one
// speed.
inline geom::Ray<double> towards(CounterRng& rng, const V& origin, const V& aim) {
  return {origin, speed(rng) * (aim - origin)};
}

// A towards ray, reversed one time in ten (the aimed-at primitive behind the origin).
// Draws: one speed, then one chance.
inline geom::Ray<double> towards_or_away(CounterRng& rng, const V& origin, const V& aim) {
  geom::Ray<double> ray = towards(rng, origin, aim);
  if (rng.chance(0.1)) ray.direction = -ray.direction;
  return ray;
}

// A lattice point with integer coordinates in [-range, range]. Draws: x, y, z.
inline V lattice_point(CounterRng& rng, int range) {
  return {double(rng.integer(-range, range)), double(rng.integer(-range, range)),
          double(rng.integer(-range, range))};
}

// v times 2^e, exactly unless it leaves the range of double.
inline V ldexp(const V& v, int e) {
  return {std::ldexp(v.x, e), std::ldexp(v.y, e), std::ldexp(v.z, e)};
}

// The ray with origin and direction times 2^e: the same t, in another range of magnitudes.
inline geom::Ray<double> ldexp(const geom::Ray<double>& r, int e) {
  return {ldexp(r.origin, e), ldexp(r.direction, e)};
}

// An exact symmetry of space: a permutation of the axes, then sign flips. It maps
// dyadic coordinates to dyadic coordinates, so it keeps an exact case exact while it
// removes the axis bias of lattice strata.
struct AxisSymmetry {
  std::array<std::size_t, 3> perm;
  V sign;
  V operator()(const V& v) const {
    return {sign.x * v[perm[0]], sign.y * v[perm[1]], sign.z * v[perm[2]]};
  }
  geom::Ray<double> operator()(const geom::Ray<double>& r) const {
    return {(*this)(r.origin), (*this)(r.direction)};
  }
};

// One of the 48 symmetries, uniformly. Draws: one integer (the permutation), then three
// signs (x, y, z).
inline AxisSymmetry axis_symmetry(CounterRng& rng) {
  static constexpr std::array<std::size_t, 3> perms[6] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                                          {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const auto& p = perms[rng.integer(0, 5)];
  const V s{rng.sign(), rng.sign(), rng.sign()};
  return {p, s};
}

// Two distinct axes i, j and the third one m (of a box's edges: the faces i and j meet
// along axis m). Draws: two integers.
struct Axes {
  std::size_t i, j, m;
};
inline Axes two_axes(CounterRng& rng) {
  const auto i = static_cast<std::size_t>(rng.integer(0, 2));
  const auto j = (i + 1 + static_cast<std::size_t>(rng.integer(0, 1))) % 3;
  return {i, j, 3 - i - j};
}

// An offset 2^m (odd / 16), m uniform in [-60, 0] and odd in 1 .. 15: the knife-edge
// sampled as densely, per binade, as the bulk, and exactly representable in float.
// Draws: one integer (m), then one integer (odd).
inline double knife_edge_offset(CounterRng& rng) {
  const int m = static_cast<int>(rng.integer(-60, 0));
  return std::ldexp(double(2 * rng.integer(0, 7) + 1), m - 4);
}

}  // namespace rayrobust::verify::sample
