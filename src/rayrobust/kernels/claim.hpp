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
}  // namespace claims

}  // namespace rayrobust::kernels
