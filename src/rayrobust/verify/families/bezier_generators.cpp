// Generators of ray-Bezier patch cases. A patch is a 4 x 4 control grid (i, j, z_ij) of
// unit spacing (bicubic; in the class `degrees` an (m + 1) x (n + 1) grid over the same
// extent), z drawn per class, in a random frame, scaled by 2^s (s = -3 .. 3) and moved
// to a random centre; rays are aimed at q(u*, v*) of it (kernels::bezier_detail::evaluate,
// in double, so the aim is rounded: the oracle says where the ray goes). Draws are
// documented per function, in order (sample.hpp's contract).
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "rayrobust/kernels/bezier.hpp"
#include "rayrobust/verify/families/bezier.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::V;
using Blueprint = BezierCase<double>;
using Patch = geom::BezierPatch<double>;

// A patch of heights z_ij (the grid (i, j) in the frame's first two axes, z along the
// third), its size (the grid's extent) and a point, normal and tangent at (u, v).
struct Placed {
  Patch patch;
  double size;
};
// Of degree m x n, the grid's points (3 i / m - 1.5, 3 j / n - 1.5, z_ij) (for a bicubic
// patch (i - 1.5, j - 1.5, z_ij)). Draws: random_frame, one integer (scale), in_cube
// (centre), then (m + 1)(n + 1) heights by `height`.
template <class Height>
Placed place(CounterRng& rng, Height&& height, int m = 3, int n = 3) {
  const auto frame = sample::random_frame(rng);
  const double scale = std::ldexp(1.0, static_cast<int>(rng.integer(-3, 3)));
  const V centre = 4.0 * sample::in_cube(rng);
  Placed p{{}, 3 * scale};
  p.patch.degree_u = m, p.patch.degree_v = n;
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= n; ++j) {
      const double z = height(i, j);
      const double x = 3.0 * i / m - 1.5, y = 3.0 * j / n - 1.5;  // exact: i - 1.5 at m = 3
      p.patch.point(i, j) = centre + scale * sample::in_frame(frame, x, y, z);
    }
  return p;
}
// Wavy heights uniform in [-1, 1]. Draws: one uniform per point.
Placed wavy(CounterRng& rng) {
  return place(rng, [&](int, int) { return rng.uniform(-1, 1); });
}
BezierSurface<double> single(const Patch& b) { return {b, {}, false}; }
kernels::bezier_detail::Evaluation<double> at(const Patch& b, double u, double v) {
  return kernels::bezier_detail::evaluate(b, u, v);
}
// A ray from 3 .. 6 sizes away towards `aim`, from a unit_vector side. Draws: one uniform,
// one unit_vector, one speed.
geom::Ray<double> aimed(CounterRng& rng, const V& aim, double size) {
  const double distance = size * rng.uniform(3, 6);
  const V origin = aim + distance * sample::unit_vector(rng);
  return sample::towards(rng, origin, aim);
}

// generic: a wavy patch, aimed at q(u, v), (u, v) uniform in [-0.1, 1.1]^2 (a tenth of
// the rays beside the square). Draws: wavy, two uniforms, aimed.
Blueprint generic(CounterRng& rng) {
  const auto p = wavy(rng);
  const double u = rng.uniform(-0.1, 1.1), v = rng.uniform(-0.1, 1.1);
  return {aimed(rng, at(p.patch, u, v).q, p.size), single(p.patch)};
}

// grazing: along the tangent plane at q(u, v), (u, v) in [0.05, 0.95]^2, tilted towards
// the normal by 2^-k (k = 0 .. 60, a knife-edge offset), from either side, so the ray
// passes the silhouette near q, or touches it. Draws: wavy, two uniforms, a perpendicular,
// a knife_edge_offset, a sign, one uniform, one speed.
Blueprint grazing(CounterRng& rng) {
  const auto p = wavy(rng);
  const double u = rng.uniform(0.05, 0.95), v = rng.uniform(0.05, 0.95);
  const auto e = at(p.patch, u, v);
  V n = cross(e.qu, e.qv);
  n = (1 / std::sqrt(dot(n, n))) * n;
  const V tangent = sample::perpendicular(rng, n);
  const double tilt = sample::knife_edge_offset(rng) * rng.sign();
  const V d = tangent + tilt * n;
  const V origin = e.q - (p.size * rng.uniform(2, 5)) * d;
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
// [0.05, 0.95]. Draws: wavy, one chance (which), near_end, one uniform, aimed.
Blueprint near_boundary(CounterRng& rng) {
  const auto p = wavy(rng);
  const bool along_u = rng.chance(0.5);
  const double a = near_end(rng), b = rng.uniform(0.05, 0.95);
  return {aimed(rng, at(p.patch, along_u ? a : b, along_u ? b : a).q, p.size), single(p.patch)};
}
// near_corner: both at an end. Draws: wavy, two near_ends, aimed.
Blueprint near_corner(CounterRng& rng) {
  const auto p = wavy(rng);
  const double a = near_end(rng), b = near_end(rng);
  return {aimed(rng, at(p.patch, a, b).q, p.size), single(p.patch)};
}

// multiple_roots: heights folded along u (z_i = A (1, -1, 1, -1) times 1 + a uniform in
// [0, 0.2] per point, A in [1, 3]): an S across the patch; the ray runs from beyond u = 0
// along u at a height between the folds, tilted by up to 0.3, so it crosses the S 1 to 3
// times (and the nearest must be found). Draws: place (with A first, then a uniform per
// point), two uniforms (v, height), one uniform (tilt), one speed.
Blueprint multiple_roots(CounterRng& rng) {
  const double amplitude = rng.uniform(1, 3);
  const auto p = place(rng, [&](int i, int) {
    return amplitude * (i % 2 == 0 ? 1 : -1) * (1 + rng.uniform(0, 0.2));
  });
  const double v = rng.uniform(0.1, 0.9), height = rng.uniform(-0.3, 0.3);
  const auto start = at(p.patch, 0, v), end = at(p.patch, 1, v);
  const V across = end.q - start.q;
  V n = cross(start.qu, start.qv);
  n = (1 / std::sqrt(dot(n, n))) * n;
  const double tilt = rng.uniform(-0.3, 0.3);
  const V origin = start.q - 0.5 * across + (height * p.size) * n;
  const V d = across + (tilt * p.size) * n;
  return {{origin, sample::speed(rng) * d}, single(p.patch)};
}

// degenerate: a collapsed edge (the row u = 0 all one point, as a triangular patch), with
// a generic ray aimed near it (half the cases), or a planar patch (heights 0) with a ray in
// its plane (a quarter) or at 2^-k to it (a quarter). Draws: one uniform (mode), wavy or
// place, then the mode's: two uniforms and aimed; a perpendicular and a speed (and, for
// the tilted rays, a knife_edge_offset).
Blueprint degenerate(CounterRng& rng) {
  const double mode = rng.uniform();
  if (mode < 0.5) {
    auto p = wavy(rng);
    for (int j = 1; j < 4; ++j) p.patch.point(0, j) = p.patch.point(0, 0);
    const double u = rng.uniform(0, 0.2), v = rng.uniform(0, 1);
    return {aimed(rng, at(p.patch, u, v).q, p.size), single(p.patch)};
  }
  const auto p = place(rng, [](int, int) { return 0.0; });
  const auto e = at(p.patch, 0.5, 0.5);
  V n = cross(e.qu, e.qv);
  n = (1 / std::sqrt(dot(n, n))) * n;
  const V in_plane = sample::perpendicular(rng, n);
  V d = in_plane;
  if (mode >= 0.75) d = in_plane + sample::knife_edge_offset(rng) * n;
  const V origin = e.q - (2 * p.size) * d;
  return {{origin, sample::speed(rng) * d}, single(p.patch)};
}

// far_origin: a wavy patch seen from 10^1 .. 10^8 sizes (strata), aimed at q(u, v).
// Draws: wavy, two uniforms, far_origin_point, one speed.
Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  const auto p = wavy(rng);
  const double u = rng.uniform(-0.1, 1.1), v = rng.uniform(-0.1, 1.1);
  const V aim = at(p.patch, u, v).q;
  const V origin = sample::far_origin_point(rng, aim, p.size, index);
  return {sample::towards(rng, origin, aim), single(p.patch)};
}

// grid: control points on the integer lattice (heights -2 .. 2 on the unit grid) and a
// ray from a lattice point along a lattice direction (components -2 .. 2) towards the
// patch, in a grid frame (sample/grid.hpp, degree 3: q's weights times the points). The
// kernels are not exact here (Newton's iterates and the Bernstein weights at 1/6, 5/6
// round), so no grid claim is stated; the class keeps the family's cases that every
// family has: exact inputs, rays exactly through control points and boundary curves.
// Draws: grid_frame, 16 integers, a lattice point, three integers.
template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  const auto frame = sample::grid_frame<T>(rng, true, 3);
  Patch b;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) b.point(i, j) = {double(i), double(j), double(rng.integer(-2, 2))};
  const V origin = sample::lattice_point(rng, 1) + V{1.5, 1.5, 6};
  V d{double(rng.integer(-1, 1)), double(rng.integer(-1, 1)), -double(rng.integer(1, 2))};
  Blueprint bp{{origin, d}, single(b)};
  bp.ray = frame.ray(bp.ray);
  for (auto& x : bp.surface.first.used()) x = frame.point(x);
  return bp;
}

// shared_boundary: a wavy patch and its neighbour across u = 1: the neighbour's row i = 0
// is the first's row i = 3 (the same doubles, so the same floats), its rows i = 1 .. 3
// continue the first's last step P_3j - P_2j with heights moved by a uniform in
// [-0.5, 0.5]; the ray is aimed at the first's q(1 - s 2^-k, v) (k = 1 .. 60, one case in
// four k = infinity: at the shared curve itself, rounded), v in [0.1, 0.9], s a sign (the
// second's side for s < 0). Draws: wavy, 12 uniforms (the neighbour's heights), one
// uniform (v), one chance (on the curve), then (if not) two integers and a sign, aimed.
Blueprint shared_boundary(CounterRng& rng) {
  const auto p = wavy(rng);
  Patch second;
  for (int j = 0; j < 4; ++j) second.point(0, j) = p.patch.point(3, j);
  const V up =
      cross(p.patch.point(3, 3) - p.patch.point(3, 0), p.patch.point(3, 0) - p.patch.point(2, 0));
  const V lift = (1 / std::sqrt(dot(up, up))) * up;
  for (int i = 1; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const V step = p.patch.point(3, j) - p.patch.point(2, j);
      second.point(i, j) =
          p.patch.point(3, j) + double(i) * step + (0.5 * p.size / 3 * rng.uniform(-1, 1)) * lift;
    }
  const double v = rng.uniform(0.1, 0.9);
  double u = 1;
  if (!rng.chance(0.25))
    u = 1 - std::ldexp(1.0, -static_cast<int>(rng.integer(1, 60))) * rng.sign();
  // Beyond u = 1 the first patch's surface is not the second's: aim at the second there.
  const V aim = u <= 1 ? at(p.patch, u, v).q : at(second, u - 1, v).q;
  return {aimed(rng, aim, p.size), {p.patch, second, true}};
}

// degrees: a wavy patch of degree m x n, m and n uniform in 1 .. 7 (each direction a line,
// a parabola, .. up to degree 7; one case in 49 bicubic), aimed as in generic. Draws: two
// integers, place with wavy heights, two uniforms, aimed.
Blueprint degrees(CounterRng& rng) {
  const int m = static_cast<int>(rng.integer(1, Patch::max_degree));
  const int n = static_cast<int>(rng.integer(1, Patch::max_degree));
  const auto p = place(
      rng, [&](int, int) { return rng.uniform(-1, 1); }, m, n);
  const double u = rng.uniform(-0.1, 1.1), v = rng.uniform(-0.1, 1.1);
  return {aimed(rng, at(p.patch, u, v).q, p.size), single(p.patch)};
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
    {"extreme_scale", sample::any_index<sample::uniformly_scaled<BezierSpec, T, generic>>},
    {"grid", sample::any_index<grid<T>>},
    {"shared_boundary", sample::any_index<shared_boundary>},
    {"degrees", sample::any_index<degrees>},
}};

}  // namespace

RAYROBUST_PRIMITIVE_GENERATE(BezierSpec, "bezier");

}  // namespace rayrobust::verify
