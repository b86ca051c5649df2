// libFuzzer target for ray-plane and line-plane (the `plane` and `line` families, one
// case type): bytes -> a case, every correct kernel of both families run and judged by
// the oracle with its semantics, the oracle cross-checked by the independent one.
//
// Decoding (first byte): bit 0 scalar (0 float, 1 double); bit 1: 0 raw bit patterns
// (ray origin, direction, plane normal, offset; missing bytes are 0), 1 structured (a
// generated case: bit 2 picks the generating family (0 plane, 1 line), then class and
// index from the bytes, its ray origin, direction and offset moved by signed ULP steps
// from the bytes). It aborts only on a broken claim, an oracle disagreement or a crash;
// everything else is counted.
#include <cmath>
#include <cstdint>
#include <iterator>

#include "fuzz/fuzz_common.hpp"
#include "oracle/plane_oracle.hpp"
#include "oracle/plane_oracle_mp.hpp"
#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/plane_case.hpp"

namespace {

using namespace rayrobust;

template <class T>
nlohmann::json as_json(const verify::PlaneCase<T>& c) {
  auto j = verify::case_json_header<T>("plane", {});
  j["ray"] = verify::ray_json(c.ray);
  j["plane"] = {{"normal", verify::vec_json(c.plane.normal)}, {"offset", verify::hex(c.plane.offset)}};
  return j;
}

template <class T>
verify::PlaneCase<T> decode(fuzz::Bytes& in, std::uint8_t head, std::string_view& cls) {
  cls = {};
  auto vec = [&] { return geom::Vec3<T>{in.take<T>(), in.take<T>(), in.take<T>()}; };
  if (!(head & 2)) {
    verify::PlaneCase<T> c;
    c.ray = {vec(), vec()};
    c.plane.normal = vec();
    c.plane.offset = in.take<T>();
    return c;
  }
  cls = verify::plane_classes[in.take<std::uint8_t>() % std::size(verify::plane_classes)];
  const std::uint32_t seed = in.take<std::uint32_t>();
  const std::uint16_t index = in.take<std::uint16_t>();
  auto c = verify::generate_plane_case<T>((head & 4) ? "line" : "plane", seed, cls, index);
  for (int i = 0; i < 3; ++i) c.ray.origin[i] = fp::step_ulps(c.ray.origin[i], in.take<std::int8_t>());
  for (int i = 0; i < 3; ++i) c.ray.direction[i] = fp::step_ulps(c.ray.direction[i], in.take<std::int8_t>());
  c.plane.offset = fp::step_ulps(c.plane.offset, in.take<std::int8_t>());
  return c;
}

void cross_check(const geom::Ray<double>& ray, const geom::Plane<double>& plane,
                 oracle::PlaneSemantics semantics, const nlohmann::json& case_json) {
  oracle::Request request;
  request.exact_strings = true;
  const auto a = oracle::judge_plane(ray, plane, semantics, request);
  const auto b = oracle::mp::judge_plane(ray, plane, semantics, request);
  const auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  if (a.decision != b.decision || a.boundary != b.boundary || a.margin_bucket != b.margin_bucket ||
      !same(a.t_double, b.t_double) || !same(a.t_float, b.t_float) || a.t_exact != b.t_exact)
    fuzz::fail("the two plane oracles disagree",
               {{"case", case_json},
                {"semantics", semantics == oracle::PlaneSemantics::ray ? "ray" : "line"},
                {"primary", {oracle::to_string(a.decision), oracle::to_string(a.boundary), a.margin_bucket, a.t_exact}},
                {"mp", {oracle::to_string(b.decision), oracle::to_string(b.boundary), b.margin_bucket, b.t_exact}}});
}

template <class T, class Variants>
void check_family(const verify::PlaneCase<T>& c, std::string_view cls, oracle::PlaneSemantics semantics,
                  const Variants& variants, const nlohmann::json& case_json) {
  const auto truth = verify::judge(c, semantics);
  cross_check(geom::convert<double>(c.ray), geom::convert<double>(c.plane), semantics, case_json);
  for (const auto& v : variants) {
    const auto result = verify::classify(truth, v.template kernel<T>()(c.ray, c.plane));
    fuzz::check_claims(v, cls, result.outcome, truth.margin_bucket, case_json);
  }
}

template <class T>
void check(const verify::PlaneCase<T>& c, std::string_view cls) {
  auto& counters = fuzz::counters();
  ++counters.cases;
  for (const auto& v : kernels::plane_variants) (void)v.template kernel<T>()(c.ray, c.plane);
  for (const auto& v : kernels::line_variants) (void)v.template kernel<T>()(c.ray, c.plane);
  if (!geom::all_finite(c.ray.origin) || !geom::all_finite(c.ray.direction) ||
      !geom::all_finite(c.plane.normal) || !std::isfinite(c.plane.offset)) {
    ++counters.nonfinite_input;
    return;
  }
  const auto case_json = as_json(c);
  check_family(c, cls, oracle::PlaneSemantics::ray, kernels::plane_variants, case_json);
  check_family(c, cls, oracle::PlaneSemantics::line, kernels::line_variants, case_json);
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
