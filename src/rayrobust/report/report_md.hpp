// The robustness report, made from results.json alone (never from a live campaign), so
// a report can be rebuilt, merged or compared from files. build_report makes the
// document (report_doc.hpp): nine sections, with the plots as specifications for the
// plotter; render_markdown / render_html write it.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "rayrobust/report/report_doc.hpp"

namespace rayrobust::report {

struct ResultsFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws ResultsFormatError, saying what is wrong, when the JSON is not a results file
// this version reads.
void validate_results(const nlohmann::json& results);

// f() over a validated results file: a field that validate_results does not check and
// that is missing, of the wrong type or unreadable (nlohmann's errors, a key that is not
// a number) is a ResultsFormatError too, never an escaping exception.
template <class F>
auto read_results(F&& f) {
  try {
    return f();
  } catch (const nlohmann::json::exception& e) {
    throw ResultsFormatError(std::string("malformed results file: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw ResultsFormatError(std::string("malformed results file: ") + e.what());
  } catch (const std::out_of_range& e) {
    throw ResultsFormatError(std::string("malformed results file: ") + e.what());
  }
}
ReportDoc build_report(const nlohmann::json& results);

// The Markdown alone, without plots (tests, and reports where no plotter ran).
std::string report_markdown(const nlohmann::json& results);

}  // namespace rayrobust::report
