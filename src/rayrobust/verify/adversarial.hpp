// Adversarial scalar generators, shared by property tests, fuzz targets and
// campaigns. RapidCheck's own floating-point generator yields no ULP neighbours,
// subnormals or infinities; these do.
#pragma once

#include <cmath>
#include <cstring>
#include <limits>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/verify/counter_rng.hpp"

namespace rayrobust::verify {

// A magnitude log-uniform in [2^lo, 2^hi), with a random sign when `signed_value`.
inline double log_uniform(CounterRng& rng, double lo_log2, double hi_log2, bool signed_value) {
  const double m = std::exp2(rng.uniform(lo_log2, hi_log2));
  return signed_value ? rng.sign() * m : m;
}

// A dyadic value with few significant bits: m * 2^e with |m| < 2^bits. Products and
// sums of such values stay exact in float, which lets a generator place a point
// exactly on an edge.
inline double short_dyadic(CounterRng& rng, int bits, int exponent) {
  const double m = static_cast<double>(
      rng.integer(-(std::int64_t(1) << bits) + 1, (std::int64_t(1) << bits) - 1));
  return std::ldexp(m, exponent);
}

// x moved by k representable values of T, with k log-uniform up to 2^max_log2_k.
template <fp::Scalar T>
T ulp_neighbour(CounterRng& rng, T x, int max_log2_k) {
  const auto k = static_cast<std::int64_t>(std::exp2(rng.uniform(0, max_log2_k)));
  return fp::step_ulps(x, rng.chance(0.5) ? k : -k);
}

// Any bit pattern of T: NaNs, infinities, subnormals and zeros included.
template <fp::Scalar T>
T raw_bits(CounterRng& rng) {
  const auto b = static_cast<fp::Bits<T>>(rng.next());
  T x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

}  // namespace rayrobust::verify
