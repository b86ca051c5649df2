// Two patches sharing a boundary curve, judged as one surface (the shared_boundary classes of
// the bezier and bilinear families): the union's verdict from its patches' verdicts, written
// once for every patch family's verdict type.
#pragma once

#include <cmath>
#include <limits>

#include "oracle/verdict.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::verify {

// A case's surface in a patch family: one patch, or (shared_boundary) two that share a
// boundary curve, the second's edge u = 0 the first's u = 1, the same control points bit for
// bit. The pair is the union of the two closed patches: a ray through the shared curve meets
// it.
template <template <class> class Patch, class T>
struct PatchPair {
  Patch<T> first, second;
  bool pair = false;
};
template <class U, template <class> class Patch, class T>
PatchPair<Patch, U> convert(const PatchPair<Patch, T>& s) {
  // Unqualified: the patch's own convert (namespace geom) is found by argument-dependent
  // lookup where the pair is converted, whichever patch header came first.
  return {convert<U>(s.first), convert<U>(s.second), s.pair};
}

// The union's verdict from its patches' (the primary's, or the independent check's): the
// nearest of their hits and boundary points ahead; a point of the shared curve, a boundary of
// both patches at one t, is a hit of the union (margin 0: the ray through the seam, a meet that
// a watertight pair of kernels must hit); a boundary of one patch alone stays one.
// `through_seam` is set for those, and for the union's hits within 2^-20 of the seam that are
// well conditioned: on the seam's side of the patch hit (u > 1/2 on the first, u < 1/2 on the
// second), away from the curve's ends, the ray at least 2^-4 (as a sine) off the surface
// (`steep(out, on_first)`, each family's measure of it), and no second crossing within t / 16
// (a sliver the two patches fold into, which chords may rightly miss): there a miss is a leak.
// `add_counts(out, a, b)` sums the family's per-verdict counts (roots, points) into out.
// Verdict has decision, boundary, t_double, t_float, other_double, other_float,
// margin_bucket, margin, delta_bucket, u, v and through_seam.
template <class Verdict, class AddCounts, class Steep>
Verdict patch_union(const Verdict& a, const Verdict& b, bool float_t, AddCounts&& add_counts,
                    Steep&& steep) {
  using oracle::BoundaryKind;
  using oracle::Decision;
  const auto t_of = [&](const Verdict& v) { return float_t ? double(v.t_float) : v.t_double; };
  // A point ahead: a hit, or an edge or vertex boundary whose t the primary rounded.
  const auto has_point = [&](const Verdict& v) {
    return (v.decision == Decision::hit ||
            (v.decision == Decision::boundary &&
             (v.boundary == BoundaryKind::edge || v.boundary == BoundaryKind::vertex))) &&
           std::isfinite(t_of(v));
  };
  // A boundary without a point (tangent, coplanar, origin, degenerate, or an edge whose t
  // was not rounded) decides the union.
  for (const auto* v : {&a, &b})
    if (v->decision == Decision::boundary && !has_point(*v)) return *v;
  if (!has_point(a) && !has_point(b)) {
    Verdict out = a.margin_bucket <= b.margin_bucket ? a : b;  // two misses: the nearer
    add_counts(out, a, b);
    return out;
  }
  const bool a_first = has_point(a) && (!has_point(b) || t_of(a) <= t_of(b));
  Verdict out = a_first ? a : b;
  const Verdict& other = a_first ? b : a;
  const double own_next = float_t ? double(out.other_float) : out.other_double;
  add_counts(out, a, b);
  if (has_point(other)) {
    out.other_double = other.t_double;
    out.other_float = other.t_float;
  }
  if (out.decision == Decision::boundary) {
    // The seam: both patches' boundary at one t is the union's hit, at margin 0.
    if (other.decision == Decision::boundary && t_of(other) == t_of(out)) {
      out.decision = Decision::hit;
      out.boundary = BoundaryKind::none;
      out.margin_bucket = oracle::zero_margin_bucket;
      out.margin = 0;
      out.through_seam = true;
      out.other_double = std::numeric_limits<double>::quiet_NaN();
      out.other_float = std::numeric_limits<float>::quiet_NaN();
    }
    return out;
  }
  const bool seam_side = a_first ? out.u > 0.5 : out.u < 0.5;
  const double t = t_of(out);
  bool sliver = false;
  for (const double next : {own_next, has_point(other) ? t_of(other) : own_next})
    sliver = sliver || (std::isfinite(next) && std::abs(next - t) < std::abs(t) / 16);
  out.through_seam = out.delta_bucket <= -20 && seam_side && out.v > 0x1p-10 &&
                     out.v < 1 - 0x1p-10 && steep(out, a_first) && !sliver;
  return out;
}

}  // namespace rayrobust::verify
