// The properties every kernel with Bounds must have, written once for all families.
// A family gives its list of correct variants (each with its plain and bounded form), its
// campaign classes and generator, and instantiates them all, for float and double:
//   RAYROBUST_BOUNDS_PROPERTIES(CylinderBounds, cylinder_variants, verify::cylinder_classes,
//                               verify::CylinderSpec::generate)
// Depends on fp/, geom/ and kernels/ only; the generator is the caller's.
#pragma once

#include <rapidcheck.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/variant.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::test {

// One case of a campaign class drawn by RapidCheck (the class tagged, so the distribution
// is shown), from the campaign's own generator generate(seed, class, index).
template <class Classes, class Generate>
auto campaign_case(const Classes& classes, Generate generate) {
  const auto cls = *rc::gen::elementOf(std::vector(std::begin(classes), std::end(classes)));
  RC_TAG(std::string(cls));
  return generate(*rc::gen::arbitrary<std::uint32_t>(), cls,
                  *rc::gen::inRange<std::uint64_t>(0, 1u << 20));
}

// Every variant has a bounded form, and with Bounds{} (the exact contract) it is the plain
// kernel bit for bit.
template <class T, class Variants, class Shape>
void default_bounds_is_plain(const Variants& variants, const geom::Ray<T>& ray,
                             const Shape& shape) {
  // The published forms a family measures as written (aabb.textbook, aabb.pbrt, ...) take
  // no Bounds and are left out; the family's own kernel always has the bounded form.
  RC_ASSERT(std::any_of(std::begin(variants), std::end(variants),
                        [](const auto& v) { return v.has_bounded(); }));
  for (const auto& v : variants) {
    if (!v.has_bounded()) continue;
    RC_ASSERT(same_bits(v.template kernel<T>()(ray, shape),
                        v.template bounded<T>()(ray, shape, kernels::Bounds<T>{})));
  }
}

// A family's variants and its cases as the campaign generates them, every class:
// generate<T>() is a case {ray, shape} drawn by RapidCheck.
template <const auto& family_variants, const auto& classes, auto generate_float,
          auto generate_double>
struct CampaignCases {
  static constexpr const auto& variants = family_variants;
  template <class T>
  static auto generate() {
    if constexpr (std::is_same_v<T, float>) {
      return campaign_case(classes, generate_float);
    } else {
      return campaign_case(classes, generate_double);
    }
  }
};

template <class Family>
struct BoundsProperties {
  template <class T>
  static void default_bounds_is_plain() {
    const auto [ray, shape] = Family::template generate<T>();
    test::default_bounds_is_plain(Family::variants, ray, shape);
  }

  // A hit without the policy is a hit with it, bit for bit (the same t, and part or face).
  template <class T>
  static void conservative_only_adds_hits() {
    const auto [ray, shape] = Family::template generate<T>();
    for (const auto& v : Family::variants) {
      if (!v.has_bounded()) continue;
      const auto kernel = v.template bounded<T>();
      const auto plain = v.template kernel<T>()(ray, shape);
      kernels::Bounds<T> b;
      b.conservative = true;
      const auto h = kernel(ray, shape, b);
      RC_CLASSIFY(h.hit && !plain.hit, "hit added");
      if (plain.hit) RC_ASSERT(same_bits(h, plain));
    }
  }

  // The same, and monotone in eps: a hit at eps is a hit at 100 eps.
  template <class T>
  static void edge_tolerance_only_adds_hits() {
    const auto [ray, shape] = Family::template generate<T>();
    const T eps = T(std::pow(10.0, -*rc::gen::inRange(2, 16)));
    for (const auto& v : Family::variants) {
      if (!v.has_bounded()) continue;
      const auto kernel = v.template bounded<T>();
      const auto plain = v.template kernel<T>()(ray, shape);
      const auto h = kernel(ray, shape, kernels::Bounds<T>{T(0), eps});
      RC_CLASSIFY(h.hit && !plain.hit, "hit added");
      if (plain.hit) RC_ASSERT(same_bits(h, plain));
      if (h.hit)
        RC_ASSERT(same_bits(kernel(ray, shape, kernels::Bounds<T>{T(0), T(100) * eps}), h));
    }
  }

  // For closed solids, the ray {t > t_min}: hits beyond t_min are kept bit for bit, every
  // hit lies beyond t_min, a plain hit at t <= t_min becomes the leaving point beyond
  // t_min (or a miss), and a plain miss stays a miss.
  template <class T>
  static void t_min_keeps_exactly_the_hits_beyond_it() {
    const auto [ray, shape] = Family::template generate<T>();
    const double fraction = *rc::gen::element(0.25, 0.5, 1.0, 2.0);
    for (const auto& v : Family::variants) {
      if (!v.has_bounded()) continue;
      const auto kernel = v.template bounded<T>();
      const auto plain = v.template kernel<T>()(ray, shape);
      const T scale = plain.hit ? plain.t : T(1);
      const T t_min = scale * T(fraction);
      const auto h = kernel(ray, shape, kernels::Bounds<T>{t_min, T(0)});
      if (h.hit) RC_ASSERT(h.t > t_min);
      if (!plain.hit) RC_ASSERT(!h.hit);
      if (plain.hit && plain.t > t_min) RC_ASSERT(same_bits(h, plain));
      RC_CLASSIFY(plain.hit && !(plain.t > t_min),
                  h.hit ? "replaced by the leaving point" : "rejected");
    }
  }
};

}  // namespace rayrobust::test

// The tests Suite.<Property>Float and Suite.<Property>Double, every property above, on the
// cases that generate(seed, class, index) gives for the campaign classes.
#define RAYROBUST_BOUNDS_PROPERTIES(Suite, variants, classes, generate)                 \
  using Suite##Cases =                                                                  \
      ::rayrobust::test::CampaignCases<variants, classes, RAYROBUST_BOTH(generate)>;    \
  RAYROBUST_RC_PROP_FOR_SCALARS(                                                        \
      Suite, DefaultBoundsIsThePlainKernel,                                             \
      ::rayrobust::test::BoundsProperties<Suite##Cases>::default_bounds_is_plain)       \
  RAYROBUST_RC_PROP_FOR_SCALARS(                                                        \
      Suite, ConservativeOnlyAddsHits,                                                  \
      ::rayrobust::test::BoundsProperties<Suite##Cases>::conservative_only_adds_hits)   \
  RAYROBUST_RC_PROP_FOR_SCALARS(                                                        \
      Suite, EdgeToleranceOnlyAddsHits,                                                 \
      ::rayrobust::test::BoundsProperties<Suite##Cases>::edge_tolerance_only_adds_hits) \
  RAYROBUST_RC_PROP_FOR_SCALARS(                                                        \
      Suite, TMinKeepsExactlyTheHitsBeyondIt,                                           \
      ::rayrobust::test::BoundsProperties<Suite##Cases>::t_min_keeps_exactly_the_hits_beyond_it)
