// Generators of ray-k-DOP cases, built in double and rounded once to the scalar. A k-DOP
// (k = 14, 18 or 26, uniformly) is the tight one of a point cloud: lo_j and hi_j the least
// and greatest n_j . p over the points, rounded outwards to T, so the k-DOP holds the cloud.
// The exact strata (face_plane, edge_corner, diagonal_edge, and a part of inside_origin)
// are exact in T: the origin has full-width coordinates at spread exponents, so that the
// kernels' sums n_j . p (two or three terms on a diagonal) round, while the slab offsets
// through the points the rays meet are the exact sums, kept only when T represents them
// (drawn again until it does), and the rays' directions are short integers.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/verify/families/kdop.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::in_cube;
using sample::speed;
using sample::unit_vector;
using sample::V;
using Blueprint = KdopCase<double>;
using Dop = geom::Kdop<double>;

double p2(int k) { return std::ldexp(1.0, k); }

int random_k(CounterRng& rng) {
  static constexpr int ks[3] = {14, 18, 26};
  return ks[rng.integer(0, 2)];
}
V normal(int k, std::size_t j) { return geom::kdop_normal<double>(k, j); }

// x rounded to T downwards (upwards): the k-DOP then holds its cloud in T too.
template <fp::Scalar T>
double down(double x) {
  T y = static_cast<T>(x);
  if (double(y) > x) y = fp::next_down(y);
  return double(y);
}
template <fp::Scalar T>
double up(double x) {
  T y = static_cast<T>(x);
  if (double(y) < x) y = fp::next_up(y);
  return double(y);
}

// n . p for an integer normal n, with its rounding in double taken outwards: the exact
// sum (Shewchuk's expansion) is the rounded one when the tail is zero, else within one ULP
// of it.
struct Bracket {
  double lo, hi;
};
Bracket dot_bracket(const V& n, const V& p) {
  const auto e = fp::exact_sum<double, 3>({n.x * p.x, n.y * p.y, n.z * p.z});
  if (e[0] == 0 && e[1] == 0) return {e[2], e[2]};
  return {fp::next_down(e[2]), fp::next_up(e[2])};
}

// The tight k-DOP of `points`, offsets rounded outwards to T: it holds every point, and
// passes exactly through those whose sums T represents.
template <fp::Scalar T>
Dop tight(int k, const std::vector<V>& points) {
  Dop d;
  d.k = k;
  for (std::size_t j = 0; j < geom::kdop_slab_count(k); ++j) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const V& p : points) {
      const Bracket b = dot_bracket(normal(k, j), p);
      lo = std::min(lo, b.lo);
      hi = std::max(hi, b.hi);
    }
    d.lo[j] = down<T>(lo);
    d.hi[j] = up<T>(hi);
  }
  return d;
}

struct Cloud {
  std::vector<V> points;
  V centre;
  double size;
};
// 4 .. 12 points in a ball of radius `size`, stretched along the axes by up to 4.
Cloud random_cloud(CounterRng& rng) {
  Cloud c;
  c.size = std::exp2(rng.uniform(-3, 3));
  c.centre = (2 * c.size) * in_cube(rng);
  const V stretch{rng.uniform(0.25, 1), rng.uniform(0.25, 1), rng.uniform(0.25, 1)};
  const auto n = rng.integer(4, 12);
  for (std::int64_t i = 0; i < n; ++i) {
    const V u = unit_vector(rng);
    const double r = c.size * rng.uniform(0.3, 1);
    c.points.push_back(c.centre + r * V{stretch.x * u.x, stretch.y * u.y, stretch.z * u.z});
  }
  return c;
}
V aim_in(CounterRng& rng, const Cloud& c) { return c.centre + (1.2 * c.size) * in_cube(rng); }

template <fp::Scalar T>
Blueprint generic(CounterRng& rng) {
  const int k = random_k(rng);
  const Cloud c = random_cloud(rng);
  const V origin = c.centre + (c.size * rng.uniform(2, 6)) * unit_vector(rng);
  return {sample::towards_or_away(rng, origin, aim_in(rng, c)), tight<T>(k, c.points)};
}

template <fp::Scalar T>
Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  const int k = random_k(rng);
  const Cloud c = random_cloud(rng);
  const V origin = sample::far_origin_point(rng, c.centre, c.size, index);
  return {sample::towards(rng, origin, aim_in(rng, c)), tight<T>(k, c.points)};
}

// The cloud and the ray moved 2^10 .. 2^40 sizes from the coordinate origin: the sums
// n_j . p round relative to |p|, not to the k-DOP's size.
template <fp::Scalar T>
Blueprint far_box(CounterRng& rng) {
  const int k = random_k(rng);
  Cloud c = random_cloud(rng);
  const V shift = (c.size * p2(static_cast<int>(rng.integer(10, 40)))) * unit_vector(rng);
  for (V& p : c.points) p = p + shift;
  c.centre = c.centre + shift;
  const V origin = c.centre + (c.size * rng.uniform(2, 6)) * unit_vector(rng);
  return {sample::towards_or_away(rng, origin, aim_in(rng, c)), tight<T>(k, c.points)};
}

// The slab j of the k-DOP for which `p` is the cloud's greatest n_j . p, for a random j.
std::size_t random_slab(CounterRng& rng, int k, bool diagonal) {
  const auto count = static_cast<std::int64_t>(geom::kdop_slab_count(k));
  return static_cast<std::size_t>(rng.integer(diagonal ? 3 : 0, count - 1));
}
const V& extreme(const Cloud& c, const V& n) {
  return *std::max_element(c.points.begin(), c.points.end(),
                           [&](const V& a, const V& b) { return dot(n, a) < dot(n, b); });
}

// Nearly parallel to a diagonal face (n_j . u = +-2^-k' |n_j| of an in-plane unit
// direction), 2^-k sizes above or below its plane, over its extreme point.
template <fp::Scalar T>
Blueprint parallel_plane(CounterRng& rng) {
  const int k = random_k(rng);
  const Cloud c = random_cloud(rng);
  const std::size_t j = random_slab(rng, k, true);
  const V n = normal(k, j), nh = (1 / std::sqrt(dot(n, n))) * n;
  V over = extreme(c, n);
  if (rng.uniform() >= 0.3)
    over = over + (rng.sign() * c.size * p2(-static_cast<int>(rng.integer(0, 60)))) * nh;
  V d = sample::perpendicular(rng, nh);
  if (!rng.chance(0.3)) d = d + (rng.sign() * p2(-static_cast<int>(rng.integer(0, 60)))) * nh;
  d = speed(rng) * d;
  const V origin = over - (c.size * rng.uniform(2, 6) / std::sqrt(dot(d, d))) * d;
  return {{origin, d}, tight<T>(k, c.points)};
}

// A cloud of lattice points (coordinates in [-4, 4], times 2^e): every sum n_j . p exact.
Cloud lattice_cloud(CounterRng& rng, int e) {
  Cloud c;
  c.size = p2(e + 2);
  const auto n = rng.integer(4, 10);
  for (std::int64_t i = 0; i < n; ++i)
    c.points.push_back(sample::ldexp(sample::lattice_point(rng, 4), e));
  c.centre = {};
  for (const V& p : c.points) c.centre = c.centre + (1.0 / double(n)) * p;
  return c;
}

template <fp::Scalar T>
Blueprint inside_origin(CounterRng& rng) {
  const int k = random_k(rng);
  const double mode = rng.uniform();
  if (mode < 0.15) {  // exactly on the surface: a lattice cloud's extreme point
    const Cloud c = lattice_cloud(rng, static_cast<int>(rng.integer(-4, 4)));
    const V on = extreme(c, normal(k, random_slab(rng, k, false)));
    return {{on, speed(rng) * unit_vector(rng)}, tight<T>(k, c.points)};
  }
  const Cloud c = random_cloud(rng);
  const auto a = static_cast<std::size_t>(rng.integer(0, std::int64_t(c.points.size()) - 1));
  const auto b = static_cast<std::size_t>(rng.integer(0, std::int64_t(c.points.size()) - 1));
  V origin = 0.5 * (c.points[a] + c.points[b]);
  if (mode < 0.6) {  // near a face from inside
    const V n = normal(k, random_slab(rng, k, false));
    origin = extreme(c, n) -
             (c.size * p2(-static_cast<int>(rng.integer(1, 60))) / std::sqrt(dot(n, n))) * n;
  }
  return {{origin, speed(rng) * unit_vector(rng)}, tight<T>(k, c.points)};
}

// flat_box: a cloud in one slab's plane (n_j . p equal for every point: lo_j == hi_j),
// a lattice one so that the plane is exact; rays aimed at it.
template <fp::Scalar T>
Blueprint flat_box(CounterRng& rng) {
  const int k = random_k(rng);
  const int e = static_cast<int>(rng.integer(-4, 4));
  Cloud c = lattice_cloud(rng, e);
  const std::size_t j = random_slab(rng, k, false);
  const V n = normal(k, j);
  const double level = dot(n, c.points[0]);
  for (V& p : c.points) {  // moved along the axis of n's first nonzero component
    const std::size_t a = n.x != 0 ? 0 : (n.y != 0 ? 1 : 2);
    p[a] += (level - dot(n, p)) / n[a];
  }
  const V origin = c.centre + (c.size * rng.uniform(2, 6)) * unit_vector(rng);
  return {sample::towards(rng, origin, aim_in(rng, c)), tight<T>(k, c.points)};
}

// grid (sample/grid.hpp): a lattice cloud's k-DOP and a lattice ray towards one of its
// points (on the surface when it is extreme) or one step off it, or along a small integer
// direction. Exactness: q = n_j . p and s = n_j . u are sums of at most three small
// integers (exact), lo_j - q is exact, and each parameter is one division of two small
// integers, so it is the exact one correctly rounded; two distinct quotients a / b and
// c / d of integers below 2^6 differ by at least 1 / (b d), far above their roundings in
// float: the decisions are exact and t is the exact t correctly rounded.
template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  const int k = random_k(rng);
  std::vector<V> points;
  const auto n = rng.integer(4, 8);
  for (std::int64_t i = 0; i < n; ++i) points.push_back(sample::lattice_point(rng, 3));
  const V origin = sample::lattice_point(rng, 6);
  V d{0, 0, 1};
  if (rng.chance(0.75)) {
    const V& aim = points[static_cast<std::size_t>(rng.integer(0, n - 1))];
    d = aim + (rng.chance(0.3) ? sample::lattice_point(rng, 1) : V{}) - origin;
  } else {
    d = sample::lattice_point(rng, 2);
  }
  if (d.x == 0 && d.y == 0 && d.z == 0) d = {1, 0, 0};
  const auto frame = sample::grid_frame<T>(rng, true, 1);
  for (V& p : points) p = frame.point(p);
  return {frame.ray({origin, d}), tight<T>(k, points)};
}

// --- The exact strata -----------------------------------------------------------------
// n . x + extra exactly, when T represents it (Shewchuk's expansion of the terms, the
// products exact for the normals' +-1 and 0, `extra` a short number).
template <fp::Scalar T>
std::optional<double> representable_dot(const V& n, const V& x, double extra = 0) {
  const auto e = fp::exact_sum<double, 4>({n.x * x.x, n.y * x.y, n.z * x.z, extra});
  if (e[0] != 0 || e[1] != 0 || e[2] != 0) return std::nullopt;
  if (static_cast<double>(static_cast<T>(e[3])) != e[3]) return std::nullopt;
  return e[3];
}
// A point of wide coordinates (T's digits less `narrower` bits) at exponents spread by up
// to `spread` binades, about 2^e in size: the sums of two or three of them need more bits
// than T has (the kernels round them), and a few low bits of the exact sum are zero often
// enough for T to hold it (the callers draw again until it does).
template <fp::Scalar T>
V wide_point(CounterRng& rng, int e, int narrower, int spread) {
  const int bits = std::numeric_limits<T>::digits - narrower;
  V x;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto m = rng.integer(std::int64_t(1) << (bits - 1), (std::int64_t(1) << bits) - 1);
    x[i] = rng.sign() * std::ldexp(double(m), e - bits - static_cast<int>(rng.integer(0, spread)));
  }
  return x;
}
// A short integer vector perpendicular to the integer normal n: n x r.
V in_plane(CounterRng& rng, const V& n) {
  for (int tries = 0; tries < 16; ++tries) {
    const V d = cross(n, sample::lattice_point(rng, 3));
    if (d.x != 0 || d.y != 0 || d.z != 0) return d;
  }
  return cross(n, V{1, 2, 3});
}

// The k-DOP of a lattice cloud around y (offsets r with n_i . r <= 0 for every slab i in
// `faces`, so that y is extreme for them), with those slabs' hi set to the exact `offsets`.
template <fp::Scalar T>
Dop around(CounterRng& rng, int k, const V& y, double step, std::span<const std::size_t> faces,
           std::span<const double> offsets) {
  // y is rounded to double where the ray's point is not (edge_of): the corners of a box of
  // 2^-52 |y_k| about it hold that point, so the other slabs do too.
  std::vector<V> points;
  for (const double sx : {-1.0, 1.0})
    for (const double sy : {-1.0, 1.0})
      for (const double sz : {-1.0, 1.0})
        points.push_back(y +
                         0x1p-52 * V{sx * std::abs(y.x), sy * std::abs(y.y), sz * std::abs(y.z)});
  const auto n = rng.integer(4, 10);
  for (std::int64_t i = 0; i < n; ++i) {
    const V r = step * sample::lattice_point(rng, 4);
    bool ok = true;
    for (const std::size_t f : faces) ok = ok && dot(normal(k, f), r) <= 0;
    if (ok) points.push_back(y + r);
  }
  Dop d = tight<T>(k, points);
  for (std::size_t i = 0; i < faces.size(); ++i) d.hi[faces[i]] = offsets[i];
  return d;
}

// face_plane: the origin o (full-width coordinates) in the plane n_j . x = H of slab j,
// H = n_j . o exact in T; the direction n_j x r (n_j . u == 0 exactly); the k-DOP around
// the point y = o + lambda u of that plane, y extreme for slab j (hi_j = H): the ray runs in
// the face's plane and meets the closed k-DOP at y (a hit at margin 0, or an edge or vertex
// touch).
template <fp::Scalar T>
Blueprint face_plane_of(CounterRng& rng, bool diagonal) {
  const int k = random_k(rng);
  const std::size_t j = random_slab(rng, k, diagonal);
  const V n = normal(k, j);
  const int e = static_cast<int>(rng.integer(-4, 4));
  V o{};
  std::optional<double> h;
  for (int tries = 0; tries < 256 && !h; ++tries) {
    o = wide_point<T>(rng, e, 0, 3);
    h = representable_dot<T>(n, o);
  }
  const V d = std::ldexp(1.0, e - 3) * in_plane(rng, n);
  const V y = o + double(rng.integer(1, 4)) * d;
  const std::size_t faces[1] = {j};
  const double offsets[1] = {h ? *h : dot(n, o)};
  return {{o, speed(rng) * d}, around<T>(rng, k, y, p2(e - 2), faces, offsets)};
}

// edge_corner: a point y = o + 4 u on the planes of two slabs i and j (n . y exact in T for
// both: the origin o is drawn again until they are; y itself need not be in T, the ray
// passes through it exactly), the k-DOP around y extreme for both, and
// a short integer direction that enters both faces there (through their edge, into the
// k-DOP) or enters one and leaves the other (grazing the edge: met at y only).
template <fp::Scalar T>
Blueprint edge_of(CounterRng& rng, bool diagonal) {
  const int k = random_k(rng);
  const std::size_t i = random_slab(rng, k, diagonal);
  std::size_t j = random_slab(rng, k, diagonal);
  if (j == i) j = i == 3 ? 4 : 3;
  const V ni = normal(k, i), nj = normal(k, j);
  const bool graze = rng.chance(0.5);
  const int e = static_cast<int>(rng.integer(-4, 4));
  V d{1, 0, 0};
  for (int tries = 0; tries < 64; ++tries) {
    d = sample::lattice_point(rng, 4);
    const double si = dot(ni, d), sj = dot(nj, d);
    if (si < 0 && (graze ? sj > 0 : sj < 0)) break;
  }
  d = std::ldexp(1.0, e - 3) * d;
  V o{}, y{};
  std::optional<double> hi, hj;
  for (int tries = 0; tries < 256 && !(hi && hj); ++tries) {
    o = wide_point<T>(rng, e, 6, 7);
    y = o + 4.0 * d;  // rounded, for the cloud only
    hi = representable_dot<T>(ni, o, 4 * dot(ni, d));
    hj = representable_dot<T>(nj, o, 4 * dot(nj, d));
  }
  const std::size_t faces[2] = {i, j};
  const double offsets[2] = {hi ? *hi : dot(ni, y), hj ? *hj : dot(nj, y)};
  return {{o, speed(rng) * d}, around<T>(rng, k, y, p2(e - 2), faces, offsets)};
}

template <fp::Scalar T>
Blueprint face_plane(CounterRng& rng) {
  return face_plane_of<T>(rng, false);
}
template <fp::Scalar T>
Blueprint edge_corner(CounterRng& rng) {
  return edge_of<T>(rng, false);
}
// diagonal_edge: the k-DOP's own knife edge, half in a diagonal face's plane, half through
// the edge where two diagonal faces meet.
template <fp::Scalar T>
Blueprint diagonal_edge(CounterRng& rng) {
  return rng.chance(0.5) ? face_plane_of<T>(rng, true) : edge_of<T>(rng, true);
}

// grazing: an edge_corner ray moved 2^-60 .. 2^0 sizes off its point, along the sum of the
// two faces' normals (outside) or against it (inside).
template <fp::Scalar T>
Blueprint grazing(CounterRng& rng) {
  Blueprint bp = edge_of<T>(rng, rng.chance(0.5));
  const double size =
      std::abs(bp.ray.origin.x) + std::abs(bp.ray.origin.y) + std::abs(bp.ray.origin.z);
  const V shift =
      (rng.sign() * size * p2(-static_cast<int>(rng.integer(0, 60)))) * unit_vector(rng);
  bp.ray.origin = bp.ray.origin + shift;
  return bp;
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 13> class_generators{{
    {"generic", sample::any_index<generic<T>>},
    {"grazing", sample::any_index<grazing<T>>},
    {"parallel_plane", sample::any_index<parallel_plane<T>>},
    {"inside_origin", sample::any_index<inside_origin<T>>},
    {"far_origin", far_origin<T>},
    {"far_box", sample::any_index<far_box<T>>},
    {"extreme_scale", sample::any_index<sample::uniformly_scaled<KdopSpec, T, generic<T>>>},
    {"near_overflow", sample::any_index<sample::scaled_near_overflow<KdopSpec, T, generic<T>>>},
    {"grid", sample::any_index<grid<T>>},
    {"face_plane", sample::any_index<face_plane<T>>},
    {"edge_corner", sample::any_index<edge_corner<T>>},
    {"diagonal_edge", sample::any_index<diagonal_edge<T>>},
    {"flat_box", sample::any_index<flat_box<T>>},
}};

}  // namespace

RAYROBUST_PRIMITIVE_GENERATE(KdopSpec, "kdop");

}  // namespace rayrobust::verify
