// The rayrobust plugin (include/rayrobust/plugin.h) that judges ODE 0.16, the Open Dynamics
// Engine (Debian's libode-dev, built dDOUBLE: dReal is double), through its public API only:
// each kernel is dCollide of a dGeomRay with one ODE geom (sphere, box, cylinder, plane,
// trimesh: of one triangle, or, the scene kernel `mesh`, of the whole mesh), in double. Built by
// clients/ode/CMakeLists.txt.
//
// What ODE computes is read from its 0.16 sources (ode/src/ray.cpp, plane.cpp, odemath.cpp,
// collision_trimesh_ray.cpp, OPCODE/OPC_RayTriOverlap.h); the adapter below maps rayrobust's
// rays and primitives onto ODE's as exactly as ODE's representation allows and says where it
// cannot. It never corrects an answer of ODE: what ODE does (where the ray starts inside a
// solid, on extreme scales, ...) is what rayrobust measures.
//
// The ray. rayrobust's ray is {p + t u : t_min < t < t_max} with u of any length; a dGeomRay
// is the closed segment {s + a n : 0 <= a <= length}, n the direction dGeomRaySet was given
// normalised by ODE (dxSafeNormalize3: scaled by its largest component, then by
// 1 / sqrt(1 + ...); a few units of 2^-53 off u / |u|, ODE's rounding). The contact's depth a
// is the distance along n, so t = a / |u|, computed as (a / sqrt(sum (u_i 2^-e)^2)) 2^-e (no
// overflow or underflow, |u| itself may exceed the largest double): the root within 2 units
// of 2^-53 relative, the quotient one more, so the adapter adds at most 3 units of 2^-53 of
// relative error to ODE's t (exact for a direction along a coordinate axis).
// - t_min = 0: the segment starts at p. A contact at depth 0 is the start itself, which the
//   open ray excludes: it is a miss (ODE's box and sphere give one where the origin lies on
//   their surface heading in: the entry at the origin, not the exit). So is a depth > 0 whose
//   t is not > 0: it underflowed, or |u| is infinite (a non-finite direction, which ODE
//   normalises to a finite one).
// - t_min > 0: the segment starts at p + t_min u (each coordinate one fma, correctly
//   rounded), so that ODE selects the first contact after t_min, as a root selection and not
//   a filter; t = t_min + a / |u| (two more roundings), and a t <= t_min is a miss.
// - t_max: the length is the largest finite double, not one from the primitive's extent:
//   ODE reads the length only in "a > length" (its last test), so every finite depth ODE
//   computes is kept, a far false hit included, and an overflowed a = inf is a miss; the
//   first contact is then compared with t_max (a t >= t_max is a miss). The trimesh's length
//   is FLT_MAX: OPCODE keeps it as a float, and a larger one would overflow there.
// - Flags: closest hit on (it matters for the trimesh only: OPCODE then keeps the nearest
//   face), first contact off (OPCODE refuses closest hit with it), backface culling off
//   (rayrobust's triangles are two-sided). ODE's default for the three is off.
//
// Threads and state. rayrobust calls the kernels from several threads at once: dInitODE2(0)
// runs once (std::call_once), and each thread that collides allocates ODE's per-thread data
// once (dAllocateODEDataForThread(dAllocateMaskAll), which allocates ODE's thread-local
// collider caches where ODE has them; Debian's build has not, so the trimesh kernel holds a
// lock: trimesh_mutex). Every call creates its geoms with no space (dCollide of two geoms needs
// none) and destroys them: nothing else is shared between calls.
//
// Aborts. Debian's ODE is built with its assertions on: dDebug prints "ODE INTERNAL ERROR" and
// calls abort(), whatever handler is set (dSetDebugHandler's handler runs before the abort, and
// only leaving it by longjmp would avoid it, through ODE's frames). So the inputs on which a
// call would abort are refused first, by exact tests, with a nonzero status (Status below),
// which rayrobust reports as the kernel's error on that case. An abort elsewhere in ODE is
// left as it is: rayrobust reports it as a crash of the case.
#include <ode/ode.h>
#include <rayrobust/plugin.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#ifndef RAYROBUST_ODE_PKG_VERSION
#define RAYROBUST_ODE_PKG_VERSION "unknown"
#endif
#ifndef RAYROBUST_ODE_DEBIAN_VERSION
#define RAYROBUST_ODE_DEBIAN_VERSION "unknown"
#endif

namespace {

static_assert(std::is_same_v<dReal, double>, "the kernels are double: ODE must be built dDOUBLE");

// The kernels' error statuses: the inputs that ODE cannot take.
enum Status : int {
  kOk = 0,
  kNoThreadData = 1,     // dAllocateODEDataForThread failed
  kZeroDirection = 2,    // dGeomRaySet normalises the direction: dxNormalize3 asserts on zero
  kBadSize = 3,          // dCreateSphere / Box / Cylinder assert a size >= 0 (NaN fails it)
  kZeroAxis = 4,         // dRFromZAxis normalises the axis: asserts on zero
  kZeroNormal = 5,       // dCreatePlane silently replaces a zero normal by the plane x = 0
  kAbortingContact = 6,  // dCollideRaySphere would abort (sphere_contact_aborts)
};

// ODE initialised, and this thread's ODE data allocated.
bool ode_ready() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  thread_local bool allocated = false;
  if (!allocated) allocated = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  return allocated;
}

// A geom destroyed with its scope.
class Geom {
 public:
  explicit Geom(dGeomID id = nullptr) : id_(id) {}
  ~Geom() {
    if (id_) dGeomDestroy(id_);
  }
  Geom(const Geom&) = delete;
  Geom& operator=(const Geom&) = delete;
  void reset(dGeomID id) {
    if (id_) dGeomDestroy(id_);
    id_ = id;
  }
  dGeomID get() const { return id_; }

 private:
  dGeomID id_;
};

// The exponent of the largest |v_i| (v nonzero and finite): v 2^-e is then exact, but for
// components far below the largest, which may round in the subnormals (their share of a
// length or a direction is below 2^-1022 of it).
int largest_exponent(const double v[3]) {
  return std::ilogb(std::max({std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])}));
}

// |v| = 2^exponent scaled, scaled = sqrt(sum (v_i 2^-e)^2) in [1, 2 sqrt(3)) (v finite and
// nonzero), the squares, sums and root rounded: within 2 units of 2^-53 relative. Kept apart
// because |v| may exceed the largest double where each v_i does not.
struct Length {
  double scaled = 0;
  int exponent = 0;
  // x / |v|, rounded once (and again where it is subnormal).
  double divide(double x) const { return std::ldexp(x / scaled, -exponent); }
  double value() const { return std::ldexp(scaled, exponent); }  // inf past the largest
};
Length length_of(const double v[3]) {
  Length l;
  l.exponent = largest_exponent(v);
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double x = std::ldexp(v[i], -l.exponent);
    sum += x * x;
  }
  l.scaled = std::sqrt(sum);
  return l;
}

// The largest finite length (see the file comment): ODE tests only "depth > length".
constexpr double kLength = std::numeric_limits<double>::max();

// The dGeomRay standing for rayrobust's ray, and how its depths map back to t.
struct OdeRay {
  Geom geom;
  Length norm;         // |u|
  double t_start = 0;  // the t of the segment's start: t_min when it was moved there
  bool moved = false;  // t_min > 0: the start is p + t_min u
  double t_min = 0, t_max = std::numeric_limits<double>::infinity();
};

// Sets `ray` up for rayrobust's ray r (its direction times `sign`: -1 gives the ray behind the
// origin, for the line) with the given length.
int make_ray(const rayrobust_ray_d& r, double sign, double length, OdeRay& ray) {
  const double u[3] = {sign * r.direction[0], sign * r.direction[1], sign * r.direction[2]};
  if (u[0] == 0 && u[1] == 0 && u[2] == 0) return kZeroDirection;
  ray.norm = length_of(u);
  ray.t_min = r.t_min;
  ray.t_max = r.t_max;
  ray.moved = r.t_min > 0;
  double start[3] = {r.origin[0], r.origin[1], r.origin[2]};
  if (ray.moved) {
    ray.t_start = r.t_min;
    for (int i = 0; i < 3; ++i) start[i] = std::fma(r.t_min, u[i], r.origin[i]);
  }
  ray.geom.reset(dCreateRay(nullptr, length));
  dGeomRaySet(ray.geom.get(), start[0], start[1], start[2], u[0], u[1], u[2]);
  dGeomRaySetClosestHit(ray.geom.get(), 1);
  dGeomRaySetFirstContact(ray.geom.get(), 0);
  dGeomRaySetBackfaceCull(ray.geom.get(), 0);
  return kOk;
}

// The hit for ODE's contact at depth `depth` (see the file comment). Every test is written
// so that a NaN depth passes it: ODE's NaN is reported as a hit with t = NaN, which
// rayrobust counts as non-finite output.
bool answer(const OdeRay& ray, double depth, rayrobust_hit_d& h) {
  if (depth <= 0) return false;  // the segment's start: not on the open ray
  const double t = ray.moved ? ray.t_start + ray.norm.divide(depth) : ray.norm.divide(depth);
  if (t >= ray.t_max || t <= ray.t_min) return false;
  h.hit = 1;
  h.t = t;
  return true;
}

// dCollide of two geoms, for at most one contact.
bool collide(dGeomID a, dGeomID b, dContactGeom& contact) {
  return dCollide(a, b, 1, &contact, sizeof contact) == 1;
}

// Whether dxSafeNormalize3 fails on v (odemath.cpp: it picks the largest |v_i| by >
// comparisons and fails where that is not > 0: v zero, or NaN where it looks first), on which
// dNormalize3 asserts.
bool normalisation_fails(const dVector3 v) {
  const dReal a0 = std::fabs(v[0]), a1 = std::fabs(v[1]), a2 = std::fabs(v[2]);
  return !(a1 > a0) && !(a2 > a0) && !(a0 > 0);
}

// Whether dCollideRaySphere would abort: its contact normal is dNormalize3(point - centre),
// which asserts where that does not normalise: a NaN point (q . q - r^2 overflowed to
// inf - inf, or the direction's normalisation gave NaN) or one that rounds onto the centre.
// ray_sphere_helper (ray.cpp) is evaluated again to its contact point, with ODE's inline dot
// product on the values the geoms hold, in its order, so bit for bit (no FMA on either side,
// as for cylinder_part below).
bool sphere_contact_aborts(dGeomID ray, const double centre[3], double radius) {
  dVector3 s, n, q;
  dGeomRayGet(ray, s, n);
  for (int i = 0; i < 3; ++i) q[i] = s[i] - centre[i];
  const dReal b = dCalcVectorDot3(q, n);
  const dReal c = dCalcVectorDot3(q, q) - radius * radius;
  dReal k = b * b - c;
  if (k < 0) return false;
  k = std::sqrt(k);
  dReal alpha = -b - k;
  if (alpha < 0) {
    alpha = -b + k;
    if (alpha < 0) return false;
  }
  if (alpha > dGeomRayGetLength(ray)) return false;
  dVector3 normal;
  for (int i = 0; i < 3; ++i) normal[i] = s[i] + alpha * n[i] - centre[i];
  return normalisation_fails(normal);
}

// Sphere: dCreateSphere(radius) at the centre; exact. ODE (ray_sphere_helper) takes the near
// root of |q + a n|^2 = r^2, q = s - centre, and the far one when the near one is behind.
int ode_sphere(void*, const void* ray_, const void* primitive, void* hit_) {
  const auto& r = *static_cast<const rayrobust_ray_d*>(ray_);
  const auto& s = *static_cast<const rayrobust_sphere_d*>(primitive);
  auto& h = *static_cast<rayrobust_hit_d*>(hit_);
  h = rayrobust_hit_d{};
  if (!ode_ready()) return kNoThreadData;
  if (!(s.radius >= 0)) return kBadSize;
  OdeRay ray;
  if (const int status = make_ray(r, 1, kLength, ray)) return status;
  if (sphere_contact_aborts(ray.geom.get(), s.centre, s.radius)) return kAbortingContact;
  Geom sphere(dCreateSphere(nullptr, s.radius));
  dGeomSetPosition(sphere.get(), s.centre[0], s.centre[1], s.centre[2]);
  dContactGeom contact;
  if (collide(ray.geom.get(), sphere.get(), contact)) answer(ray, contact.depth, h);
  return kOk;
}

// Box: ODE's box is a centre, a rotation (the identity here) and side lengths, the box
// [c - l/2, c + l/2]; lo <= x <= hi maps to l = hi - lo and c = lo/2 + hi/2 (the halvings
// exact but in the subnormals, no overflow), each rounded once: the faces ODE tests are within
// an ulp of max(|lo|, |hi|) of rayrobust's, exactly them where hi - lo and lo/2 + hi/2 are
// exact (grid cases). ODE (dCollideRayBox) is a slab test that returns the entry, or the exit
// when the entry is behind (the start inside).
int ode_box(void*, const void* ray_, const void* primitive, void* hit_) {
  const auto& r = *static_cast<const rayrobust_ray_d*>(ray_);
  const auto& b = *static_cast<const rayrobust_aabb_d*>(primitive);
  auto& h = *static_cast<rayrobust_hit_d*>(hit_);
  h = rayrobust_hit_d{};
  if (!ode_ready()) return kNoThreadData;
  double side[3], centre[3];
  for (int i = 0; i < 3; ++i) {
    side[i] = b.hi[i] - b.lo[i];
    centre[i] = 0.5 * b.lo[i] + 0.5 * b.hi[i];
    if (!(side[i] >= 0)) return kBadSize;
  }
  OdeRay ray;
  if (const int status = make_ray(r, 1, kLength, ray)) return status;
  Geom box(dCreateBox(nullptr, side[0], side[1], side[2]));
  dGeomSetPosition(box.get(), centre[0], centre[1], centre[2]);
  dContactGeom contact;
  if (collide(ray.geom.get(), box.get(), contact)) answer(ray, contact.depth, h);
  return kOk;
}

// The cylinder's part of ODE's contact, exactly as ODE chose it (dCollideRayCylinder).
// ODE's cap contact has the normal R (0, 0, +-1), which dMultiply0_331 evaluates exactly as
// +-(R[2], R[6], R[10]) (the products by 0 are zeros); a side contact's normal R (x, y, 0) / r
// is orthogonal to that column up to rounding, so never equal to it. The cap ODE tested is at
// local z = -length/2 (the base, s = 0: the local z axis is `axis`) iff it flipped the ray,
// which it does for dir_z > 0 from outside and dir_z < 0 from inside, "inside" being its
// inRadius && inCaps: those are evaluated again here with the same public inline functions of
// odemath.h on the same stored values (the ray's start and direction, the geom's position,
// rotation, radius and length), in the same order, so bit for bit as ODE did (neither contracts
// to FMA: this file is built with -ffp-contract=off, and Debian's amd64 libode has no FMA
// instruction, the x86-64 baseline having none).
int cylinder_part(dGeomID ray, dGeomID cylinder, const dContactGeom& contact) {
  const dReal* R = dGeomGetRotation(cylinder);
  const dReal* n = contact.normal;
  const bool cap = (n[0] == R[2] && n[1] == R[6] && n[2] == R[10]) ||
                   (n[0] == -R[2] && n[1] == -R[6] && n[2] == -R[10]);
  if (!cap) return 0;
  dVector3 start, direction, offset, pos, dir;
  dGeomRayGet(ray, start, direction);
  dSubtractVectors3(offset, start, dGeomGetPosition(cylinder));
  dMultiply1_331(pos, R, offset);
  dMultiply1_331(dir, R, direction);
  dReal radius = 0, length = 0;
  dGeomCylinderGetParams(cylinder, &radius, &length);
  const dReal r2 = radius * radius;
  const bool inside =
      pos[0] * pos[0] + pos[1] * pos[1] - r2 <= 0 && std::fabs(pos[2]) <= length * dReal(0.5);
  const bool base = inside ? dir[2] < 0 : dir[2] > 0;
  return base ? 1 : 2;
}

// Cylinder: ODE's cylinder is a centre, a rotation whose local z axis is the cylinder's, a
// radius and a length, with caps. rayrobust's {base + s axis + r : 0 <= s <= 1, |r| <= radius}
// maps to the centre base + axis/2 (one rounding per coordinate), the length |axis| (as
// length_of: within 2 units of 2^-53; infinite past the largest double) and dRFromZAxis(axis 2^-e)
// (ODE's own helper: it normalises the axis, dxSafeNormalize3, and completes it with dPlaneSpace,
// each to a few units of 2^-53; the exact power of two keeps its normalisation out of the
// subnormals, where it gives NaN). So the cylinder ODE tests is rayrobust's moved by a few units of
// 2^-53 of its size and position, exactly it for an axis along a coordinate axis with an exact
// centre (grid cases: dRFromZAxis then gives a signed permutation). The part is ODE's, exactly
// (cylinder_part).
int ode_cylinder(void*, const void* ray_, const void* primitive, void* hit_) {
  const auto& r = *static_cast<const rayrobust_ray_d*>(ray_);
  const auto& c = *static_cast<const rayrobust_cylinder_d*>(primitive);
  auto& h = *static_cast<rayrobust_hit_d*>(hit_);
  h = rayrobust_hit_d{};
  if (!ode_ready()) return kNoThreadData;
  if (!(c.radius >= 0)) return kBadSize;
  if (c.axis[0] == 0 && c.axis[1] == 0 && c.axis[2] == 0) return kZeroAxis;
  const double length = length_of(c.axis).value();
  OdeRay ray;
  if (const int status = make_ray(r, 1, kLength, ray)) return status;
  const int e = largest_exponent(c.axis);
  dMatrix3 rotation;
  dRFromZAxis(rotation, std::ldexp(c.axis[0], -e), std::ldexp(c.axis[1], -e),
              std::ldexp(c.axis[2], -e));
  Geom cylinder(dCreateCylinder(nullptr, c.radius, length));
  dGeomSetRotation(cylinder.get(), rotation);
  dGeomSetPosition(cylinder.get(), c.base[0] + 0.5 * c.axis[0], c.base[1] + 0.5 * c.axis[1],
                   c.base[2] + 0.5 * c.axis[2]);
  dContactGeom contact;
  if (collide(ray.geom.get(), cylinder.get(), contact) && answer(ray, contact.depth, h))
    h.part = cylinder_part(ray.geom.get(), cylinder.get(), contact);
  return kOk;
}

// The plane x . normal = offset for ODE. Its manual (the user guide's dCreatePlane) says the
// normal "must have length 1"; ODE 0.16 normalises (a, b, c, d) itself by 1 / sqrt(a^2 + b^2 +
// c^2), unscaled, so a normal longer than about 2^511 would become (0, 0, 0, 0) and one shorter
// than about 2^-537 the plane x = 0. The adapter passes the plane times 2^-e (exact), its largest
// |n_i| in [1, 2): ODE's normalisation is then its only rounding, one common factor (which does
// not move the plane) and one rounding of each of a, b, c, d (at most half an ulp each, which
// does). A zero normal is refused (kZeroNormal).
Geom make_plane(const rayrobust_plane_d& p, int& status) {
  if (p.normal[0] == 0 && p.normal[1] == 0 && p.normal[2] == 0) {
    status = kZeroNormal;
    return Geom();
  }
  const int e = largest_exponent(p.normal);
  status = kOk;
  return Geom(dCreatePlane(nullptr, std::ldexp(p.normal[0], -e), std::ldexp(p.normal[1], -e),
                           std::ldexp(p.normal[2], -e), std::ldexp(p.offset, -e)));
}

// Plane: ODE (dCollideRayPlane) computes a = (d - n . s) / (n . dir), a miss for n . dir == 0
// or a < 0.
int ode_plane(void*, const void* ray_, const void* primitive, void* hit_) {
  const auto& r = *static_cast<const rayrobust_ray_d*>(ray_);
  auto& h = *static_cast<rayrobust_hit_d*>(hit_);
  h = rayrobust_hit_d{};
  if (!ode_ready()) return kNoThreadData;
  int status = kOk;
  const Geom plane = make_plane(*static_cast<const rayrobust_plane_d*>(primitive), status);
  if (status != kOk) return status;
  OdeRay ray;
  if ((status = make_ray(r, 1, kLength, ray))) return status;
  dContactGeom contact;
  if (collide(ray.geom.get(), plane.get(), contact)) answer(ray, contact.depth, h);
  return kOk;
}

// Line: a dGeomRay has no part behind its start, so the whole line is two rays from the
// origin, along u and along -u, exactly: ODE's normalisation is odd (it scales by |u_i| and
// copies the signs), so the second ray's direction is the first's negated, and its depth
// (d - n . s) / (n . -dir) the first's a negated, bit for bit. So the line's t is ODE's
// a / |u| without its test a >= 0 (t = 0 where the origin is in the plane).
int ode_line(void*, const void* ray_, const void* primitive, void* hit_) {
  const auto& r = *static_cast<const rayrobust_ray_d*>(ray_);
  auto& h = *static_cast<rayrobust_hit_d*>(hit_);
  h = rayrobust_hit_d{};
  if (!ode_ready()) return kNoThreadData;
  int status = kOk;
  const Geom plane = make_plane(*static_cast<const rayrobust_plane_d*>(primitive), status);
  if (status != kOk) return status;
  rayrobust_ray_d line = r;
  line.t_min = 0;  // a line has no bounds
  line.t_max = std::numeric_limits<double>::infinity();
  for (const double sign : {1.0, -1.0}) {
    OdeRay ray;
    if ((status = make_ray(line, sign, kLength, ray))) return status;
    dContactGeom contact;
    if (collide(ray.geom.get(), plane.get(), contact)) {
      h.hit = 1;
      h.t = sign * ray.norm.divide(contact.depth);
      return kOk;
    }
  }
  return kOk;
}

// What the trimesh's ray callback saw: each face the ray stabs and OPCODE's barycentrics of it
// (with closest hit on, ODE calls it for every stabbed face and keeps the nearest as the
// contact, whose side1 names the face: trace looks that one up).
struct StabbedFace {
  int index = -1;
  dReal u = 0, v = 0;
};
using StabbedFaces = std::vector<StabbedFace>;
int record_face(dGeomID mesh, dGeomID, int index, dReal u, dReal v) {
  static_cast<StabbedFaces*>(dGeomGetData(mesh))->push_back({index, u, v});
  return 1;  // every face the ray stabs is a contact
}

// Debian's libode is built without ODE's thread-local storage (dTLS_ENABLED off: it exports
// the one global g_ccTrimeshCollidersCache), so every thread's trimesh collisions share one
// OPCODE ray collider and its list of stabbed faces: concurrent ones crash. The trimesh kernel
// runs under this lock, from building the mesh to destroying it. The other geoms' colliders are
// pure functions of their two geoms, which each call owns.
std::mutex& trimesh_mutex() {
  static std::mutex m;
  return m;
}

// Trimesh data destroyed with its scope (after the trimesh geom that uses it).
class TriMeshData {
 public:
  TriMeshData() : id_(dGeomTriMeshDataCreate()) {}
  ~TriMeshData() { dGeomTriMeshDataDestroy(id_); }
  TriMeshData(const TriMeshData&) = delete;
  TriMeshData& operator=(const TriMeshData&) = delete;
  dTriMeshDataID get() const { return id_; }

 private:
  dTriMeshDataID id_;
};

// Triangle: a trimesh of the one triangle, its vertices given in double
// (dGeomTriMeshDataBuildDouble, as dReal is double), at the origin with no rotation. ODE's
// trimesh ray test is OPCODE's (dCollideRTL): OPCODE converts the ray and the vertices to float
// and runs Moller-Trumbore in float, with a relative threshold |det| <= 1e-6 min(|e1|^2,
// |e2|^2) for a ray parallel to the plane; its float distance is the contact's depth. The
// contact's side1 is the triangle's index, and the ray callback (dGeomTriMeshSetRayCallback:
// "barycentric coords") receives OPCODE's u and v of that face (floats), the weights of v1 and
// v2, so b = (1 - u - v, u, v), the first computed in double: exact unless u or v is below
// 2^-30. (dCollide(mesh, ray) is the order ODE registers: side1 and the normal as dCollideRTL
// sets them.)
// A trimesh over `count` triangles (the one-triangle kernel's, or a scene kernel's whole mesh),
// each triangle with its own three vertices (a shared edge is then the same doubles in both, as
// in the case), its data kept with it: the geom is destroyed before the data it refers to.
struct TriMesh {
  std::vector<double> vertices;
  std::vector<dTriIndex> indices;
  TriMeshData data;
  StabbedFaces faces;
  Geom geom;
  TriMesh(const rayrobust_triangle_d* triangles, size_t count)
      : vertices(9 * count), indices(3 * count) {
    for (size_t i = 0; i < count; ++i) {
      const rayrobust_triangle_d& t = triangles[i];
      for (int k = 0; k < 3; ++k) {
        vertices[9 * i + size_t(k)] = t.v0[k];
        vertices[9 * i + 3 + size_t(k)] = t.v1[k];
        vertices[9 * i + 6 + size_t(k)] = t.v2[k];
      }
      for (size_t k = 0; k < 3; ++k) indices[3 * i + k] = dTriIndex(3 * i + k);
    }
    dGeomTriMeshDataBuildDouble(data.get(), vertices.data(), 3 * sizeof(double), int(3 * count),
                                indices.data(), int(3 * count), 3 * sizeof(dTriIndex));
    geom.reset(dCreateTriMesh(nullptr, data.get(), nullptr, nullptr, &record_face));
    dGeomSetData(geom.get(), &faces);
  }
  TriMesh(const TriMesh&) = delete;
  TriMesh& operator=(const TriMesh&) = delete;
};

// ODE's nearest contact of ray r with `mesh` (closest hit on), into h, under trimesh_mutex:
// the face it names (contact.side1, and the ray callback's), OPCODE's barycentrics of it.
int trace(TriMesh& mesh, const rayrobust_ray_d& r, rayrobust_hit_d& h) {
  h = rayrobust_hit_d{};
  OdeRay ray;
  if (const int status = make_ray(r, 1, FLT_MAX, ray)) return status;
  mesh.faces.clear();
  dContactGeom contact;
  if (!collide(mesh.geom.get(), ray.geom.get(), contact)) return kOk;
  const auto face = std::find_if(mesh.faces.begin(), mesh.faces.end(),
                                 [&](const StabbedFace& f) { return f.index == contact.side1; });
  if (face != mesh.faces.end() && answer(ray, contact.depth, h)) {
    h.primitive = contact.side1;
    h.b[0] = 1 - face->u - face->v;
    h.b[1] = face->u;
    h.b[2] = face->v;
  }
  return kOk;
}

int ode_trimesh(void*, const void* ray_, const void* primitive, void* hit_) {
  auto& h = *static_cast<rayrobust_hit_d*>(hit_);
  h = rayrobust_hit_d{};
  if (!ode_ready()) return kNoThreadData;
  const std::lock_guard<std::mutex> lock(trimesh_mutex());
  TriMesh mesh(static_cast<const rayrobust_triangle_d*>(primitive), 1);
  const int status = trace(mesh, *static_cast<const rayrobust_ray_d*>(ray_), h);
  h.primitive = 0;  // reserved (0) for a one-primitive kernel
  return status;
}

// The scene kernel: the whole mesh as one trimesh (ODE's own structure over it, OPCODE's
// AABB tree), built once and asked each ray; the contact names the face. Built and asked
// under trimesh_mutex, as the one-triangle kernel is (ODE's shared collider).
void* ode_mesh_build(void*, const void* primitives, size_t count) {
  if (!ode_ready() || count == 0 || count > size_t(INT32_MAX) / 3) return nullptr;
  const std::lock_guard<std::mutex> lock(trimesh_mutex());
  return new TriMesh(static_cast<const rayrobust_triangle_d*>(primitives), count);
}
int ode_mesh_intersect(void*, void* scene, const void* ray, void* hit) {
  if (!scene) return kNoThreadData;
  if (!ode_ready()) return kNoThreadData;
  const std::lock_guard<std::mutex> lock(trimesh_mutex());
  return trace(*static_cast<TriMesh*>(scene), *static_cast<const rayrobust_ray_d*>(ray),
               *static_cast<rayrobust_hit_d*>(hit));
}
void ode_mesh_release(void*, void* scene) {
  const std::lock_guard<std::mutex> lock(trimesh_mutex());
  delete static_cast<TriMesh*>(scene);
}

// The claims, with why each is ODE's to hold. Common to all: finite_output (a hit from finite
// input has a finite t: ODE tests "depth > length", so with a finite length an overflowed
// depth is a miss) and generic_decisions (ODE's manual: the contact is where the ray meets the
// geom's surface, its depth the distance from the ray's start; on well-conditioned cases any
// correct ray test in double decides right), t_positive (the ray's contract; ODE rejects
// depths < 0, the adapter the depth 0 of the segment's start and any t <= t_min) and grid_decisions
// (lattice cases, whose margins are far above double's rounding: any correct test decides them).
// Not claimed: grid_values and grid_boundaries (exactness, which ODE does not promise: it
// normalises the direction, rounding it for any ray off the coordinate axes, and the trimesh is
// float), overflow_no_false_hit (nothing in ODE's code argues it: an overflowed q . q - r^2 is
// inf - inf, whose NaN passes ODE's tests), the accuracy claims (plugins cannot carry a derived
// bound), watertight and axis_decisions (OPCODE's Moller-Trumbore is neither).
//
// Sphere, box, cylinder: nearest_root and inside_origin (ODE's sources take the near root or
// the entry, and the far one or the exit when it is behind: the first point of the surface
// ahead, which any ray test gives).
constexpr const char* kSolidClaims[] = {"finite_output", "generic_decisions", "inside_origin",
                                        "nearest_root",  "t_positive",        "grid_decisions",
                                        nullptr};
// The box adds parallel_decisions: ODE's slab test skips an axis with v_i == 0 after testing
// the start against that slab, and divides by no zero.
constexpr const char* kBoxClaims[] = {
    "finite_output",      "generic_decisions", "inside_origin",  "nearest_root",
    "parallel_decisions", "t_positive",        "grid_decisions", nullptr};
// Plane (a ray) and line: plane_decisions and plane_point (a = (d - n . s) / (n . dir) is the
// textbook quotient: decided and placed right at margins >= 2^-10 as any correct test), and
// scaled_decisions (the plane is passed at a unit-sized normal and ODE's direction is unit, so
// nothing in ODE's quotient depends on the case's scale). The line has no t_positive.
constexpr const char* kPlaneClaims[] = {
    "finite_output",    "generic_decisions", "plane_decisions", "plane_point",
    "scaled_decisions", "t_positive",        "grid_decisions",  nullptr};
constexpr const char* kLineClaims[] = {"finite_output", "generic_decisions", "plane_decisions",
                                       "plane_point",   "scaled_decisions",  "grid_decisions",
                                       nullptr};
// Trimesh: parallel_decisions (OPCODE's threshold on det is relative, 1e-6 of the squared edge,
// far below a margin of 2^-10) and scaled_decisions (ODE's API is double: a correct double test
// decides wide_scale cases, every product normal in double; OPCODE's float breaks it where the
// scale leaves float's range).
constexpr const char* kTriangleClaims[] = {"finite_output",
                                           "generic_decisions",
                                           "parallel_decisions",
                                           "scaled_decisions",
                                           "t_positive",
                                           "grid_decisions",
                                           nullptr};

// A kernel of the table; `parameters`: its hit fills the family's surface parameters.
rayrobust_kernel kernel(const char* name, const char* family, const char* const* claims,
                        rayrobust_intersect_fn intersect, bool parameters) {
  rayrobust_kernel k{};
  k.name = name;
  k.family = family;
  k.scalar = RAYROBUST_DOUBLE;
  k.claims = claims;
  k.intersect = intersect;
#ifdef RAYROBUST_REPORTS_PARAMETERS
  k.reports = parameters ? RAYROBUST_REPORTS_PARAMETERS : 0;
#else
  (void)parameters;
#endif
  return k;
}

// The trimesh as a scene kernel (the case's, or the mesh level's, whole mesh).
rayrobust_kernel scene_kernel(const char* name, const char* const* claims) {
  rayrobust_kernel k = kernel(name, "triangle", claims, nullptr, true);
  k.scene_build = ode_mesh_build;
  k.scene_intersect = ode_mesh_intersect;
  k.scene_release = ode_mesh_release;
  return k;
}

struct Plugin {
  const rayrobust_kernel kernels[7] = {
      kernel("sphere", "sphere", kSolidClaims, ode_sphere, false),
      kernel("box", "aabb", kBoxClaims, ode_box, false),
      kernel("cylinder", "cylinder", kSolidClaims, ode_cylinder, true),
      kernel("plane", "plane", kPlaneClaims, ode_plane, false),
      kernel("line", "line", kLineClaims, ode_line, false),
      kernel("trimesh", "triangle", kTriangleClaims, ode_trimesh, true),
      scene_kernel("mesh", kTriangleClaims),
  };
  // ODE's version (its header's, and pkg-config's), Debian's package version and ODE's
  // build configuration (dGetConfiguration: double precision, OPCODE, ...).
  const std::string version = std::string("ODE ") + dODE_VERSION + " (pkg-config " +
                              RAYROBUST_ODE_PKG_VERSION + ", Debian libode-dev " +
                              RAYROBUST_ODE_DEBIAN_VERSION + "; " + dGetConfiguration() + ")";
  const rayrobust_plugin plugin = {RAYROBUST_PLUGIN_ABI_VERSION,
                                   RAYROBUST_PLUGIN_SIZES,
                                   "ode",
                                   version.c_str(),
                                   sizeof kernels / sizeof kernels[0],
                                   kernels};
};

}  // namespace

extern "C" RAYROBUST_PLUGIN_EXPORT const rayrobust_plugin* RAYROBUST_PLUGIN_ENTRY(void) {
  static const Plugin plugin;
  return &plugin.plugin;
}
