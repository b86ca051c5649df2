#include "oracle/exact_rounding.hpp"

#include <mpfr.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

namespace rayrobust::oracle {
namespace {

// MPFR writes x = m 2^e with 1/2 <= m < 1, so the IEEE format with p digits, minimum
// normal exponent emin_ieee and maximum exponent emax_ieee (C's DIG/MIN_EXP/MAX_EXP
// conventions already use m in [1/2, 1)) has its smallest subnormal at
// 2^(MIN_EXP - p), that is, MPFR exponent MIN_EXP - p + 1.
template <class T>
T round_to(const mpq_class& q) {
  using L = std::numeric_limits<T>;
  const mpfr_exp_t saved_emin = mpfr_get_emin(), saved_emax = mpfr_get_emax();
  mpfr_set_emin(L::min_exponent - L::digits + 1);
  mpfr_set_emax(L::max_exponent);
  mpfr_t x;
  mpfr_init2(x, L::digits);
  int inexact = mpfr_set_q(x, q.get_mpq_t(), MPFR_RNDN);
  inexact = mpfr_check_range(x, inexact, MPFR_RNDN);
  mpfr_subnormalize(x, inexact, MPFR_RNDN);
  T result;
  if constexpr (sizeof(T) == sizeof(float)) {
    result = mpfr_get_flt(x, MPFR_RNDN);
  } else {
    result = mpfr_get_d(x, MPFR_RNDN);
  }
  mpfr_clear(x);
  mpfr_set_emin(saved_emin);
  mpfr_set_emax(saved_emax);
  return result;
}

}  // namespace

double round_to_double(const mpq_class& q) { return round_to<double>(q); }
float round_to_float(const mpq_class& q) { return round_to<float>(q); }

int floor_log2(const mpq_class& q) {
  if (sgn(q) == 0) throw std::domain_error("floor_log2 of zero");
  mpz_class a = abs(q.get_num());
  mpz_class b = q.get_den();
  // 2^(na-1) <= a < 2^na and 2^(nb-1) <= b < 2^nb, so log2(a/b) is in (e-1, e+1).
  const long e = static_cast<long>(mpz_sizeinbase(a.get_mpz_t(), 2)) -
                 static_cast<long>(mpz_sizeinbase(b.get_mpz_t(), 2));
  if (e >= 0) {
    b <<= static_cast<mp_bitcnt_t>(e);
  } else {
    a <<= static_cast<mp_bitcnt_t>(-e);
  }
  return static_cast<int>(a < b ? e - 1 : e);
}

// --- QuadraticSurd ------------------------------------------------------------------
namespace {

int sign3(int c) { return (c > 0) - (c < 0); }

// The last bit of the significand (infinities and zeros count as even, as IEEE's
// ties-to-even does at the overflow threshold and at zero).
template <class T>
bool is_even(T c) {
  if constexpr (sizeof(T) == sizeof(std::uint32_t)) {
    return (std::bit_cast<std::uint32_t>(c) & 1u) == 0;
  } else {
    static_assert(sizeof(T) == sizeof(std::uint64_t));
    return (std::bit_cast<std::uint64_t>(c) & 1u) == 0;
  }
}

}  // namespace

QuadraticSurd::QuadraticSurd(const mpq_class& x, const mpq_class& z)
    : QuadraticSurd(x.get_num(), x.get_den(), z.get_num(), z.get_den()) {}

QuadraticSurd::QuadraticSurd(mpz_class xn, mpz_class xd, mpz_class zn, mpz_class zd)
    : xn_(std::move(xn)), xd_(std::move(xd)), zn_(std::move(zn)), zd_(std::move(zd)) {
  if (sgn(xd_) <= 0 || sgn(zd_) <= 0)
    throw std::invalid_argument("QuadraticSurd: denominators must be positive");
  if (sgn(zn_) < 0) throw std::domain_error("QuadraticSurd: sqrt of a negative rational");
  w_ = zn_ * xd_ * xd_;
  candidate_[0] = candidate_[1] = std::numeric_limits<double>::quiet_NaN();
}

mpq_class QuadraticSurd::x() const {
  mpq_class q(xn_, xd_);
  q.canonicalize();
  return q;
}

mpq_class QuadraticSurd::z() const {
  mpq_class q(zn_, zd_);
  q.canonicalize();
  return q;
}

int QuadraticSurd::sign_minus(int s, const mpq_class& m) const {
  const mpq_class a = x() - m;
  const int sa = sgn(a);
  if (sgn(zn_) == 0) return sa;
  if (s > 0 && sa >= 0) return 1;
  if (s < 0 && sa <= 0) return -1;
  // a and s sqrt(Z) have opposite signs: compare their magnitudes through squares.
  const int c = sign3(cmp(mpq_class(a * a), z()));
  return s > 0 ? -c : c;
}

// sign(X + s sqrt(Z) - m 2^e) for Z > 0, in integers: with A = X - m 2^e = n / d,
// d = xd 2^max(0, -e), compare A^2 = n^2 / d^2 with Z = zn / zd.
int QuadraticSurd::sign_minus_dyadic(int s, const mpz_class& m, long e) const {
  mpz_class n;
  mp_bitcnt_t shift = 0;
  if (e >= 0) {
    n = m * xd_;
    n <<= static_cast<mp_bitcnt_t>(e);
    n = xn_ - n;
  } else {
    shift = static_cast<mp_bitcnt_t>(-e);
    n = xn_ << shift;
    n -= m * xd_;
  }
  const int sa = sgn(n);
  if (s > 0 && sa >= 0) return 1;
  if (s < 0 && sa <= 0) return -1;
  const mpz_class lhs = n * n * zd_;
  const mpz_class rhs = w_ << (2 * shift);
  const int c = sign3(cmp(lhs, rhs));  // sign(A^2 - Z)
  return s > 0 ? -c : c;
}

// sign(X + s sqrt(Z) - (lo + hi) / 2) for neighbours lo < hi of T, one of which may be
// infinite: it then stands for 2^max_exponent (with its sign), the next value of an
// unbounded exponent range, so the midpoint is the IEEE overflow threshold.
template <class T>
int QuadraticSurd::sign_minus_midpoint(int s, T lo, T hi) const {
  using L = std::numeric_limits<T>;
  const double top_spacing = std::ldexp(1.0, L::max_exponent - L::digits);
  double base, spacing;
  int dir;
  if (std::isinf(hi)) {
    base = lo, spacing = top_spacing, dir = 1;
  } else if (std::isinf(lo)) {
    base = hi, spacing = top_spacing, dir = -1;
  } else {
    base = lo, spacing = static_cast<double>(hi) - static_cast<double>(lo), dir = 1;  // exact
  }
  // The midpoint is m 2^e with e = log2(spacing) - 1; base / 2^e is an even integer
  // of at most 55 bits, exact in a double.
  const int e = std::ilogb(spacing) - 1;
  mpz_class m(std::ldexp(base, -e));
  m += dir;
  return sign_minus_dyadic(s, m, e);
}

// A double near X + s sqrt(Z) (within an ulp or so), cached per s.
double QuadraticSurd::candidate(int s) const {
  double& cached = candidate_[(s + 1) / 2];
  if (!std::isnan(cached)) return cached;
  // The widest exponent range: intermediate values may reach 2^(+-4000) and more.
  const mpfr_exp_t saved_emin = mpfr_get_emin(), saved_emax = mpfr_get_emax();
  mpfr_set_emin(mpfr_get_emin_min());
  mpfr_set_emax(mpfr_get_emax_max());
  mpfr_t r, t;
  mpfr_init2(r, 256);
  mpfr_init2(t, 256);
  mpfr_set_z(t, zn_.get_mpz_t(), MPFR_RNDN);
  mpfr_div_z(t, t, zd_.get_mpz_t(), MPFR_RNDN);
  mpfr_sqrt(t, t, MPFR_RNDN);
  if (s < 0) mpfr_neg(t, t, MPFR_RNDN);
  mpfr_set_z(r, xn_.get_mpz_t(), MPFR_RNDN);
  mpfr_div_z(r, r, xd_.get_mpz_t(), MPFR_RNDN);
  const int sx = sgn(xn_);
  if (sx == 0 || sx == s) {  // no cancellation
    mpfr_add(r, r, t, MPFR_RNDN);
  } else {
    // X + s sqrt(Z) = (X^2 - Z) / (X - s sqrt(Z)): the denominator has no cancellation
    // and X^2 - Z = (xn^2 zd - zn xd^2) / (xd^2 zd) exactly.
    mpfr_sub(t, r, t, MPFR_RNDN);
    const mpz_class num = xn_ * xn_ * zd_ - w_, den = xd_ * xd_ * zd_;
    mpfr_set_z(r, num.get_mpz_t(), MPFR_RNDN);
    mpfr_div_z(r, r, den.get_mpz_t(), MPFR_RNDN);
    mpfr_div(r, r, t, MPFR_RNDN);
  }
  cached = mpfr_get_d(r, MPFR_RNDN);
  mpfr_clear(r);
  mpfr_clear(t);
  mpfr_set_emin(saved_emin);
  mpfr_set_emax(saved_emax);
  return cached;
}

template <class T>
T QuadraticSurd::round(int s) const {
  if (s != 1 && s != -1) throw std::invalid_argument("QuadraticSurd: s must be -1 or +1");
  if (sgn(zn_) == 0) return round_to<T>(x());
  constexpr T inf = std::numeric_limits<T>::infinity();
  // A candidate within an ulp or so (a double's error is far below a float's ulp, and
  // the fix-up corrects whatever double rounding did); then step towards the value
  // while it lies beyond a midpoint, or on one with c odd.
  T c = static_cast<T>(candidate(s));
  for (int steps = 0;; ++steps) {
    if (steps > 64) throw std::logic_error("QuadraticSurd: the rounding fix-up did not converge");
    if (c != inf) {
      const T up = std::nextafter(c, inf);
      const int above = sign_minus_midpoint(s, c, up);
      if (above > 0 || (above == 0 && !is_even(c))) {
        c = up;
        continue;
      }
    }
    if (c != -inf) {
      const T down = std::nextafter(c, -inf);
      const int below = sign_minus_midpoint(s, down, c);
      if (below < 0 || (below == 0 && !is_even(c))) {
        c = down;
        continue;
      }
    }
    break;
  }
  if (c == 0) c = sign_minus_dyadic(s, mpz_class(0), 0) < 0 ? -T(0) : T(0);
  if constexpr (sizeof(T) == sizeof(double)) candidate_[(s + 1) / 2] = c;  // the best one
  return c;
}

double QuadraticSurd::to_double(int s) const { return round<double>(s); }
float QuadraticSurd::to_float(int s) const { return round<float>(s); }

double round_to_double(const mpq_class& x, int s, const mpq_class& z) {
  return QuadraticSurd(x, z).to_double(s);
}
float round_to_float(const mpq_class& x, int s, const mpq_class& z) {
  return QuadraticSurd(x, z).to_float(s);
}

}  // namespace rayrobust::oracle
