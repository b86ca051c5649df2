// libFuzzer target for ray-cylinder: bytes -> a case, every correct kernel run and
// judged by the oracle, the oracle cross-checked by the independent one.
//
// Decoding (first byte): bit 0 scalar (0 float, 1 double); bit 1: 0 raw bit patterns
// (ray origin, direction, cylinder base, axis, radius; missing bytes are 0), 1
// structured (a generated case, class and index from the bytes, its ray origin,
// direction and radius moved by signed ULP steps from the bytes). It aborts only on a
// broken claim, an oracle disagreement or a crash; everything else is counted.
#include <cmath>
#include <cstdint>
#include <iterator>

#include "fuzz/fuzz_common.hpp"
#include "oracle/cylinder_oracle.hpp"
#include "oracle/cylinder_oracle_mp.hpp"
#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/cylinder_case.hpp"

namespace {

using namespace rayrobust;

template <class T>
nlohmann::json as_json(const verify::CylinderCase<T>& c) {
  auto j = verify::case_json_header<T>("cylinder", {});
  j["ray"] = verify::ray_json(c.ray);
  j["cylinder"] = {{"base", verify::vec_json(c.cylinder.base)},
                   {"axis", verify::vec_json(c.cylinder.axis)},
                   {"radius", verify::hex(c.cylinder.radius)}};
  return j;
}

template <class T>
verify::CylinderCase<T> decode(fuzz::Bytes& in, std::uint8_t head, std::string_view& cls) {
  cls = {};
  auto vec = [&] { return geom::Vec3<T>{in.take<T>(), in.take<T>(), in.take<T>()}; };
  if (!(head & 2)) {
    verify::CylinderCase<T> c;
    c.ray.origin = vec();
    c.ray.direction = vec();
    c.cylinder.base = vec();
    c.cylinder.axis = vec();
    c.cylinder.radius = in.take<T>();
    return c;
  }
  cls = verify::cylinder_classes[in.take<std::uint8_t>() % std::size(verify::cylinder_classes)];
  auto c = verify::generate_cylinder_case<T>(in.take<std::uint32_t>(), cls, in.take<std::uint16_t>());
  for (int i = 0; i < 3; ++i) c.ray.origin[i] = fp::step_ulps(c.ray.origin[i], in.take<std::int8_t>());
  for (int i = 0; i < 3; ++i) c.ray.direction[i] = fp::step_ulps(c.ray.direction[i], in.take<std::int8_t>());
  c.cylinder.radius = fp::step_ulps(c.cylinder.radius, in.take<std::int8_t>());
  return c;
}

void cross_check(const geom::Ray<double>& ray, const geom::Cylinder<double>& cyl, const nlohmann::json& case_json) {
  oracle::Request request;
  request.exact_strings = true;
  const auto a = oracle::judge_cylinder(ray, cyl, request);
  const auto b = oracle::mp::judge_cylinder(ray, cyl, request);
  const auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  if (a.decision != b.decision || a.boundary != b.boundary || a.part != b.part ||
      a.margin_bucket != b.margin_bucket || !same(a.t_double, b.t_double) || !same(a.t_float, b.t_float) ||
      !same(a.other_double, b.other_double) || !same(a.other_float, b.other_float) || a.x_exact != b.x_exact ||
      a.z_exact != b.z_exact)
    fuzz::fail("the two cylinder oracles disagree",
               {{"case", case_json},
                {"primary", {oracle::to_string(a.decision), oracle::to_string(a.boundary), a.part, a.margin_bucket, a.x_exact, a.z_exact}},
                {"mp", {oracle::to_string(b.decision), oracle::to_string(b.boundary), b.part, b.margin_bucket, b.x_exact, b.z_exact}}});
}

template <class T>
void check(const verify::CylinderCase<T>& c, std::string_view cls) {
  auto& counters = fuzz::counters();
  ++counters.cases;
  for (const auto& v : kernels::cylinder_variants) (void)v.template kernel<T>()(c.ray, c.cylinder);
  const auto truth = verify::judge(c);
  if (!truth.input_finite) {
    ++counters.nonfinite_input;
    return;
  }
  const auto case_json = as_json(c);
  cross_check(geom::convert<double>(c.ray), geom::convert<double>(c.cylinder), case_json);
  for (const auto& v : kernels::cylinder_variants) {
    const auto result = verify::classify(truth, v.template kernel<T>()(c.ray, c.cylinder));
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
