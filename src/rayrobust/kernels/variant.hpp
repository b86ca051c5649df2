// Variants: a kernel of some family for float and double, with its claims; and the
// family-neutral view of one. Each family lists its variants in
// kernels/<family>_variants.hpp; registry.hpp includes them all.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>
#include <type_traits>

#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/claim.hpp"

namespace rayrobust::kernels {

// What every variant states about itself, whatever its family.
struct VariantInfo {
  std::string_view name;
  std::span<const Claim> claims;
  // For deliberately wrong variants: the correct variant it imitates, its
  // defect, and the claim (of the imitated variant) the verifier must find broken.
  std::string_view imitates{};
  std::string_view defect{};
  std::string_view breaks{};
  // The build the kernels come from: "" for the normal one (the kernels' floating-point
  // model, cmake/FloatingPointModel.cmake), "fma" for the FMA build (`name` ends in "@fma").
  std::string_view build{};
  // A variant whose name does not start with its family's (a plugin's, `<plugin>:<kernel>`,
  // plugin/plugin.hpp) names it here.
  std::string_view family_name{};
  // Whether it has a kernel in each scalar (a plugin's kernel may have one only).
  bool has_float = true, has_double = true;
  // The plugin it comes from (its path, as given to --plugin): such a kernel runs in worker
  // processes (verify/isolation.hpp), and its cases replay with --plugin this path.
  std::string_view plugin{};
  std::string_view plugin_version{};  // the plugin's own words (rayrobust_plugin.version)
  // A plugin's kernel sees the ray's t_min and t_max only (plugin ABI 1): of the epsilon
  // policies it obeys those that set t_min or move the ray's origin, not the ones that
  // change the kernel's own tests (policy::changes_kernel_tests).
  bool t_min_only = false;
  // Whether its hits report the family's surface parameters (a triangle's barycentrics);
  // where not, they are not judged.
  bool reports_parameters = true;
  // Whether it answers for a whole scene of primitives at once (a plugin's scene kernel):
  // a mesh case is then one call over the mesh, not one call per triangle.
  bool scene = false;

  constexpr bool deliberately_wrong() const { return !imitates.empty(); }
  constexpr std::string_view family() const {
    return family_name.empty() ? name.substr(0, name.find('.')) : family_name;
  }
  constexpr bool has_scalar(std::string_view scalar) const {
    return scalar == "float" ? has_float : has_double;
  }
};

// The kernel types of a family whose kernels take a ray and one primitive: the plain
// form, and the bounded form that epsilon policies run (kernels::Bounds).
template <template <class> class Hit, template <class> class Primitive>
struct KernelTypes {
  template <class T>
  using Plain = Hit<T> (*)(const geom::Ray<T>&, const Primitive<T>&);
  template <class T>
  using Bounded = Hit<T> (*)(const geom::Ray<T>&, const Primitive<T>&, const Bounds<T>&);
};
// The bounded form of a family whose kernels have none.
template <class T>
using NoBounds = std::nullptr_t;

// The scene form of a family's kernel type Hit (*)(const Ray<T>&, const Primitive&): each of
// `rays` against all of `primitives` at once under `bounds`, over one scene built once for
// them all: its nearest hit in hits[i] and the primitive it hit in indices[i] (both
// rays.size() long). A mesh case is one ray; the mesh level asks a unit's rays. Only plugins'
// scene kernels have it.
template <class Kernel>
struct SceneKernelOf;
template <class Hit, class T, class Primitive>
struct SceneKernelOf<Hit (*)(const geom::Ray<T>&, const Primitive&)> {
  using type = void (*)(std::span<const geom::Ray<T>> rays, std::span<const Primitive>,
                        const Bounds<T>&, Hit* hits, int* indices);
};

// The plain form of a kernel written with Bounds (its last parameter, defaulted to
// Bounds{}): the kernel called with Bounds{}, which is its unbounded path bit for bit
// (kernels/bounds.hpp). So a kernel is written once, and its two forms cannot drift.
template <auto kernel>
struct Unbounded;
template <class Hit, class T, class Primitive,
          Hit (*kernel)(const geom::Ray<T>&, const Primitive&, const Bounds<T>&)>
struct Unbounded<kernel> {
  static constexpr Hit call(const geom::Ray<T>& ray, const Primitive& primitive) {
    return kernel(ray, primitive, Bounds<T>{});
  }
};

// The one of two values that belongs to the scalar T.
template <class T, class F, class D>
constexpr auto of(const F& for_float, const D& for_double) {
  if constexpr (std::is_same_v<T, float>) {
    return for_float;
  } else {
    return for_double;
  }
}

// A variant of one family: its kernel for float and for double, the same kernel taking
// Bounds where it has that form (null where not: the deliberately wrong variants, the
// families policies cannot defend, the FMA twins), and its info. One entry per kernel, so
// a kernel's policy sweeps cannot be lost to a second list.
template <template <class> class KernelPtr, template <class> class BoundedPtr = NoBounds>
struct Variant {
  template <class T>
  using Kernel = KernelPtr<T>;
  template <class T>
  using BoundedKernel = BoundedPtr<T>;
  static constexpr bool boundable = !std::is_same_v<BoundedPtr<float>, std::nullptr_t>;

  std::string_view name;
  KernelPtr<float> kernel_float;
  KernelPtr<double> kernel_double;
  BoundedPtr<float> bounded_float{};
  BoundedPtr<double> bounded_double{};
  std::span<const Claim> claims;
  std::string_view imitates{};
  std::string_view defect{};
  std::string_view breaks{};
  std::string_view build{};                                      // as in VariantInfo
  std::string_view family_name{};                                // as in VariantInfo
  std::string_view plugin{};                                     // as in VariantInfo
  std::string_view plugin_version{};                             // as in VariantInfo
  bool t_min_only = false;                                       // as in VariantInfo
  bool reports_parameters = true;                                // as in VariantInfo
  typename SceneKernelOf<KernelPtr<float>>::type scene_float{};  // null but for scene kernels
  typename SceneKernelOf<KernelPtr<double>>::type scene_double{};

  template <class T>
  constexpr auto scene() const {
    return of<T>(scene_float, scene_double);
  }
  template <class T>
  constexpr KernelPtr<T> kernel() const {
    return of<T>(kernel_float, kernel_double);
  }
  template <class T>
  constexpr BoundedPtr<T> bounded() const {
    return of<T>(bounded_float, bounded_double);
  }
  // In every scalar it has (a plugin's kernel may have one only).
  constexpr bool has_bounded() const {
    return (bounded_float != nullptr || bounded_double != nullptr) &&
           (bounded_float != nullptr || kernel_float == nullptr) &&
           (bounded_double != nullptr || kernel_double == nullptr);
  }
  constexpr bool deliberately_wrong() const { return !imitates.empty(); }
  constexpr VariantInfo info() const {
    VariantInfo v{name, claims, imitates, defect, breaks, build, family_name};
    v.has_float = kernel_float != nullptr;
    v.has_double = kernel_double != nullptr;
    v.plugin = plugin;
    v.plugin_version = plugin_version;
    v.t_min_only = t_min_only;
    v.reports_parameters = reports_parameters;
    v.scene = scene_float != nullptr || scene_double != nullptr;
    return v;
  }
};

// The variant type of a family whose kernels take a ray and one primitive, with the
// bounded form (policies can defend it) or without.
template <template <class> class Hit, template <class> class Primitive>
using BoundedVariant = Variant<KernelTypes<Hit, Primitive>::template Plain,
                               KernelTypes<Hit, Primitive>::template Bounded>;
template <template <class> class Hit, template <class> class Primitive>
using PlainVariant = Variant<KernelTypes<Hit, Primitive>::template Plain>;

}  // namespace rayrobust::kernels

// &f<float>, &f<double>: the two instantiations of one form.
#define RAYROBUST_BOTH(f) &f<float>, &f<double>
// A kernel written with Bounds: its plain form (Unbounded) and its bounded form.
#define RAYROBUST_KERNEL(f) \
  &Unbounded<&f<float>>::call, &Unbounded<&f<double>>::call, RAYROBUST_BOTH(f)
// A kernel with the plain form only.
#define RAYROBUST_PLAIN(f) RAYROBUST_BOTH(f), nullptr, nullptr
// A deliberately wrong variant that is a correct kernel with one defect switched on (its
// second template parameter, documented where the kernel defines it): the plain form only.
#define RAYROBUST_DEFECT(f, defect) \
  &Unbounded<&f<float, defect>>::call, &Unbounded<&f<double, defect>>::call, nullptr, nullptr
