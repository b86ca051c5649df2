// Tests of the Embree plugin (embree_plugin.cpp), loaded with dlopen as rayrobust loads a
// plugin: the entry and its table; each kernel on cases far from any boundary (hit, t,
// barycentrics in rayrobust's order, misses, the ray's t_min and t_max, an origin on the
// surface); the scene kernels on meshes (a shared edge, a fan around a vertex, the nearer of
// two triangles: primitive index and t); the subdivision kernels against the exact Bezier
// patch (the basis change and its rounding, hits within the tessellation's chord error and
// converging as the rate grows, the patch's (u, v), nothing hit beyond the patch); and calls
// from several threads at once, the first of them racing to make the device. Exit status 0
// if every check passes.
// Usage: embree_scene_test PLUGIN.so NOSCENE_PLUGIN.so [noscene]
//   PLUGIN.so must offer the scene kernels unless "noscene" is given; NOSCENE_PLUGIN.so never.
#include <dlfcn.h>
#include <rayrobust/plugin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "bspline_from_bezier.hpp"

namespace {

int failures = 0, checks = 0;

void check(bool ok, const std::string& what) {
  ++checks;
  if (!ok) {
    ++failures;
    std::fprintf(stderr, "FAIL: %s\n", what.c_str());
  }
}

bool near(double a, double b, double tolerance) { return std::fabs(a - b) <= tolerance; }

const rayrobust_plugin* load(const char* path) {
  void* handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    std::fprintf(stderr, "FAIL: cannot load %s: %s\n", path, e ? e : "?");
    return nullptr;
  }
  const auto entry =
      reinterpret_cast<rayrobust_plugin_entry_fn>(dlsym(handle, "rayrobust_plugin_entry"));
  if (!entry) {
    std::fprintf(stderr, "FAIL: %s exports no rayrobust_plugin_entry\n", path);
    return nullptr;
  }
  return entry();
}

const rayrobust_kernel* find(const rayrobust_plugin& p, const std::string& name) {
  for (size_t i = 0; i < p.kernel_count; ++i)
    if (p.kernels[i].name == name) return &p.kernels[i];
  return nullptr;
}

bool has_claim(const rayrobust_kernel& k, const std::string& claim) {
  for (size_t i = 0; k.claims && k.claims[i]; ++i)
    if (k.claims[i] == claim) return true;
  return false;
}

rayrobust_ray_f make_ray(std::array<double, 3> o, std::array<double, 3> d, float t_min = 0,
                         float t_max = INFINITY) {
  return {{float(o[0]), float(o[1]), float(o[2])},
          {float(d[0]), float(d[1]), float(d[2])},
          t_min,
          t_max};
}

// The table: ABI, sizes, name, version, and which kernels give intersect or scene functions.
void check_table(const rayrobust_plugin& p, bool scene, const std::string& which) {
  const uint32_t sizes[8] = RAYROBUST_PLUGIN_SIZES;
  check(p.abi_version == RAYROBUST_PLUGIN_ABI_VERSION, which + ": ABI version");
  check(std::memcmp(p.sizes, sizes, sizeof sizes) == 0, which + ": struct sizes");
  check(p.name && std::string(p.name) == "embree", which + ": name is embree");
  const std::string version = p.version ? p.version : "";
  check(version.rfind("Embree 3.", 0) == 0 && version.find("libembree-dev") != std::string::npos,
        which + ": version names Embree and the Debian package: " + version);
  std::vector<std::string> expected = {"triangle", "triangle_robust", "sphere",  "sphere_robust",
                                       "subdiv2",  "subdiv8",         "subdiv32"};
  if (scene) expected.insert(expected.end(), {"mesh", "mesh_robust"});
  check(p.kernel_count == expected.size(), which + ": kernel count");
  for (const auto& name : expected) check(find(p, name) != nullptr, which + ": has " + name);
  for (size_t i = 0; i < p.kernel_count; ++i) {
    const rayrobust_kernel& k = p.kernels[i];
    const std::string at = which + ": " + k.name + ": ";
    const bool is_scene = k.scene_build || k.scene_intersect || k.scene_release;
    check(k.scalar == RAYROBUST_FLOAT, at + "float");
    check(is_scene == (std::string(k.name).rfind("mesh", 0) == 0), at + "scene functions");
    if (is_scene)
      check(!k.intersect && k.scene_build && k.scene_intersect && k.scene_release,
            at + "a scene kernel gives all three scene functions and no intersect");
    else
      check(k.intersect != nullptr, at + "intersect");
    const bool robust = std::string(k.name).find("_robust") != std::string::npos;
    const bool triangle = std::string(k.family) == "triangle";
    const bool bezier = std::string(k.family) == "bezier";
    check(has_claim(k, "finite_output") && has_claim(k, "t_positive"),
          at + "the claims every kernel states");
    // A tessellation decides against its chords, not the patch: no decision claim.
    check(has_claim(k, "generic_decisions") == !bezier,
          at + "generic_decisions iff not a tessellated patch");
    check(has_claim(k, "watertight") == (robust && triangle),
          at + "watertight iff a robust triangle kernel");
    check(((k.reports & RAYROBUST_REPORTS_PARAMETERS) != 0) == (triangle || bezier),
          at + "reports its parameters iff a triangle or subdivision kernel");
    check(bezier == (std::string(k.name).rfind("subdiv", 0) == 0),
          at + "the bezier family iff a subdivision kernel");
  }
}

// A triangle that is not axis-aligned, and the point of barycentrics {0.5, 0.125, 0.375}:
// distinct weights, so that a swap of u and v (or of b0) shows.
const rayrobust_triangle_f tilted_triangle = {{1, 2, 3}, {5, 1, 2}, {2, 6, 1}};
constexpr double weights[3] = {0.5, 0.125, 0.375};
std::array<double, 3> point_of(const rayrobust_triangle_f& tri, const double b[3]) {
  std::array<double, 3> p{};
  for (int i = 0; i < 3; ++i) p[i] = b[0] * tri.v0[i] + b[1] * tri.v1[i] + b[2] * tri.v2[i];
  return p;
}

// A ray from p - 3 d along d (d not a unit vector): it meets p at t = 3.
rayrobust_ray_f ray_to(std::array<double, 3> p, std::array<double, 3> d, float t_min = 0,
                       float t_max = INFINITY) {
  return make_ray({p[0] - 3 * d[0], p[1] - 3 * d[1], p[2] - 3 * d[2]}, d, t_min, t_max);
}

rayrobust_hit_f run(const rayrobust_kernel& k, const rayrobust_ray_f& ray, const void* primitive,
                    const std::string& what) {
  rayrobust_hit_f h;
  std::memset(&h, 0x7f, sizeof h);  // garbage, which a kernel must overwrite
  const int status = k.intersect(k.user, &ray, primitive, &h);
  check(status == 0, std::string(k.name) + ": " + what + ": status " + std::to_string(status));
  return h;
}

void check_triangle_kernel(const rayrobust_kernel& k) {
  const std::string name = k.name;
  const std::array<double, 3> p = point_of(tilted_triangle, weights), d = {0.25, -0.5, 1.5};
  rayrobust_hit_f h = run(k, ray_to(p, d), &tilted_triangle, "interior hit");
  check(h.hit == 1 && near(h.t, 3, 1e-5),
        name + ": interior hit at t = 3, t " + std::to_string(h.t));
  check(near(h.b[0], weights[0], 1e-5) && near(h.b[1], weights[1], 1e-5) &&
            near(h.b[2], weights[2], 1e-5),
        name + ": barycentrics {1 - u - v, u, v} are the weights of v0, v1, v2: " +
            std::to_string(h.b[0]) + " " + std::to_string(h.b[1]) + " " + std::to_string(h.b[2]));
  check(h.primitive == 0 && h.part == 0, name + ": primitive and part 0");

  // Away from the triangle: behind the origin, and beside it (b1 = -0.25).
  h = run(k, make_ray({p[0] - 3 * d[0], p[1] - 3 * d[1], p[2] - 3 * d[2]}, {-d[0], -d[1], -d[2]}),
          &tilted_triangle, "behind");
  check(h.hit == 0, name + ": a triangle behind the origin is missed");
  const double outside[3] = {0.75, -0.25, 0.5};
  h = run(k, ray_to(point_of(tilted_triangle, outside), d), &tilted_triangle, "beside");
  check(h.hit == 0, name + ": a ray beside the triangle misses");

  // The ray's interval: the hit at t = 3 is outside (0, 2.9) and (3.1, inf), inside (2.9, 3.1).
  h = run(k, ray_to(p, d, 0, 2.9f), &tilted_triangle, "t_max");
  check(h.hit == 0, name + ": no hit beyond t_max");
  h = run(k, ray_to(p, d, 3.1f), &tilted_triangle, "t_min");
  check(h.hit == 0, name + ": no hit before t_min");
  h = run(k, ray_to(p, d, 2.9f, 3.1f), &tilted_triangle, "interval");
  check(h.hit == 1 && near(h.t, 3, 1e-5), name + ": a hit inside (t_min, t_max)");

  // An origin exactly on the triangle: the ray leaves it at t = 0, which is not on the ray
  // (Embree's robust test reports t = -0 there when given tnear = 0).
  const rayrobust_triangle_f flat = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
  h = run(k, make_ray({1, 1, 0}, {0.25, 0.5, 1}), &flat, "origin on it");
  check(!(h.hit == 1 && !(h.t > 0)), name + ": no hit at t <= 0 from an origin on the triangle");
}

void check_sphere_kernel(const rayrobust_kernel& k) {
  const std::string name = k.name;
  const rayrobust_sphere_f s = {{1, 2, 3}, 2};
  rayrobust_hit_f h = run(k, make_ray({1.5, 2, -5}, {0, 0, 2}), &s, "outside");
  // The line x = 1.5 meets the sphere at z = 3 -+ sqrt(4 - 0.25): t = (8 -+ sqrt(3.75)) / 2.
  check(h.hit == 1 && near(h.t, (8 - std::sqrt(3.75)) / 2, 1e-5),
        name + ": from outside, the near root, t " + std::to_string(h.t));
  check(h.b[0] == 0 && h.b[1] == 0 && h.b[2] == 0 && h.primitive == 0, name + ": b, primitive 0");
  h = run(k, make_ray({1, 2.5, 3}, {0, 0, 0.5}), &s, "inside");
  check(h.hit == 1 && near(h.t, 2 * std::sqrt(3.75), 1e-5),
        name + ": from inside, the far side, t " + std::to_string(h.t));
  h = run(k, make_ray({1, 2, 10}, {0, 0, 1}), &s, "behind");
  check(h.hit == 0, name + ": a sphere behind the origin is missed");
  h = run(k, make_ray({3.5, 2, -5}, {0, 0, 1}), &s, "beside");
  check(h.hit == 0, name + ": a ray beside the sphere misses");
  h = run(k, make_ray({1.5, 2, -5}, {0, 0, 2}, 0, 2), &s, "t_max");
  check(h.hit == 0, name + ": no hit beyond t_max");
  // An origin exactly on the sphere, heading in: the far side, at t = 2 (Embree reports t = 0
  // there when given tnear = 0).
  const rayrobust_sphere_f unit = {{0, 0, 0}, 1};
  h = run(k, make_ray({0, 0, -1}, {0, 0, 1}), &unit, "origin on it");
  check(h.hit == 1 && near(h.t, 2, 1e-5),
        name + ": from an origin on the sphere, the far side, t " + std::to_string(h.t));
  h = run(k, make_ray({1.5, 2, -5}, {0, 0, 2}, 3.5f), &s, "t_min");
  check(h.hit == 1 && near(h.t, (8 + std::sqrt(3.75)) / 2, 1e-5),
        name + ": with the near root before t_min, the far one, t " + std::to_string(h.t));
}

// --- the subdivision kernels -------------------------------------------------------------

using Vec = std::array<double, 3>;
Vec operator+(Vec a, Vec b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec operator-(Vec a, Vec b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec operator*(double s, Vec a) { return {s * a[0], s * a[1], s * a[2]}; }
double dot(Vec a, Vec b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double length(Vec a) { return std::sqrt(dot(a, a)); }
Vec cross(Vec a, Vec b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec point(const rayrobust_bezier_f& b, int i, int j) {
  const float* p = b.p[4 * i + j];
  return {p[0], p[1], p[2]};
}

// The cubic Bernstein polynomials and their derivatives, and the uniform cubic B-spline basis
// (N_0 = (1 - t)^3 / 6, N_1 = (3 t^3 - 6 t^2 + 4) / 6, N_2 = (-3 t^3 + 3 t^2 + 3 t + 1) / 6,
// N_3 = t^3 / 6), each the test's own, in double.
double bernstein(int i, double t) {
  const double s = 1 - t, c[4] = {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
  return c[i];
}
double bernstein_derivative(int i, double t) {
  const double s = 1 - t,
               c[4] = {-3 * s * s, 3 * s * s - 6 * t * s, 6 * t * s - 3 * t * t, 3 * t * t};
  return c[i];
}
double bspline_basis(int i, double t) {
  const double c[4] = {(1 - t) * (1 - t) * (1 - t) / 6, (3 * t * t * t - 6 * t * t + 4) / 6,
                       (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6, t * t * t / 6};
  return c[i];
}

// The Bezier patch at (u, v), or its derivative along u (du) or v (dv).
Vec bezier_at(const rayrobust_bezier_f& b, double u, double v, bool du = false, bool dv = false) {
  Vec q{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      q = q + ((du ? bernstein_derivative(i, u) : bernstein(i, u)) *
               (dv ? bernstein_derivative(j, v) : bernstein(j, v))) *
                  point(b, i, j);
  return q;
}
// The uniform bicubic B-spline patch of the points c (c[4 i + j], i along u) at (u, v).
template <class T>
Vec bspline_at(const T (&c)[16][3], double u, double v) {
  Vec q{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const T* x = c[4 * i + j];
      q = q + (bspline_basis(i, u) * bspline_basis(j, v)) *
                  Vec{double(x[0]), double(x[1]), double(x[2])};
    }
  return q;
}

// A wavy patch, tilted and moved off the axes (so no coordinate is special), offset by
// `offset` in every coordinate. Its points are floats, as a case's are.
rayrobust_bezier_f wavy_patch(double offset) {
  rayrobust_bezier_f b{};
  b.degree_u = b.degree_v = 3;
  const double c = std::cos(0.4), s = std::sin(0.4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const Vec flat = {i + 0.15 * std::sin(2.1 * i + 1.3 * j),
                        j + 0.15 * std::cos(1.7 * i - 0.9 * j),
                        0.6 * std::sin(1.1 * i + 0.8 * j + 0.3)};
      const Vec tilted = {c * flat[0] - s * flat[2], flat[1], s * flat[0] + c * flat[2]};
      for (int k = 0; k < 3; ++k) b.p[4 * i + j][k] = float(tilted[k] + offset + 0.25 * k);
    }
  return b;
}
double largest_coordinate(const rayrobust_bezier_f& b) {
  double m = 0;
  for (const auto& p : b.p)
    for (float x : p) m = std::max(m, double(std::fabs(x)));
  return m;
}

// A bound on the distance between the patch and its linear interpolation on triangles of a
// grid of step h in (u, v): (h^2 / 8)(M_uu + 2 M_uv + M_vv), M the bounds of the second
// derivatives (Filip, Magedson and Markot, "Surface algorithms using bounds on derivatives",
// CAGD 3, 1986). Bounded from the control net: q_uu = 6 sum B^1_i(u) B^3_j(v) (p_(i+2)j -
// 2 p_(i+1)j + p_ij), weights that sum to 1, so M_uu <= 6 max |second difference| (and
// M_uv <= 9 max |mixed difference|).
double chord_error_bound(const rayrobust_bezier_f& b, int rate) {
  double m_uu = 0, m_vv = 0, m_uv = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      if (i < 2)
        m_uu = std::max(m_uu,
                        6 * length(point(b, i + 2, j) - 2 * point(b, i + 1, j) + point(b, i, j)));
      if (j < 2)
        m_vv = std::max(m_vv,
                        6 * length(point(b, i, j + 2) - 2 * point(b, i, j + 1) + point(b, i, j)));
      if (i < 3 && j < 3)
        m_uv = std::max(m_uv, 9 * length(point(b, i + 1, j + 1) - point(b, i + 1, j) -
                                         point(b, i, j + 1) + point(b, i, j)));
    }
  const double h = 1.0 / rate;
  return h * h / 8 * (m_uu + 2 * m_uv + m_vv);
}

// The B-spline points of bspline_from_bezier.hpp, checked: in double, the B-spline patch of
// them is the Bezier patch (the basis identity the conversion inverts, so a wrong coefficient
// shows); in float, as the kernels compute them, the Bezier points they stand for (the
// B-spline-to-Bezier map, in double) are within the rounding bound of the header. Returns the
// float conversion's largest error in the Bezier points.
double check_basis_change(const rayrobust_bezier_f& b, const std::string& what) {
  double p_double[16][3], b_double[16][3];
  for (int k = 0; k < 16; ++k)
    for (int c = 0; c < 3; ++c) p_double[k][c] = b.p[k][c];
  rayrobust::embree_client::bspline_from_bezier(p_double, b_double);
  double identity_error = 0;
  for (double u : {0.0, 0.3, 0.5, 0.85, 1.0})
    for (double v : {0.0, 0.2, 0.5, 0.7, 1.0})
      identity_error =
          std::max(identity_error, length(bspline_at(b_double, u, v) - bezier_at(b, u, v)));
  const double size = largest_coordinate(b);
  check(identity_error <= 1e-12 * size,
        what + ": the B-spline patch of the converted points is the Bezier patch (error " +
            std::to_string(identity_error) + ")");

  float b_float[16][3];
  rayrobust::embree_client::bspline_from_bezier(b.p, b_float);
  // The B-spline-to-Bezier map per direction (bspline_from_bezier.hpp's first formula), in
  // double: the Bezier points the float B-spline points stand for.
  const auto to_bezier = [](const double(&in)[4]) {
    return std::array<double, 4>{(in[0] + 4 * in[1] + in[2]) / 6, (2 * in[1] + in[2]) / 3,
                                 (in[1] + 2 * in[2]) / 3, (in[1] + 4 * in[2] + in[3]) / 6};
  };
  double conversion_error = 0;
  for (int c = 0; c < 3; ++c) {
    double rows[16];
    for (int i = 0; i < 4; ++i) {
      const double in[4] = {b_float[4 * i][c], b_float[4 * i + 1][c], b_float[4 * i + 2][c],
                            b_float[4 * i + 3][c]};
      const auto out = to_bezier(in);
      for (int j = 0; j < 4; ++j) rows[4 * i + j] = out[std::size_t(j)];
    }
    for (int j = 0; j < 4; ++j) {
      const double in[4] = {rows[j], rows[4 + j], rows[8 + j], rows[12 + j]};
      const auto out = to_bezier(in);
      for (int i = 0; i < 4; ++i)
        conversion_error =
            std::max(conversion_error, std::fabs(out[std::size_t(i)] - b.p[4 * i + j][c]));
    }
  }
  // Each pass rounds 4 operations per output on values weighted by at most 15 in absolute sum
  // (6 + 7 + 2): the first leaves at most 4 u 15 M on values below 15 M (u = 2^-24, M the
  // largest coordinate), the second carries that times 15 and adds 4 u 15 (15 M); the map
  // back has weights of absolute sum 1 per direction, so adds nothing.
  const double unit_roundoff = 0x1p-24, bound = 2 * 4 * 15 * 15 * unit_roundoff * size;
  check(conversion_error <= bound, what + ": the float basis change's error " +
                                       std::to_string(conversion_error) + " within its bound " +
                                       std::to_string(bound));
  return conversion_error;
}

// What a subdivision kernel's rays found: the largest distance along the ray from the exact
// point aimed at and the largest error of (u, v), each over the chord error bound.
struct SubdivisionError {
  double t = 0, uv = 0;
  double t_over_bound = 0;
};

// Rays along the patch's normal at 7 x 7 points q(u, v) in (0, 1)^2, from 3 units away (the
// direction of length 1: t = 3 exactly in double). Each must hit within the chord error
// (the bound, plus the basis change's error, twice: the ray crosses the chords at an angle),
// with (u, v) the aim's within twice the distance the hit can be from q(u, v) (the chord
// error from the surface, and t's error along the ray) over the patch's least stretch there. Then
// rays aimed beyond the square (the polynomial surface a quarter outside, where the outer faces'
// limit would be) and one away from the patch must miss, and the ray's t_min and t_max bound the
// hit.
SubdivisionError check_subdivision_hits(const rayrobust_kernel& k, const rayrobust_bezier_f& b,
                                        int rate, double conversion_error,
                                        const std::string& what) {
  const std::string name = std::string(k.name) + ": " + what;
  const double chord = chord_error_bound(b, rate) + conversion_error;
  SubdivisionError e;
  const auto normal_at = [&](double u, double v) {
    const Vec n = cross(bezier_at(b, u, v, true, false), bezier_at(b, u, v, false, true));
    return (1 / length(n)) * n;
  };
  int misses = 0;
  for (int a = 0; a < 7; ++a)
    for (int c = 0; c < 7; ++c) {
      const double u = 0.07 + 0.86 * a / 6, v = 0.05 + 0.9 * c / 6;
      const Vec q = bezier_at(b, u, v), n = normal_at(u, v), origin = q + 3 * n;
      const rayrobust_hit_f h = run(k, make_ray(origin, -1 * n), &b, what + " aimed ray");
      if (h.hit != 1) {
        ++misses;
        continue;
      }
      // The least singular value of the Jacobian [q_u q_v]: how far q moves per unit of
      // (u, v) at least.
      const Vec qu = bezier_at(b, u, v, true, false), qv = bezier_at(b, u, v, false, true);
      const double g11 = dot(qu, qu), g12 = dot(qu, qv), g22 = dot(qv, qv);
      const double stretch =
          std::sqrt((g11 + g22) / 2 - std::sqrt((g11 - g22) * (g11 - g22) / 4 + g12 * g12));
      // The float ray is not the double one: its origin and direction are rounded, each
      // coordinate by at most 2^-24 of it, which moves t by at most this (twice, for the angle).
      const double ray_rounding =
          2 * 0x1p-24 * std::sqrt(3.0) *
          (std::max({std::fabs(origin[0]), std::fabs(origin[1]), std::fabs(origin[2])}) + 3);
      const double t_error = std::fabs(double(h.t) - 3);
      const double uv_error = std::max(std::fabs(h.b[0] - u), std::fabs(h.b[1] - v));
      e.t = std::max(e.t, t_error);
      e.uv = std::max(e.uv, uv_error);
      e.t_over_bound = std::max(e.t_over_bound, t_error / chord);
      check(t_error <= 2 * chord + ray_rounding,
            name + ": the hit at (" + std::to_string(u) + ", " + std::to_string(v) + "): t " +
                std::to_string(h.t) + " within the chord error of 3 (" + std::to_string(2 * chord) +
                ")");
      check(uv_error <= 2 * (3 * chord + ray_rounding) / stretch,
            name + ": (u, v) of the hit at (" + std::to_string(u) + ", " + std::to_string(v) +
                "): (" + std::to_string(h.b[0]) + ", " + std::to_string(h.b[1]) + ")");
      check(h.b[2] == 0 && h.primitive == 0 && h.part == 0, name + ": b[2], primitive, part 0");
    }
  check(misses == 0, name + ": every ray aimed along the normal hits (" + std::to_string(misses) +
                         " of 49 missed)");

  // Beyond the square: a quarter outside each side, where the outer faces' patches would be.
  for (const auto& [u, v] : std::vector<std::pair<double, double>>{
           {-0.25, 0.5}, {1.25, 0.5}, {0.5, -0.25}, {0.5, 1.25}, {-0.25, -0.25}, {1.25, 1.25}}) {
    const Vec q = bezier_at(b, u, v), n = normal_at(u, v);
    const rayrobust_hit_f h = run(k, make_ray(q + 3 * n, -1 * n), &b, what + " beyond");
    check(h.hit == 0, name + ": nothing is hit beyond the patch, at (" + std::to_string(u) + ", " +
                          std::to_string(v) + ")");
  }
  const Vec q = bezier_at(b, 0.5, 0.5), n = normal_at(0.5, 0.5);
  rayrobust_hit_f h = run(k, make_ray(q + 3 * n, n), &b, what + " away");
  check(h.hit == 0, name + ": a ray away from the patch misses");
  h = run(k, make_ray(q + 3 * n, -1 * n, 0, 2.9f), &b, what + " t_max");
  check(h.hit == 0, name + ": no hit beyond t_max");
  h = run(k, make_ray(q + 3 * n, -1 * n, 3.1f), &b, what + " t_min");
  check(h.hit == 0, name + ": no hit before t_min");
  h = run(k, make_ray(q + 3 * n, -1 * n, 2.9f, 3.1f), &b, what + " interval");
  check(h.hit == 1, name + ": a hit inside (t_min, t_max)");
  return e;
}

// The subdivision kernels, by rate: the basis change, then each kernel's hits near the origin
// and 2^10 away (where the basis change's rounding grows with the coordinates), and the
// convergence: from rate 2 to 8 to 32 the largest t and (u, v) errors fall at least fourfold
// per step (the chord error falls as 1 / rate^2, sixteenfold).
void check_subdivision_kernels(const rayrobust_plugin& p) {
  struct Rate {
    const char* name;
    int rate;
  };
  const Rate rates[] = {{"subdiv2", 2}, {"subdiv8", 8}, {"subdiv32", 32}};
  for (const double offset : {0.0, 1024.0}) {
    const rayrobust_bezier_f b = wavy_patch(offset);
    const std::string what = "patch at " + std::to_string(offset);
    const double conversion_error = check_basis_change(b, what);
    std::printf(
        "%s: float basis change error %.3g (the patch's largest coordinate %.4g, its "
        "chord error bound at rate 32 %.3g)\n",
        what.c_str(), conversion_error, largest_coordinate(b), chord_error_bound(b, 32));
    SubdivisionError previous;
    bool first = true;
    for (const Rate& r : rates) {
      const rayrobust_kernel* k = find(p, r.name);
      if (!k || !k->intersect) continue;  // reported by check_table
      const SubdivisionError e = check_subdivision_hits(*k, b, r.rate, conversion_error, what);
      std::printf("%s: %s: largest |t - 3| %.3g (%.2f of the chord bound), (u, v) error %.3g\n",
                  what.c_str(), r.name, e.t, e.t_over_bound, e.uv);
      if (!first) {
        check(e.t <= previous.t / 4, std::string(r.name) + ": " + what + ": the t error falls");
        check(e.uv <= previous.uv / 4,
              std::string(r.name) + ": " + what + ": the (u, v) error falls");
      }
      previous = e;
      first = false;
    }
  }
}

// Degrees other than 3 x 3: a patch of degree 2 x 1 raised to bicubic (bicubic_from_bezier,
// in double: exact here up to the weights' roundings) is the same surface at every point of
// a grid; the subdivision kernels hit it along its normal (a flat-sided ruled patch: q(u, v)
// from the plane z = 0 up by 2 u (1 - u)), and do not take a patch of degree 4
// (RAYROBUST_UNSUPPORTED), writing nothing.
void check_other_degrees(const rayrobust_plugin& p) {
  double low[6][3] = {{0, 0, 0}, {0, 3, 0}, {1.5, 0, 1}, {1.5, 3, 1}, {3, 0, 0}, {3, 3, 0}};
  double raised[16][3];
  rayrobust::embree_client::bicubic_from_bezier(2, 1, low, raised);
  double worst = 0;
  for (int a = 0; a <= 8; ++a)
    for (int c = 0; c <= 8; ++c) {
      const double u = a / 8.0, v = c / 8.0;
      // The 2 x 1 patch's point, by its own Bernstein weights, against the raised one's.
      const double w2[3] = {(1 - u) * (1 - u), 2 * u * (1 - u), u * u}, w1[2] = {1 - v, v};
      Vec q{};
      for (int i = 0; i <= 2; ++i)
        for (int j = 0; j <= 1; ++j)
          q = q + (w2[i] * w1[j]) * Vec{low[2 * i + j][0], low[2 * i + j][1], low[2 * i + j][2]};
      Vec r{};
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          r = r + (bernstein(i, u) * bernstein(j, v)) *
                      Vec{raised[4 * i + j][0], raised[4 * i + j][1], raised[4 * i + j][2]};
      worst = std::max(worst, length(q - r));
    }
  check(worst <= 1e-14,
        "degree 2 x 1 raised to bicubic is the same surface (error " + std::to_string(worst) + ")");
  rayrobust_bezier_f b{};
  b.degree_u = 2, b.degree_v = 1;
  for (int k = 0; k < 6; ++k)
    for (int c = 0; c < 3; ++c) b.p[k][c] = float(low[k][c]);
  rayrobust_bezier_f quartic{};
  quartic.degree_u = 4, quartic.degree_v = 3;
  for (const char* name : {"subdiv2", "subdiv8", "subdiv32"}) {
    const rayrobust_kernel* k = find(p, name);
    if (!k || !k->intersect) continue;  // reported by check_table
    // Down onto (u, v) = (1/2, 1/2): q = (1.5, 1.5, 1/2).
    const rayrobust_ray_f down{{1.5f, 1.5f, 4}, {0, 0, -1}, 0, INFINITY};
    rayrobust_hit_f h{};
    check(k->intersect(k->user, &down, &b, &h) == 0 && h.hit == 1 && near(h.t, 3.5, 0.02),
          std::string(name) + ": a degree 2 x 1 patch is hit at t " + std::to_string(h.t));
    rayrobust_hit_f untouched{};
    untouched.t = 7;
    check(k->intersect(k->user, &down, &quartic, &untouched) == RAYROBUST_UNSUPPORTED &&
              untouched.t == 7,
          std::string(name) + ": a degree 4 x 3 patch is not taken");
  }
}

// One scene kernel on a mesh: build, intersect each ray, release.
struct MeshRay {
  rayrobust_ray_f ray;
  bool hit;
  double t;
  std::vector<int> primitives;  // the acceptable indices of a hit
  std::string what;
};
void check_mesh(const rayrobust_kernel& k, const std::vector<rayrobust_triangle_f>& mesh,
                const std::vector<MeshRay>& rays, const std::string& mesh_name) {
  const std::string name = std::string(k.name) + ": " + mesh_name;
  void* scene = k.scene_build(k.user, mesh.data(), mesh.size());
  check(scene != nullptr, name + ": built");
  if (!scene) return;
  for (const MeshRay& r : rays) {
    rayrobust_hit_f h;
    std::memset(&h, 0x7f, sizeof h);
    const int status = k.scene_intersect(k.user, scene, &r.ray, &h);
    const std::string at = name + ": " + r.what;
    check(status == 0, at + ": status " + std::to_string(status));
    check(h.hit == int(r.hit), at + (r.hit ? ": hit" : ": miss"));
    if (!r.hit || h.hit != 1) continue;
    check(near(h.t, r.t, 1e-5 * r.t), at + ": t " + std::to_string(h.t));
    bool named = false;
    for (int i : r.primitives) named = named || h.primitive == i;
    check(named, at + ": primitive " + std::to_string(h.primitive));
  }
  k.scene_release(k.user, scene);
}

void check_scene_kernel(const rayrobust_kernel& k) {
  const std::array<double, 3> down = {0.125, -0.25, -1.5};  // t = 2 from z = 3 to z = 0
  const auto from = [&](double x, double y) {
    return make_ray({x - 2 * down[0], y - 2 * down[1], 3}, down);
  };
  // Two triangles sharing the edge (2, 0, 0)-(0, 2, 0), the second listed in another order.
  const std::vector<rayrobust_triangle_f> pair = {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}},
                                                  {{0, 2, 0}, {2, 0, 0}, {2, 2, 0}}};
  check_mesh(k, pair,
             {{from(1, 1), true, 2, {0, 1}, "through the shared edge"},
              {from(0.5, 0.5), true, 2, {0}, "inside the first"},
              {from(1.5, 1.75), true, 2, {1}, "inside the second"},
              {from(3, 3), false, 0, {}, "beside both"},
              {make_ray({1, 1, 3}, {0, 0, 1}), false, 0, {}, "away from both"}},
             "shared edge");

  // A fan of 8 triangles around (0, 0, 0) in z = 0, alternately wound.
  std::vector<rayrobust_triangle_f> fan;
  std::vector<MeshRay> fan_rays = {{from(0, 0), true, 2, {0, 1, 2, 3, 4, 5, 6, 7}, "the vertex"}};
  for (int i = 0; i < 8; ++i) {
    const double a0 = i * std::numbers::pi / 4, a1 = (i + 1) * std::numbers::pi / 4;
    const float x0 = float(4 * std::cos(a0)), y0 = float(4 * std::sin(a0));
    const float x1 = float(4 * std::cos(a1)), y1 = float(4 * std::sin(a1));
    if (i % 2 == 0)
      fan.push_back({{0, 0, 0}, {x0, y0, 0}, {x1, y1, 0}});
    else
      fan.push_back({{x1, y1, 0}, {x0, y0, 0}, {0, 0, 0}});
    const double am = (i + 0.5) * std::numbers::pi / 4;
    fan_rays.push_back({from(2 * std::cos(am), 2 * std::sin(am)),
                        true,
                        2,
                        {i},
                        "inside triangle " + std::to_string(i)});
  }
  fan_rays.push_back({from(5, 0), false, 0, {}, "beyond the fan"});
  check_mesh(k, fan, fan_rays, "fan of 8");

  // Two parallel triangles, the nearer listed second: the closest hit is index 1.
  const std::vector<rayrobust_triangle_f> stack = {{{-2, -2, 0}, {4, -2, 0}, {-2, 4, 0}},
                                                   {{-2, -2, 1}, {4, -2, 1}, {-2, 4, 1}}};
  check_mesh(k, stack, {{from(0, 0), true, 4.0 / 3.0, {1}, "the nearer of two"}}, "stack");

  // Counts Embree cannot index are refused before the array is read; an empty mesh misses.
  check(k.scene_build(k.user, pair.data(), SIZE_MAX) == nullptr,
        std::string(k.name) + ": a count beyond 32-bit indices is refused");
  check_mesh(k, {}, {{from(0, 0), false, 0, {}, "nothing"}}, "empty");
}

// Several threads at once, the first calls racing to make the device: every call returns 0
// and the answer every other thread gets.
void check_threads(const rayrobust_kernel& k) {
  const std::array<double, 3> p = point_of(tilted_triangle, weights), d = {0.25, -0.5, 1.5};
  const rayrobust_ray_f ray = ray_to(p, d);
  constexpr int thread_count = 4, call_count = 200;
  std::vector<rayrobust_hit_f> last(thread_count);
  std::vector<int> bad(thread_count, 0);
  std::vector<std::thread> threads;
  for (int i = 0; i < thread_count; ++i)
    threads.emplace_back([&, i] {
      for (int c = 0; c < call_count; ++c) {
        rayrobust_hit_f h{};
        if (k.intersect(k.user, &ray, &tilted_triangle, &h) != 0 || h.hit != 1) ++bad[i];
        last[i] = h;
      }
    });
  for (auto& t : threads) t.join();
  for (int i = 0; i < thread_count; ++i) {
    check(bad[i] == 0, std::string(k.name) + ": thread " + std::to_string(i) + " all calls hit");
    check(std::memcmp(&last[i], &last[0], sizeof last[0]) == 0,
          std::string(k.name) + ": thread " + std::to_string(i) + " the same answer");
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4 || (argc == 4 && std::string(argv[3]) != "noscene")) {
    std::fprintf(stderr, "usage: %s PLUGIN.so NOSCENE_PLUGIN.so [noscene]\n", argv[0]);
    return 2;
  }
  const bool scene = argc == 3;
  const rayrobust_plugin* main_plugin = load(argv[1]);
  const rayrobust_plugin* noscene_plugin = load(argv[2]);
  if (!main_plugin || !noscene_plugin) return 1;

  // First, before any other call makes the device.
  if (const rayrobust_kernel* k = find(*main_plugin, "triangle_robust"); k && k->intersect)
    check_threads(*k);
  check_table(*main_plugin, scene, "plugin");
  check_table(*noscene_plugin, false, "noscene plugin");
  for (const rayrobust_plugin* p : {main_plugin, noscene_plugin}) {
    if (p->kernel_count == 0 || !find(*p, "triangle")) continue;  // reported above
    for (size_t i = 0; i < p->kernel_count; ++i) {
      const rayrobust_kernel& k = p->kernels[i];
      if (k.scene_build && k.scene_intersect && k.scene_release)
        check_scene_kernel(k);
      else if (k.intersect && std::string(k.family) == "triangle")
        check_triangle_kernel(k);
      else if (k.intersect && std::string(k.family) == "sphere")
        check_sphere_kernel(k);
    }
    check_subdivision_kernels(*p);
    check_other_degrees(*p);
  }
  std::printf("embree_scene_test: %d checks, %d failed\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
