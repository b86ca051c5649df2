/* rayrobust's plugin ABI: how a kernel compiled outside rayrobust (in C, C++, Rust, ISPC, or
 * inside a library) is given to it to be judged. Plain C (C99), no dependency.
 *
 * A plugin is a shared library that exports one function, RAYROBUST_PLUGIN_ENTRY, which
 * returns a rayrobust_plugin: its ABI version, the sizes of this header's structs as the
 * plugin was compiled, its name, and a table of kernels. rayrobust checks all of it when it
 * loads the library (`rayrobust run --plugin PATH.so`) and refuses, with one line and exit
 * status 2, a plugin whose version, sizes, family, scalar or claim names it does not know.
 * Its kernels then appear as `<plugin>:<kernel>` beside the built-in ones.
 *
 * A kernel is a function of (user, ray, primitive, hit): the ray and the primitive in the
 * kernel's scalar (float or double), as the structs below for its family; it fills the hit
 * and returns 0, or RAYROBUST_UNSUPPORTED for a primitive outside what it takes (a Bezier
 * patch of a degree it has no form for): rayrobust then leaves the case out of the kernel's
 * outcomes and counts it (the tally's counter "unsupported"). Any other value is an error
 * of the kernel, which rayrobust reports. It is
 * called from several threads at once, with the same user pointer: it must not keep state
 * between calls. The ray is {origin + t direction : t_min < t < t_max}: direction has any
 * length, nothing assumes it is a unit vector.
 *
 * Everything a plugin hands over (names, tables, claim lists) must stay valid until the
 * library is unloaded, which rayrobust does only at exit.
 */
#ifndef RAYROBUST_PLUGIN_H
#define RAYROBUST_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Incremented on any change of the structs or functions below. */
#define RAYROBUST_PLUGIN_ABI_VERSION 2

/* What a kernel returns for a primitive it does not take (see above): a value no kernel's own
 * error statuses use by accident (ABI 1 kernels return small error numbers, 2 among them:
 * ODE's client refuses a zero direction with 2, an error that counts against it). */
#define RAYROBUST_UNSUPPORTED 0x52525553

/* The entry point's name, and how a plugin declares it. */
#define RAYROBUST_PLUGIN_ENTRY rayrobust_plugin_entry
#if defined(_WIN32)
#define RAYROBUST_PLUGIN_EXPORT __declspec(dllexport)
#else
#define RAYROBUST_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* The scalar a kernel computes in. */
typedef enum rayrobust_scalar { RAYROBUST_FLOAT = 1, RAYROBUST_DOUBLE = 2 } rayrobust_scalar;

/* The ray: origin + t direction for t_min < t < t_max (by default 0 and infinity; an epsilon
 * policy raises t_min). */
typedef struct rayrobust_ray_f {
  float origin[3], direction[3];
  float t_min, t_max;
} rayrobust_ray_f;
typedef struct rayrobust_ray_d {
  double origin[3], direction[3];
  double t_min, t_max;
} rayrobust_ray_d;

/* The primitives, one per family (the family names are the strings below). */
/* "triangle": the triangle v0 v1 v2. */
typedef struct rayrobust_triangle_f {
  float v0[3], v1[3], v2[3];
} rayrobust_triangle_f;
typedef struct rayrobust_triangle_d {
  double v0[3], v1[3], v2[3];
} rayrobust_triangle_d;
/* "sphere": |x - centre| = radius. */
typedef struct rayrobust_sphere_f {
  float centre[3], radius;
} rayrobust_sphere_f;
typedef struct rayrobust_sphere_d {
  double centre[3], radius;
} rayrobust_sphere_d;
/* "plane" (a ray: t > t_min) and "line" (the whole line: any t): x . normal = offset. */
typedef struct rayrobust_plane_f {
  float normal[3], offset;
} rayrobust_plane_f;
typedef struct rayrobust_plane_d {
  double normal[3], offset;
} rayrobust_plane_d;
/* "quadric": A x^2 + B y^2 + C z^2 + D xy + E xz + F yz + G x + H y + J z + K = 0, the
 * coefficients in that order. */
typedef struct rayrobust_quadric_f {
  float coefficient[10];
} rayrobust_quadric_f;
typedef struct rayrobust_quadric_d {
  double coefficient[10];
} rayrobust_quadric_d;
/* "convex": the intersection of the half-spaces x . normal[i] <= offset[i], i < count. */
#define RAYROBUST_MAX_FACES 16
typedef struct rayrobust_convex_f {
  float normal[RAYROBUST_MAX_FACES][3], offset[RAYROBUST_MAX_FACES];
  size_t count;
} rayrobust_convex_f;
typedef struct rayrobust_convex_d {
  double normal[RAYROBUST_MAX_FACES][3], offset[RAYROBUST_MAX_FACES];
  size_t count;
} rayrobust_convex_d;
/* "cylinder": the solid {base + s axis + r : 0 <= s <= 1, r . axis = 0, |r| <= radius}. */
typedef struct rayrobust_cylinder_f {
  float base[3], axis[3], radius;
} rayrobust_cylinder_f;
typedef struct rayrobust_cylinder_d {
  double base[3], axis[3], radius;
} rayrobust_cylinder_d;
/* "aabb": the box lo <= x <= hi. */
typedef struct rayrobust_aabb_f {
  float lo[3], hi[3];
} rayrobust_aabb_f;
typedef struct rayrobust_aabb_d {
  double lo[3], hi[3];
} rayrobust_aabb_d;
/* "obb": the box |axis[i] . (x - centre)| <= half[i], i < 3. */
typedef struct rayrobust_obb_f {
  float centre[3], axis[3][3], half[3];
} rayrobust_obb_f;
typedef struct rayrobust_obb_d {
  double centre[3], axis[3][3], half[3];
} rayrobust_obb_d;
/* "kdop": lo[j] <= n_j . x <= hi[j] for j < k / 2, k 14, 18 or 26, over rayrobust's fixed
 * normals (the axes, then the corner diagonals (1, 1, 1), (1, 1, -1), (1, -1, 1),
 * (-1, 1, 1) for k 14 and 26, then the edge diagonals (1, 1, 0), (1, -1, 0), (1, 0, 1),
 * (1, 0, -1), (0, 1, 1), (0, 1, -1) for k 18 and 26); entries past k / 2 are unused. */
typedef struct rayrobust_kdop_f {
  int32_t k;
  float lo[13], hi[13];
} rayrobust_kdop_f;
typedef struct rayrobust_kdop_d {
  int32_t k;
  double lo[13], hi[13];
} rayrobust_kdop_d;

/* "bezier": the Bezier patch of degree m x n, sum_ij B^m_i(u) B^n_j(v) p[(n + 1) i + j] over
 * (u, v) in [0, 1]^2, m = degree_u and n = degree_v in 1 .. RAYROBUST_MAX_BEZIER_DEGREE
 * (bicubic: p[4 i + j]); the entries past (m + 1)(n + 1) are zero
 * (rayrobust/geom/bezier.hpp). (ABI 1 carried bicubic patches only, as p[16][3].) */
#define RAYROBUST_MAX_BEZIER_DEGREE 7
typedef struct rayrobust_bezier_f {
  int32_t degree_u, degree_v;
  float p[(RAYROBUST_MAX_BEZIER_DEGREE + 1) * (RAYROBUST_MAX_BEZIER_DEGREE + 1)][3];
} rayrobust_bezier_f;
typedef struct rayrobust_bezier_d {
  int32_t degree_u, degree_v;
  double p[(RAYROBUST_MAX_BEZIER_DEGREE + 1) * (RAYROBUST_MAX_BEZIER_DEGREE + 1)][3];
} rayrobust_bezier_d;

/* "bilinear": the bilinear patch (1 - v)((1 - u) q[0] + u q[1]) + v((1 - u) q[2] + u q[3]) over
 * (u, v) in [0, 1]^2, corners q00, q10, q01, q11 (rayrobust/geom/bilinear.hpp). */
typedef struct rayrobust_bilinear_f {
  float q[4][3];
} rayrobust_bilinear_f;
typedef struct rayrobust_bilinear_d {
  double q[4][3];
} rayrobust_bilinear_d;

/* What a kernel answers. hit: 1 for a hit, 0 for a miss (then nothing else is read).
 * t: the hit's parameter. b: a triangle's barycentrics, b[i] the weight of v_i (a Bezier
 * patch's or a bilinear patch's hit: b[0], b[1] its (u, v)). part: the
 * cylinder's part (0 the side, 1 the base cap, 2 the top cap) or the convex face entered
 * (or left, from inside). primitive: reserved for scene kernels (the index of the primitive
 * hit); 0. */
typedef struct rayrobust_hit_f {
  int32_t hit, part, primitive, reserved;
  float t, b[3];
} rayrobust_hit_f;
typedef struct rayrobust_hit_d {
  int32_t hit, part, primitive, reserved;
  double t, b[3];
} rayrobust_hit_d;

/* rayrobust_kernel.reports: the hit's surface parameters are the kernel's. */
#define RAYROBUST_REPORTS_PARAMETERS 1u

/* ray, primitive and hit are the structs of the kernel's family and scalar. */
typedef int (*rayrobust_intersect_fn)(void* user, const void* ray, const void* primitive,
                                      void* hit);

typedef struct rayrobust_kernel {
  const char* name;   /* unique in the plugin: letters, digits, '_', '.', '-' */
  const char* family; /* "triangle", "sphere", "plane", "line", "quadric", "convex",
                         "cylinder", "aabb", "obb", "kdop", "bezier", "bilinear" */
  rayrobust_scalar scalar;
  /* The claims the kernel makes, by name, from rayrobust's catalogue (`rayrobust list
   * --claims`); NULL-terminated; NULL for none. */
  const char* const* claims;
  rayrobust_intersect_fn intersect;
  void* user; /* passed to intersect (and the scene functions) as is */
  /* A scene kernel (a whole mesh behind a library's own acceleration structure) gives these
   * three instead of intersect: build a scene over `count` primitives (an array of the
   * family's struct; a triangle case's whole mesh, one primitive in the other families),
   * intersect one ray with it (the hit's primitive is the index of the primitive hit), and
   * release it. rayrobust builds one scene per case and call, in the thread that intersects
   * it and releases it; other threads build their own at the same time. At the mesh level
   * (a triangle scene kernel) it builds one scene per mesh and scalar, in a worker process,
   * and intersects every ray of that mesh with it before releasing it. scene_build returns
   * NULL on an error. */
  void* (*scene_build)(void* user, const void* primitives, size_t count);
  int (*scene_intersect)(void* user, void* scene, const void* ray, void* hit);
  void (*scene_release)(void* user, void* scene);
  /* What the hit reports besides hit and t: RAYROBUST_REPORTS_PARAMETERS when it fills the
   * family's surface parameters (a triangle's b, a cylinder's or polyhedron's part). Those
   * of a kernel that does not are not judged, and it may not claim grid_values. */
  uint32_t reports;
} rayrobust_kernel;

typedef struct rayrobust_plugin {
  uint32_t abi_version; /* RAYROBUST_PLUGIN_ABI_VERSION */
  /* RAYROBUST_PLUGIN_SIZES: the sizes of this header's structs as the plugin saw them. */
  uint32_t sizes[8];
  const char* name;    /* the plugin's name: its kernels are "<name>:<kernel name>" */
  const char* version; /* free text, recorded in the results */
  size_t kernel_count;
  const rayrobust_kernel* kernels;
} rayrobust_plugin;

#define RAYROBUST_PLUGIN_SIZES                                                     \
  {                                                                                \
    (uint32_t)sizeof(rayrobust_plugin), (uint32_t)sizeof(rayrobust_kernel),        \
        (uint32_t)sizeof(rayrobust_ray_f), (uint32_t)sizeof(rayrobust_ray_d),      \
        (uint32_t)sizeof(rayrobust_hit_f), (uint32_t)sizeof(rayrobust_hit_d),      \
        (uint32_t)sizeof(rayrobust_convex_f), (uint32_t)sizeof(rayrobust_convex_d) \
  }

/* The one function a plugin exports. */
typedef const rayrobust_plugin* (*rayrobust_plugin_entry_fn)(void);
RAYROBUST_PLUGIN_EXPORT const rayrobust_plugin* RAYROBUST_PLUGIN_ENTRY(void);

#ifdef __cplusplus
}
#endif

#endif /* RAYROBUST_PLUGIN_H */
