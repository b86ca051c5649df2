// libFuzzer target for ray-k-DOP: fuzz/fuzz_target.hpp decodes, runs, judges and checks;
// this file gives only what is the family's own. Raw inputs take k from bits 2 and 3 of the
// head byte (14, 18, 26, 26), then k / 2 lo and hi pairs; structured cases move the
// offsets (the default nudge).
#include "fuzz/fuzz_target.hpp"
#include "oracle/kdop_verdict.hpp"
#include "rayrobust/verify/families/kdop.hpp"

namespace rayrobust::fuzz {

struct KdopFuzz : PrimitiveFuzz<verify::KdopSpec, KdopFuzz> {
  template <class T>
  static verify::KdopCase<T> decode_raw(Bytes& in, std::uint8_t head) {
    static constexpr int ks[4] = {14, 18, 26, 26};
    verify::KdopCase<T> c{};
    c.dop.k = ks[(head >> 2) & 3];
    c.ray.origin = take_vec<T>(in);
    c.ray.direction = take_vec<T>(in);
    verify::KdopSpec::for_each_scalar(c.dop, [&](T& x) { x = in.take<T>(); });
    return c;
  }
  static constexpr auto independent_oracle = &oracle::mp::judge_kdop;
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::KdopFuzz)
