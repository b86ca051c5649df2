// The `grid` class, written once for every family: cases on a small dyadic lattice, as
// voxel scenes, CAD models and axis-aligned camera rays give them, on which every operation
// a family's kernels perform is exact. A family's grid generator builds its primitive from
// lattice points with small integer coordinates and a direction whose components are
// small integers, with the divisors the kernels form (determinants, squared lengths, the
// largest direction component) powers of two, so that every quotient is dyadic and every
// product and sum fits the scalar's significand. There a correct kernel computes the exact
// answer: the decision right at every margin, exact boundaries included where the
// kernel's convention is inclusive, and t (and the surface parameters) exactly the
// correctly rounded values (the claims grid_decisions and grid_values, kernels/claim.hpp).
// A kernel whose formula is wrong by anything, a rounding, a sign, a strict test where an
// inclusive one belongs, is then seen: grid cases put rays exactly through edges, shared
// edges, vertices and tangent points much more often than any rounded case can.
//
// The frame: positions are scaled by 2^p and directions by 2^q, each exactly, so that the
// class also spans scales (t times 2^(p - q), from 2^-32 to 2^32 in float); where the
// family allows it (kernels that only form differences of positions) the lattice is first
// translated by an integer vector, far from the origin, still exactly.
//
// The draws contract of sample.hpp holds: each function documents its draws, in order.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/verify/counter_rng.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify::sample {

// Whether |x| is a power of two (x an integer-valued double; 0 is not).
inline bool power_of_two(double x) {
  int e = 0;
  return x != 0 && std::frexp(std::abs(x), &e) == 0.5;
}

// The largest absolute component of v, which Woop's shear and the slab tests divide by.
inline double largest_component(const V& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

struct GridFrame {
  int position_exponent = 0;
  int direction_exponent = 0;
  V translation{};
  // The sign each coordinate's zero carries (x, y, z): +0 and -0 both reach the kernels,
  // in positions and directions (a slab test that swaps by the sign of u_k sees -0).
  V zero_sign{1, 1, 1};
  V signed_zeros(V v) const {
    for (std::size_t k = 0; k < 3; ++k)
      if (v[k] == 0) v[k] = std::copysign(0.0, zero_sign[k]);
    return v;
  }
  V point(const V& p) const { return signed_zeros(ldexp(p + translation, position_exponent)); }
  V direction(const V& d) const { return signed_zeros(ldexp(d, direction_exponent)); }
  // A length (a radius) in the positions' units.
  double length(double r) const { return std::ldexp(r, position_exponent); }
  geom::Ray<double> ray(const geom::Ray<double>& r) const {
    return {point(r.origin), direction(r.direction)};
  }
};

// The widest exponent of the frame's scales, per scalar, for kernels whose products reach
// the scale's power `degree` (a triangle's Gram determinant 4, a sphere's b^2 4, the
// cylinder's b^2 and a c 8): the lattice's own integers (below 2^20) times 2^(degree k)
// stay normal and finite with 2^20 to spare (float: 2^127), at most 16 (float) or 64.
template <fp::Scalar T>
constexpr int grid_exponent(int degree) {
  const int cap = std::is_same_v<T, float> ? 16 : 64;
  return std::min(cap, (std::numeric_limits<T>::max_exponent - 40) / degree);
}
// The widest translation, in lattice units: the lattice's coordinates (a few bits, and one
// or two fractional bits) still fit T's significand after it (float: 2^10 + 2^4 with two
// fractional bits is 17 bits of 24).
template <fp::Scalar T>
inline constexpr int grid_translation = std::is_same_v<T, float> ? 1 << 10 : 1 << 30;

// A frame: one case in four unscaled, else p and q uniform in +-grid_exponent<T>(degree);
// with `translate`, half the cases moved by an integer vector within
// +-grid_translation<T>; zeros signed at random. Draws: one chance, then (if scaled) two
// integers; then, with `translate`, one chance and (if moved) three integers; then three
// signs.
template <fp::Scalar T>
GridFrame grid_frame(CounterRng& rng, bool translate, int degree) {
  GridFrame f;
  if (!rng.chance(0.25)) {
    const int k = grid_exponent<T>(degree);
    f.position_exponent = static_cast<int>(rng.integer(-k, k));
    f.direction_exponent = static_cast<int>(rng.integer(-k, k));
  }
  if (translate && rng.chance(0.5)) f.translation = lattice_point(rng, grid_translation<T>);
  f.zero_sign = {rng.sign(), rng.sign(), rng.sign()};
  return f;
}

}  // namespace rayrobust::verify::sample
