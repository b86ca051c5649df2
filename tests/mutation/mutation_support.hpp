// What the generated mutants (tests/mutation/mutate.py) include besides the kernels: the
// output operators, which move a kernel's answer after it returns. A mutant of this kind is
// the kernel's copy renamed `<kernel>_unmutated` and a function of the kernel's own name
// and parameters that calls it and passes its answer through `shifted`.
#pragma once

#include <cmath>
#include <limits>
#include <utility>

namespace rayrobust::mutation {

enum class Output {
  t_ulp_up,    // t moved one ULP towards +infinity
  t_ulp_down,  // t moved one ULP towards -infinity
  t_scaled,    // t times 1 + 16 eps
  b_swapped,   // the first two barycentrics exchanged (hits that have them)
};

template <Output op, class Hit>
Hit shifted(Hit h) {
  using T = decltype(h.t);
  if (!h.hit) return h;
  if constexpr (op == Output::t_ulp_up) {
    h.t = std::nextafter(h.t, std::numeric_limits<T>::infinity());
  } else if constexpr (op == Output::t_ulp_down) {
    h.t = std::nextafter(h.t, -std::numeric_limits<T>::infinity());
  } else if constexpr (op == Output::t_scaled) {
    h.t = h.t * (T(1) + T(16) * std::numeric_limits<T>::epsilon());
  } else {
    std::swap(h.b0, h.b1);
  }
  return h;
}

}  // namespace rayrobust::mutation
