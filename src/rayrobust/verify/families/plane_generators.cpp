// Generators of ray-plane and line-plane cases, built in double and rounded once to the
// scalar (the oracle judges the rounded case). The plane is given by a reference point
// q and a normal n of any length, offset d = n.q rounded. `parallel_plane` draws half
// its cases from an exact stratum (an axis normal, dyadic coordinates, directions with
// an exact 2^-k component along the normal) so that exactly parallel rays, origins
// exactly in the plane and sines far below the scalar's rounding occur exactly, also in
// float.
#include <array>
#include <cmath>
#include <type_traits>

#include "rayrobust/verify/families/plane.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"
#include "rayrobust/verify/strata.hpp"

namespace rayrobust::verify {
namespace {

using sample::V;
using Blueprint = PlaneCase<double>;
using sample::in_cube;
using sample::perpendicular;
using sample::speed;
using sample::unit_vector;

// A unit vector at least 0.1 out of the plane of the unit normal n: the origin placed
// along it is never within a tenth of its distance of the plane (see plane_point).
V off_plane(CounterRng& rng, const V& n) {
  for (int tries = 0; tries < 64; ++tries) {
    const V w = unit_vector(rng);
    if (std::abs(dot(w, n)) >= 0.1) return w;
  }
  return n;
}

struct Placed {
  V q, n, unit_normal;
  double size;
  geom::Plane<double> plane() const { return {n, dot(n, q)}; }
};
Placed random_plane(CounterRng& rng) {
  const double size = std::exp2(rng.uniform(-3, 3));
  const V unit_normal = unit_vector(rng);
  return {(2 * size) * in_cube(rng), std::exp2(rng.uniform(-3, 3)) * unit_normal, unit_normal,
          size};
}

// From `origin`, towards a point near q (either side of the plane, or on it).
Blueprint aimed(CounterRng& rng, const Placed& pl, const V& origin) {
  const V aim = pl.q + pl.size * in_cube(rng);
  return {sample::towards_or_away(rng, origin, aim), pl.plane()};
}

Blueprint generic(CounterRng& rng) {
  const Placed pl = random_plane(rng);
  return aimed(rng, pl, pl.q + (pl.size * rng.uniform(1, 4)) * off_plane(rng, pl.unit_normal));
}

// Exact symmetries (axis permutation and sign flips) of the whole case: x.n is
// preserved, so d is unchanged.
void symmetry(CounterRng& rng, Blueprint& bp) {
  const auto map = sample::axis_symmetry(rng);
  bp.ray = map(bp.ray);
  bp.plane.normal = map(bp.plane.normal);
}

Blueprint parallel_plane(CounterRng& rng) {
  const int k = static_cast<int>(rng.integer(0, 60));
  const double side = rng.sign();  // which way u leans out of the plane
  const double sine = std::ldexp(1.0, -k);
  if (rng.chance(0.5)) {
    // Exact: the plane z = z0 (normal (0, 0, m)), the origin at height h above it, u
    // leaning 2^-k out of it; all short dyadics, so every product is exact in float.
    const double scale = std::ldexp(1.0, static_cast<int>(rng.integer(-4, 4)));
    const auto grid = [&] { return static_cast<double>(rng.integer(-16, 16)) / 4 * scale; };
    const double m = std::ldexp(rng.chance(0.5) ? 1.0 : 3.0, static_cast<int>(rng.integer(-3, 3)));
    const double z0 = grid();
    const double mode = rng.uniform();
    // 10%: exactly parallel; 5% of those, and 5% more, with the origin in the plane.
    const double h = mode < 0.05 || mode > 0.95
                         ? 0.0
                         : rng.sign() * static_cast<double>(rng.integer(1, 16)) / 4 * scale;
    const double lean = mode < 0.1 ? 0.0 : side * sine;
    const V in_plane = rng.chance(0.5) ? V{1, 0, 0} : V{0.75, 0.5, 0};
    Blueprint bp{{{grid(), grid(), z0 + h}, speed(rng) * (in_plane + V{0, 0, lean})},
                 {{0, 0, m}, m * z0}};
    symmetry(rng, bp);
    return bp;
  }
  // General: u at the angle asin(2^-k) to a random plane, the origin 0.5 .. 4 sizes off
  // it, anywhere along it.
  const Placed pl = random_plane(rng);
  const V along = perpendicular(rng, pl.unit_normal);
  const double cosine = std::sqrt((1 - sine) * (1 + sine));
  const V u = cosine * along + (side * sine) * pl.unit_normal;
  const V origin = pl.q + (rng.sign() * pl.size * rng.uniform(0.5, 4)) * pl.unit_normal +
                   (pl.size * rng.uniform(-2, 2)) * perpendicular(rng, pl.unit_normal);
  return {{origin, speed(rng) * u}, pl.plane()};
}

// The origin along off_plane, not any unit_vector (so not sample::far_origin_point): a
// far origin never lies near the plane.
Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  const Placed pl = random_plane(rng);
  const double distance = far_origin_distance(index, pl.size);
  return aimed(rng, pl, pl.q + distance * off_plane(rng, pl.unit_normal));
}

template <fp::Scalar T>
Blueprint extreme_scale(CounterRng& rng) {
  Blueprint bp = generic(rng);
  // Space by 2^e, the direction by 2^eu, the normal by 2^en (d by 2^(e + en)): mostly
  // 2^-60 .. 2^60; one case in ten with space and direction in the scalar's subnormals.
  const auto [subnormal, e] = sample::extreme_exponent<T>(rng);
  const auto draw = [&] { return static_cast<int>(rng.integer(-60, 60)); };
  const int eu = subnormal ? e : draw(), en = subnormal ? 0 : draw();
  bp.ray = {sample::ldexp(bp.ray.origin, e), sample::ldexp(bp.ray.direction, eu)};
  bp.plane = {sample::ldexp(bp.plane.normal, en), std::ldexp(bp.plane.offset, e + en)};
  return bp;
}

// near_overflow: the origin, the direction and the plane's offset scaled by one
// sample::near_overflow_exponent of the origin's largest coordinate, the normal kept: p . n
// and u . n (and d - p . n) at the edge of overflow.
template <fp::Scalar T>
Blueprint near_overflow(CounterRng& rng) {
  Blueprint bp = generic(rng);
  const auto& o = bp.ray.origin;
  const int e = sample::near_overflow_exponent<T>(
      rng, sample::magnitude_exponent(std::max({std::abs(o.x), std::abs(o.y), std::abs(o.z)})));
  bp.ray = sample::ldexp(bp.ray, e);
  bp.plane.offset = std::ldexp(bp.plane.offset, e);
  return bp;
}

// wide_scale: a generic case with the origin and the plane's point scaled by 2^a, the
// direction by 2^b and the normal by 2^c (d by 2^(a + c)), each uniform in +-k (float 20,
// double 200): u . n, p . n, d and t = (d - p . n) / (u . n) stay normal and finite in T
// (generic's own spread: directions 2^+-40 times distances up to 2^5, normals 2^+-3, so
// at |margin| >= 2^-10 |u . n| >= 2^-(40 + 3 + 3 + 10 + 2k) = 2^-96 in float), so the
// kernels' decisions can be claimed there (scaled_decisions); extreme_scale goes past it,
// into the subnormals. Draws: generic's, then three integers.
template <fp::Scalar T>
Blueprint wide_scale(CounterRng& rng) {
  Blueprint bp = generic(rng);
  constexpr int k = std::is_same_v<T, float> ? 20 : 200;
  const auto draw = [&] { return static_cast<int>(rng.integer(-k, k)); };
  const int a = draw(), b = draw(), c = draw();
  bp.ray = {sample::ldexp(bp.ray.origin, a), sample::ldexp(bp.ray.direction, b)};
  bp.plane = {sample::ldexp(bp.plane.normal, c), std::ldexp(bp.plane.offset, a + c)};
  return bp;
}

// grid (sample/grid.hpp): a lattice plane (a small integer normal through a lattice
// point), a lattice origin (in the plane one time in eight) and a small integer direction
// (parallel to the plane where n . u happens to be 0). Exactness: u . n and d - p . n are
// exact small integers, so t = (d - p . n) / (u . n), one division, is the exact t
// correctly rounded, in every kernel (plane.signs divides the same two numbers).
template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  V n = sample::lattice_point(rng, 3);
  if (n.x == 0 && n.y == 0 && n.z == 0) n = {0, 0, 1};
  const V q = sample::lattice_point(rng, 4);
  const V origin = rng.chance(0.125) ? q : sample::lattice_point(rng, 8);
  V d = sample::lattice_point(rng, 3);
  if (d.x == 0 && d.y == 0 && d.z == 0) d = {1, 0, 0};
  const auto frame = sample::grid_frame<T>(rng, true, 2);
  return {frame.ray({origin, d}), {n, dot(n, frame.point(q))}};
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 7> class_generators{{
    {"generic", sample::any_index<generic>},
    {"parallel_plane", sample::any_index<parallel_plane>},
    {"far_origin", far_origin},
    {"extreme_scale", sample::any_index<extreme_scale<T>>},
    {"near_overflow", sample::any_index<near_overflow<T>>},
    {"wide_scale", sample::any_index<wide_scale<T>>},
    {"grid", sample::any_index<grid<T>>},
}};
static_assert(sample::lists_classes(class_generators<double>, plane_classes),
              "the generators table must list the spec's classes, in order");

}  // namespace

template <oracle::PlaneSemantics semantics>
template <fp::Scalar T>
PlaneCase<T> PlaneSpec<semantics>::generate(std::uint64_t seed, std::string_view cls,
                                            std::uint64_t index) {
  return sample::generate_case<PlaneSpec, T>(class_generators<T>, "plane", seed, cls, index);
}

RAYROBUST_GENERATE_INSTANCES(RayPlaneSpec);
RAYROBUST_GENERATE_INSTANCES(LinePlaneSpec);

}  // namespace rayrobust::verify
