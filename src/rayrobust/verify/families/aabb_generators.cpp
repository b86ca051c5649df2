// Generators of ray-box cases, built in double and rounded once to the scalar (the
// oracle judges the rounded case). `grazing`, `parallel_plane` and `inside_origin` draw
// half their cases (inside_origin: 15%) from an exact stratum: the box
// [-4, 4] x [-2, 6] x [-3, 5] 2^e, rays through an edge or a vertex along a small
// integer direction, rays in a face's plane, origins on lattice points of the surface,
// under exact symmetries (axis permutations and sign flips, which also turn zero
// direction components into -0), so that exact touches, the 0 * inf case and origins on
// the surface occur. Away from that stratum a knife-edge offset is 2^-k sizes, k
// uniform in 0 .. 60. face_plane and edge_corner (issue 14) are wholly exact: every ray
// exactly in a face's plane, or exactly through an edge or a vertex of a box with short
// coordinates; flat_box aims at boxes flat in 1 to 3 axes.
#include <algorithm>
#include <array>
#include <cmath>

#include "rayrobust/verify/families/aabb.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::V;
using Blueprint = AabbCase<double>;
using sample::Axes;
using sample::in_cube;
using sample::speed;
using sample::two_axes;
using sample::unit_vector;

double p2(int k) { return std::ldexp(1.0, k); }
V unit(std::size_t k, double s = 1) {
  V e{};
  e[k] = s;
  return e;
}
V times(const V& a, const V& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

// Exact symmetries (axis permutation and sign flips) of the whole case; a flip swaps
// the box's lo and hi in that coordinate.
void symmetry(CounterRng& rng, Blueprint& bp) {
  const auto map = sample::axis_symmetry(rng);
  const V a = map(bp.box.lo), b = map(bp.box.hi);
  bp.ray = map(bp.ray);
  bp.box = {{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)},
            {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}};
}

// The exact frame's box, [-4, 4] x [-2, 6] x [-3, 5] 2^e, e in -4 .. 4.
geom::Aabb<double> frame_box(CounterRng& rng) {
  const double s = p2(static_cast<int>(rng.integer(-4, 4)));
  return {{-4 * s, -2 * s, -3 * s}, {4 * s, 6 * s, 5 * s}};
}

// A random box: its centre within 2 sizes of the origin, half extents 1/4 .. 1 size.
struct Placed {
  geom::Aabb<double> box;
  double size;
  V centre() const { return 0.5 * (box.lo + box.hi); }
  V half() const { return 0.5 * (box.hi - box.lo); }
  // The corner point on the side s (+-1 per axis) of the box, s == 0 for the centre.
  V at(const V& s) const { return centre() + times(s, half()); }
};
Placed random_box(CounterRng& rng) {
  const double size = std::exp2(rng.uniform(-3, 3));
  const V centre = (2 * size) * in_cube(rng);
  const V half{size * rng.uniform(0.25, 1), size * rng.uniform(0.25, 1),
               size * rng.uniform(0.25, 1)};
  return {{centre - half, centre + half}, size};
}

Blueprint generic(CounterRng& rng) {
  const Placed b = random_box(rng);
  const V origin = b.centre() + (b.size * rng.uniform(2, 6)) * unit_vector(rng);
  const V aim = b.centre() + 1.3 * times(b.half(), in_cube(rng));
  return {sample::towards_or_away(rng, origin, aim), b.box};
}

// Past the edge {x_i = hi_i, x_j = hi_j} (the vertex when x_m = hi_m too) along
// a e_i - b e_j + c e_m, which meets the closed box only there; moved by `offset` along
// e_i + e_j (outside: a miss) or against it (cutting the corner: a hit).
Blueprint past_edge(const geom::Aabb<double>& box, const Axes& ax, double xm, const V& abc,
                    double offset, double scale) {
  V point = box.hi;
  point[ax.m] = xm;
  point[ax.i] += offset;
  point[ax.j] += offset;
  const V d = abc.x * unit(ax.i) - abc.y * unit(ax.j) + abc.z * unit(ax.m);
  return {{point - (8 * scale) * d, d}, box};
}

Blueprint grazing(CounterRng& rng) {
  const int k = static_cast<int>(rng.integer(0, 60));
  const double side = rng.sign();  // +1: outside (miss side), -1: inside (hit side)
  const Axes ax = two_axes(rng);
  if (rng.chance(0.5)) {
    // Exact: integer directions, the touch exact one time in ten (or when 2^-k is below
    // the scalar's resolution); the vertex one time in four.
    const auto box = frame_box(rng);
    const double s = box.hi.x / 4, xm = rng.chance(0.25) ? box.hi[ax.m] : box.lo[ax.m] + s;
    const V abc{double(rng.integer(1, 3)), double(rng.integer(1, 3)), double(rng.integer(-2, 2))};
    const double offset = rng.chance(0.1) ? 0.0 : side * s * p2(-k);
    Blueprint bp = past_edge(box, ax, xm, speed(rng) * abc, offset, s);
    symmetry(rng, bp);
    return bp;
  }
  const Placed b = random_box(rng);
  if (rng.chance(0.7)) {  // an edge, any direction that meets the box only there
    const double xm = b.box.lo[ax.m] + 2 * b.half()[ax.m] * rng.uniform(0.1, 0.9);
    const V abc{rng.uniform(0.2, 1), rng.uniform(0.2, 1), rng.uniform(-0.5, 0.5)};
    Blueprint bp = past_edge(b.box, ax, xm, speed(rng) * abc, side * b.size * p2(-k), b.size / 8);
    symmetry(rng, bp);
    return bp;
  }
  // A face x_j = hi_j, passed at height 2^-k sizes (either side) at a slope of 2^-k'
  // towards it or away, over a point within 1.2 half extents of the face's centre.
  V over = b.at(1.2 * V{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
  over[ax.j] = b.box.hi[ax.j] + side * b.size * p2(-k);
  V d = rng.uniform(0.5, 1) * unit(ax.i) + rng.uniform(-1, 1) * unit(ax.m);
  d[ax.j] = rng.sign() * p2(-static_cast<int>(rng.integer(0, 60)));
  d = speed(rng) * d;
  Blueprint bp{{over - (b.size * rng.uniform(2, 6)) * d, d}, b.box};
  symmetry(rng, bp);
  return bp;
}

Blueprint parallel_plane(CounterRng& rng) {
  const int k = static_cast<int>(rng.integer(0, 60));
  const Axes ax = two_axes(rng);  // parallel to the faces x_j = lo_j, hi_j
  const bool exact = rng.chance(0.5);
  const geom::Aabb<double> box = exact ? frame_box(rng) : random_box(rng).box;
  const double size = 0.5 * (box.hi[ax.i] - box.lo[ax.i]);
  // In the plane of a face (40%), or 2^-k sizes off it, either side.
  double height = rng.chance(0.5) ? box.lo[ax.j] : box.hi[ax.j];
  if (rng.uniform() >= 0.4) height += rng.sign() * size * p2(-std::min(k, exact ? 50 : 60));
  // Along x_i and x_m, from outside the box in x_i: small integers when exact.
  const double a = exact ? double(rng.integer(1, 3)) : rng.uniform(0.3, 1);
  const double c = exact ? double(rng.integer(-2, 2)) : rng.uniform(-0.5, 0.5);
  V origin = 0.5 * (box.lo + box.hi);
  origin[ax.i] = box.lo[ax.i] - 2 * size * a;
  origin[ax.m] -= 2 * size * c;
  origin[ax.j] = height;
  Blueprint bp{{origin, speed(rng) * (a * unit(ax.i) + c * unit(ax.m))}, box};
  if (!exact && rng.chance(0.5)) bp.ray.direction[ax.j] = rng.sign() * p2(-k);  // nearly parallel
  symmetry(rng, bp);
  return bp;
}

Blueprint inside_origin(CounterRng& rng) {
  const double mode = rng.uniform();
  if (mode < 0.15) {
    // Exactly on the surface: a lattice point of a face (its edges and vertices included).
    const auto box = frame_box(rng);
    const double s = box.hi.x / 4;
    V on{};
    for (std::size_t k = 0; k < 3; ++k) on[k] = box.lo[k] + s * double(rng.integer(0, 8));
    const auto k = static_cast<std::size_t>(rng.integer(0, 2));
    on[k] = rng.chance(0.5) ? box.lo[k] : box.hi[k];
    Blueprint bp{{on, speed(rng) * unit_vector(rng)}, box};
    symmetry(rng, bp);
    return bp;
  }
  const Placed b = random_box(rng);
  V s{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  if (mode < 0.6) {  // near a face from inside, or near an edge or a vertex
    const double near = 1 - p2(-static_cast<int>(rng.integer(1, 60)));
    const auto first = rng.integer(0, 2), faces = rng.integer(1, 3);
    for (std::int64_t f = 0; f < faces; ++f)
      s[static_cast<std::size_t>((first + f) % 3)] = rng.sign() * near;
  }
  return {{b.at(s), speed(rng) * unit_vector(rng)}, b.box};
}

Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  const Placed b = random_box(rng);
  const V origin = sample::far_origin_point(rng, b.centre(), b.size, index);
  const V aim = b.centre() + 1.2 * times(b.half(), in_cube(rng));
  return {sample::towards(rng, origin, aim), b.box};
}

// x rounded to the grid of 2^-12 sizes (the short coordinates below).
double on_short_grid(double x, double size) {
  const int e = std::ilogb(size) - 12;
  return std::ldexp(std::nearbyint(std::ldexp(x, -e)), e);
}
// A box whose coordinates have at most 16 significant bits (on the grid of 2^-12 sizes),
// so that the lattice points and directions below stay exact in float.
Placed short_box(CounterRng& rng) {
  Placed b = random_box(rng);
  const double step = std::ldexp(1.0, std::ilogb(b.size) - 12);
  for (std::size_t k = 0; k < 3; ++k) {
    b.box.lo[k] = on_short_grid(b.box.lo[k], b.size);
    b.box.hi[k] = std::max(on_short_grid(b.box.hi[k], b.size), b.box.lo[k] + step);
  }
  return b;
}

// face_plane: every ray lies exactly in the plane of a face (u_j == +0 or -0, the
// origin's x_j that face's), in any direction within the plane from anywhere in it:
// across the face (a hit at margin 0: the 0 * inf, or 0 / 0, case of every slab
// kernel), beside it (a miss), or from a point of the face itself (the origin on the
// surface).
Blueprint face_plane(CounterRng& rng) {
  const Axes ax = two_axes(rng);  // in the plane x_j = lo_j or hi_j
  const Placed b = short_box(rng);
  V origin = b.at(V{rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)});
  if (rng.chance(0.2)) origin = b.at(V{rng.uniform(-1, 1), rng.uniform(-1, 1), 0});
  origin[ax.j] = rng.chance(0.5) ? b.box.lo[ax.j] : b.box.hi[ax.j];
  V aim = b.at(1.3 * V{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
  V d = aim - origin;
  d[ax.j] = rng.chance(0.5) ? 0.0 : -0.0;
  if (d[ax.i] == 0 && d[ax.m] == 0) d[ax.i] = 1;
  return {{origin, speed(rng) * d}, b.box};
}

// edge_corner: every ray passes exactly through a point of an edge, or through a
// vertex, of a box with short coordinates: along a direction of 8-bit components, from
// the point 2^m of them back (exact in float too). Half graze (the closed box is met there only: an
// edge or vertex boundary), half enter the interior through it (a hit whose near parameters tie).
Blueprint edge_corner(CounterRng& rng) {
  const Placed b = short_box(rng);
  const Axes ax = two_axes(rng);
  const bool vertex = rng.chance(0.3), graze = rng.chance(0.5);
  V point = b.box.hi;
  if (!vertex) {  // a short point of the edge's open span
    const double f = double(rng.integer(1, 15)) / 16;
    point[ax.m] = on_short_grid(b.box.lo[ax.m] + f * (b.box.hi[ax.m] - b.box.lo[ax.m]), b.size);
  }
  // Components of 8 significant bits (their reciprocals, which the reciprocal forms use,
  // are not exact), within a factor 4 of 1.
  const auto small = [&] {
    return std::ldexp(double(rng.integer(128, 255)), int(rng.integer(-2, 1)) - 7);
  };
  V d;
  if (graze) {  // away from the box in x_j, into it in x_i: only the edge (vertex) meets it
    d[ax.i] = -small();
    d[ax.j] = small();
    d[ax.m] = vertex ? small() : rng.sign() * small() * double(rng.integer(0, 1));
  } else {  // inwards on every axis that the point bounds
    d[ax.i] = -small();
    d[ax.j] = -small();
    d[ax.m] = vertex ? -small() : rng.sign() * small() * double(rng.integer(0, 1));
  }
  const double back = std::ldexp(1.0, std::ilogb(b.size) - 2 + int(rng.integer(0, 3)));
  Blueprint bp{{point - back * d, d}, b.box};
  symmetry(rng, bp);
  bp.ray.direction = speed(rng) * bp.ray.direction;
  return bp;
}

// flat_box: boxes flat in one, two or three axes (lo_k == hi_k: a rectangle, a segment,
// a point), and rays aimed at them from a few sizes away: at a random point of the flat
// box's span (crossing it: lo == hi, a boundary the kernels hit) or near it.
Blueprint flat_box(CounterRng& rng) {
  Placed b = random_box(rng);
  const auto flat = rng.integer(1, 3);
  const auto first = rng.integer(0, 2);
  for (std::int64_t f = 0; f < flat; ++f) {
    const auto k = static_cast<std::size_t>((first + f) % 3);
    b.box.lo[k] = b.box.hi[k] = b.centre()[k];
  }
  const V origin = b.centre() + (b.size * rng.uniform(2, 6)) * unit_vector(rng);
  const V aim = b.at(1.2 * V{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
  return {sample::towards(rng, origin, aim), b.box};
}

// grid (sample/grid.hpp): a lattice box (extents 1 to 4), a lattice origin outside, on or
// inside it, and a ray towards a lattice point of the box's surface (a corner, an edge, a
// face) or near it, or along a small integer direction with zero components (in a face's
// plane, 0 / 0). Exactness: each slab parameter (lo_k - p_k) / u_k is one division of two
// exact small integers, so it is the exact parameter correctly rounded; rounding is
// monotonic, so the computed max and min are the exact ones rounded, and two distinct
// such quotients (denominators below 2^5) never round together: the decisions are exact
// and t is the exact t correctly rounded.
template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  const V lo = sample::lattice_point(rng, 4);
  const V hi =
      lo + V{double(rng.integer(1, 4)), double(rng.integer(1, 4)), double(rng.integer(1, 4))};
  const V origin = sample::lattice_point(rng, 8);
  V d{0, 0, 1};
  if (rng.chance(0.75)) {
    // A lattice point of the box's surface (or one step past it): each coordinate lo, hi,
    // or between, one of them on a face.
    V aim;
    for (std::size_t k = 0; k < 3; ++k)
      aim[k] = double(rng.integer(std::int64_t(lo[k]) - 1, std::int64_t(hi[k]) + 1));
    const auto face = std::size_t(rng.integer(0, 2));
    aim[face] = rng.chance(0.5) ? lo[face] : hi[face];
    d = aim - origin;
  } else {
    d = sample::lattice_point(rng, 2);
  }
  if (d.x == 0 && d.y == 0 && d.z == 0) d = {1, 0, 0};
  const auto frame = sample::grid_frame<T>(rng, true, 1);
  Blueprint bp{frame.ray({origin, d}), {frame.point(lo), frame.point(hi)}};
  symmetry(rng, bp);
  return bp;
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 11> class_generators{{
    {"generic", sample::any_index<generic>},
    {"grazing", sample::any_index<grazing>},
    {"parallel_plane", sample::any_index<parallel_plane>},
    {"inside_origin", sample::any_index<inside_origin>},
    {"far_origin", far_origin},
    {"extreme_scale", sample::any_index<sample::uniformly_scaled<AabbSpec, T, generic>>},
    {"near_overflow", sample::any_index<sample::scaled_near_overflow<AabbSpec, T, generic>>},
    {"grid", sample::any_index<grid<T>>},
    {"face_plane", sample::any_index<face_plane>},
    {"edge_corner", sample::any_index<edge_corner>},
    {"flat_box", sample::any_index<flat_box>},
}};

}  // namespace

RAYROBUST_PRIMITIVE_GENERATE(AabbSpec, "aabb");

}  // namespace rayrobust::verify
