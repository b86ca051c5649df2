// The interval filter every primary oracle runs, after CGAL's Filtered_predicate: a
// family writes its decision procedure once over a number type N; `filtered` runs it on
// CGAL::Interval_nt first and, only where an interval cannot settle a sign, a bucket or
// a rounding, again on the exact type, and records in `filter_decided` whether the
// intervals were enough (that rate is a figure of the report).
//
// Below, the questions a decision procedure asks of N, answered for intervals (nullopt:
// cannot tell) and for GMP rationals (always). An interval with an infinite
// (overflowed) or NaN end tells nothing: every interval answer checks `finite` first.
// A family with its own exact type (the sphere's dyadics) adds its overloads beside
// these.
#pragma once

#include <CGAL/Interval_nt.h>
#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>

#include "oracle/exact_rounding.hpp"
#include "oracle/verdict.hpp"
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

// The filter. `on_intervals(v)` decides the case on intervals (it opens the directed
// rounding scope itself: rounding a t wants to-nearest again) and returns nullopt when
// they cannot settle it, else whether finishing v (rounding t) needed exact arithmetic.
// `exactly(v)` redoes the whole case on the exact type; it alone fills exact strings.
template <class Verdict, class OnIntervals, class Exactly>
Verdict filtered(const Request& request, OnIntervals&& on_intervals, Exactly&& exactly) {
  if (!request.exact_strings) {
    Verdict v = fresh<Verdict>();
    if (const std::optional<bool> used_exact = on_intervals(v)) {
      v.filter_decided = !*used_exact;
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
// the other end, from the intervals *q or, with nullptr, exactly, and says whether it
// needed exact arithmetic; strings(v, q, plan) writes the exact strings.
template <class Verdict, class Plan, class Quantities, class Resolve, class Fill, class Strings>
Verdict filtered_plan(const Request& request, Quantities&& quantities, Resolve&& resolve,
                      Fill&& fill, Strings&& strings) {
  const auto on_intervals = [&](Verdict& v) -> std::optional<bool> {
    Plan plan;
    decltype(quantities.template operator()<Interval>()) q;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      q = quantities.template operator()<Interval>();
      if (!resolve(q, v, plan)) return std::nullopt;
    }
    return fill(v, plan, &q);
  };
  const auto exactly = [&](Verdict& v) {
    Plan plan;
    const auto q = quantities.template operator()<mpq_class>();
    resolve(q, v, plan);
    fill(v, plan, nullptr);
    if (request.exact_strings) strings(v, q, plan);
  };
  return filtered<Verdict>(request, on_intervals, exactly);
}

// The answer for a case that is degenerate on its inputs alone (a zero direction,
// radius or normal): known without arithmetic, so the filter decided it.
template <class Verdict>
Verdict degenerate(const Request& request) {
  Verdict v = fresh<Verdict>();
  v.decision = Decision::boundary;
  v.boundary = BoundaryKind::degenerate;
  v.filter_decided = !request.exact_strings;
  return v;
}

}  // namespace rayrobust::oracle::filter
