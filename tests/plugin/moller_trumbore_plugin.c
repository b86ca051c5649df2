/* A plugin in plain C (include/rayrobust/plugin.h): Moller-Trumbore's ray-triangle test
 * (T. Moller, B. Trumbore, "Fast, Minimum Storage Ray/Triangle Intersection", JGT 2(1),
 * 1997), in float and double, the way a user would hand it to rayrobust, and a ray-sphere
 * test in double only. Built by tests/plugin/CMakeLists.txt; the plugin test runs it. With
 * -DRAYROBUST_TEST_DEFECT=... it is one of the broken plugins that test must refuse. */
#if defined(RAYROBUST_TEST_SLEEP)
#define _POSIX_C_SOURCE 199309L /* nanosleep */
#endif
#include <math.h>
#include <rayrobust/plugin.h>
#include <stddef.h>

#define MT_BODY(S, ray_t, tri_t, hit_t)                                                 \
  const ray_t* r = (const ray_t*)ray_;                                                  \
  const tri_t* tri = (const tri_t*)tri_;                                                \
  hit_t* h = (hit_t*)hit_;                                                              \
  S e1[3], e2[3], p[3], s[3], q[3];                                                     \
  (void)user;                                                                           \
  h->hit = 0;                                                                           \
  for (int i = 0; i < 3; ++i) {                                                         \
    e1[i] = tri->v1[i] - tri->v0[i];                                                    \
    e2[i] = tri->v2[i] - tri->v0[i];                                                    \
    s[i] = r->origin[i] - tri->v0[i];                                                   \
  }                                                                                     \
  p[0] = r->direction[1] * e2[2] - r->direction[2] * e2[1];                             \
  p[1] = r->direction[2] * e2[0] - r->direction[0] * e2[2];                             \
  p[2] = r->direction[0] * e2[1] - r->direction[1] * e2[0];                             \
  const S det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];                             \
  if (det == 0) return 0;                                                               \
  const S inv = 1 / det;                                                                \
  const S b1 = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) * inv;                         \
  if (!(b1 >= 0 && b1 <= 1)) return 0;                                                  \
  q[0] = s[1] * e1[2] - s[2] * e1[1];                                                   \
  q[1] = s[2] * e1[0] - s[0] * e1[2];                                                   \
  q[2] = s[0] * e1[1] - s[1] * e1[0];                                                   \
  const S b2 = (r->direction[0] * q[0] + r->direction[1] * q[1] + r->direction[2] * q[2]) * inv; \
  if (!(b2 >= 0 && b1 + b2 <= 1)) return 0;                                             \
  const S t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) * inv;                       \
  if (!(t > r->t_min && t < r->t_max) || !isfinite(t)) return 0;                        \
  h->hit = 1;                                                                           \
  h->t = t;                                                                             \
  h->b[0] = 1 - b1 - b2;                                                                \
  h->b[1] = b1;                                                                         \
  h->b[2] = b2;                                                                         \
  return 0;

/* With -DRAYROBUST_TEST_CRASH (or _HANG, or _STATUS=n, or _SLEEP), the float kernel crashes
 * (or hangs, or returns the error status n, or sleeps 4 s) on about one case in a thousand,
 * chosen by the bits of the ray's origin: the same cases every run. With -DRAYROBUST_TEST_SLOW it
 * works 10 ms of processor time on every case: slow, never a hang. */
#if defined(RAYROBUST_TEST_SLEEP) || defined(RAYROBUST_TEST_SLOW)
#include <time.h>
#endif
#if defined(RAYROBUST_TEST_CRASH) || defined(RAYROBUST_TEST_HANG) || \
    defined(RAYROBUST_TEST_STATUS) || defined(RAYROBUST_TEST_SLEEP)
#include <string.h>
static int unlucky(const rayrobust_ray_f* r) {
  unsigned int bits[3];
  memcpy(bits, r->origin, sizeof bits);
  return (bits[0] * 2654435761u ^ bits[1] * 40503u ^ bits[2]) % 1000u == 7u;
}
#endif

static int mt_float(void* user, const void* ray_, const void* tri_, void* hit_) {
#if defined(RAYROBUST_TEST_CRASH)
  if (unlucky((const rayrobust_ray_f*)ray_)) *(volatile int*)0 = 1;
#elif defined(RAYROBUST_TEST_STATUS)
  if (unlucky((const rayrobust_ray_f*)ray_)) return RAYROBUST_TEST_STATUS;
#elif defined(RAYROBUST_TEST_HANG)
  if (unlucky((const rayrobust_ray_f*)ray_))
    for (volatile int spin = 0;; spin = spin + 1) {
    }
#elif defined(RAYROBUST_TEST_SLEEP)
  if (unlucky((const rayrobust_ray_f*)ray_)) {
    struct timespec nap = {4, 0};
    while (nanosleep(&nap, &nap) != 0) {
    }
  }
#elif defined(RAYROBUST_TEST_SLOW)
  {
    const clock_t start = clock();
    while (clock() - start < CLOCKS_PER_SEC / 100) {
    }
  }
#endif
  MT_BODY(float, rayrobust_ray_f, rayrobust_triangle_f, rayrobust_hit_f)
}
static int mt_double(void* user, const void* ray_, const void* tri_, void* hit_) {
  MT_BODY(double, rayrobust_ray_d, rayrobust_triangle_d, rayrobust_hit_d)
}

/* The textbook quadratic, nearest root ahead. */
static int sphere_double(void* user, const void* ray_, const void* sphere_, void* hit_) {
  const rayrobust_ray_d* r = (const rayrobust_ray_d*)ray_;
  const rayrobust_sphere_d* sp = (const rayrobust_sphere_d*)sphere_;
  rayrobust_hit_d* h = (rayrobust_hit_d*)hit_;
  double f[3], a = 0, b = 0, c = -sp->radius * sp->radius;
  (void)user;
  h->hit = 0;
  for (int i = 0; i < 3; ++i) {
    f[i] = r->origin[i] - sp->centre[i];
    a += r->direction[i] * r->direction[i];
    b += 2 * r->direction[i] * f[i];
    c += f[i] * f[i];
  }
  const double disc = b * b - 4 * a * c;
  if (!(disc >= 0)) return 0;
  const double s = sqrt(disc), t0 = (-b - s) / (2 * a), t1 = (-b + s) / (2 * a);
  const double t = t0 > r->t_min ? t0 : t1;
  if (!(t > r->t_min && t < r->t_max) || !isfinite(t)) return 0;
  h->hit = 1;
  h->t = t;
  return 0;
}

static const char* const triangle_claims[] = {"finite_output", "generic_decisions",
                                              "t_positive", NULL};
static const char* const sphere_claims[] = {"finite_output", "generic_decisions", NULL};

#ifndef RAYROBUST_TEST_FAMILY
#define RAYROBUST_TEST_FAMILY "triangle"
#endif
#ifndef RAYROBUST_TEST_CLAIM
#define RAYROBUST_TEST_CLAIM "t_positive"
#endif
static const char* const float_claims[] = {"finite_output", "generic_decisions",
                                           RAYROBUST_TEST_CLAIM, NULL};

/* With -DRAYROBUST_TEST_SCENE the float kernel is a scene kernel: it keeps a copy of the
 * case's mesh and gives the nearest of its Moller-Trumbore hits, naming the triangle. With
 * -DRAYROBUST_TEST_HALF_SCENE it gives scene_build only, a defect rayrobust refuses. */
#if defined(RAYROBUST_TEST_SCENE) || defined(RAYROBUST_TEST_HALF_SCENE)
#include <stdlib.h>
#include <string.h>
typedef struct mesh_f {
  size_t count;
  rayrobust_triangle_f triangles[];
} mesh_f;
static void* mesh_build(void* user, const void* primitives, size_t count) {
  (void)user;
  mesh_f* m = (mesh_f*)malloc(sizeof(mesh_f) + count * sizeof(rayrobust_triangle_f));
  if (!m) return NULL;
  m->count = count;
  memcpy(m->triangles, primitives, count * sizeof(rayrobust_triangle_f));
  return m;
}
static int mesh_intersect(void* user, void* scene, const void* ray, void* hit_) {
  const mesh_f* m = (const mesh_f*)scene;
  rayrobust_hit_f* best = (rayrobust_hit_f*)hit_;
  best->hit = 0;
  for (size_t i = 0; i < m->count; ++i) {
    rayrobust_hit_f h = {0};
    mt_float(user, ray, &m->triangles[i], &h);
    if (h.hit && (!best->hit || h.t < best->t)) {
      *best = h;
      best->primitive = (int32_t)i;
    }
  }
  return 0;
}
static void mesh_release(void* user, void* scene) {
  (void)user;
  free(scene);
}
#define FLOAT_NAME "mesh"
#ifdef RAYROBUST_TEST_HALF_SCENE
#define FLOAT_FUNCTIONS .scene_build = mesh_build
#else
#define FLOAT_FUNCTIONS \
  .scene_build = mesh_build, .scene_intersect = mesh_intersect, .scene_release = mesh_release
#endif
#else
#define FLOAT_NAME "moller_trumbore"
#define FLOAT_FUNCTIONS .intersect = mt_float
#endif

static const rayrobust_kernel kernels[] = {
    {.name = FLOAT_NAME,
     .family = RAYROBUST_TEST_FAMILY,
     .scalar = RAYROBUST_FLOAT,
     .claims = float_claims,
     FLOAT_FUNCTIONS,
     .reports = RAYROBUST_REPORTS_PARAMETERS},
    {.name = "moller_trumbore",
     .family = "triangle",
     .scalar = RAYROBUST_DOUBLE,
     .claims = triangle_claims,
     .intersect = mt_double,
     .reports = RAYROBUST_REPORTS_PARAMETERS},
    {.name = "textbook",
     .family = "sphere",
     .scalar = RAYROBUST_DOUBLE,
     .claims = sphere_claims,
     .intersect = sphere_double},
};

#ifndef RAYROBUST_TEST_VERSION
#define RAYROBUST_TEST_VERSION RAYROBUST_PLUGIN_ABI_VERSION
#endif
#ifndef RAYROBUST_TEST_NAME
#define RAYROBUST_TEST_NAME "cmt"
#endif
static const rayrobust_plugin plugin = {RAYROBUST_TEST_VERSION, RAYROBUST_PLUGIN_SIZES,
                                        RAYROBUST_TEST_NAME, "1.0",
                                        sizeof kernels / sizeof kernels[0], kernels};

#ifndef RAYROBUST_TEST_NO_ENTRY
RAYROBUST_PLUGIN_EXPORT const rayrobust_plugin* RAYROBUST_PLUGIN_ENTRY(void) { return &plugin; }
#else
RAYROBUST_PLUGIN_EXPORT const rayrobust_plugin* some_other_entry(void) { return &plugin; }
#endif
