// Tests for rayrobust/fma/fma_twins.hpp: every correct variant has an FMA twin with its
// claims, the twins really come from another build (some input tells them apart bit for
// bit), and every twin runs through a campaign. Without FMA on this CPU (or in this
// build) the twins must be absent, and the tests that run them are skipped.
#include "rayrobust/fma/fma_twins.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>

#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/verify/campaign.hpp"
#include "rayrobust/verify/family.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::fma {
namespace {

namespace rv = rayrobust::verify;
using geom::Vec3;

bool same_claims(const kernels::VariantInfo& a, const kernels::VariantInfo& b) {
  return std::ranges::equal(a.claims, b.claims, [](const auto& x, const auto& y) {
    return x.name == y.name && x.statement == y.statement && x.forbidden == y.forbidden &&
           x.classes == y.classes && x.min_margin_log2 == y.min_margin_log2;
  });
}

TEST(FmaTwins, EveryCorrectVariantHasAnFmaTwinWithItsClaims) {
  for (const auto* family : rv::families()) {
    const auto variants = family->variants();
    const auto named = [&](const std::string& name) {
      const auto it = std::ranges::find(variants, name, &kernels::VariantInfo::name);
      return it == variants.end() ? nullptr : &*it;
    };
    for (const auto& v : variants) {
      if (!v.build.empty()) {
        EXPECT_EQ(v.build, build_tag) << v.name;
        EXPECT_TRUE(available()) << v.name << " offered where the twins cannot run";
        const std::string name(v.name);
        ASSERT_TRUE(name.ends_with(name_suffix)) << name;
        const auto* plain = named(name.substr(0, name.size() - name_suffix.size()));
        ASSERT_NE(plain, nullptr) << name << " is the twin of no variant";
        EXPECT_TRUE(plain->build.empty()) << name;
        continue;
      }
      if (v.deliberately_wrong() || !available()) continue;
      const auto* twin = named(std::string(v.name) + std::string(name_suffix));
      ASSERT_NE(twin, nullptr) << v.name << " has no FMA twin";
      EXPECT_EQ(twin->build, build_tag);
      EXPECT_FALSE(twin->deliberately_wrong());
      EXPECT_TRUE(same_claims(v, *twin)) << twin->name << " claims otherwise than " << v.name;
    }
  }
  if (!available()) GTEST_SKIP() << unavailable_reason() << " (checked: no family offers a twin)";
}

// The plain and the FMA build of `kernel` on random cases from make_case, until their
// answers differ in some bit; returns the number of cases tried, or 0.
template <class Kernel, class MakeCase>
int cases_until_they_differ(Kernel plain, Kernel twin, MakeCase make_case) {
  std::mt19937_64 rng(20240611);
  constexpr int max_tries = 100000;
  for (int i = 1; i <= max_tries; ++i) {
    const auto [ray, shape] = make_case(rng);
    if (!test::same_bits(plain(ray, shape), twin(ray, shape))) return i;
  }
  return 0;
}

template <class T>
Vec3<T> random_point(std::mt19937_64& rng) {
  std::uniform_real_distribution<T> u(T(-1), T(1));
  return {u(rng), u(rng), u(rng)};
}

// A ray from a random point towards a random point near the triangle's centroid: most
// cases hit, so that t and the barycentrics are compared too.
template <class T>
auto triangle_case(std::mt19937_64& rng) {
  const geom::Triangle<T> tri{random_point<T>(rng), random_point<T>(rng), random_point<T>(rng)};
  const Vec3<T> aim = T(1) / T(3) * (tri.v0 + tri.v1 + tri.v2) + T(0.1) * random_point<T>(rng);
  const Vec3<T> origin = T(4) * random_point<T>(rng);
  return std::pair{geom::Ray<T>{origin, aim - origin}, tri};
}

template <class T>
auto sphere_case(std::mt19937_64& rng) {
  const geom::Sphere<T> sphere{random_point<T>(rng), T(0.5)};
  const Vec3<T> origin = T(4) * random_point<T>(rng);
  const Vec3<T> aim = sphere.centre + T(0.4) * random_point<T>(rng);
  return std::pair{geom::Ray<T>{origin, aim - origin}, sphere};
}

template <class T>
void expect_twins_differ() {
  SCOPED_TRACE(fp::scalar_name<T>);
  const auto& mt = kernels::triangle_variants[1];
  ASSERT_EQ(mt.name, "triangle.moller_trumbore");
  const int triangle_tries = cases_until_they_differ(
      mt.kernel<T>(), twins<kernels::triangle_variants>[1].template kernel<T>(), triangle_case<T>);
  EXPECT_GT(triangle_tries, 0) << "moller_trumbore and its FMA twin agree bit for bit";
  const auto& naive = kernels::sphere_variants[1];
  ASSERT_EQ(naive.name, "sphere.naive");
  const int sphere_tries = cases_until_they_differ(
      naive.kernel<T>(), twins<kernels::sphere_variants>[1].template kernel<T>(), sphere_case<T>);
  EXPECT_GT(sphere_tries, 0) << "sphere.naive and its FMA twin agree bit for bit";
  std::printf("%s: first difference after %d triangle and %d sphere cases\n", fp::scalar_name<T>,
              triangle_tries, sphere_tries);
}

TEST(FmaTwins, AreCompiledDifferently) {
  if (!available()) GTEST_SKIP() << unavailable_reason();
  expect_twins_differ<float>();
  expect_twins_differ<double>();
}

// Every twin, in every class of its family and both scalars, through the campaign: each
// resolves its FMA-built kernel (the layouts agree) and is judged like its original.
TEST(FmaTwins, EveryTwinRunsInACampaign) {
  if (!available()) {
    EXPECT_THROW(rv::select_kernels({"*@fma"}), rv::SelectionError);
    GTEST_SKIP() << unavailable_reason();
  }
  rv::CampaignConfig cfg;
  cfg.cases_per_class = 16;
  cfg.kernels = rv::select_kernels({"*", false, true});
  for (const auto* f : rv::families())
    for (auto c : f->classes())
      if (std::ranges::find(cfg.classes, c) == cfg.classes.end()) cfg.classes.emplace_back(c);
  const auto r = rv::run_campaign(cfg);
  std::size_t twin_tallies = 0, plain_tallies = 0;
  for (const auto& t : r.tallies) {
    EXPECT_EQ(t.cases, cfg.cases_per_class) << t.kernel;
    (t.kernel.ends_with(name_suffix) ? twin_tallies : plain_tallies) += 1;
  }
  EXPECT_GT(twin_tallies, 0u);
  EXPECT_EQ(twin_tallies, plain_tallies);
}

}  // namespace
}  // namespace rayrobust::fma
