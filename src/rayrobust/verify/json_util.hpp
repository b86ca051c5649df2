#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace rayrobust::verify {

// A measured time as results.json's timings write it: 4 significant digits, which is more
// than runs on a shared machine repeat, and keeps the file short.
inline double timing_digits(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return std::strtod(text, nullptr);
}

// A claim's outcome as results.json writes it (its "claims" and the mesh level's), added to
// `subject`, the fields that name what made the claim.
inline nlohmann::json claim_json(nlohmann::json subject, const std::string& scalar,
                                 const std::string& claim, const std::string& statement,
                                 std::uint64_t tried, std::uint64_t broken,
                                 const nlohmann::json& counterexample) {
  subject["scalar"] = scalar;
  subject["claim"] = claim;
  subject["statement"] = statement;
  subject["held"] = broken == 0;
  subject["tried"] = tried;
  subject["broken"] = broken;
  subject["counterexample"] = counterexample;
  return subject;
}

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

// Counts named by `names` (an array of string_view, index for index) as {"name": count},
// zeros left out; and back, refusing a name that is not one (`kind` says what a name
// names: "outcome", "stage") or a count that is not whole.
template <std::size_t N, class Names>
nlohmann::json named_counts_json(const std::array<std::uint64_t, N>& c, const Names& names) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < N; ++i)
    if (c[i]) j[std::string(names[i])] = c[i];
  return j;
}
template <std::size_t N, class Names>
std::array<std::uint64_t, N> named_counts_from(const nlohmann::json& j, const Names& names,
                                               const std::string& what, const char* kind) {
  if (!j.is_object()) throw std::invalid_argument("\"" + what + "\" is not an object");
  std::array<std::uint64_t, N> c{};
  for (const auto& [name, n] : j.items()) {
    const auto it = std::find(std::begin(names), std::end(names), name);
    if (it == std::end(names))
      throw std::invalid_argument("\"" + what + "\": no " + kind + " \"" + name + "\"");
    c[static_cast<std::size_t>(it - std::begin(names))] =
        whole<std::uint64_t>(n, what + "." + name);
  }
  return c;
}

}  // namespace rayrobust::verify
