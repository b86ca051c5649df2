// Counter-based random numbers: draw k of case i is a pure function of
// (seed, family, class, i, k), so any case can be regenerated alone, in any order,
// on any thread or shard. The mixing function is SplitMix64's finaliser (Steele,
// Lea, Flood, "Fast Splittable Pseudorandom Number Generators", OOPSLA 2014).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace rayrobust::verify {

constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// FNV-1a: names, not positions in a list, key the streams, so adding a class or a
// family never changes the cases of the others.
constexpr std::uint64_t hash_name(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  return h;
}

class CounterRng {
 public:
  constexpr CounterRng(std::uint64_t seed, std::string_view family, std::string_view cls,
                       std::uint64_t index)
      : key_(mix64(mix64(mix64(seed) ^ hash_name(family)) ^ hash_name(cls)) ^ mix64(index + 1)) {}

  constexpr std::uint64_t next() { return mix64(key_ + 0x9e3779b97f4a7c15ull * ++counter_); }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [lo, hi].
  std::int64_t integer(std::int64_t lo, std::int64_t hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    return lo + static_cast<std::int64_t>(span == 0 ? next() : next() % span);
  }
  bool chance(double p) { return uniform() < p; }
  double sign() { return (next() & 1) ? 1.0 : -1.0; }

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

}  // namespace rayrobust::verify
