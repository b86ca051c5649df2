// Generators of ray-oriented box cases, built in double and rounded once to the scalar (the
// oracle judges the rounded case, its rounded axes included). Boxes are rotated by a random
// frame (sample::random_frame), centred within 2 sizes of the origin, half extents 1/4 .. 1
// size. face_plane and edge_corner are exact in T (below): their axes have b significant
// bits (11 in float, 25 in double), the points on the box's planes are integers on a grid
// of the same scale, and the half extents are the exact products a_i . (x - c), kept only
// when T represents them; so the ray lies exactly in a face's plane, or passes exactly
// through an edge or a vertex, while the kernels' rotation (products of b-bit axes and
// wider coordinates) rounds.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "rayrobust/verify/families/obb.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::Axes;
using sample::in_cube;
using sample::speed;
using sample::two_axes;
using sample::unit_vector;
using sample::V;
using Blueprint = ObbCase<double>;
using Box = geom::Obb<double>;

double p2(int k) { return std::ldexp(1.0, k); }

// The world point of local coordinates s (in half extents) of a box.
V at(const Box& b, const V& s) {
  return b.centre + s.x * b.half.x * b.axis[0] + s.y * b.half.y * b.axis[1] +
         s.z * b.half.z * b.axis[2];
}
// The world vector of local components l.
V world(const Box& b, const V& l) { return l.x * b.axis[0] + l.y * b.axis[1] + l.z * b.axis[2]; }

struct Placed {
  Box box;
  double size;
};
Placed random_box(CounterRng& rng) {
  const double size = std::exp2(rng.uniform(-3, 3));
  const V centre = (2 * size) * in_cube(rng);
  const auto frame = sample::random_frame(rng);
  const V half{size * rng.uniform(0.25, 1), size * rng.uniform(0.25, 1),
               size * rng.uniform(0.25, 1)};
  return {{centre, frame, half}, size};
}

Blueprint generic(CounterRng& rng) {
  const Placed b = random_box(rng);
  const V origin = b.box.centre + (b.size * rng.uniform(2, 6)) * unit_vector(rng);
  const V aim = at(b.box, 1.3 * in_cube(rng));
  return {sample::towards_or_away(rng, origin, aim), b.box};
}

V unit(std::size_t k, double s = 1) {
  V e{};
  e[k] = s;
  return e;
}

// Past the edge {local i = +1, j = +1} (at local m = xm) along a e_i - b e_j + c e_m, which
// meets the box only there; moved by `offset` sizes along a_i + a_j (outside: a miss) or
// against it (cutting the edge: a hit).
Blueprint grazing(CounterRng& rng) {
  const int k = static_cast<int>(rng.integer(0, 60));
  const double side = rng.sign();
  const Placed b = random_box(rng);
  const Axes ax = two_axes(rng);
  V s = unit(ax.i) + unit(ax.j);
  s[ax.m] = rng.chance(0.25) ? 1.0 : rng.uniform(-0.9, 0.9);
  const V point = at(b.box, s) + (side * b.size * p2(-k)) * world(b.box, unit(ax.i) + unit(ax.j));
  const V local{rng.uniform(0.2, 1), rng.uniform(0.2, 1), rng.uniform(-0.5, 0.5)};
  const V d =
      speed(rng) * world(b.box, local.x * unit(ax.i) - local.y * unit(ax.j) + local.z * unit(ax.m));
  return {{point - (8 * b.size / std::sqrt(dot(d, d))) * d, d}, b.box};
}

// Nearly parallel to the face of axis j (a_j . u = +-2^-k' of the in-plane part), passing
// 2^-k sizes above or below its plane over a point within 1.2 half extents of its centre.
Blueprint parallel_plane(CounterRng& rng) {
  const int k = static_cast<int>(rng.integer(0, 60));
  const Placed b = random_box(rng);
  const Axes ax = two_axes(rng);
  V s = 1.2 * V{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  s[ax.j] = 1;
  V over = at(b.box, s);
  if (rng.uniform() >= 0.3) over = over + (rng.sign() * b.size * p2(-k)) * b.box.axis[ax.j];
  V local = rng.uniform(0.5, 1) * unit(ax.i) + rng.uniform(-1, 1) * unit(ax.m);
  local[ax.j] = rng.chance(0.3) ? 0.0 : rng.sign() * p2(-static_cast<int>(rng.integer(0, 60)));
  const V d = speed(rng) * world(b.box, local);
  return {{over - (b.size * rng.uniform(2, 6) / std::sqrt(dot(d, d))) * d, d}, b.box};
}

Blueprint inside_origin(CounterRng& rng) {
  const Placed b = random_box(rng);
  V s{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  if (rng.chance(0.5)) {  // near a face from inside, or near an edge or a vertex
    const double near = 1 - p2(-static_cast<int>(rng.integer(1, 60)));
    const auto first = rng.integer(0, 2), faces = rng.integer(1, 3);
    for (std::int64_t f = 0; f < faces; ++f)
      s[static_cast<std::size_t>((first + f) % 3)] = rng.sign() * near;
  }
  return {{at(b.box, s), speed(rng) * unit_vector(rng)}, b.box};
}

Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  const Placed b = random_box(rng);
  const V origin = sample::far_origin_point(rng, b.box.centre, b.size, index);
  return {sample::towards(rng, origin, at(b.box, 1.2 * in_cube(rng))), b.box};
}

// A generic case moved 2^10 .. 2^40 sizes away from the coordinate origin: p - c cancels,
// and its rounding (relative to |p| and |c|) is absolute in the box's frame.
Blueprint far_box(CounterRng& rng) {
  Blueprint bp = generic(rng);
  const double size = bp.box.half.x * 2;
  const V shift = (size * p2(static_cast<int>(rng.integer(10, 40)))) * unit_vector(rng);
  bp.ray.origin = bp.ray.origin + shift;
  bp.box.centre = bp.box.centre + shift;
  return bp;
}

// The case's lengths (origin, direction, centre, half extents) times 2^e; the axes stay.
void scale_lengths(Blueprint& bp, int e) {
  bp.ray = sample::ldexp(bp.ray, e);
  bp.box.centre = sample::ldexp(bp.box.centre, e);
  bp.box.half = sample::ldexp(bp.box.half, e);
}
template <fp::Scalar T>
Blueprint extreme_scale(CounterRng& rng) {
  Blueprint bp = generic(rng);
  scale_lengths(bp, sample::extreme_exponent<T>(rng).exponent);
  return bp;
}
template <fp::Scalar T>
Blueprint near_overflow(CounterRng& rng) {
  Blueprint bp = generic(rng);
  // The largest |coordinate| of the origin and the box (its axes' components, at most 1, too).
  const double largest = sample::largest_length<ObbSpec>(bp);
  scale_lengths(bp, sample::near_overflow_exponent<T>(rng, sample::magnitude_exponent(largest)));
  return bp;
}

Blueprint flat_box(CounterRng& rng) {
  Placed b = random_box(rng);
  const auto flat = rng.integer(1, 3), first = rng.integer(0, 2);
  for (std::int64_t f = 0; f < flat; ++f) b.box.half[static_cast<std::size_t>((first + f) % 3)] = 0;
  const V origin = b.box.centre + (b.size * rng.uniform(2, 6)) * unit_vector(rng);
  return {sample::towards(rng, origin, at(b.box, 1.2 * in_cube(rng))), b.box};
}

// grid (sample/grid.hpp): a box whose axes are a signed permutation of the coordinate axes
// (every product by an axis component is by +-1 or 0, every sum has one nonzero term), a
// lattice centre and integer half extents 1 .. 4, a lattice origin and a ray towards a
// lattice point of the box's surface or near it, or along a small integer direction. The
// rotated ray is then exact, and aabb_slab's argument (families/aabb_generators.cpp: each
// parameter one division of small integers, distinct ones never rounding together) makes
// obb.slab's decisions and t exact.
template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  const auto symmetry = sample::axis_symmetry(rng);
  const std::array<V, 3> axes{symmetry(V{1, 0, 0}), symmetry(V{0, 1, 0}), symmetry(V{0, 0, 1})};
  const V centre = sample::lattice_point(rng, 4);
  const V half{double(rng.integer(1, 4)), double(rng.integer(1, 4)), double(rng.integer(1, 4))};
  const V origin = sample::lattice_point(rng, 8);
  V d{0, 0, 1};
  if (rng.chance(0.75)) {
    V local;
    for (std::size_t k = 0; k < 3; ++k)
      local[k] = double(rng.integer(-std::int64_t(half[k]) - 1, std::int64_t(half[k]) + 1));
    const auto face = std::size_t(rng.integer(0, 2));
    local[face] = rng.chance(0.5) ? -half[face] : half[face];
    d = centre + local.x * axes[0] + local.y * axes[1] + local.z * axes[2] - origin;
  } else {
    d = sample::lattice_point(rng, 2);
  }
  if (d.x == 0 && d.y == 0 && d.z == 0) d = {1, 0, 0};
  const auto frame = sample::grid_frame<T>(rng, true, 1);
  const V e{frame.length(half.x), frame.length(half.y), frame.length(half.z)};
  return {frame.ray({origin, d}), {frame.point(centre), axes, e}};
}

// --- The exact strata -----------------------------------------------------------------
// Integers on a grid: a vector of int64 components times 2^scale.
using IV = std::array<std::int64_t, 3>;
template <fp::Scalar T>
constexpr int axis_bits = std::numeric_limits<T>::digits / 2 - 1;  // 11 (float), 25 (double)

V real(const IV& v, int scale) {
  return {std::ldexp(double(v[0]), scale), std::ldexp(double(v[1]), scale),
          std::ldexp(double(v[2]), scale)};
}
std::int64_t idot(const IV& a, const IV& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
IV icross(const IV& a, const IV& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// |x| fits T's significand (after its trailing zeros).
template <fp::Scalar T>
bool fits(std::int64_t x) {
  const auto m = static_cast<std::uint64_t>(x < 0 ? -x : x);
  return m == 0 || std::bit_width(m >> std::countr_zero(m)) <= std::numeric_limits<T>::digits;
}
IV random_integers(CounterRng& rng, std::int64_t range) {
  return {rng.integer(-range, range), rng.integer(-range, range), rng.integer(-range, range)};
}

// A rotated box with b-bit axes (a random frame rounded to the grid 2^-b: A_i integers,
// a_i = A_i 2^-b), its centre on a coarse grid, for the exact strata. `scale` is the
// exponent of the fine grid the points lie on: 2^(scale + b) is about the box's size.
template <fp::Scalar T>
struct ExactFrame {
  std::array<IV, 3> A;
  IV centre;  // on the fine grid, a multiple of 2^(b - 2)
  int scale;
  static constexpr int b = axis_bits<T>;
  Box box(const V& half) const {
    Box out;
    out.centre = real(centre, scale);
    for (std::size_t i = 0; i < 3; ++i) out.axis[i] = real(A[i], -b);
    out.half = half;
    return out;
  }
  // The exact a_i . w for w on the fine grid, as an integer times 2^(scale - b).
  std::int64_t project(std::size_t i, const IV& w) const { return idot(A[i], w); }
  double length(std::int64_t projection) const {
    return std::ldexp(double(projection < 0 ? -projection : projection), scale - b);
  }
};
template <fp::Scalar T>
ExactFrame<T> exact_frame(CounterRng& rng) {
  ExactFrame<T> f;
  const auto frame = sample::random_frame(rng);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t k = 0; k < 3; ++k)
      f.A[i][k] = static_cast<std::int64_t>(std::nearbyint(std::ldexp(frame[i][k], f.b)));
  f.scale = static_cast<int>(rng.integer(-4, 4)) - f.b;
  const IV c = random_integers(rng, 8);
  for (std::size_t k = 0; k < 3; ++k) f.centre[k] = c[k] << (f.b - 2);
  return f;
}
// A fine-grid point of local coordinates s (in units of the box's size 2^(scale + b)).
template <fp::Scalar T>
IV fine_point(const ExactFrame<T>& f, const V& s) {
  IV w{};
  for (std::size_t k = 0; k < 3; ++k) {
    double x = 0;
    for (std::size_t i = 0; i < 3; ++i) x += s[i] * double(f.A[i][k]);
    w[k] = static_cast<std::int64_t>(std::nearbyint(x));
  }
  return w;
}
// A half extent of 8 significant bits, 1/4 .. 1 of the box's size 2^(scale + b).
template <fp::Scalar T>
double short_half(CounterRng& rng, const ExactFrame<T>& f) {
  return std::ldexp(double(rng.integer(64, 255)), f.scale + f.b - 8);
}

// The origins and directions of the exact strata lie on a grid 2^8 times finer than the
// points x on the box's planes: o - c then has about b + 10 significant bits, so the
// kernels' products a_ik (o_k - c_k) (b + b + 10 bits) round in T, while the planes
// through x stay exact.
constexpr int fine = 8;

// face_plane: w = x - c on the point grid with a_i . w exact and representable in T (drawn
// again until it is), the half extent e_i = |a_i . w|, so x lies in the plane of a face of
// axis i; the direction D = a_i x v for a short integer v (a_i . u == 0 exactly), aimed
// across that face (towards its centre: a hit at margin 0, the kernels' 0 * inf case) or
// any way in the plane (beside it: a miss); the origin x - mu D, in the plane too, from
// 0 .. 3 sizes off the face, or from points over the face itself.
template <fp::Scalar T>
Blueprint face_plane(CounterRng& rng) {
  const ExactFrame<T> f = exact_frame<T>(rng);
  const auto i = static_cast<std::size_t>(rng.integer(0, 2));
  V half{short_half(rng, f), short_half(rng, f), short_half(rng, f)};
  const bool from_face = rng.chance(0.2);
  IV w{};
  std::int64_t projection = 0;
  for (int tries = 0; tries < 64; ++tries) {
    V s = from_face ? V{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)}
                    : 3.0 * in_cube(rng);
    s[i] = rng.sign() * rng.uniform(0.25, 0.5);
    w = fine_point(f, s);
    projection = f.project(i, w);
    if (projection != 0 && fits<T>(projection)) break;
  }
  half[i] = f.length(projection);
  const Box box = f.box(half);
  // Towards the face's centre (in the plane), or a random in-plane direction.
  const V x = real(w, f.scale) + real(f.centre, f.scale);
  const V face_centre =
      real(f.centre, f.scale) + (projection < 0 ? -half[i] : half[i]) * box.axis[i];
  V toward = rng.chance(0.6) ? face_centre - x : unit_vector(rng);
  if (dot(toward, toward) == 0) toward = unit_vector(rng);
  const V across = cross(box.axis[i], toward);
  const double norm = std::sqrt(dot(across, across)) + 1e-300;
  const IV v{static_cast<std::int64_t>(std::nearbyint(-127 * across.x / norm)),
             static_cast<std::int64_t>(std::nearbyint(-127 * across.y / norm)),
             static_cast<std::int64_t>(std::nearbyint(-127 * across.z / norm))};
  IV d = icross(f.A[i], v);  // a_i x v: a_i . d == 0
  if (d == IV{0, 0, 0}) d = icross(f.A[i], IV{1, 2, 3});
  // o = x - mu d on the grid 2^(scale - fine): mu d is up to about a size.
  const int mu = static_cast<int>(rng.integer(0, 3));
  IV o{};
  for (std::size_t k = 0; k < 3; ++k) o[k] = ((f.centre[k] + w[k]) << fine) - (d[k] << mu);
  return {{real(o, f.scale - fine), speed(rng) * real(d, -f.b)}, box};
}

// edge_corner: a point x = c + w of the point grid with a_i . w and a_j . w exact and
// representable (its half extents those), and a_m . w within its half extent (an edge) or
// on it too (a vertex, one time in three); a ray through x exactly, from x - lambda u on
// the fine grid, along an integer direction that enters through the edge (every face
// through x entered) or grazes it (one entered, one left: the box met at x only).
template <fp::Scalar T>
Blueprint edge_corner(CounterRng& rng) {
  const ExactFrame<T> f = exact_frame<T>(rng);
  const Axes ax = two_axes(rng);
  const bool vertex = rng.chance(1.0 / 3), graze = rng.chance(0.5);
  IV w{};
  std::array<std::int64_t, 3> proj{};
  for (int tries = 0; tries < 64; ++tries) {
    V s{};
    s[ax.i] = rng.sign() * rng.uniform(0.25, 0.5);
    s[ax.j] = rng.sign() * rng.uniform(0.25, 0.5);
    s[ax.m] = rng.uniform(-0.3, 0.3);
    w = fine_point(f, s);
    for (std::size_t k = 0; k < 3; ++k) proj[k] = f.project(k, w);
    if (proj[ax.i] != 0 && proj[ax.j] != 0 && fits<T>(proj[ax.i]) && fits<T>(proj[ax.j]) &&
        (!vertex || (proj[ax.m] != 0 && fits<T>(proj[ax.m]))))
      break;
  }
  V half{};
  for (std::size_t k = 0; k < 3; ++k) half[k] = f.length(proj[k]);
  if (!vertex) half[ax.m] = short_half(rng, f) + half[ax.m];
  // A direction of b + 7 bits (on the fine grid: a size long) with the wanted signs against
  // the outward normals sign(proj_k) a_k of the faces through x.
  IV d{1, 0, 0};
  for (int tries = 0; tries < 64; ++tries) {
    d = random_integers(rng, (std::int64_t(1) << (f.b + 7)) - 1);
    const auto out = [&](std::size_t k) { return (proj[k] > 0 ? 1 : -1) * idot(f.A[k], d); };
    const bool in_i = out(ax.i)<0, in_j = out(ax.j) < 0, out_j = out(ax.j)> 0;
    const bool in_m = !vertex || out(ax.m) < 0;
    if (graze ? in_i && out_j : in_i && in_j && in_m) break;
  }
  // x - lambda d on the grid 2^(scale - fine), lambda = 2^r: one to four sizes back.
  const int r = static_cast<int>(rng.integer(0, 2));
  IV o{};
  for (std::size_t k = 0; k < 3; ++k) o[k] = ((f.centre[k] + w[k]) << fine) - (d[k] << r);
  return {{real(o, f.scale - fine), speed(rng) * real(d, f.scale - fine)}, f.box(half)};
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 12> class_generators{{
    {"generic", sample::any_index<generic>},
    {"grazing", sample::any_index<grazing>},
    {"parallel_plane", sample::any_index<parallel_plane>},
    {"inside_origin", sample::any_index<inside_origin>},
    {"far_origin", far_origin},
    {"far_box", sample::any_index<far_box>},
    {"extreme_scale", sample::any_index<extreme_scale<T>>},
    {"near_overflow", sample::any_index<near_overflow<T>>},
    {"grid", sample::any_index<grid<T>>},
    {"face_plane", sample::any_index<face_plane<T>>},
    {"edge_corner", sample::any_index<edge_corner<T>>},
    {"flat_box", sample::any_index<flat_box>},
}};

}  // namespace

RAYROBUST_PRIMITIVE_GENERATE(ObbSpec, "obb");

}  // namespace rayrobust::verify
