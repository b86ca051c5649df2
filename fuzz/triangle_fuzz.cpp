// libFuzzer target for ray-triangle: fuzz/fuzz_target.hpp decodes, runs, judges and checks;
// this file gives only what is the family's own.
// Raw bytes: the ray, then one triangle, or two when bit 2 of the first byte is set.
// Structured cases keep their mesh untouched (only the ray is nudged), so the
// watertight claim of shared_edge and shared_vertex applies. The oracles are
// cross-checked triangle by triangle.
#include "fuzz/fuzz_target.hpp"
#include "oracle/triangle_oracle.hpp"
#include "oracle/triangle_oracle_mp.hpp"
#include "rayrobust/verify/families/triangle.hpp"

namespace rayrobust::fuzz {

struct TriangleFuzz {
  using Specs = std::tuple<verify::TriangleSpec>;
  static constexpr auto& classes = verify::triangle_classes;
  // The head byte, the ray and two triangles, in double.
  static std::size_t max_input_size() { return 1 + sizeof(double) * (6 + 2 * 9); }
  template <class T>
  static verify::TriangleCase<T> decode_raw(Bytes& in, std::uint8_t head) {
    verify::TriangleCase<T> c;
    c.ray.origin = take_vec<T>(in);
    c.ray.direction = take_vec<T>(in);
    c.count = (head & 4) ? 2 : 1;
    for (std::size_t i = 0; i < c.count; ++i) {
      c.triangles[i].v0 = take_vec<T>(in);
      c.triangles[i].v1 = take_vec<T>(in);
      c.triangles[i].v2 = take_vec<T>(in);
    }
    return c;
  }
  template <class T>
  static verify::TriangleCase<T> generate(std::uint8_t, std::uint32_t seed, std::string_view cls,
                                          std::uint16_t index) {
    return verify::TriangleSpec::generate<T>(seed, cls, index);
  }
  template <class T>
  static void nudge_primitive(verify::TriangleCase<T>&, Bytes&, std::string_view&) {}
  template <class, class T>
  static void cross_check(const verify::TriangleCase<T>& c, const nlohmann::json& case_json) {
    const auto ray = geom::convert<double>(c.ray);
    for (const auto& t : c.mesh()) {
      const auto tri = geom::convert<double>(t);
      cross_check_oracles<TriangleFuzz>(
          [&](const oracle::Request& q) { return oracle::judge_triangle(ray, tri, q); },
          [&](const oracle::Request& q) { return oracle::mp::judge_triangle(ray, tri, q); },
          "triangle", case_json);
    }
  }
  static auto decided(const oracle::TriangleVerdict&) { return std::tuple(); }
  static auto exact_strings(const oracle::TriangleVerdict& v) { return v.t_exact; }
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::TriangleFuzz)
