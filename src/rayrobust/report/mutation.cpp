#include "rayrobust/report/mutation.hpp"

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "rayrobust/report/report_md.hpp"
#include "rayrobust/verify/json_util.hpp"

namespace rayrobust::report {
namespace {

struct Counts {
  std::uint64_t mutants = 0, stillborn = 0, equivalent = 0, killed = 0, survived = 0;
  void add(const std::string& fate) {
    ++mutants;
    if (fate == "stillborn") ++stillborn;
    if (fate == "equivalent") ++equivalent;
    if (fate == "killed") ++killed;
    if (fate == "survived") ++survived;
  }
  std::string score() const {
    const auto counted = killed + survived;
    if (counted == 0) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * double(killed) / double(counted));
    return buf;
  }
  std::vector<std::string> row(const std::string& family, const std::string& op) const {
    return {family,
            op,
            std::to_string(mutants),
            std::to_string(stillborn),
            std::to_string(equivalent),
            std::to_string(killed),
            std::to_string(survived),
            score()};
  }
};

const std::string& text_at(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_string())
    throw ResultsFormatError(where + ": \"" + key + "\" is not a string");
  return j[key].get_ref<const std::string&>();
}

std::string fate_of(const nlohmann::json& m, const std::string& where) {
  const auto& fate = text_at(m, "fate", where);
  if (fate != "killed" && fate != "survived" && fate != "stillborn" && fate != "equivalent")
    throw ResultsFormatError(where + ": fate \"" + fate + "\" is none of killed, survived, " +
                             "stillborn, equivalent");
  return fate;
}

}  // namespace

Section mutation_section(const nlohmann::json& m) {
  if (!m.is_object() || !m.contains("families") || !m["families"].is_object())
    throw ResultsFormatError("mutation.json: no \"families\" object");
  const auto seed = verify::whole_at<std::uint64_t>(m, "seed");
  const auto cases = verify::whole_at<std::uint64_t>(m, "cases");
  const auto sample = verify::whole_at<std::uint64_t>(m, "sample");
  Section s{"mutation", "Mutation score", {}};
  s.blocks.push_back(Paragraph{
      "Mutants of every correct kernel, made on its syntax tree by `tests/mutation/mutate.py` "
      "and judged by the kernel's own claims in a campaign of " +
      std::to_string(cases) + " cases per class and scalar (seed " + std::to_string(seed) +
      (sample ? ", a sample of " + std::to_string(sample) + " mutants per family" : "") +
      "). A mutant is killed when one of its kernel's claims breaks. The score is killed "
      "over killed and survived: stillborn mutants do not compile, equivalent ones have "
      "their argument in `tests/mutation/equivalent.json`."});
  Table t{
      {"family", "operator", "mutants", "stillborn", "equivalent", "killed", "survived", "score"},
      {false, false, true, true, true, true, true, true},
      {}};
  List survivors;
  for (const auto& [family, f] : m["families"].items()) {
    const std::string where = "mutation.json: family " + family;
    if (!f.is_object() || !f.contains("mutants") || !f["mutants"].is_array())
      throw ResultsFormatError(where + ": no \"mutants\" array");
    std::map<std::string, Counts> by_op;
    Counts all;
    for (const auto& mu : f["mutants"]) {
      if (!mu.is_object()) throw ResultsFormatError(where + ": a mutant is not an object");
      const std::string id = text_at(mu, "id", where);
      const auto fate = fate_of(mu, where + ", mutant " + id);
      by_op[text_at(mu, "op", where + ", mutant " + id)].add(fate);
      all.add(fate);
      if (fate == "survived") {
        const auto line = verify::whole_at<std::uint64_t>(mu, "line");
        std::string item =
            "`" + id + "` (" + text_at(mu, "what", where) + ", line " + std::to_string(line) + ")";
        if (mu.contains("reason") && mu["reason"].is_string())
          item += ": " + mu["reason"].get<std::string>();
        survivors.items.push_back(item);
      }
    }
    for (const auto& [op, c] : by_op) t.rows.push_back(c.row(family, op));
    t.rows.push_back(all.row(family, "**all**"));
  }
  s.blocks.push_back(t);
  s.blocks.push_back(Heading{"Survivors"});
  if (survivors.items.empty())
    s.blocks.push_back(Paragraph{"None."});
  else
    s.blocks.push_back(survivors);
  return s;
}

}  // namespace rayrobust::report
