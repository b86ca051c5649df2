#include "rayrobust/verify/gate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>
#include <string_view>

#include "rayrobust/verify/campaign.hpp"
#include "rayrobust/verify/markup.hpp"
#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::verify {
namespace {

// The outcomes a budget may bound: the wrong ones, and "crashed" (correct_hit, correct_miss
// and boundary are not faults).
constexpr Outcome budgetable_outcomes[] = {
    Outcome::false_hit, Outcome::false_miss, Outcome::leak,         Outcome::wrong_root,
    Outcome::nonfinite, Outcome::self_hit,   Outcome::lost_contact, Outcome::no_convergence};
bool budgetable(std::string_view outcome) {
  return outcome == "crashed" ||
         std::any_of(std::begin(budgetable_outcomes), std::end(budgetable_outcomes),
                     [&](Outcome o) { return to_string(o) == outcome; });
}
std::string budgetable_list() {
  std::string out;
  for (const auto o : budgetable_outcomes) out += std::string(to_string(o)) + ", ";
  return out + "crashed";
}

std::string string_field(const nlohmann::json& b, const char* key, const std::string& where,
                         std::string fallback, bool required) {
  if (!b.contains(key)) {
    if (required) throw BudgetError(where + ": \"" + key + "\" is missing");
    return fallback;
  }
  if (!b[key].is_string() || b[key].get<std::string>().empty())
    throw BudgetError(where + ": \"" + key + "\" must be a non-empty string");
  return b[key].get<std::string>();
}

// The first string field `key` inside a record (a counterexample, a worst case), or "".
std::string find_string(const nlohmann::json& j, const char* key) {
  if (j.is_object()) {
    if (j.contains(key) && j[key].is_string()) return j[key].get<std::string>();
    for (const auto& [k, v] : j.items())
      if (auto r = find_string(v, key); !r.empty()) return r;
  } else if (j.is_array()) {
    for (const auto& v : j)
      if (auto r = find_string(v, key); !r.empty()) return r;
  }
  return "";
}
std::string find_replay(const nlohmann::json& j) { return find_string(j, "replay"); }

std::string rate_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace

std::vector<Budget> read_budgets(const nlohmann::json& file) {
  if (!file.is_object()) throw BudgetError("a budget file is a JSON object {\"budgets\": [...]}");
  for (const auto& [k, v] : file.items())
    if (k != "budgets" && k != "$schema" && k != "description")
      throw BudgetError("unknown key \"" + k + "\" (a budget file has \"budgets\")");
  if (!file.contains("budgets") || !file["budgets"].is_array())
    throw BudgetError("\"budgets\" must be an array of budgets");
  std::vector<Budget> out;
  std::size_t i = 0;
  for (const auto& b : file["budgets"]) {
    ++i;
    Budget budget;
    budget.where = "budget " + std::to_string(i);
    if (!b.is_object()) throw BudgetError(budget.where + ": a budget is a JSON object");
    for (const auto& [k, v] : b.items())
      if (k != "kernel" && k != "scalar" && k != "class" && k != "outcome" && k != "max_rate" &&
          k != "note")
        throw BudgetError(budget.where + ": unknown key \"" + k +
                          "\" (kernel, scalar, class, outcome, max_rate, note)");
    budget.kernel = string_field(b, "kernel", budget.where, "*", true);
    budget.scalar = string_field(b, "scalar", budget.where, "*", false);
    if (budget.scalar != "*" && budget.scalar != "float" && budget.scalar != "double")
      throw BudgetError(budget.where + ": \"scalar\" must be float, double or *");
    budget.cls = string_field(b, "class", budget.where, "*", false);
    budget.outcome = string_field(b, "outcome", budget.where, "", true);
    if (!budgetable(budget.outcome))
      throw BudgetError(budget.where + ": unknown outcome \"" + budget.outcome + "\" (" +
                        budgetable_list() + ")");
    if (!b.contains("max_rate") || !b["max_rate"].is_number())
      throw BudgetError(budget.where + ": \"max_rate\" must be a number from 0 to 1");
    budget.max_rate = b["max_rate"].get<double>();
    if (!(budget.max_rate >= 0 && budget.max_rate <= 1))
      throw BudgetError(budget.where + ": \"max_rate\" must be from 0 to 1");
    if (b.contains("note") && !b["note"].is_string())
      throw BudgetError(budget.where + ": \"note\" must be a string");
    out.push_back(budget);
  }
  return out;
}

std::vector<GateCheck> gate_checks(const nlohmann::json& results,
                                   const std::vector<std::string>& kernels,
                                   const std::vector<Budget>& budgets) {
  const std::set<std::string> checked(kernels.begin(), kernels.end());
  std::vector<GateCheck> out;
  for (const auto& c : results.at("claims")) {
    const std::string kernel = c.at("kernel");
    if (!checked.count(kernel)) continue;
    GateCheck g;
    g.kernel = kernel;
    g.scalar = c.at("scalar");
    const std::string policy = c.value("policy", "");
    g.name =
        "claim " + c.at("claim").get<std::string>() + (policy.empty() ? "" : " under " + policy);
    const auto broken = c.at("broken").get<std::uint64_t>();
    const auto tried = c.at("tried").get<std::uint64_t>();
    g.passed = c.at("held").get<bool>();
    if (!g.passed) {
      g.message = "broken on " + std::to_string(broken) + " of " + std::to_string(tried) + " cases";
      if (c.contains("counterexample") && c["counterexample"].is_object() &&
          c["counterexample"].value("outcome", "") == "crashed")
        g.message += " (the kernel crashed or hung: " +
                     c["counterexample"].value("failure", std::string("?")) + ")";
      g.replay = find_replay(c.value("counterexample", nlohmann::json()));
    }
    out.push_back(std::move(g));
  }
  for (const auto& b : budgets) {
    const auto kernel_globs = split_globs(b.kernel);
    const auto class_globs = split_globs(b.cls);
    bool matched = false;
    for (const auto& t : results.at("tallies")) {
      const std::string kernel = t.at("kernel"), scalar = t.at("scalar"), cls = t.at("class");
      if (t.value("policy", "none") != "none" || !checked.count(kernel) ||
          !matches_any(kernel_globs, kernel) || (b.scalar != "*" && b.scalar != scalar) ||
          !matches_any(class_globs, cls))
        continue;
      matched = true;
      // Schema 3 leaves zero counts out.
      const std::uint64_t crashes = t.value("crashed", std::uint64_t(0));
      const std::uint64_t cases = t.at("cases").get<std::uint64_t>() + crashes;
      const std::uint64_t count =
          b.outcome == "crashed" ? crashes : t.at("outcomes").value(b.outcome, std::uint64_t(0));
      const double rate = cases ? double(count) / double(cases) : 0.0;
      GateCheck g;
      g.kernel = kernel;
      g.scalar = scalar;
      g.name = "budget " + b.outcome + " on " + cls + " <= " + rate_text(b.max_rate);
      g.passed = rate <= b.max_rate;
      if (!g.passed) {
        g.message = std::to_string(count) + " of " + std::to_string(cases) + " cases (" +
                    rate_text(rate) + ") > " + rate_text(b.max_rate) + " (" + b.where + ")";
        // A worst case of that outcome, or a crashed case.
        if (b.outcome == "crashed") {
          g.replay = find_replay(t["crashes"]);
        } else {
          for (const auto& w : t.value("worst", nlohmann::json::array()))
            if (find_string(w, "outcome") == b.outcome) {
              g.replay = find_replay(w);
              break;
            }
        }
      }
      out.push_back(std::move(g));
    }
    if (!matched) {
      GateCheck g;
      g.name = b.where + " (kernel \"" + b.kernel + "\", scalar " + b.scalar + ", class \"" +
               b.cls + "\")";
      g.passed = false;
      g.message =
          "it matches no checked kernel, scalar and class of this run, so it checks nothing";
      out.push_back(std::move(g));
    }
  }
  return out;
}

std::string failure_line(const GateCheck& c) {
  std::string s = "FAIL ";
  if (!c.kernel.empty()) s += c.kernel + " " + c.scalar + " ";
  s += c.name + ": " + c.message;
  if (!c.replay.empty()) s += "; replay: " + c.replay;
  return s;
}

std::string junit_xml(const std::vector<GateCheck>& checks, double seconds) {
  const auto failures =
      std::count_if(checks.begin(), checks.end(), [](const GateCheck& c) { return !c.passed; });
  char time[32];
  std::snprintf(time, sizeof time, "%.3f", seconds);
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"rayrobust check\" tests=\"" + std::to_string(checks.size()) +
       "\" failures=\"" + std::to_string(failures) + "\" time=\"" + time + "\">\n";
  x += "  <testsuite name=\"rayrobust check\" tests=\"" + std::to_string(checks.size()) +
       "\" failures=\"" + std::to_string(failures) + "\" errors=\"0\" skipped=\"0\" time=\"" +
       time + "\">\n";
  for (const auto& c : checks) {
    const std::string cls = c.kernel.empty() ? "rayrobust.budgets" : c.kernel + "." + c.scalar;
    x += "    <testcase classname=\"" + escape_markup(cls) + "\" name=\"" + escape_markup(c.name) +
         "\" time=\"0\"";
    if (c.passed) {
      x += "/>\n";
      continue;
    }
    x += ">\n      <failure message=\"" + escape_markup(c.message) + "\" type=\"" +
         (c.name.rfind("claim", 0) == 0 ? "claim" : "budget") + "\">" +
         escape_markup(failure_line(c)) + "</failure>\n    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

}  // namespace rayrobust::verify
