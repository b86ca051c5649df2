// The Markdown report against a committed results file (tests/data/small_results.json,
// schema 5, from `rayrobust run --seed 3 --cases 150 --policy-cases 60 --include-wrong
// --kernels 'triangle.moller_trumbore,triangle.wrong.woop_strict_edge,sphere.naive,
// sphere.wrong.press_far_root' --classes 'generic,near_edge,far_origin,shared_edge,secondary,
// grazing,inside_origin' --policies 'none,tmin_abs,edge_tolerance,offset_error_bound,
// wrong.offset_side'`): every tally's row carries exactly the file's numbers, every claim's
// row its verdict, and files this version cannot read are refused with
// ResultsFormatError.
#include "rayrobust/report/report_md.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "rayrobust/verify/campaign.hpp"

#ifndef RAYROBUST_TEST_DATA
#error "RAYROBUST_TEST_DATA must name the directory of test data"
#endif

namespace rv = rayrobust::verify;
namespace rp = rayrobust::report;

namespace {

nlohmann::json load_small_results() {
  const std::string path = std::string(RAYROBUST_TEST_DATA) + "/small_results.json";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return nlohmann::json::parse(in);
}

const nlohmann::json& small_results() {
  static const nlohmann::json j = load_small_results();
  return j;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(' ');
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(' ') - b + 1);
}

// The cells of a table row "| a | b \| c | d |": split on unescaped '|', unescape
// "\|", trim; the empty pieces before the first and after the last '|' are dropped.
std::vector<std::string> cells_of(const std::string& row) {
  std::vector<std::string> cells;
  std::string cur;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (row[i] == '\\' && i + 1 < row.size() && row[i + 1] == '|') {
      cur += '|';
      ++i;
    } else if (row[i] == '|') {
      cells.push_back(trim(cur));
      cur.clear();
    } else {
      cur += row[i];
    }
  }
  cells.push_back(trim(cur));
  if (!cells.empty() && cells.front().empty()) cells.erase(cells.begin());
  if (!cells.empty() && cells.back().empty()) cells.pop_back();
  return cells;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// The tables of the sections whose heading starts with `heading_prefix`, one per section.
std::vector<Table> tables_under(const std::string& md, const std::string& heading_prefix,
                                std::vector<std::string>* headings = nullptr) {
  std::vector<Table> out;
  const auto lines = lines_of(md);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind(heading_prefix, 0) != 0) continue;
    if (headings) headings->push_back(lines[i]);
    // The first table after the heading, before the next heading.
    std::size_t k = i + 1;
    while (k < lines.size() && lines[k].rfind("|", 0) != 0 && lines[k].rfind("#", 0) != 0) ++k;
    Table t;
    if (k < lines.size() && lines[k].rfind("|", 0) == 0) {
      t.header = cells_of(lines[k]);
      k += 2;  // header and the |---| separator
      for (; k < lines.size() && lines[k].rfind("|", 0) == 0; ++k)
        t.rows.push_back(cells_of(lines[k]));
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::size_t column(const Table& t, const std::string& name) {
  for (std::size_t i = 0; i < t.header.size(); ++i)
    if (t.header[i] == name) return i;
  ADD_FAILURE() << "no column \"" << name << "\"";
  return 0;
}

// A count cell: "0", or "N (x%)" with N > 0. Returns N, or -1 if the cell is malformed.
long long count_in(const std::string& cell) {
  static const std::regex form(R"(^(0|[1-9][0-9]*) \([0-9.e+-]+%\)$)");
  if (cell == "0") return 0;
  std::smatch m;
  if (!std::regex_match(cell, m, form)) return -1;
  return std::stoll(m[1].str());
}

// Schema 3 leaves the outcomes with no case out.
std::uint64_t outcome(const nlohmann::json& tally, const char* name) {
  return tally.at("outcomes").value(name, std::uint64_t(0));
}

TEST(ReportMarkdown, TestDataIsNotVacuous) {
  const auto& r = small_results();
  ASSERT_EQ(r.at("schema_version"), rv::results_schema_version);
  ASSERT_FALSE(r.at("tallies").empty());
  std::uint64_t false_hits = 0, false_misses = 0, leaks = 0, broken_claims = 0, held_claims = 0;
  std::uint64_t policy_tallies = 0, self_hits = 0;
  for (const auto& t : r.at("tallies")) {
    policy_tallies += t.value("policy", std::string("none")) != "none";
    self_hits += outcome(t, "self_hit");
    false_hits += outcome(t, "false_hit");
    false_misses += outcome(t, "false_miss");
    leaks += outcome(t, "leak");
  }
  for (const auto& c : r.at("claims"))
    (c.at("held").get<bool>() ? held_claims : broken_claims) += 1;
  EXPECT_GT(false_hits, 0u);
  EXPECT_GT(false_misses, 0u);
  EXPECT_GT(leaks, 0u);
  EXPECT_GT(broken_claims, 0u);
  EXPECT_GT(held_claims, 0u);
  EXPECT_GT(policy_tallies, 0u);
  EXPECT_GT(self_hits, 0u);
  EXPECT_FALSE(r.at("ulp_maps").empty());
}

// The tallies the family tables show: no policy, not the secondary class.
bool in_family_tables(const nlohmann::json& t) {
  return t.value("policy", std::string("none")) == "none" && t.at("class") != "secondary";
}

TEST(ReportMarkdown, EveryTallyRowCarriesTheFilesNumbers) {
  const auto& r = small_results();
  const std::string md = rp::report_markdown(r);
  std::vector<std::string> headings;
  const auto tables = tables_under(md, "### Family `", &headings);
  ASSERT_FALSE(tables.empty()) << md;

  // Each family appears once, with a table.
  std::map<std::string, int> families;
  for (const auto& t : r.at("tallies")) {
    if (!in_family_tables(t)) continue;
    const auto kernel = t.at("kernel").get<std::string>();
    families[kernel.substr(0, kernel.find('.'))] = 0;
  }
  ASSERT_EQ(headings.size(), families.size());
  for (const auto& h : headings) {
    const auto name = h.substr(std::string("### Family `").size());
    ASSERT_FALSE(name.empty());
    EXPECT_EQ(families.count(name.substr(0, name.size() - 1)), 1u) << h;
  }

  // (class, `kernel`, scalar) -> the row's cells, each key exactly once.
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::string>> rows;
  std::size_t n_rows = 0;
  const Table& t0 = tables.front();
  for (const auto& table : tables) {
    ASSERT_EQ(table.header, t0.header);
    for (const auto& row : table.rows) {
      ASSERT_EQ(row.size(), table.header.size()) << "a row with the wrong number of cells";
      ++n_rows;
      const auto key = std::make_tuple(row[column(table, "class")], row[column(table, "kernel")],
                                       row[column(table, "scalar")]);
      EXPECT_TRUE(rows.emplace(key, row).second) << "two rows for one (class, kernel, scalar)";
    }
  }
  std::size_t shown = 0;
  for (const auto& t : r.at("tallies")) shown += in_family_tables(t);
  EXPECT_EQ(n_rows, shown);

  const std::size_t c_cases = column(t0, "cases"), c_fh = column(t0, "false hit"),
                    c_fm = column(t0, "false miss"), c_leak = column(t0, "leak"),
                    c_nf = column(t0, "non-finite"), c_bd = column(t0, "boundary");
  for (const auto& t : r.at("tallies")) {
    if (!in_family_tables(t)) continue;
    const auto key = std::make_tuple(t.at("class").get<std::string>(),
                                     "`" + t.at("kernel").get<std::string>() + "`",
                                     t.at("scalar").get<std::string>());
    SCOPED_TRACE(std::get<0>(key) + " " + std::get<1>(key) + " " + std::get<2>(key));
    const auto found = rows.find(key);
    ASSERT_NE(found, rows.end()) << "no row for this tally";
    const auto& row = found->second;
    EXPECT_EQ(row[c_cases], std::to_string(t.at("cases").get<std::uint64_t>()));
    EXPECT_EQ(count_in(row[c_fh]), static_cast<long long>(outcome(t, "false_hit"))) << row[c_fh];
    EXPECT_EQ(count_in(row[c_fm]), static_cast<long long>(outcome(t, "false_miss"))) << row[c_fm];
    EXPECT_EQ(count_in(row[c_leak]), static_cast<long long>(outcome(t, "leak"))) << row[c_leak];
    EXPECT_EQ(count_in(row[c_nf]), static_cast<long long>(outcome(t, "nonfinite"))) << row[c_nf];
    EXPECT_EQ(count_in(row[c_bd]), static_cast<long long>(outcome(t, "boundary"))) << row[c_bd];
  }
}

TEST(ReportMarkdown, ClaimRowsSayHeldOrBrokenAsTheFileDoes) {
  const auto& r = small_results();
  const std::string md = rp::report_markdown(r);
  const auto tables = tables_under(md, "## 6. Claims");
  ASSERT_EQ(tables.size(), 1u) << md;
  const Table& t = tables.front();
  ASSERT_EQ(t.rows.size(), r.at("claims").size());
  const std::size_t c_kernel = column(t, "kernel"), c_scalar = column(t, "scalar"),
                    c_claim = column(t, "claim"), c_held = column(t, "held"),
                    c_tried = column(t, "cases tried"), c_broken = column(t, "broken"),
                    c_policy = column(t, "policy");

  // (`kernel`, scalar, policy + claim name) -> row, each key exactly once.
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::string>> rows;
  for (const auto& row : t.rows) {
    ASSERT_EQ(row.size(), t.header.size()) << "a row with the wrong number of cells";
    const auto& claim = row[c_claim];
    const auto colon = claim.find(": ");
    ASSERT_NE(colon, std::string::npos) << claim;
    const auto key =
        std::make_tuple(row[c_kernel], row[c_scalar], row[c_policy] + " " + claim.substr(0, colon));
    EXPECT_TRUE(rows.emplace(key, row).second) << "two rows for one claim";
  }
  for (const auto& c : r.at("claims")) {
    const auto name = c.at("claim").get<std::string>();
    const auto policy = c.value("policy", std::string());
    const auto key = std::make_tuple("`" + c.at("kernel").get<std::string>() + "`",
                                     c.at("scalar").get<std::string>(),
                                     (policy.empty() ? "-" : policy) + " " + name);
    SCOPED_TRACE(std::get<0>(key) + " " + std::get<1>(key) + " " + name);
    const auto found = rows.find(key);
    ASSERT_NE(found, rows.end()) << "no row for this claim";
    const auto& row = found->second;
    EXPECT_EQ(row[c_claim], name + ": " + c.at("statement").get<std::string>());
    EXPECT_EQ(row[c_held], c.at("held").get<bool>() ? "held" : "**broken**");
    EXPECT_EQ(row[c_tried], std::to_string(c.at("tried").get<std::uint64_t>()));
    EXPECT_EQ(row[c_broken], std::to_string(c.at("broken").get<std::uint64_t>()));
  }
}

TEST(ReportMarkdown, IsAFunctionOfTheFile) {
  const auto& r = small_results();
  EXPECT_EQ(rp::report_markdown(r), rp::report_markdown(r));
  // Timings enter only the timing cells: the columns whose header says "ns per" (the
  // summary's ns per test, the oracle's ns per case, in all and by stage) and the
  // environment's timing rows. Two files that differ only in timings give reports that
  // differ only there.
  auto other = r;
  other["timings"]["date"] = "2000-01-01T00:00:00Z";
  other["timings"]["wall_seconds"] = 12345.0;
  for (auto& k : other["timings"]["kernels"]["ns_per_case"]) k = 1.5;
  for (auto& o : other["timings"]["oracle"]) {
    o["ns_per_case"] = 7.0;
    if (o.contains("by_stage"))
      for (auto& [stage, b] : o["by_stage"].items()) b["ns_per_case"] = 3.0;
  }
  const auto a = lines_of(rp::report_markdown(r)), b = lines_of(rp::report_markdown(other));
  ASSERT_EQ(a.size(), b.size());
  std::size_t differing = 0;
  std::vector<std::string> header;  // of the table the line is in
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].rfind("|", 0) != 0) {
      header.clear();
    } else if (header.empty()) {
      header = cells_of(a[i]);
    }
    if (a[i] == b[i]) continue;
    ++differing;
    const bool timing_row =
        a[i].rfind("| date", 0) == 0 || a[i].rfind("| campaign wall time", 0) == 0;
    if (timing_row) continue;
    const auto x = cells_of(a[i]), y = cells_of(b[i]);
    ASSERT_EQ(x.size(), y.size()) << a[i];
    ASSERT_EQ(x.size(), header.size()) << a[i];
    for (std::size_t c = 0; c < x.size(); ++c)
      EXPECT_TRUE(x[c] == y[c] || header[c].find("ns per") != std::string::npos)
          << "column \"" << header[c] << "\":\n"
          << a[i] << "\n"
          << b[i];
  }
  EXPECT_GT(differing, 0u);  // the timings are shown
}

// The oracle's table: a row per entry of the file's "oracle", its stage shares those of the
// file's counts (which add up to the cases: the reader refuses a file where they do not),
// and the secondary class shown without stages.
TEST(ReportMarkdown, OracleRowsCarryTheFilesStages) {
  const auto& r = small_results();
  const auto tables = tables_under(rp::report_markdown(r), "## 10. Oracle");
  ASSERT_EQ(tables.size(), 1u);
  const Table& t = tables.front();
  ASSERT_EQ(t.rows.size(), r.at("oracle").size());
  const auto c_cases = column(t, "cases"),
             c_decided = column(t, "decided by: interval / ring / rational"),
             c_rounded = column(t, "t rounded by: interval / ring / rational"),
             c_no_t = column(t, "no t"), c_nonfinite = column(t, "non-finite input");
  // A share cell against its count: "0", "100%", "<0.1%", ">99.9%" or one decimal.
  const auto agrees = [](const std::string& cell, std::uint64_t n, std::uint64_t of) {
    if (n == 0) return cell == "0";
    if (n == of) return cell == "100%";
    const double p = 100.0 * double(n) / double(of);
    if (p < 0.1) return cell == "<0.1%";
    if (p > 99.9) return cell == ">99.9%";
    return cell.back() == '%' && std::abs(std::stod(cell) - p) <= 0.05 + 1e-9;
  };
  const auto split = [](const std::string& cell) {
    std::vector<std::string> parts;
    std::size_t at = 0;
    for (std::size_t k; (k = cell.find(" / ", at)) != std::string::npos; at = k + 3)
      parts.push_back(cell.substr(at, k - at));
    parts.push_back(cell.substr(at));
    return parts;
  };
  bool ring = false, interval = false, secondary = false;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& o = r.at("oracle")[i];
    const auto& row = t.rows[i];
    SCOPED_TRACE(o.dump());
    const auto cases = o.at("cases").get<std::uint64_t>();
    EXPECT_EQ(row[c_cases], std::to_string(cases));
    if (!o.contains("decided")) {
      EXPECT_EQ(o.at("class"), "secondary");
      EXPECT_EQ(row[c_decided], "-");
      secondary = true;
      continue;
    }
    const char* stages[] = {"interval", "ring", "rational"};
    for (const auto& [key, col] :
         {std::pair{"decided", c_decided}, std::pair{"rounded", c_rounded}}) {
      const auto parts = split(row[col]);
      ASSERT_EQ(parts.size(), 3u) << row[col];
      std::uint64_t sum = 0;
      for (const auto& [stage, n] : o.at(key).items()) sum += n.get<std::uint64_t>();
      EXPECT_EQ(sum, cases) << key;
      for (std::size_t k = 0; k < 3; ++k)
        EXPECT_TRUE(agrees(parts[k], o.at(key).value(stages[k], std::uint64_t(0)), cases))
            << key << " " << stages[k] << ": " << parts[k];
    }
    EXPECT_TRUE(agrees(row[c_no_t], o.at("rounded").value("none", std::uint64_t(0)), cases))
        << row[c_no_t];
    EXPECT_TRUE(agrees(row[c_nonfinite], o.at("decided").value("none", std::uint64_t(0)), cases))
        << row[c_nonfinite];
    interval = interval || o.at("decided").contains("interval");
    ring = ring || o.at("decided").contains("ring");
  }
  // The test data is not vacuous.
  EXPECT_TRUE(interval);
  EXPECT_TRUE(ring);
  EXPECT_TRUE(secondary);
}

// A file with FMA twins (kernels of build "fma") names the FMA build's flags; one without
// (like the committed file, written before the FMA build existed) does not.
TEST(ReportMarkdown, NamesTheFmaBuildWhenTheFileHasTwins) {
  auto j = small_results();
  EXPECT_EQ(rp::report_markdown(j).find("FMA build"), std::string::npos);
  j["environment"]["fma_contraction"] = {{"kernels", false},
                                         {"fma_variants", true},
                                         {"fma_flags", "-ffp-contract=fast -mfma"},
                                         {"cpu_has_fma", true}};
  j["kernels"].push_back({{"name", "triangle.buss@fma"},
                          {"family", "triangle"},
                          {"build", "fma"},
                          {"deliberately_wrong", false}});
  EXPECT_NE(rp::report_markdown(j).find("the FMA build (-ffp-contract=fast -mfma)"),
            std::string::npos);
}

// A tally whose kernel did not take some cases (counter "unsupported") is listed with their
// number in the crashes section, apart from the crashes; a file without any lists none.
TEST(ReportMarkdown, ListsTheCasesAKernelDidNotTake) {
  auto j = small_results();
  const std::string title = "Cases a plugin's kernel does not take";
  EXPECT_EQ(rp::report_markdown(j).find(title), std::string::npos);
  auto& t = j["tallies"][0];
  t["counters"]["unsupported"] = 1234;
  const std::string md = rp::report_markdown(j);
  const auto at = md.find(title);
  ASSERT_NE(at, std::string::npos);
  const std::string row = "| `" + t["kernel"].get<std::string>() + "` | " +
                          t["scalar"].get<std::string>() + " | " + t["class"].get<std::string>() +
                          " |";
  const auto r = md.find(row, at);
  ASSERT_NE(r, std::string::npos);
  EXPECT_NE(md.substr(r, md.find('\n', r) - r).find("| 1234 |"), std::string::npos);
}

TEST(ReportMarkdown, RefusesAFileWithoutSchemaVersion) {
  auto j = small_results();
  j.erase("schema_version");
  EXPECT_THROW(rp::report_markdown(j), rp::ResultsFormatError);
}

TEST(ReportMarkdown, RefusesAnotherSchemaVersion) {
  auto j = small_results();
  j["schema_version"] = rv::results_schema_version + 1;
  EXPECT_THROW(rp::report_markdown(j), rp::ResultsFormatError);
  j["schema_version"] = "2";
  EXPECT_THROW(rp::report_markdown(j), rp::ResultsFormatError);
}

TEST(ReportMarkdown, RefusesATallyWithoutOutcomes) {
  auto j = small_results();
  ASSERT_FALSE(j.at("tallies").empty());
  j["tallies"][0].erase("outcomes");
  EXPECT_THROW(rp::report_markdown(j), rp::ResultsFormatError);
}

TEST(ReportMarkdown, RefusesOtherMalformedFiles) {
  EXPECT_THROW(rp::report_markdown(nlohmann::json::array()), rp::ResultsFormatError);
  EXPECT_THROW(rp::report_markdown(nlohmann::json()), rp::ResultsFormatError);
  EXPECT_THROW(rp::report_markdown(nlohmann::json{{"schema_version", 1}}), rp::ResultsFormatError);
  auto j = small_results();
  j["tallies"][0]["outcomes"]["leak"] = "many";
  EXPECT_THROW(rp::report_markdown(j), rp::ResultsFormatError);
  j = small_results();
  j["claims"][0].erase("held");
  EXPECT_THROW(rp::report_markdown(j), rp::ResultsFormatError);
}

}  // namespace

// The nine sections, in order, whatever the file holds.
TEST(ReportMarkdown, HasTheElevenSectionsInOrder) {
  const std::string md = rp::report_markdown(small_results());
  const char* titles[] = {"## 1. Summary",           "## 2. Per family",
                          "## 3. ULP-grid maps",     "## 4. Distance from the origin",
                          "## 5. Policies",          "## 6. Claims",
                          "## 7. Worst cases",       "## 8. Plugins and third-party libraries",
                          "## 9. Crashes and hangs", "## 10. Oracle",
                          "## 11. Environment"};
  std::size_t at = 0;
  for (const char* t : titles) {
    const auto found = md.find(std::string("\n") + t + "\n", at);
    ASSERT_NE(found, std::string::npos) << t;
    at = found + 1;
  }
}

// The summary aggregates each kernel and scalar over its classes (no policy): its
// counts are the sums of the file's tallies.
TEST(ReportMarkdown, SummaryRowsAreTheSumsOfTheTallies) {
  const auto& r = small_results();
  const std::string md = rp::report_markdown(r);
  const auto tables = tables_under(md, "## 1. Summary");
  ASSERT_EQ(tables.size(), 1u);
  const Table& t = tables.front();
  std::map<std::pair<std::string, std::string>, std::array<std::uint64_t, 4>> sums;
  for (const auto& x : r.at("tallies")) {
    if (!in_family_tables(x)) continue;
    auto& s = sums[{x.at("kernel").get<std::string>(), x.at("scalar").get<std::string>()}];
    s[0] += x.at("cases").get<std::uint64_t>();
    s[1] += outcome(x, "false_hit");
    s[2] += outcome(x, "false_miss");
    s[3] += outcome(x, "leak");
  }
  ASSERT_EQ(t.rows.size(), sums.size());
  const auto c_kernel = column(t, "kernel"), c_scalar = column(t, "scalar"),
             c_cases = column(t, "cases"), c_fh = column(t, "false hit"),
             c_fm = column(t, "false miss"), c_leak = column(t, "leak");
  // A rate cell: "0 [0, x%]" or "N: x% [lo, hi]".
  const auto count = [](const std::string& cell) {
    return std::stoull(cell.substr(0, cell.find_first_of(": ")));
  };
  for (const auto& row : t.rows) {
    std::string kernel = row[c_kernel];
    kernel = kernel.substr(1, kernel.find('`', 1) - 1);
    const auto it = sums.find({kernel, row[c_scalar]});
    ASSERT_NE(it, sums.end()) << kernel;
    EXPECT_EQ(row[c_cases], std::to_string(it->second[0])) << kernel;
    EXPECT_EQ(count(row[c_fh]), it->second[1]) << kernel;
    EXPECT_EQ(count(row[c_fm]), it->second[2]) << kernel;
    EXPECT_EQ(count(row[c_leak]), it->second[3]) << kernel;
  }
}

// Every map of the file is tabulated with its counts.
TEST(ReportMarkdown, MapRowsCarryTheMapsCounts) {
  const auto& r = small_results();
  const std::string md = rp::report_markdown(r);
  const auto tables = tables_under(md, "## 3. ULP-grid maps");
  ASSERT_EQ(tables.size(), 1u);
  ASSERT_EQ(tables[0].rows.size(), r.at("ulp_maps").size());
  const auto c_fh = column(tables[0], "false hit"), c_fm = column(tables[0], "false miss");
  for (std::size_t i = 0; i < tables[0].rows.size(); ++i) {
    const auto& m = r.at("ulp_maps")[i];
    EXPECT_EQ(count_in(tables[0].rows[i][c_fh]),
              static_cast<long long>(m.at("counts").value("false_hit", 0)));
    EXPECT_EQ(count_in(tables[0].rows[i][c_fm]),
              static_cast<long long>(m.at("counts").value("false_miss", 0)));
  }
}

TEST(ReportMarkdown, RefusesAnOldSchemaSayingSo) {
  auto j = small_results();
  j["schema_version"] = 1;
  try {
    rp::report_markdown(j);
    FAIL() << "accepted schema version 1";
  } catch (const rp::ResultsFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("older"), std::string::npos) << e.what();
  }
}

// The worst cases: each kernel and scalar once, with at most worst_reported rows, its most
// severe cases first, exactly the ones results.json keeps for it (found when results.json
// began to keep only those: a kernel's tallies without any listed it again, with the rows of
// its first tally).
TEST(ReportMarkdown, WorstCasesListEachKernelAndScalarOnce) {
  const auto& r = small_results();
  const auto tables = tables_under(rp::report_markdown(r), "## 7. Worst cases");
  ASSERT_EQ(tables.size(), 1u);
  const Table& t = tables.front();
  const auto c_kernel = column(t, "kernel"), c_scalar = column(t, "scalar"),
             c_replay = column(t, "replay");
  // (`kernel`, scalar) -> the replay commands of its rows, in order.
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> rows;
  std::vector<std::pair<std::string, std::string>> order;
  for (const auto& row : t.rows) {
    const auto key = std::make_pair(row[c_kernel], row[c_scalar]);
    if (order.empty() || order.back() != key) order.push_back(key);
    rows[key].push_back(row[c_replay]);
  }
  EXPECT_EQ(order.size(), rows.size()) << "a kernel and scalar listed in two places";
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> kept;
  for (const auto& x : r.at("tallies"))
    for (const auto& w : x.at("worst"))
      kept[{"`" + x.at("kernel").get<std::string>() + "`", x.at("scalar").get<std::string>()}]
          .push_back("`" + w.at("case").at("replay").get<std::string>() + "`");
  ASSERT_FALSE(kept.empty());
  for (auto& [key, replays] : kept) {
    SCOPED_TRACE(key.first + " " + key.second);
    EXPECT_LE(replays.size(), rv::worst_reported);
    auto shown = rows[key];
    std::sort(shown.begin(), shown.end());
    std::sort(replays.begin(), replays.end());
    EXPECT_EQ(shown, replays);
  }
}
