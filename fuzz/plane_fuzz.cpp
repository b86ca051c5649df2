// libFuzzer target for ray-plane and line-plane (the `plane` and `line` families, one case
// type, each judged with its semantics): fuzz/fuzz_target.hpp decodes, runs, judges and checks;
// this file gives only what is the family's own.
// Structured cases: bit 2 of the first byte picks the generating family (0 plane,
// 1 line); they also move the offset (PrimitiveFuzz's default: the scalar fields).
#include "fuzz/fuzz_target.hpp"
#include "oracle/plane_oracle_mp.hpp"
#include "rayrobust/verify/families/plane.hpp"

namespace rayrobust::fuzz {

struct PlaneFuzz : PrimitiveFuzz<verify::RayPlaneSpec, PlaneFuzz> {
  // The plane classes draw the origin exactly on the plane or at least a tenth of its
  // distance off it: plane_point's premise (kernels/claim.hpp), which bounds the
  // cancellation in d - p.n and which the margin does not measure. An origin moved by a
  // few ULPs may sit just off the plane, where g = d - p.n rounds to 0 and t = 0 for an
  // exact t of -2^-56 (found by plane_fuzz: pinned in fuzz/corpus/plane/): a known
  // failure mode, not a claim's.
  static constexpr bool origin_is_a_class_premise = true;
  using Specs = std::tuple<verify::RayPlaneSpec, verify::LinePlaneSpec>;
  template <class T>
  static verify::PlaneCase<T> generate(std::uint8_t head, std::uint32_t seed, std::string_view cls,
                                       std::uint16_t index) {
    return (head & 4) ? verify::LinePlaneSpec::generate<T>(seed, cls, index)
                      : verify::RayPlaneSpec::generate<T>(seed, cls, index);
  }
  template <class S>
  static auto independent(const geom::Ray<double>& r, const geom::Plane<double>& p,
                          const oracle::Request& q) {
    return oracle::mp::judge_plane(
        r, p, S::is_ray ? oracle::PlaneSemantics::ray : oracle::PlaneSemantics::line, q);
  }
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::PlaneFuzz)
