// libFuzzer target for ray-convex polyhedron: fuzz/fuzz_target.hpp decodes, runs, judges and
// checks; this file gives only what is the family's own. Raw bytes start with the face count (mod
// 17), then the ray, then each face's normal and offset; structured cases also move the first
// face's offset.
#include "fuzz/fuzz_target.hpp"
#include "oracle/convex_oracle_mp.hpp"
#include "rayrobust/verify/families/convex.hpp"

namespace rayrobust::fuzz {

struct ConvexFuzz : PrimitiveFuzz<verify::ConvexSpec, ConvexFuzz> {
  // The head byte, the face count, the ray and every face's normal and offset, in double.
  static std::size_t max_input_size() {
    return 2 + sizeof(double) * (6 + 4 * geom::ConvexPolyhedron<double>::max_faces);
  }
  template <class T>
  static verify::ConvexCase<T> decode_raw(Bytes& in, std::uint8_t) {
    verify::ConvexCase<T> c;
    c.poly.count = in.take<std::uint8_t>() % (geom::ConvexPolyhedron<T>::max_faces + 1);
    c.ray.origin = take_vec<T>(in);
    c.ray.direction = take_vec<T>(in);
    for (std::size_t i = 0; i < c.poly.count; ++i) {
      c.poly.normal[i] = take_vec<T>(in);
      c.poly.offset[i] = in.take<T>();
    }
    return c;
  }
  template <class T>
  static void nudge_primitive(verify::ConvexCase<T>& c, Bytes& in, std::string_view&) {
    if (c.poly.count > 0) nudge(c.poly.offset[0], in);
  }
  static constexpr auto independent_oracle = &oracle::mp::judge_convex;
};

}  // namespace rayrobust::fuzz

RAYROBUST_FUZZ_TARGET(rayrobust::fuzz::ConvexFuzz)
