// libFuzzer target for ray-triangle: bytes -> a case, every correct kernel run and
// judged by the oracle, the oracle cross-checked by the independent one.
//
// Decoding (first byte):
//   bit 0: scalar (0 float, 1 double)
//   bit 1: 0 raw bit patterns, 1 structured
//   raw: the rest of the bytes are the coordinates' bit patterns, ray origin,
//        direction, then 1 or 2 triangles (bit 2: two triangles); missing bytes are 0.
//        NaN, infinities and subnormals all occur.
//   structured: a generated campaign case (class, index from the bytes), then the
//        ray's origin and direction moved by signed ULP steps read from the bytes:
//        near-degenerate cases with the mesh untouched.
// It aborts only on a broken claim (raw bytes: the claims over every class;
// structured: also the generated class's claims), an oracle disagreement, or a
// crash; everything else is counted.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fuzz/fuzz_common.hpp"
#include "oracle/triangle_oracle.hpp"
#include "oracle/triangle_oracle_mp.hpp"
#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/triangle_check.hpp"

namespace {

using namespace rayrobust;

using fuzz::Bytes;
using fuzz::fail;

template <class T>
verify::TriangleCase<T> decode(Bytes& in, std::uint8_t head, std::string_view& cls) {
  cls = {};
  verify::TriangleCase<T> c;
  if (!(head & 2)) {
    auto vec = [&] { return geom::Vec3<T>{in.take<T>(), in.take<T>(), in.take<T>()}; };
    c.ray = {vec(), vec()};
    c.count = (head & 4) ? 2 : 1;
    for (std::size_t i = 0; i < c.count; ++i) c.triangles[i] = {vec(), vec(), vec()};
    return c;
  }
  cls = verify::triangle_classes[in.take<std::uint8_t>() % std::size(verify::triangle_classes)];
  c = verify::generate_triangle_case<T>(in.take<std::uint32_t>(), cls, in.take<std::uint16_t>());
  for (int i = 0; i < 3; ++i) c.ray.origin[i] = fp::step_ulps(c.ray.origin[i], in.take<std::int8_t>());
  for (int i = 0; i < 3; ++i) c.ray.direction[i] = fp::step_ulps(c.ray.direction[i], in.take<std::int8_t>());
  return c;
}

// The two oracles must agree on everything they both state.
void cross_check(const geom::Ray<double>& ray, const geom::Triangle<double>& tri) {
  oracle::Request request;
  request.exact_strings = true;
  const auto a = oracle::judge_triangle(ray, tri, request);
  const auto b = oracle::mp::judge_triangle(ray, tri, request);
  const auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  if (a.decision != b.decision || a.boundary != b.boundary || a.margin_bucket != b.margin_bucket ||
      !same(a.t_double, b.t_double) || !same(a.t_float, b.t_float) || a.t_exact != b.t_exact) {
    verify::TriangleCase<double> c;
    c.ray = ray;
    c.triangles[0] = tri;
    fail("the two oracles disagree",
         {{"case", verify::case_to_json(c, {})},
          {"cgal", {oracle::to_string(a.decision), oracle::to_string(a.boundary), a.margin_bucket, a.t_exact}},
          {"mp", {oracle::to_string(b.decision), oracle::to_string(b.boundary), b.margin_bucket, b.t_exact}}});
  }
}

template <class T>
void check(const verify::TriangleCase<T>& c, std::string_view cls) {
  auto& counters = fuzz::counters();
  ++counters.cases;
  // Kernels must survive anything; non-finite input has no exact answer.
  for (const auto& v : kernels::triangle_variants) (void)verify::run_kernel(v.template kernel<T>(), c);
  const auto truth = verify::judge(c);
  if (!truth.input_finite) {
    ++counters.nonfinite_input;
    return;
  }
  for (std::size_t i = 0; i < c.count; ++i)
    cross_check(geom::convert<double>(c.ray), geom::convert<double>(c.triangles[i]));
  // Structured cases keep their class's claims (the mesh untouched, only the ray
  // nudged: the watertight claim applies to shared_edge and shared_vertex).
  for (const auto& v : kernels::triangle_variants) {
    const auto result = verify::classify(truth, verify::run_kernel(v.template kernel<T>(), c));
    fuzz::check_claims(v, cls, result.outcome, truth.margin_bucket, verify::case_to_json(c, {}));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Bytes in(data + 1, size - 1);
  std::string_view cls;
  if (data[0] & 1) {
    const auto c = decode<double>(in, data[0], cls);
    check(c, cls);
  } else {
    const auto c = decode<float>(in, data[0], cls);
    check(c, cls);
  }
  return 0;
}
