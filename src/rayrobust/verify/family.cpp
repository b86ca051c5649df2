#include "rayrobust/verify/family.hpp"

#include <algorithm>

#include "rayrobust/verify/families/aabb.hpp"
#include "rayrobust/verify/family_impl.hpp"

namespace rayrobust::verify {

const Family& triangle_family();
const Family& sphere_family();
const Family& plane_family();
const Family& line_family();
const Family& quadric_family();
const Family& convex_family();
const Family& cylinder_family();

static_assert(FamilySpec<AabbSpec>);

const Family& aabb_family() {
  static const FamilyImpl<AabbSpec> family;
  return family;
}

bool Family::has_class(std::string_view cls) const {
  const auto c = classes();
  return std::find(c.begin(), c.end(), cls) != c.end();
}

std::span<const Family* const> families() {
  static const Family* const list[] = {&triangle_family(), &sphere_family(), &plane_family(),
                                       &line_family(), &quadric_family(), &convex_family(), &cylinder_family(),
                                       &aabb_family()};
  return list;
}

const Family* find_family(std::string_view name) {
  for (const auto* f : families())
    if (f->name() == name) return f;
  return nullptr;
}

std::vector<kernels::VariantInfo> all_variants(bool include_wrong, bool include_fma) {
  std::vector<kernels::VariantInfo> out;
  for (const auto* f : families())
    for (const auto& v : f->variants())
      if ((include_wrong || !v.deliberately_wrong()) && (include_fma || v.build.empty()))
        out.push_back(v);
  return out;
}

const kernels::VariantInfo* find_variant(std::string_view name) {
  static const auto every = all_variants(true, true);
  for (const auto& v : every)
    if (v.name == name) return &v;
  return nullptr;
}

}  // namespace rayrobust::verify
