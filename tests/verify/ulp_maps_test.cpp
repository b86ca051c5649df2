// ULP-grid maps: complete, crossed by the exact boundary, independent of the thread
// count, replayable at their centre, and showing some kernel wrong somewhere.
#include "rayrobust/verify/ulp_maps.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

#include "rayrobust/verify/campaign.hpp"
#include "rayrobust/verify/family.hpp"

namespace rv = rayrobust::verify;

namespace {

// The correct kernels, as the default campaign selects them, but the Bezier patch's: its map
// (whose certified oracle takes milliseconds a cell) has a test of its own, below.
std::vector<std::string> default_kernels() {
  std::vector<std::string> out;
  for (const auto& v : rv::all_variants(false))
    if (!std::string_view(v.name).starts_with("bezier.")) out.emplace_back(v.name);
  return out;
}

const std::vector<rv::UlpMap>& default_maps() {
  static const auto maps = rv::compute_ulp_maps(default_kernels(), {"float", "double"}, 2);
  return maps;
}

std::size_t count_code(const rv::UlpMap& m, rv::Outcome o) {
  const auto k = std::find(rv::ulp_map_legend.begin(), rv::ulp_map_legend.end(), o) -
                 rv::ulp_map_legend.begin();
  return std::size_t(std::count(m.codes.begin(), m.codes.end(), char('0' + k)));
}

std::string label(const rv::UlpMap& m) { return m.map + " " + m.kernel + " " + m.scalar; }

}  // namespace

// Each test runs in its own process under ctest, and the maps take about a second
// and a half of CPU: checks that need the same maps share a test.
TEST(UlpMaps, DefaultCampaignHasEveryMapCompleteInOrder) {
  const auto& maps = default_maps();
  // 3 triangle kernels x 2 maps + 5 sphere kernels x 1 map, in float and double.
  ASSERT_EQ(maps.size(), (3u * 2 + 5) * 2);
  EXPECT_EQ(label(maps[0]), "triangle_edge triangle.buss float");
  EXPECT_EQ(label(maps[1]), "triangle_edge triangle.buss double");
  EXPECT_EQ(label(maps[6]), "triangle_vertex triangle.buss float");
  EXPECT_EQ(label(maps.back()), "sphere_grazing sphere.hearn_baker_press double");
  for (const auto& m : maps) {
    ASSERT_EQ(m.codes.size(), std::size_t(rv::ulp_map_size) * rv::ulp_map_size) << label(m);
    EXPECT_TRUE(std::all_of(m.codes.begin(), m.codes.end(), [](char c) {
      return c >= '0' && c < char('0' + rv::ulp_map_legend.size());
    })) << label(m);
    const auto j = rv::ulp_map_json(m);
    EXPECT_EQ(j.at("width").get<int>() * j.at("height").get<int>(), int(m.codes.size()));
    std::uint64_t total = 0;
    for (const auto& [name, n] : j.at("counts").items()) total += n.get<std::uint64_t>();
    EXPECT_EQ(total, m.codes.size()) << label(m);
  }
}

// The exact boundary crosses every map: each has a hit region and a miss region.
TEST(UlpMaps, EveryMapHasAHitAndAMissRegion) {
  constexpr std::size_t region = 1000;  // cells: a region, not a stray cell
  for (const auto& m : default_maps()) {
    EXPECT_GE(count_code(m, rv::Outcome::correct_hit), region) << label(m);
    EXPECT_GE(count_code(m, rv::Outcome::correct_miss), region) << label(m);
  }
}

TEST(UlpMaps, DoNotDependOnTheThreadCount) {
  const auto one = rv::compute_ulp_maps(default_kernels(), {"float", "double"}, 1);
  const auto& two = default_maps();
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k)
    EXPECT_EQ(rv::ulp_map_json(one[k]), rv::ulp_map_json(two[k])) << label(one[k]);
}

// The recorded centre case, replayed through its family's checker, gives the outcome
// the map recorded at cell (128, 128).
void expect_centre_replays(const std::vector<rv::UlpMap>& maps) {
  for (const auto& m : maps) {
    const auto* family = rv::find_family(m.base_case.at("family").get<std::string>());
    ASSERT_NE(family, nullptr) << label(m);
    std::ostringstream out;
    family->replay(m.base_case, out);
    const std::size_t centre = std::size_t(m.size / 2);
    const char code = m.codes[centre * std::size_t(m.size) + centre];
    const std::string expected(rv::to_string(rv::ulp_map_legend[std::size_t(code - '0')]));
    std::istringstream lines(out.str());
    std::string outcome;
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(m.kernel + ": ", 0) != 0) continue;
      const auto arrow = line.find("  -> ");
      ASSERT_NE(arrow, std::string::npos) << line;
      outcome = line.substr(arrow + 5, line.find(',', arrow) - arrow - 5);
    }
    EXPECT_EQ(outcome, expected) << label(m) << "\n" << out.str();
  }
}
TEST(UlpMaps, CentreCaseReplaysToTheRecordedOutcome) { expect_centre_replays(default_maps()); }

// The Bezier patch's silhouette map, 64 x 64 (its oracle takes some milliseconds a cell at a
// silhouette): complete, crossed by the exact boundary (a region of exact hits, where the ray
// dips into the dome, and one of exact misses, over it), the same at 1 and 2 threads, its
// centre replayable, and some kernel wrong somewhere in float.
TEST(UlpMaps, BezierSilhouetteMap) {
  const std::vector<std::string> kernels = {"bezier.newton", "bezier.subdivision",
                                            "bezier.clipping"};
  const auto maps = rv::compute_ulp_maps(kernels, {"float", "double"}, 2);
  ASSERT_EQ(maps.size(), 6u);
  EXPECT_EQ(label(maps[0]), "bezier_silhouette bezier.newton float");
  EXPECT_EQ(label(maps[5]), "bezier_silhouette bezier.clipping double");
  constexpr std::size_t region = 60;  // cells of 4096
  std::size_t wrong_in_float = 0;
  for (const auto& m : maps) {
    ASSERT_EQ(m.size, 64) << label(m);
    ASSERT_EQ(m.codes.size(), 64u * 64u) << label(m);
    EXPECT_EQ(rv::ulp_map_json(m).at("width"), 64) << label(m);
    // By the exact answer (at a silhouette a kernel may miss, or hit, every cell: in double
    // subdivision misses every hit and clipping hits every miss).
    const std::size_t hits =
        count_code(m, rv::Outcome::correct_hit) + count_code(m, rv::Outcome::false_miss) +
        count_code(m, rv::Outcome::wrong_root) + count_code(m, rv::Outcome::no_convergence);
    const std::size_t misses =
        count_code(m, rv::Outcome::correct_miss) + count_code(m, rv::Outcome::false_hit);
    EXPECT_GE(hits, region) << label(m);
    EXPECT_GE(misses, region) << label(m);
    EXPECT_EQ(rv::ulp_map_json(rv::ulp_map_from_json(rv::ulp_map_json(m))), rv::ulp_map_json(m));
    if (m.scalar == "float")
      for (const auto o :
           {rv::Outcome::false_hit, rv::Outcome::false_miss, rv::Outcome::wrong_root})
        wrong_in_float += count_code(m, o);
  }
  EXPECT_GT(wrong_in_float, 0u);
  expect_centre_replays(maps);
  const auto one = rv::compute_ulp_maps(kernels, {"float"}, 1);
  ASSERT_EQ(one.size(), 3u);
  for (std::size_t k = 0; k < one.size(); ++k)
    EXPECT_EQ(rv::ulp_map_json(one[k]), rv::ulp_map_json(maps[2 * k])) << label(one[k]);
}

// In float the maps show something: some kernel decides some cell wrongly.
TEST(UlpMaps, SomeKernelIsWrongSomewhereInFloat) {
  std::size_t wrong = 0;
  for (const auto& m : rv::compute_ulp_maps(default_kernels(), {"float"}, 2))
    for (const auto o : {rv::Outcome::false_hit, rv::Outcome::false_miss, rv::Outcome::wrong_root,
                         rv::Outcome::nonfinite})
      wrong += count_code(m, o);
  EXPECT_GT(wrong, 0u);
}

// A campaign maps only its selected kernels of the two families, and none when asked.
TEST(UlpMaps, CampaignMapsItsSelectedKernels) {
  rv::CampaignConfig cfg;
  cfg.cases_per_class = 1;
  cfg.kernels = {"triangle.moller_trumbore", "sphere.naive", "plane.ray"};
  cfg.classes = {"generic"};
  cfg.scalars = {"float"};
  cfg.threads = 2;
  const auto r = rv::run_campaign(cfg);
  ASSERT_EQ(r.ulp_maps.size(), 3u);  // two triangle maps, one sphere map
  EXPECT_EQ(label(r.ulp_maps[0]), "triangle_edge triangle.moller_trumbore float");
  EXPECT_EQ(label(r.ulp_maps[1]), "triangle_vertex triangle.moller_trumbore float");
  EXPECT_EQ(label(r.ulp_maps[2]), "sphere_grazing sphere.naive float");
  const auto j = rv::results_json(cfg, r);
  ASSERT_EQ(j.at("ulp_maps").size(), 3u);
  EXPECT_EQ(j.at("ulp_maps")[0].at("kernel"), "triangle.moller_trumbore");

  cfg.ulp_maps = false;
  EXPECT_TRUE(rv::results_json(cfg, rv::run_campaign(cfg)).at("ulp_maps").empty());
}

// results.json holds a map's cells run-length encoded (schema 3); the reader gives back
// the same cells and refuses anything else.
TEST(UlpMaps, RunsRoundTripAndRefuseMalformedCells) {
  EXPECT_EQ(rv::ulp_map_runs("00022"), "3a2c");
  EXPECT_EQ(rv::ulp_map_codes("3a2c", 5), "00022");
  rv::UlpMap m;
  m.map = "triangle_edge";
  m.kernel = "k.v";
  m.scalar = "double";
  m.i_axis = "x";
  m.j_axis = "y";
  m.base_case = {{"family", "triangle"}};
  m.step = "one ULP of the direction";
  const std::size_t cells = std::size_t(rv::ulp_map_size) * rv::ulp_map_size;
  for (std::size_t c = 0; c < cells; ++c)
    m.codes += char('0' + (c < 3 * cells / 4 ? c / 1000 % 2 : c % rv::ulp_map_legend.size()));
  const auto j = rv::ulp_map_json(m);
  EXPECT_FALSE(j.contains("codes"));
  EXPECT_EQ(rv::ulp_map_from_json(j).codes, m.codes);
  EXPECT_EQ(rv::ulp_map_json(rv::ulp_map_from_json(j)), j);
  for (const char* bad : {"", "3a", "0a5a", "3a2z", "a", "3", "3a-2c", "99999999a"})
    EXPECT_THROW(rv::ulp_map_codes(bad, 5), std::invalid_argument) << bad;
  auto wrong_size = j;
  wrong_size["width"] = rv::ulp_map_size / 2;
  EXPECT_THROW(rv::ulp_map_from_json(wrong_size), std::invalid_argument);
}
