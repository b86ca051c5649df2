// libFuzzer target for ray-convex polyhedron: bytes -> a case, every correct kernel run
// and judged by the oracle, the oracle cross-checked by the independent one.
//
// Decoding (first byte): bit 0 scalar (0 float, 1 double); bit 1: 0 raw bit patterns
// (a face count byte mod 17, ray origin, direction, then per face its normal and
// offset; missing bytes are 0), 1 structured (a generated case, class and index from
// the bytes, its ray origin, direction and first offset moved by signed ULP steps
// from the bytes). It aborts only on a broken claim, an oracle disagreement or a
// crash; everything else is counted.
#include <cmath>
#include <cstdint>
#include <iterator>

#include "fuzz/fuzz_common.hpp"
#include "oracle/convex_oracle.hpp"
#include "oracle/convex_oracle_mp.hpp"
#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/convex_case.hpp"

namespace {

using namespace rayrobust;

template <class T>
nlohmann::json as_json(const verify::ConvexCase<T>& c) {
  auto j = verify::case_json_header<T>("convex", {});
  j["ray"] = verify::ray_json(c.ray);
  nlohmann::json faces = nlohmann::json::array();
  for (std::size_t i = 0; i < c.poly.count; ++i)
    faces.push_back({{"normal", verify::vec_json(c.poly.normal[i])}, {"offset", verify::hex(c.poly.offset[i])}});
  j["faces"] = faces;
  return j;
}

template <class T>
verify::ConvexCase<T> decode(fuzz::Bytes& in, std::uint8_t head, std::string_view& cls) {
  cls = {};
  auto vec = [&] { return geom::Vec3<T>{in.take<T>(), in.take<T>(), in.take<T>()}; };
  if (!(head & 2)) {
    verify::ConvexCase<T> c;
    c.poly.count = in.take<std::uint8_t>() % 17;
    c.ray = {vec(), vec()};
    for (std::size_t i = 0; i < c.poly.count; ++i) {
      c.poly.normal[i] = vec();
      c.poly.offset[i] = in.take<T>();
    }
    return c;
  }
  cls = verify::convex_classes[in.take<std::uint8_t>() % std::size(verify::convex_classes)];
  auto c = verify::generate_convex_case<T>(in.take<std::uint32_t>(), cls, in.take<std::uint16_t>());
  for (int i = 0; i < 3; ++i) c.ray.origin[i] = fp::step_ulps(c.ray.origin[i], in.take<std::int8_t>());
  for (int i = 0; i < 3; ++i) c.ray.direction[i] = fp::step_ulps(c.ray.direction[i], in.take<std::int8_t>());
  if (c.poly.count > 0) c.poly.offset[0] = fp::step_ulps(c.poly.offset[0], in.take<std::int8_t>());
  return c;
}

void cross_check(const geom::Ray<double>& ray, const geom::ConvexPolyhedron<double>& poly,
                 const nlohmann::json& case_json) {
  oracle::Request request;
  request.exact_strings = true;
  const auto a = oracle::judge_convex(ray, poly, request);
  const auto b = oracle::mp::judge_convex(ray, poly, request);
  const auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  if (a.decision != b.decision || a.boundary != b.boundary || a.face != b.face ||
      a.entering != b.entering || a.margin_bucket != b.margin_bucket || !same(a.t_double, b.t_double) ||
      !same(a.t_float, b.t_float) || !same(a.other_double, b.other_double) ||
      !same(a.other_float, b.other_float) || a.lo_exact != b.lo_exact || a.hi_exact != b.hi_exact)
    fuzz::fail("the two convex oracles disagree",
               {{"case", case_json},
                {"primary", {oracle::to_string(a.decision), oracle::to_string(a.boundary), a.face, a.margin_bucket, a.lo_exact, a.hi_exact}},
                {"mp", {oracle::to_string(b.decision), oracle::to_string(b.boundary), b.face, b.margin_bucket, b.lo_exact, b.hi_exact}}});
}

template <class T>
void check(const verify::ConvexCase<T>& c, std::string_view cls) {
  auto& counters = fuzz::counters();
  ++counters.cases;
  for (const auto& v : kernels::convex_variants) (void)v.template kernel<T>()(c.ray, c.poly);
  const auto truth = verify::judge(c);
  if (!truth.input_finite) {
    ++counters.nonfinite_input;
    return;
  }
  const auto case_json = as_json(c);
  cross_check(geom::convert<double>(c.ray), geom::convert<double>(c.poly), case_json);
  for (const auto& v : kernels::convex_variants) {
    const auto result = verify::classify(truth, v.template kernel<T>()(c.ray, c.poly));
    fuzz::check_claims(v, cls, result.outcome, truth.margin_bucket, case_json);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  fuzz::Bytes in(data + 1, size - 1);
  std::string_view cls;
  if (data[0] & 1) {
    check(decode<double>(in, data[0], cls), cls);
  } else {
    check(decode<float>(in, data[0], cls), cls);
  }
  return 0;
}
