#include "oracle/exact_rounding.hpp"

#include <mpfr.h>

#include <limits>
#include <stdexcept>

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

}  // namespace rayrobust::oracle
