// Running error bounds: a kernel evaluated on Running<T> instead of T computes, beside each
// of its values, a bound on that value's distance from the exact value of the same
// expression over the same inputs (J. H. Wilkinson's running error analysis; N. J. Higham,
// "Accuracy and Stability of Numerical Algorithms", 2nd ed., 2002, sec. 3.3). pbrt-v4 derives
// its quadrics' t bounds the same way, by evaluating their intersection code on its Interval
// type (M. Pharr, W. Jakob, G. Humphreys, "Physically Based Rendering", 4th ed., sec. 6.8).
// This is how the kernels whose closed-form bound would be a page of algebra (the quadratic
// ones: sphere, quadric, cylinder; the seed's triangle, whose barycentric vectors pass
// through a Gram inverse) get their derived bounds for the accuracy claims (claim.hpp,
// t_accuracy_running, b_accuracy_running): the bound is the kernel's own code, so it cannot
// drift from it, and the case's condition (cancellation in a discriminant, a root near zero,
// a nearly singular Gram matrix) is in it because each value's own magnitude is.
//
// The value of a Running<T> is computed in T exactly as the kernel computes it (same
// operations, same order, one rounding each: the kernels' floating-point model,
// cmake/FloatingPointModel.cmake), so a kernel evaluated on Running<T> follows the branches
// the kernel takes and returns the kernel's own result bit for bit, with a bound on its
// distance from the exact value of the expressions along that path. Rules, for computed
// values x', y' whose exact values x, y have |x' - x| <= e_x, |y' - y| <= e_y, u the unit
// roundoff of T and eta its smallest subnormal:
//   rounding:  |fl(z) - z| <= u |fl(z)| (Higham eq. (2.5)) where fl(z) is normal, and
//              <= eta / 2 below; a sum of floats that underflows is exact, so only a
//              product or quotient of nonzero values whose result is below the normal range
//              takes the eta term;
//   x' + y':   e_x + e_y + u |r'|;
//   x' y':     |x'| e_y + |y'| e_x + e_x e_y + u |r'| (+ eta), since x'y' - xy =
//              x'(y' - y) + y'(x' - x) - (x' - x)(y' - y);
//   x' / y':   (|x' / y'| rho + e_x / |y'|) / (1 - rho) + u |r'| (+ eta), rho = e_y / |y'| < 1:
//              that is
//              (|x'| e_y + |y'| e_x) / (|y'| |y|) with |y| >= |y'| - e_y, from x'/y' - x/y =
//              (x'(y - y') + y'(x' - x)) / (y y'); none (infinite) otherwise;
//   sqrt(x'):  min(e_x / sqrt(x'), sqrt(e_x)) + u |r'| (|sqrt a - sqrt b| = |a - b| /
//              (sqrt a + sqrt b) <= sqrt |a - b|), for an exact argument x >= 0: every square
//              root the kernels take is of a discriminant, or of max(discriminant, 0), whose
//              exact value is >= 0 at every hit the accuracy claims are checked on (the oracle
//              says the ray meets the surface, so the exact roots are real);
//   -x', |x'|: e_x;  min and max: max(e_x, e_y) (the exact min or max of the two lies within
//              that of the computed one), and so for a value a kernel keeps as the largest or
//              smallest of several by comparing them, when it assigns the kept one through
//              chosen_over(kept, other) (kernels/hit.hpp) whichever branch is taken;
//   ordering comparisons: on the values. The kernel's branches are followed; where one
//              chooses between roots, a choice the exact computation would not make gives
//              (where the roots are further apart than their bounds) a t nearer the other
//              root: the judge calls it a wrong root, not a correct hit the claim is
//              checked on; where they are not, the case is counted and may exceed;
//   == and !=: on the values, and where the bounds leave the answer open (equal values with
//              a bound, or values closer than their bounds) the path is uncertain: the exact
//              computation could take the other branch, whose expression is another one (the
//              quadric's linear root where a is rounded to 0). The measures then give no
//              bound (PathCheck).
// A value that overflows (or is NaN) has an infinite (or NaN) bound: no bound follows. The
// bounds are evaluated in double, each rule's result taken up by 1 + gamma_d(8) for its own
// (at most seven) roundings and by a few of double's subnormals for its underflow.
//
// Evaluation::contracted: the same rules for any build that contracts a x b + c into one
// rounding (the FMA twins, fma/fma_twins.hpp), whose intermediate values are not the ones
// computed here. The bound is then the radius of a set that holds every value any
// evaluation of the expression with each operation rounded (relative error <= u, or exact
// where it is fused into the next one) can give, the exact one included, centred on the
// value computed here: each rule's propagated part is taken up by 1 + u, and its rounding
// term doubled (the computed value may sit at either end of the rounding). A contracted
// build's result and the exact one both lie in that set: they are at most twice its
// radius apart (Running::distance_bound). A build that takes another branch than the one
// followed here is judged against this path's bound, which it then usually exceeds.
#pragma once

#include <algorithm>
#include <cmath>
#include <compare>
#include <limits>
#include <string_view>
#include <type_traits>

#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/error_bound.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels::error_bound {

enum class Evaluation {
  as_written,  // one rounding per operation, in the order written (the kernels' build)
  contracted,  // any operation may be fused into the next (the FMA build)
};

// How many exact tests (== and !=) on Running values since the last PathCheck had an
// answer their bounds leave open: there the exact computation may take the other branch,
// whose expression is another one, and the path's bound says nothing of the exact answer.
inline thread_local unsigned uncertain_tests = 0;

template <class T, Evaluation E = Evaluation::as_written>
struct Running {
  using scalar = T;  // kernels::infinity<Running>() is T's
  T v{};             // the value, computed in T as the kernel computes it
  double e = 0;      // a bound on |v - exact|, or the radius of the contracted set

  constexpr Running() = default;
  constexpr Running(T value) : v(value) {}  // an input or a constant: exact
  template <class A>
  requires std::is_arithmetic_v<A> &&(!std::is_same_v<A, T>)constexpr explicit Running(A value)
      : v(static_cast<T>(value)) {}
  constexpr Running(T value, double bound) : v(value), e(bound) {}

  // A bound on |result' - exact| for the result of a build of this evaluation.
  constexpr double distance_bound() const { return E == Evaluation::contracted ? 2 * e : e; }

  static constexpr double u = unit_roundoff<T>;
  static constexpr double min_normal = double(std::numeric_limits<T>::min());
  static constexpr double eta = double(std::numeric_limits<T>::denorm_min());
  // A bound computed in double, taken up for its own (at most seven) roundings, and for
  // their underflow (a few of double's subnormals) unless the result is exact (no rounding
  // and exact operands).
  static constexpr double up(double e, bool exact) {
    return exact ? 0.0 : e * (1 + gd8) + 8 * std::numeric_limits<double>::denorm_min();
  }
  // The propagated part and the rounding of a result r, combined by the evaluation; `tiny`
  // says whether the exact result may be nonzero and below the normal range (a product or
  // quotient of nonzero values: then its rounding is up to eta / 2, not u |r|).
  static constexpr double combine(double propagated, T r, bool tiny, bool exact_operands) {
    const double ar = std::abs(double(r));
    const double round = u * ar + (tiny && ar < min_normal ? eta : 0.0);
    const bool exact = exact_operands && round == 0;
    if constexpr (E == Evaluation::contracted) {
      return up(propagated * (1 + u) + 2 * (1 + u) * round, exact);
    } else {
      return up(propagated + round, exact);
    }
  }
  static constexpr bool exact(const Running& x, const Running& y) { return x.e == 0 && y.e == 0; }

  friend constexpr Running operator-(const Running& x) { return {-x.v, x.e}; }
  friend constexpr Running operator+(const Running& x, const Running& y) {
    const T r = x.v + y.v;
    return {r, combine(x.e + y.e, r, false, exact(x, y))};
  }
  friend constexpr Running operator-(const Running& x, const Running& y) {
    const T r = x.v - y.v;
    return {r, combine(x.e + y.e, r, false, exact(x, y))};
  }
  friend constexpr Running operator*(const Running& x, const Running& y) {
    const T r = x.v * y.v;
    const double ax = std::abs(double(x.v)), ay = std::abs(double(y.v));
    return {r,
            combine(ax * y.e + ay * x.e + x.e * y.e, r, x.v != T(0) && y.v != T(0), exact(x, y))};
  }
  // (|x'| e_y + |y'| e_x) / (|y'| (|y'| - e_y)) written as (|x' / y'| rho + e_x / |y'|) /
  // (1 - rho), rho = e_y / |y'|: the ratios first, so that no term overflows where |y'|^2
  // would, nor underflows before it is divided by a tiny |y'|.
  friend constexpr Running operator/(const Running& x, const Running& y) {
    const T r = x.v / y.v;
    const double ax = std::abs(double(x.v)), ay = std::abs(double(y.v));
    const double rho = y.e / ay;
    if (!(rho < 1)) return {r, INFINITY};
    const double propagated = ((ax / ay) * rho + x.e / ay) / ((1 - rho) * (1 - gd8));
    return {r, combine(propagated, r, x.v != T(0), exact(x, y))};
  }
  // A square root of a T >= 0 is never below the normal range unless it is 0.
  friend Running sqrt(const Running& x) {
    using std::sqrt;
    const T r = sqrt(x.v);
    if (!(x.v >= T(0))) return {r, INFINITY};
    const double root = sqrt(double(x.v));
    const double spread = root > 0 ? std::min(x.e / root, sqrt(x.e)) : sqrt(x.e);
    return {r, combine(spread, r, false, x.e == 0)};
  }
  friend constexpr Running abs(const Running& x) { return {x.v < T(0) ? -x.v : x.v, x.e}; }
  friend constexpr Running max(const Running& x, const Running& y) {
    return {x.v < y.v ? y.v : x.v, std::max(x.e, y.e)};
  }
  friend constexpr Running min(const Running& x, const Running& y) {
    return {y.v < x.v ? y.v : x.v, std::max(x.e, y.e)};
  }
  // x, which a comparison in the kernel chose over y as the larger or the smaller of the
  // two (kernels/hit.hpp): within max(e_x, e_y) of the exact max or min, as above.
  friend constexpr Running chosen_over(const Running& x, const Running& y) {
    return {x.v, std::max(x.e, y.e)};
  }
  friend constexpr bool isfinite(const Running& x) {
    using std::isfinite;
    return isfinite(x.v);
  }

  friend constexpr Running& operator+=(Running& x, const Running& y) { return x = x + y; }
  friend constexpr Running& operator-=(Running& x, const Running& y) { return x = x - y; }
  friend constexpr Running& operator*=(Running& x, const Running& y) { return x = x * y; }
  // An exact test (a == 0: the quadric's linear case, a ray parallel to a cap) whose
  // answer the bounds leave open is counted in uncertain_tests (PathCheck below).
  friend constexpr bool operator==(const Running& x, const Running& y) {
    const bool equal = x.v == y.v;
    const double apart = std::abs(double(x.v) - double(y.v)) * (1 - gd8);
    if (!std::is_constant_evaluated() && (equal ? x.e + y.e > 0 : apart <= x.e + y.e))
      ++uncertain_tests;
    return equal;
  }
  friend constexpr auto operator<=>(const Running& x, const Running& y) { return x.v <=> y.v; }
};

// A kernel evaluation on Running whose bounds hold only if every exact test it made had a
// certain answer: certain() after the evaluation says so.
struct PathCheck {
  PathCheck() { uncertain_tests = 0; }
  bool certain() const { return uncertain_tests == 0; }
};

// The far-parameter scale of kernels/bounds.hpp for a kernel evaluated on Running: the
// kernel's own constant, exact.
template <class T, Evaluation E>
constexpr Running<T, E> far_scale(const Bounds<Running<T, E>>& b) {
  return kernels::far_scale(Bounds<T>{b.t_min.v, b.edge.v, b.conservative});
}

}  // namespace rayrobust::kernels::error_bound

namespace rayrobust::kernels {

// A correct kernel of a family whose kernels take a ray and one primitive, evaluated on
// Running (the plain form), in both scalars and both evaluations: its derived t bound. A
// family lists these beside its variants (kernels/<family>_variants.hpp); its spec finds
// the one of the kernel a variant is, imitates or is the FMA twin of
// (verify/primitive_spec.hpp).
template <template <class> class Hit, template <class> class Primitive>
struct RunningKernel {
  template <class R>
  using Ptr = typename KernelTypes<Hit, Primitive>::template Plain<R>;
  template <class T, error_bound::Evaluation E>
  using R = error_bound::Running<T, E>;
  static constexpr auto as_written = error_bound::Evaluation::as_written;
  static constexpr auto contracted = error_bound::Evaluation::contracted;

  std::string_view name;
  Ptr<R<float, as_written>> float_as_written;
  Ptr<R<double, as_written>> double_as_written;
  Ptr<R<float, contracted>> float_contracted;
  Ptr<R<double, contracted>> double_contracted;

  template <class T, error_bound::Evaluation E>
  constexpr Ptr<R<T, E>> kernel() const {
    if constexpr (E == as_written) {
      return of<T>(float_as_written, double_as_written);
    } else {
      return of<T>(float_contracted, double_contracted);
    }
  }
};

}  // namespace rayrobust::kernels

// The four Running instantiations of a kernel written with Bounds (its plain form), and of
// a kernel with the plain form only.
#define RAYROBUST_RUNNING_ONE(f, T, E) \
  &Unbounded<&f<error_bound::Running<T, error_bound::Evaluation::E>>>::call
#define RAYROBUST_RUNNING(f)                                                                 \
  RAYROBUST_RUNNING_ONE(f, float, as_written), RAYROBUST_RUNNING_ONE(f, double, as_written), \
      RAYROBUST_RUNNING_ONE(f, float, contracted), RAYROBUST_RUNNING_ONE(f, double, contracted)
#define RAYROBUST_RUNNING_PLAIN(f)                                          \
  &f<error_bound::Running<float>>, &f<error_bound::Running<double>>,        \
      &f<error_bound::Running<float, error_bound::Evaluation::contracted>>, \
      &f<error_bound::Running<double, error_bound::Evaluation::contracted>>
