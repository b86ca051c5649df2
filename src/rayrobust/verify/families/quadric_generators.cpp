// Generators of ray-quadric cases, built in double and rounded once to the scalar (the
// oracle judges the rounded case).
//
// Shapes: a canonical quadric in a local frame y = diag(1/r) R (x - centre), R a random
// rotation: ellipsoid y.y = 1, hyperboloids of one and two sheets, cone, paraboloid
// y1^2 + y2^2 = y3, cylinder, plane y3 = 0; expanded into the ten coefficients and
// scaled by a random power of two and sign. Rays are placed in the local frame, where
// "a few sizes away" and "grazing" have their plain meaning.
//
// Exact strata (lattice quadrics): axis-aligned A x^2 + B y^2 + C z^2 = K' with small
// integers, translated by an integer offset, under exact axis permutations and sign
// flips, and scaled by powers of two: exact tangents (an axis ray through a lattice
// point of the quadric's section), origins exactly on the surface, and exact
// degeneracies (a == 0 along a cone's generator or a paraboloid's axis, a == b == 0
// along a cylinder, rays lying in the surface).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "rayrobust/verify/counter_rng.hpp"
#include "rayrobust/verify/families/quadric.hpp"
#include "rayrobust/verify/sample/classes.hpp"
#include "rayrobust/verify/sample/grid.hpp"
#include "rayrobust/verify/sample/sample.hpp"

namespace rayrobust::verify {
namespace {

using sample::V;
using Q = geom::Quadric<double>;
using Blueprint = QuadricCase<double>;
using sample::in_cube;
using sample::perpendicular;
using sample::speed;
using sample::unit_vector;

// --- Canonical shapes in a random frame ------------------------------------------------
enum class Shape { ellipsoid, hyperboloid_one, hyperboloid_two, cone, paraboloid, cylinder, plane };

struct Frame {
  V centre;
  std::array<V, 3> w;  // rows of diag(1/r) R: local y_i = w_i . (x - centre)
  std::array<double, 3> radius;
  std::array<V, 3> axis;  // rows of R
  V to_world(const V& y) const {
    return centre + (y.x * radius[0]) * axis[0] + (y.y * radius[1]) * axis[1] +
           (y.z * radius[2]) * axis[2];
  }
  V direction_to_world(const V& v) const {
    return (v.x * radius[0]) * axis[0] + (v.y * radius[1]) * axis[1] + (v.z * radius[2]) * axis[2];
  }
};

Frame random_frame(CounterRng& rng) {
  Frame f;
  const double size = std::exp2(rng.uniform(-3, 3));
  f.centre = (2 * size) * in_cube(rng);
  f.axis[0] = unit_vector(rng);
  f.axis[1] = perpendicular(rng, f.axis[0]);
  f.axis[2] = cross(f.axis[0], f.axis[1]);
  for (std::size_t i = 0; i < 3; ++i) {
    f.radius[i] = size * rng.uniform(0.25, 1);
    f.w[i] = (1 / f.radius[i]) * f.axis[i];
  }
  return f;
}

// f(x) = sum s_i (w_i . (x - c))^2 + g (w_3 . (x - c)) + k, expanded.
Q expand(const Frame& f, const std::array<double, 3>& s, double g, double k) {
  double m[3][3] = {};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t c = 0; c < 3; ++c) m[r][c] += s[i] * f.w[i][r] * f.w[i][c];
  const V& c = f.centre;
  const V mc{m[0][0] * c.x + m[0][1] * c.y + m[0][2] * c.z,
             m[1][0] * c.x + m[1][1] * c.y + m[1][2] * c.z,
             m[2][0] * c.x + m[2][1] * c.y + m[2][2] * c.z};
  const V lin = V{-2 * mc.x, -2 * mc.y, -2 * mc.z} + g * f.w[2];
  Q q;
  q.A = m[0][0];
  q.B = m[1][1];
  q.C = m[2][2];
  q.D = 2 * m[0][1];
  q.E = 2 * m[0][2];
  q.F = 2 * m[1][2];
  q.G = lin.x;
  q.H = lin.y;
  q.J = lin.z;
  q.K = dot(c, mc) - g * dot(f.w[2], c) + k;
  return q;
}

Q shape_quadric(const Frame& f, Shape shape) {
  switch (shape) {
    case Shape::ellipsoid: return expand(f, {1, 1, 1}, 0, -1);
    case Shape::hyperboloid_one: return expand(f, {1, 1, -1}, 0, -1);
    case Shape::hyperboloid_two: return expand(f, {1, -1, -1}, 0, -1);
    case Shape::cone: return expand(f, {1, 1, -1}, 0, 0);
    case Shape::paraboloid: return expand(f, {1, 1, 0}, -1, 0);
    case Shape::cylinder: return expand(f, {1, 1, 0}, 0, -1);
    case Shape::plane: return expand(f, {0, 0, 0}, 1, 0);
  }
  return {};
}

// f and 2^e (+-f) are the same surface: the kernels must not care.
void rescale(CounterRng& rng, Q& q) {
  const double s = rng.sign() * std::ldexp(1.0, static_cast<int>(rng.integer(-4, 4)));
  for (std::size_t i = 0; i < Q::size; ++i) q[i] *= s;
}

Shape random_shape(CounterRng& rng) {
  // One plane in seven; the six curved shapes equally.
  return static_cast<Shape>(rng.integer(0, 6));
}

Blueprint generic(CounterRng& rng) {
  const Frame f = random_frame(rng);
  Q q = shape_quadric(f, random_shape(rng));
  rescale(rng, q);
  const V origin = f.to_world(rng.uniform(2, 6) * unit_vector(rng));
  const V aim = f.to_world(1.3 * in_cube(rng));
  return {sample::towards_or_away(rng, origin, aim), q};
}

// --- Lattice quadrics, exactly ---------------------------------------------------------
// A x^2 + B y^2 + C z^2 + G x + H y + J z + K for the axis-aligned quadric
// A (x - o)^2 + ... = K' translated by the integer offset o: exact in double.
Q axis_quadric(double A, double B, double C, double k_prime, const V& o) {
  Q q;
  q.A = A;
  q.B = B;
  q.C = C;
  q.G = -2 * A * o.x;
  q.H = -2 * B * o.y;
  q.J = -2 * C * o.z;
  q.K = A * o.x * o.x + B * o.y * o.y + C * o.z * o.z - k_prime;
  return q;
}

V integer_offset(CounterRng& rng) {
  return {static_cast<double>(rng.integer(-4, 4)), static_cast<double>(rng.integer(-4, 4)),
          static_cast<double>(rng.integer(-4, 4))};
}

// Exact symmetries of a case whose quadric has D = E = F = 0 (axis permutation, sign
// flips), then coordinates scaled by 2^e (x -> 2^e x: quadratic coefficients times
// 2^-2e, linear ones 2^-e), and the coefficients by a power of two and sign.
void lattice_symmetry(CounterRng& rng, Blueprint& bp) {
  const auto sym = sample::axis_symmetry(rng);
  const int e = static_cast<int>(rng.integer(-4, 4));
  const auto map = [&](const V& v) { return sample::ldexp(sym(v), e); };
  const Q q = bp.quadric;
  // Quadratic coefficients follow the permutation only (a sign flip squares away),
  // linear ones the whole symmetry.
  const auto& p = sym.perm;
  const V quad{q.A, q.B, q.C}, lin = sym(V{q.G, q.H, q.J});
  Q out;
  out.A = std::ldexp(quad[p[0]], -2 * e);
  out.B = std::ldexp(quad[p[1]], -2 * e);
  out.C = std::ldexp(quad[p[2]], -2 * e);
  out.G = std::ldexp(lin.x, -e);
  out.H = std::ldexp(lin.y, -e);
  out.J = std::ldexp(lin.z, -e);
  out.K = q.K;
  rescale(rng, out);
  bp = {{map(bp.ray.origin), map(bp.ray.direction)}, out};
}

double small_int(CounterRng& rng, int lo, int hi) {
  return static_cast<double>(rng.integer(lo, hi));
}

Blueprint grazing(CounterRng& rng) {
  const int k = static_cast<int>(rng.integer(0, 60));
  const double side = rng.sign();
  if (rng.chance(0.5)) {
    // The z-axis ray through (x0, y0 + delta): disc = -4 C (A x0^2 + B (y0 + delta)^2 - K')
    // with K' = A x0^2 + B y0^2, exactly tangent for delta = 0 (one case in ten, and
    // whenever y0 + delta rounds to y0). C of either sign: ellipsoids and hyperboloids.
    const double A = small_int(rng, 1, 8), B = small_int(rng, 1, 8);
    const double C = rng.sign() * small_int(rng, 1, 8);
    const double x0 = small_int(rng, 1, 8), y0 = small_int(rng, 1, 8);
    const double y = rng.chance(0.1) ? y0 : y0 + side * std::ldexp(1.0, -k);
    const V o = integer_offset(rng);
    Blueprint bp{{o + V{x0, y, -40}, {0, 0, speed(rng)}},
                 axis_quadric(A, B, C, A * x0 * x0 + B * y0 * y0, o)};
    lattice_symmetry(rng, bp);
    return bp;
  }
  // An ellipsoid, in its frame the unit sphere: the line at distance sqrt(1 + side 2^-k)
  // from its centre.
  const Frame f = random_frame(rng);
  Q q = shape_quadric(f, Shape::ellipsoid);
  rescale(rng, q);
  const V u = unit_vector(rng);
  const double d = std::sqrt(1 + side * std::ldexp(1.0, -k));
  const V origin = d * perpendicular(rng, u) - rng.uniform(2, 6) * u;
  return {{f.to_world(origin), speed(rng) * f.direction_to_world(u)}, q};
}

Blueprint inside_origin(CounterRng& rng) {
  const double mode = rng.uniform();
  if (mode < 0.15) {
    // Exactly on the surface: a lattice point of A x^2 + B y^2 + C z^2 = K'.
    const double A = small_int(rng, 1, 8), B = small_int(rng, 1, 8), C = small_int(rng, 1, 8);
    const V y{small_int(rng, -4, 4), small_int(rng, -4, 4), small_int(rng, 1, 4)};
    const V o = integer_offset(rng);
    Blueprint bp{{o + y, speed(rng) * unit_vector(rng)},
                 axis_quadric(A, B, C, A * y.x * y.x + B * y.y * y.y + C * y.z * y.z, o)};
    lattice_symmetry(rng, bp);
    return bp;
  }
  const Frame f = random_frame(rng);
  Q q = shape_quadric(f, Shape::ellipsoid);
  rescale(rng, q);
  // Near the surface from inside (1 - 2^-k of the way out) or anywhere inside.
  const double rho =
      mode < 0.6 ? 1 - std::ldexp(1.0, -static_cast<int>(rng.integer(1, 60))) : rng.uniform(0, 1);
  return {{f.to_world(rho * unit_vector(rng)), speed(rng) * f.direction_to_world(unit_vector(rng))},
          q};
}

Blueprint far_origin(CounterRng& rng, std::uint64_t index) {
  const Frame f = random_frame(rng);
  Q q = shape_quadric(f, random_shape(rng));
  rescale(rng, q);
  const double size = *std::max_element(f.radius.begin(), f.radius.end());
  const V origin = sample::far_origin_point(rng, f.centre, size, index);
  const V aim = f.to_world(1.2 * in_cube(rng));
  return {sample::towards(rng, origin, aim), q};
}

// Not sample::extreme_exponent: a quadric's points and coefficients scale apart (x -> 2^e x
// takes a quadratic coefficient to 2^-2e), so its subnormal cases (one in ten) shift the
// coefficients, from 8 binades above the lowest subnormal, and its other cases draw two
// exponents.
template <fp::Scalar T>
Blueprint extreme_scale(CounterRng& rng) {
  Blueprint bp = generic(rng);
  Q& q = bp.quadric;
  if (rng.chance(0.1)) {
    // Coefficients into the scalar's subnormal range (the largest one just above it).
    constexpr int low = std::numeric_limits<T>::min_exponent - std::numeric_limits<T>::digits;
    double largest = 0;
    for (std::size_t i = 0; i < Q::size; ++i) largest = std::max(largest, std::abs(q[i]));
    const int target = static_cast<int>(rng.integer(low + 8, std::numeric_limits<T>::min_exponent));
    const int shift = target - std::ilogb(largest);
    for (std::size_t i = 0; i < Q::size; ++i) q[i] = std::ldexp(q[i], shift);
    return bp;
  }
  // x -> 2^e x, and the coefficients times 2^g, with every coefficient's exponent
  // kept within 2^+-100 (float has 2^+-126) of the original.
  const int e = static_cast<int>(rng.integer(-60, 60));
  const int g = std::clamp(static_cast<int>(rng.integer(-60, 60)), -100 + 2 * e, 100 + 2 * e);
  bp.ray = sample::ldexp(bp.ray, e);
  for (std::size_t i = 0; i < 6; ++i) q[i] = std::ldexp(q[i], g - 2 * e);
  for (std::size_t i = 6; i < 9; ++i) q[i] = std::ldexp(q[i], g - e);
  q.K = std::ldexp(q.K, g);
  return bp;
}

// near_overflow (not sample::near_overflow_exponent, for the same reason): the largest
// coefficient shifted to within 2^-8 .. 2^-32 of T's largest finite value, so that the
// kernels' products of coefficients and coordinates overflow. Draws: generic's, then one
// integer.
template <fp::Scalar T>
Blueprint near_overflow(CounterRng& rng) {
  Blueprint bp = generic(rng);
  Q& q = bp.quadric;
  constexpr int high = std::numeric_limits<T>::max_exponent;
  double largest = 0;
  for (std::size_t i = 0; i < Q::size; ++i) largest = std::max(largest, std::abs(q[i]));
  const int target = static_cast<int>(rng.integer(high - 32, high - 8));
  const int shift = target - std::ilogb(largest);
  for (std::size_t i = 0; i < Q::size; ++i) q[i] = std::ldexp(q[i], shift);
  return bp;
}

Blueprint degenerate(CounterRng& rng) {
  const double mode = rng.uniform();
  const V o = integer_offset(rng);
  const V start{small_int(rng, -8, 8), small_int(rng, -8, 8), small_int(rng, -8, 8)};
  Blueprint bp;
  if (mode < 0.25) {
    // A plane as a quadric: a == 0 for every ray (the linear branch).
    Blueprint g = generic(rng);
    const Frame f = random_frame(rng);
    Q q = shape_quadric(f, Shape::plane);
    rescale(rng, q);
    return {g.ray, q};
  }
  if (mode < 0.6) {
    // The paraboloid A x^2 + B y^2 = J' z along (2^-k, 0, 1): a = A 4^-k, zero for the
    // axis itself; b = -J' (plus 2 A x 2^-k).
    const double A = small_int(rng, 1, 8), B = small_int(rng, 1, 8), J = small_int(rng, 1, 8);
    const int k = static_cast<int>(rng.integer(0, 64));
    const double tilt = k == 64 ? 0 : rng.sign() * std::ldexp(1.0, -k);
    Q q = axis_quadric(A, B, 0, 0, o);
    q.J = -J;
    q.K += J * o.z;
    bp = {{o + start, {tilt, 0, rng.sign()}}, q};
  } else if (mode < 0.75) {
    // The cylinder A x^2 + B y^2 = K' along z: a == b == 0; the origin on a lattice
    // point of it (the ray lies in the surface) or not (f constant, nonzero).
    const double A = small_int(rng, 1, 8), B = small_int(rng, 1, 8);
    const double k_prime =
        rng.chance(0.5) ? A * start.x * start.x + B * start.y * start.y : small_int(rng, 1, 200);
    bp = {{o + start, {0, 0, speed(rng)}}, axis_quadric(A, B, 0, k_prime, o)};
  } else {
    // The cone x^2 + y^2 = z^2 along its generator (3, 4, 5): a == 0; b == 0 too when
    // the origin is on that generator (the ray lies in the surface).
    const double n = small_int(rng, -3, 3);
    const V origin = rng.chance(0.3) ? V{3 * n, 4 * n, 5 * n} : start;
    bp = {{o + origin, speed(rng) * V{3, 4, 5}}, axis_quadric(1, 1, -1, 0, o)};
    if (rng.chance(0.2)) bp.ray.direction = -bp.ray.direction;
  }
  lattice_symmetry(rng, bp);
  return bp;
}

// grid (sample/grid.hpp): small integer coefficients, a lattice origin and a small integer
// direction u whose quadratic part a = Q(u) is 0 or a power of two, and K set so that the
// point at t1 (0 or +-1, 2, 4) lies on the quadric, one time in eight with the gradient
// there orthogonal to u (a tangent: the double root t1); one case in four keeps a free K
// where the line misses the quadric (b^2 - 4ac < 0, exact). Exactness: f along the ray is
// a t^2 + b t + c with the root t1, so the other root c / (a t1) (or -b / a for t1 = 0,
// -c / b for a = 0) is dyadic, b^2 - 4ac = (a (t1 - t2))^2 is the square of a dyadic, and
// every quotient the kernels form is a root or half a sum of them; the coefficients'
// products stay within 19 bits. Scaled by the frame (x -> 2^p x: quadratic coefficients
// times 2^-2p, linear ones 2^-p), not translated (that would grow the coefficients).
template <fp::Scalar T>
Blueprint grid(CounterRng& rng) {
  const auto f = [](const Q& q, const V& x) {
    return q.A * x.x * x.x + q.B * x.y * x.y + q.C * x.z * x.z + q.D * x.x * x.y + q.E * x.x * x.z +
           q.F * x.y * x.z + q.G * x.x + q.H * x.y + q.J * x.z + q.K;
  };
  const auto quadratic = [](const Q& q, const V& u) {
    return q.A * u.x * u.x + q.B * u.y * u.y + q.C * u.z * u.z + q.D * u.x * u.y + q.E * u.x * u.z +
           q.F * u.y * u.z;
  };
  const auto kind = rng.integer(0, 7);  // 0, 1: a miss; 2: tangent; else through a point
  Q q{1, 1, 1, 0, 0, 0, 0, 0, 0, -1};
  V origin{0, 0, 2}, u{0, 0, -1};
  for (int tries = 0; tries < 256; ++tries) {
    Q c;
    for (std::size_t i = 0; i < 6; ++i) c[i] = double(rng.integer(-2, 2));
    for (std::size_t i = 6; i < 9; ++i) c[i] = double(rng.integer(-3, 3));
    const V o = sample::lattice_point(rng, 4), d = sample::lattice_point(rng, 2);
    const double a = quadratic(c, d);
    if ((d.x == 0 && d.y == 0 && d.z == 0) || !(a == 0 || sample::power_of_two(a))) continue;
    const double t = rng.chance(0.2) ? 0.0 : rng.sign() * std::ldexp(1.0, int(rng.integer(0, 2)));
    c.K = 0;
    if (kind <= 1) {
      c.K = double(rng.integer(-8, 8));
      const double cc = f(c, o), b = f(c, o + d) - f(c, o - d);  // 2 b, exactly
      if (!(a != 0 && b * b / 4 - 4 * a * cc < 0)) continue;
    } else {
      const V h = o + t * d;
      if (kind == 2) {  // tangent at h: the gradient there orthogonal to d (a double root)
        const V grad{2 * c.A * h.x + c.D * h.y + c.E * h.z + c.G,
                     2 * c.B * h.y + c.D * h.x + c.F * h.z + c.H,
                     2 * c.C * h.z + c.E * h.x + c.F * h.y + c.J};
        if (a == 0 || dot(grad, d) != 0) continue;
      }
      c.K = -f(c, h);
    }
    q = c, origin = o, u = d;
    break;
  }
  const auto frame = sample::grid_frame<T>(rng, false, 4);
  const int e = frame.position_exponent;
  for (std::size_t i = 0; i < 6; ++i) q[i] = std::ldexp(q[i], -2 * e);
  for (std::size_t i = 6; i < 9; ++i) q[i] = std::ldexp(q[i], -e);
  return {frame.ray({origin, u}), q};
}

template <fp::Scalar T>
constexpr std::array<sample::ClassGenerator<Blueprint>, 8> class_generators{{
    {"generic", sample::any_index<generic>},
    {"grazing", sample::any_index<grazing>},
    {"inside_origin", sample::any_index<inside_origin>},
    {"far_origin", far_origin},
    {"extreme_scale", sample::any_index<extreme_scale<T>>},
    {"near_overflow", sample::any_index<near_overflow<T>>},
    {"degenerate", sample::any_index<degenerate>},
    {"grid", sample::any_index<grid<T>>},
}};

}  // namespace

RAYROBUST_PRIMITIVE_GENERATE(QuadricSpec, "quadric");

}  // namespace rayrobust::verify
