// The checker: runs one kernel and the oracle on one case and says what happened.
// The oracle's verdicts are computed once per case and shared by every kernel.
#pragma once

#include <climits>
#include <cmath>
#include <cstdint>
#include <vector>

#include "oracle/verdict.hpp"
#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/verify/outcome.hpp"
#include "rayrobust/verify/triangle_case.hpp"

namespace rayrobust::verify {

// The exact answer for a whole case (one triangle, or a mesh seen as one surface).
struct TriangleTruth {
  std::array<oracle::TriangleVerdict, max_mesh_triangles> verdicts;
  std::size_t count = 0;
  bool must_hit = false;  // a triangle is hit, or the point is on an edge or vertex shared by two
  bool may_hit = false;   // some answer is on a boundary
  // The mesh folds over as seen from the ray (its triangles face the ray with
  // different signs): the shared edge is a silhouette, and a miss there is a false
  // miss at the mesh's outline, not a leak through its surface.
  bool silhouette = false;
  double t_double = 0;    // the nearest exact t (hit or boundary point), correctly rounded
  float t_float = 0;
  // Signed margin of the case: for meshes, the largest of the triangles' margins
  // (compared by sign, then bucket), so a point near a shared edge has the small
  // margin of its distance from that edge.
  int margin_sign = 0;
  int margin_bucket = oracle::zero_margin_bucket;
  double margin = 0;
  bool filter_decided = true;  // every verdict decided by the interval filter
  bool input_finite = true;    // false: non-finite input, no exact answer exists

  template <class T>
  T t() const {
    if constexpr (std::is_same_v<T, float>) {
      return t_float;
    } else {
      return t_double;
    }
  }
};

template <fp::Scalar T>
TriangleTruth judge(const TriangleCase<T>& c, bool exact_strings = false);

// What a kernel said about a whole case: the nearest of its hits on the mesh.
template <fp::Scalar T>
struct KernelAnswer {
  bool hit = false;
  T t{}, b0{}, b1{}, b2{};
  int triangle = -1;
};

template <fp::Scalar T>
KernelAnswer<T> run_kernel(kernels::TriangleKernel<T> kernel, const TriangleCase<T>& c);

// The same with any callable kernel(ray, triangle) -> TriangleHit<T> (a bounded kernel
// with its bounds bound).
template <fp::Scalar T, class F>
KernelAnswer<T> run_kernel_with(F&& kernel, const TriangleCase<T>& c) {
  KernelAnswer<T> best;
  for (std::size_t i = 0; i < c.count; ++i) {
    const auto h = kernel(c.ray, c.triangles[i]);
    // A NaN t never compares less, so a non-finite hit is kept only when it is the
    // first; it is still reported.
    if (h.hit && (!best.hit || h.t < best.t || std::isnan(h.t))) {
      best = {true, h.t, h.b0, h.b1, h.b2, static_cast<int>(i)};
      if (std::isnan(h.t)) break;
    }
  }
  return best;
}

template <fp::Scalar T>
CaseResult classify(const TriangleTruth& truth, const KernelAnswer<T>& answer);

// The sign of a margin bucket comparison key: orders margins from most negative to
// most positive, with exact boundaries (zero) in the middle.
std::int64_t margin_key(int sign, int bucket);

}  // namespace rayrobust::verify
