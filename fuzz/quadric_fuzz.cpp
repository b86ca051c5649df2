// libFuzzer target for ray-quadric: bytes -> a case, every correct kernel run and
// judged by the oracle, the oracle cross-checked by the independent one.
//
// Decoding (first byte): bit 0 scalar (0 float, 1 double); bit 1: 0 raw bit patterns
// (ray origin, direction, then the ten coefficients A..K; missing bytes are 0), 1
// structured (a generated case, class and index from the bytes, its ray origin,
// direction and ten coefficients moved by signed ULP steps from the bytes). It aborts
// only on a broken claim, an oracle disagreement or a crash; everything else is counted.
#include <cmath>
#include <cstdint>
#include <iterator>

#include "fuzz/fuzz_common.hpp"
#include "oracle/quadric_oracle.hpp"
#include "oracle/quadric_oracle_mp.hpp"
#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/quadric_case.hpp"

namespace {

using namespace rayrobust;

constexpr const char* coefficient_names[] = {"A", "B", "C", "D", "E", "F", "G", "H", "J", "K"};

template <class T>
nlohmann::json as_json(const verify::QuadricCase<T>& c) {
  auto j = verify::case_json_header<T>("quadric", {});
  j["ray"] = verify::ray_json(c.ray);
  nlohmann::json q = nlohmann::json::object();
  for (std::size_t i = 0; i < geom::Quadric<T>::size; ++i) q[coefficient_names[i]] = verify::hex(c.quadric[i]);
  j["quadric"] = q;
  return j;
}

template <class T>
verify::QuadricCase<T> decode(fuzz::Bytes& in, std::uint8_t head, std::string_view& cls) {
  cls = {};
  auto vec = [&] { return geom::Vec3<T>{in.take<T>(), in.take<T>(), in.take<T>()}; };
  if (!(head & 2)) {
    verify::QuadricCase<T> c;
    c.ray = {vec(), vec()};
    for (std::size_t i = 0; i < geom::Quadric<T>::size; ++i) c.quadric[i] = in.take<T>();
    return c;
  }
  cls = verify::quadric_classes[in.take<std::uint8_t>() % std::size(verify::quadric_classes)];
  auto c = verify::generate_quadric_case<T>(in.take<std::uint32_t>(), cls, in.take<std::uint16_t>());
  for (int i = 0; i < 3; ++i) c.ray.origin[i] = fp::step_ulps(c.ray.origin[i], in.take<std::int8_t>());
  for (int i = 0; i < 3; ++i) c.ray.direction[i] = fp::step_ulps(c.ray.direction[i], in.take<std::int8_t>());
  // Nudged coefficients make a surface the class's generator never draws (a == 0
  // becomes a == 2 denorm_min, say): the case keeps only the claims over every class.
  bool surface_moved = false;
  for (std::size_t i = 0; i < geom::Quadric<T>::size; ++i) {
    const auto k = in.take<std::int8_t>();
    surface_moved = surface_moved || k != 0;
    c.quadric[i] = fp::step_ulps(c.quadric[i], k);
  }
  if (surface_moved) cls = {};
  return c;
}

void cross_check(const geom::Ray<double>& ray, const geom::Quadric<double>& quadric,
                 const nlohmann::json& case_json) {
  oracle::Request request;
  request.exact_strings = true;
  const auto a = oracle::judge_quadric(ray, quadric, request);
  const auto f = oracle::judge_quadric(ray, quadric);
  const auto b = oracle::mp::judge_quadric(ray, quadric, request);
  const auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  for (const auto* v : {&a, &f}) {
    if (v->decision != b.decision || v->boundary != b.boundary || v->root != b.root ||
        v->margin_bucket != b.margin_bucket || !same(v->t_double, b.t_double) ||
        !same(v->t_float, b.t_float) || !same(v->other_double, b.other_double) ||
        !same(v->other_float, b.other_float))
      fuzz::fail("the two quadric oracles disagree",
                 {{"case", case_json},
                  {"primary", {oracle::to_string(v->decision), oracle::to_string(v->boundary), v->root,
                               v->margin_bucket, v->t_double, v->other_double}},
                  {"mp", {oracle::to_string(b.decision), oracle::to_string(b.boundary), b.root,
                          b.margin_bucket, b.t_double, b.other_double}}});
  }
  if (a.a_exact != b.a_exact || a.b_exact != b.b_exact || a.c_exact != b.c_exact)
    fuzz::fail("the two quadric oracles disagree on a, b, c",
               {{"case", case_json},
                {"primary", {a.a_exact, a.b_exact, a.c_exact}},
                {"mp", {b.a_exact, b.b_exact, b.c_exact}}});
}

template <class T>
void check(const verify::QuadricCase<T>& c, std::string_view cls) {
  auto& counters = fuzz::counters();
  ++counters.cases;
  for (const auto& v : kernels::quadric_variants) (void)v.template kernel<T>()(c.ray, c.quadric);
  const auto truth = verify::judge(c);
  if (!truth.input_finite) {
    ++counters.nonfinite_input;
    return;
  }
  const auto case_json = as_json(c);
  cross_check(geom::convert<double>(c.ray), geom::convert<double>(c.quadric), case_json);
  for (const auto& v : kernels::quadric_variants) {
    const auto result = verify::classify(truth, v.template kernel<T>()(c.ray, c.quadric));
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
