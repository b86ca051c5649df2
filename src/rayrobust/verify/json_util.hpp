#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace rayrobust::verify {

// JSON has no NaN or infinity: such numbers are written as null (hex strings beside
// them keep the exact bits).
inline nlohmann::json json_number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

}  // namespace rayrobust::verify
