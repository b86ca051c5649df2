// Generators of ray-bilinear patch cases. A patch is the unit square's corners
// (+-1/2, +-1/2) lifted by heights z drawn per class, in a random frame, scaled by 2^s
// (s = -3 .. 3) and moved to a random centre; rays are aimed at q(u*, v*) of it (in double,
// so the aim is rounded: the oracle says where the ray goes). Knife-edge classes draw half
// their cases from an exact stratum: corners on a small integer lattice, the aim q(u*, v*)
// at quarter-integer (u*, v*) (exact: dyadic), the origin the aim plus an integer offset, so
// the ray passes exactly through the aim at t = 1: exact edges, corners, seams and tangents.
// Draws are documented per function, in order (sample.hpp's contract).
#include <array>
#include <cmath>
#include <string>

#include "rayrobust/verify/families/bilinear.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::V;
using Blueprint = BilinearCase<double>;
using Patch = geom::BilinearPatch<double>;

V at(const Patch& q, double u, double v) {
  return (1 - v) * ((1 - u) * q.q00 + u * q.q10) + v * ((1 - u) * q.q01 + u * q.q11);
}
V normal_at(const Patch& q, double u, double v) {
  const V qu = (1 - v) * (q.q10 - q.q00) + v * (q.q11 - q.q01);
  const V qv = (1 - u) * (q.q01 - q.q00) + u * (q.q11 - q.q10);
  const V n = cross(qu, qv);
  return (1 / std::sqrt(dot(n, n))) * n;
}
BilinearSurface<double> single(const Patch& q) { return {q, {}, false}; }

struct Placed {
  Patch patch;
  double size;
};
// Corners (-+1/2, -+1/2, z) with the heights z00, z10, z01, z11 in a random frame. Draws:
// random_frame, one integer (scale), in_cube (centre).
Placed place(CounterRng& rng, const std::array<double, 4>& z) {
  const auto frame = sample::random_frame(rng);
  const double scale = std::ldexp(1.0, static_cast<int>(rng.integer(-3, 3)));
  const V centre = 4.0 * sample::in_cube(rng);
  const auto corner = [&](double a, double b, double h) {
    return centre + scale * sample::in_frame(frame, a, b, h);
  };
  return {{corner(-0.5, -0.5, z[0]), corner(0.5, -0.5, z[1]), corner(-0.5, 0.5, z[2]),
           corner(0.5, 0.5, z[3])},
          scale};
}
// Heights uniform in [-1, 1]: a twisted patch. Draws: four uniforms, place.
Placed twisted(CounterRng& rng) {
  std::array<double, 4> z{};
  for (auto& h : z) h = rng.uniform(-1, 1);
  return place(rng, z);
}
// A ray from 3 .. 6 sizes away towards `aim`. Draws: one uniform, one unit_vector, one speed.
geom::Ray<double> aimed(CounterRng& rng, const V& aim, double size) {
  const double distance = size * rng.uniform(3, 6);
  const V origin = aim + distance * sample::unit_vector(rng);
  return sample::towards(rng, origin, aim);
}

// The exact stratum: corners (0, 0), (4, 0), (0, 4), (4, 4) lifted by integer heights
// -4 .. 4 and moved by a lattice vector (range 8), under an axis symmetry. Draws: four
// integers, lattice_point, axis_symmetry.
Patch lattice_patch(CounterRng& rng) {
  std::array<double, 4> z{};
  for (auto& h : z) h = double(rng.integer(-4, 4));
  const V shift = sample::lattice_point(rng, 8);
  const auto sym = sample::axis_symmetry(rng);
  return {sym(V{0, 0, z[0]} + shift), sym(V{4, 0, z[1]} + shift), sym(V{0, 4, z[2]} + shift),
          sym(V{4, 4, z[3]} + shift)};
}
// A ray exactly through `aim` at t = 1 from aim + an integer offset (components -6 .. 6,
// not all zero) times 2^k (k = -2 .. 2). Draws: three integers (again while zero), one
// integer (k).
geom::Ray<double> exact_ray(CounterRng& rng, const V& aim) {
  V off{};
  while (off.x == 0 && off.y == 0 && off.z == 0)
    off = {double(rng.integer(-6, 6)), double(rng.integer(-6, 6)), double(rng.integer(-6, 6))};
  off = std::ldexp(1.0, static_cast<int>(rng.integer(-2, 2))) * off;
  return {aim + off, -1.0 * off};
}
// A parameter at an end of [0, 1] three times in five, else 1/4 or 3/4. Draws: one integer.
double quarter(CounterRng& rng) {
  const auto k = rng.integer(0, 4);
  return k <= 2 ? double(k % 2) : double(k - 2) / 4 + 0.25 * double(k == 4);
}

// generic: a twisted patch aimed at q(u, v), (u, v) uniform in [-0.1, 1.1]^2. Draws:
// twisted, two uniforms, aimed.
Blueprint generic(CounterRng& rng) {
  const auto p = twisted(rng);
  const double u = rng.uniform(-0.1, 1.1), v = rng.uniform(-0.1, 1.1);
  return {aimed(rng, at(p.patch, u, v), p.size), single(p.patch)};
}

// grazing: through q(u, v), (u, v) in [0.05, 0.95]^2, along a tangent direction tilted
// towards the normal by 2^-k (k = 0 .. 60, either side): near a silhouette of the saddle,
// where the two roots merge. Exact stratum (half): a lattice patch, the tangent direction
// a q_u + b q_v (a, b integers 1 .. 3 of random signs, exact) at quarter-integer (u, v)
// inside, exactly tangent one time in two, else tilted by knife_edge_offset times the
// (integer) normal. Draws: one chance (stratum); exact: lattice_patch, two integers (u, v),
// two integers and two signs (a, b), one chance (tilt) and a knife_edge_offset, one integer
// (the origin's distance 2^k); else twisted, two uniforms, a perpendicular, a
// knife_edge_offset, a sign, one uniform, one speed.
Blueprint grazing(CounterRng& rng) {
  if (rng.chance(0.5)) {
    const Patch q = lattice_patch(rng);
    const double u = double(rng.integer(1, 3)) / 4, v = double(rng.integer(1, 3)) / 4;
    const V qu = (1 - v) * (q.q10 - q.q00) + v * (q.q11 - q.q01);
    const V qv = (1 - u) * (q.q01 - q.q00) + u * (q.q11 - q.q10);
    const double a = double(rng.integer(1, 3)) * rng.sign();
    const double b = double(rng.integer(1, 3)) * rng.sign();
    V d = a * qu + b * qv;
    if (rng.chance(0.5)) d = d + sample::knife_edge_offset(rng) * cross(qu, qv);
    const double back = std::ldexp(1.0, static_cast<int>(rng.integer(0, 3)));
    const V aim = at(q, u, v);
    return {{aim - back * d, d}, single(q)};
  }
  const auto p = twisted(rng);
  const double u = rng.uniform(0.05, 0.95), v = rng.uniform(0.05, 0.95);
  const V n = normal_at(p.patch, u, v);
  const V tangent = sample::perpendicular(rng, n);
  const double tilt = sample::knife_edge_offset(rng) * rng.sign();
  const V d = tangent + tilt * n;
  const V origin = at(p.patch, u, v) - (p.size * rng.uniform(2, 5)) * d;
  return {{origin, sample::speed(rng) * d}, single(p.patch)};
}

// The parameter 2^-k (k = 1 .. 60) inside or outside an end of [0, 1]. Draws: two
// integers (end, k), one sign.
double near_end(CounterRng& rng) {
  const double end = double(rng.integer(0, 1));
  const double offset = std::ldexp(1.0, -static_cast<int>(rng.integer(1, 60))) * rng.sign();
  return end + (end == 0 ? offset : -offset);
}

// near_boundary: aimed at q(u, v) with u (or v) at an end -+ 2^-k, the other uniform in
// [0.05, 0.95]; exact stratum (half): a lattice patch and an exact ray through q(u, v)
// with u (or v) exactly 0 or 1 and the other quarter-integer in (0, 1). Draws: one chance
// (stratum); exact: lattice_patch, one chance (which), one integer (end), one integer
// (other), exact_ray; else twisted, one chance (which), near_end, one uniform, aimed.
Blueprint near_boundary(CounterRng& rng) {
  if (rng.chance(0.5)) {
    const Patch q = lattice_patch(rng);
    const bool along_u = rng.chance(0.5);
    const double a = double(rng.integer(0, 1)), b = double(rng.integer(1, 3)) / 4;
    return {exact_ray(rng, at(q, along_u ? a : b, along_u ? b : a)), single(q)};
  }
  const auto p = twisted(rng);
  const bool along_u = rng.chance(0.5);
  const double a = near_end(rng), b = rng.uniform(0.05, 0.95);
  return {aimed(rng, at(p.patch, along_u ? a : b, along_u ? b : a), p.size), single(p.patch)};
}
// near_corner: both at an end; exact stratum (half): exactly at a corner, or at a
// quarter-integer point of an edge. Draws: one chance (stratum); exact: lattice_patch, two
// quarters, exact_ray; else twisted, two near_ends, aimed.
Blueprint near_corner(CounterRng& rng) {
  if (rng.chance(0.5)) {
    const Patch q = lattice_patch(rng);
    const double a = quarter(rng), b = quarter(rng);
    return {exact_ray(rng, at(q, a, b)), single(q)};
  }
  const auto p = twisted(rng);
  const double a = near_end(rng), b = near_end(rng);
  return {aimed(rng, at(p.patch, a, b), p.size), single(p.patch)};
}

// multiple_roots: the saddle z = h (1 - 2u)(1 - 2v) (heights h, -h, -h, h), crossed along
// its diagonal u = v, where it is the parabola h (1 - 2s)^2, at height c h, c in (0, 1):
// two crossings at s = (1 -+ sqrt(c)) / 2, both inside; the ray starts before s = 0 and is
// tilted across the diagonal by up to 0.2 (the crossings move, one may leave the square).
// Exact stratum (half): h = 4 on the lattice square of side 4, c = k / 16 (k = 1 .. 15),
// no tilt (k = 1, 4, 9: rational crossings). Draws: one chance (stratum); exact: one integer
// (k), lattice shift (range 8), axis_symmetry, one integer (the direction's 2^j); else one
// uniform (h in [0.5, 2]), place, two uniforms (c in [0.05, 0.9], tilt), one speed.
Blueprint multiple_roots(CounterRng& rng) {
  if (rng.chance(0.5)) {
    const double c = double(rng.integer(1, 15)) / 16;
    const V shift = sample::lattice_point(rng, 8);
    const auto sym = sample::axis_symmetry(rng);
    const Patch q{sym(V{0, 0, 4} + shift), sym(V{4, 0, -4} + shift), sym(V{0, 4, -4} + shift),
                  sym(V{4, 4, 4} + shift)};
    const V d = std::ldexp(1.0, static_cast<int>(rng.integer(-2, 2))) * sym(V{1, 1, 0});
    return {{sym(V{-2, -2, 4 * c} + shift), d}, single(q)};
  }
  const double h = rng.uniform(0.5, 2);
  const auto p = place(rng, {h, -h, -h, h});
  const double c = rng.uniform(0.05, 0.9), tilt = rng.uniform(-0.2, 0.2);
  // The patch without its heights: q(u, v) - (1 - 2u)(1 - 2v) H, H = h scale times the
  // frame's normal = (q00 + q11 - q10 - q01) / 4.
  const Patch& q = p.patch;
  const V H = 0.25 * ((q.q00 + q.q11) - (q.q10 + q.q01));
  const auto base = [&](double u, double v) {
    return at(q, u, v) - ((1 - 2 * u) * (1 - 2 * v)) * H;
  };
  const V origin = base(-0.25, -0.25 + tilt) + c * H;
  const V direction = (base(1.25, 1.25 - tilt) + c * H) - origin;
  return {{origin, sample::speed(rng) * direction}, single(p.patch)};
}

// degenerate: a collapsed edge (q10 = q00: a triangle) with a generic ray (half the
// cases), or a planar patch (a random quadrilateral in a plane) with a ray in its plane (a
// quarter) or at 2^-k to it (a quarter); each half exact one time in two (lattice corners:
// the triangle's, or a planar lattice quadrilateral with an in-plane lattice ray). Draws:
// one uniform (mode), one chance (exact), then the mode's.
Blueprint degenerate(CounterRng& rng) {
  const double mode = rng.uniform();
  const bool exact = rng.chance(0.5);
  if (mode < 0.5) {
    if (exact) {  // lattice_patch, two quarters, exact_ray
      Patch q = lattice_patch(rng);
      q.q10 = q.q00;
      const double a = quarter(rng), b = quarter(rng);
      return {exact_ray(rng, at(q, a, b)), single(q)};
    }
    auto p = twisted(rng);  // twisted, two uniforms, aimed
    p.patch.q10 = p.patch.q00;
    const double u = rng.uniform(0, 1), v = rng.uniform(-0.1, 1.1);
    return {aimed(rng, at(p.patch, u, v), p.size), single(p.patch)};
  }
  if (exact) {
    // Corners in the plane z = k (k -4 .. 4): (0,0), (4 + a, 0), (0, 4 + b), (4 + c, 4 + e),
    // a, b, c, e in -2 .. 2; the ray from a lattice point of the plane along (x, y, 0) with
    // x, y in -3 .. 3, or tilted by 2^-m (m 1 .. 20) along z from below the plane, reaching it
    // at t = 4. Draws: one integer (k), four
    // integers, two integers (origin), two integers (direction, again while zero), one
    // integer (m), axis_symmetry.
    const double k = double(rng.integer(-4, 4));
    const double a = double(rng.integer(-2, 2)), b = double(rng.integer(-2, 2)),
                 c = double(rng.integer(-2, 2)), e = double(rng.integer(-2, 2));
    V o{double(rng.integer(-4, 8)), double(rng.integer(-4, 8)), k};
    V d{};
    while (d.x == 0 && d.y == 0) d = {double(rng.integer(-3, 3)), double(rng.integer(-3, 3)), 0};
    const int m = static_cast<int>(rng.integer(1, 20));
    if (mode >= 0.75) {  // reaching the plane at t = 4
      d.z = std::ldexp(1.0, -m);
      o.z = k - 4 * d.z;
    }
    const auto sym = sample::axis_symmetry(rng);
    return {{sym(o), sym(d)},
            single({sym(V{0, 0, k}), sym(V{4 + a, 0, k}), sym(V{0, 4 + b, k}),
                    sym(V{4 + c, 4 + e, k})})};
  }
  // place (flat heights), then a perpendicular, one speed (and a knife_edge_offset).
  const auto p = place(rng, {0, 0, 0, 0});
  const V n = normal_at(p.patch, 0.5, 0.5);
  const V in_plane = sample::perpendicular(rng, n);
  V d = in_plane;
  if (mode >= 0.75) d = in_plane + sample::knife_edge_offset(rng) * n;
  const V origin = at(p.patch, 0.5, 0.5) - (2 * p.size) * d;
  return {{origin, sample::speed(rng) * d}, single(p.patch)};
}

// far_origin: a twisted patch seen from 10^1 .. 10^8 sizes (strata), aimed at q(u, v).
// Draws: twisted, two uniforms, far_origin_point, one speed.
Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  const auto p = twisted(rng);
  const double u = rng.uniform(-0.1, 1.1), v = rng.uniform(-0.1, 1.1);
  const V aim = at(p.patch, u, v);
  const V origin = sample::far_origin_point(rng, aim, p.size, index);
  return {sample::towards(rng, origin, aim), single(p.patch)};
}

// grid: corners on the integer lattice (heights -2 .. 2 over the square of side 2) and a
// ray from a lattice point along a lattice direction (components -2 .. 2) towards the
// patch, in a grid frame (sample/grid.hpp, degree 3: the coefficients' triple products).
// The kernels are not exact here (reshetov's square root and quotients round, the
// triangles are not the patch), so no grid claim is stated; the class keeps the exact
// inputs, rays exactly through corners, edges and rule lines. Draws: grid_frame, four
// integers, a lattice point, three integers.
template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  const auto frame = sample::grid_frame<T>(rng, true, 3);
  Patch q;
  q.q00 = {0, 0, double(rng.integer(-2, 2))};
  q.q10 = {2, 0, double(rng.integer(-2, 2))};
  q.q01 = {0, 2, double(rng.integer(-2, 2))};
  q.q11 = {2, 2, double(rng.integer(-2, 2))};
  const V origin = sample::lattice_point(rng, 1) + V{1, 1, 6};
  V d{double(rng.integer(-1, 1)), double(rng.integer(-1, 1)), -double(rng.integer(1, 2))};
  Blueprint bp{{origin, d}, single(q)};
  bp.ray = frame.ray(bp.ray);
  for (V* x :
       {&bp.surface.first.q00, &bp.surface.first.q10, &bp.surface.first.q01, &bp.surface.first.q11})
    *x = frame.point(*x);
  return bp;
}

// shared_boundary: a twisted patch and its neighbour across u = 1 (its q00, q01 the first's
// q10, q11, the same doubles; its far corners continue the first's step q10 - q00, q11 - q01
// with heights moved by a uniform in [-0.5, 0.5] sizes along the first's normal); the ray is
// aimed at the first's q(1 - s 2^-k, v) (k = 1 .. 60; one case in four exactly u = 1, the
// shared edge, rounded), v in [0.1, 0.9], s a sign (the second's side for s < 0). Exact
// stratum (half): two lattice patches sharing the edge x = 4, the ray exactly through a
// quarter-integer point of it, or a quarter-integer point of either patch. Draws: one
// chance (stratum); exact: four integers (heights of the shared edge and far corners: two
// each), lattice shift, axis_symmetry, one integer (v), one integer (which: edge, first,
// second), exact_ray; else twisted, two uniforms, one uniform (v), one chance (on the
// edge), then (if not) two integers and a sign, aimed.
Blueprint shared_boundary(CounterRng& rng) {
  if (rng.chance(0.5)) {
    const double z0 = double(rng.integer(-4, 4)), z1 = double(rng.integer(-4, 4));
    const double z2 = double(rng.integer(-4, 4)), z3 = double(rng.integer(-4, 4));
    const V shift = sample::lattice_point(rng, 8);
    const auto sym = sample::axis_symmetry(rng);
    const auto pt = [&](double x, double y, double z) { return sym(V{x, y, z} + shift); };
    const Patch first{pt(0, 0, 0), pt(4, 0, z0), pt(0, 4, 0), pt(4, 4, z1)};
    const Patch second{first.q10, pt(8, 0, z2), first.q11, pt(8, 4, z3)};
    const double v = double(rng.integer(1, 3)) / 4;
    const auto which = rng.integer(0, 2);
    const V aim =
        which == 0 ? at(first, 1, v) : (which == 1 ? at(first, 0.75, v) : at(second, 0.25, v));
    return {exact_ray(rng, aim), {first, second, true}};
  }
  const auto p = twisted(rng);
  const V n = normal_at(p.patch, 1, 0.5);
  const double s0 = rng.uniform(-0.5, 0.5), s1 = rng.uniform(-0.5, 0.5);
  const Patch second{p.patch.q10, p.patch.q10 + (p.patch.q10 - p.patch.q00) + (s0 * p.size) * n,
                     p.patch.q11, p.patch.q11 + (p.patch.q11 - p.patch.q01) + (s1 * p.size) * n};
  const double v = rng.uniform(0.1, 0.9);
  double u = 1;
  if (!rng.chance(0.25))
    u = 1 - std::ldexp(1.0, -static_cast<int>(rng.integer(1, 60))) * rng.sign();
  const V aim = u <= 1 ? at(p.patch, u, v) : at(second, u - 1, v);
  return {aimed(rng, aim, p.size), {p.patch, second, true}};
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 11> class_generators{{
    {"generic", sample::any_index<generic>},
    {"grazing", sample::any_index<grazing>},
    {"near_boundary", sample::any_index<near_boundary>},
    {"near_corner", sample::any_index<near_corner>},
    {"multiple_roots", sample::any_index<multiple_roots>},
    {"degenerate", sample::any_index<degenerate>},
    {"far_origin", far_origin},
    {"extreme_scale", sample::any_index<sample::uniformly_scaled<BilinearSpec, T, generic>>},
    {"near_overflow", sample::any_index<sample::scaled_near_overflow<BilinearSpec, T, generic>>},
    {"grid", sample::any_index<grid<T>>},
    {"shared_boundary", sample::any_index<shared_boundary>},
}};

}  // namespace

RAYROBUST_PRIMITIVE_GENERATE(BilinearSpec, "bilinear");

}  // namespace rayrobust::verify
