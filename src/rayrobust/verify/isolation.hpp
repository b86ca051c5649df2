// Kernels from plugins run in worker processes: a unit whose kernels include one
// (kernels::VariantInfo::plugin) is computed in a forked child, which sends its UnitResult
// back through a pipe. A kernel that crashes (any signal) or hangs (past a time limit) on a
// case then takes down only that child. The unit is computed again: the built-in kernels
// in this process, each plugin kernel alone in children, its failing cases found one by
// one: the child says which case it is running (verify/progress.hpp), the cases before
// that one run again, and the run goes on after it; where that fails, by bisection over
// the unit's index range (a case fails where the prefix up to it fails and the prefix
// before it does not). The tallies of the cases before and after are
// merged (tallies add over any split), and each failing case goes into the kernel's
// Tally::crashes with its replay command. A kernel that crashes on a case always crashes on
// it, and a hang is judged by processor time and confirmed on the case alone, so the results
// depend neither on the thread count nor on the machine's load.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rayrobust/policy/policy.hpp"
#include "rayrobust/verify/family.hpp"

namespace rayrobust::verify {

// What `work` returned, computed in a forked child within `seconds` of its processor time,
// or why the child failed: "signal 11 (Segmentation fault)", "no answer within 12.0 s of
// processor time (a hang)", "an exception (...)". The one place that forks: units here, ULP
// maps (ulp_maps.cpp), the mesh level's libraries (mesh_level.cpp).
struct ChildOutcome {
  std::optional<std::string> output;
  std::string failure;
  bool hang = false;                       // stopped at the limit (failure says which)
  std::optional<std::uint64_t> last_case;  // the case it last said it ran (verify/progress.hpp)
};
ChildOutcome run_in_child(const std::function<std::string()>& work, double seconds);

// Whether any of `names` (variants of `family`) comes from a plugin.
bool has_isolated_kernel(const Family& family, const std::vector<std::string>& names);

// Family::run_unit with the kernels from plugins isolated as above.
UnitResult run_unit_isolated(const Family& family, std::uint64_t seed, const std::string& scalar,
                             const std::string& cls, std::uint64_t begin, std::uint64_t end,
                             const std::vector<std::string>& names,
                             const std::vector<policy::Kind>& kinds, std::uint64_t policy_cases);

}  // namespace rayrobust::verify
