#include "rayrobust/report/report_md.hpp"

#include <algorithm>
#include <climits>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "rayrobust/policy/policy.hpp"
#include "rayrobust/report/recommend.hpp"
#include "rayrobust/verify/campaign.hpp"
#include "rayrobust/verify/family.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/mesh_level.hpp"
#include "rayrobust/verify/oracle_stats.hpp"
#include "rayrobust/verify/secondary/secondary.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::report {

// The report reads what the verifier writes: its tallies, outcomes and schema.
using namespace rayrobust::verify;
namespace {

std::string str(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string("-");
}

std::string rate(std::uint64_t n, std::uint64_t of) {
  if (n == 0) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%llu (%.3g%%)", static_cast<unsigned long long>(n),
                100.0 * double(n) / double(of));
  return buf;
}

std::string pct(std::uint64_t n, std::uint64_t of) {
  if (of == 0) return "-";
  if (n == 0) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g%%", 100.0 * double(n) / double(of));
  return buf;
}

std::string percent_value(double x) { return percent_text(x, "0"); }

// A rate with its 95% Clopper-Pearson interval: "12 (0.12%) [0.06, 0.21]%".
std::string rate_ci(std::uint64_t n, std::uint64_t of) {
  const auto r = clopper_pearson(n, of);
  if (n == 0) return "0 [0, " + percent_value(r.hi) + "]";
  return std::to_string(n) + ": " + percent_value(r.value()) + " [" + percent_value(r.lo) + ", " +
         percent_value(r.hi) + "]";
}

std::uint64_t hist_total(const std::map<int, std::uint64_t>& h) {
  std::uint64_t total = 0;
  for (const auto& [bin, n] : h) total += n;
  return total;
}

// An upper bound, within 12.5%, on the ULP error below which a fraction q of the
// correct hits lie (the top of the histogram bin that reaches q).
std::string ulp_quantile(const std::map<int, std::uint64_t>& h, std::uint64_t max, double q) {
  const auto total = hist_total(h);
  if (total == 0) return "-";
  std::uint64_t seen = 0;
  for (const auto& [bin, n] : h) {
    seen += n;
    if (double(seen) >= q * double(total)) {
      const auto hi = std::min(ulp_bin_high(bin), max);
      return (bin < 8 ? "" : "<=") + std::to_string(hi);
    }
  }
  return "-";
}

std::uint64_t errors_of(const OutcomeCounts& c) {
  std::uint64_t e = 0;
  for (std::size_t o = 0; o < outcome_count; ++o)
    if (artefact_of(static_cast<Outcome>(o))) e += c[o];
  return e;
}

// Certainty radius: the smallest 2^k beyond which the kernel was never wrong.
std::string certainty_radius(const std::map<int, OutcomeCounts>& by_bucket) {
  int worst_bucket = INT_MIN;
  bool wrong_at_zero = false;
  for (const auto& [bucket, counts] : by_bucket) {
    if (!errors_of(counts) || bucket == no_margin_bucket) continue;
    if (bucket == INT_MIN)
      wrong_at_zero = true;
    else
      worst_bucket = std::max(worst_bucket, bucket);
  }
  if (worst_bucket == INT_MIN)
    return wrong_at_zero ? "0 (wrong only on exact boundaries)" : "never wrong";
  return "2^" + std::to_string(worst_bucket + 1);
}

// Each kernel's family and short label, from the results' kernel list: a built-in kernel's
// name starts with its family ("triangle.buss": label "buss"), a plugin's does not
// ("embree:mesh", its own label).
class KernelIndex {
 public:
  explicit KernelIndex(const nlohmann::json& r) {
    for (const auto& k : r.value("kernels", nlohmann::json::array()))
      if (k.contains("name") && k.contains("family") && k["name"].is_string() &&
          k["family"].is_string())
        family_[k["name"].get<std::string>()] = k["family"].get<std::string>();
  }
  std::string family(const std::string& kernel) const {
    const auto it = family_.find(kernel);
    return it != family_.end() ? it->second : kernel.substr(0, kernel.find('.'));
  }
  std::string label(const std::string& kernel) const {
    const std::string f = family(kernel);
    return kernel.rfind(f + ".", 0) == 0 ? kernel.substr(f.size() + 1) : kernel;
  }

 private:
  std::map<std::string, std::string> family_;
};

std::string policy_label(const Tally& t) {
  policy::Kind k = policy::Kind::none;
  policy::parse(t.policy, k);
  return policy::label({k, t.param});
}

// ns per test of (kernel, scalar) under no policy, from the file's timings.
std::map<std::pair<std::string, std::string>, double> kernel_ns(const nlohmann::json& r,
                                                                const std::vector<Tally>& tallies) {
  std::map<std::pair<std::string, std::string>, std::pair<double, std::uint64_t>> acc;
  // timings.kernels.ns_per_case: one per tally, in the tallies' order (schema 5).
  const nlohmann::json* ns = nullptr;
  if (r.contains("timings") && r["timings"].contains("kernels") &&
      r["timings"]["kernels"].is_object() && r["timings"]["kernels"].contains("ns_per_case") &&
      r["timings"]["kernels"]["ns_per_case"].is_array() &&
      r["timings"]["kernels"]["ns_per_case"].size() == tallies.size())
    ns = &r["timings"]["kernels"]["ns_per_case"];
  for (std::size_t i = 0; ns && i < tallies.size(); ++i) {
    const auto& t = tallies[i];
    if (t.policy != "none" || !(*ns)[i].is_number()) continue;
    auto& a = acc[{t.kernel, t.scalar}];
    a.first += (*ns)[i].get<double>() * double(t.cases);
    a.second += t.cases;
  }
  std::map<std::pair<std::string, std::string>, double> out;
  for (const auto& [key, a] : acc)
    if (a.second) out[key] = a.first / double(a.second);
  return out;
}

std::string ns_text(double ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ns < 10 ? "%.2f" : ns < 100 ? "%.1f" : "%.0f", ns);
  return buf;
}

// ---------------------------------------------------------------------------
struct Aggregate {
  std::string kernel, scalar;
  std::uint64_t cases = 0;
  OutcomeCounts outcomes{};
  std::map<int, OutcomeCounts> by_bucket;
  std::map<int, std::uint64_t> hist;
  std::uint64_t ulp_max = 0;
  std::map<int, std::uint64_t> param_hist;
  std::uint64_t param_max = 0;
  double ns = -1;
};

// "p99 / max" of the correct hits' surface parameter errors (the triangle's barycentrics),
// "-" where the tallies measured none.
std::string param_error_text(const std::map<int, std::uint64_t>& h, std::uint64_t max) {
  if (h.empty()) return "-";
  return ulp_quantile(h, max, 0.99) + " / " + std::to_string(max);
}

double error_rate(const Aggregate& a) {
  return double(errors_of(a.outcomes)) / double(std::max<std::uint64_t>(1, a.cases));
}

// The tallies without a policy merged per (kernel, scalar) over their classes, in the
// order the tallies name them, with each kernel's time per test.
std::vector<Aggregate> aggregates(const nlohmann::json& r, const std::vector<Tally>& tallies) {
  std::map<std::pair<std::string, std::string>, Aggregate> agg;
  std::vector<std::pair<std::string, std::string>> order;
  for (const auto& t : tallies) {
    if (t.policy != "none" || t.cls == "secondary") continue;
    const auto key = std::make_pair(t.kernel, t.scalar);
    if (!agg.count(key)) order.push_back(key);
    auto& a = agg[key];
    a.kernel = t.kernel;
    a.scalar = t.scalar;
    a.cases += t.cases;
    for (std::size_t o = 0; o < outcome_count; ++o) a.outcomes[o] += t.outcomes[o];
    for (const auto& [b, c] : t.by_bucket)
      for (std::size_t o = 0; o < outcome_count; ++o) a.by_bucket[b][o] += c[o];
    for (const auto& [bin, n] : t.ulp_histogram) a.hist[bin] += n;
    a.ulp_max = std::max(a.ulp_max, t.ulp_max);
    for (const auto& [bin, n] : t.param_histogram) a.param_hist[bin] += n;
    a.param_max = std::max(a.param_max, t.param_max);
  }
  const auto ns = kernel_ns(r, tallies);
  for (auto& [key, a] : agg) {
    const auto it = ns.find(key);
    if (it != ns.end()) a.ns = it->second;
  }
  std::vector<Aggregate> rows;
  for (const auto& key : order) rows.push_back(std::move(agg[key]));
  return rows;
}

std::set<std::string> wrong_kernels(const nlohmann::json& r) {
  std::set<std::string> wrong;
  if (r.contains("kernels") && r["kernels"].is_array())
    for (const auto& k : r["kernels"])
      if (k.value("deliberately_wrong", false)) wrong.insert(str(k, "name"));
  return wrong;
}

// The Pareto front within each family: no other variant is both faster and safer.
void mark_pareto(nlohmann::json& points) {
  for (auto& p : points) {
    bool dominated = false;
    for (const auto& q : points)
      if (&q != &p && q["family"] == p["family"] && q["ns"].get<double>() >= 0 &&
          q["ns"].get<double>() <= p["ns"].get<double>() &&
          q["error_rate"].get<double>() <= p["error_rate"].get<double>() &&
          (q["ns"].get<double>() < p["ns"].get<double>() ||
           q["error_rate"].get<double>() < p["error_rate"].get<double>()))
        dominated = true;
    p["pareto"] = !dominated && p["ns"].get<double>() >= 0;
  }
}

// The summary's columns, and one row of them: an aggregate of one kernel and scalar.
Table summary_table() {
  return Table{
      {"kernel", "scalar", "cases", "false hit", "false miss", "leak", "wrong root", "non-finite",
       "certainty radius", "t error p50", "p99", "max", "b error p99 / max", "ns per test"},
      {false, false, true, true, true, true, true, true, false, true, true, true, true, true},
      {}};
}
std::vector<std::string> summary_row(const Aggregate& a, bool wrong) {
  const auto& o = a.outcomes;
  return {"`" + a.kernel + "`" + (wrong ? " (wrong)" : ""),
          a.scalar,
          std::to_string(a.cases),
          rate_ci(o[size_t(Outcome::false_hit)], a.cases),
          rate_ci(o[size_t(Outcome::false_miss)], a.cases),
          rate_ci(o[size_t(Outcome::leak)], a.cases),
          rate_ci(o[size_t(Outcome::wrong_root)], a.cases),
          rate_ci(o[size_t(Outcome::nonfinite)], a.cases),
          certainty_radius(a.by_bucket),
          ulp_quantile(a.hist, a.ulp_max, 0.5),
          ulp_quantile(a.hist, a.ulp_max, 0.99),
          std::to_string(a.ulp_max),
          param_error_text(a.param_hist, a.param_max),
          a.ns >= 0 ? ns_text(a.ns) : "-"};
}

Section summary_section(const KernelIndex& ki, const nlohmann::json& r,
                        const std::vector<Tally>& tallies) {
  Section s{"summary", "Summary", {}};
  std::vector<Aggregate> rows = aggregates(r, tallies);
  const std::set<std::string> wrong = wrong_kernels(r);
  // Correct variants before deliberately wrong ones; within a family, safest first
  // (fewest wrong answers per case), then fastest.
  std::stable_sort(rows.begin(), rows.end(), [&](const Aggregate& a, const Aggregate& b) {
    const bool wa = wrong.count(a.kernel) > 0, wb = wrong.count(b.kernel) > 0;
    if (wa != wb) return wb;
    const auto fa = ki.family(a.kernel), fb = ki.family(b.kernel);
    if (fa != fb) return fa < fb;
    const double ea = error_rate(a), eb = error_rate(b);
    if (ea != eb) return ea < eb;
    return a.ns < b.ns;
  });
  s.blocks.push_back(Paragraph{
      "Every kernel variant and scalar over every class it ran (no policy). Counts with their "
      "rate and 95% Clopper-Pearson interval. *Certainty radius*: the smallest margin 2^k beyond "
      "which the kernel was never wrong. t error in ULPs of the scalar, for agreeing hits (p50 and "
      "p99 are upper bounds within 12.5%). *b error*: the same hits' barycentrics against the "
      "exact ones correctly rounded, in ULPs of max(|b|, 2^-10), the largest of the three. Time "
      "per test: the kernel alone, measured in the same run. Sorted within each family: safest "
      "first, then fastest."});
  Table t = summary_table();
  nlohmann::json points = nlohmann::json::array();
  for (const Aggregate& a : rows) {
    t.rows.push_back(summary_row(a, wrong.count(a.kernel) > 0));
    points.push_back({{"label", ki.label(a.kernel) + " " + a.scalar},
                      {"family", ki.family(a.kernel)},
                      {"scalar", a.scalar},
                      {"ns", a.ns},
                      {"error_rate", error_rate(a)}});
  }
  mark_pareto(points);
  s.blocks.push_back(t);
  s.blocks.push_back(Image{"pareto",
                           "robustness against speed: wrong answers per case against ns per test, "
                           "per family; the Pareto front is marked",
                           {{"kind", "pareto"}, {"points", points}}});
  return s;
}

Section family_section(const KernelIndex& ki, const std::vector<Tally>& tallies) {
  Section s{"families", "Per family", {}};
  s.blocks.push_back(Paragraph{
      "Outcomes per class, kernel and scalar, judged by the exact oracle. *boundary*: the exact "
      "answer lies on an edge, a vertex, the plane or t = 0, where either answer is accepted. "
      "*leak*: a ray through the interior of a mesh that the kernel lets through. The plots give "
      "the error rate against the margin bucket (the exact, scale-free distance from the decision "
      "boundary), one curve per variant and scalar."});
  std::map<std::string, std::vector<const Tally*>> by_family;
  for (const auto& t : tallies)
    if (t.policy == "none" && t.cls != "secondary") by_family[ki.family(t.kernel)].push_back(&t);
  for (auto& [family, list] : by_family) {
    std::stable_sort(list.begin(), list.end(), [](const Tally* a, const Tally* b) {
      return std::tie(a->cls, a->kernel, a->scalar) < std::tie(b->cls, b->kernel, b->scalar);
    });
    s.blocks.push_back(Heading{"Family `" + family + "`"});
    Table t{{"class", "kernel", "scalar", "cases", "false hit", "false miss", "leak", "wrong root",
             "non-finite", "boundary", "t error p50", "p99", "max", "certainty radius",
             "b error p99 / max"},
            {false, false, false, true, true, true, true, true, true, true, true, true, true, false,
             true},
            {}};
    nlohmann::json classes = nlohmann::json::object();
    for (const Tally* x : list) {
      const auto& o = x->outcomes;
      t.rows.push_back(
          {x->cls, "`" + x->kernel + "`", x->scalar, std::to_string(x->cases),
           rate(o[size_t(Outcome::false_hit)], x->cases),
           rate(o[size_t(Outcome::false_miss)], x->cases), rate(o[size_t(Outcome::leak)], x->cases),
           rate(o[size_t(Outcome::wrong_root)], x->cases),
           rate(o[size_t(Outcome::nonfinite)], x->cases),
           rate(o[size_t(Outcome::boundary)], x->cases),
           ulp_quantile(x->ulp_histogram, x->ulp_max, 0.5),
           ulp_quantile(x->ulp_histogram, x->ulp_max, 0.99), std::to_string(x->ulp_max),
           certainty_radius(x->by_bucket), param_error_text(x->param_histogram, x->param_max)});
      nlohmann::json series = {{"label", ki.label(x->kernel) + " " + x->scalar},
                               {"buckets", nlohmann::json::array()},
                               {"rates", nlohmann::json::array()}};
      for (const auto& [b, c] : x->by_bucket) {
        if (b == INT_MIN || b == no_margin_bucket) continue;
        std::uint64_t n = 0;
        for (auto v : c) n += v;
        if (!n) continue;
        series["buckets"].push_back(b);
        series["rates"].push_back(double(errors_of(c)) / double(n));
      }
      classes[x->cls].push_back(series);
    }
    s.blocks.push_back(t);
    s.blocks.push_back(
        Image{"margin_" + family,
              "`" + family + "`: error rate against margin bucket log2|margin|, per class",
              {{"kind", "margin"}, {"family", family}, {"classes", classes}}});
  }
  return s;
}

Section maps_section(const nlohmann::json& r) {
  Section s{"ulp-maps", "ULP-grid maps", {}};
  s.blocks.push_back(Paragraph{
      "After Kettner, Mehlhorn, Pion, Schirra and Yap, \"Classroom Examples of Robustness Problems "
      "in Geometric Computations\" (2004/2008): a ray aimed near an edge, a vertex, tangent to a "
      "sphere or along a Bezier patch's silhouette, its direction moved over a 256 x 256 grid "
      "(64 x 64 for the patch) of one-ULP steps; each cell is coloured by the kernel's answer "
      "against the exact one, so the shape of each kernel's failure region shows."});
  if (!r.contains("ulp_maps") || !r["ulp_maps"].is_array() || r["ulp_maps"].empty()) {
    s.blocks.push_back(
        Paragraph{"This results file has no ULP-grid maps (the campaign ran with `--no-maps`, "
                  "or without a triangle, sphere or bezier kernel)."});
    return s;
  }
  std::map<std::pair<std::string, std::string>, nlohmann::json> groups;
  std::vector<std::pair<std::string, std::string>> order;
  Table t{{"map", "kernel", "scalar", "cells", "false hit", "false miss", "wrong root", "boundary"},
          {false, false, false, true, true, true, true, true},
          {}};
  for (const auto& m : r["ulp_maps"]) {
    const auto key = std::make_pair(str(m, "map"), str(m, "scalar"));
    if (!groups.count(key)) order.push_back(key);
    // The plotter draws from the codes themselves, one digit per cell.
    auto drawn = m;
    drawn.erase("runs");
    drawn["codes"] = ulp_map_from_json(m).codes;
    groups[key].push_back(std::move(drawn));
    const auto& c = m.at("counts");
    const auto cells = whole_at<std::uint64_t>(m, "width") * whole_at<std::uint64_t>(m, "height");
    const auto get = [&](const char* k) { return c.value(k, std::uint64_t(0)); };
    t.rows.push_back({str(m, "map"), "`" + str(m, "kernel") + "`", str(m, "scalar"),
                      std::to_string(cells), rate(get("false_hit"), cells),
                      rate(get("false_miss"), cells), rate(get("wrong_root"), cells),
                      rate(get("boundary"), cells)});
  }
  s.blocks.push_back(t);
  for (const auto& key : order)
    s.blocks.push_back(
        Image{"ulpmap_" + key.first + "_" + key.second,
              "`" + key.first + "`, " + key.second + ": one cell per ULP step of the direction",
              {{"kind", "ulp_map"}, {"maps", groups[key]}}});
  return s;
}

// Per 10^6: n of `of`, as a rate per million rays.
std::string per_million(std::uint64_t n, std::uint64_t of) {
  if (of == 0) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%llu (%.4g)", static_cast<unsigned long long>(n),
                1e6 * double(n) / double(of));
  return buf;
}

// The mesh level (verify/mesh_level.hpp): only for results files that have it.
Section meshes_section(const nlohmann::json& r) {
  const auto& m = r.at("meshes");
  Section s{"meshes", "Meshes: acceleration structures", {}};
  s.blocks.push_back(Paragraph{
      "A ray meets a whole closed mesh through a structure: the exact nearest event over all "
      "triangles (CGAL's AABB tree in exact predicates, then the primary triangle oracle), the "
      "brute force of the triangle kernel over every triangle, and the structure's answer with a "
      "box test and the same kernel. The kernel's errors are the brute force against the exact "
      "answer: a *leak* is an exact crossing into or out of the volume that the brute force "
      "misses; a *sliver loss* the same where the next exact event is on a neighbouring "
      "triangle (the ray nicks a silhouette's fold, in and out: a watertight kernel may lose "
      "such a pair, never one crossing alone). The structure's errors are against the brute force: "
      "a *false cull* is a brute-force "
      "hit the structure misses, a *wrong nearest* a farther (or other) hit. Counts are given "
      "with their rate per 10^6 rays. The structures: a BVH (binned SAH, median split), a "
      "uniform grid walked by 3D-DDA, with one cell of margin round each triangle's cells and "
      "without (`grid.tight`), a k-d tree by SAH (`kd.sah`), an octree, a BSP tree by "
      "auto-partition over the triangles' planes (`bsp`), and a coarse grid whose cells hold "
      "BVHs (`grid_of_bvhs`); a grid's nodes per ray are its cells walked. For the k-d and BSP "
      "trees, `tight_pruning` is the classic front-to-back traversal (t_split compared as "
      "rounded, a ray in a split plane kept on one side), `nearest` the robust one."});
  // ns per ray by (scene, scalar, what) and build seconds by (scene, scalar, structure), from
  // the timings (which vary run to run; everything else here does not).
  std::map<std::vector<std::string>, double> ns, build_seconds;
  if (r.contains("timings") && r["timings"].contains("meshes")) {
    const auto& tm = r["timings"]["meshes"];
    for (const auto& t : tm.value("per_ray", nlohmann::json::array()))
      ns[{str(t, "scene"), str(t, "scalar"), str(t, "what")}] = t.value("ns_per_ray", 0.0);
    for (const auto& b : tm.value("builds", nlohmann::json::array()))
      build_seconds[{str(b, "scene"), str(b, "scalar"), str(b, "structure")}] =
          b.value("seconds", 0.0);
  }
  // The mean over the scenes of a timing, weighted by their rays.
  struct Mean {
    double sum = 0;
    std::uint64_t rays = 0;
    void add(double v, std::uint64_t n) { sum += v * double(n), rays += n; }
    std::string text() const {
      if (rays == 0) return "-";
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f", sum / double(rays));
      return buf;
    }
  };
  const auto rays_of = [](const nlohmann::json& tally) {
    std::uint64_t n = 0;
    for (const auto& row : tally.at("by_class")) n += row.at(0).get<std::uint64_t>();
    return n;
  };
  Table scenes{{"scene", "source", "triangles", "vertices"}, {false, false, true, true}, {}};
  for (const auto& sc : m.at("scenes"))
    scenes.rows.push_back({str(sc, "name"), str(sc, "source"),
                           std::to_string(whole_at<std::uint64_t>(sc, "triangles")),
                           std::to_string(whole_at<std::uint64_t>(sc, "vertices"))});
  s.blocks.push_back(scenes);
  // Kernels, over every scene and class.
  {
    std::map<std::pair<std::string, std::string>, std::array<std::uint64_t, 8>> sum;
    std::map<std::pair<std::string, std::string>, Mean> brute, exact;
    std::vector<std::pair<std::string, std::string>> order;
    std::set<std::string> libraries;
    for (const auto& t : m.at("kernels")) {
      const auto key = std::make_pair(str(t, "kernel"), str(t, "scalar"));
      if (!sum.count(key)) order.push_back(key);
      const bool library = t.value("library", false);
      if (library) libraries.insert(key.first);
      const std::vector<std::string> at{str(t, "scene"), str(t, "scalar")};
      const std::string what = (library ? "library " : "brute force ") + key.first;
      if (const auto it = ns.find({at[0], at[1], what}); it != ns.end())
        brute[key].add(it->second, rays_of(t));
      if (const auto it = ns.find({at[0], at[1], "exact"}); it != ns.end())
        exact[key].add(it->second, rays_of(t));
      auto& a = sum[key];
      for (const auto& row : t.at("by_class"))
        for (std::size_t i = 0; i < a.size() && i < row.size(); ++i)
          a[i] += row[i].get<std::uint64_t>();
    }
    s.blocks.push_back(Heading{"Triangle kernels: brute force against the exact answer"});
    if (!libraries.empty())
      s.blocks.push_back(Paragraph{
          "The libraries' scene kernels (marked *library*) answer each ray through their own "
          "structure over the whole mesh, built once per scene and scalar (its build in the ns "
          "per ray); their leaks are the kernel's and the structure's together. Failed rays: the "
          "library crashed, hung or returned an error (per 10^6 rays)."});
    Table k{{"kernel", "scalar", "rays", "exact crossings", "leaks", "sliver losses", "false hits",
             "failed rays", "kernel ns / ray", "exact ns / ray"},
            {false, false, true, true, true, true, true, true, true, true},
            {}};
    for (const auto& key : order) {
      const auto& a = sum[key];
      const std::string name =
          "`" + key.first + "`" + (libraries.count(key.first) ? " (*library*)" : "");
      // Crossings: inside a triangle, and through a shared edge (kernel_columns' last).
      k.rows.push_back({name, key.second, std::to_string(a[0]), std::to_string(a[1] + a[7]),
                        per_million(a[3], a[0]), per_million(a[5], a[0]), per_million(a[4], a[0]),
                        per_million(a[6], a[0]), brute[key].text(), exact[key].text()});
    }
    s.blocks.push_back(k);
  }
  // Structures, over every scene and class; the work per ray beside them.
  {
    std::map<std::vector<std::string>, std::array<std::uint64_t, 5>> sum;
    std::map<std::vector<std::string>, Mean> speed;
    std::vector<std::vector<std::string>> order;
    for (const auto& t : m.at("structures")) {
      const std::vector<std::string> key{str(t, "structure"), str(t, "box"), str(t, "kernel"),
                                         str(t, "traversal"), str(t, "scalar")};
      if (!sum.count(key)) order.push_back(key);
      const std::string label = StructureConfig{key[0], key[1], key[2], key[3]}.label();
      if (const auto it = ns.find({str(t, "scene"), key[4], label}); it != ns.end())
        speed[key].add(it->second, rays_of(t));
      auto& a = sum[key];
      for (const auto& row : t.at("by_class"))
        for (std::size_t i = 0; i < a.size() && i < row.size(); ++i)
          a[i] += row[i].get<std::uint64_t>();
    }
    s.blocks.push_back(Heading{"Structures against their brute force"});
    Table st{{"structure", "box test", "kernel", "traversal", "scalar", "false culls",
              "wrong nearest", "nodes / ray", "triangles / ray", "ns / ray"},
             {false, false, false, false, false, true, true, true, true, true},
             {}};
    for (const auto& key : order) {
      const auto& a = sum[key];
      char nodes[32], tests[32];
      std::snprintf(nodes, sizeof nodes, "%.1f", a[0] ? double(a[3]) / double(a[0]) : 0.0);
      std::snprintf(tests, sizeof tests, "%.1f", a[0] ? double(a[4]) / double(a[0]) : 0.0);
      st.rows.push_back({key[0], "`" + key[1] + "`", "`" + key[2] + "`", key[3], key[4],
                         per_million(a[1], a[0]), per_million(a[2], a[0]), nodes, tests,
                         speed[key].text()});
    }
    s.blocks.push_back(st);
  }
  // A per-class cell of rays, false culls and wrong nearest hits: their sum per 10^6 rays ("-"
  // for no ray).
  const auto losses_per_million = [](const std::array<std::uint64_t, 3>& n) {
    char b[32];
    if (n[0] == 0)
      std::snprintf(b, sizeof b, "-");
    else if (n[1] + n[2] == 0)
      std::snprintf(b, sizeof b, "0");
    else
      std::snprintf(b, sizeof b, "%.4g", 1e6 * double(n[1] + n[2]) / double(n[0]));
    return std::string(b);
  };
  // Per class, for the SAH BVH with the nearest traversal and the first kernel claiming
  // watertightness (else the first kernel): where each box test loses rays.
  {
    std::string kernel;
    for (const auto& t : m.at("structures")) {
      const std::string k = str(t, "kernel");
      if (kernel.empty()) kernel = k;
      if (k.find("watertight") != std::string::npos) {
        kernel = k;
        break;
      }
    }
    const auto& classes = m.at("classes");
    std::map<std::pair<std::string, std::string>, std::vector<std::array<std::uint64_t, 3>>> per;
    std::vector<std::pair<std::string, std::string>> order;
    for (const auto& t : m.at("structures")) {
      if (str(t, "structure") != "bvh.sah" || str(t, "traversal") != "nearest" ||
          str(t, "kernel") != kernel)
        continue;
      const auto key = std::make_pair(str(t, "box"), str(t, "scalar"));
      auto& rows = per[key];
      if (rows.empty()) order.push_back(key), rows.assign(classes.size(), {});
      for (std::size_t c = 0; c < rows.size() && c < t.at("by_class").size(); ++c)
        for (std::size_t i = 0; i < 3; ++i)
          rows[c][i] += t.at("by_class")[c].at(i).get<std::uint64_t>();
    }
    s.blocks.push_back(
        Heading{"Where box tests lose rays: false culls + wrong nearest per 10^6 "
                "rays, by class (bvh.sah, nearest, `" +
                kernel + "`)"});
    Table pc{{"box test", "scalar"}, {false, false}, {}};
    for (const auto& c : classes)
      pc.header.push_back(c.get<std::string>()), pc.numeric.push_back(true);
    for (const auto& key : order) {
      std::vector<std::string> row{"`" + key.first + "`", key.second};
      for (const auto& n : per[key]) row.push_back(losses_per_million(n));
      pc.rows.push_back(std::move(row));
    }
    s.blocks.push_back(pc);
  }
  // Per class, for every structure and traversal with the box test and kernel the level runs
  // its other traversals with (the first conservative box, the first watertight kernel): where
  // each structure's traversals lose rays.
  {
    std::string box, kernel;
    for (const auto& t : m.at("structures"))
      if (str(t, "traversal") == "tight_pruning") {
        box = str(t, "box"), kernel = str(t, "kernel");
        break;
      }
    const auto& classes = m.at("classes");
    std::map<std::vector<std::string>, std::vector<std::array<std::uint64_t, 3>>> per;
    std::vector<std::vector<std::string>> order;
    for (const auto& t : m.at("structures")) {
      if (box.empty() || str(t, "box") != box || str(t, "kernel") != kernel) continue;
      const std::vector<std::string> key{str(t, "structure"), str(t, "traversal"),
                                         str(t, "scalar")};
      auto& rows = per[key];
      if (rows.empty()) order.push_back(key), rows.assign(classes.size(), {});
      for (std::size_t c = 0; c < rows.size() && c < t.at("by_class").size(); ++c)
        for (std::size_t i = 0; i < 3; ++i)
          rows[c][i] += t.at("by_class")[c].at(i).get<std::uint64_t>();
    }
    if (!order.empty()) {
      s.blocks.push_back(
          Heading{"Where structures lose rays: false culls + wrong nearest per 10^6 "
                  "rays, by class (`" +
                  box + "`, `" + kernel + "`)"});
      Table pc{{"structure", "traversal", "scalar"}, {false, false, false}, {}};
      for (const auto& c : classes)
        pc.header.push_back(c.get<std::string>()), pc.numeric.push_back(true);
      for (const auto& key : order) {
        std::vector<std::string> row{key[0], key[1], key[2]};
        for (const auto& n : per[key]) row.push_back(losses_per_million(n));
        pc.rows.push_back(std::move(row));
      }
      s.blocks.push_back(pc);
    }
  }
  Table builds{{"scene", "scalar", "structure", "triangles", "nodes", "bytes", "build ms"},
               {false, false, false, true, true, true, true},
               {}};
  for (const auto& b : m.at("builds")) {
    const auto it = build_seconds.find({str(b, "scene"), str(b, "scalar"), str(b, "structure")});
    char ms[32] = "-";
    if (it != build_seconds.end()) std::snprintf(ms, sizeof ms, "%.2f", 1e3 * it->second);
    builds.rows.push_back({str(b, "scene"), str(b, "scalar"), str(b, "structure"),
                           std::to_string(whole_at<std::uint64_t>(b, "triangles")),
                           std::to_string(whole_at<std::uint64_t>(b, "nodes")),
                           std::to_string(whole_at<std::uint64_t>(b, "bytes")), ms});
  }
  s.blocks.push_back(Heading{"Structures: size and build time"});
  s.blocks.push_back(builds);
  Table claims{{"subject", "scalar", "claim", "held", "broken / tried"},
               {false, false, false, false, true},
               {}};
  for (const auto& c : m.at("claims"))
    claims.rows.push_back({"`" + str(c, "subject") + "`", str(c, "scalar"), str(c, "claim"),
                           c.at("held").get<bool>() ? "yes" : "**no**",
                           std::to_string(whole_at<std::uint64_t>(c, "broken")) + " / " +
                               std::to_string(whole_at<std::uint64_t>(c, "tried"))});
  s.blocks.push_back(Heading{"Claims"});
  s.blocks.push_back(claims);
  // The camera's images, one figure per scene and scalar.
  std::map<std::pair<std::string, std::string>, nlohmann::json> groups;
  std::vector<std::pair<std::string, std::string>> order;
  const std::size_t legend = m.at("image_legend").size();
  for (const auto& im : m.at("images")) {
    const auto key = std::make_pair(str(im, "scene"), str(im, "scalar"));
    if (!groups.count(key)) order.push_back(key);
    const auto size = whole_at<std::uint64_t>(im, "size");
    auto drawn = im;
    drawn.erase("runs");
    drawn["codes"] = ulp_map_codes(im.at("runs").get<std::string>(), size * size, legend);
    drawn["legend"] = m.at("image_legend");
    groups[key].push_back(std::move(drawn));
  }
  for (const auto& key : order)
    s.blocks.push_back(Image{
        "mesh_" + key.first + "_" + key.second,
        "`" + key.first + "`, " + key.second + ": the camera's rays, each pixel by its outcome",
        {{"kind", "mesh_image"}, {"images", groups[key]}}});
  return s;
}

Section distance_section(const KernelIndex& ki, const std::vector<Tally>& tallies) {
  Section s{"distance", "Distance from the origin", {}};
  s.blocks.push_back(Paragraph{
      "t error (ULPs, p99 / max) against the distance from the coordinate origin in sizes of the "
      "primitive (class `far_origin`, strata 10^1 .. 10^8), so the growth of the naive forms, or "
      "its absence, shows."});
  std::map<std::string, std::vector<const Tally*>> by_family;
  for (const auto& t : tallies)
    if (t.policy == "none" && t.cls == "far_origin" && !t.strata.empty())
      by_family[ki.family(t.kernel)].push_back(&t);
  if (by_family.empty())
    s.blocks.push_back(Paragraph{"This results file has no `far_origin` tallies."});
  for (const auto& [family, list] : by_family) {
    s.blocks.push_back(Heading{"`" + family + "`: t error against distance"});
    Table t{{"kernel", "scalar"}, {false, false}, {}};
    for (int d = 1; d <= 8; ++d) {
      t.header.push_back("10^" + std::to_string(d));
      t.numeric.push_back(true);
    }
    nlohmann::json series = nlohmann::json::array();
    for (const Tally* x : list) {
      std::vector<std::string> row{"`" + x->kernel + "`", x->scalar};
      nlohmann::json sj = {{"label", ki.label(x->kernel) + " " + x->scalar},
                           {"decades", nlohmann::json::array()},
                           {"p99", nlohmann::json::array()},
                           {"max", nlohmann::json::array()}};
      for (int d = 1; d <= 8; ++d) {
        const auto it = x->strata.find(d);
        if (it == x->strata.end() || it->second.ulp_histogram.empty()) {
          row.push_back("no hits");
          continue;
        }
        row.push_back(ulp_quantile(it->second.ulp_histogram, it->second.ulp_max, 0.99) + " / " +
                      std::to_string(it->second.ulp_max));
        // The plotted p99 is the bin's upper end (within 12.5%).
        std::uint64_t seen = 0, p99 = 0;
        const auto total = hist_total(it->second.ulp_histogram);
        for (const auto& [bin, n] : it->second.ulp_histogram) {
          seen += n;
          if (double(seen) >= 0.99 * double(total)) {
            p99 = std::min(ulp_bin_high(bin), it->second.ulp_max);
            break;
          }
        }
        sj["decades"].push_back(d);
        sj["p99"].push_back(p99);
        sj["max"].push_back(it->second.ulp_max);
      }
      t.rows.push_back(row);
      series.push_back(sj);
    }
    s.blocks.push_back(t);
    s.blocks.push_back(
        Image{"distance_" + family,
              "`" + family + "`: t error p99 (ULPs) against distance from the origin",
              {{"kind", "distance"}, {"family", family}, {"series", series}}});
  }
  return s;
}

// The policy tallies of one kind of ray, per (kernel, scalar, class, policy) in the
// order the tallies name them.
using PolicyKey = std::tuple<std::string, std::string, std::string, std::string>;
struct PolicyTallies {
  std::map<PolicyKey, std::vector<const Tally*>> by_key;
  std::vector<PolicyKey> order;
  void add(const Tally& t) {
    PolicyKey key{t.kernel, t.scalar, t.cls, t.policy};
    if (!by_key.count(key)) order.push_back(key);
    by_key[key].push_back(&t);
  }
};

// A tally's policy parameter as the grid labels it, "-" for a policy without one.
std::string param_text(const Tally& t) {
  policy::Kind k = policy::Kind::none;
  policy::parse(t.policy, k);
  return policy::has_parameter(k) ? policy::param_label({k, t.param}) : std::string("-");
}

void primary_policy_blocks(const KernelIndex& ki, const PolicyTallies& primary, Section& s) {
  s.blocks.push_back(Heading{"Primary rays: false hit / false miss / leak by policy parameter"});
  Table t{
      {"kernel", "scalar", "class", "policy", "parameter: false hit / false miss / leak"}, {}, {}};
  std::map<std::string, nlohmann::json> curves;  // family -> series
  for (const auto& key : primary.order) {
    const auto& [kernel, scalar, cls, pol] = key;
    std::string cells;
    nlohmann::json series = {{"label", ki.label(kernel) + " " + scalar + " " + cls + " " + pol},
                             {"params", nlohmann::json::array()},
                             {"false_hit", nlohmann::json::array()},
                             {"false_miss", nlohmann::json::array()}};
    for (const Tally* x : primary.by_key.at(key)) {
      const auto& o = x->outcomes;
      cells += param_text(*x) + ": " + pct(o[size_t(Outcome::false_hit)], x->cases) + " / " +
               pct(o[size_t(Outcome::false_miss)], x->cases) + " / " +
               pct(o[size_t(Outcome::leak)], x->cases) + "; ";
      const double n = double(std::max<std::uint64_t>(1, x->cases));
      series["params"].push_back(param_text(*x));
      series["false_hit"].push_back(double(o[size_t(Outcome::false_hit)]) / n);
      series["false_miss"].push_back(
          double(o[size_t(Outcome::false_miss)] + o[size_t(Outcome::leak)]) / n);
    }
    t.rows.push_back({"`" + kernel + "`", scalar, cls, pol, cells});
    curves[ki.family(kernel)].push_back(series);
  }
  s.blocks.push_back(t);
  for (const auto& [family, series] : curves)
    s.blocks.push_back(
        Image{"policy_primary_" + family,
              "`" + family +
                  "`, primary rays: false misses (and leaks) against false hits, one "
                  "curve per kernel, scalar, class and policy, over its parameter",
              {{"kind", "policy_primary"}, {"series", series}}});
}

// The secondary rays' table by parameter, the table by scene scale and the curves.
void secondary_policy_blocks(const KernelIndex& ki, const nlohmann::json& r,
                             const PolicyTallies& secondary, Section& s) {
  const std::map<int, int> scale_of = secondary_scales(r);
  std::vector<int> scales;
  for (const auto& [k, sc] : scale_of)
    if (std::find(scales.begin(), scales.end(), sc) == scales.end()) scales.push_back(sc);
  std::sort(scales.begin(), scales.end());
  s.blocks.push_back(Heading{"Secondary rays: self-hit / lost contact by policy parameter"});
  s.blocks.push_back(Paragraph{
      "Self-hit: of spawned rays; lost contact: of genuine contacts with the nearby surface."});
  Table t{{"kernel", "scalar", "policy", "parameter: self-hit / lost contact"}, {}, {}};
  Table by_scale{{"kernel", "scalar", "policy"}, {false, false, false}, {}};
  for (int sc : scales) {
    by_scale.header.push_back("2^" + std::to_string(sc));
    by_scale.numeric.push_back(true);
  }
  std::map<std::string, nlohmann::json> curves;  // scalar -> series
  for (const auto& key : secondary.order) {
    const auto& [kernel, scalar, cls, pol] = key;
    std::string cells;
    nlohmann::json series = {{"label", ki.label(kernel) + " " + pol},
                             {"params", nlohmann::json::array()},
                             {"scales", nlohmann::json::object()}};
    for (const Tally* x : secondary.by_key.at(key)) {
      const auto& o = x->outcomes;
      const auto contacts = o[size_t(Outcome::lost_contact)] + o[size_t(Outcome::correct_hit)];
      cells += param_text(*x) + ": " + pct(o[size_t(Outcome::self_hit)], x->cases) + " / " +
               pct(o[size_t(Outcome::lost_contact)], contacts) + "; ";
      std::vector<std::string> row{"`" + x->kernel + "`", x->scalar, policy_label(*x)};
      series["params"].push_back(param_text(*x));
      for (int sc : scales) {
        std::uint64_t n = 0, hits = 0, lost = 0, contact = 0;
        for (const auto& [k2, st] : x->strata) {
          if (!scale_of.count(k2) || scale_of.at(k2) != sc) continue;
          for (auto c : st.outcomes) n += c;
          hits += st.outcomes[size_t(Outcome::self_hit)];
          lost += st.outcomes[size_t(Outcome::lost_contact)];
          contact += st.outcomes[size_t(Outcome::lost_contact)] +
                     st.outcomes[size_t(Outcome::correct_hit)];
        }
        row.push_back(pct(hits, n));
        auto& per = series["scales"][std::to_string(sc)];
        per["self_hit"].push_back(n ? double(hits) / double(n) : 0.0);
        per["lost_contact"].push_back(contact ? double(lost) / double(contact) : 0.0);
      }
      by_scale.rows.push_back(row);
    }
    t.rows.push_back({"`" + kernel + "`", scalar, pol, cells});
    curves[scalar].push_back(series);
  }
  s.blocks.push_back(t);
  s.blocks.push_back(Heading{"Secondary rays: self-hit rate by scene scale"});
  s.blocks.push_back(by_scale);
  for (const auto& [scalar, series] : curves)
    s.blocks.push_back(
        Image{"policy_secondary_" + scalar,
              scalar + ", secondary rays: self-hit rate against lost-contact rate per scene scale, "
                       "one curve per kernel and policy over its parameter",
              {{"kind", "policy_secondary"}, {"scales", scales}, {"series", series}}});
}

// The error box of offset_error_bound, from the counters the secondary class keeps.
void error_box_blocks(const KernelIndex& ki, const PolicyTallies& secondary, Section& s) {
  s.blocks.push_back(
      Heading{"The error box of `offset_error_bound` (pbrt-v4's gamma(7) bound), checked exactly"});
  Table box{{"kernel", "scalar", "boxes", "contain the exact hit point", "meet the surface",
             "offset origins not past the surface"},
            {false, false, true, true, true, true},
            {}};
  for (const auto& key : secondary.order) {
    if (std::get<3>(key) != "offset_error_bound") continue;
    for (const Tally* x : secondary.by_key.at(key)) {
      // The family's counters by role: what each surface counts, whatever it names it.
      const auto* family = find_family(ki.family(x->kernel));
      const auto* names = family ? family->secondary_counters() : nullptr;
      if (!names) continue;
      const auto get = [&](std::string_view k) {
        const auto it = x->counters.find(std::string(k));
        return it == x->counters.end() ? std::uint64_t(0) : it->second;
      };
      const auto n = get(names->bound_checked);
      const auto& contains = names->bound_contains_exact_hit;
      box.rows.push_back({"`" + x->kernel + "`", x->scalar, std::to_string(n),
                          contains.empty()
                              ? std::string("- (not checked)")
                              : std::to_string(get(contains)) + " (" + pct(get(contains), n) + ")",
                          std::to_string(n - get(names->bound_misses_surface)),
                          std::to_string(get(names->origin_not_past))});
    }
  }
  s.blocks.push_back(box);
}

void recommendation_blocks(const nlohmann::json& r, Section& s) {
  s.blocks.push_back(Heading{"Recommendations (`rayrobust recommend`)"});
  const auto recs = recommend(r, {});
  Table rt{{"kernel", "scalar", "policy", "recommendation", "self-hits (95% upper bound)",
            "lost contact"},
           {},
           {}};
  List verdicts;
  for (const auto& rec : recs) {
    if (rec.chosen) {
      const auto& p = rec.points[*rec.chosen];
      rt.rows.push_back(
          {"`" + rec.kernel + "`", rec.scalar, rec.policy, p.label,
           std::to_string(p.self_hit.count) + " / " + std::to_string(p.self_hit.n) + " (< " +
               percent_value(p.self_hit.hi) + ")",
           percent_value(p.lost_contact.value()) + " of " + std::to_string(p.lost_contact.n)});
    } else {
      rt.rows.push_back(
          {"`" + rec.kernel + "`", rec.scalar, rec.policy, "**none works**", "-", "-"});
    }
    verdicts.items.push_back("`" + rec.kernel + "`, " + rec.scalar + ", " + rec.policy + ": " +
                             rec.verdict + ".");
  }
  s.blocks.push_back(rt);
  s.blocks.push_back(verdicts);
}

Section policies_section(const KernelIndex& ki, const nlohmann::json& r,
                         const std::vector<Tally>& tallies) {
  Section s{"policies", "Policies", {}};
  bool any = false;
  for (const auto& t : tallies) any = any || t.policy != "none" || t.cls == "secondary";
  if (!any) {
    s.blocks.push_back(Paragraph{
        "This results file has no policy sweeps (the campaign ran with `--policies none`)."});
    return s;
  }
  s.blocks.push_back(
      Paragraph{"Every point of a swept policy runs on the cases with index below " +
                std::to_string(r.value("policy_cases", std::uint64_t(0))) +
                " of each class it applies to (the `secondary` class has only those)."});
  PolicyTallies primary, secondary;
  for (const auto& t : tallies) {
    if (t.policy == "none" && t.cls != "secondary") continue;
    (t.cls == "secondary" ? secondary : primary).add(t);
  }
  if (!primary.order.empty()) primary_policy_blocks(ki, primary, s);
  if (!secondary.order.empty()) {
    secondary_policy_blocks(ki, r, secondary, s);
    error_box_blocks(ki, secondary, s);
    recommendation_blocks(r, s);
  }
  return s;
}

Section claims_section(const nlohmann::json& r) {
  Section s{"claims", "Claims", {}};
  s.blocks.push_back(
      Paragraph{"Every claim of every kernel and policy, held or broken, with the count of cases "
                "that tried it."});
  Table t{{"kernel", "scalar", "policy", "claim", "held", "cases tried", "broken"},
          {false, false, false, false, false, true, true},
          {}};
  for (const auto& c : r.at("claims")) {
    const auto pol = c.value("policy", std::string());
    t.rows.push_back(
        {"`" + c.at("kernel").get<std::string>() + "`", c.at("scalar").get<std::string>(),
         pol.empty() ? "-" : pol,
         c.at("claim").get<std::string>() + ": " + c.at("statement").get<std::string>(),
         c.at("held").get<bool>() ? "held" : "**broken**",
         std::to_string(whole_at<std::uint64_t>(c, "tried")),
         std::to_string(whole_at<std::uint64_t>(c, "broken"))});
  }
  s.blocks.push_back(t);
  return s;
}

// The hex-float coordinates of a case record's input, in one line.
std::string coordinates(const nlohmann::json& input) {
  std::string out;
  for (const auto& [key, v] : input.items()) {
    if (key == "family" || key == "scalar" || key == "seed" || key == "class" || key == "index")
      continue;
    if (!out.empty()) out += "; ";
    out += key + " " + v.dump();
  }
  return out;
}

Section worst_section(const std::vector<Tally>& tallies) {
  Section s{"worst-cases", "Worst cases", {}};
  s.blocks.push_back(
      Paragraph{"Per kernel and scalar, the most severe cases kept (non-finite, then leaks, then "
                "wrong decisions by margin, then t error), with the command that replays each and "
                "its hexadecimal coordinates."});
  std::map<std::pair<std::string, std::string>, std::vector<WorstCase>> per;
  std::vector<std::pair<std::string, std::string>> order;
  for (const auto& t : tallies) {
    if (!lists_worst_cases(t)) continue;
    const auto key = std::make_pair(t.kernel, t.scalar);
    // Entered here, not on its first worst case: results.json keeps only the reported ones,
    // so most tallies have none.
    auto [it, first] = per.try_emplace(key);
    if (first) order.push_back(key);
    for (const auto& w : t.worst) it->second.push_back(w);
  }
  Table tab{{"kernel", "scalar", "outcome", "margin bucket", "ulp error", "replay", "coordinates"},
            {},
            {}};
  for (const auto& key : order) {
    auto& list = per[key];
    std::stable_sort(list.begin(), list.end(), reported_before);
    for (std::size_t i = 0; i < list.size() && i < worst_reported; ++i) {
      const auto& w = list[i].record;
      tab.rows.push_back({"`" + key.first + "`", key.second, str(w, "outcome"),
                          w.contains("exact") ? str(w["exact"], "margin_bucket") : "-",
                          w.contains("ulp_error")
                              ? std::to_string(whole<std::uint64_t>(w["ulp_error"], "ulp_error"))
                              : "-",
                          "`" + str(w, "replay") + "`",
                          w.contains("input") ? "`" + coordinates(w["input"]) + "`" : "-"});
    }
  }
  s.blocks.push_back(tab);
  return s;
}

// Kernels from plugins, by plugin (a library, or a user's code) and version: the summary's
// columns per kernel (a library's mode) and scalar, and per family and class.
Section plugins_section(const KernelIndex& ki, const nlohmann::json& r,
                        const std::vector<Tally>& tallies) {
  Section s{"plugins", "Plugins and third-party libraries", {}};
  std::map<std::string, std::pair<std::string, std::string>> plugin_of;  // kernel -> path, version
  for (const auto& k : r.value("kernels", nlohmann::json::array()))
    if (k.contains("plugin"))
      plugin_of[str(k, "name")] = {str(k, "plugin"), k.value("plugin_version", std::string())};
  if (plugin_of.empty()) {
    s.blocks.push_back(Paragraph{"No kernel of this run comes from a plugin (`--plugin`)."});
    return s;
  }
  s.blocks.push_back(Paragraph{
      "Kernels given to rayrobust as plugins (`include/rayrobust/plugin.h`), each judged through "
      "its library's public API by an adapter (`clients/`), in worker processes. The columns are "
      "the summary's, first per kernel and scalar over its classes, then per class. What each "
      "adapter cannot make exact (a library's ray length, margins or normalisation) is stated "
      "beside its claims in its source."});
  // A plugin kernel's heading: "`name` version (path)".
  const auto heading_of = [&](const std::string& kernel) {
    const auto& [path, version] = plugin_of.at(kernel);
    return "`" + kernel.substr(0, kernel.find(':')) + "` " + version + " (" + path + ")";
  };
  std::map<std::string, std::vector<Aggregate>> by_plugin;
  for (Aggregate& a : aggregates(r, tallies))
    if (plugin_of.count(a.kernel)) by_plugin[heading_of(a.kernel)].push_back(a);
  for (const auto& [plugin, rows] : by_plugin) {
    s.blocks.push_back(Heading{"Plugin " + plugin});
    Table t = summary_table();
    for (const auto& a : rows) t.rows.push_back(summary_row(a, false));
    s.blocks.push_back(t);
    Table c{{"family", "class", "kernel", "scalar", "cases", "false hit", "false miss", "leak",
             "wrong root", "non-finite", "t error p99"},
            {false, false, false, false, true, true, true, true, true, true, true},
            {}};
    for (const auto& x : tallies) {
      // The summary's tallies: no policy, not the secondary class.
      if (x.policy != "none" || x.cls == "secondary" || !plugin_of.count(x.kernel) ||
          heading_of(x.kernel) != plugin)
        continue;
      const auto& o = x.outcomes;
      c.rows.push_back({ki.family(x.kernel), x.cls, "`" + x.kernel + "`", x.scalar,
                        std::to_string(x.cases), rate(o[size_t(Outcome::false_hit)], x.cases),
                        rate(o[size_t(Outcome::false_miss)], x.cases),
                        rate(o[size_t(Outcome::leak)], x.cases),
                        rate(o[size_t(Outcome::wrong_root)], x.cases),
                        rate(o[size_t(Outcome::nonfinite)], x.cases),
                        ulp_quantile(x.ulp_histogram, x.ulp_max, 0.99)});
    }
    s.blocks.push_back(c);
  }
  return s;
}

// Cases on which a plugin's kernel crashed or hung (in its worker process), per kernel,
// scalar, class and policy: how many, and the first with its failure and the command that
// replays it (results.json keeps the count and the first Tally::crash_examples); and kernels
// whose ULP maps could not be computed.
Section crashes_section(const nlohmann::json& r, const std::vector<Tally>& tallies) {
  Section s{"crashes", "Crashes and hangs", {}};
  Table t{{"kernel", "scalar", "class", "policy", "cases", "first case", "its failure", "replay"},
          {false, false, false, false, true, true, false, false},
          {}};
  for (const auto& x : tallies) {
    if (x.crashes.empty()) continue;
    const auto& [index, c] = *x.crashes.begin();
    t.rows.push_back({"`" + x.kernel + "`", x.scalar, x.cls, policy_label(x),
                      std::to_string(x.crashed), std::to_string(index), str(c, "failure"),
                      "`" + str(c, "replay") + "`"});
  }
  for (const auto& f : r.value("ulp_map_failures", nlohmann::json::array()))
    t.rows.push_back(
        {"`" + str(f, "kernel") + "`", "", "ULP maps", "", "", "", str(f, "failure"), ""});
  // Cases a plugin's kernel said it does not take (RAYROBUST_UNSUPPORTED): no failure, but
  // left out of its tallies, so they are shown here.
  Table u{{"kernel", "scalar", "class", "policy", "cases not taken"},
          {false, false, false, false, true},
          {}};
  for (const auto& x : tallies)
    if (const auto it = x.counters.find("unsupported"); it != x.counters.end() && it->second > 0)
      u.rows.push_back(
          {"`" + x.kernel + "`", x.scalar, x.cls, policy_label(x), std::to_string(it->second)});
  const auto add_unsupported = [&] {
    if (u.rows.empty()) return;
    s.blocks.push_back(Paragraph{
        "Cases a plugin's kernel does not take (it returned RAYROBUST_UNSUPPORTED: for example a "
        "Bezier patch of a degree the library has no form for) are no failure: they are left "
        "out of its tallies and its claims, and counted here."});
    s.blocks.push_back(u);
  };
  if (t.rows.empty()) {
    s.blocks.push_back(Paragraph{"No kernel crashed or hung."});
    add_unsupported();
    return s;
  }
  s.blocks.push_back(Paragraph{
      "A plugin's kernel runs in worker processes; where one crashed, hung or returned an error on "
      "a case, the case was left out of its tallies (every claim of that kernel counts it broken) "
      "and the run went on. Per kernel, scalar, class and policy: how many cases, and the first "
      "with its failure and the command that replays it in this process (results.json keeps "
      "the count and the first " +
      std::to_string(Tally::crash_examples) + " cases by index)."});
  s.blocks.push_back(t);
  add_unsupported();
  return s;
}

// A stage's share of a row's cases, readable at a glance: "0", "100%", "<0.1%", ">99.9%" or
// one decimal.
std::string share(std::uint64_t n, std::uint64_t of) {
  if (n == 0) return "0";
  if (n == of) return "100%";
  const double p = 100.0 * double(n) / double(of);
  if (p < 0.1) return "<0.1%";
  if (p > 99.9) return ">99.9%";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", p);
  return buf;
}

// The filter's three stages of a count, "interval / ring / rational".
std::string stage_shares(const StageCounts& c, std::uint64_t of) {
  std::string out;
  for (std::size_t s = 0; s + 1 < stage_count; ++s) out += (s ? " / " : "") + share(c[s], of);
  return out;
}

Section oracle_section(const nlohmann::json& r) {
  Section s{"oracle", "Oracle", {}};
  s.blocks.push_back(Paragraph{
      "Which stage of the exact oracle settled each case, per family, scalar and class: the "
      "double intervals, the ring (the quantities computed exactly without division, enclosed "
      "again, and exact signs at rounding midpoints) or the rationals. A case's decision "
      "(hit, miss or boundary, and its margin bucket) and the correct rounding of its t are "
      "counted apart: a hit in double is often decided on intervals and rounded on the ring. "
      "Cases without a t to round (misses, boundaries without a point) are counted under \"no "
      "t\" (and a non-finite input, which has no exact answer, under \"non-finite input\" too); a "
      "case of several triangles counts the latest stage over its triangles. Times are "
      "the oracle calls' CPU time per case (a timing), in all and by the stage that settled "
      "everything asked of the case. The secondary class times its spawning and exact contact "
      "checks, which name no stage. Where the oracle refines without end (the Bezier patch's "
      "certified subdivision), \"at the oracle's limit\" counts the boundary answers it gave "
      "because it stopped, at its width (a root within 2^-60 of the boundary, a box at the "
      "width limit) or at its work budget (unresolved), rather than on exact geometry."});
  // (family, scalar, class) -> its timings: ns per case, in all and by settling stage.
  std::map<std::tuple<std::string, std::string, std::string>, nlohmann::json> timing;
  if (r.contains("timings") && r["timings"].contains("oracle"))
    for (const auto& o : r["timings"]["oracle"])
      if (o.is_object()) timing[{str(o, "family"), str(o, "scalar"), str(o, "class")}] = o;
  const auto ns_at = [](const nlohmann::json& j, const std::string& key) {
    return j.is_object() && j.contains(key) && j[key].is_number() ? ns_text(j[key].get<double>())
                                                                  : std::string("-");
  };
  Table t{{"family", "scalar", "class", "cases", "decided by: interval / ring / rational",
           "non-finite input", "t rounded by: interval / ring / rational", "no t", "ns per case",
           "ns per case by settling stage: interval / ring / rational",
           "at the oracle's limit: width / budget"},
          {false, false, false, true, true, true, true, true, true, true, true},
          {}};
  for (const auto& o : r.at("oracle")) {
    const auto x = OracleStats::from_results_json(o);
    const auto it = timing.find({x.family, x.scalar, x.cls});
    const nlohmann::json none;
    const auto& tm = it == timing.end() ? none : it->second;
    std::vector<std::string> row{x.family, x.scalar, x.cls, std::to_string(x.cases)};
    if (x.staged) {
      row.push_back(stage_shares(x.decided, x.cases));
      row.push_back(share(x.decided[stage_count - 1], x.cases));
      row.push_back(stage_shares(x.rounded, x.cases));
      row.push_back(share(x.rounded[stage_count - 1], x.cases));
    } else {
      row.insert(row.end(), 4, "-");
    }
    row.push_back(ns_at(tm, "ns_per_case"));
    std::string by;
    for (std::size_t st = 0; st + 1 < stage_count; ++st) {
      const auto& b = tm.is_object() ? tm.value("by_stage", nlohmann::json::object())
                                     : nlohmann::json::object();
      const std::string name(stage_names[st]);
      by += (st ? " / " : "") + (b.contains(name) ? ns_at(b[name], "ns_per_case") : "-");
    }
    row.push_back(x.staged ? by : "-");
    row.push_back(x.limits[0] || x.limits[1]
                      ? share(x.limits[0], x.cases) + " / " + share(x.limits[1], x.cases)
                      : "-");
    t.rows.push_back(std::move(row));
  }
  s.blocks.push_back(t);
  return s;
}

Section environment_section(const nlohmann::json& r) {
  Section s{"environment", "Environment", {}};
  const auto& env = r.at("environment");
  Table t{{"what", "value"}, {}, {}};
  t.rows.push_back({"compiler", str(env, "compiler")});
  t.rows.push_back({"build type", str(env, "build_type")});
  t.rows.push_back({"flags", "`" + str(env, "cxx_flags") + "`"});
  t.rows.push_back({"kernel floating-point flags", "`" + str(env, "kernel_fp_flags") + "`"});
  t.rows.push_back({"FMA", env.contains("fma_contraction") ? env["fma_contraction"].dump() : "-"});
  t.rows.push_back({"CPU", str(env, "cpu")});
  if (env.contains("libraries"))
    for (const auto& [lib, v] : env["libraries"].items())
      t.rows.push_back({lib, v.is_string() ? v.get<std::string>() : v.dump()});
  t.rows.push_back({"git commit", str(env, "git_commit")});
  t.rows.push_back({"seed", std::to_string(whole_at<std::uint64_t>(r, "seed"))});
  t.rows.push_back({"cases per class and scalar",
                    std::to_string(whole_at<std::uint64_t>(r, "cases_per_class"))});
  t.rows.push_back({"policy cases", std::to_string(r.value("policy_cases", std::uint64_t(0)))});
  if (r.contains("timings")) {
    const auto& tm = r["timings"];
    if (tm.contains("date")) t.rows.push_back({"date (a timing)", str(tm, "date")});
    if (tm.contains("wall_seconds"))
      t.rows.push_back({"campaign wall time (a timing)", tm["wall_seconds"].dump() + " s"});
    if (tm.contains("threads")) t.rows.push_back({"threads", tm["threads"].dump()});
  }
  s.blocks.push_back(t);
  return s;
}

}  // namespace

namespace {

// A count of results.json: a JSON integer from 0 to 2^64-1 (a negative, a fraction or a
// number past 2^64 is refused, not wrapped or rounded).
bool is_count(const nlohmann::json& v) { return is_whole<std::uint64_t>(v); }

std::uint64_t count_at(const nlohmann::json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key) || !is_count(j[key]))
    throw ResultsFormatError(where + ": \"" + key +
                             "\" is missing or not a count (a whole number from 0)");
  return j[key].get<std::uint64_t>();
}

// a + b, refused where it would wrap.
std::uint64_t add_counts(std::uint64_t a, std::uint64_t b, const std::string& where) {
  if (b > std::numeric_limits<std::uint64_t>::max() - a)
    throw ResultsFormatError(where + ": counts that add up past 2^64-1");
  return a + b;
}

// The total of a histogram, refused where it would wrap.
std::uint64_t total_of(const std::map<int, std::uint64_t>& histogram, const std::string& where) {
  std::uint64_t sum = 0;
  for (const auto& [bin, n] : histogram) sum = add_counts(sum, n, where);
  return sum;
}

void validate_tally(const nlohmann::json& t, const std::string& where) {
  if (!t.is_object()) throw ResultsFormatError(where + " is not an object");
  for (const char* key : {"kernel", "scalar", "class"})
    if (!t.contains(key) || !t[key].is_string())
      throw ResultsFormatError(where + ": \"" + key + "\" is missing or not a string");
  for (const char* key : {"outcomes", "margin_buckets", "ulp_histogram", "worst"})
    if (!t.contains(key)) throw ResultsFormatError(where + ": \"" + key + "\" is missing");
  if (!t["outcomes"].is_object())
    throw ResultsFormatError(where + ": \"outcomes\" is not an object");
  const std::uint64_t cases = count_at(t, "cases", where);
  std::uint64_t sum = 0;
  // Schema 3 leaves zero counts out: an outcome not named is zero.
  for (std::size_t o = 0; o < outcome_count; ++o) {
    const std::string name(outcome_names[o]);
    if (t["outcomes"].contains(name))
      sum = add_counts(sum, count_at(t["outcomes"], name, where + ".outcomes"), where);
  }
  if (sum != cases)
    throw ResultsFormatError(where + ": the outcomes add up to " + std::to_string(sum) +
                             ", not to \"cases\" (" + std::to_string(cases) + ")");
  count_at(t, "ulp_max", where);
  Tally x;
  try {
    x = Tally::from_json(t);
  } catch (const std::invalid_argument& e) {
    throw ResultsFormatError(where + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw ResultsFormatError(where + ": " + e.what());
  }
  // Nothing holds more than what contains it: the margin buckets add up to the outcomes,
  // outcome by outcome, and so do the strata where there are any; t errors are those of
  // correct hits.
  for (std::size_t o = 0; o < outcome_count; ++o) {
    std::uint64_t in_buckets = 0, in_strata = 0;
    for (const auto& [b, c] : x.by_bucket) in_buckets = add_counts(in_buckets, c[o], where);
    for (const auto& [k, st] : x.strata) in_strata = add_counts(in_strata, st.outcomes[o], where);
    if (in_buckets != x.outcomes[o] || in_strata > x.outcomes[o])
      throw ResultsFormatError(where + ": the margin buckets or strata of \"" +
                               std::string(outcome_names[o]) +
                               "\" do not add up to its count in \"outcomes\"");
  }
  const std::uint64_t hits = total_of(x.ulp_histogram, where);
  const std::uint64_t correct_hits = x.outcomes[static_cast<std::size_t>(Outcome::correct_hit)];
  if (hits > correct_hits)
    throw ResultsFormatError(where + ": the ULP histogram holds " + std::to_string(hits) +
                             " hits, more than the correct hits (" + std::to_string(correct_hits) +
                             ")");
  const std::uint64_t measured = total_of(x.param_histogram, where);
  if (measured > hits)
    throw ResultsFormatError(where + ": the parameter error histogram holds " +
                             std::to_string(measured) + " hits, more than the ULP histogram (" +
                             std::to_string(hits) + ")");
  for (const auto& [k, st] : x.strata)
    if (total_of(st.ulp_histogram, where) >
        st.outcomes[static_cast<std::size_t>(Outcome::correct_hit)])
      throw ResultsFormatError(where + ": stratum " + std::to_string(k) +
                               "'s ULP histogram holds more hits than its correct hits");
}

}  // namespace

void validate_results(const nlohmann::json& r) {
  if (!r.is_object())
    throw ResultsFormatError("not a rayrobust results file: the top level is not an object");
  if (!r.contains("schema_version"))
    throw ResultsFormatError("not a rayrobust results file: no \"schema_version\"");
  if (!is_count(r["schema_version"]))
    throw ResultsFormatError("\"schema_version\" is not a whole number");
  const std::uint64_t v = whole<std::uint64_t>(r["schema_version"], "schema_version");
  if (v < results_schema_version)
    throw ResultsFormatError(
        "results file of schema version " + std::to_string(v) + ", older than this rayrobust (" +
        std::to_string(results_schema_version) + "): run the campaign again with `rayrobust run`");
  if (v > results_schema_version)
    throw ResultsFormatError("results file of schema version " + std::to_string(v) +
                             ", newer than this rayrobust (" +
                             std::to_string(results_schema_version) + ")");
  for (const char* key : {"seed", "cases_per_class"}) count_at(r, key, "results");
  for (const char* key : {"tallies", "claims", "oracle"})
    if (!r.contains(key) || !r[key].is_array())
      throw ResultsFormatError(std::string("\"") + key + "\" is missing or not an array");
  if (!r.contains("environment") || !r["environment"].is_object())
    throw ResultsFormatError("\"environment\" is missing or not an object");
  std::size_t i = 0;
  for (const auto& t : r["tallies"]) validate_tally(t, "tallies[" + std::to_string(i++) + "]");
  i = 0;
  for (const auto& o : r["oracle"]) {
    const std::string where = "oracle[" + std::to_string(i++) + "]";
    if (!o.is_object()) throw ResultsFormatError(where + " is not an object");
    count_at(o, "cases", where);
    try {
      OracleStats::from_results_json(o);
    } catch (const std::invalid_argument& e) {
      throw ResultsFormatError(where + ": " + e.what());
    } catch (const nlohmann::json::exception& e) {
      throw ResultsFormatError(where + ": " + e.what());
    }
  }
  i = 0;
  for (const auto& c : r["claims"]) {
    const std::string where = "claims[" + std::to_string(i++) + "]";
    if (!c.is_object()) throw ResultsFormatError(where + " is not an object");
    if (count_at(c, "broken", where) > count_at(c, "tried", where))
      throw ResultsFormatError(where + ": \"broken\" exceeds \"tried\"");
  }
}

ReportDoc build_report(const nlohmann::json& r) {
  validate_results(r);
  return read_results([&] {
    ReportDoc doc;
    doc.title = "rayrobust robustness report";
    const auto& env = r.at("environment");
    doc.preamble.push_back(Paragraph{
        "Seed " + std::to_string(whole_at<std::uint64_t>(r, "seed")) + ", " +
        std::to_string(whole_at<std::uint64_t>(r, "cases_per_class")) +
        " cases per class and scalar; every answer judged by an exact oracle. Built with " +
        str(env, "compiler") + " (kernels: `" + str(env, "kernel_fp_flags") + "`) at commit " +
        str(env, "git_commit") + ", on " + str(env, "cpu") + "."});
    // Results files from before the FMA build have no "build" per kernel.
    bool fma_twins = false;
    for (const auto& k : r.value("kernels", nlohmann::json::array()))
      fma_twins = fma_twins || k.value("build", "") == "fma";
    if (fma_twins)
      doc.preamble.push_back(
          Paragraph{"Kernels named `...@fma` are the same kernels from the FMA build (" +
                    env.at("fma_contraction").at("fma_flags").get<std::string>() +
                    "): compare each with its namesake."});
    std::vector<Tally> tallies;
    for (const auto& t : r.at("tallies")) tallies.push_back(Tally::from_json(t));
    const KernelIndex ki(r);
    doc.sections.push_back(summary_section(ki, r, tallies));
    doc.sections.push_back(family_section(ki, tallies));
    doc.sections.push_back(maps_section(r));
    doc.sections.push_back(distance_section(ki, tallies));
    doc.sections.push_back(policies_section(ki, r, tallies));
    doc.sections.push_back(claims_section(r));
    doc.sections.push_back(worst_section(tallies));
    doc.sections.push_back(plugins_section(ki, r, tallies));
    doc.sections.push_back(crashes_section(r, tallies));
    doc.sections.push_back(oracle_section(r));
    doc.sections.push_back(environment_section(r));
    if (r.contains("meshes")) doc.sections.push_back(meshes_section(r));
    return doc;
  });
}

std::string report_markdown(const nlohmann::json& results) {
  return render_markdown(build_report(results), {});
}

}  // namespace rayrobust::report
