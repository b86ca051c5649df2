// The filter every primary oracle runs, after CGAL's Filtered_predicate: a family writes
// its decision procedure once over a number type N; `filtered` runs it on
// CGAL::Interval_nt first (the sphere before that on bounded.hpp's error-bounded types),
// then on the ring's exact quantities enclosed an ulp wide, and
// only where those cannot settle a sign, a bucket or a rounding, on the exact type; each
// verdict records the stage that decided it and the one that finished its roundings
// (decided_by, rounded_by: figures of the report).
//
// Below, the questions a decision procedure asks of N, answered for intervals (nullopt:
// cannot tell) and for GMP rationals (always). An interval with an infinite
// (overflowed) or NaN end tells nothing: every interval answer checks `finite` first.
// A family with its own exact type (the sphere's dyadics) adds its overloads beside
// these.
#pragma once

#include <CGAL/Interval_nt.h>
#include <CGAL/Mpzf.h>
#include <gmpxx.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <type_traits>

#include "oracle/exact_rounding.hpp"
#include "oracle/verdict.hpp"
#include "oracle/ziv.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::oracle::filter {

using Interval = CGAL::Interval_nt<false>;

inline constexpr double nan_double = std::numeric_limits<double>::quiet_NaN();
inline constexpr float nan_float = std::numeric_limits<float>::quiet_NaN();

// An input vector in N: exact for intervals and rationals (every double is one).
template <class N>
geom::Vec3<N> lift(const geom::Vec3<double>& v) {
  return {N(v.x), N(v.y), N(v.z)};
}

// a - b for two inputs: N's own subtraction; an error-bounded type (bounded.hpp) gives the
// rounded difference its own magnitude.
template <class N>
N input_difference(const N& a, const N& b) {
  return a - b;
}
template <class N>
geom::Vec3<N> input_difference(const geom::Vec3<N>& a, const geom::Vec3<N>& b) {
  return {input_difference(a.x, b.x), input_difference(a.y, b.y), input_difference(a.z, b.z)};
}

inline bool finite(const Interval& x) { return std::isfinite(x.inf()) && std::isfinite(x.sup()); }

inline std::optional<int> sign_of(const mpq_class& x) { return sgn(x); }
inline std::optional<int> sign_of(const Interval& x) {
  if (!finite(x)) return std::nullopt;
  if (x.inf() > 0) return 1;
  if (x.sup() < 0) return -1;
  if (x.inf() == 0 && x.sup() == 0) return 0;
  return std::nullopt;
}

inline Interval magnitude(const Interval& x) { return CGAL::abs(x); }
inline mpq_class magnitude(const mpq_class& x) { return abs(x); }

// floor(log2 |x|) for an x known to be nonzero.
inline std::optional<int> bucket_of(const Interval& x) {
  const Interval a = CGAL::abs(x);
  if (!finite(a) || !(a.inf() > 0)) return std::nullopt;
  const int lo = std::ilogb(a.inf()), hi = std::ilogb(a.sup());
  if (lo != hi) return std::nullopt;
  return lo;
}
inline std::optional<int> bucket_of(const mpq_class& x) { return floor_log2(x); }

// floor(log2 |num / den|), num != 0 and den > 0 known exactly.
inline std::optional<int> bucket_of(const Interval& num, const Interval& den) {
  return bucket_of(Interval(num / den));
}
inline std::optional<int> bucket_of(const mpq_class& num, const mpq_class& den) {
  return floor_log2(mpq_class(num / den));
}

// floor(log2 sqrt(x)) = floor(floor(log2 x) / 2) for x > 0 known: how a margin that is a
// square root (a sine, a distance) is bucketed without the root. >> on a negative int
// is floor division by 2 (C++20).
template <class N>
std::optional<int> sqrt_bucket_of(const N& x) {
  const auto b = bucket_of(x);
  return b ? std::optional<int>(*b >> 1) : std::nullopt;
}
template <class N>
std::optional<int> sqrt_bucket_of(const N& num, const N& den) {
  const auto b = bucket_of(num, den);
  return b ? std::optional<int>(*b >> 1) : std::nullopt;
}

// A value for display only: the interval's midpoint, the rational truncated to double.
inline double approx(const Interval& x) { return 0.5 * x.inf() + 0.5 * x.sup(); }
inline double approx(const mpq_class& x) { return x.get_d(); }
inline double approx(const Interval& num, const Interval& den) {
  return approx(Interval(num / den));
}
inline double approx(const mpq_class& num, const mpq_class& den) {
  return approx(mpq_class(num / den));
}

// --- The ring stage: exact without division ------------------------------------
// Where the intervals cannot settle a case, its polynomial quantities are computed
// exactly on CGAL::Mpzf (a GMP mantissa with a binary exponent, ring operations only,
// kept in an inline buffer of 8 limbs: no heap and no gcd for these sizes) and enclosed
// in intervals about an ulp wide, on which the decision procedure runs again; the
// quotients it rounds are settled by exact signs at rounding midpoints (below). Only what
// that still cannot settle goes to the rationals.
using Ring = CGAL::Mpzf;

inline std::optional<int> sign_of(const Ring& x) { return int(x.sign()); }
inline Ring magnitude(const Ring& x) { return x.sign() < 0 ? -x : x; }

// An interval at most an ulp wide around x (an exact zero gives [0, 0], so signs stay
// exact); infinite where x overflows a double, which the interval answers refuse. Call
// it rounding to nearest: under upward rounding, Mpzf's scaling by 2^e rounds a scale
// below the subnormals up to the smallest one, and the enclosure misses x.
inline Interval enclosure(const Ring& x) { return Interval(x.to_interval()); }

namespace detail {
// The sign of x / y - (a + b) / 2 for adjacent a < b in the target format:
// sign(2x - (a + b) y) sign(y), where a + b is exact on Mpzf (two doubles).
inline int side_of_midpoint(const Ring& two_x, const Ring& y, double a, double b) {
  return int((two_x - (Ring(a) + Ring(b)) * y).sign()) * int(y.sign());
}
}  // namespace detail

// x / y correctly rounded to T for exact x and y != 0 (ziv::round; the candidate from the
// enclosures).
template <class T>
std::optional<T> rounded_quotient(const Ring& x, const Ring& y) {
  if (x.is_zero()) return T(0);  // an exact zero is +0
  const Interval ex = enclosure(x), ey = enclosure(y);
  Interval q;
  {
    CGAL::Protect_FPU_rounding<true> protect;
    q = ex / ey;
  }
  if (!finite(q)) return std::nullopt;
  const Ring two_x = x + x;
  return ziv::round<T>(static_cast<T>(approx(q)),
                       [&](T a, T b) { return detail::side_of_midpoint(two_x, y, a, b); });
}

// The sign of P + s sqrt(D) for exact P and D >= 0.
inline int surd_sign(const Ring& p, int s, const Ring& d) {
  const int sp = int(p.sign());
  if (d.is_zero()) return sp;
  if (sp == 0 || sp == s) return s;
  const int c = int((p * p - d).sign());
  return c > 0 ? sp : (c < 0 ? s : 0);
}

// (P + sigma sqrt(D)) / den correctly rounded to T for exact P, D >= 0 and den != 0 (a root
// of a quadratic: P = -b, D = b^2 - a c, den = a). The candidate from the enclosures, the
// cancelling form as (P^2 - D) / (den (P - sigma sqrt(D))), so it is within an ulp or two;
// against a midpoint m, sign(v - m) = sign(den) sign((2P - 2 m den) + sigma sqrt(4 D)).
template <class T>
std::optional<T> rounded_surd(const Ring& p, int sigma, const Ring& d, const Ring& den) {
  const int sp = int(p.sign());
  if (d.is_zero() && sp == 0) return T(0);
  const Ring p2_minus_d = p * p - d;
  if (sp == -sigma && p2_minus_d.is_zero()) return T(0);  // P = -sigma sqrt(D) exactly
  // The enclosures rounding to nearest (enclosure()), the arithmetic on them upward.
  const Interval e_p = enclosure(p), e_d = enclosure(d), e_den = enclosure(den),
                 e_p2_minus_d = enclosure(p2_minus_d);
  Interval q;
  {
    CGAL::Protect_FPU_rounding<true> protect;
    const Interval root = CGAL::sqrt(e_d);
    if (sp == 0 || sp == sigma)
      q = (e_p + sigma * root) / e_den;
    else
      q = e_p2_minus_d / (e_den * (e_p - sigma * root));
  }
  if (!finite(q)) return std::nullopt;
  const Ring two_p = p + p, four_d = d * Ring(4.0);
  const int s_den = int(den.sign());
  return ziv::round<T>(static_cast<T>(approx(q)), [&](T a, T b) {
    return s_den * surd_sign(two_p - (Ring(a) + Ring(b)) * den, sigma, four_d);
  });
}

// An exact quotient of ring elements (den > 0), never reduced: the field operations
// without a gcd, for what the ring's enclosures leave open (a margin exactly a power of
// two, whose enclosure straddles its bucket's edge). Shallow expressions only: sizes
// add up with each product.
struct RingFraction {
  Ring num, den = Ring(1);
  RingFraction() = default;
  RingFraction(Ring n) : num(std::move(n)) {}  // NOLINT: a ring element is a fraction
  RingFraction(Ring n, Ring d) : num(std::move(n)), den(std::move(d)) {}
};
inline RingFraction operator-(const RingFraction& a) { return {-a.num, a.den}; }
inline RingFraction operator+(const RingFraction& a, const RingFraction& b) {
  return {a.num * b.den + b.num * a.den, a.den * b.den};
}
inline RingFraction operator-(const RingFraction& a, const RingFraction& b) {
  return {a.num * b.den - b.num * a.den, a.den * b.den};
}
inline RingFraction operator*(const RingFraction& a, const RingFraction& b) {
  return {a.num * b.num, a.den * b.den};
}
inline RingFraction operator/(const RingFraction& a, const RingFraction& b) {
  // b != 0; the denominator's sign moves to the numerator.
  return b.num.sign() > 0 ? RingFraction{a.num * b.den, a.den * b.num}
                          : RingFraction{-(a.num * b.den), -(a.den * b.num)};
}
inline int compare(const RingFraction& a, const RingFraction& b) {
  return int((a.num * b.den - b.num * a.den).sign());
}
inline bool operator<(const RingFraction& a, const RingFraction& b) { return compare(a, b) < 0; }
inline std::optional<int> sign_of(const RingFraction& x) { return int(x.num.sign()); }
inline RingFraction magnitude(const RingFraction& x) { return x.num.sign() < 0 ? -x : x; }
inline mpq_class rational(const RingFraction& x) {
  return mpq_class(mpq_class(x.num) / mpq_class(x.den));
}
// floor(log2 |x|), x != 0: a candidate from the doubles, then exact comparisons with its
// powers of two; the rational where a double or a power of two would over- or underflow.
inline std::optional<int> bucket_of(const RingFraction& x) {
  const double n = std::abs(x.num.to_double()), d = x.den.to_double();
  if (std::isnormal(n) && std::isnormal(d)) {
    int k = std::ilogb(n) - std::ilogb(d);  // floor(log2 |x|) is within one of k
    if (std::abs(k) < 1000) {
      const Ring a = magnitude(x).num;
      const auto below = [&](int e) {  // |x| < 2^e
        return (a - Ring(std::ldexp(1.0, e)) * x.den).sign() < 0;
      };
      while (below(k)) --k;
      while (!below(k + 1)) ++k;
      return k;
    }
  }
  return floor_log2(rational(x));
}
inline std::optional<int> bucket_of(const RingFraction& num, const RingFraction& den) {
  return bucket_of(num / den);
}
inline double approx(const RingFraction& x) { return x.num.to_double() / x.den.to_double(); }
inline double approx(const RingFraction& num, const RingFraction& den) { return approx(num / den); }
template <class T>
std::optional<T> rounded_quotient(const Ring& x, const Ring& y);
inline std::optional<double> as_double(const RingFraction& x) {
  return rounded_quotient<double>(x.num, x.den);
}
inline std::optional<float> as_float(const RingFraction& x) {
  return rounded_quotient<float>(x.num, x.den);
}

// x / y correctly rounded, by the ring when it can, else the rational (and then `stage`
// becomes Stage::rational).
template <class T>
T round_quotient(const Ring& x, const Ring& y, Stage& stage) {
  if (const std::optional<T> r = rounded_quotient<T>(x, y)) return *r;
  stage = Stage::rational;
  const mpq_class q = mpq_class(x) / mpq_class(y);
  if constexpr (std::is_same_v<T, float>) {
    return round_to_float(q);
  } else {
    return round_to_double(q);
  }
}

// Correct rounding from an enclosure: a double only from an exact point (a double
// interval never pins a rounding otherwise); a float when both ends round (to nearest)
// to the same float and, for zero, its sign is known. Call under directed rounding or
// not: the float rounding sets its own mode.
inline std::optional<double> as_double(const Interval& x) {
  if (!finite(x) || x.inf() != x.sup()) return std::nullopt;
  return x.inf() == 0 ? 0.0 : x.inf();  // an exact zero is +0
}
inline std::optional<float> as_float(const Interval& x) {
  if (!finite(x)) return std::nullopt;
  CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);
  const float lo = static_cast<float>(x.inf()), hi = static_cast<float>(x.sup());
  if (lo != hi) return std::nullopt;
  if (lo != 0) return lo;
  if (x.inf() > 0 || (x.inf() == 0 && x.sup() == 0)) return 0.0f;
  if (x.sup() < 0) return -0.0f;
  return std::nullopt;
}

// A rational is always correctly rounded (the same names, so that a decision procedure
// written over N can round its t).
inline std::optional<double> as_double(const mpq_class& x) { return round_to_double(x); }
inline std::optional<float> as_float(const mpq_class& x) { return round_to_float(x); }

// T (float or double) correctly rounded: from the enclosure when it settles it, else
// `exactly()`, which does the exact work.
template <class T, class Exactly>
T rounded_from(const std::optional<Interval>& enclosure, Exactly&& exactly) {
  if (enclosure) {
    const std::optional<T> quick = [&] {
      if constexpr (std::is_same_v<T, float>) {
        return as_float(*enclosure);
      } else {
        return as_double(*enclosure);
      }
    }();
    if (quick) return *quick;
  }
  return exactly();
}

// An end of a slab oracle's interval rounded to double (when want_d) and float (when
// want_f): from `enclosure` when it settles the rounding, else
// exactly.template operator()<T>(), which does the exact work.
template <class Exactly>
void round_end(const std::optional<Interval>& enclosure, Exactly&& exactly, double& d, float& f,
               bool want_d, bool want_f) {
  if (want_d)
    d = rounded_from<double>(enclosure, [&] { return exactly.template operator()<double>(); });
  if (want_f)
    f = rounded_from<float>(enclosure, [&] { return exactly.template operator()<float>(); });
}

// A margin that is the minimum (or maximum) of terms, kept as an exact bucket and a
// display value; a zero term has the zero bucket. Folding buckets with min and max is
// exact because floor and log2 are monotone.
struct Margin {
  bool set = false;
  int bucket = zero_margin_bucket;
  double value = 0;
  void min_with(int b, double v) {
    if (!set || b < bucket) bucket = b;
    value = set ? std::min(value, v) : v;
    set = true;
  }
  void max_with(int b, double v) {
    if (!set || b > bucket) bucket = b;
    value = set ? std::max(value, v) : v;
    set = true;
  }
};

// The filter: `on_intervals(v)` decides the case on intervals (it opens the directed
// rounding scope itself: rounding a t wants to-nearest again), `on_ring(v)` on the ring's
// exact quantities, and `exactly(v)` redoes the whole case on the exact type; it alone
// fills exact strings. on_intervals and on_ring return nullopt when their stage cannot
// settle the decision, else the stage that finished the roundings.
template <class Verdict, class OnIntervals, class OnRing, class Exactly>
Verdict filtered(const Request& request, OnIntervals&& on_intervals, OnRing&& on_ring,
                 Exactly&& exactly) {
  if (!request.exact_strings && request.from == Stage::interval) {
    Verdict v = fresh<Verdict>();
    if (const std::optional<Stage> finished = on_intervals(v)) {
      v.filter_decided = *finished == Stage::interval;
      v.decided_by = Stage::interval;
      v.rounded_by = *finished;
      return v;
    }
  }
  if (!request.exact_strings && request.from != Stage::rational) {
    Verdict v = fresh<Verdict>();
    if (const std::optional<Stage> finished = on_ring(v)) {
      v.decided_by = Stage::ring;
      v.rounded_by = *finished;
      return v;
    }
  }
  Verdict v = fresh<Verdict>();
  exactly(v);
  return v;
}

// `filtered` for a decision procedure that plans its answer on lifted quantities and
// rounds it after (the slab oracles). quantities.template operator()<N>() lifts the inputs
// to N; resolve(q, v, plan) decides (false: N cannot tell); fill(v, plan, q) rounds t and
// the other end, from the intervals *q or, with nullptr, exactly, and returns the stage
// that finished the roundings; strings(v, q, plan) writes the exact strings. With
// `enclose` (not nullptr), the ring stage: enclose(quantities<Ring>()) gives the exact
// quantities as intervals an ulp wide, on which resolve decides again.
template <class Verdict, class Plan, class Quantities, class Enclose, class Resolve, class Fill,
          class Strings>
Verdict filtered_plan(const Request& request, Quantities&& quantities, Enclose&& enclose,
                      Resolve&& resolve, Fill&& fill, Strings&& strings) {
  using OnIntervals = decltype(quantities.template operator()<Interval>());
  const auto decide = [&](Verdict& v, const OnIntervals& q, Stage stage) -> std::optional<Stage> {
    Plan plan;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      if (!resolve(q, v, plan)) return std::nullopt;
    }
    return std::max(stage, fill(v, plan, &q));
  };
  const auto on_intervals = [&](Verdict& v) -> std::optional<Stage> {
    OnIntervals q;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      q = quantities.template operator()<Interval>();
    }
    return decide(v, q, Stage::interval);
  };
  const auto on_ring = [&](Verdict& v) -> std::optional<Stage> {
    if constexpr (std::is_null_pointer_v<std::remove_cvref_t<Enclose>>) {
      return std::nullopt;
    } else {
      return decide(v, enclose(quantities.template operator()<Ring>()), Stage::ring);
    }
  };
  const auto exactly = [&](Verdict& v) {
    Plan plan;
    const auto q = quantities.template operator()<mpq_class>();
    resolve(q, v, plan);
    fill(v, plan, nullptr);
    if (request.exact_strings) strings(v, q, plan);
  };
  return filtered<Verdict>(request, on_intervals, on_ring, exactly);
}

// --- Exact rescaling -----------------------------------------------------------------
// Every family's verdict is invariant under some exact rescaling of its inputs: t and the
// scale-free margins do not change when every length of a case (and the direction) is
// multiplied by one power of two (the sphere, the cylinder), when the positions,
// directions and offsets are (the polyhedron, whose normals stay), or when the
// coefficients are (the quadric, whose roots and normalised quantities stay). A case near
// the overflow or underflow threshold is judged rescaled to unit size, where the intervals
// and the ring's enclosures stay finite (near_overflow cases otherwise fall through to
// long rationals). Exact strings are never rescaled: some are not invariant.
inline constexpr int rescale_beyond = 64;

// The exponent of the lowest set bit of a finite x != 0.
inline int lowest_bit(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int e = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t m = bits & ((std::uint64_t{1} << 52) - 1);
  if (e == 0) return std::countr_zero(m) - 1074;  // subnormal
  return std::countr_zero(m | (std::uint64_t{1} << 52)) + e - 1075;
}

// The k for which every x of `xs` times 2^-k is exact and the largest |x| is brought
// towards [1, 2), when it lies beyond 2^+-rescale_beyond; 0 otherwise (also for
// non-finite inputs, which no rescaling helps).
// The lowest bits are read only where the largest lies beyond 2^+rescale_beyond: the common
// case costs one pass of comparisons.
inline int rescaling(std::span<const double> xs) {
  double largest = 0;
  for (const double x : xs) {
    if (!std::isfinite(x)) return 0;
    largest = std::max(largest, std::abs(x));
  }
  if (largest == 0) return 0;
  const int e = std::ilogb(largest);
  if (e < -rescale_beyond) return e;  // scaling up to [1, 2): always exact
  if (e <= rescale_beyond) return 0;
  int least = std::numeric_limits<int>::max();
  for (const double x : xs)
    if (x != 0) least = std::min(least, lowest_bit(x));
  const int k = std::min(e, least + 1074);  // no bit below the subnormals' last
  return k > rescale_beyond ? k : 0;
}
inline int rescaling(std::initializer_list<double> xs) {
  return rescaling(std::span<const double>(xs.begin(), xs.size()));
}

inline geom::Vec3<double> rescaled(const geom::Vec3<double>& v, int k) {
  return {std::ldexp(v.x, -k), std::ldexp(v.y, -k), std::ldexp(v.z, -k)};
}

// The answer for a case that is degenerate on its inputs alone (a zero direction,
// radius or normal): known without arithmetic, so the filter decided it.
template <class Verdict>
Verdict degenerate(const Request& request) {
  Verdict v = fresh<Verdict>();
  v.decision = Decision::boundary;
  v.boundary = BoundaryKind::degenerate;
  v.filter_decided = !request.exact_strings;
  if (v.filter_decided) v.decided_by = v.rounded_by = Stage::interval;
  return v;
}

}  // namespace rayrobust::oracle::filter
