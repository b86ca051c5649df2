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
};

struct Claim {
  std::string_view name;
  std::string_view statement;
  unsigned forbidden;               // Artefact bits
  std::string_view classes;         // comma-separated class names, or "*" for every class
  int min_margin_log2 = INT_MIN;    // INT_MIN: at every margin, exact boundary included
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

// Sphere kernels: a ray starting inside the sphere hits its far side. The margin is the
// origin's normalised depth (r^2 - |p - c|^2) / r^2 (oracle/sphere_verdict.hpp).
inline constexpr Claim inside_origin{
    "inside_origin", "no false miss when the ray starts inside, |margin| >= 2^-10", false_miss,
    "inside_origin", -10};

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
}  // namespace claims

}  // namespace rayrobust::kernels
