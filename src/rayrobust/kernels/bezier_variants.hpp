// The ray-Bezier patch variants (see registry.hpp). The kernels take no Bounds: no epsilon
// policy is defined for them (a t_min or an edge tolerance of a patch would be a parameter
// of their final steps, not of one test).
#pragma once

#include "rayrobust/kernels/bezier.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

// Tessellation at 4 x 4 and 16 x 16 quads.
template <class T>
constexpr BezierHit<T> bezier_tessellate4(const geom::Ray<T>& ray, const geom::BezierPatch<T>& b) {
  return bezier_tessellate<T, 4>(ray, b);
}
template <class T>
constexpr BezierHit<T> bezier_tessellate16(const geom::Ray<T>& ray, const geom::BezierPatch<T>& b) {
  return bezier_tessellate<T, 16>(ray, b);
}
// The deliberately wrong forms (their defects are documented at the enums).
template <class T>
constexpr BezierHit<T> bezier_newton_outside_domain(const geom::Ray<T>& ray,
                                                    const geom::BezierPatch<T>& b) {
  return bezier_newton<T, BezierNewtonDefect::outside_domain>(ray, b);
}
template <class T>
constexpr BezierHit<T> bezier_subdivision_corner_bbox(const geom::Ray<T>& ray,
                                                      const geom::BezierPatch<T>& b) {
  return bezier_subdivision<T, BezierSubdivisionDefect::corner_bbox>(ray, b);
}

inline constexpr PlainVariant<BezierHit, geom::BezierPatch> bezier_variants[] = {
    {"bezier.newton", RAYROBUST_PLAIN(bezier_newton), bezier_newton_claims},
    {"bezier.subdivision", RAYROBUST_PLAIN(bezier_subdivision), bezier_subdivision_claims},
    {"bezier.clipping", RAYROBUST_PLAIN(bezier_clipping), bezier_clipping_claims},
    {"bezier.tessellate4", RAYROBUST_PLAIN(bezier_tessellate4), bezier_tessellate_claims},
    {"bezier.tessellate16", RAYROBUST_PLAIN(bezier_tessellate16), bezier_tessellate_claims},
};

inline constexpr PlainVariant<BezierHit, geom::BezierPatch> bezier_wrong_variants[] = {
    {"bezier.wrong.newton_outside_domain", RAYROBUST_PLAIN(bezier_newton_outside_domain),
     bezier_newton_claims, "bezier.newton",
     "a converged root kept wherever its (u, v) lies: a root of the polynomial surface beyond "
     "the patch's square is a hit",
     "bezier_domain"},
    {"bezier.wrong.corner_bbox", RAYROBUST_PLAIN(bezier_subdivision_corner_bbox),
     bezier_subdivision_claims, "bezier.subdivision",
     "sub-patches culled by the box of their four corners only, which a bulging patch leaves",
     "bezier_no_cull_miss"},
};

}  // namespace rayrobust::kernels
