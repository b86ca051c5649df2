// The hand-made cases of convex_oracle_test.cpp, for the independent oracle.
#define RAYROBUST_CONVEX_MP
#include "convex_oracle_test.cpp"
