// What an oracle says about one ray and one triangle, in plain types that both
// oracles (CGAL and Boost.Multiprecision) produce and the verifier reads.
//
// Semantics (DESIGN.md): the ray is {p + t u : t > 0}, u of any length; the triangle
// is closed. Inputs are doubles read exactly; float cases are widened losslessly.
#pragma once

#include <array>
#include <climits>
#include <limits>
#include <string>

namespace rayrobust::oracle {

enum class Decision { miss, hit, boundary };

// Why an answer is on the boundary (either kernel answer is accepted there).
enum class BoundaryKind {
  none,
  edge,        // the exact hit point is on an edge (one barycentric is zero)
  vertex,      // ... on a vertex (two are zero)
  coplanar,    // the ray lies in the triangle's plane and meets the triangle
  origin,      // the origin lies on the triangle: t* = 0, excluded by t > 0
  degenerate,  // the triangle has zero area (a sphere zero radius, a ray zero direction)
  tangent,     // the ray touches a quadric surface at one point (a double root)
};

const char* to_string(Decision d);
const char* to_string(BoundaryKind k);

// Margin bucket of an exactly zero margin.
inline constexpr int zero_margin_bucket = INT_MIN;

// Which stage of the filter (filter.hpp) settled an answer: the double intervals, the
// ring (the quantities exact without division, then intervals an ulp wide, and exact
// signs at rounding midpoints) or the rationals.
enum class Stage : unsigned char { interval, ring, rational };
const char* to_string(Stage s);

// Why an oracle that refines without end (the bezier family's certified subdivision) answered
// boundary without deciding: none (it decided, an exact boundary included), width (it reached
// its precision limit: a root within 2^-60 of the domain's boundary, a box at the width
// limit) or budget (it spent its work budget: an unresolved case). The campaign counts them
// per class (verify/oracle_stats.hpp), so a report says how often the oracle's limits, not
// the geometry, made a boundary.
enum class Limit : unsigned char { none, width, budget };

// What every family's verdict holds (the family headers state what each field means
// for that family, and add their own fields).
struct VerdictCore {
  Decision decision = Decision::miss;
  BoundaryKind boundary = BoundaryKind::none;
  int margin_bucket = zero_margin_bucket;
  double margin = 0;  // display only
  // The answer's t correctly rounded (round to nearest, ties to even); NaN when the
  // answer has no point.
  double t_double = 0;
  float t_float = 0;
  // The other root (or end of the interval), correctly rounded, that a kernel taking
  // the wrong one would return; NaN when there is none.
  double other_double = 0;
  float other_float = 0;
  // True when the interval filter decided everything asked for, without exact
  // arithmetic.
  bool filter_decided = false;
  // The stage that settled the decision and margin, and the one that settled everything
  // asked for (the roundings of t and the rest); rounded_by is never earlier.
  Stage decided_by = Stage::rational;
  Stage rounded_by = Stage::rational;
  // Where the answer is a boundary the oracle could not refine past (Limit).
  Limit limit = Limit::none;
};

// The verdict of an oracle that clips the ray's line to the interval I = [lo, hi] of t
// where it is inside, one pair of planes at a time (a box's slabs, a polyhedron's
// faces). The family's verdict adds which plane a hit goes through.
struct SlabVerdict : VerdictCore {
  bool entering = false;  // for hits: the origin is outside (t = lo), else t = hi
  // Filled only when exact strings are requested: lo and hi as reduced fractions ("p/q",
  // or "p" when q == 1); when they stay empty, the family's verdict says.
  std::string lo_exact, hi_exact;
};

// A verdict before its decision procedure runs: no t and no other root until one is
// set.
template <class Verdict>
Verdict fresh() {
  Verdict v;
  v.t_double = v.other_double = std::numeric_limits<double>::quiet_NaN();
  v.t_float = v.other_float = std::numeric_limits<float>::quiet_NaN();
  return v;
}

// The exact verdict.
//
// Margin: a signed, scale-free distance from the decision boundary, positive on the
// hit side. With b = the minimum exact barycentric of the line's plane hit,
// s = |u.n| / (|u| |n|) the sine of the angle between ray and plane, and
// o = |n.(v0 - p)| / (|n| L) the origin's distance to the plane relative to the
// longest edge L:
//   hit (b > 0, t > 0):            margin = +min(b, o, s)
//   miss, plane hit outside:       margin = -min(|b|, s)          (t > 0)
//   miss, plane hit behind:        margin = -min(max(o, |b| if b < 0), s)   (t < 0)
//   miss, parallel off the plane:  margin = -o
//   boundary, coplanar miss:       margin = 0
// The bucket is floor(log2 |margin|), computed exactly (sqrt terms through their
// squares); the double `margin` is for display only.
// t_double and t_float: the exact t correctly rounded, for hits and for boundary answers
// that have a point (edge, vertex, origin); NaN otherwise. A triangle has one plane hit,
// no other root: other_double and other_float stay NaN.
constexpr std::array<double, 3> nan3() {
  constexpr double n = std::numeric_limits<double>::quiet_NaN();
  return {n, n, n};
}
constexpr std::array<float, 3> nan3f() {
  constexpr float n = std::numeric_limits<float>::quiet_NaN();
  return {n, n, n};
}
struct TriangleVerdict : VerdictCore {
  // Sign of u . n, n = (v1 - v0) x (v2 - v0): which side the ray comes from (0 when
  // parallel or degenerate). Meshes use it to tell a leak from a silhouette.
  int facing = 0;
  // Barycentrics of the plane hit (b0, b1, b2 for v0, v1, v2), rounded to double
  // (for display: the primary oracle's may be an interval's midpoint).
  std::array<double, 3> barycentric{};
  // The same correctly rounded to double and to float, for the answers that have t (hits,
  // edge, vertex and origin boundaries) where t in that scalar is requested; NaN otherwise.
  // What the barycentric_accuracy claim judges a kernel's barycentrics against.
  std::array<double, 3> b_double = nan3();
  std::array<float, 3> b_float = nan3f();
  // Filled only when asked for: exact t and barycentrics as reduced "p/q" strings.
  std::string t_exact;
  std::array<std::string, 3> barycentric_exact;
  // Where the ray crosses the plane ahead (t > 0): the exact buckets of the margin's terms
  // s and o, for the policy claim tolerance_widens (verify/families/triangle.hpp). The
  // primary oracle only; crosses_ahead false (and the buckets zero_margin_bucket) otherwise.
  bool crosses_ahead = false;
  int sine_bucket = zero_margin_bucket;
  int origin_bucket = zero_margin_bucket;
};

// What the caller needs beyond the decision and margin.
struct Request {
  bool t_double = true;  // the correctly rounded double t (forces exact arithmetic on hits)
  bool t_float = true;   // the correctly rounded float t
  bool exact_strings = false;
  // The first stage to try (tests and benchmarks start later to judge a stage alone);
  // exact strings always come from the rationals.
  Stage from = Stage::interval;
};

}  // namespace rayrobust::oracle
