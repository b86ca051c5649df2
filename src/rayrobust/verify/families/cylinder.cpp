// The cylinder family's registration.
#include "rayrobust/verify/families/cylinder.hpp"

#include "rayrobust/verify/family_impl.hpp"

namespace rayrobust::verify {

static_assert(FamilySpec<CylinderSpec>);

const Family& cylinder_family() {
  static const FamilyImpl<CylinderSpec> family;
  return family;
}

}  // namespace rayrobust::verify
