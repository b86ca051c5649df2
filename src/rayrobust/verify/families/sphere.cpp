// The sphere family's registration.
#include "rayrobust/verify/families/sphere.hpp"

#include "rayrobust/verify/family_impl.hpp"
#include "rayrobust/verify/secondary/sphere.hpp"

namespace rayrobust::verify {

static_assert(FamilySpec<SphereSpec>);

const Family& sphere_family() {
  static const FamilyImpl<SphereSpec> family;
  return family;
}

}  // namespace rayrobust::verify
