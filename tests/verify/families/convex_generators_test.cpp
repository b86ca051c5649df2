// The convex generators draw face order uniformly (convex_generators.cpp, shuffle_faces):
// listing every generated polyhedron's faces once more in a fixed other order (reversed,
// or rotated by one place) must leave every correct kernel's false-hit, false-miss and
// wrong-root counts within sampling noise, in every class. A kernel's score must not
// depend on which face the generator lists first. The check has power: the seed's printed
// test, which depends on face order, changes answers case by case under reordering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "rayrobust/verify/campaign.hpp"
#include "rayrobust/verify/families/convex.hpp"
#include "support/order_noise.hpp"

namespace rv = rayrobust::verify;
namespace rk = rayrobust::kernels;

namespace {

using rayrobust::test::Discordant;
using rayrobust::test::expect_within_noise;

template <class T>
using Reorder = void (*)(rv::ConvexCase<T>&);

template <class T>
void reverse_faces(rv::ConvexCase<T>& c) {
  const auto n = static_cast<std::ptrdiff_t>(rv::ConvexSpec::face_count(c.poly));
  std::reverse(c.poly.normal.begin(), c.poly.normal.begin() + n);
  std::reverse(c.poly.offset.begin(), c.poly.offset.begin() + n);
}
template <class T>
void rotate_faces(rv::ConvexCase<T>& c) {
  const auto n = static_cast<std::ptrdiff_t>(rv::ConvexSpec::face_count(c.poly));
  if (n < 2) return;
  std::rotate(c.poly.normal.begin(), c.poly.normal.begin() + 1, c.poly.normal.begin() + n);
  std::rotate(c.poly.offset.begin(), c.poly.offset.begin() + 1, c.poly.offset.begin() + n);
}

template <class T>
void expect_order_free(const char* scalar) {
  constexpr std::uint64_t cases = 4000;
  const Reorder<T> reorders[] = {&reverse_faces<T>, &rotate_faces<T>};
  const char* names[] = {"reversed", "rotated"};
  const rv::Outcome kinds[] = {rv::Outcome::false_hit, rv::Outcome::false_miss,
                               rv::Outcome::wrong_root};
  const char* kind_names[] = {"false hits", "false misses", "wrong roots"};
  // The seed's printed fmax/bmin test (convex.wrong.seed_printed) depends on face order:
  // reordering moves its answers case by case (so these counts can move at all), and with
  // the order drawn uniformly its counts too stay within noise.
  const auto* order_dependent = &rk::convex_wrong_variants[0];
  ASSERT_EQ(order_dependent->name, "convex.wrong.seed_printed");
  std::uint64_t moved = 0;
  for (const auto cls : rv::ConvexSpec::classes) {
    std::vector<const rk::BoundedVariant<rk::ConvexHit, rayrobust::geom::ConvexPolyhedron>*>
        variants;
    for (const auto& v : rk::convex_variants) variants.push_back(&v);
    variants.push_back(order_dependent);
    for (const auto* vp : variants) {
      const auto& v = *vp;
      Discordant d[2][3];
      for (std::uint64_t i = 0; i < cases; ++i) {
        const auto c = rv::ConvexSpec::generate<T>(rv::default_seed, cls, i);
        const auto truth = rv::ConvexSpec::judge(c, false);
        const auto as_generated =
            rv::ConvexSpec::classify(truth, rv::ConvexSpec::run(v, c)).outcome;
        for (std::size_t r = 0; r < 2; ++r) {
          auto reordered = c;
          reorders[r](reordered);
          const auto o = rv::ConvexSpec::classify(rv::ConvexSpec::judge(reordered, false),
                                                  rv::ConvexSpec::run(v, reordered))
                             .outcome;
          for (std::size_t k = 0; k < 3; ++k) d[r][k].add(as_generated == kinds[k], o == kinds[k]);
          if (vp == order_dependent) moved += (o != as_generated);
        }
      }
      for (std::size_t r = 0; r < 2; ++r)
        for (std::size_t k = 0; k < 3; ++k)
          expect_within_noise(d[r][k], std::string(v.name) + ", " + scalar + ", " +
                                           std::string(cls) + ", " + names[r] + ": " +
                                           kind_names[k]);
    }
  }
  EXPECT_GT(moved, 0u) << "reordering faces moved no answer of the order-dependent kernel";
}

TEST(ConvexGenerators, FaceOrderDoesNotMoveOutcomeCountsFloat) {
  expect_order_free<float>("float");
}
TEST(ConvexGenerators, FaceOrderDoesNotMoveOutcomeCountsDouble) {
  expect_order_free<double>("double");
}

}  // namespace
