// Generators of ray-convex polyhedron cases, built in double and rounded once to the
// scalar (the oracle judges the rounded case). near_edge, near_vertex, parallel_plane
// and inside_origin use an exact stratum: lattice polyhedra (boxes, octahedral faces,
// random integer half-spaces) built around a dyadic point q that lies exactly on one,
// two or three chosen planes (a face, an edge, a vertex) and strictly inside the
// others, with integer directions, so exact grazes, exactly parallel rays and origins
// exactly on a face occur (also after rounding to float), and offsets of 2^-60 .. 2^0
// from them.
#include <algorithm>
#include <array>
#include <cmath>

#include "rayrobust/verify/adversarial.hpp"
#include "rayrobust/verify/families/convex.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::V;
using Blueprint = ConvexCase<double>;
using sample::in_cube;
using sample::speed;
using sample::unit_vector;

bool is_zero(const V& v) { return v.x == 0 && v.y == 0 && v.z == 0; }

void add_face(Blueprint& bp, const V& n, double d) {
  if (bp.poly.count >= bp.poly.normal.size()) return;
  bp.poly.normal[bp.poly.count] = n;
  bp.poly.offset[bp.poly.count] = d;
  ++bp.poly.count;
}

// Face order matters to incremental kernels (convex.wrong.seed_printed): shuffle it.
void shuffle_faces(CounterRng& rng, Blueprint& bp) {
  for (std::size_t i = bp.poly.count; i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.integer(0, static_cast<std::int64_t>(i) - 1));
    std::swap(bp.poly.normal[i - 1], bp.poly.normal[j]);
    std::swap(bp.poly.offset[i - 1], bp.poly.offset[j]);
  }
}

// A random polyhedron of 4..16 faces containing the ball of radius size / 2 about c
// (unbounded when its normals do not surround c).
void random_poly(CounterRng& rng, Blueprint& bp, const V& c, double size) {
  const auto k = rng.integer(4, 16);
  for (std::int64_t i = 0; i < k; ++i) {
    const V n = std::exp2(rng.uniform(-2, 2)) * unit_vector(rng);
    add_face(bp, n, dot(n, c) + size * std::sqrt(dot(n, n)) * rng.uniform(0.5, 1));
  }
}

Blueprint generic(CounterRng& rng) {
  Blueprint bp;
  const double size = std::exp2(rng.uniform(-3, 3));
  const V c = (2 * size) * in_cube(rng);
  random_poly(rng, bp, c, size);
  const V origin = c + (size * rng.uniform(2, 6)) * unit_vector(rng);
  const V aim = c + (1.3 * size) * in_cube(rng);
  bp.ray = sample::towards_or_away(rng, origin, aim);
  return bp;
}

// A lattice polyhedron whose planes 0..tight-1 pass exactly through the dyadic point q
// (returned) and whose other planes hold q strictly inside: q is on a face (tight 1), an
// edge (2) or a vertex (3). Modes: a box, octahedral normals (+-1, +-1, +-1), random
// integer normals. The tight normals are bp.poly.normal[0 .. tight-1] until shuffled.
V lattice_poly(CounterRng& rng, Blueprint& bp, int tight) {
  const V q{short_dyadic(rng, 6, -3), short_dyadic(rng, 6, -3), short_dyadic(rng, 6, -3)};
  const auto slack = [&] { return std::ldexp(static_cast<double>(rng.integer(1, 16)), -2); };
  const auto add_through_q = [&](const V& n) { add_face(bp, n, dot(n, q)); };
  const auto add_beside_q = [&](const V& n) { add_face(bp, n, dot(n, q) + slack()); };
  const auto mode = rng.integer(0, 2);
  if (mode == 0) {  // box: the tight faces on distinct axes, then the other four or five
    std::array<int, 3> axes{0, 1, 2};
    for (int i = 2; i > 0; --i)
      std::swap(axes[static_cast<std::size_t>(i)],
                axes[static_cast<std::size_t>(rng.integer(0, i))]);
    std::array<double, 3> sign{rng.sign(), rng.sign(), rng.sign()};
    for (int i = 0; i < tight; ++i) {
      V n{};
      n[static_cast<std::size_t>(axes[static_cast<std::size_t>(i)])] =
          sign[static_cast<std::size_t>(i)];
      add_through_q(n);
    }
    for (int i = 0; i < 3; ++i) {
      V n{};
      n[static_cast<std::size_t>(axes[static_cast<std::size_t>(i)])] =
          sign[static_cast<std::size_t>(i)];
      if (i >= tight) add_beside_q(n);
      add_beside_q(-n);
    }
    return q;
  }
  std::array<V, 3> t{};
  for (int tries = 0;; ++tries) {
    for (int i = 0; i < tight; ++i) {
      t[static_cast<std::size_t>(i)] =
          mode == 1 ? V{rng.sign(), rng.sign(), rng.sign()} : sample::lattice_point(rng, 3);
    }
    bool ok = !is_zero(t[0]);
    if (tight >= 2) ok = ok && !is_zero(cross(t[0], t[1]));
    if (tight >= 3) ok = ok && dot(t[2], cross(t[0], t[1])) != 0;
    if (ok || tries > 100) break;
  }
  for (int i = 0; i < tight; ++i) add_through_q(t[static_cast<std::size_t>(i)]);
  if (mode == 1) {
    for (double x : {-1.0, 1.0})
      for (double y : {-1.0, 1.0})
        for (double z : {-1.0, 1.0}) {
          const V n{x, y, z};
          bool is_tight = false;
          for (int i = 0; i < tight; ++i)
            is_tight = is_tight || n == t[static_cast<std::size_t>(i)];
          if (!is_tight) add_beside_q(n);
        }
  } else {
    const auto extra = rng.integer(5, 12);
    for (std::int64_t i = 0; i < extra; ++i) {
      const V n = sample::lattice_point(rng, 3);
      if (!is_zero(n)) add_beside_q(n);
    }
  }
  return q;
}

// An integer direction whose line touches the cone of the tight planes at q only:
// some tight face is entered and another left at q (min n_i.u < 0 < max n_i.u).
V grazing_direction(CounterRng& rng, const std::array<V, 3>& n, int tight) {
  V u{1, 0, 0};
  for (int tries = 0; tries < 200; ++tries) {
    u = sample::lattice_point(rng, 4);
    double lo = 0, hi = 0;
    bool zero = false;
    for (int i = 0; i < tight; ++i) {
      const double s = dot(u, n[static_cast<std::size_t>(i)]);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
      zero = zero || s == 0;
    }
    if (lo < 0 && hi > 0 && !zero) break;
  }
  return u;
}

// near_edge (tight 2) and near_vertex (tight 3): the grazing line through q, exactly
// (one case in eight) or moved by 2^-k (k in 0..60) in a random direction. The origin is
// 1 to 8 steps back along it, or (one case in four) 2^-40 .. 2^0 of one: just off the
// surface, outside a face it enters at q and within the reach of the faces there, where an
// edge tolerance's band decides (tolerance_contained).
Blueprint near_feature(CounterRng& rng, int tight) {
  Blueprint bp;
  const V q = lattice_poly(rng, bp, tight);
  const std::array<V, 3> n{bp.poly.normal[0], bp.poly.normal[1], bp.poly.normal[2]};
  const V u = grazing_direction(rng, n, tight);
  const bool near = rng.chance(0.25);
  const double distance =
      std::ldexp(1.0, static_cast<int>(near ? -rng.integer(0, 40) : rng.integer(0, 3)));
  V origin = q - distance * u;
  if (!rng.chance(0.125))
    origin = origin + std::ldexp(1.0, -static_cast<int>(rng.integer(0, 60))) * unit_vector(rng);
  bp.ray = {origin, speed(rng) * u};
  shuffle_faces(rng, bp);
  return bp;
}

Blueprint near_edge(CounterRng& rng) { return near_feature(rng, 2); }
Blueprint near_vertex(CounterRng& rng) { return near_feature(rng, 3); }

// A ray along the plane of face 0 through q: exactly in it, exactly parallel off it
// (the origin moved by 2^-m along the normal, either side), or tilted by 2^-k.
Blueprint parallel_plane(CounterRng& rng) {
  Blueprint bp;
  const V q = lattice_poly(rng, bp, 1);
  const V n = bp.poly.normal[0];
  V w{};
  for (int tries = 0; tries < 64 && is_zero(w); ++tries)
    w = cross(n, sample::lattice_point(rng, 3));
  if (is_zero(w)) w = cross(n, V{n.y + 1, n.z - 1, n.x + 2});
  const double distance = std::ldexp(1.0, static_cast<int>(rng.integer(0, 3)));
  V origin = q - distance * w;
  if (!rng.chance(0.3))
    origin = origin + (rng.sign() * std::ldexp(1.0, -static_cast<int>(rng.integer(0, 60)))) * n;
  V u = w;
  if (rng.chance(0.5))
    u = u + (rng.sign() * std::ldexp(1.0, -static_cast<int>(rng.integer(0, 60)))) * n;
  bp.ray = {origin, speed(rng) * u};
  shuffle_faces(rng, bp);
  return bp;
}

Blueprint inside_origin(CounterRng& rng) {
  const double mode = rng.uniform();
  if (mode < 0.4) {  // anywhere in the inscribed ball of a random polyhedron
    Blueprint bp;
    const double size = std::exp2(rng.uniform(-3, 3));
    const V c = (2 * size) * in_cube(rng);
    random_poly(rng, bp, c, size);
    bp.ray = {c + (0.5 * size * rng.uniform()) * unit_vector(rng), speed(rng) * unit_vector(rng)};
    return bp;
  }
  // 2^-m inside face 0 of a lattice polyhedron, or exactly on it.
  Blueprint bp;
  const V q = lattice_poly(rng, bp, 1);
  const V n = bp.poly.normal[0];
  const V origin = mode < 0.85 ? q - std::ldexp(1.0, -static_cast<int>(rng.integer(0, 60))) * n : q;
  bp.ray = {origin, speed(rng) * unit_vector(rng)};
  shuffle_faces(rng, bp);
  return bp;
}

Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  Blueprint bp;
  const double size = std::exp2(rng.uniform(-3, 3));
  const V c = (2 * size) * in_cube(rng);
  random_poly(rng, bp, c, size);
  const V origin = sample::far_origin_point(rng, c, size, index);
  const V aim = c + (1.2 * size) * in_cube(rng);
  bp.ray = sample::towards(rng, origin, aim);
  return bp;
}

// Positions (origin, offsets through them) scaled by 2^e, directions by 2^e, normals by
// 2^m: t is unchanged, so only the arithmetic's range is tested.
void scale_case(Blueprint& bp, int e, int m) {
  bp.ray = sample::ldexp(bp.ray, e);
  for (std::size_t i = 0; i < bp.poly.count; ++i) {
    bp.poly.normal[i] = sample::ldexp(bp.poly.normal[i], m);
    bp.poly.offset[i] = std::ldexp(bp.poly.offset[i], e + m);
  }
}
template <fp::Scalar T>
Blueprint extreme_scale(CounterRng& rng) {
  Blueprint bp = generic(rng);
  const auto [subnormal, e] = sample::extreme_exponent<T>(rng);
  scale_case(bp, e, subnormal ? 0 : static_cast<int>(rng.integer(-20, 20)));
  return bp;
}

// near_overflow: positions and directions scaled by one sample::near_overflow_exponent of
// the largest position (the origin, and the offsets, positions times normals of a few
// units), normals kept: p . n, u . n and d - p . n at the edge of overflow.
template <fp::Scalar T>
Blueprint near_overflow(CounterRng& rng) {
  Blueprint bp = generic(rng);
  double largest =
      std::max({std::abs(bp.ray.origin.x), std::abs(bp.ray.origin.y), std::abs(bp.ray.origin.z)});
  for (std::size_t i = 0; i < bp.poly.count; ++i)
    largest = std::max(largest, std::abs(bp.poly.offset[i]));
  scale_case(bp, sample::near_overflow_exponent<T>(rng, sample::magnitude_exponent(largest)), 0);
  return bp;
}

// grid (sample/grid.hpp): a lattice polyhedron (4 to 12 faces with small integer normals,
// each plane through a lattice point at 1 to 4 steps from a lattice centre, which is
// inside), a lattice origin and a ray aimed at a lattice point of one face's plane (a
// point of the surface, an edge or a vertex when it lies on others too; a third of them
// sought on two faces' planes), or lying in one
// face's plane, or along a small integer direction (parallel to faces where a normal is
// orthogonal to it). Exactness:
// every face parameter (d - p . n) / (u . n) is one division of exact small integers, so
// the exact parameter correctly rounded; rounding is monotonic and two distinct such
// quotients never round together, so the kernel's comparisons are the exact ones and its
// t the exact t correctly rounded.
template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  const V centre = sample::lattice_point(rng, 2);
  Blueprint bp;
  bp.poly.count = std::size_t(rng.integer(4, 12));
  for (std::size_t i = 0; i < bp.poly.count; ++i) {
    V n = sample::lattice_point(rng, 2);
    if (n.x == 0 && n.y == 0 && n.z == 0) n = {0, 0, 1};
    bp.poly.normal[i] = n;
    bp.poly.offset[i] = dot(n, centre) + double(rng.integer(1, 4));
  }
  V origin = sample::lattice_point(rng, 8);
  V d = sample::lattice_point(rng, 2);
  // A lattice point of face k's plane x . n_k = d_k near the centre, found among its
  // lattice neighbours (the centre where none is found).
  const auto in_plane = [&](std::size_t k, int reach) {
    for (int tries = 0; tries < 64; ++tries) {
      const V x = centre + sample::lattice_point(rng, reach);
      if (dot(bp.poly.normal[k], x) == bp.poly.offset[k]) return x;
    }
    return centre;
  };
  // A lattice point of the planes of faces k and l near the centre (one of face k's plane
  // where none is found): where it is on the surface, an edge (or a vertex), where a ray
  // enters or leaves through two faces at once, whose tie the kernels break by the lowest
  // index (grid_values).
  const auto in_planes = [&](std::size_t k, std::size_t l) {
    for (int tries = 0; tries < 512; ++tries) {
      const V x = centre + sample::lattice_point(rng, 4);
      if (dot(bp.poly.normal[k], x) == bp.poly.offset[k] &&
          dot(bp.poly.normal[l], x) == bp.poly.offset[l])
        return x;
    }
    return in_plane(k, 3);
  };
  const auto any_face = [&] {
    return std::size_t(rng.integer(0, std::int64_t(bp.poly.count) - 1));
  };
  if (rng.chance(0.75)) {  // aimed at a point of face k's plane (its centre if none is found)
    const auto k = any_face();
    if (rng.chance(1.0 / 3)) {  // ... and of face l's
      const auto l = any_face();
      d = in_planes(k, l) - origin;
    } else {
      d = in_plane(k, 3) - origin;
    }
  } else if (rng.chance(0.5)) {
    // A ray lying in face k's plane: from a lattice point of it, along a lattice direction
    // orthogonal to n_k (grid_boundaries: inclusive kernels enter where the line enters).
    const auto k = any_face();
    origin = in_plane(k, 6);
    d = cross(bp.poly.normal[k], sample::lattice_point(rng, 1));
  }
  if (d.x == 0 && d.y == 0 && d.z == 0) d = {1, 0, 0};
  const auto frame = sample::grid_frame<T>(rng, true, 2);
  const V k = frame.translation;
  bp.ray = frame.ray({origin, d});
  for (std::size_t i = 0; i < bp.poly.count; ++i)
    bp.poly.offset[i] =
        std::ldexp(bp.poly.offset[i] + dot(bp.poly.normal[i], k), frame.position_exponent);
  return bp;
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 9> class_generators{{
    {"generic", sample::any_index<generic>},
    {"parallel_plane", sample::any_index<parallel_plane>},
    {"near_edge", sample::any_index<near_edge>},
    {"near_vertex", sample::any_index<near_vertex>},
    {"inside_origin", sample::any_index<inside_origin>},
    {"far_origin", far_origin},
    {"extreme_scale", sample::any_index<extreme_scale<T>>},
    {"near_overflow", sample::any_index<near_overflow<T>>},
    {"grid", sample::any_index<grid<T>>},
}};

}  // namespace

RAYROBUST_PRIMITIVE_GENERATE(ConvexSpec, "convex");

}  // namespace rayrobust::verify
