#include "rayrobust/plugin/plugin.hpp"

#include <dlfcn.h>
#include <rayrobust/plugin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/extra_variants.hpp"
#include "rayrobust/verify/progress.hpp"
#include "rayrobust_family_specs.hpp"  // every family spec (cmake/Families.cmake)

namespace rayrobust::plugin {
namespace {

// The C struct of each primitive in each scalar. The geom types have the same members in
// the same order (checked below), so a primitive is copied into its C struct byte for byte.
template <class P>
struct CPrimitive;
#define RAYROBUST_C_PRIMITIVE(geom_type, c_name) \
  template <>                                    \
  struct CPrimitive<geom::geom_type<float>> {    \
    using type = rayrobust_##c_name##_f;         \
  };                                             \
  template <>                                    \
  struct CPrimitive<geom::geom_type<double>> {   \
    using type = rayrobust_##c_name##_d;         \
  };
RAYROBUST_C_PRIMITIVE(Triangle, triangle)
RAYROBUST_C_PRIMITIVE(Sphere, sphere)
RAYROBUST_C_PRIMITIVE(Plane, plane)
RAYROBUST_C_PRIMITIVE(Quadric, quadric)
RAYROBUST_C_PRIMITIVE(ConvexPolyhedron, convex)
RAYROBUST_C_PRIMITIVE(Cylinder, cylinder)
RAYROBUST_C_PRIMITIVE(Aabb, aabb)
RAYROBUST_C_PRIMITIVE(Obb, obb)
RAYROBUST_C_PRIMITIVE(Kdop, kdop)
RAYROBUST_C_PRIMITIVE(BezierPatch, bezier)
RAYROBUST_C_PRIMITIVE(BilinearPatch, bilinear)
#undef RAYROBUST_C_PRIMITIVE

template <class T>
constexpr bool same_layout() {
  using P = geom::ConvexPolyhedron<T>;
  using C = typename CPrimitive<P>::type;
  return offsetof(P, offset) == offsetof(C, offset) && offsetof(P, count) == offsetof(C, count) &&
         P::max_faces == RAYROBUST_MAX_FACES;
}
static_assert(same_layout<float>() && same_layout<double>());
template <class T>
constexpr bool same_kdop_layout() {
  using P = geom::Kdop<T>;
  using C = typename CPrimitive<P>::type;
  return offsetof(P, lo) == offsetof(C, lo) && offsetof(P, hi) == offsetof(C, hi) &&
         P::max_slabs == 13;
}
static_assert(same_kdop_layout<float>() && same_kdop_layout<double>());
template <class T>
constexpr bool same_bezier_layout() {
  using P = geom::BezierPatch<T>;
  using C = typename CPrimitive<P>::type;
  return offsetof(P, degree_u) == offsetof(C, degree_u) &&
         offsetof(P, degree_v) == offsetof(C, degree_v) && offsetof(P, net) == offsetof(C, p) &&
         P::max_degree == RAYROBUST_MAX_BEZIER_DEGREE;
}
static_assert(same_bezier_layout<float>() && same_bezier_layout<double>());

template <class T>
using CRay = std::conditional_t<std::is_same_v<T, float>, rayrobust_ray_f, rayrobust_ray_d>;
template <class T>
using CHit = std::conditional_t<std::is_same_v<T, float>, rayrobust_hit_f, rayrobust_hit_d>;

// A family's kernel pointer type, Hit (*)(const Ray<T>&, const Primitive&), taken apart.
template <class KernelPtr>
struct Signature;
template <class Hit, class T, class Primitive>
struct Signature<Hit (*)(const geom::Ray<T>&, const Primitive&)> {
  using HitT = Hit;
  using PrimitiveT = Primitive;
};

// The family's hit from the C hit: t, and what the family's hit has of barycentrics, the
// cylinder's part or the polyhedron's face.
template <class Hit, class C>
Hit to_hit(const C& h) {
  if (h.hit == 0) return {};
  Hit out{};
  out.hit = true;
  out.t = h.t;
  if constexpr (requires { out.b0; }) {
    out.b0 = h.b[0];
    out.b1 = h.b[1];
    out.b2 = h.b[2];
  }
  if constexpr (requires { out.u; }) {
    out.u = h.b[0];
    out.v = h.b[1];
  }
  if constexpr (requires { out.part; }) out.part = h.part;
  if constexpr (requires { out.face; }) out.face = h.part;
  return out;
}

// The kernels of a family's variant type in one scalar are ordinary function pointers of
// the family's kernel types (plain, bounded, scene); each is a trampoline to a slot that
// holds a plugin kernel.
struct Slot {
  const rayrobust_kernel* kernel = nullptr;
  const std::string* name = nullptr;
};
constexpr std::size_t slots_per_family = 64;

template <class VariantT, class T>
std::array<Slot, slots_per_family>& slots() {
  static std::array<Slot, slots_per_family> s;
  return s;
}

// A failure of the kernel on this case (verify/progress.hpp): recorded, and the run goes on.
[[noreturn]] void kernel_failed(const Slot&, const std::string& what) {
  throw verify::progress::KernelFailure("the kernel " + what);
}

// The C ray of {t : t_min < t} (ABI 1 carries t_min and t_max only: the variant is
// t_min_only, so no policy asks more).
template <class T>
CRay<T> c_ray(const geom::Ray<T>& ray, const kernels::Bounds<T>& bounds) {
  if (bounds.edge != T(0) || bounds.conservative)
    throw std::logic_error("a plugin kernel was asked for an edge tolerance or slab scaling");
  return {{ray.origin.x, ray.origin.y, ray.origin.z},
          {ray.direction.x, ray.direction.y, ray.direction.z},
          bounds.t_min,
          std::numeric_limits<T>::infinity()};
}

// The family's hit from the kernel's status and C hit, checking both; in *index the primitive
// hit, of `count`.
template <class Hit, class C>
Hit checked_hit(const Slot& slot, int status, const C& h, std::size_t count, int* index) {
  if (status == RAYROBUST_UNSUPPORTED)
    throw verify::progress::Unsupported("the kernel does not take this primitive");
  if (status != 0) kernel_failed(slot, "returned the error status " + std::to_string(status));
  *index = h.hit ? h.primitive : -1;
  if (h.hit && (h.primitive < 0 || std::size_t(h.primitive) >= count))
    kernel_failed(slot, "reported a hit on primitive " + std::to_string(h.primitive) + " of " +
                            std::to_string(count));
  return to_hit<Hit>(h);
}

// The slot's scene kernel: one scene built over `primitives`, each of `rays` against it, the
// scene released (also when the kernel fails on a ray: that ray's failure is thrown).
template <class Hit, class T, class Primitive>
void call_scene(const Slot& slot, std::span<const geom::Ray<T>> rays,
                std::span<const Primitive> primitives, const kernels::Bounds<T>& bounds, Hit* hits,
                int* indices) {
  using CPrim = typename CPrimitive<Primitive>::type;
  static_assert(sizeof(CPrim) == sizeof(Primitive));
  const rayrobust_kernel& k = *slot.kernel;
  std::vector<CPrim> p(primitives.size());
  std::memcpy(p.data(), primitives.data(), primitives.size() * sizeof(CPrim));
  void* scene =
      verify::progress::guarded([&] { return k.scene_build(k.user, p.data(), p.size()); });
  if (!scene) kernel_failed(slot, "could not build a scene (scene_build returned NULL)");
  try {
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const CRay<T> r = c_ray(rays[i], bounds);
      CHit<T> h{};
      const int status =
          verify::progress::guarded([&] { return k.scene_intersect(k.user, scene, &r, &h); });
      hits[i] = checked_hit<Hit>(slot, status, h, primitives.size(), &indices[i]);
    }
  } catch (...) {
    k.scene_release(k.user, scene);
    throw;
  }
  verify::progress::guarded([&] {
    k.scene_release(k.user, scene);
    return 0;
  });
}

// The slot's kernel on the ray {t : t_min < t} against one primitive.
template <class Hit, class T, class Primitive>
Hit call(const Slot& slot, const geom::Ray<T>& ray, const Primitive& primitive,
         const kernels::Bounds<T>& bounds) {
  using CPrim = typename CPrimitive<Primitive>::type;
  static_assert(sizeof(CPrim) == sizeof(Primitive));
  const CRay<T> r = c_ray(ray, bounds);
  CHit<T> h{};
  const rayrobust_kernel& k = *slot.kernel;
  if (!k.intersect) {  // a scene kernel, on a scene of one (the secondary class's surfaces)
    Hit hit;
    int index;
    call_scene(slot, std::span(&ray, 1), std::span(&primitive, 1), bounds, &hit, &index);
    return hit;
  }
  CPrim p;
  std::memcpy(&p, &primitive, sizeof p);
  const int status = verify::progress::guarded([&] { return k.intersect(k.user, &r, &p, &h); });
  int index;
  return checked_hit<Hit>(slot, status, h, 1, &index);
}

template <class VariantT, class T>
using KernelSignature = Signature<typename VariantT::template Kernel<T>>;
template <class VariantT, class T>
using HitOf = typename KernelSignature<VariantT, T>::HitT;
template <class VariantT, class T>
using PrimitiveOf = typename KernelSignature<VariantT, T>::PrimitiveT;

template <class VariantT, class T, std::size_t I>
HitOf<VariantT, T> plain(const geom::Ray<T>& ray, const PrimitiveOf<VariantT, T>& primitive) {
  return call<HitOf<VariantT, T>>(slots<VariantT, T>()[I], ray, primitive, kernels::Bounds<T>{});
}
template <class VariantT, class T, std::size_t I>
HitOf<VariantT, T> bounded(const geom::Ray<T>& ray, const PrimitiveOf<VariantT, T>& primitive,
                           const kernels::Bounds<T>& bounds) {
  return call<HitOf<VariantT, T>>(slots<VariantT, T>()[I], ray, primitive, bounds);
}
template <class VariantT, class T, std::size_t I>
void scene(std::span<const geom::Ray<T>> rays, std::span<const PrimitiveOf<VariantT, T>> mesh,
           const kernels::Bounds<T>& bounds, HitOf<VariantT, T>* hits, int* indices) {
  call_scene(slots<VariantT, T>()[I], rays, mesh, bounds, hits, indices);
}

// The three trampolines of every slot.
template <class VariantT, class T>
struct Trampolines {
  using Plain = typename VariantT::template Kernel<T>;
  using Bounded = typename VariantT::template BoundedKernel<T>;
  using Scene = typename kernels::SceneKernelOf<Plain>::type;
  template <std::size_t... I>
  static auto make(std::index_sequence<I...>) {
    std::array<Bounded, slots_per_family> b{};
    if constexpr (VariantT::boundable) b = {&bounded<VariantT, T, I>...};
    return std::tuple{std::array<Plain, slots_per_family>{&plain<VariantT, T, I>...}, b,
                      std::array<Scene, slots_per_family>{&scene<VariantT, T, I>...}};
  }
  static const auto& all() {
    static const auto t = make(std::make_index_sequence<slots_per_family>{});
    return t;
  }
};

// Storage that lives as long as the program: names, claim lists, loaded plugins.
std::deque<std::string>& names() {
  static std::deque<std::string> d;
  return d;
}
std::deque<std::vector<kernels::Claim>>& claim_lists() {
  static std::deque<std::vector<kernels::Claim>> d;
  return d;
}
std::vector<Loaded>& plugins() {
  static std::vector<Loaded> v;
  return v;
}

namespace families_ns {
using namespace verify;
using Specs = std::tuple<RAYROBUST_FAMILY_SPECS>;
}  // namespace families_ns
using families_ns::Specs;

std::string family_names() {
  std::string out;
  [&]<class... S>(std::tuple<S...>*) {
    ((out += (out.empty() ? "" : ", ") + std::string(S::name)), ...);
  }(static_cast<Specs*>(nullptr));
  return out;
}
bool known_family(std::string_view family) {
  return [&]<class... S>(std::tuple<S...>*) {
    return ((S::name == family) || ...);
  }(static_cast<Specs*>(nullptr));
}

bool valid_name(std::string_view s) {
  return !s.empty() && s.size() <= 128 && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
  });
}

// One kernel of a plugin, in up to two scalars (two entries of the same name).
struct Pending {
  std::string family;
  const rayrobust_kernel* of[2] = {nullptr, nullptr};  // float, double
  std::vector<kernels::Claim> claims;
};

// Registers `p` as a variant of the family named p.family.
template <class Spec>
void add_to(const std::string& full_name, const std::string& path, const std::string& version,
            const Pending& p) {
  using VariantT = std::remove_cvref_t<decltype(Spec::variants[0])>;
  VariantT v{};
  const std::string& stored_name = names().emplace_back(full_name);
  v.name = stored_name;
  v.family_name = Spec::name;
  v.plugin = names().emplace_back(path);
  v.plugin_version = names().emplace_back(version);
  v.claims = claim_lists().emplace_back(p.claims);
  v.t_min_only = true;
  const rayrobust_kernel* any = p.of[0] ? p.of[0] : p.of[1];
  v.reports_parameters = (any->reports & RAYROBUST_REPORTS_PARAMETERS) != 0;
  const bool is_scene = any->intersect == nullptr;
  const auto take = [&]<class T>(const rayrobust_kernel* k) {
    if (!k) return;
    auto& s = slots<VariantT, T>();
    const auto free = std::find_if(s.begin(), s.end(), [](const Slot& x) { return !x.kernel; });
    if (free == s.end())
      throw PluginError("more than " + std::to_string(slots_per_family) +
                        " plugin kernels of family " + std::string(Spec::name) + " in one scalar");
    *free = {k, &stored_name};
    const auto i = std::size_t(free - s.begin());
    const auto& [plain_fns, bounded_fns, scene_fns] = Trampolines<VariantT, T>::all();
    auto& out = v;
    if constexpr (std::is_same_v<T, float>) {
      out.kernel_float = plain_fns[i];
      out.bounded_float = bounded_fns[i];
      if (is_scene) out.scene_float = scene_fns[i];
    } else {
      out.kernel_double = plain_fns[i];
      out.bounded_double = bounded_fns[i];
      if (is_scene) out.scene_double = scene_fns[i];
    }
  };
  take.template operator()<float>(p.of[0]);
  take.template operator()<double>(p.of[1]);
  kernels::AddVariants<VariantT>(std::span<const VariantT>(&v, 1));
}

void register_kernel(const std::string& full_name, const std::string& path,
                     const std::string& version, const Pending& p) {
  [&]<class... S>(std::tuple<S...>*) {
    ((S::name == p.family ? add_to<S>(full_name, path, version, p) : void()), ...);
  }(static_cast<Specs*>(nullptr));
}

}  // namespace

const std::vector<Loaded>& loaded() { return plugins(); }

const Loaded& load(const std::string& path) {
  const auto fail = [&](const std::string& why) {
    throw PluginError("plugin " + path + ": " + why);
  };
  // dlopen takes a name without a slash as a library to search for; a path is meant.
  const std::string file = path.find('/') == std::string::npos ? "./" + path : path;
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    fail(std::string("cannot load it: ") + (e ? e : "unknown error"));
  }
  const auto entry =
      reinterpret_cast<rayrobust_plugin_entry_fn>(dlsym(handle, "rayrobust_plugin_entry"));
  if (!entry) fail("it exports no rayrobust_plugin_entry: not a rayrobust plugin");
  const rayrobust_plugin* pl = entry();
  if (!pl) fail("rayrobust_plugin_entry returned NULL");
  return add(*pl, path);
}

const Loaded& add(const rayrobust_plugin& table, const std::string& path) {
  const std::string where = "plugin " + path + ": ";
  const auto fail = [&](const std::string& why) { throw PluginError(where + why); };
  const rayrobust_plugin* pl = &table;
  if (pl->abi_version != RAYROBUST_PLUGIN_ABI_VERSION)
    fail("it was built for plugin ABI version " + std::to_string(pl->abi_version) +
         "; this rayrobust reads version " + std::to_string(RAYROBUST_PLUGIN_ABI_VERSION));
  static constexpr const char* struct_names[8] = {
      "rayrobust_plugin", "rayrobust_kernel", "rayrobust_ray_f",    "rayrobust_ray_d",
      "rayrobust_hit_f",  "rayrobust_hit_d",  "rayrobust_convex_f", "rayrobust_convex_d"};
  const std::uint32_t sizes[8] = RAYROBUST_PLUGIN_SIZES;
  for (std::size_t i = 0; i < 8; ++i)
    if (pl->sizes[i] != sizes[i])
      fail(std::string("its ") + struct_names[i] + " is " + std::to_string(pl->sizes[i]) +
           " bytes, this rayrobust's " + std::to_string(sizes[i]) +
           " (built against another plugin.h, or another ABI?)");
  if (!pl->name || !valid_name(pl->name))
    fail("its name must be 1 to 128 letters, digits, '_', '.' or '-'");
  const std::string plugin_name = pl->name;
  for (const auto& other : plugins())
    if (other.name == plugin_name) fail("a plugin named " + plugin_name + " is loaded already");
  if (pl->kernel_count == 0 || !pl->kernels) fail("it offers no kernel");
  if (pl->kernel_count > 4096) fail("it offers " + std::to_string(pl->kernel_count) + " kernels");

  std::map<std::string, Pending> pending;
  std::vector<std::string> order;
  for (std::size_t i = 0; i < pl->kernel_count; ++i) {
    const rayrobust_kernel& k = pl->kernels[i];
    const std::string id = "kernel " + std::to_string(i);
    if (!k.name || !valid_name(k.name))
      fail(id + ": its name must be 1 to 128 letters, digits, '_', '.' or '-'");
    const std::string name = k.name, at = "kernel " + name + ": ";
    if (!k.family || !known_family(k.family))
      fail(at + "unknown family \"" + (k.family ? k.family : "(null)") +
           "\" (there are: " + family_names() + ")");
    if (k.scalar != RAYROBUST_FLOAT && k.scalar != RAYROBUST_DOUBLE)
      fail(at + "unknown scalar " + std::to_string(int(k.scalar)) +
           " (RAYROBUST_FLOAT or RAYROBUST_DOUBLE)");
    const bool scene_given = k.scene_build || k.scene_intersect || k.scene_release;
    if (k.intersect && scene_given)
      fail(at + "it gives both intersect and scene functions (one or the other)");
    if (!k.intersect && !scene_given) fail(at + "no intersect function and no scene functions");
    if (scene_given && !(k.scene_build && k.scene_intersect && k.scene_release))
      fail(at + "a scene kernel needs all three of scene_build, scene_intersect, scene_release");
    if (k.reports & ~RAYROBUST_REPORTS_PARAMETERS)
      fail(at + "unknown bits in reports (" + std::to_string(k.reports) + ")");
    auto [it, fresh] = pending.try_emplace(name);
    Pending& p = it->second;
    if (fresh) {
      order.push_back(name);
      p.family = k.family;
    } else if (p.family != k.family) {
      fail(at + "given for two families, " + p.family + " and " + k.family);
    } else {
      const rayrobust_kernel& other = *(p.of[0] ? p.of[0] : p.of[1]);
      if (!other.intersect != !k.intersect)
        fail(at + "its float and double entries are not both scene kernels or both not");
      if (other.reports != k.reports) fail(at + "its float and double entries report differently");
    }
    const int s = k.scalar == RAYROBUST_FLOAT ? 0 : 1;
    if (p.of[s]) fail(at + "given twice for " + (s == 0 ? "float" : "double"));
    p.of[s] = &k;
    std::vector<kernels::Claim> claims;
    for (std::size_t c = 0; k.claims && k.claims[c]; ++c) {
      const std::string_view claim = k.claims[c];
      const auto* const* found =
          std::find_if(std::begin(kernels::claims::catalogue), std::end(kernels::claims::catalogue),
                       [&](const kernels::Claim* x) { return x->name == claim; });
      if (found == std::end(kernels::claims::catalogue))
        fail(at + "unknown claim \"" + std::string(claim) +
             "\" (`rayrobust list --claims` names them)");
      if (kernels::claims::needs_derived_bound(**found))
        fail(at + "claim " + std::string(claim) +
             " is checked against the kernel's own derived error bound, which plugin ABI 1 "
             "cannot carry");
      if (claim == kernels::claims::grid_values.name && !(k.reports & RAYROBUST_REPORTS_PARAMETERS))
        fail(at + "claim grid_values judges the hit's surface parameters, which it does not " +
             "report (rayrobust_kernel.reports)");
      if (std::find_if(claims.begin(), claims.end(),
                       [&](const kernels::Claim& x) { return x.name == claim; }) != claims.end())
        fail(at + "claim " + std::string(claim) + " stated twice");
      claims.push_back(**found);
    }
    if (!fresh && claims.size() != p.claims.size())
      fail(at + "its float and double entries state different claims");
    p.claims = claims;
  }
  Loaded l{path, plugin_name, pl->version ? pl->version : "", {}};
  for (const auto& name : order) {
    const std::string full = plugin_name + ":" + name;
    register_kernel(full, path, l.version, pending.at(name));
    l.kernels.push_back(full);
  }
  plugins().push_back(std::move(l));
  return plugins().back();
}

}  // namespace rayrobust::plugin
