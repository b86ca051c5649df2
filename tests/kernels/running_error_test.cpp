// Tests for rayrobust/kernels/running_error.hpp: each rule's bound holds against exact
// rational arithmetic (GMP) on random chains of operations, subnormal and zero operands
// included, for float and double; the contracted form's radius holds every evaluation
// whose operations are rounded or fused; an exact test whose answer the bounds leave open
// makes the path uncertain; and each kernel evaluated on Running returns the kernel's own
// result bit for bit, on every generated class, while every variant that states
// t_accuracy_running or b_accuracy_running gets the measure of its kernel.
#include "rayrobust/kernels/running_error.hpp"

#include <gmpxx.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <type_traits>
#include <vector>

#include "rayrobust/fma/fma_twins.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/verify/families/cylinder.hpp"
#include "rayrobust/verify/families/quadric.hpp"
#include "rayrobust/verify/families/sphere.hpp"
#include "rayrobust/verify/families/triangle.hpp"

namespace rayrobust::kernels::error_bound {
namespace {

// A finite T of either sign, zero, or with any exponent from the subnormals to 2^40.
template <class T>
rc::Gen<T> operand() {
  constexpr int digits = std::numeric_limits<T>::digits;
  constexpr int least = std::numeric_limits<T>::min_exponent - digits;
  return rc::gen::map(rc::gen::tuple(rc::gen::inRange<std::uint64_t>(0, std::uint64_t(1) << 52),
                                     rc::gen::inRange(least, 41), rc::gen::arbitrary<bool>(),
                                     rc::gen::inRange(0, 12)),
                      [](const auto& t) {
                        const auto& [m, e, negative, zero] = t;
                        if (zero == 0) return negative ? T(-0.0) : T(0);
                        const T x = std::ldexp(T(1) + T(std::ldexp(double(m), -52)), e);
                        return negative ? -x : x;
                      });
}

template <class T>
std::uint64_t same_bits_of(T x) {
  if constexpr (sizeof(T) == 4) {
    return std::bit_cast<std::uint32_t>(x);
  } else {
    return std::bit_cast<std::uint64_t>(x);
  }
}
template <class T>
bool same_bits(T a, T b) {
  return same_bits_of(a) == same_bits_of(b);
}

mpq_class rational(double x) { return mpq_class(x); }
// |a - b| <= e, exactly.
bool within(const mpq_class& a, const mpq_class& b, double e) { return abs(a - b) <= rational(e); }

enum class Op { add, sub, mul, div, neg, max, min, sqrt };

// A chain of operations on four inputs: each step's Running value is checked against the
// exact value of its expression (kept as a rational), and against `other`, the exact value
// of a second evaluation whose every operation is rounded by a drawn relative error
// |delta| <= u, or not at all (fused into the next one): the contracted set's members.
template <class T, Evaluation E>
void check_chain() {
  using R = Running<T, E>;
  struct Value {
    R running;
    mpq_class exact, other;
  };
  std::vector<Value> values;
  for (int i = 0; i < 4; ++i) {
    const T x = *operand<T>();
    values.push_back({R(x), rational(double(x)), rational(double(x))});
  }
  const mpq_class u = rational(unit_roundoff<T>);
  // An operation's result in the second evaluation: exact where T represents it (as any
  // evaluation gives it), else rounded by delta = k u / 4, k in -4 .. 4 (0: fused).
  const auto rounded = [&](const mpq_class& z) {
    const T nearest = T(z.get_d());
    if (std::isfinite(nearest) && mpq_class(double(nearest)) == z) return z;
    const int k = *rc::gen::inRange(-4, 5);
    return mpq_class(z * (1 + u * k / 4));
  };
  for (int step = 0; step < 12; ++step) {
    const auto op =
        *rc::gen::element(Op::add, Op::sub, Op::mul, Op::div, Op::neg, Op::max, Op::min, Op::sqrt);
    const Value& x = values[*rc::gen::inRange<std::size_t>(0, values.size())];
    const Value& y = values[*rc::gen::inRange<std::size_t>(0, values.size())];
    Value r{R(T(0)), 0, 0};
    switch (op) {
      case Op::add:
        r = {x.running + y.running, x.exact + y.exact, rounded(x.other + y.other)};
        break;
      case Op::sub:
        r = {x.running - y.running, x.exact - y.exact, rounded(x.other - y.other)};
        break;
      case Op::mul:
        r = {x.running * y.running, x.exact * y.exact, rounded(x.other * y.other)};
        break;
      case Op::div:
        if (y.exact == 0 || y.other == 0) continue;
        r = {x.running / y.running, x.exact / y.exact, rounded(x.other / y.other)};
        break;
      case Op::neg: r = {-x.running, -x.exact, -x.other}; break;
      case Op::max:
        r = {max(x.running, y.running), std::max(x.exact, y.exact), std::max(x.other, y.other)};
        break;
      case Op::min:
        r = {min(x.running, y.running), std::min(x.exact, y.exact), std::min(x.other, y.other)};
        break;
      case Op::sqrt: {
        // Irrational in general: checked, not kept. sqrt(exact) lies in [v - e, v + e] iff
        // (v - e)^2 <= exact <= (v + e)^2 (the lower end only where v - e > 0).
        if (x.exact < 0 || !(x.running.v >= T(0))) continue;
        const R s = sqrt(x.running);
        if (!std::isfinite(s.e) || !std::isfinite(double(s.v))) continue;
        const mpq_class hi = rational(double(s.v)) + rational(s.e);
        const mpq_class lo = rational(double(s.v)) - rational(s.e);
        RC_ASSERT(x.exact <= hi * hi);
        RC_ASSERT(lo <= 0 || lo * lo <= x.exact);
        continue;
      }
    }
    if (!std::isfinite(r.running.e) || !std::isfinite(double(r.running.v))) continue;
    const mpq_class v = rational(double(r.running.v));
    RC_LOG() << "op " << int(op) << ": " << double(x.running.v) << " (" << x.running.e << "), "
             << double(y.running.v) << " (" << y.running.e << ") -> " << double(r.running.v) << " ("
             << r.running.e << "), exact " << r.exact.get_d() << "\n";
    RC_ASSERT(within(v, r.exact, r.running.e));
    if constexpr (E == Evaluation::contracted) RC_ASSERT(within(v, r.other, r.running.e));
    values.push_back(r);
  }
}

RC_GTEST_PROP(RunningError, EachRuleBoundsTheExactValueFloat, ()) {
  check_chain<float, Evaluation::as_written>();
}
RC_GTEST_PROP(RunningError, EachRuleBoundsTheExactValueDouble, ()) {
  check_chain<double, Evaluation::as_written>();
}
RC_GTEST_PROP(RunningError, TheContractedRadiusHoldsEveryRoundingFloat, ()) {
  check_chain<float, Evaluation::contracted>();
}
RC_GTEST_PROP(RunningError, TheContractedRadiusHoldsEveryRoundingDouble, ()) {
  check_chain<double, Evaluation::contracted>();
}

// A value's bound against exact arithmetic where the arithmetic cancels: (1 + 2^-20) - 1
// in float keeps all its error, 2^-20 u relative to the operands, as an absolute one.
TEST(RunningError, CancellationKeepsTheOperandsError) {
  using R = Running<float>;
  const R third = R(1.0f) / R(3.0f);  // rounded: e = u / 3 or so
  const R d = (R(1.0f) + third) - R(1.0f);
  EXPECT_GT(d.e, third.e);                                   // the sum's rounding is added
  EXPECT_LE(d.e, 3 * unit_roundoff<float>);                  // and no more than a few u of 1
  EXPECT_EQ(R(0.5f).e, 0.0);                                 // an input is exact
  EXPECT_EQ((R(0.5f) * R(0.0f)).e, 0.0);                     // a product with an exact zero too
  EXPECT_EQ((R(2.0f) / R(R(1e-30f).v, 1e-29)).e, INFINITY);  // a divisor that may be 0
}

TEST(RunningError, AnExactTestLeftOpenMakesThePathUncertain) {
  using R = Running<double>;
  {
    const PathCheck path;
    EXPECT_TRUE(R(1.0) == R(1.0));
    EXPECT_FALSE(R(1.0) == R(2.0));
    EXPECT_TRUE(path.certain());
  }
  {
    const PathCheck path;
    const R a = R(0.1) * R(0.3) - R(0.1) * R(0.3);  // 0, with a bound > 0
    EXPECT_TRUE(a == R(0.0));
    EXPECT_FALSE(path.certain());
  }
  {
    const PathCheck path;
    const R tiny(1e-20, 1e-19);
    EXPECT_FALSE(tiny == R(0.0));
    EXPECT_FALSE(path.certain());
  }
}

// A family's generated classes (those with a secondary class list it apart).
template <class Spec>
constexpr const auto& generated_classes() {
  if constexpr (requires { Spec::generated_classes; }) {
    return Spec::generated_classes;
  } else {
    return Spec::classes;
  }
}

// The kernel evaluated on Running is the kernel: same hit, same t bit for bit, on the
// first cases of every generated class of its family (both scalars).
template <class Spec, class T>
void same_as_kernel(std::uint64_t cases) {
  for (const auto& rk : Spec::running_kernels) {
    const std::remove_cvref_t<decltype(Spec::variants[0])>* variant = nullptr;
    for (const auto& v : Spec::variants)
      if (v.name == rk.name) variant = &v;
    ASSERT_NE(variant, nullptr) << rk.name << " is not a variant of " << Spec::name;
    using R = Running<T>;
    for (const auto cls : generated_classes<Spec>()) {
      for (std::uint64_t i = 0; i < cases; ++i) {
        const auto c = Spec::template generate<T>(1, cls, i);
        const auto k = variant->template kernel<T>()(c.ray, Spec::primitive(c));
        const auto r = rk.template kernel<T, Evaluation::as_written>()(
            geom::convert<R>(c.ray), geom::convert<R>(Spec::primitive(c)));
        ASSERT_EQ(k.hit, r.hit) << rk.name << " " << cls << " " << i;
        if (k.hit) {
          ASSERT_TRUE(same_bits(k.t, r.t.v)) << rk.name << " " << cls << " " << i;
        }
      }
    }
  }
}

TEST(RunningError, SphereKernelsOnRunningAreTheKernels) {
  same_as_kernel<verify::SphereSpec, float>(2000);
  same_as_kernel<verify::SphereSpec, double>(2000);
}
TEST(RunningError, QuadricKernelsOnRunningAreTheKernels) {
  same_as_kernel<verify::QuadricSpec, float>(2000);
  same_as_kernel<verify::QuadricSpec, double>(2000);
}
TEST(RunningError, CylinderKernelOnRunningIsTheKernel) {
  same_as_kernel<verify::CylinderSpec, float>(2000);
  same_as_kernel<verify::CylinderSpec, double>(2000);
}
template <class T>
void buss_same_as_kernel() {
  using R = Running<T>;
  for (const auto cls : verify::TriangleSpec::generated_classes) {
    for (std::uint64_t i = 0; i < 1000; ++i) {
      const auto c = verify::TriangleSpec::generate<T>(1, cls, i);
      for (const auto& tri : c.triangles) {
        const auto k = buss(c.ray, tri);
        const auto r = buss(geom::convert<R>(c.ray), geom::convert<R>(tri));
        ASSERT_EQ(k.hit, r.hit) << cls << " " << i;
        if (!k.hit) continue;
        ASSERT_TRUE(same_bits(k.t, r.t.v) && same_bits(k.b0, r.b0.v) && same_bits(k.b1, r.b1.v) &&
                    same_bits(k.b2, r.b2.v))
            << cls << " " << i;
      }
    }
  }
}
TEST(RunningError, BussOnRunningIsBuss) {
  buss_same_as_kernel<float>();
  buss_same_as_kernel<double>();
}

// Every variant that states a running accuracy claim (the correct kernels, the wrong ones
// imitating them, their FMA twins) gets a measure for it.
template <class Spec, class T, class Variants>
void measured(const Variants& variants) {
  for (const auto& v : variants) {
    for (const auto& claim : v.claims) {
      if (claim.name != claims::t_accuracy_running.name &&
          claim.name != claims::b_accuracy_running.name)
        continue;
      bool found = false;
      for (const auto& hook : Spec::template accuracy_checks_for<T>(v))
        found = found || (hook.counter == claim.counter && hook.measure != nullptr);
      EXPECT_TRUE(found) << v.name << " states " << claim.name << " without a measure";
    }
  }
}
template <class Spec>
void every_running_claim_measured() {
  measured<Spec, float>(Spec::variants);
  measured<Spec, double>(Spec::variants);
  measured<Spec, float>(Spec::wrong_variants);
  measured<Spec, double>(Spec::wrong_variants);
  measured<Spec, float>(fma::twins<Spec::variants>);
  measured<Spec, double>(fma::twins<Spec::variants>);
}
TEST(RunningError, EveryRunningClaimHasItsMeasure) {
  every_running_claim_measured<verify::SphereSpec>();
  every_running_claim_measured<verify::QuadricSpec>();
  every_running_claim_measured<verify::CylinderSpec>();
  every_running_claim_measured<verify::TriangleSpec>();
}

}  // namespace
}  // namespace rayrobust::kernels::error_bound
