// The fixed-width integers of oracle/fixed_ring.hpp (fixed::Exact) against GMP's mpz on
// random operands of every sign and of magnitudes up to each type's bound, including the
// bound's edges: sums, differences, negation, products of each width the oracles use, the
// order, and the conversion to fixed::Int.
#include "oracle/fixed_ring.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstdint>
#include <vector>

namespace fx = rayrobust::oracle::fixed;

namespace {

template <int B>
mpz_class to_mpz(const fx::Exact<B>& x) {
  const fx::Int i = fx::to_int(x);
  mpz_t v;
  mpz_roinit_n(v, i.d, i.size);
  return mpz_class(v);
}

// A random Exact<B>: a magnitude of a random bit length up to B (often B itself, or 0),
// each bit random, then a random sign.
template <int B>
rc::Gen<fx::Exact<B>> exact() {
  return rc::gen::apply(
      [](int length, std::vector<std::uint64_t> words, bool negative) {
        fx::Exact<B> x{};
        for (int i = 0; i < x.n; ++i) {
          const int low = 64 * i;
          if (low >= length) break;
          std::uint64_t w = words[std::size_t(i)];
          if (length - low < 64) w &= (std::uint64_t{1} << (length - low)) - 1;
          x.d[i] = w;
        }
        return negative ? -x : x;
      },
      rc::gen::weightedOneOf<int>(
          {{1, rc::gen::just(0)}, {2, rc::gen::just(B)}, {6, rc::gen::inRange(1, B + 1)}}),
      rc::gen::container<std::vector<std::uint64_t>>(std::size_t(fx::Exact<B>::n),
                                                     rc::gen::arbitrary<std::uint64_t>()),
      rc::gen::arbitrary<bool>());
}

template <int A, int B>
void check_pair() {
  const auto a = *exact<A>(), b = *exact<B>();
  const mpz_class x = to_mpz(a), y = to_mpz(b);
  RC_ASSERT(abs(x) < mpz_class(1) << A);
  RC_ASSERT(to_mpz(a + b) == x + y);
  RC_ASSERT(to_mpz(a - b) == x - y);
  RC_ASSERT(to_mpz(-a) == -x);
  RC_ASSERT(to_mpz(a * b) == x * y);
  RC_ASSERT((a < b) == (x < y));
  // The conversion agrees with Int's own arithmetic.
  RC_ASSERT((fx::to_int(a * b) - fx::to_int(a) * fx::to_int(b)).sign() == 0);
}

}  // namespace

// The widths of the triangle's quantities: inputs (120), differences (121), cross
// products (243), volumes and t's numerator (366), the normal (245).
RC_GTEST_PROP(FixedExact, InputTimesInput, ()) { check_pair<120, 120>(); }
RC_GTEST_PROP(FixedExact, DifferenceTimesDifference, ()) { check_pair<121, 121>(); }
RC_GTEST_PROP(FixedExact, InputTimesCross, ()) { check_pair<120, 243>(); }
RC_GTEST_PROP(FixedExact, NormalTimesNormal, ()) { check_pair<245, 245>(); }
RC_GTEST_PROP(FixedExact, OddWidths, ()) { check_pair<63, 129>(); }

// Lifting a double onto the case's scale gives the double's value over 2^E exactly.
RC_GTEST_PROP(FixedExact, LiftIsExact, ()) {
  const double small = *rc::gen::inRange(-1000000, 1000000) / 1024.0;
  const double x = std::ldexp(*rc::gen::inRange(-(1 << 30), 1 << 30), *rc::gen::inRange(-40, 40));
  fx::Scale scale;
  scale.add(small);
  scale.add(x);
  RC_PRE(scale.fits());
  const int e = scale.exponent();
  for (const double v : {small, x}) {
    mpq_class expected(v);
    expected /= e >= 0 ? mpq_class(mpz_class(1) << e) : mpq_class(1, 1);
    if (e < 0) expected *= mpq_class(mpz_class(1) << -e);
    RC_ASSERT(mpq_class(to_mpz(scale.lift(v))) == expected);
  }
}
