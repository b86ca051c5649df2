// The Markdown robustness report, made from results.json alone (never from a live
// campaign), so a report can be rebuilt, merged or compared from files.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace rayrobust::verify {

struct ResultsFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws ResultsFormatError when the JSON is not a results file this version reads.
std::string report_markdown(const nlohmann::json& results);

}  // namespace rayrobust::verify
