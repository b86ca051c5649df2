// The report's mutation section (report/mutation.cpp) on a small mutation.json written
// here: the counts per family and operator, the score, every survivor listed with its
// reason, and files it cannot read refused with ResultsFormatError.
#include "rayrobust/report/mutation.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "rayrobust/report/report_md.hpp"

namespace rp = rayrobust::report;

namespace {

nlohmann::json mutant(const std::string& id, const std::string& op, const std::string& fate) {
  return {{"id", id},  {"name", "x"},       {"variant", "sphere.naive"},
          {"op", op},  {"what", "w " + id}, {"function", "f"},
          {"line", 7}, {"snippet", "s"},    {"fate", fate}};
}

nlohmann::json small() {
  nlohmann::json m = {
      {"seed", 3}, {"cases", 100}, {"sample", 0}, {"families", nlohmann::json::object()}};
  auto& rows = m["families"]["sphere"]["mutants"] = nlohmann::json::array();
  rows.push_back(mutant("a", "sign", "killed"));
  rows.push_back(mutant("b", "sign", "killed"));
  rows.push_back(mutant("c", "sign", "survived"));
  rows.push_back(mutant("d", "relational", "stillborn"));
  rows.push_back(mutant("e", "relational", "equivalent"));
  rows.back()["reason"] = "the same bits";
  rows.push_back(mutant("f", "relational", "survived"));
  rows.back()["reason"] = "ties only";
  return m;
}

const rp::Table& table_of(const rp::Section& s) {
  for (const auto& b : s.blocks)
    if (const auto* t = std::get_if<rp::Table>(&b)) return *t;
  throw std::runtime_error("no table");
}

}  // namespace

TEST(MutationSection, CountsAndScorePerOperatorAndFamily) {
  const auto s = rp::mutation_section(small());
  const auto& t = table_of(s);
  ASSERT_EQ(t.rows.size(), 3u);  // relational, sign, all
  const std::vector<std::string> relational = {"sphere", "relational", "3", "1",
                                               "1",      "0",          "1", "0.0%"};
  const std::vector<std::string> sign = {"sphere", "sign", "3", "0", "0", "2", "1", "66.7%"};
  const std::vector<std::string> all = {"sphere", "**all**", "6", "1", "1", "2", "2", "50.0%"};
  EXPECT_EQ(t.rows[0], relational);
  EXPECT_EQ(t.rows[1], sign);
  EXPECT_EQ(t.rows[2], all);
}

TEST(MutationSection, ListsEverySurvivorWithItsReason) {
  const auto s = rp::mutation_section(small());
  const rp::List* survivors = nullptr;
  for (const auto& b : s.blocks)
    if (const auto* l = std::get_if<rp::List>(&b)) survivors = l;
  ASSERT_NE(survivors, nullptr);
  ASSERT_EQ(survivors->items.size(), 2u);
  EXPECT_EQ(survivors->items[0], "`c` (w c, line 7)");
  EXPECT_EQ(survivors->items[1], "`f` (w f, line 7): ties only");
}

TEST(MutationSection, RefusesWhatItCannotRead) {
  auto bad_fate = small();
  bad_fate["families"]["sphere"]["mutants"][0]["fate"] = "maybe";
  EXPECT_THROW(rp::mutation_section(bad_fate), rp::ResultsFormatError);
  auto no_families = small();
  no_families.erase("families");
  EXPECT_THROW(rp::mutation_section(no_families), rp::ResultsFormatError);
  auto bad_line = small();
  bad_line["families"]["sphere"]["mutants"][2]["line"] = 2.5;
  EXPECT_THROW(rp::read_results([&] { return rp::mutation_section(bad_line); }),
               rp::ResultsFormatError);
  auto not_array = small();
  not_array["families"]["sphere"]["mutants"] = 3;
  EXPECT_THROW(rp::mutation_section(not_array), rp::ResultsFormatError);
}
