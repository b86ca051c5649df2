// The triangle generators draw vertex order uniformly (triangle_generators.cpp,
// `relabel`): relabelling every generated case once more in a fixed way (each triangle
// rotated by one place, or the whole mesh's orientation flipped) must leave every correct
// kernel's leak, false-hit and false-miss counts in the mesh classes within sampling
// noise. Before the vertex order was drawn, the shared vertex was always v0 and the shared
// edge always v0 v1, and a kernel's score could depend on that habit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "rayrobust/verify/campaign.hpp"
#include "rayrobust/verify/families/triangle.hpp"
#include "support/order_noise.hpp"

namespace rv = rayrobust::verify;
namespace rk = rayrobust::kernels;

namespace {

using rayrobust::test::Discordant;
using rayrobust::test::expect_within_noise;

struct Counts {
  Discordant leak, false_hit, false_miss;
};

template <class T>
using Relabel = void (*)(rv::TriangleCase<T>&);

template <class T>
void identity(rv::TriangleCase<T>&) {}
template <class T>
void rotate(rv::TriangleCase<T>& c) {
  for (std::size_t i = 0; i < c.count; ++i) {
    auto& t = c.triangles[i];
    t = {t.v1, t.v2, t.v0};
  }
}
template <class T>
void flip(rv::TriangleCase<T>& c) {
  for (std::size_t i = 0; i < c.count; ++i) std::swap(c.triangles[i].v1, c.triangles[i].v2);
}

void add(Counts& c, rv::Outcome as_generated, rv::Outcome relabelled) {
  c.leak.add(as_generated == rv::Outcome::leak, relabelled == rv::Outcome::leak);
  c.false_hit.add(as_generated == rv::Outcome::false_hit, relabelled == rv::Outcome::false_hit);
  c.false_miss.add(as_generated == rv::Outcome::false_miss, relabelled == rv::Outcome::false_miss);
}

template <class T>
void expect_order_free(const char* scalar) {
  constexpr std::uint64_t cases = 20000;
  const Relabel<T> relabels[] = {&identity<T>, &rotate<T>, &flip<T>};
  const char* names[] = {"as generated", "rotated", "flipped"};
  for (const std::string cls : {"shared_edge", "shared_vertex"}) {
    constexpr std::size_t n_kernels = std::size(rk::triangle_variants);
    Counts counts[n_kernels][3];
    for (std::uint64_t i = 0; i < cases; ++i) {
      rv::Outcome as_generated[n_kernels];
      for (std::size_t r = 0; r < 3; ++r) {
        auto c = rv::TriangleSpec::generate<T>(rv::default_seed, cls, i);
        relabels[r](c);
        const auto truth = rv::TriangleSpec::judge(c, false);
        for (std::size_t k = 0; k < n_kernels; ++k) {
          const auto o =
              rv::TriangleSpec::classify(truth, rv::TriangleSpec::run(rk::triangle_variants[k], c))
                  .outcome;
          if (r == 0) as_generated[k] = o;
          add(counts[k][r], as_generated[k], o);
        }
      }
    }
    for (std::size_t k = 0; k < n_kernels; ++k)
      for (std::size_t r = 1; r < 3; ++r) {
        const std::string what = std::string(rk::triangle_variants[k].name) + ", " + scalar + ", " +
                                 cls + ", " + names[r] + ": ";
        expect_within_noise(counts[k][r].leak, what + "leaks");
        expect_within_noise(counts[k][r].false_hit, what + "false hits");
        expect_within_noise(counts[k][r].false_miss, what + "false misses");
      }
  }
}

TEST(TriangleGenerators, VertexOrderDoesNotMoveMeshCountsFloat) {
  expect_order_free<float>("float");
}
TEST(TriangleGenerators, VertexOrderDoesNotMoveMeshCountsDouble) {
  expect_order_free<double>("double");
}

}  // namespace

namespace {
// axis_lattice's premise and power (triangle_generators.cpp, the claim axis_decisions): the
// ray runs along an axis, every vertex minus the origin is exact in T, and in a fair share of
// cases an edge function of those exact differences rounds to zero in T while its exact value
// is not zero: the sign only the exact recomputation restores. A generator that lost that
// share would leave axis_decisions unable to see a kernel that skips the recomputation.
template <class T>
void expect_axis_lattice_loses_signs() {
  constexpr std::uint64_t cases = 2000;
  std::uint64_t lost = 0;
  for (std::uint64_t i = 0; i < cases; ++i) {
    const auto c = rv::TriangleSpec::generate<T>(1, "axis_lattice", i);
    const auto& d = c.ray.direction;
    const int zeros = (d.x == 0) + (d.y == 0) + (d.z == 0);
    ASSERT_EQ(zeros, 2) << "case " << i << ": not an axis ray";
    const std::size_t kz = rayrobust::geom::max_dimension(d);
    const std::size_t kx = (kz + 1) % 3, ky = (kx + 1) % 3;
    const auto& t = c.triangles[0];
    rayrobust::geom::Vec3<T> p[3];
    const rayrobust::geom::Vec3<T> v[3] = {t.v0, t.v1, t.v2};
    for (std::size_t j = 0; j < 3; ++j) {
      const auto diff = v[j] - c.ray.origin;
      for (std::size_t a = 0; a < 3; ++a)
        ASSERT_EQ(double(diff[a]), double(v[j][a]) - double(c.ray.origin[a]))
            << "case " << i << ": a difference rounds";
      p[j] = rayrobust::geom::permute(diff, kx, ky, kz);
    }
    bool lost_here = false;
    for (std::size_t j = 0; j < 3; ++j) {
      const auto& a = p[(j + 1) % 3];
      const auto& b = p[(j + 2) % 3];
      const T plain = a.x * b.y - a.y * b.x;
      const T exact = rayrobust::fp::difference_of_products_exact(a.x, b.y, a.y, b.x);
      lost_here = lost_here || (plain == T(0) && exact != T(0));
    }
    lost += lost_here;
  }
  EXPECT_GE(lost, cases / 10) << "edge functions whose sign rounds away: " << lost;
}
}  // namespace

TEST(TriangleGenerators, AxisLatticeLosesEdgeFunctionSignsFloat) {
  expect_axis_lattice_loses_signs<float>();
}
TEST(TriangleGenerators, AxisLatticeLosesEdgeFunctionSignsDouble) {
  expect_axis_lattice_loses_signs<double>();
}
