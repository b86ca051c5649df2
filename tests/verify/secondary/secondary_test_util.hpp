// What the surfaces' secondary-ray tests share: the short names they write, counting the
// self-hits a policy lets through over generated cases, and replaying a case file to a
// string.
#pragma once

#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "rayrobust/verify/secondary/secondary.hpp"

namespace rayrobust::kernels {}
namespace rayrobust::oracle {}

namespace rayrobust::verify::secondary::testing {

// The short names of the layers a secondary test reads (rs::spawn, ro::sphere_side,
// rp::Kind, ...), which `using namespace rayrobust::verify::secondary::testing` brings in.
namespace rg = rayrobust::geom;
namespace rk = rayrobust::kernels;
namespace ro = rayrobust::oracle;
namespace rp = rayrobust::policy;
namespace rv = rayrobust::verify;
namespace rs = rayrobust::verify::secondary;

struct SelfHits {
  std::uint64_t spawned = 0, self_hits = 0;
};

// Cases [0, count) of `seed` in float, spawned from `kernel` and defended by `p`.
template <class Surface>
SelfHits count_self_hits(std::uint64_t seed, std::uint64_t count, std::string_view kernel,
                         const policy::Policy& p) {
  SelfHits out;
  for (std::uint64_t i = 0; i < count; ++i) {
    const auto c = generate<Surface, float>(seed, i);
    const auto s = spawn(c, kernel);
    if (!s.primary_hit) continue;
    ++out.spawned;
    out.self_hits += defend(c, s, kernel, p).outcome == Outcome::self_hit;
  }
  return out;
}

template <class Surface>
std::string replayed(const nlohmann::json& case_file) {
  std::ostringstream out;
  replay<Surface>(case_file, out);
  return out.str();
}

}  // namespace rayrobust::verify::secondary::testing
