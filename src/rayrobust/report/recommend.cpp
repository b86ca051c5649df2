#include "rayrobust/report/recommend.hpp"

#include <algorithm>
#include <boost/math/special_functions/beta.hpp>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "rayrobust/policy/policy.hpp"
#include "rayrobust/report/report_md.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::report {

// The report reads what the verifier writes: its tallies, outcomes and schema.
using namespace rayrobust::verify;

Rate clopper_pearson(std::uint64_t k, std::uint64_t n, double confidence) {
  Rate r{k, n, 0, 1};
  if (n == 0) return r;
  const double alpha = 1 - confidence;
  const double kd = double(k), nd = double(n);
  // C. J. Clopper, E. S. Pearson, Biometrika 26 (1934): the bounds are quantiles of
  // Beta(k, n - k + 1) and Beta(k + 1, n - k).
  r.lo = k == 0 ? 0.0 : boost::math::ibeta_inv(kd, nd - kd + 1, alpha / 2);
  r.hi = k == n ? 1.0 : boost::math::ibeta_inv(kd + 1, nd - kd, 1 - alpha / 2);
  return r;
}

std::string percent_text(double x, const char* zero) {
  char buf[32];
  if (x == 0) return zero;
  if (x < 1e-4)
    std::snprintf(buf, sizeof buf, "%.1e%%", 100 * x);
  else
    std::snprintf(buf, sizeof buf, "%.2g%%", 100 * x);
  return buf;
}

std::map<int, int> secondary_scales(const nlohmann::json& results) {
  std::map<int, int> scale_of;
  if (results.contains("strata") && results["strata"].contains("secondary"))
    for (const auto& [key, v] : results["strata"]["secondary"].items())
      scale_of[int_from_key(key, "secondary stratum")] = whole_at<int>(v, "scale_log2");
  return scale_of;
}

namespace {

struct Counts {
  std::uint64_t cases = 0, self_hit = 0, lost = 0, contact = 0;
};

std::string percent(double x) { return percent_text(x, "0%"); }

using Key = std::tuple<std::string, std::string, std::string>;  // kernel, scalar, policy
using PerScale = std::map<int, Counts>;
using ByParam = std::map<double, PerScale>;

// The secondary class's tallies: (kernel, scalar, policy) -> param -> scale -> counts,
// with the keys in file order.
struct Secondary {
  std::map<Key, ByParam> data;
  std::vector<Key> order;
};

Secondary secondary_counts(const nlohmann::json& results, const RecommendOptions& opt) {
  const std::map<int, int> scale_of = secondary_scales(results);
  Secondary out;
  for (const auto& t : results["tallies"]) {
    if (t.value("class", "") != "secondary") continue;
    const std::string kernel = t.at("kernel").get<std::string>();
    if (!opt.kernel.empty() && kernel != opt.kernel) continue;
    const auto key = std::make_tuple(kernel, t.at("scalar").get<std::string>(),
                                     t.value("policy", std::string("none")));
    if (!out.data.count(key)) out.order.push_back(key);
    auto& per_scale = out.data[key][t.value("param", 0.0)];
    for (const auto& [stratum, st] : Tally::from_json(t).strata) {
      const auto it = scale_of.find(stratum);
      if (it == scale_of.end())
        throw ResultsFormatError("secondary stratum " + std::to_string(stratum) + " has no legend");
      if (opt.scale_log2 && *opt.scale_log2 != it->second) continue;
      auto& c = per_scale[it->second];
      const auto& counts = st.outcomes;  // clang-14 captures no structured binding
      const auto get = [&](Outcome o) { return counts[static_cast<std::size_t>(o)]; };
      for (const auto n : counts) c.cases += n;
      c.self_hit += get(Outcome::self_hit);
      c.lost += get(Outcome::lost_contact);
      c.contact += get(Outcome::lost_contact) + get(Outcome::correct_hit);
    }
  }
  return out;
}

// The points in grid order, the chosen one and, per scale, its smallest clean value.
void fill_points(const ByParam& by_param, policy::Kind kind, Recommendation& rec) {
  std::vector<double> params;
  for (const auto& [p, _] : by_param) params.push_back(p);
  std::sort(params.rbegin(), params.rend());  // largest first: the grid's order
  std::set<int> scales;
  for (const auto& [p, per] : by_param)
    for (const auto& [s, _] : per) scales.insert(s);
  for (const double p : params) {
    Counts all;
    for (const auto& [s, c] : by_param.at(p)) {
      all.cases += c.cases;
      all.self_hit += c.self_hit;
      all.lost += c.lost;
      all.contact += c.contact;
    }
    rec.points.push_back({p, policy::label({kind, p}), clopper_pearson(all.self_hit, all.cases),
                          clopper_pearson(all.lost, all.contact)});
  }
  // The smallest parameter with no self-hit: the last clean point in grid order.
  for (std::size_t i = 0; i < rec.points.size(); ++i)
    if (rec.points[i].self_hit.count == 0 && rec.points[i].self_hit.n > 0) rec.chosen = i;
  for (const int s : scales) {
    ScaleVerdict v{s, std::nullopt};
    for (std::size_t i = 0; i < params.size(); ++i) {
      const auto& per = by_param.at(params[i]);
      const auto it = per.find(s);
      if (it != per.end() && it->second.cases > 0 && it->second.self_hit == 0) v.smallest_clean = i;
    }
    rec.scales.push_back(v);
  }
}

// The one plain sentence: the chosen value, or where no value works.
std::string verdict_sentence(const Recommendation& rec, bool swept) {
  std::ostringstream verdict;
  if (rec.chosen) {
    const auto& p = rec.points[*rec.chosen];
    verdict << (swept ? "smallest clean value " + p.label : p.label) << ": no self-hit in "
            << p.self_hit.n << " rays (rate < " << percent(p.self_hit.hi) << " at 95%), loses "
            << percent(p.lost_contact.value()) << " of " << p.lost_contact.n << " genuine contacts";
    return verdict.str();
  }
  verdict << (swept ? "no value of " + rec.policy + " on the grid is" : rec.policy + " is not")
          << " free of self-hits across the scales tried";
  std::vector<std::string> clean, dirty;
  for (const auto& v : rec.scales)
    (v.smallest_clean ? clean : dirty).push_back("2^" + std::to_string(v.scale_log2));
  if (!dirty.empty()) {
    verdict << (swept ? " (self-hits at every value at scale" : " (self-hits at scale");
    for (const auto& d : dirty) verdict << " " << d;
    verdict << ")";
  } else if (swept) {
    verdict << ": each scale has a clean value, but no single one serves all (";
    for (std::size_t i = 0; i < rec.scales.size(); ++i)
      verdict << (i ? ", " : "") << "2^" << rec.scales[i].scale_log2 << ": "
              << rec.points[*rec.scales[i].smallest_clean].label;
    verdict << ")";
  }
  return verdict.str();
}

}  // namespace

std::vector<Recommendation> recommend(const nlohmann::json& results, const RecommendOptions& opt) {
  validate_results(results);  // counts that add up, before any rate is computed from them
  return read_results([&] {
    Secondary secondary = secondary_counts(results, opt);
    std::vector<Recommendation> out;
    for (const auto& key : secondary.order) {
      Recommendation rec;
      std::tie(rec.kernel, rec.scalar, rec.policy) = key;
      policy::Kind kind = policy::Kind::none;
      policy::parse(rec.policy, kind);
      fill_points(secondary.data[key], kind, rec);
      rec.verdict = verdict_sentence(rec, policy::has_parameter(kind));
      out.push_back(std::move(rec));
    }
    return out;
  });
}

std::string recommend_markdown(const std::vector<Recommendation>& recs) {
  std::ostringstream md;
  md << "| kernel | scalar | policy | recommendation | self-hit rate (95% upper) | lost contact |\n"
     << "|---|---|---|---|---|---|\n";
  for (const auto& r : recs) {
    md << "| " << r.kernel << " | " << r.scalar << " | " << r.policy << " | ";
    if (r.chosen) {
      const auto& p = r.points[*r.chosen];
      md << p.label << " | " << p.self_hit.count << " / " << p.self_hit.n << " (< "
         << percent(p.self_hit.hi) << ") | " << percent(p.lost_contact.value()) << " of "
         << p.lost_contact.n << " |\n";
    } else {
      md << "**none works** | - | - |\n";
    }
  }
  md << "\n";
  for (const auto& r : recs)
    md << "- " << r.kernel << ", " << r.scalar << ", " << r.policy << ": " << r.verdict << ".\n";
  return md.str();
}

}  // namespace rayrobust::report
