#include "rayrobust/verify/secondary/strata.hpp"

#include "rayrobust/verify/case_io.hpp"

namespace rayrobust::verify {

std::string_view to_string(SpawnKind k) {
  switch (k) {
    case SpawnKind::reflect: return "reflect";
    case SpawnKind::shadow: return "shadow";
    case SpawnKind::transmit: return "transmit";
  }
  return "?";
}
std::string_view to_string(NearbyKind k) {
  switch (k) {
    case NearbyKind::none: return "none";
    case NearbyKind::parallel: return "parallel";
    case NearbyKind::corner: return "corner";
    case NearbyKind::shell: return "shell";
    case NearbyKind::enclosing: return "enclosing";
  }
  return "?";
}

SpawnKind spawn_from_name(const std::string& name) {
  for (const auto k : {SpawnKind::reflect, SpawnKind::shadow, SpawnKind::transmit})
    if (to_string(k) == name) return k;
  throw CaseFormatError("\"spawn\" must be reflect, shadow or transmit");
}

NearbyKind nearby_from_name(const std::string& name, std::span<const NearbyKind> allowed) {
  std::string names = "none";
  for (const auto k : allowed) names += std::string(", ") + std::string(to_string(k));
  if (name == "none") return NearbyKind::none;
  for (const auto k : allowed)
    if (to_string(k) == name) return k;
  throw CaseFormatError("\"nearby\" must be one of " + names);
}

}  // namespace rayrobust::verify
