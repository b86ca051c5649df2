// A family's case classes, written once for every family: the table of (class name,
// generator) with its dispatch, and the recipes that several families share for a class
// (far_origin: the primitive seen from 10^1 .. 10^8 sizes; extreme_scale: a generic case
// scaled by a power of two, down to the scalar's subnormals). A family's generators file
// keeps only its own geometry.
//
// The draws contract of sample.hpp holds here too: each function documents its draws, in
// order, and must never change them (case i of a campaign is a pure function of seed,
// family, class and i).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/verify/counter_rng.hpp"
#include "rayrobust/verify/sample/sample.hpp"
#include "rayrobust/verify/strata.hpp"

namespace rayrobust::verify::sample {

// A class's generator: the double blueprint of case `index`, from the case's own rng.
// Only far_origin reads the index (its stratum, strata.hpp).
template <class Blueprint>
struct ClassGenerator {
  std::string_view name;
  Blueprint (*generate)(CounterRng& rng, std::uint64_t index);
};

// A generator that does not read the index, as a table entry.
template <auto generate>
auto any_index(CounterRng& rng, std::uint64_t) {
  return generate(rng);
}

// Whether a generators table lists exactly `names` (a spec's generated classes), in their
// order: checked at compile time where the table is defined, so the two lists of a
// family's classes (its header's, its generators file's) cannot drift.
template <class Blueprint, std::size_t N, class Names>
constexpr bool lists_classes(const std::array<ClassGenerator<Blueprint>, N>& table,
                             const Names& names) {
  if (N != std::size(names)) return false;
  for (std::size_t i = 0; i < N; ++i)
    if (table[i].name != names[i]) return false;
  return true;
}

// Case `index` of the class `cls`, from the rng keyed by (seed, family, cls, index) and
// nothing else, so any case can be regenerated alone. `kind` names the primitive in the
// error on an unknown class (the plane and line-plane families share the kind "plane").
template <class Blueprint, std::size_t N>
Blueprint generate_class(const std::array<ClassGenerator<Blueprint>, N>& classes,
                         std::string_view kind, std::uint64_t seed, std::string_view family,
                         std::string_view cls, std::uint64_t index) {
  for (const auto& c : classes) {
    if (c.name != cls) continue;
    CounterRng rng(seed, family, cls, index);
    return c.generate(rng, index);
  }
  throw std::invalid_argument("unknown " + std::string(kind) + " class: " + std::string(cls));
}

// far_origin: a unit_vector times the case's far_origin_distance (10^d sizes, d its
// decade), so each kernel's t error can be read per distance. Draws: one unit_vector.
inline V far_origin_offset(CounterRng& rng, double size, std::uint64_t index) {
  return far_origin_distance(index, size) * unit_vector(rng);
}

// A far_origin origin: `centre` moved by a far_origin_offset. Draws: one unit_vector.
inline V far_origin_point(CounterRng& rng, const V& centre, double size, std::uint64_t index) {
  return centre + far_origin_offset(rng, size, index);
}

// The power of two that scales an extreme_scale case: 2^-60 .. 2^60, or, one case in ten,
// into the subnormal range of T (from 4 binades above its lowest subnormal to its
// smallest normal), where the family may also leave its other exponents at 0. Draws: one
// chance (subnormal), then one integer (the exponent). The quadric draws its own (its
// coefficients, not its points, go subnormal).
struct ExtremeExponent {
  bool subnormal;
  int exponent;
};
template <fp::Scalar T>
ExtremeExponent extreme_exponent(CounterRng& rng) {
  constexpr int min_exponent = std::numeric_limits<T>::min_exponent;
  constexpr int subnormal_low = min_exponent - std::numeric_limits<T>::digits;
  if (rng.chance(0.1))
    return {true, static_cast<int>(rng.integer(subnormal_low + 4, min_exponent))};
  return {false, static_cast<int>(rng.integer(-60, 60))};
}

// The power of two that scales a near_overflow case: the products of degree k of the
// case's largest coordinates (k = 1: the coordinates themselves; 2: squares, edge
// functions, dot products of positions and normals; 3: determinants, triple products), k
// drawn uniformly, come to 2^-j of T's largest finite value: the exponent is
// floor((max - j) / k) - magnitude, j uniform in 1 .. 16 for k = 1 and -4 .. 16 otherwise,
// max the exponent of that value (2^max overflows) and `magnitude` floor(log2) of the
// unscaled case's largest |coordinate| (magnitude_exponent). The kernels' products of
// those degrees, formed of differences and parts of the case smaller than its largest
// coordinate, and their sums, then overflow in some cases and not in others while the
// input and the lower-degree products stay finite: where a kernel turns an overflowed
// determinant into t = 0 (woop_watertight did: tests/kernels/triangle_test.cpp) or a NaN
// into a hit. A case whose scaled direction overflows is non-finite input, answered as
// such. Draws: two integers (k, then j). The quadric draws its own (its coefficients, not
// its points, go near overflow).
template <fp::Scalar T>
int near_overflow_exponent(CounterRng& rng, int magnitude) {
  constexpr int max_exponent = std::numeric_limits<T>::max_exponent;
  const int k = static_cast<int>(rng.integer(1, 3));
  const int j = static_cast<int>(rng.integer(k == 1 ? 1 : -4, 16));
  return (max_exponent - j) / k - magnitude;
}

// floor(log2 |x|) of a case's largest coordinate, for near_overflow_exponent's magnitude
// (0 for zero or non-finite input).
inline int magnitude_exponent(double largest) {
  return largest > 0 && std::isfinite(largest) ? std::ilogb(largest) : 0;
}

// For a family whose every coordinate is a length (sphere, box, cylinder: no coordinate is
// a direction or a product of lengths): the largest |coordinate| of a blueprint's origin
// and primitive (Spec::fields), and the blueprint with the ray and every field scaled by
// 2^e (t unchanged).
template <class Spec, class Blueprint>
double largest_length(const Blueprint& bp) {
  double largest =
      std::max({std::abs(bp.ray.origin.x), std::abs(bp.ray.origin.y), std::abs(bp.ray.origin.z)});
  Spec::fields(Spec::primitive(bp), [&](std::string_view, const auto& x) {
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(x)>, double>) {
      largest = std::max(largest, std::abs(x));
    } else {
      largest = std::max({largest, std::abs(x.x), std::abs(x.y), std::abs(x.z)});
    }
  });
  return largest;
}
template <class Spec, class Blueprint>
void scale_lengths(Blueprint& bp, int e) {
  bp.ray = ldexp(bp.ray, e);
  Spec::fields(Spec::primitive(bp), [e](std::string_view, auto& x) {
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(x)>, double>) {
      x = std::ldexp(x, e);
    } else {
      x = ldexp(x, e);
    }
  });
}

// extreme_scale for such a family: the case of `base` scaled by one extreme_exponent.
// Draws: base's, then extreme_exponent's.
template <class Spec, fp::Scalar T, auto base>
auto uniformly_scaled(CounterRng& rng) {
  auto bp = base(rng);
  scale_lengths<Spec>(bp, extreme_exponent<T>(rng).exponent);
  return bp;
}
// near_overflow for such a family: the case of `base` scaled by one near_overflow_exponent
// of its largest length. Draws: base's, then near_overflow_exponent's.
template <class Spec, fp::Scalar T, auto base>
auto scaled_near_overflow(CounterRng& rng) {
  auto bp = base(rng);
  scale_lengths<Spec>(bp,
                      near_overflow_exponent<T>(rng, magnitude_exponent(largest_length<Spec>(bp))));
  return bp;
}

// Case `index` of class `cls` of a one-primitive family (PrimitiveSpec): its double
// blueprint drawn by the family's table (generate_class, keyed by Spec::name), rounded to
// T coordinate by coordinate.
template <class Spec, fp::Scalar T, class Blueprint, std::size_t N>
typename Spec::template Case<T> generate_case(
    const std::array<ClassGenerator<Blueprint>, N>& classes, std::string_view kind,
    std::uint64_t seed, std::string_view cls, std::uint64_t index) {
  const Blueprint bp = generate_class(classes, kind, seed, Spec::name, cls, index);
  using geom::convert;  // and the primitive's own, found by argument-dependent lookup
  return {convert<T>(bp.ray), convert<T>(Spec::primitive(bp))};
}

}  // namespace rayrobust::verify::sample

// The float and double instantiations of a spec's generate, which its generators file
// defines.
#define RAYROBUST_GENERATE_INSTANCES(Spec)                                          \
  template Spec::Case<float> Spec::generate<float>(std::uint64_t, std::string_view, \
                                                   std::uint64_t);                  \
  template Spec::Case<double> Spec::generate<double>(std::uint64_t, std::string_view, std::uint64_t)

// A one-primitive spec's generate (sample::generate_case over the generators file's
// table `class_generators<T>`, on the counter stream `kind`) with its two instances: the
// whole of what a generators file writes after its table.
#define RAYROBUST_PRIMITIVE_GENERATE(Spec, kind)                                                \
  static_assert(sample::lists_classes(class_generators<double>, generated_classes<Spec>()),     \
                "the generators table must list the spec's classes, in order");                 \
  template <rayrobust::fp::Scalar T>                                                            \
  Spec::Case<T> Spec::generate(std::uint64_t seed, std::string_view cls, std::uint64_t index) { \
    return sample::generate_case<Spec, T>(class_generators<T>, kind, seed, cls, index);         \
  }                                                                                             \
  RAYROBUST_GENERATE_INSTANCES(Spec)
