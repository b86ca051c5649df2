// Ray-sphere kernels, for any scalar T (float and double are registered).
//
// Contract shared by every kernel here: the ray is {p + t u : t > 0} with u of any
// length (nothing assumes |u| = 1); the sphere is the surface |x - centre| = r. The
// result is the nearest t > 0 at which the ray meets the surface: a ray starting inside
// hits the far side, a tangent ray hits at its double root if that is ahead, and a root
// at t <= 0 is not a hit (so an origin exactly on the surface hits the far side when it
// points in, and misses when it points out). Every comparison is written so that a NaN
// is a miss. No epsilon is applied: epsilon policies are a separate layer. The exact
// semantics every kernel is judged by are in oracle/sphere_verdict.hpp.
//
// Bounds (kernels/bounds.hpp): each kernel also takes Bounds, of which it reads t_min
// (a sphere has no edges): the result is then the nearest root with t > t_min, so a ray
// leaving a sphere from inside with t_min past the spawn root returns the far root,
// not a miss (t_min is part of the root selection, not a filter applied after it).
// With the default Bounds{} every comparison is the t > 0 (t <= 0) of the contract,
// and the plain overloads call the bounded ones with it: one code path.
//
// Notation: f = p - centre. The quadratic |f + t u|^2 = r^2 is a t^2 + b t + c = 0 with
//   a = u.u,  b = 2 u.f,  c = f.f - r^2,  discriminant b^2 - 4 a c,
// and the line's closest point to the centre is at alpha = -u.f / u.u, at distance |l|
// from it, l = f + alpha u; b^2 - 4 a c = 4 a (r^2 - |l|^2) exactly. D = 1 - (|l| / r)^2
// is the oracle's normalised discriminant.
//
// Kernels:
//  - buss: the seed's closest-point method (S. R. Buss, "3D Computer Graphics: A
//    Mathematical Introduction with OpenGL", 2003, ch. on ray tracing): alpha, then
//    bSq = |l|^2 against r^2, then alpha -+ the half chord. The seed assumes |u| = 1;
//    here alpha is divided by u.u and the half chord is sqrt((r^2 - bSq) / u.u), in
//    units of t.
//  - naive: the textbook quadratic, roots (-b -+ sqrt(disc)) / 2a.
//  - press: the textbook discriminant with the cancellation-free roots of W. H. Press,
//    S. A. Teukolsky, W. T. Vetterling, B. P. Flannery, "Numerical Recipes", 3rd ed.,
//    2007, sec. 5.6: q = -(b + sign(b) sqrt(disc)) / 2, roots q / a and c / q.
//  - hearn_baker: the discriminant as 4 a (r^2 - |l|^2), the form of D. Hearn,
//    M. P. Baker, "Computer Graphics with OpenGL", discussed by E. Haines, J. Guenther,
//    T. Akenine-Moller, "Precision Improvements for Ray/Sphere Intersection", Ray
//    Tracing Gems, ch. 7, 2019; roots as in naive.
//  - hearn_baker_press: both (Haines et al.'s recommendation).
//
// Claims (beside the kernels, at the end): all five claim finite_output,
// generic_decisions, inside_origin and nearest_root.
//
// Known failure modes (measured, not claimed; epsilon is the unit roundoff):
//  - The textbook discriminant (naive, press) subtracts two terms of about 4 a |f|^2 to
//    get one of 4 a r^2 D: its relative error is about epsilon (|f| / r)^2 / D, which
//    reaches 1 at |f| / r = sqrt(D / epsilon): for D = 2^-10, about 2^7 in float and 2^21
//    in double. Beyond it grazing rays become misses, or get a zero discriminant whose
//    double root lies halfway between the true roots, so about half of those answers are
//    nearer to the far root (generated rays with D >= 2^-10 against a long double
//    reference: the first such wrong roots at |f| / r in [2^6, 2^8] in float and
//    [2^20, 2^22] in double).
//  - The closest-point forms (buss, hearn_baker, hearn_baker_press) round |l|^2 with an
//    absolute error of about epsilon |f| |l|: a relative error of about
//    epsilon (|f| / r) / D in r^2 - |l|^2. What remains is the conditioning of the root
//    itself, a relative error in t of about epsilon / sqrt(D): in float, once the root
//    separation 2 r sqrt(D) / |u| is a few tens of ULPs of t (from |f| / r of about 2^13
//    at D = 2^-10), these kernels too sometimes return a t nearer to the far root.
//  - The textbook roots (-b -+ sqrt(disc)) / 2a (naive, hearn_baker) and alpha -+ the
//    half chord (buss) cancel for the root of smaller magnitude when 4ac << b^2, i.e.
//    when the origin is near the surface: an absolute error of about epsilon |f| / |u|
//    in a root near zero. press and hearn_baker_press take that root as c / q instead,
//    whose only cancellation is the one in c = f.f - r^2 itself.
//  - No kernel can do better than f = p - centre: a sphere and an origin both far from
//    the coordinate origin lose their relative position to the rounding of the
//    subtraction.
//  - Scale: the discriminant of the four quadratic kernels is a fourth power of the
//    coordinates (b^2 and 4ac are about 4 |u|^2 |f|^2), so it underflows once |u| and r
//    are below about 2^-37 in float (2^-268 in double); a discriminant flushed to zero
//    turns a clear miss into a tangent hit at -b / 2a. It overflows above about 2^31 in
//    float (2^255 in double). buss divides by u.u before the square root: only squares
//    of coordinates (r^2, |l|^2) underflow, below about 2^-75 in float.
//  - A tiny u overflows t, and coordinates near the largest T overflow their squares:
//    such hits are reported as misses (finite_or_miss).
#pragma once

#include <cmath>

#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/sphere.hpp"
#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/hit.hpp"

namespace rayrobust::kernels {

template <class T>
using SphereHit = ParameterHit<T>;

// The nearest of two roots t_near <= t_far that lies ahead (t > t_min). The far root is
// taken only when the near one is known to be behind, so a NaN near root is a miss, and
// an infinite near root is a miss rather than a far root.
template <class T>
constexpr SphereHit<T> nearest_ahead(T t_near, T t_far, T t_min = T(0)) {
  if (t_near > t_min) return finite_or_miss(SphereHit<T>{true, t_near});
  if (t_near <= t_min && t_far > t_min) return finite_or_miss(SphereHit<T>{true, t_far});
  return {};
}

// ---------------------------------------------------------------------------
// Buss: the closest point of the line to the centre, then the half chord (the seed,
// slides 3-7). `alpha_sign_error` exists only for the deliberately wrong variant
// wrong::sphere_buss_sign_error.
template <class T, bool alpha_sign_error = false>
constexpr SphereHit<T> sphere_buss(const geom::Ray<T>& ray, const geom::Sphere<T>& sphere,
                                   const Bounds<T>& bounds = {}) {
  const geom::Vec3<T>& u = ray.direction;
  const geom::Vec3<T> f = ray.origin - sphere.centre;
  const T uu = dot(u, u);
  // The seed's alpha = -(p - c).u is a length along a unit u; in units of t it is
  // divided by u.u.
  const T alpha = (alpha_sign_error ? dot(f, u) : -dot(f, u)) / uu;
  // l = q - c, q = p + alpha u the closest point. |l|^2 is computed from l itself, not
  // as f.f - alpha^2 u.u, which would cancel far from the sphere.
  const geom::Vec3<T> l = f + alpha * u;
  const T b_sq = dot(l, l);
  const T r_sq = sphere.radius * sphere.radius;
  if (!(b_sq <= r_sq)) return {};  // the line passes outside the sphere (or NaN)
  // The seed's a = sqrt(r^2 - bSq) is the half chord as a length; in units of t:
  using std::sqrt;
  const T a = sqrt((r_sq - b_sq) / uu);
  // The seed tests alpha > a; that is alpha - a > 0 in IEEE arithmetic (gradual
  // underflow: x - y rounds to 0 only if x == y; infinities and NaN also agree), so
  // testing the root itself against t_min is the seed's test for t_min = 0.
  if (alpha - a > bounds.t_min) return finite_or_miss(SphereHit<T>{true, alpha - a});  // entering
  if (alpha + a > bounds.t_min) return finite_or_miss(SphereHit<T>{true, alpha + a});  // leaving
  return {};
}

// ---------------------------------------------------------------------------
// The quadratic a t^2 + b t + c = 0, with its discriminant computed one of two ways,
// and its nearest root ahead found one of two ways: the four quadratic kernels are the
// four combinations.
template <class T>
struct SphereQuadratic {
  T a, b, c, discriminant;
};

template <class T>
constexpr SphereQuadratic<T> textbook_quadratic(const geom::Ray<T>& ray,
                                                const geom::Sphere<T>& sphere) {
  const geom::Vec3<T>& u = ray.direction;
  const geom::Vec3<T> f = ray.origin - sphere.centre;
  const T a = dot(u, u);
  const T b = T(2) * dot(u, f);
  const T c = dot(f, f) - sphere.radius * sphere.radius;
  // b^2 and 4ac are both about 4 a |f|^2: far from the sphere their difference is
  // mostly rounding error.
  return {a, b, c, b * b - T(4) * a * c};
}

template <class T>
constexpr SphereQuadratic<T> hearn_baker_quadratic(const geom::Ray<T>& ray,
                                                   const geom::Sphere<T>& sphere) {
  const geom::Vec3<T>& u = ray.direction;
  const geom::Vec3<T> f = ray.origin - sphere.centre;
  const T a = dot(u, u);
  const T half_b = dot(u, f);
  const T r_sq = sphere.radius * sphere.radius;
  // b^2 - 4ac = 4a (r^2 - |l|^2), l = f - (u.f / u.u) u the centre's offset from the
  // line: the two |f|^2 terms cancel in the algebra instead of in the arithmetic.
  const geom::Vec3<T> l = f - (half_b / a) * u;
  return {a, T(2) * half_b, dot(f, f) - r_sq, T(4) * a * (r_sq - dot(l, l))};
}

template <class T>
constexpr SphereHit<T> textbook_roots(const SphereQuadratic<T>& quad, T t_min = T(0)) {
  if (!(quad.discriminant >= T(0))) return {};  // no real root (or NaN); 0 is a tangent
  using std::sqrt;
  const T s = sqrt(quad.discriminant);
  const T two_a = T(2) * quad.a;
  // a > 0 and s >= 0, so the first root is the smaller one, also after rounding.
  return nearest_ahead((-quad.b - s) / two_a, (-quad.b + s) / two_a, t_min);
}

template <class T>
constexpr SphereHit<T> press_roots(const SphereQuadratic<T>& quad, T t_min = T(0)) {
  if (!(quad.discriminant >= T(0))) return {};
  using std::sqrt;
  const T s = sqrt(quad.discriminant);
  // b and sign(b) sqrt(disc) have the same sign, so the sum never cancels; sign(0) = +1,
  // as Numerical Recipes' SIGN(1, b).
  const T q = -(quad.b + (quad.b < T(0) ? -s : s)) / T(2);
  // q == 0 only if b == 0 and disc == 0, hence c == 0: the double root t = 0 is not
  // ahead (an origin on the surface moving along it), for any t_min >= 0.
  if (q == T(0)) return {};
  const T x1 = q / quad.a, x2 = quad.c / q;
  // The two roots come in either order (q / a is the larger one when b < 0).
  return x1 <= x2 ? nearest_ahead(x1, x2, t_min) : nearest_ahead(x2, x1, t_min);
}

// ---------------------------------------------------------------------------
// The quadratic kernels.
template <class T>
constexpr SphereHit<T> sphere_naive(const geom::Ray<T>& ray, const geom::Sphere<T>& sphere,
                                    const Bounds<T>& bounds = {}) {
  return textbook_roots(textbook_quadratic(ray, sphere), bounds.t_min);
}

template <class T>
constexpr SphereHit<T> sphere_press(const geom::Ray<T>& ray, const geom::Sphere<T>& sphere,
                                    const Bounds<T>& bounds = {}) {
  return press_roots(textbook_quadratic(ray, sphere), bounds.t_min);
}

template <class T>
constexpr SphereHit<T> sphere_hearn_baker(const geom::Ray<T>& ray, const geom::Sphere<T>& sphere,
                                          const Bounds<T>& bounds = {}) {
  return textbook_roots(hearn_baker_quadratic(ray, sphere), bounds.t_min);
}

template <class T>
constexpr SphereHit<T> sphere_hearn_baker_press(const geom::Ray<T>& ray,
                                                const geom::Sphere<T>& sphere,
                                                const Bounds<T>& bounds = {}) {
  return press_roots(hearn_baker_quadratic(ray, sphere), bounds.t_min);
}

// Claims, checked by property tests, fuzz targets and every campaign.
// Every ray-sphere kernel here makes the same claims. t_accuracy_running: each kernel's t
// bound is its running error bound (kernels/running_error.hpp), which takes up every
// failure mode above as it happens in the case at hand: the discriminant's cancellation
// (its error against its own value), the near root's cancellation in -b + s or alpha - a,
// the rounding of f = p - centre, underflow.
inline constexpr Claim sphere_claims[] = {
    claims::finite_output, claims::generic_decisions, claims::inside_origin,
    claims::nearest_root,  claims::t_positive,        claims::grid_decisions,
    claims::grid_values,   claims::grid_boundaries,   claims::t_accuracy_running};

}  // namespace rayrobust::kernels
