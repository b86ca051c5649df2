// Anchors the rayrobust_oracle_mp library; the helpers live in mp_exact.hpp.
#include "oracle/mp_exact.hpp"
