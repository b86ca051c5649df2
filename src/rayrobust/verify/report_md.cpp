#include "rayrobust/verify/report_md.hpp"

#include <cstdio>
#include <map>
#include <sstream>

#include "rayrobust/policy/policy.hpp"
#include "rayrobust/verify/recommend.hpp"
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

std::string pct(std::uint64_t n, std::uint64_t of) {
  if (of == 0) return "-";
  if (n == 0) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g%%", 100.0 * double(n) / double(of));
  return buf;
}

// Policies: primary-ray sweeps (false hit / false miss per grid value), secondary-ray
// sweeps (self-hit / lost contact per grid value, and self-hit per scene scale), the
// error-box counts, and the recommendations.
std::string policies_markdown(const nlohmann::json& r, const std::vector<Tally>& tallies) {
  std::ostringstream md;
  bool any = false;
  for (const auto& t : tallies) any = any || t.policy != "none" || t.cls == "secondary";
  if (!any) return "";
  md << "## Policies\n\nEvery point of a swept policy runs on the first "
     << r.value("policy_cases", std::uint64_t(0))
     << " cases of each class it applies to (the `secondary` class has that many in all).\n\n";
  // Primary rays: group (kernel, scalar, class, policy) -> points in file order.
  std::map<std::tuple<std::string, std::string, std::string, std::string>, std::vector<const Tally*>> primary, secondary;
  std::vector<std::tuple<std::string, std::string, std::string, std::string>> p_order, s_order;
  for (const auto& t : tallies) {
    if (t.policy == "none" && t.cls != "secondary") continue;
    auto key = std::make_tuple(t.kernel, t.scalar, t.cls, t.policy);
    auto& m = t.cls == "secondary" ? secondary : primary;
    auto& order = t.cls == "secondary" ? s_order : p_order;
    if (!m.count(key)) order.push_back(key);
    m[key].push_back(&t);
  }
  const auto label = [](const Tally& t) {
    policy::Kind k = policy::Kind::none;
    policy::parse(t.policy, k);
    return policy::has_parameter(k) ? policy::param_label({k, t.param}) : std::string("-");
  };
  if (!primary.empty()) {
    md << "### Primary rays: false hits / false misses (and leaks) by policy parameter\n\n"
          "| kernel | scalar | class | policy | parameter: false hit / false miss / leak |\n|---|---|---|---|---|\n";
    for (const auto& key : p_order) {
      const auto& [kernel, scalar, cls, pol] = key;
      md << "| `" << kernel << "` | " << scalar << " | " << cls << " | " << pol << " |";
      for (const Tally* t : primary[key]) {
        const auto& o = t->outcomes;
        md << " " << label(*t) << ": " << pct(o[size_t(Outcome::false_hit)], t->cases) << " / "
           << pct(o[size_t(Outcome::false_miss)], t->cases) << " / " << pct(o[size_t(Outcome::leak)], t->cases) << ";";
      }
      md << " |\n";
    }
    md << "\n";
  }
  if (!secondary.empty()) {
    md << "### Secondary rays: self-hit / lost contact by policy parameter\n\n"
          "Self-hit: of spawned rays; lost contact: of genuine contacts with the nearby surface.\n\n"
          "| kernel | scalar | policy | parameter: self-hit / lost contact |\n|---|---|---|---|\n";
    for (const auto& key : s_order) {
      const auto& [kernel, scalar, cls, pol] = key;
      md << "| `" << kernel << "` | " << scalar << " | " << pol << " |";
      for (const Tally* t : secondary[key]) {
        const auto& o = t->outcomes;
        const auto contacts = o[size_t(Outcome::lost_contact)] + o[size_t(Outcome::correct_hit)];
        md << " " << label(*t) << ": " << pct(o[size_t(Outcome::self_hit)], t->cases) << " / "
           << pct(o[size_t(Outcome::lost_contact)], contacts) << ";";
      }
      md << " |\n";
    }
    md << "\n";
    // Self-hit rate per scene scale, every point.
    std::map<int, int> scale_of;
    if (r.contains("strata") && r["strata"].contains("secondary"))
      for (const auto& [key, v] : r["strata"]["secondary"].items())
        scale_of[std::stoi(key)] = v.at("scale_log2").get<int>();
    std::vector<int> scales;
    for (const auto& [k, s] : scale_of)
      if (std::find(scales.begin(), scales.end(), s) == scales.end()) scales.push_back(s);
    std::sort(scales.begin(), scales.end());
    md << "### Secondary rays: self-hit rate by scene scale\n\n| kernel | scalar | policy |";
    for (int s : scales) md << " 2^" << s << " |";
    md << "\n|---|---|---|";
    for (std::size_t i = 0; i < scales.size(); ++i) md << "---:|";
    md << "\n";
    for (const auto& key : s_order)
      for (const Tally* t : secondary[key]) {
        md << "| `" << t->kernel << "` | " << t->scalar << " | " << policy::label({[&] {
                policy::Kind k = policy::Kind::none;
                policy::parse(t->policy, k);
                return k;
              }(), t->param}) << " |";
        for (int s : scales) {
          std::uint64_t n = 0, hits = 0;
          for (const auto& [key2, st] : t->strata) {
            if (scale_of.count(key2) == 0 || scale_of[key2] != s) continue;
            for (auto c : st.outcomes) n += c;
            hits += st.outcomes[size_t(Outcome::self_hit)];
          }
          md << " " << pct(hits, n) << " |";
        }
        md << "\n";
      }
    md << "\n";
    // The error box of offset_error_bound: what it contains, exactly.
    md << "### The error box of `offset_error_bound` (pbrt-v4's gamma(7) bound), checked exactly\n\n"
          "| kernel | scalar | boxes | contain the exact hit point | meet the plane | offset origins not past the plane |\n"
          "|---|---|---:|---:|---:|---:|\n";
    for (const auto& key : s_order) {
      if (std::get<3>(key) != "offset_error_bound") continue;
      for (const Tally* t : secondary[key]) {
        const auto get = [&](const char* k) {
          const auto it = t->counters.find(k);
          return it == t->counters.end() ? std::uint64_t(0) : it->second;
        };
        const auto n = get("bound_checked");
        md << "| `" << t->kernel << "` | " << t->scalar << " | " << n << " | "
           << get("bound_contains_exact_hit") << " (" << pct(get("bound_contains_exact_hit"), n) << ") | "
           << n - get("bound_misses_plane") << " | " << get("origin_not_past_plane") << " |\n";
      }
    }
    md << "\n### Recommendations (`rayrobust recommend`)\n\n" << recommend_markdown(recommend(r, {})) << "\n";
  }
  return md.str();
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
    md << "Outcomes are judged by an exact oracle. *boundary*: the exact answer lies on an edge, "
          "a vertex, the plane or t = 0, where either answer is accepted. *leak*: a ray through "
          "the interior of a mesh (two triangles sharing an edge, a fan sharing a vertex) that "
          "the kernel lets through. *certainty radius*: the smallest margin 2^k beyond which the "
          "kernel was never wrong. t error is in ULPs of the scalar, for agreeing hits.\n\n";

    std::vector<Tally> tallies;
    for (const auto& t : r.at("tallies")) tallies.push_back(Tally::from_json(t));
    std::map<std::string, std::vector<const Tally*>> by_family;
    for (const auto& t : tallies)
      if (t.policy == "none" && t.cls != "secondary")
        by_family[t.kernel.substr(0, t.kernel.find('.'))].push_back(&t);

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

    md << policies_markdown(r, tallies);

    md << "## Claims\n\n| kernel | scalar | policy | claim | held | cases tried | broken |\n"
          "|---|---|---|---|---|---:|---:|\n";
    for (const auto& c : r.at("claims"))
      md << "| `" << c.at("kernel").get<std::string>() << "` | " << c.at("scalar").get<std::string>()
         << " | " << (c.value("policy", std::string()).empty() ? "-" : c.value("policy", std::string()))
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
      if (t.policy != "none") continue;  // policy points keep one each, in results.json
      const auto& w = t.worst.front().record;
      md << "- `" << t.kernel << "` " << t.scalar << " " << t.cls << ": "
         << w.at("outcome").get<std::string>() << " at margin bucket "
         << w.at("exact").at("margin_bucket").get<std::string>();
      if (w.contains("ulp_error")) md << " (ulp error " << w.at("ulp_error").get<std::uint64_t>() << ")";
      md << "; replay: `" << w.at("replay").get<std::string>() << "`\n";
    }
    return md.str();
  } catch (const nlohmann::json::exception& e) {
    throw ResultsFormatError(std::string("malformed results file: ") + e.what());
  }
}

}  // namespace rayrobust::verify
