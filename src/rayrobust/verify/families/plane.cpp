// The plane and line families' registration.
#include "rayrobust/verify/families/plane.hpp"

#include "rayrobust/verify/family_impl.hpp"

namespace rayrobust::verify {

static_assert(FamilySpec<RayPlaneSpec>);
static_assert(FamilySpec<LinePlaneSpec>);

const Family& plane_family() {
  static const FamilyImpl<RayPlaneSpec> family;
  return family;
}

const Family& line_family() {
  static const FamilyImpl<LinePlaneSpec> family;
  return family;
}

}  // namespace rayrobust::verify
