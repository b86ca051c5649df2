// The mutation score in the report: tests/mutation/mutate.py's mutation.json, when the
// results directory has one, as a section (score per family and operator, every survivor
// with its reason, or none).
#pragma once

#include <nlohmann/json.hpp>

#include "rayrobust/report/report_doc.hpp"

namespace rayrobust::report {

// Throws ResultsFormatError, saying what is wrong, when the JSON is not a mutation.json
// this version reads: fates outside killed / survived / stillborn / equivalent, counts
// that are not whole, fields missing or of the wrong type.
Section mutation_section(const nlohmann::json& mutation);

}  // namespace rayrobust::report
