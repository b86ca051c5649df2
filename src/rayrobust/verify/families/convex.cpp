// The convex family's registration.
#include "rayrobust/verify/families/convex.hpp"

#include "rayrobust/verify/family_impl.hpp"

namespace rayrobust::verify {

static_assert(FamilySpec<ConvexSpec>);

const Family& convex_family() {
  static const FamilyImpl<ConvexSpec> family;
  return family;
}

}  // namespace rayrobust::verify
