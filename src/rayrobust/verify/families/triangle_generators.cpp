// Generators of ray-triangle cases. Every case is built in double and rounded once
// to the campaign's scalar; the oracle judges the rounded case, so rounding never
// falsifies a result, it only moves a case within the margin distribution.
//
// Classes that must reach margins far below the scalar's rounding (near_edge,
// near_vertex, parallel_plane, shared_edge, shared_vertex) draw half their cases
// from an *exact* stratum: short dyadic coordinates, the aimed-at feature through
// the coordinate origin and an axis-aligned ray, so that an offset of 2^-60 is
// represented exactly even in float. The other half is *general*: arbitrary
// orientations, rounded, as a renderer would see them.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "rayrobust/geom/vec3.hpp"
#include "rayrobust/verify/families/triangle.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::V;
using Blueprint = TriangleCase<double>;
using sample::in_cube;
using sample::in_frame;
using sample::knife_edge_offset;
using sample::lattice_point;
using sample::random_frame;
using sample::speed;
using sample::unit_vector;

double length(const V& v) { return std::sqrt(dot(v, v)); }
V normalized(const V& v) { return (1.0 / length(v)) * v; }

// Shape quality: area relative to the longest edge squared (equilateral: 0.43).
double quality(const V& a, const V& b, const V& c) {
  const double longest = std::max({dot(b - a, b - a), dot(c - b, c - b), dot(a - c, a - c)});
  return 0.5 * length(cross(b - a, c - a)) / longest;
}

geom::Triangle<double> random_triangle(CounterRng& rng, const V& centre, double size) {
  for (int tries = 0; tries < 64; ++tries) {
    const V a = centre + size * in_cube(rng);
    const V b = centre + size * in_cube(rng);
    const V c = centre + size * in_cube(rng);
    if (quality(a, b, c) > 0.05) return {a, b, c};
  }
  return {centre, centre + V{size, 0, 0}, centre + V{0, size, 0}};
}

// Exact symmetries: a permutation of the axes and sign flips, applied to every
// point and the direction, keep an exact case exact and remove the axis bias.
void apply_symmetry(CounterRng& rng, Blueprint& bp) {
  const auto map = sample::axis_symmetry(rng);
  bp.ray.origin = map(bp.ray.origin);
  bp.ray.direction = map(bp.ray.direction);
  for (std::size_t i = 0; i < bp.count; ++i)
    bp.triangles[i] = {map(bp.triangles[i].v0), map(bp.triangles[i].v1), map(bp.triangles[i].v2)};
}

// The exact stratum's ray: along +z or -z through (dx, dy), starting beyond every
// vertex (lattice coordinates stay within +-range).
geom::Ray<double> axis_ray(CounterRng& rng, double dx, double dy, int range) {
  const double side = rng.sign();
  const double start = -side * double(range + rng.integer(1, 8));
  return {{dx, dy, start}, {0, 0, side * speed(rng)}};
}

// A ray from a random point around `aim` towards it (or, rarely, away from it).
geom::Ray<double> ray_towards(CounterRng& rng, const V& aim, const V& from_dir, double size) {
  const V origin = aim + (size * rng.uniform(0.5, 4)) * from_dir;
  return sample::towards_or_away(rng, origin, aim);
}

// Projected (xy) orientation of a lattice triangle: the exact stratum needs the
// axis ray to cross it transversally.
double xy_cross(const V& a, const V& b, const V& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// The general strata's triangle: a size log-uniform in [2^smallest, 8) (1/8 unless asked
// for smaller), placed near the coordinate origin, with its unit normal.
struct Placed {
  double size;
  geom::Triangle<double> tri;
  V normal;
};
Placed random_placed_triangle(CounterRng& rng, int smallest = -3) {
  const double size = std::exp2(rng.uniform(smallest, 3));
  const auto tri = random_triangle(rng, size * in_cube(rng), size);
  return {size, tri, normalized(cross(tri.v1 - tri.v0, tri.v2 - tri.v0))};
}

// near_edge's and near_vertex's general strata draw triangles down to 2^-16 in size, as a
// detailed mesh has them in a unit scene: their determinants (squares and cubes of the size)
// go far below an absolute epsilon of 1e-6, where the edge-tolerance policy runs too.
constexpr int small_triangle_exponent = -16;

Blueprint generic(CounterRng& rng) {
  Blueprint bp;
  const auto [size, tri, n] = random_placed_triangle(rng);
  bp.triangles[0] = tri;
  const double b1 = rng.uniform(-0.25, 1.25), b2 = rng.uniform(-0.25, 1.25);
  const V aim = tri.v0 + b1 * (tri.v1 - tri.v0) + b2 * (tri.v2 - tri.v0);
  bp.ray = ray_towards(rng, aim, unit_vector(rng), size);
  return bp;
}

// Exact stratum for near_edge / shared_edge: edge a b through the coordinate origin
// along a lattice vector w; returns the offset direction perpendicular to w in xy.
struct ExactEdge {
  V a, b, c;
  V perpendicular;
};
ExactEdge exact_edge(CounterRng& rng) {
  for (int tries = 0; tries < 64; ++tries) {
    const V w = lattice_point(rng, 4);
    if (w.x == 0 && w.y == 0) continue;  // the edge must not be along the ray
    const V a = -double(rng.integer(1, 3)) * w, b = double(rng.integer(1, 3)) * w;
    const V c = lattice_point(rng, 12);
    if (std::abs(xy_cross(a, b, c)) < 4) continue;
    return {a, b, c, V{-w.y, w.x, 0}};
  }
  return {{-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}};
}

Blueprint near_edge(CounterRng& rng) {
  Blueprint bp;
  const double delta = rng.chance(0.1) ? 0.0 : knife_edge_offset(rng);
  if (rng.chance(0.5)) {
    const auto e = exact_edge(rng);
    bp.triangles[0] = {e.a, e.b, e.c};
    const double side = rng.sign();
    bp.ray = axis_ray(rng, side * delta * e.perpendicular.x, side * delta * e.perpendicular.y, 24);
    apply_symmetry(rng, bp);
    return bp;
  }
  const auto [size, tri, n] = random_placed_triangle(rng, small_triangle_exponent);
  bp.triangles[0] = tri;
  const int i = static_cast<int>(rng.integer(0, 2));
  const V vi = tri.vertex(i), vj = tri.vertex((i + 1) % 3);
  const V p = vi + rng.uniform(0.05, 0.95) * (vj - vi);
  const V inward = normalized(cross(n, vj - vi));  // in the plane, towards the third vertex
  const V aim = p + (rng.sign() * delta * length(vj - vi)) * inward;
  const V from = normalized(rng.sign() * n + 0.8 * unit_vector(rng));
  bp.ray = ray_towards(rng, aim, from, size);
  return bp;
}

Blueprint near_vertex(CounterRng& rng) {
  Blueprint bp;
  const double delta = rng.chance(0.1) ? 0.0 : knife_edge_offset(rng);
  if (rng.chance(0.5)) {
    for (int tries = 0; tries < 64; ++tries) {
      const V b = lattice_point(rng, 12), c = lattice_point(rng, 12);
      if (std::abs(xy_cross(V{}, b, c)) < 4) continue;
      bp.triangles[0] = {V{}, b, c};
      break;
    }
    const V q{double(rng.integer(-8, 8)), double(rng.integer(-8, 8)), 0};
    bp.ray = axis_ray(rng, delta * q.x, delta * q.y, 24);
    apply_symmetry(rng, bp);
    return bp;
  }
  const auto [size, tri, n] = random_placed_triangle(rng, small_triangle_exponent);
  bp.triangles[0] = tri;
  const V v = tri.vertex(static_cast<int>(rng.integer(0, 2)));
  V in_plane = unit_vector(rng);
  in_plane = normalized(in_plane - dot(in_plane, n) * n);
  const V aim = v + (delta * size) * in_plane;
  bp.ray = ray_towards(rng, aim, normalized(rng.sign() * n + 0.8 * unit_vector(rng)), size);
  return bp;
}

Blueprint parallel_plane(CounterRng& rng) {
  Blueprint bp;
  const int k = static_cast<int>(rng.integer(0, 60));
  const double tilt = std::ldexp(double(2 * rng.integer(0, 7) + 1), -k - 4);
  const double mode = rng.uniform();  // exactly parallel / origin in the plane / tilted
  if (rng.chance(0.5)) {
    // Exact: the triangle in z = 0, the origin at height h, hitting z = 0 at t = 1.
    for (int tries = 0; tries < 64; ++tries) {
      const V a{double(rng.integer(-12, 12)), double(rng.integer(-12, 12)), 0};
      const V b{double(rng.integer(-12, 12)), double(rng.integer(-12, 12)), 0};
      const V c{double(rng.integer(-12, 12)), double(rng.integer(-12, 12)), 0};
      if (std::abs(xy_cross(a, b, c)) < 8) continue;
      bp.triangles[0] = {a, b, c};
      break;
    }
    const V aim{double(rng.integer(-12, 12)), double(rng.integer(-12, 12)), 0};
    const V run{double(rng.integer(-16, 16)), double(rng.integer(-16, 16)), 0};
    const V reach = (run.x == 0 && run.y == 0) ? V{16, 1, 0} : run;
    const double h = mode < 0.1 ? 0.0 : tilt * 16;  // 0: the origin is in the plane
    const double dz = mode < 0.2 ? 0.0 : -h;        // 0: exactly parallel
    bp.ray = {{aim.x - reach.x, aim.y - reach.y, h}, {reach.x, reach.y, dz}};
    apply_symmetry(rng, bp);
    return bp;
  }
  const auto [size, tri, n] = random_placed_triangle(rng);
  bp.triangles[0] = tri;
  const double b1 = rng.uniform(-0.25, 1.25), b2 = rng.uniform(-0.25, 1.25);
  const V aim = tri.v0 + b1 * (tri.v1 - tri.v0) + b2 * (tri.v2 - tri.v0);
  if (mode < 0.2) {  // exactly in-plane directions: an edge vector, origin at a vertex
    bp.ray = {tri.v0, tri.v1 - tri.v2};
    if (mode >= 0.1) bp.ray.origin = tri.v0 + (size * tilt) * n;
    return bp;
  }
  V w = unit_vector(rng);
  w = normalized(w - dot(w, n) * n);
  const V direction = w + (rng.sign() * tilt) * n;
  bp.ray = {aim - (size * rng.uniform(0.5, 4)) * direction, direction};
  return bp;
}

Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  Blueprint bp = generic(rng);
  const auto& t = bp.triangles[0];
  const double size =
      std::sqrt(std::max({dot(t.v1 - t.v0, t.v1 - t.v0), dot(t.v2 - t.v1, t.v2 - t.v1),
                          dot(t.v0 - t.v2, t.v0 - t.v2)}));
  const V shift = sample::far_origin_offset(rng, size, index);
  bp.ray.origin = bp.ray.origin + shift;
  bp.triangles[0] = {t.v0 + shift, t.v1 + shift, t.v2 + shift};
  return bp;
}

Blueprint shared_edge(CounterRng& rng) {
  Blueprint bp;
  bp.count = 2;
  const double delta = rng.chance(0.25) ? 0.0 : knife_edge_offset(rng);
  const double side = rng.sign();
  if (rng.chance(0.5)) {
    const auto e = exact_edge(rng);
    // d on the other side of the edge in the xy projection, so that A = (a, b, c)
    // and B = (b, a, d) form a consistently oriented two-triangle mesh.
    V d = e.c;
    for (int tries = 0; tries < 64; ++tries) {
      d = lattice_point(rng, 12);
      if (xy_cross(e.a, e.b, d) * xy_cross(e.a, e.b, e.c) <= -16) break;
    }
    bp.triangles[0] = {e.a, e.b, e.c};
    bp.triangles[1] = {e.b, e.a, d};
    bp.ray = axis_ray(rng, side * delta * e.perpendicular.x, side * delta * e.perpendicular.y, 24);
    apply_symmetry(rng, bp);
    return bp;
  }
  const double size = std::exp2(rng.uniform(-3, 3));
  const auto f = random_frame(rng);
  const V centre = size * in_cube(rng);
  const auto local = [&](double x, double y, double z) {
    return centre + size * in_frame(f, x, y, z);
  };
  const V a = local(-rng.uniform(0.3, 1), 0, 0), b = local(rng.uniform(0.3, 1), 0, 0);
  const V c = local(rng.uniform(-1, 1), rng.uniform(0.3, 1), rng.uniform(-0.7, 0.7));
  const V d = local(rng.uniform(-1, 1), -rng.uniform(0.3, 1), rng.uniform(-0.7, 0.7));
  bp.triangles[0] = {a, b, c};
  bp.triangles[1] = {b, a, d};
  const V aim = a + rng.uniform(0.1, 0.9) * (b - a) + (side * delta * size) * f[1];
  bp.ray = ray_towards(rng, aim, normalized(rng.sign() * f[2] + 0.6 * unit_vector(rng)), size);
  return bp;
}

Blueprint shared_vertex(CounterRng& rng) {
  Blueprint bp;
  const auto n = static_cast<std::size_t>(rng.integer(3, max_mesh_triangles));
  bp.count = n;
  const double delta = rng.chance(0.25) ? 0.0 : knife_edge_offset(rng);
  const bool exact = rng.chance(0.5);
  // Rim vertices by increasing angle around the centre, gaps below pi.
  std::array<V, max_mesh_triangles> rim;
  const double phase = rng.uniform(0, 2 * std::numbers::pi);
  for (std::size_t i = 0; i < n; ++i) {
    const double angle =
        phase + 2 * std::numbers::pi * (double(i) + rng.uniform(-0.2, 0.2)) / double(n);
    const double radius = rng.uniform(0.5, 1), height = rng.uniform(-0.6, 0.6);
    rim[i] = {radius * std::cos(angle), radius * std::sin(angle), height};
    if (exact)
      rim[i] = {std::round(12 * rim[i].x), std::round(12 * rim[i].y), std::round(12 * rim[i].z)};
  }
  if (exact) {
    for (std::size_t i = 0; i < n; ++i) bp.triangles[i] = {V{}, rim[i], rim[(i + 1) % n]};
    const V q{double(rng.integer(-8, 8)), double(rng.integer(-8, 8)), 0};
    bp.ray = axis_ray(rng, delta * q.x, delta * q.y, 24);
    apply_symmetry(rng, bp);
    return bp;
  }
  const double size = std::exp2(rng.uniform(-3, 3));
  const auto f = random_frame(rng);
  const V centre = size * in_cube(rng);
  const auto world = [&](const V& l) { return centre + size * in_frame(f, l.x, l.y, l.z); };
  for (std::size_t i = 0; i < n; ++i)
    bp.triangles[i] = {centre, world(rim[i]), world(rim[(i + 1) % n])};
  const double angle = rng.uniform(0, 2 * std::numbers::pi);
  const V aim = centre + (delta * size) * in_frame(f, std::cos(angle), std::sin(angle), 0);
  bp.ray = ray_towards(rng, aim, normalized(rng.sign() * f[2] + 0.5 * unit_vector(rng)), size);
  return bp;
}

// Every vertex, the origin and the direction of a one-triangle case scaled by 2^e (t
// unchanged).
void scale_case(Blueprint& bp, int e) {
  bp.ray = sample::ldexp(bp.ray, e);
  auto& t = bp.triangles[0];
  t = {sample::ldexp(t.v0, e), sample::ldexp(t.v1, e), sample::ldexp(t.v2, e)};
}

// A generic case scaled by one sample::extreme_exponent: determinants, cubes of the
// scale, reach the subnormal range and overflow, as do the edge functions' squares.
// Draws: generic's, then extreme_exponent's.
template <fp::Scalar T>
Blueprint extreme_scale(CounterRng& rng) {
  Blueprint bp = generic(rng);
  scale_case(bp, sample::extreme_exponent<T>(rng).exponent);
  return bp;
}

// A generic case scaled by one sample::near_overflow_exponent of its vertices' and
// origin's largest coordinate: edge functions (squares) and determinants (cubes) at the
// edge of overflow. Draws: generic's, then near_overflow_exponent's.
template <fp::Scalar T>
Blueprint near_overflow(CounterRng& rng) {
  Blueprint bp = generic(rng);
  const auto& v = bp.triangles[0];
  double largest = 0;
  for (const V& p : {v.v0, v.v1, v.v2, bp.ray.origin})
    largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  scale_case(bp, sample::near_overflow_exponent<T>(rng, sample::magnitude_exponent(largest)));
  return bp;
}

// The largest exponent k for which a generic case scaled by 2^-k .. 2^k keeps every
// product the kernels form normal in T: determinants and t's numerators are a direction
// times two edges (cubes of the scale; edge functions are squares), and a generic case's
// coordinates spread over about 2^16 and its direction's length over 2^+-40
// (sample::speed), so 3 k + 16 + 40 stays within T's exponent range (float: 23, double:
// 321).
template <fp::Scalar T>
constexpr int normal_cube_exponent = (-std::numeric_limits<T>::min_exponent - 16 -
                                      sample::widest_speed_exponent) /
                                     3;

// A generic case scaled by 2^e, e uniform in +-normal_cube_exponent<T> (t unchanged):
// the range over which a kernel's decisions can be claimed (extreme_scale reaches past
// it, where underflow to zero is the honest answer of every kernel).
template <fp::Scalar T>
Blueprint wide_scale(CounterRng& rng) {
  Blueprint bp = generic(rng);
  const int k = normal_cube_exponent<T>;
  const int e = static_cast<int>(rng.integer(-k, k));
  bp.ray = sample::ldexp(bp.ray, e);
  auto& t = bp.triangles[0];
  t = {sample::ldexp(t.v0, e), sample::ldexp(t.v1, e), sample::ldexp(t.v2, e)};
  return bp;
}

// grid (sample/grid.hpp): a flat lattice mesh (one triangle, two sharing an edge, or a fan
// of 3 to 8 around a vertex) in a plane whose normal is an axis or a diagonal (x + y
// constant) before an axis symmetry, and a ray through a lattice or half-lattice point of
// it: a vertex, a point of the shared edge, the fan's centre or any point near the mesh.
// Exactness: in the plane's basis (u, w) (axis: e_x, e_y; diagonal: (1, -1, 0), e_z) every
// triangle's determinant det2 is a power of two, so its normal e1 x e2 = det2 (u x w) has a
// squared length that is one (buss's Gram determinant), and so is d . (e1 x e2) = det2
// (d . (u x w)), d . (u x w) drawn so (Moller-Trumbore's determinant; Woop's is that over
// d's largest component, 1 or 2 for components in [-2, 2]). Targets have at most one
// fractional bit and t is 1 or 2 (times the frame's 2^(p - q)), so Woop's sheared edge
// functions times the scaled z, the widest products, need at most 21 bits.
using P2 = std::array<double, 2>;
double det2(const P2& a, const P2& b, const P2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}
P2 lattice2(CounterRng& rng, int range) {
  return {double(rng.integer(-range, range)), double(rng.integer(-range, range))};
}
// A half-lattice point in [-3, 3]^2. Draws: two integers.
P2 half_lattice2(CounterRng& rng) {
  return {0.5 * double(rng.integer(-6, 6)), 0.5 * double(rng.integer(-6, 6))};
}
P2 lerp2(const P2& a, const P2& b, double s) {
  return {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};
}

// The mesh in plane coordinates and the aimed-at point. Draws: one integer (the kind),
// then the kind's.
struct GridMesh {
  std::array<std::array<P2, 3>, max_mesh_triangles> tri{};
  std::size_t count = 1;
  P2 target{};
};
GridMesh grid_mesh(CounterRng& rng) {
  GridMesh m;
  const auto kind = rng.integer(0, 2);
  if (kind == 0) {  // one triangle, aimed at a vertex, an edge's midpoint or anywhere
    P2 a{0, 0}, b{1, 0}, c{0, 1};
    for (int tries = 0; tries < 64; ++tries) {
      const P2 x = lattice2(rng, 2), y = lattice2(rng, 2), z = lattice2(rng, 2);
      if (sample::power_of_two(det2(x, y, z))) {
        a = x, b = y, c = z;
        break;
      }
    }
    m.tri[0] = {a, b, c};
    const auto where = rng.integer(0, 3);
    m.target = where == 0 ? a : where == 1 ? lerp2(a, b, 0.5) : half_lattice2(rng);
    return m;
  }
  if (kind == 1) {  // two triangles (p, q, r) and (q, p, s), r and s either side of p q
    P2 p{0, 0}, q{1, 0}, r{0, 1}, s{1, -1};
    for (int tries = 0; tries < 64; ++tries) {
      P2 x = lattice2(rng, 2), y = lattice2(rng, 2);
      const P2 z = lattice2(rng, 2), v = lattice2(rng, 2);
      if (det2(x, y, z) < 0) std::swap(x, y);
      if (sample::power_of_two(det2(x, y, z)) && det2(y, x, v) > 0 &&
          sample::power_of_two(det2(y, x, v))) {
        p = x, q = y, r = z, s = v;
        break;
      }
    }
    m.count = 2;
    m.tri[0] = {p, q, r};
    m.tri[1] = {q, p, s};
    m.target = rng.chance(0.75) ? lerp2(p, q, 0.5 * double(rng.integer(0, 2))) : half_lattice2(rng);
    return m;
  }
  // A closed fan around (0, 0): rim points along some of the eight lattice directions (in
  // angular order, gaps of at most 135 degrees), each at length 1 or 2 along it; the
  // determinant of two such, 1 or 2 times the product of their lengths, is a power of two.
  static constexpr P2 around[8] = {{1, 0},  {1, 1},   {0, 1},  {-1, 1},
                                   {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  std::array<std::size_t, 8> chosen{};
  std::size_t n = 0;
  for (int tries = 0; tries < 64 && n == 0; ++tries) {
    for (std::size_t i = 0; i < 8; ++i)
      if (rng.chance(0.6)) chosen[n++] = i;
    bool closed = n >= 3;
    for (std::size_t i = 0; closed && i < n; ++i)
      closed = (chosen[(i + 1) % n] + 8 - chosen[i]) % 8 <= 3 && (chosen[(i + 1) % n] != chosen[i]);
    if (!closed) n = 0;
  }
  if (n == 0)
    for (std::size_t i = 0; i < 8; ++i) chosen[n++] = i;
  std::array<P2, 8> rim{};
  for (std::size_t i = 0; i < n; ++i) {
    const double length = double(rng.integer(1, 2));
    rim[i] = {length * around[chosen[i]][0], length * around[chosen[i]][1]};
  }
  m.count = n;
  for (std::size_t i = 0; i < n; ++i) m.tri[i] = {P2{0, 0}, rim[i], rim[(i + 1) % n]};
  const auto where = rng.integer(0, 3);
  m.target = where <= 1   ? P2{0, 0}
             : where == 2 ? lerp2(P2{0, 0}, rim[std::size_t(rng.integer(0, std::int64_t(n) - 1))],
                                  0.5 * double(rng.integer(1, 2)))
                          : half_lattice2(rng);
  return m;
}

template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  const bool diagonal = rng.chance(0.5);
  const V u = diagonal ? V{1, -1, 0} : V{1, 0, 0};
  const V w = diagonal ? V{0, 0, 1} : V{0, 1, 0};
  const V normal = cross(u, w);
  const V base = sample::lattice_point(rng, 2);
  const auto at = [&](const P2& a) { return base + a[0] * u + a[1] * w; };
  const GridMesh m = grid_mesh(rng);
  // d . (u x w) a power of two, or zero one time in eight (the ray then parallel to the
  // plane, one lattice step off it).
  V d{0, 0, 1};
  for (int tries = 0; tries < 64; ++tries) {
    const V x = sample::lattice_point(rng, 2);
    const double dn = dot(x, normal);
    if ((x.x == 0 && x.y == 0 && x.z == 0) ||
        (dn == 0 ? !rng.chance(0.125) : !sample::power_of_two(dn)))
      continue;
    d = x;
    break;
  }
  const double t = double(rng.integer(1, 2)) * (rng.chance(0.125) ? -1.0 : 1.0);
  V origin = at(m.target) - t * d;
  if (dot(d, normal) == 0) origin = origin + rng.sign() * normal;
  const auto frame = sample::grid_frame<T>(rng, true, 4);
  Blueprint bp;
  bp.count = m.count;
  for (std::size_t i = 0; i < m.count; ++i)
    bp.triangles[i] = {frame.point(at(m.tri[i][0])), frame.point(at(m.tri[i][1])),
                       frame.point(at(m.tri[i][2]))};
  bp.ray = frame.ray({origin, d});
  apply_symmetry(rng, bp);
  return bp;
}

// axis_lattice: a triangle with full-precision lattice coordinates (integers below 2^(p-2)
// times 2^-(p-4), p the digits of T: every coordinate and every difference of two is exact
// in T) ahead of a ray along a coordinate axis, of any length, aimed within a lattice
// step of an edge (four times in ten), at a lattice point whose edge function is one or two
// times the gcd of the edge's steps (four in ten), within a step of a vertex, or anywhere in
// the triangle's box; then an axis symmetry.
// Woop's shear of an axis ray is exact (the other components are zeros: sx = sy = -0 / dz),
// so his sheared coordinates are the exact ones, while the edge functions' products of two
// p-bit numbers round: fl(a b) - fl(c d) has the sign of a b - c d or is zero (rounding is
// monotone, a difference of floats is zero only for equal ones), and the kernel recomputes
// a zero exactly. So woop_watertight decides these rays exactly, at every margin (the claim
// axis_decisions); a kernel that does not restore a lost sign decides a ray within a
// rounding of an edge as on it. Draws: the triangle's lattice points (redrawn while their
// projection is a sliver), the target's kind and point, the origin's depth, the speed, the
// symmetry.
template <fp::Scalar T>
Blueprint axis_lattice(CounterRng& rng) {
  constexpr int p = std::numeric_limits<T>::digits;
  constexpr std::int64_t range = (std::int64_t(1) << (p - 2)) - 1;
  const double unit = std::ldexp(1.0, -(p - 4));  // coordinates within (-4, 4)
  using I = std::array<std::int64_t, 3>;
  __extension__ using I128 = __int128;  // products of two differences below 2^(p-1)
  const auto lattice = [&](std::int64_t lo, std::int64_t hi) {
    return I{rng.integer(-range, range), rng.integer(-range, range), rng.integer(lo, hi)};
  };
  // The projected (xy) cross product and squared edges, exact in 128 bits.
  const auto cross_xy = [](const I& a, const I& b, const I& c) {
    return I128(b[0] - a[0]) * (c[1] - a[1]) - I128(b[1] - a[1]) * (c[0] - a[0]);
  };
  const auto edge2 = [](const I& a, const I& b) {
    return I128(b[0] - a[0]) * (b[0] - a[0]) + I128(b[1] - a[1]) * (b[1] - a[1]);
  };
  I v[3] = {
      {range / 2, 0, range / 2}, {0, range / 2, range / 2}, {-range / 2, -range / 2, range / 2}};
  for (int tries = 0; tries < 64; ++tries) {
    const I a = lattice(range / 4, range), b = lattice(range / 4, range),
            c = lattice(range / 4, range);
    const I128 longest = std::max({edge2(a, b), edge2(b, c), edge2(c, a)});
    const I128 area = cross_xy(a, b, c);
    if ((area < 0 ? -area : area) * 16 < longest) continue;  // a sliver (or degenerate)
    v[0] = a, v[1] = b, v[2] = c;
    break;
  }
  // Within a lattice step: the nearest lattice point to a point of an edge lies within half
  // a step of it, so its edge function is at most half the edge's length (in steps), a
  // rounding of the products of two differences as long as the edge.
  const auto near = [&](std::int64_t x) {
    return std::clamp<std::int64_t>(x + (rng.chance(0.5) ? 0 : rng.integer(-1, 1)), -range, range);
  };
  std::int64_t x = 0, y = 0;
  const auto kind = rng.integer(0, 9);
  if (kind <= 3) {  // near a point of an edge
    const auto i = std::size_t(rng.integer(0, 2));
    const I& a = v[i];
    const I& b = v[(i + 1) % 3];
    const double s = rng.uniform();
    x = near(a[0] + std::llround(s * double(b[0] - a[0])));
    y = near(a[1] + std::llround(s * double(b[1] - a[1])));
  } else if (kind <= 7) {
    // Nearer still: a lattice point where the edge function of a b is m gcd(b - a), m in
    // +-1, +-2 (Bezout: dx Y - dy X = g m has the solutions m (-y0, x0) + k (dx, dy) / g,
    // dx x0 + dy y0 = g), the one nearest a uniform point of the edge. Its edge function,
    // as small as a nonzero one can be, is far below a rounding of its products (the
    // length of the edge in steps, squared): the kernel's e rounds to zero, and only the
    // exact recomputation gives its sign.
    const auto i = std::size_t(rng.integer(0, 2));
    const I& a = v[i];
    const I& b = v[(i + 1) % 3];
    const std::int64_t dx = b[0] - a[0], dy = b[1] - a[1];
    std::int64_t r0 = dx, r1 = dy, s0 = 1, s1 = 0, t0 = 0, t1 = 1;  // extended Euclid
    while (r1 != 0) {
      const std::int64_t q = r0 / r1;
      r0 = std::exchange(r1, r0 - q * r1);
      s0 = std::exchange(s1, s0 - q * s1);
      t0 = std::exchange(t1, t0 - q * t1);
    }
    const std::int64_t g = std::max<std::int64_t>(1, r0 < 0 ? -r0 : r0), x0 = r0 < 0 ? -s0 : s0,
                       y0 = r0 < 0 ? -t0 : t0;
    const std::int64_t m = (rng.chance(0.5) ? 1 : 2) * (rng.chance(0.5) ? 1 : -1);
    const I128 bx = I128(-m) * y0, by = I128(m) * x0;  // a solution; step (dx, dy) / g
    const long double len2 = (long double)dx * dx + (long double)dy * dy;
    const long double along =
        (long double)rng.uniform() * len2 - ((long double)bx * dx + (long double)by * dy);
    const I128 k = I128(std::llroundl(along * (long double)g / len2));
    const auto clamp = [&](I128 c) { return std::int64_t(std::clamp<I128>(c, -range, range)); };
    x = clamp(a[0] + bx + k * (dx / g));
    y = clamp(a[1] + by + k * (dy / g));
  } else if (kind == 8) {  // near a vertex
    const I& a = v[rng.integer(0, 2)];
    x = near(a[0]);
    y = near(a[1]);
  } else {  // anywhere in the triangle's box
    x = rng.integer(std::min({v[0][0], v[1][0], v[2][0]}), std::max({v[0][0], v[1][0], v[2][0]}));
    y = rng.integer(std::min({v[0][1], v[1][1], v[2][1]}), std::max({v[0][1], v[1][1], v[2][1]}));
  }
  const std::int64_t depth = rng.integer(0, range);  // the origin behind z = 0
  const auto point = [&](std::int64_t px, std::int64_t py, std::int64_t pz) {
    return V{double(px) * unit, double(py) * unit, double(pz) * unit};
  };
  Blueprint bp;
  bp.triangles[0] = {point(v[0][0], v[0][1], v[0][2]), point(v[1][0], v[1][1], v[1][2]),
                     point(v[2][0], v[2][1], v[2][2])};
  bp.ray = {point(x, y, -depth), {0, 0, speed(rng) * rng.uniform(1, 2)}};
  apply_symmetry(rng, bp);
  return bp;
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 12> class_generators{{
    {"generic", sample::any_index<generic>},
    {"near_edge", sample::any_index<near_edge>},
    {"near_vertex", sample::any_index<near_vertex>},
    {"parallel_plane", sample::any_index<parallel_plane>},
    {"far_origin", far_origin},
    {"shared_edge", sample::any_index<shared_edge>},
    {"shared_vertex", sample::any_index<shared_vertex>},
    {"extreme_scale", sample::any_index<extreme_scale<T>>},
    {"near_overflow", sample::any_index<near_overflow<T>>},
    {"wide_scale", sample::any_index<wide_scale<T>>},
    {"grid", sample::any_index<grid<T>>},
    {"axis_lattice", sample::any_index<axis_lattice<T>>},
}};
static_assert(sample::lists_classes(class_generators<float>, triangle_classes),
              "the generators table must list the spec's classes, in order");

}  // namespace

bool is_triangle_class(std::string_view name) {
  for (auto c : triangle_classes)
    if (c == name) return true;
  return false;
}

// The vertex order of a generated case, drawn uniformly: each triangle rotated by 0, 1
// or 2 places, and the whole mesh's orientation flipped or not (the same flip for every
// triangle keeps a mesh consistently oriented). So no vertex position (the shared
// vertex at v0, the shared edge as v0 v1) is favoured: a kernel's score must not depend
// on which vertex the generator lists first. From a stream of its own, so the class's
// draws are unchanged.
void relabel(std::uint64_t seed, std::string_view cls, std::uint64_t index, Blueprint& bp) {
  CounterRng rng(seed, "triangle/vertex_order", cls, index);
  const bool flip = rng.chance(0.5);
  for (std::size_t i = 0; i < bp.count; ++i) {
    auto& t = bp.triangles[i];
    for (auto turns = rng.integer(0, 2); turns > 0; --turns) t = {t.v1, t.v2, t.v0};
    if (flip) std::swap(t.v1, t.v2);
  }
}

template <fp::Scalar T>
TriangleCase<T> TriangleSpec::generate(std::uint64_t seed, std::string_view cls,
                                       std::uint64_t index) {
  Blueprint bp =
      sample::generate_class(class_generators<T>, "triangle", seed, "triangle", cls, index);
  relabel(seed, cls, index, bp);
  TriangleCase<T> out;
  out.ray = geom::convert<T>(bp.ray);
  out.count = bp.count;
  for (std::size_t i = 0; i < bp.count; ++i) out.triangles[i] = geom::convert<T>(bp.triangles[i]);
  return out;
}

RAYROBUST_GENERATE_INSTANCES(TriangleSpec);

}  // namespace rayrobust::verify
