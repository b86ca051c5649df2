#pragma once

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace rayrobust::verify {

// JSON has no NaN or infinity: such numbers are written as null (hex strings beside
// them keep the exact bits).
inline nlohmann::json json_number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

// A whole number read from a file into I exactly: a JSON integer within I's range, else
// std::invalid_argument naming `what`. (nlohmann's get<I>() casts a floating-point value,
// which truncates 2.5 to 2 and is undefined behaviour for 8.9e67, and wraps an integer
// out of I's range.)
template <class I>
bool is_whole(const nlohmann::json& v) {
  if (v.is_number_unsigned()) return std::in_range<I>(v.get<std::uint64_t>());
  return v.is_number_integer() && std::in_range<I>(v.get<std::int64_t>());
}
template <class I>
I whole(const nlohmann::json& v, std::string_view what) {
  if (!is_whole<I>(v))
    throw std::invalid_argument("\"" + std::string(what) +
                                "\" is not a whole number in range: " + v.dump());
  return v.is_number_unsigned() ? static_cast<I>(v.get<std::uint64_t>())
                                : static_cast<I>(v.get<std::int64_t>());
}
// The same for j[key], which must exist.
template <class I>
I whole_at(const nlohmann::json& j, const char* key) {
  return whole<I>(j.at(key), key);
}

}  // namespace rayrobust::verify
