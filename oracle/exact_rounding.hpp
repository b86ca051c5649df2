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

}  // namespace rayrobust::oracle
