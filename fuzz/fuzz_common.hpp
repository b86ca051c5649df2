// What every fuzz target shares: reading values from the fuzzer's bytes, failing
// loudly with the case attached, and checking a variant's claims on one case.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string_view>

#include "fuzz/fuzz_counters.hpp"
#include "rayrobust/verify/claim_check.hpp"

namespace rayrobust::fuzz {

// Reads little-endian values; past the end, zeros. `requested()` counts every byte asked
// for, past the end too: what an input must hold for nothing to be read as a zero.
class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  template <class U>
  U take() {
    U v{};
    std::uint8_t buf[sizeof(U)] = {};
    for (std::size_t i = 0; i < sizeof(U) && pos_ < n_; ++i) buf[i] = d_[pos_++];
    requested_ += sizeof(U);
    std::memcpy(&v, buf, sizeof(U));
    return v;
  }
  std::size_t requested() const { return requested_; }

 private:
  const std::uint8_t* d_;
  std::size_t n_, pos_ = 0, requested_ = 0;
};

[[noreturn]] inline void fail(const char* what, const nlohmann::json& detail) {
  std::fprintf(stderr, "rayrobust fuzz: %s\n%s\n", what, detail.dump(1).c_str());
  std::abort();
}

// Counts the outcome, and aborts if it breaks one of the variant's claims. `cls` is
// the generated class in structured mode, empty for raw bytes (then only claims over
// every class apply).
template <class Variant>
void check_claims(const Variant& v, std::string_view cls, verify::Outcome outcome,
                  int margin_bucket, const nlohmann::json& case_json) {
  ++counters().outcomes[static_cast<std::size_t>(outcome)];
  for (const auto& claim : v.claims)
    if (verify::breaks_claim(claim, cls, outcome, margin_bucket))
      fail("claim broken", {{"kernel", v.name},
                            {"claim", claim.name},
                            {"outcome", to_string(outcome)},
                            {"margin_bucket", margin_bucket},
                            {"case", case_json}});
}

}  // namespace rayrobust::fuzz
