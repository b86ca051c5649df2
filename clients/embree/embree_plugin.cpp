// rayrobust's plugin for Embree 3 (include/rayrobust/plugin.h): Embree's own ray queries,
// rtcIntersect1 through its public API only, judged in float (Embree's only scalar).
//   triangle, triangle_robust  one triangle: a one-triangle RTCScene built per call, in the
//                              default scene mode and with RTC_SCENE_FLAG_ROBUST
//   mesh, mesh_robust          scene kernels over the case's whole mesh, the same two modes
//                              (only with RAYROBUST_EMBREE_SCENE_KERNELS)
//   sphere, sphere_robust      RTC_GEOMETRY_TYPE_SPHERE_POINT: one point with its radius
//   subdiv2, subdiv8, subdiv32 a Bezier patch as the Catmull-Clark limit surface of its
//                              B-spline control mesh (RTC_GEOMETRY_TYPE_SUBDIVISION),
//                              tessellated at 2, 8 and 32 quads per edge
// The adapter maps rayrobust's structs to Embree's and back, nothing more (but the
// subdivision kernels' basis change, bspline_from_bezier.hpp, in float as a user would make
// it): Embree's answer is reported as Embree gives it, for rayrobust to judge. Built by
// clients/embree/CMakeLists.txt, tested by clients/embree/scene_test.cpp.
#include <embree3/rtcore.h>
#include <rayrobust/plugin.h>

#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "bspline_from_bezier.hpp"

#ifndef RAYROBUST_EMBREE_SCENE_KERNELS
#define RAYROBUST_EMBREE_SCENE_KERNELS 1
#endif
#ifndef RAYROBUST_EMBREE_DEBIAN_VERSION
#define RAYROBUST_EMBREE_DEBIAN_VERSION "unknown"
#endif

namespace {

// The status a kernel returns when the device could not be made at all.
constexpr int no_device_status = 100;

// The first Embree error raised on this thread since the kernel began (Embree calls the error
// function on the thread whose API call failed, and keeps error codes per thread and device).
thread_local RTCError thread_error = RTC_ERROR_NONE;

void on_error(void*, RTCError code, const char* message) {
  if (thread_error == RTC_ERROR_NONE) thread_error = code;
  std::fprintf(stderr, "embree plugin: Embree error %d: %s\n", int(code), message ? message : "");
}

// Reads and clears this thread's error: 0, or the RTCError code (all nonzero) as the kernel's
// status.
int take_error() {
  const RTCError e = thread_error;
  thread_error = RTC_ERROR_NONE;
  return int(e);
}

// One device for the whole plugin, made on first use (a function-local static: thread-safe)
// and never released: rayrobust unloads plugins only at exit, where releasing it would race
// with TBB's own teardown for nothing.
// "threads=1": rayrobust already runs one kernel call per core, and a scene here holds at most
// 8 primitives, so build threads could only oversubscribe the cores; with it Embree starts no
// worker pool and builds on the calling thread. (Under TBB it caps TBB's parallelism for the
// whole process; rayrobust does not use TBB.)
// The MXCSR is left as the host has it (no flush-to-zero, no denormals-are-zero): Embree
// recommends FTZ/DAZ for speed only, and the register belongs to the calling thread, which
// also runs the built-in kernels.
constexpr const char* device_config = "threads=1";
struct Device {
  RTCDevice device = nullptr;
  RTCError creation_error = RTC_ERROR_NONE;
};
const Device& device() {
  static const Device d = [] {
    Device out;
    out.device = rtcNewDevice(device_config);
    if (out.device)
      rtcSetDeviceErrorFunction(out.device, on_error, nullptr);
    else
      out.creation_error = rtcGetDeviceError(nullptr);
    return out;
  }();
  return d;
}

// The scene flags of a kernel and, for the subdivision kernels, the tessellation rate: its
// user pointer. Only read.
struct Mode {
  RTCSceneFlags flags;
  float tessellation_rate = 0;  // quads along each edge (rtcSetGeometryTessellationRate(3))
};
constexpr Mode default_mode{RTC_SCENE_FLAG_NONE};
constexpr Mode robust_mode{RTC_SCENE_FLAG_ROBUST};
constexpr Mode subdivision_rate2{RTC_SCENE_FLAG_NONE, 2};
constexpr Mode subdivision_rate8{RTC_SCENE_FLAG_NONE, 8};
constexpr Mode subdivision_rate32{RTC_SCENE_FLAG_NONE, 32};
constexpr void* user_of(const Mode& m) { return const_cast<Mode*>(&m); }
const Mode& mode_of(const void* user) { return *static_cast<const Mode*>(user); }
RTCSceneFlags flags_of(const void* user) { return mode_of(user).flags; }

// A scene released at the end of its scope.
class ScopedScene {
 public:
  explicit ScopedScene(RTCScene s) : scene_(s) {}
  ScopedScene(const ScopedScene&) = delete;
  ScopedScene& operator=(const ScopedScene&) = delete;
  ~ScopedScene() {
    if (scene_) rtcReleaseScene(scene_);
  }
  RTCScene get() const { return scene_; }
  RTCScene release() {
    RTCScene s = scene_;
    scene_ = nullptr;
    return s;
  }

 private:
  RTCScene scene_;
};

// A committed scene of `count` triangles (geometry 0; Embree's primID i is triangles[i]), or
// nullptr. Each triangle gets its own three vertices: a shared edge is then the same floats in
// both triangles, as in the case, without relying on an index's sharing.
RTCScene new_triangle_scene(RTCDevice dev, const rayrobust_triangle_f* triangles, size_t count,
                            RTCSceneFlags flags) {
  if (count > UINT_MAX / 3) return nullptr;  // Embree's indices are 32 bits
  ScopedScene scene(rtcNewScene(dev));
  if (!scene.get()) return nullptr;
  rtcSetSceneFlags(scene.get(), flags);
  if (count > 0) {
    RTCGeometry geometry = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (!geometry) return nullptr;
    // rtcSetNewGeometryBuffer pads a vertex buffer for Embree's 16-byte loads itself.
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * count));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), count));
    if (vertices && indices) {
      static_assert(sizeof(rayrobust_triangle_f) == 9 * sizeof(float));
      std::memcpy(vertices, triangles, count * sizeof(rayrobust_triangle_f));
      for (unsigned i = 0; i < 3 * count; ++i) indices[i] = i;
      rtcCommitGeometry(geometry);
      rtcAttachGeometry(scene.get(), geometry);
    }
    rtcReleaseGeometry(geometry);  // the scene keeps its own reference
  }
  rtcCommitScene(scene.get());
  return thread_error == RTC_ERROR_NONE ? scene.release() : nullptr;
}

// A committed scene of one sphere point: centre and radius as x, y, z, r (RTC_FORMAT_FLOAT4,
// RTC_GEOMETRY_TYPE_SPHERE_POINT(3)), or nullptr.
RTCScene new_sphere_scene(RTCDevice dev, const rayrobust_sphere_f& sphere, RTCSceneFlags flags) {
  ScopedScene scene(rtcNewScene(dev));
  if (!scene.get()) return nullptr;
  rtcSetSceneFlags(scene.get(), flags);
  RTCGeometry geometry = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  if (!geometry) return nullptr;
  auto* point = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
  if (point) {
    static_assert(sizeof(rayrobust_sphere_f) == 4 * sizeof(float));
    std::memcpy(point, &sphere, sizeof sphere);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene.get(), geometry);
  }
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene.get());
  return thread_error == RTC_ERROR_NONE ? scene.release() : nullptr;
}

// A committed scene of the Catmull-Clark surface whose limit is the bicubic Bezier patch
// `patch`, or nullptr. The control mesh is the patch's 16 B-spline points
// (bspline_from_bezier, in float), 4 x 4 vertices (vertex 4 i + j the point b[4 i + j]) and
// 3 x 3 quads (face 3 i + j over the vertices (i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)).
// The central face's four vertices are interior and of valence 4: a regular face, whose limit
// surface is the uniform bicubic B-spline patch over the 4 x 4 points around it (Catmull and
// Clark 1978), that is `patch` but for the basis change's rounding. The eight outer faces
// have boundary edges; in RTC_SUBDIVISION_MODE_NO_BOUNDARY Embree drops their patches
// ("boundary patches are ignored. This way each rendered patch has a full set of control
// vertices", rtcSetGeometrySubdivisionMode(3)), so the central face is the whole surface.
// Holes would not do it: a hole face is "considered non-existing in all topologies"
// (RTC_GEOMETRY_TYPE_SUBDIVISION(3)), so with the outer faces as holes the central face's
// edges are boundary edges; measured (Embree 3.13.5): in the default SMOOTH_BOUNDARY mode it
// is then another surface (on patches 3 units across, hits up to 2 off along the ray, and a
// third of the rays aimed at the patch missing it) and in NO_BOUNDARY it is dropped (every
// ray misses).
// scene_test.cpp checks that the hits lie on the patch within the tessellation's chord error
// and that nothing outside the central face is hit. The tessellation rate is the number of
// quads along each edge: the central face becomes a rate x rate grid.
RTCScene new_subdivision_scene(RTCDevice dev, const rayrobust_bezier_f& patch, const Mode& mode) {
  ScopedScene scene(rtcNewScene(dev));
  if (!scene.get()) return nullptr;
  rtcSetSceneFlags(scene.get(), mode.flags);
  RTCGeometry geometry = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_SUBDIVISION);
  if (!geometry) return nullptr;
  constexpr unsigned side = 4, faces = (side - 1) * (side - 1);
  auto* vertices = static_cast<float(*)[3]>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), side * side));
  auto* face_sizes = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_FACE, 0, RTC_FORMAT_UINT, sizeof(unsigned), faces));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(unsigned), 4 * faces));
  if (vertices && face_sizes && indices) {
    float bezier[16][3], b[16][3];
    rayrobust::embree_client::bicubic_from_bezier(patch.degree_u, patch.degree_v, patch.p, bezier);
    rayrobust::embree_client::bspline_from_bezier(bezier, b);
    std::memcpy(vertices, b, sizeof b);
    for (unsigned i = 0; i + 1 < side; ++i)
      for (unsigned j = 0; j + 1 < side; ++j) {
        const unsigned f = (side - 1) * i + j, v = side * i + j;
        face_sizes[f] = 4;
        const unsigned corners[4] = {v, v + side, v + side + 1, v + 1};
        std::memcpy(indices + 4 * f, corners, sizeof corners);
      }
    rtcSetGeometrySubdivisionMode(geometry, 0, RTC_SUBDIVISION_MODE_NO_BOUNDARY);
    rtcSetGeometryTessellationRate(geometry, mode.tessellation_rate);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene.get(), geometry);
  }
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene.get());
  return thread_error == RTC_ERROR_NONE ? scene.release() : nullptr;
}

// The ray. rayrobust's is open, {t_min < t < t_max}. Embree's segment is [tnear, tfar], and
// rtcIntersect1(3) guarantees nothing for a hit exactly at (or very close to) either end: to
// exclude hits at tnear it says to pass "a slightly enlarged tnear". Measured (Embree 3.13.5,
// avx512): the default mode's Moller-Trumbore test excludes t == tnear and includes
// t == tfar; the robust mode's Pluecker test and the sphere include both, so with tnear = 0 an
// origin on the surface is a hit at t = 0 (the sphere: instead of its far side) or -0 (a
// triangle, robust). So tnear is the float just above t_min and a finite tfar the float just
// below t_max: the floats in [tnear, tfar] are exactly those in (t_min, t_max). An infinite
// t_max stays infinite, Embree's documented unbounded segment, on which a hit at t = inf is
// not a point either. Embree's answer is not filtered: its tests compare scaled or rounded
// values (Moller-Trumbore: T against |det| * tnear), so a t at or outside an end can still
// come back, for the claims (t_positive, finite_output) to judge.
// Not guarded either: Debian's build keeps Embree's assertions, and rtcIntersect1 aborts on a
// ray with an origin or direction component beyond 1.844e18 (assert ray.valid()), which
// rayrobust records as a crash of the kernel.
RTCRayHit embree_ray(const rayrobust_ray_f& r) {
  RTCRayHit rh;
  rh.ray.org_x = r.origin[0];
  rh.ray.org_y = r.origin[1];
  rh.ray.org_z = r.origin[2];
  rh.ray.tnear = std::nextafter(r.t_min, std::numeric_limits<float>::infinity());
  rh.ray.dir_x = r.direction[0];
  rh.ray.dir_y = r.direction[1];
  rh.ray.dir_z = r.direction[2];
  rh.ray.time = 0.0f;
  rh.ray.tfar = std::isinf(r.t_max)
                    ? r.t_max
                    : std::nextafter(r.t_max, -std::numeric_limits<float>::infinity());
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  for (unsigned& id : rh.hit.instID) id = RTC_INVALID_GEOMETRY_ID;
  rh.hit.u = rh.hit.v = 0.0f;
  rh.hit.Ng_x = rh.hit.Ng_y = rh.hit.Ng_z = 0.0f;
  return rh;
}

// Embree's closest hit of `ray` in `scene`, into rayrobust's hit: hit, t, primitive, and
// Embree's u and v as b[0] and b[1]; the kernels make their family's b of them.
void trace(RTCScene scene, const rayrobust_ray_f& ray, rayrobust_hit_f& hit) {
  RTCRayHit rh = embree_ray(ray);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(scene, &context, &rh);  // sets no error code (rtcIntersect1(3))
  hit = rayrobust_hit_f{};
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return;
  hit.hit = 1;
  hit.primitive = int32_t(rh.hit.primID);
  hit.t = rh.ray.tfar;
  hit.b[0] = rh.hit.u;
  hit.b[1] = rh.hit.v;
}

// A triangle hit's b from Embree's u and v (trace): they are the weights of v1 and v2
// (RTCHit(3): p = (1 - u - v) p0 + u p1 + v p2; scene_test checks it), so b = {1 - u - v, u, v}.
void triangle_barycentrics(rayrobust_hit_f& hit) {
  if (!hit.hit) return;
  const float u = hit.b[0], v = hit.b[1];
  hit.b[0] = 1.0f - u - v;
  hit.b[1] = u;
  hit.b[2] = v;
}

// --- the kernels -------------------------------------------------------------------------

int triangle_kernel(void* user, const void* ray, const void* primitive, void* hit) {
  const Device& d = device();
  if (!d.device) return no_device_status + int(d.creation_error);
  thread_error = RTC_ERROR_NONE;
  ScopedScene scene(new_triangle_scene(
      d.device, static_cast<const rayrobust_triangle_f*>(primitive), 1, flags_of(user)));
  if (!scene.get()) return thread_error != RTC_ERROR_NONE ? take_error() : int(RTC_ERROR_UNKNOWN);
  auto& h = *static_cast<rayrobust_hit_f*>(hit);
  trace(scene.get(), *static_cast<const rayrobust_ray_f*>(ray), h);
  triangle_barycentrics(h);
  h.primitive = 0;  // reserved (0) for a one-primitive kernel
  return take_error();
}

// Embree's sphere takes the near root if it lies in [tnear, tfar], else the far one (measured;
// scene_test checks both): from inside, the exit point, which is what rayrobust's sphere family
// expects. Reported as it comes.
int sphere_kernel(void* user, const void* ray, const void* primitive, void* hit) {
  const Device& d = device();
  if (!d.device) return no_device_status + int(d.creation_error);
  thread_error = RTC_ERROR_NONE;
  ScopedScene scene(new_sphere_scene(d.device, *static_cast<const rayrobust_sphere_f*>(primitive),
                                     flags_of(user)));
  if (!scene.get()) return thread_error != RTC_ERROR_NONE ? take_error() : int(RTC_ERROR_UNKNOWN);
  auto& h = *static_cast<rayrobust_hit_f*>(hit);
  trace(scene.get(), *static_cast<const rayrobust_ray_f*>(ray), h);
  h.primitive = 0;
  h.b[0] = h.b[1] = h.b[2] = 0.0f;  // a sphere has no barycentrics
  return take_error();
}

// The subdivision kernels: the case's Bezier patch as a subdivision surface
// (new_subdivision_scene), at the kernel's tessellation rate. Embree parametrizes a quad face
// from its first vertex, u along the edge to the second and v along the edge to the fourth
// (RTC_GEOMETRY_TYPE_SUBDIVISION(3)): for the central face, (1, 1), (2, 1) and (1, 2), so
// Embree's u runs with i and v with j, the patch's own (u, v) (scene_test checks it). A hit's
// u and v are interpolated on the tessellation's triangle, so they are the patch's parameters
// up to the chord error, as its t is.
// A patch of a degree above 3 has no bicubic form: Catmull-Clark surfaces are bicubic, so the
// kernels do not take it (RAYROBUST_UNSUPPORTED); lower degrees are elevated to bicubic
// (bicubic_from_bezier).
int subdivision_kernel(void* user, const void* ray, const void* primitive, void* hit) {
  const auto& patch = *static_cast<const rayrobust_bezier_f*>(primitive);
  if (patch.degree_u > 3 || patch.degree_v > 3) return RAYROBUST_UNSUPPORTED;
  const Device& d = device();
  if (!d.device) return no_device_status + int(d.creation_error);
  thread_error = RTC_ERROR_NONE;
  ScopedScene scene(new_subdivision_scene(d.device, patch, mode_of(user)));
  if (!scene.get()) return thread_error != RTC_ERROR_NONE ? take_error() : int(RTC_ERROR_UNKNOWN);
  auto& h = *static_cast<rayrobust_hit_f*>(hit);
  trace(scene.get(), *static_cast<const rayrobust_ray_f*>(ray), h);
  h.primitive = 0;
  h.b[2] = 0.0f;
  return take_error();
}

#if RAYROBUST_EMBREE_SCENE_KERNELS
// The scene kernels: the case's mesh behind Embree's BVH. rayrobust builds, intersects and
// releases each scene in one thread while other threads do the same with theirs (plugin.h);
// Embree allows that on one device, and rays from several threads on one committed scene.
void* mesh_build(void* user, const void* primitives, size_t count) {
  const Device& d = device();
  if (!d.device) return nullptr;
  thread_error = RTC_ERROR_NONE;
  RTCScene scene = new_triangle_scene(
      d.device, static_cast<const rayrobust_triangle_f*>(primitives), count, flags_of(user));
  take_error();
  return scene;
}

int mesh_intersect(void*, void* scene, const void* ray, void* hit) {
  if (!scene) return int(RTC_ERROR_INVALID_ARGUMENT);
  thread_error = RTC_ERROR_NONE;
  auto& h = *static_cast<rayrobust_hit_f*>(hit);
  trace(static_cast<RTCScene>(scene), *static_cast<const rayrobust_ray_f*>(ray), h);
  triangle_barycentrics(h);
  return take_error();
}

void mesh_release(void*, void* scene) {
  if (scene) rtcReleaseScene(static_cast<RTCScene>(scene));
}
#endif

// --- claims ------------------------------------------------------------------------------
// What Embree documents, or what any correct ray query must hold; nothing is left out because
// it breaks. Not claimed: Embree documents no exactness (its reciprocals are rcp estimates with
// a Newton step; dot products may be fused, by ISA), so not the grid_* claims; no
// scale-independence, so not parallel_decisions or scaled_decisions; nothing on overflow.
//
// The interval (see embree_ray): rayrobust asks for t_min < t < t_max, Embree answers for
// [tnear, tfar] with no guarantee at either end; the adapter passes the float above t_min as
// tnear and the float below a finite t_max as tfar. t_positive then says what rayrobust's
// contract says, and Embree's segment, so mapped, says too: a hit ahead of the origin.
//
// All kernels:
//  - finite_output: a hit from finite input is at a finite distance in the segment (RTCRay(3):
//    tfar becomes the hit distance), with finite barycentrics;
//  - generic_decisions: the closest hit of a ray in the segment (rtcIntersect1(3)), decided
//    right where the exact answer is 2^-10 away from the boundary, as any float test must;
//  - t_positive: the segment Embree is given starts above t_min = 0 (above).
// Robust kernels add watertight: RTC_SCENE_FLAG_ROBUST is documented (rtcSetSceneFlags(3)) as
// "typically used for avoiding artifacts caused by rays shooting through edges of neighboring
// primitives", i.e. no ray through a shared edge or vertex passes between the triangles. The
// one-triangle robust kernel states it too: rayrobust runs it on each triangle of the mesh,
// so it tests the robust triangle test alone (users report edge misses even so, embree issue
// #387). The default mode promises nothing at edges and does not state it.
// Spheres add inside_origin and nearest_root: rtcIntersect1 returns the closest hit in the
// segment, which from inside the sphere is its far side and from outside its near side.
const char* const triangle_claims[] = {"finite_output", "generic_decisions", "t_positive", nullptr};
const char* const triangle_robust_claims[] = {"finite_output", "generic_decisions", "t_positive",
                                              "watertight", nullptr};
const char* const sphere_claims[] = {"finite_output", "generic_decisions", "inside_origin",
                                     "nearest_root",  "t_positive",        nullptr};

// The subdivision kernels: finite_output and t_positive, the contract any ray query must hold
// (as above), and nothing else: Embree documents a tessellation at the given rate
// (rtcSetGeometryTessellationRate(3)), so its hits are on the chords, not the limit surface,
// and it decides wrongly wherever the ray passes between the two (bezier.tessellate4 and 16
// claim the same). Measured (seed 1, 1500 cases per class): no decision claim would hold, not
// even generic_decisions at rate 32 (a false miss at margin 2^-6). Both stated claims break
// on extreme_scale and far_origin, where rtcIntersect1 aborts on rays beyond 1.844e18 (above,
// embree_ray: 21 crashes of each kernel, 15 and 6), and finite_output also on extreme_scale
// patches of coordinates near 2^44 .. 2^56, hit at t = inf where the exact t is a finite
// 2^32 .. 2^39 (6, 4 and 3 cases at rates 2, 8 and 32).
const char* const subdivision_claims[] = {"finite_output", "t_positive", nullptr};

constexpr rayrobust_kernel kernel(const char* name, const char* family, const char* const* claims,
                                  rayrobust_intersect_fn intersect, const Mode& mode) {
  rayrobust_kernel k{};
  k.name = name;
  k.family = family;
  k.scalar = RAYROBUST_FLOAT;
  k.claims = claims;
  k.intersect = intersect;
  k.user = user_of(mode);
  return k;
}

#if RAYROBUST_EMBREE_SCENE_KERNELS
constexpr rayrobust_kernel scene_kernel(const char* name, const char* const* claims,
                                        const Mode& mode) {
  rayrobust_kernel k = kernel(name, "triangle", claims, nullptr, mode);
  k.scene_build = mesh_build;
  k.scene_intersect = mesh_intersect;
  k.scene_release = mesh_release;
  return k;
}
#endif

// The triangle kernels fill b (from Embree's u and v), the subdivision kernels the patch's
// (u, v), so rayrobust judges them.
constexpr rayrobust_kernel with_parameters(rayrobust_kernel k) {
  k.reports = RAYROBUST_REPORTS_PARAMETERS;
  return k;
}

constexpr rayrobust_kernel kernel_table[] = {
    with_parameters(kernel("triangle", "triangle", triangle_claims, triangle_kernel, default_mode)),
    with_parameters(kernel("triangle_robust", "triangle", triangle_robust_claims, triangle_kernel,
                           robust_mode)),
#if RAYROBUST_EMBREE_SCENE_KERNELS
    with_parameters(scene_kernel("mesh", triangle_claims, default_mode)),
    with_parameters(scene_kernel("mesh_robust", triangle_robust_claims, robust_mode)),
#endif
    kernel("sphere", "sphere", sphere_claims, sphere_kernel, default_mode),
    kernel("sphere_robust", "sphere", sphere_claims, sphere_kernel, robust_mode),
    with_parameters(
        kernel("subdiv2", "bezier", subdivision_claims, subdivision_kernel, subdivision_rate2)),
    with_parameters(
        kernel("subdiv8", "bezier", subdivision_claims, subdivision_kernel, subdivision_rate8)),
    with_parameters(
        kernel("subdiv32", "bezier", subdivision_claims, subdivision_kernel, subdivision_rate32)),
};

// The ISA Embree runs here decides its arithmetic (FMA from AVX2 on, the rcp estimate's
// precision), so the version names it: by default Embree takes the best ISA it was built for
// that the CPU has (rtcNewDevice(3)), Debian's build has all of sse2 .. avx512, and these are
// the main CPU features each of them needs (Embree's isa definitions; AVX512 is its SKX set).
const char* cpu_isa() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512vl"))
    return "avx512";
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
      __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2"))
    return "avx2";
  if (__builtin_cpu_supports("avx")) return "avx";
  if (__builtin_cpu_supports("sse4.2")) return "sse4.2";
  return "sse2";
#else
  return "unknown";
#endif
}

const rayrobust_plugin& plugin() {
  // The device is made here, when rayrobust loads the plugin, rather than at the first call:
  // rayrobust calls plugin kernels in forked workers (one per unit of cases), and a device
  // made there is made again in every worker (rtcNewDevice: a few milliseconds, measured as
  // most of a one-triangle kernel's time per case). A worker inherits this one; with
  // threads=1 Embree has started no threads that a fork would leave behind.
  (void)device();
  static const std::string version = std::string("Embree ") + RTC_VERSION_STRING +
                                     " (headers), Debian libembree-dev " +
                                     RAYROBUST_EMBREE_DEBIAN_VERSION + ", ISA " + cpu_isa() +
                                     " (the CPU's best), device " + device_config;
  static const rayrobust_plugin p = {RAYROBUST_PLUGIN_ABI_VERSION,
                                     RAYROBUST_PLUGIN_SIZES,
                                     "embree",
                                     version.c_str(),
                                     sizeof kernel_table / sizeof kernel_table[0],
                                     kernel_table};
  return p;
}

}  // namespace

extern "C" RAYROBUST_PLUGIN_EXPORT const rayrobust_plugin* RAYROBUST_PLUGIN_ENTRY(void) {
  return &plugin();
}
