#include "rayrobust/verify/report_md.hpp"

#include <cstdio>
#include <map>
#include <sstream>

#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {
namespace {

// Table cells may not contain a bare '|'.
std::string cell(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  return s;
}

std::string rate(std::uint64_t n, std::uint64_t of) {
  if (n == 0) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%llu (%.3g%%)", static_cast<unsigned long long>(n),
                100.0 * double(n) / double(of));
  return buf;
}

// An upper bound, within 12.5%, on the ULP error below which a fraction q of the
// correct hits lie (the top of the histogram bin that reaches q).
std::string ulp_quantile(const Tally& t, double q) {
  std::uint64_t total = 0;
  for (const auto& [bin, n] : t.ulp_histogram) total += n;
  if (total == 0) return "-";
  std::uint64_t seen = 0;
  for (const auto& [bin, n] : t.ulp_histogram) {
    seen += n;
    if (double(seen) >= q * double(total)) {
      const auto hi = std::min(ulp_bin_high(bin), t.ulp_max);
      return (bin < 8 ? "" : "<=") + std::to_string(hi);
    }
  }
  return "-";
}

// Certainty radius: the smallest 2^k beyond which the kernel was never wrong.
std::string certainty_radius(const Tally& t) {
  int worst_bucket = INT_MIN;
  bool wrong_at_zero = false;
  for (const auto& [bucket, counts] : t.by_bucket) {
    std::uint64_t errors = 0;
    for (std::size_t o = 0; o < outcome_count; ++o)
      if (artefact_of(static_cast<Outcome>(o))) errors += counts[o];
    if (!errors) continue;
    if (bucket == INT_MIN) wrong_at_zero = true;
    else worst_bucket = std::max(worst_bucket, bucket);
  }
  if (worst_bucket == INT_MIN) return wrong_at_zero ? "0 (wrong only on exact boundaries)" : "never wrong";
  return "2^" + std::to_string(worst_bucket + 1);
}

}  // namespace

std::string report_markdown(const nlohmann::json& r) {
  try {
    if (!r.is_object() || r.value("schema_version", 0) != 1)
      throw ResultsFormatError("not a rayrobust results file (schema_version 1 expected)");
    std::ostringstream md;
    md << "# rayrobust robustness report\n\n";
    const auto& env = r.at("environment");
    md << "Seed " << r.at("seed").get<std::uint64_t>() << ", " << r.at("cases_per_class").get<std::uint64_t>()
       << " cases per class and scalar. Built with " << env.at("compiler").get<std::string>()
       << " (" << env.at("cxx_flags").get<std::string>() << "; kernels: "
       << env.at("kernel_fp_flags").get<std::string>() << ") at commit "
       << env.at("git_commit").get<std::string>() << ", on " << env.at("cpu").get<std::string>()
       << ".\n\n";
    // Results files from before the FMA build have no "build" per kernel.
    bool fma_twins = false;
    for (const auto& k : r.value("kernels", nlohmann::json::array()))
      fma_twins = fma_twins || k.value("build", "") == "fma";
    if (fma_twins)
      md << "Kernels named `...@fma` are the same kernels from the FMA build ("
         << env.at("fma_contraction").at("fma_flags").get<std::string>()
         << "): compare each with its namesake.\n\n";
    md << "Outcomes are judged by an exact oracle. *boundary*: the exact answer lies on an edge, "
          "a vertex, the plane or t = 0, where either answer is accepted. *leak*: a ray through "
          "the interior of a mesh (two triangles sharing an edge, a fan sharing a vertex) that "
          "the kernel lets through. *certainty radius*: the smallest margin 2^k beyond which the "
          "kernel was never wrong. t error is in ULPs of the scalar, for agreeing hits.\n\n";

    std::vector<Tally> tallies;
    for (const auto& t : r.at("tallies")) tallies.push_back(Tally::from_json(t));
    std::map<std::string, std::vector<const Tally*>> by_family;
    for (const auto& t : tallies) by_family[t.kernel.substr(0, t.kernel.find('.'))].push_back(&t);

    for (const auto& [family, list] : by_family) {
      md << "## Family `" << family << "`\n\n";
      md << "| class | kernel | scalar | cases | false hit | false miss | leak | wrong root | "
            "non-finite | boundary | t error p50 | p99 | max | certainty radius |\n";
      md << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
      std::vector<const Tally*> sorted = list;
      std::stable_sort(sorted.begin(), sorted.end(), [&](const Tally* a, const Tally* b) {
        return std::tie(a->cls, a->kernel, a->scalar) < std::tie(b->cls, b->kernel, b->scalar);
      });
      for (const Tally* t : sorted) {
        const auto& o = t->outcomes;
        md << "| " << t->cls << " | `" << t->kernel << "` | " << t->scalar << " | " << t->cases
           << " | " << rate(o[size_t(Outcome::false_hit)], t->cases) << " | "
           << rate(o[size_t(Outcome::false_miss)], t->cases) << " | "
           << rate(o[size_t(Outcome::leak)], t->cases) << " | "
           << rate(o[size_t(Outcome::wrong_root)], t->cases) << " | "
           << rate(o[size_t(Outcome::nonfinite)], t->cases) << " | "
           << rate(o[size_t(Outcome::boundary)], t->cases) << " | " << ulp_quantile(*t, 0.5)
           << " | " << ulp_quantile(*t, 0.99) << " | " << t->ulp_max << " | "
           << certainty_radius(*t) << " |\n";
      }
      md << "\n";

      // t error against distance: far_origin's strata are the decades 10^k.
      bool any_strata = false;
      for (const Tally* t : sorted) any_strata = any_strata || (t->cls == "far_origin" && !t->strata.empty());
      if (any_strata) {
        md << "### `" << family << "`: t error (ULPs, p99 / max) against distance from the origin "
              "(`far_origin`, in sizes of the primitive)\n\n| kernel | scalar |";
        for (int d = 1; d <= 8; ++d) md << " 10^" << d << " |";
        md << "\n|---|---|";
        for (int d = 1; d <= 8; ++d) md << "---:|";
        md << "\n";
        for (const Tally* t : sorted) {
          if (t->cls != "far_origin") continue;
          md << "| `" << t->kernel << "` | " << t->scalar << " |";
          for (int d = 1; d <= 8; ++d) {
            const auto it = t->strata.find(d);
            if (it == t->strata.end() || it->second.ulp_histogram.empty()) {
              md << " no hits |";
              continue;
            }
            Tally one;
            one.ulp_histogram = it->second.ulp_histogram;
            one.ulp_max = it->second.ulp_max;
            md << " " << ulp_quantile(one, 0.99) << " / " << it->second.ulp_max << " |";
          }
          md << "\n";
        }
        md << "\n";
      }
    }

    md << "## Claims\n\n| kernel | scalar | claim | held | cases tried | broken |\n|---|---|---|---|---:|---:|\n";
    for (const auto& c : r.at("claims"))
      md << "| `" << c.at("kernel").get<std::string>() << "` | " << c.at("scalar").get<std::string>()
         << " | " << c.at("claim").get<std::string>() << ": " << cell(c.at("statement").get<std::string>())
         << " | " << (c.at("held").get<bool>() ? "held" : "**broken**") << " | "
         << c.at("tried").get<std::uint64_t>() << " | " << c.at("broken").get<std::uint64_t>() << " |\n";

    md << "\n## Oracle\n\n| scalar | class | cases | decided by the interval filter | exact fallbacks |\n"
          "|---|---|---:|---:|---:|\n";
    for (const auto& o : r.at("oracle"))
      md << "| " << o.at("scalar").get<std::string>() << " | " << o.at("class").get<std::string>()
         << " | " << o.at("cases").get<std::uint64_t>() << " | "
         << rate(o.at("filter_decided").get<std::uint64_t>(), o.at("cases").get<std::uint64_t>())
         << " | " << o.at("exact_fallbacks").get<std::uint64_t>() << " |\n";

    md << "\n## Worst cases\n\n";
    for (const auto& t : tallies) {
      if (t.worst.empty()) continue;
      const auto& w = t.worst.front().record;
      md << "- `" << t.kernel << "` " << t.scalar << " " << t.cls << ": "
         << w.at("outcome").get<std::string>() << " at margin bucket "
         << w.at("exact").at("margin_bucket").get<std::string>() << " (ulp error "
         << w.at("ulp_error").get<std::uint64_t>() << "); replay: `" << w.at("replay").get<std::string>()
         << "`\n";
    }
    return md.str();
  } catch (const nlohmann::json::exception& e) {
    throw ResultsFormatError(std::string("malformed results file: ") + e.what());
  }
}

}  // namespace rayrobust::verify
