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
