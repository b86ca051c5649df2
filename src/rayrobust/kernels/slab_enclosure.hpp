// The conservative slab test written once for the bounding volumes whose slabs are not the
// coordinate axes (kernels/obb.hpp, kernels/kdop.hpp): where the ray's coordinate along a
// slab's normal, q + t s, is only known to lie in enclosures q in [q_lo, q_hi] and
// s in [s_lo, s_hi] (the rounded rotation of an oriented box, the rounded dot products with
// a k-DOP's diagonal normals), the t at which some value in them meets the slab
// lo <= q + t s <= hi are bounded outwards, so that a ray meeting the exact slab set is
// never rejected.
//
// Derivation. For t >= 0 the values q + t s over the enclosures fill
// [q_lo + t s_lo, q_hi + t s_hi], which meets [lo, hi] iff
//   (A) t s_lo <= hi - q_lo   and   (B) t s_hi >= lo - q_hi.
// Each is one linear constraint on t: a bound (A) t <= (hi - q_lo) / s_lo for s_lo > 0, or
// t >= (hi - q_lo) / s_lo for s_lo < 0 and hi - q_lo < 0; (B) t >= (lo - q_hi) / s_hi for
// s_hi > 0, or t <= (lo - q_hi) / s_hi for s_hi < 0 and lo - q_hi > 0; nothing, or no t
// at all, when the coefficient is 0. Every step is evaluated in T and widened by one ULP
// outwards (pbrt-v4's NextFloatUp / NextFloatDown: a correctly rounded result is within
// one ULP of the exact one), so a bound computed below is never inside the exact one. The
// intersection of these supersets over the slabs contains the exact interval; a hit is
// reported when it is non-empty and reaches t > 0. Where an enclosure of s straddles 0 the
// slab may be parallel: it imposes only what (A) and (B) say, which is conservative.
// What it costs: false hits within the enclosures' width (a few ULPs of the terms), and
// on rays the enclosures leave nearly parallel to a slab.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/vec3.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/hit.hpp"

namespace rayrobust::kernels {

// [lo, hi], containing an exact value.
template <class T>
struct Enclosure {
  T lo, hi;
};

// An enclosure of the exact dot product n . x*, where n is exact and each computed
// component x_k is within gamma(k_x) relative of the exact x*_k (k_x = 0: x exact).
// Standard model (N. J. Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed.,
// sec. 3.1, lemma 3.3): fl(n . x) = sum n_k x*_k (1 + theta_{3 + k_x}), so
// |fl(n . x) - n . x*| <= gamma(3 + k_x) sum |n_k x*_k| <= gamma(3 + k_x) A / (1 - gamma(k_x)),
// A = sum |n_k x_k|. A is itself computed (five roundings), then multiplied (one more): the
// radius below, gamma(2 k_x + 10) fl(A), covers all of them (the indices add), and the two
// ends are widened by one ULP for their own rounding. A product or sum that underflows errs
// by up to half the smallest subnormal absolutely, outside the relative model: the radius
// adds four of them (three products, two sums, each at most half of one).
template <fp::Scalar T>
Enclosure<T> dot_enclosure(const geom::Vec3<T>& n, const geom::Vec3<T>& x, int k_x) {
  using std::abs;
  const T value = dot(n, x);
  const T sum = abs(n.x * x.x) + abs(n.y * x.y) + abs(n.z * x.z);
  const T radius = fp::gamma<T>(2 * k_x + 10) * sum + T(4) * std::numeric_limits<T>::denorm_min();
  return {fp::next_down(value - radius), fp::next_up(value + radius)};
}
// The dot product as computed, taken as exact (what a form without the error term does).
template <fp::Scalar T>
Enclosure<T> dot_as_exact(const geom::Vec3<T>& n, const geom::Vec3<T>& x, int) {
  const T value = dot(n, x);
  return {value, value};
}

// The ray's parameter interval [t_near, t_far] over the slabs seen so far, widened outwards.
template <class T>
struct EnclosedInterval {
  T t_near = -std::numeric_limits<T>::infinity();
  T t_far = std::numeric_limits<T>::infinity();
  bool empty = false;
};

// Narrows `interval` by the superset of the slab lo <= q + t s <= hi (t >= 0) derived
// above. A NaN (from an overflowed enclosure) compares false and imposes nothing.
template <fp::Scalar T>
void narrow_by_slab(EnclosedInterval<T>& interval, const Enclosure<T>& q, const Enclosure<T>& s,
                    T lo, T hi) {
  const auto at_most = [&](T bound) {
    if (bound < interval.t_far) interval.t_far = bound;
  };
  const auto at_least = [&](T bound) {
    if (bound > interval.t_near) interval.t_near = bound;
  };
  // (A) t s_lo <= hi - q_lo, with hi - q_lo taken up.
  const T a = fp::next_up(hi - q.lo);
  if (s.lo > 0) {
    at_most(fp::next_up(a / s.lo));
  } else if (a < 0) {
    if (s.lo < 0)
      at_least(fp::next_down(a / s.lo));
    else
      interval.empty = true;  // s_lo == 0: q_lo + 0 t stays above hi
  }
  // (B) t s_hi >= lo - q_hi, with lo - q_hi taken down.
  const T b = fp::next_down(lo - q.hi);
  if (s.hi < 0) {
    at_most(fp::next_up(b / s.hi));
  } else if (b > 0) {
    if (s.hi > 0)
      at_least(fp::next_down(b / s.hi));
    else
      interval.empty = true;
  }
}

// The answer of an enclosed interval: a hit when it is non-empty and reaches past 0; t its
// lower end when that is ahead, else (the origin inside, or possibly so) its upper end.
template <fp::Scalar T>
ParameterHit<T> enclosed_answer(const EnclosedInterval<T>& interval) {
  if (interval.empty || !(interval.t_far > 0) || !(interval.t_near <= interval.t_far)) return {};
  return finite_or_miss(
      ParameterHit<T>{true, interval.t_near > 0 ? interval.t_near : interval.t_far});
}

// The claims of the slab kernels over slab sets off the axes, written once for obb and kdop:
// the plain slab test (with the grid claims, on grids where every operation is exact) and
// the enclosed one (conservative).
inline constexpr Claim slab_set_claims[] = {claims::finite_output, claims::generic_decisions,
                                            claims::inside_origin, claims::nearest_root,
                                            claims::t_positive,    claims::grid_decisions,
                                            claims::grid_values,   claims::grid_boundaries};
inline constexpr Claim enclosed_slab_claims[] = {claims::finite_output, claims::generic_decisions,
                                                 claims::inside_origin, claims::nearest_root,
                                                 claims::t_positive,    claims::conservative};

}  // namespace rayrobust::kernels
