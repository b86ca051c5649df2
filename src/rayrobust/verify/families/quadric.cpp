// The quadric family's registration.
#include "rayrobust/verify/families/quadric.hpp"

#include "rayrobust/verify/family_impl.hpp"

namespace rayrobust::verify {

static_assert(FamilySpec<QuadricSpec>);

const Family& quadric_family() {
  static const FamilyImpl<QuadricSpec> family;
  return family;
}

}  // namespace rayrobust::verify
