#!/usr/bin/env bash
# The FMA build (src/rayrobust/fma/fma_kernels.cpp) is isolated from the rest of the
# program: every global symbol of its object file is named in the namespace
# rayrobust_fma_build (its kernels, or standard templates instantiated over its types),
# except the one exported table, rayrobust::fma::erased_variants; and it has no dynamic
# initialisation, which would run FMA-built code at start-up on any CPU. A standard
# library function emitted there out of line (std::sqrt(float), say) would be a symbol
# that the linker may choose for the whole program: it fails this test.
# Usage: fma_symbols_test.sh NM OBJECT
set -u
. "$(dirname "$0")/../support/checks.sh"  # need_args, pass, fail, $failures

need_args 2 "NM OBJECT" "$@"
NM=$1
OBJ=$2
exported=_ZN9rayrobust3fma15erased_variantsE

symbols=$("$NM" --defined-only "$OBJ") || { fail "$NM cannot read $OBJ"; exit 1; }
shared=$(printf '%s\n' "$symbols" | awk -v exported="$exported" '
  $2 ~ /^[a-z]$/ && $2 != "u" && $2 != "v" && $2 != "w" { next }  # local symbols
  { name = $3; sub(/^__odr_asan\./, "", name) }  # ODR indicators of AddressSanitizer
  name ~ /19rayrobust_fma_build/ { next }
  name == exported { next }
  { print $2, $3 }')
if [ -z "$shared" ]; then
  pass "every global symbol of the FMA build is its own (or $exported)"
else
  fail "the FMA build defines symbols it may share with the rest of the program:"
  printf '%s\n' "$shared" | while read -r type name; do
    echo "#   $type $(printf '%s' "$name" | c++filt 2>/dev/null || printf '%s' "$name")"
  done
fi
if printf '%s\n' "$symbols" | grep -q '_GLOBAL__sub_I_'; then
  fail "the FMA build has dynamic initialisation (a _GLOBAL__sub_I_ function)"
else
  pass "the FMA build has no dynamic initialisation"
fi
if printf '%s\n' "$symbols" | grep -Eq " [DR] $exported\$"; then
  pass "the FMA build exports $exported"
else
  fail "the FMA build does not define $exported"
fi
[ "$failures" -eq 0 ]
