// A claim is what a kernel promises, stated beside it and checked by the verifier:
// "no outcome in `forbidden`, in the classes listed, at |margin| >= 2^min_margin_log2".
// The kernels layer only states claims; src/rayrobust/verify evaluates them.
#pragma once

#include <climits>
#include <string_view>

namespace rayrobust::kernels {

enum Artefact : unsigned {
  false_hit = 1u << 0,
  false_miss = 1u << 1,
  leak = 1u << 2,
  nonfinite = 1u << 3,
  wrong_root = 1u << 4,
  self_hit = 1u << 5,        // a secondary ray hits the surface it left
  lost_contact = 1u << 6,    // a genuine nearby hit skipped by a policy
  no_convergence = 1u << 7,  // an iterative kernel gave up on a hit
};

struct Claim {
  std::string_view name;
  std::string_view statement;
  unsigned forbidden;  // Artefact bits
  // Comma-separated entries: a class name (that class of every family), "family:class"
  // (that family's class only), or "*" for every class.
  std::string_view classes;
  int min_margin_log2 = INT_MIN;  // INT_MIN: at every margin, exact boundary included
  // An accuracy claim (forbidden = 0) names the tally counters it is checked on instead of
  // outcomes: `<counter>.checked`, the correct hits the kernel's derived error bound was
  // evaluated on (covered classes, |margin| at least min_margin_log2), and
  // `<counter>.exceeded`, those whose error passed it.
  std::string_view counter{};
  // A policy's claim may scale its margin with the policy's parameter: evaluated on a tally
  // swept at parameter p, the claim holds at |margin| >= max(2^min_margin_log2,
  // param_margin * p) (0: no scaling).
  double param_margin = 0;
};

namespace claims {
// Every kernel: finite input never yields a hit with a non-finite t or barycentric.
inline constexpr Claim finite_output{
    "finite_output", "a hit from finite input has finite t and barycentrics", nonfinite, "*"};

// Decisions on well-conditioned cases: the class `generic` keeps the ray origin
// within a few triangle sizes, so a margin of 2^-10 is far beyond float rounding.
inline constexpr Claim generic_decisions{
    "generic_decisions", "no false hit or false miss on generic cases with |margin| >= 2^-10",
    false_hit | false_miss, "generic", -10};

// Watertightness (Woop, Benthin, Wald, JCGT 2013): no ray through a shared edge or
// vertex of a mesh passes between its triangles.
inline constexpr Claim watertight{
    "watertight", "no ray through a shared edge or shared vertex passes between the triangles",
    leak, "shared_edge,shared_vertex"};

// Exact decisions for axis rays (Woop, Benthin, Wald, JCGT 2013, sec. 3: the shear of a ray
// along an axis is exact, and an edge function that rounds to zero is recomputed with its
// sign exact): on axis_lattice, whose coordinates and their differences are exact, the
// kernel decides every ray as the exact test does, at every margin (exact boundaries
// accept either answer). The argument is beside the class's generator
// (verify/families/triangle_generators.cpp).
inline constexpr Claim axis_decisions{
    "axis_decisions",
    "no false hit or false miss, at any margin, for axis rays on exact lattice triangles",
    false_hit | false_miss, "axis_lattice"};

// Sphere kernels: a ray starting inside the sphere hits its far side. The margin is the
// origin's normalised depth (r^2 - |p - c|^2) / r^2 (oracle/sphere_verdict.hpp).
inline constexpr Claim inside_origin{"inside_origin",
                                     "no false miss when the ray starts inside, |margin| >= 2^-10",
                                     false_miss, "inside_origin", -10};

// Sphere kernels: with the origin outside and the sphere ahead, the answer is the near
// root, not the far one. The margin is the smaller of the normalised discriminant
// 1 - (d / r)^2, d the distance from the centre to the line, and (|p - c|^2 - r^2) / r^2.
// Not claimed for far_origin and extreme_scale: there the quadratic's discriminant
// loses all its digits (far origins) or underflows (tiny scales), the computed roots
// merge, and even correct kernels return a t nearer the far root. The campaign
// measures that (first run: every sphere kernel in float, naive and press in double).
inline constexpr Claim nearest_root{
    "nearest_root",
    "never the far root when the near one is ahead, on generic, grazing and inside_origin "
    "cases with |margin| >= 2^-10",
    wrong_root, "generic,grazing,inside_origin", -10};
// Ray-plane and line-plane kernels: decisions away from the generic class, where the
// margin (oracle/plane_verdict.hpp) is the sine of the angle between u and the plane
// (and, for the ray, the origin's relative distance to the plane). Not claimed for
// extreme_scale: subnormal coordinates underflow u.n to zero (parallel: a false miss)
// and t overflows (reported as a miss).
inline constexpr Claim plane_decisions{
    "plane_decisions",
    "no false hit or false miss on parallel_plane and far_origin cases with |margin| >= 2^-10",
    false_hit | false_miss, "parallel_plane,far_origin", -10};

// Ray-plane and line-plane kernels: a hit is at the plane's intersection, i.e. its t is
// within a factor of two of the exact t* (the checker's wrong_root: the sign wrong, or
// a different point such as the mirror plane's). At |margin| >= 2^-10 t's relative error
// is about 3 epsilon 2^10 from u.n, plus the cancellation in d - p.n, which these
// classes bound by keeping the origin off the plane (at least a tenth of its distance
// from the plane's point of reference, or exactly on it); the line's margin does not
// measure that, so the claim is scoped to these classes.
inline constexpr Claim plane_point{
    "plane_point",
    "a hit's t is within a factor of 2 of the exact t on generic, parallel_plane and "
    "far_origin cases with |margin| >= 2^-10",
    wrong_root, "generic,parallel_plane,far_origin", -10};
// Rays in, or near, the plane of a face (parallel_plane) are decided as well as any
// other once their margin is 2^-10 or more: the margin includes the sine of the angle
// between the ray and the deciding plane (a triangle's, oracle/verdict.hpp; each face of
// a convex polyhedron, oracle/convex_verdict.hpp). An exactly parallel face with the
// origin off its plane must impose nothing or reject the whole line, never divide by
// zero. Triangle kernels claim it too: a threshold on the determinant that does not scale
// with the triangle (Moller-Trumbore's published EPSILON) breaks it.
inline constexpr Claim parallel_decisions{
    "parallel_decisions",
    "no false hit or false miss on parallel_plane cases with |margin| >= 2^-10",
    false_hit | false_miss, "parallel_plane", -10};
// Triangle kernels: decisions do not depend on the scene's scale while every product
// the kernel forms stays normal. wide_scale scales generic cases by 2^-k .. 2^k, k chosen
// so that cubes of the scale (determinants, t's numerators) stay normal in the scalar
// (verify/families/triangle_generators.cpp: float 36, double 335); extreme_scale goes
// past that, into the range where products underflow to zero and a false miss is every
// kernel's honest answer (there only finite_output is claimed). A threshold that does
// not scale with the triangle (an absolute epsilon on the determinant) breaks it; so does
// a fourth power of the scale (the squared length of a normal, a Gram determinant), which
// is why buss (whose barycentric vectors divide by a Gram determinant) does not claim it.
// Ray-plane and line-plane kernels claim it on their wide_scale (origin, direction and
// normal scaled apart, verify/families/plane_generators.cpp): the decisions that
// plane_decisions leaves out at extreme_scale, where u . n underflows, are claimed over
// the whole range in which it stays normal; an absolute epsilon on u . n breaks it.
inline constexpr Claim scaled_decisions{
    "scaled_decisions",
    "no false hit or false miss on wide_scale cases (every product normal) with |margin| >= "
    "2^-10",
    false_hit | false_miss, "wide_scale", -10};
// Accuracy: a correct hit's t within the kernel's own error bound, derived from an error
// analysis of the kernel and evaluated per case from its condition (moller_trumbore:
// kernels/triangle.hpp, moller_trumbore_t_error_ulps; the plane and line kernels:
// kernels/plane.hpp; convex.kay_kajiya: kernels/convex.hpp), not fitted to observed
// errors. Checked where the standard model of floating point holds, i.e. not on
// extreme_scale or near_overflow (products underflow or overflow there), at
// |margin| >= 2^-10.
inline constexpr Claim t_accuracy{
    "t_accuracy",
    "a correct hit's t error is within the kernel's derived bound (ULPs, per case) on every "
    "class but extreme_scale and near_overflow, |margin| >= 2^-10",
    0,
    "generic,near_edge,near_vertex,parallel_plane,far_origin,shared_edge,shared_vertex,"
    "wide_scale,inside_origin",
    -10,
    "t_accuracy"};
// The same for the barycentrics of a triangle kernel's correct hit (b_i the weight of v_i),
// against the exact ones correctly rounded: |b_i' - b_i| within the kernel's derived bound
// (absolute, per case and barycentric), in units of the ULP of max(|b_i|, 2^-10) (the
// tally's parameter error), on the same classes and margins as t_accuracy.
inline constexpr Claim b_accuracy{
    "b_accuracy",
    "a correct hit's barycentrics are within the kernel's derived bounds (per case and "
    "vertex) on every class but extreme_scale, |margin| >= 2^-10",
    0,
    "generic,near_edge,near_vertex,parallel_plane,far_origin,shared_edge,shared_vertex,"
    "wide_scale",
    -10,
    "b_accuracy"};
// The same two claims for the kernels whose derived bound is their running error bound
// (kernels/running_error.hpp: the kernel's own code evaluated with a bound on each rounding,
// underflow included): sphere, quadric and cylinder kernels, and buss. That analysis does
// not rest on the standard model's no-underflow assumption, so it is checked on every class
// (where a value overflows no bound follows, and the case is not counted), at
// |margin| >= 2^-10; same counters (t_accuracy, b_accuracy).
inline constexpr Claim t_accuracy_running{
    "t_accuracy_running",
    "a correct hit's t error is within the kernel's running error bound (ULPs, per case) on "
    "every class, |margin| >= 2^-10",
    0,
    "*",
    -10,
    "t_accuracy"};
inline constexpr Claim b_accuracy_running{
    "b_accuracy_running",
    "a correct hit's barycentrics are within the kernel's running error bounds (per case and "
    "vertex) on every class, |margin| >= 2^-10",
    0,
    "*",
    -10,
    "b_accuracy"};
// The ray's contract (every kernel's header: a ray is {p + t u : t > 0}): a reported hit's
// t is > 0, whatever the exact answer: at an exact boundary too, where either decision is
// accepted, a hit at t <= 0 is not (it is the surface the ray leaves). The one exception is
// a correct hit whose exact t, positive, rounds to 0 in the scalar (it underflows): its t is
// that rounding. Counted over every hit (counters t_positive.checked / .exceeded), every
// class, every margin. Not claimed by line kernels, whose hits are anywhere on the line.
inline constexpr Claim t_positive{"t_positive",
                                  "every reported hit has t > 0 (the ray's contract; 0 only for "
                                  "a hit whose exact t rounds to 0), at every margin and class",
                                  0,
                                  "*",
                                  INT_MIN,
                                  "t_positive"};
// Every kernel, on the class `grid` of every family (verify/sample/grid.hpp): small dyadic
// lattice inputs, chosen so that every operation the family's kernels perform is exact.
// There a kernel's arithmetic is the exact arithmetic of its formula, so its decisions are
// the exact ones at every nonzero margin, and at exact boundaries where its tests are
// inclusive (a ray exactly through a shared edge or vertex of a flat lattice mesh hits it:
// no leak, whatever the kernel's watertightness in rounded arithmetic). A strict test where
// the formula's is inclusive, a wrong sign or a wrong term shows here at once.
inline constexpr Claim grid_decisions{
    "grid_decisions",
    "no false hit, false miss, wrong root or leak on grid cases (every operation exact), at "
    "every margin",
    false_hit | false_miss | wrong_root | leak, "grid"};
// The same cases' values: a correct hit's t, and its surface parameters (a triangle's
// barycentrics), are exactly the exact ones correctly rounded (which are exact: dyadic and
// short), and the part of the surface it names is the oracle's (a polyhedron's face; where
// the ray enters or leaves through an edge, the lowest index of its faces, the kernels'
// convention). A t moved by one ULP, or scaled by 1 + k epsilon, breaks it; so does a face
// index taken from the wrong face or the last of tied ones. Counted over every correct hit
// (counters grid_values.checked / .exceeded: error > 0 ULPs, or another part).
inline constexpr Claim grid_values{"grid_values",
                                   "a correct hit's t and surface parameters are exact, and it "
                                   "names the oracle's face, on grid cases (0 ULPs)",
                                   0,
                                   "grid",
                                   INT_MIN,
                                   "grid_values"};
// The kernels' boundary convention, on the same cases: a ray exactly through an edge or a
// vertex (a triangle's, a box's, a polyhedron's), the rim of a cylinder, or tangent to a
// curved surface, at t > 0, is a hit at the exact t. Every kernel here tests inclusively
// (a barycentric >= 0, an edge function not of the other sign, t_near <= t_far, a
// discriminant >= 0), so in exact arithmetic it hits there; a strict test where the
// formula's is inclusive misses. Likewise a ray whose origin lies exactly on a solid's
// surface, heading into it, leaves it at the far end, which the kernels report (t > 0
// excludes only the origin itself). Exact boundaries elsewhere accept either answer; here
// the convention is the kernel's own. Counted over the grid cases whose exact answer is
// such a boundary (counters grid_boundaries.checked / .exceeded).
inline constexpr Claim grid_boundaries{"grid_boundaries",
                                       "on grid cases, a ray exactly through an edge, vertex, "
                                       "rim or tangent point ahead hits it, and one starting on "
                                       "a solid's surface into it hits the far end, at the "
                                       "exact t",
                                       0,
                                       "grid",
                                       INT_MIN,
                                       "grid_boundaries"};
// Bounding-volume kernels meant for culling (issue 14): a false hit costs a node visit, a
// false miss loses the ray. Conservative: every ray that meets the closed volume ahead is
// a hit, at every margin, exact boundaries included: a hit, a touch at an edge, a vertex
// or a flat box ahead, and an origin on the surface heading in (the truth's boundary_hit).
// Counted over those cases (counters conservative.checked / .exceeded). Not claimed on
// extreme_scale and near_overflow, where slab parameters (a ball's squared distances)
// underflow or overflow and Ize's bound (the ball's, kernels/bsphere.hpp), which assumes
// normal numbers, does not hold. The ball's zero radius (bsphere:degenerate) is a point:
// a ray exactly through it meets it.
inline constexpr Claim conservative{
    "conservative",
    "no false miss: a ray that meets the closed volume (box, ball, k-DOP) ahead is a hit, at every "
    "margin, exact touches included (not on extreme_scale and near_overflow)",
    0,
    "generic,grazing,parallel_plane,inside_origin,far_origin,grid,face_plane,edge_corner,"
    "flat_box,far_box,bsphere:degenerate,kdop:diagonal_edge",
    INT_MIN,
    "conservative"};
// On near_overflow (the case scaled so that products of its coordinates overflow, or come
// near it), an overflowed intermediate makes a miss, never a hit: every hit with |margin|
// >= 2^-10 is a true hit. Claimed by kernels whose every infinite or NaN intermediate
// ends in a miss, with the argument beside them (convex.kay_kajiya: with each face's
// p . n, u . n and gap finite, its comparisons are the exact ones up to the roundings the
// margin covers, as on generic cases; an infinite one returns a miss). A kernel that
// drops a face whose gap overflowed (d - p . n is infinite where p . n is, although the
// exact gap is finite) breaks it, as does one that skips a NaN parameter.
inline constexpr Claim overflow_no_false_hit{
    "overflow_no_false_hit",
    "no false hit on near_overflow cases with |margin| >= 2^-10 (overflow makes a miss)", false_hit,
    "near_overflow", -10};
// Ray-quadric kernels: directions in which the quadratic part vanishes exactly (planes,
// a cone's generator, a paraboloid's axis: a == 0, the linear root) or nearly (a tiny
// against b^2 / c, where the textbook near root (-b + sqrt(disc)) / 2a cancels to
// nothing and the far root is returned), and rays along a cylinder (a == b == 0). The
// margin is as in oracle/quadric_verdict.hpp. Claimed by quadric.stable only: the
// textbook roots break it (first run: about a tenth of the class is a wrong root).
inline constexpr Claim degenerate_directions{
    "degenerate_directions",
    "no false hit, false miss or wrong root on degenerate cases with |margin| >= 2^-10",
    false_hit | false_miss | wrong_root, "degenerate", -10};

// Whether a claim is checked against the kernel's own derived error bound (which the
// verifier knows only for its own kernels).
constexpr bool needs_derived_bound(const Claim& c) {
  return c.counter == t_accuracy.counter || c.counter == b_accuracy.counter;
}

// Every kernel claim, by which a claim is named from outside (a plugin's kernel,
// plugin/plugin.hpp).
inline constexpr const Claim* catalogue[] = {&finite_output,
                                             &generic_decisions,
                                             &watertight,
                                             &axis_decisions,
                                             &inside_origin,
                                             &nearest_root,
                                             &plane_decisions,
                                             &plane_point,
                                             &parallel_decisions,
                                             &scaled_decisions,
                                             &t_accuracy,
                                             &b_accuracy,
                                             &t_accuracy_running,
                                             &b_accuracy_running,
                                             &t_positive,
                                             &grid_decisions,
                                             &grid_values,
                                             &grid_boundaries,
                                             &overflow_no_false_hit,
                                             &degenerate_directions,
                                             &conservative};
}  // namespace claims

}  // namespace rayrobust::kernels
