// Exact rationals (GMP) to float or double, correctly rounded (to nearest, ties to
// even) through MPFR with the target's exponent range, so subnormal results are
// rounded once, as IEEE 754 does. (mpq_get_d truncates, and rounding to double
// first and then to float can round twice.)
#pragma once

#include <gmpxx.h>

namespace rayrobust::oracle {

double round_to_double(const mpq_class& q);
float round_to_float(const mpq_class& q);

// The exact e with 2^e <= |q| < 2^(e+1); q must be nonzero.
int floor_log2(const mpq_class& q);

// The two real numbers X + s sqrt(Z), s = -1 or +1, for rationals X and Z >= 0 (the
// roots of a quadratic). Signs against rationals are exact; roundings are correct (to
// nearest, ties to even, subnormals and overflow as IEEE 754), for any magnitude: an
// MPFR candidate (256 bits, the cancelling root through (X^2 - Z) / (X - s sqrt(Z))),
// then fixed up by exact comparisons with the midpoints between it and its
// neighbours in the target format. Not safe for concurrent use of one object (it
// caches candidates).
class QuadraticSurd {
 public:
  QuadraticSurd(const mpq_class& x, const mpq_class& z);  // throws if z < 0
  // X = xn / xd and Z = zn / zd with xd, zd > 0, not necessarily in lowest terms (no
  // gcd is ever taken on this path).
  QuadraticSurd(mpz_class xn, mpz_class xd, mpz_class zn, mpz_class zd);

  // X and Z in lowest terms.
  mpq_class x() const;
  mpq_class z() const;

  // The exact sign of X + s sqrt(Z) - m.
  int sign_minus(int s, const mpq_class& m) const;

  double to_double(int s) const;
  float to_float(int s) const;

 private:
  template <class T>
  T round(int s) const;
  template <class T>
  int sign_minus_midpoint(int s, T lo, T hi) const;
  int sign_minus_dyadic(int s, const mpz_class& m, long e) const;  // m 2^e
  double candidate(int s) const;

  mpz_class xn_, xd_, zn_, zd_, w_;  // w = zn xd^2
  mutable double candidate_[2];      // per s (index (s + 1) / 2); NaN until computed
};

// Shorthands: X + s sqrt(Z) correctly rounded.
double round_to_double(const mpq_class& x, int s, const mpq_class& z);
float round_to_float(const mpq_class& x, int s, const mpq_class& z);

}  // namespace rayrobust::oracle
