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
// It aborts only on a broken claim, an oracle disagreement, or a crash; everything
// else is counted.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fuzz/fuzz_counters.hpp"
#include "oracle/triangle_oracle.hpp"
#include "oracle/triangle_oracle_mp.hpp"
#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/triangle_check.hpp"

namespace {

using namespace rayrobust;

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  template <class U>
  U take() {
    U v{};
    std::uint8_t buf[sizeof(U)] = {};
    for (std::size_t i = 0; i < sizeof(U) && pos_ < n_; ++i) buf[i] = d_[pos_++];
    std::memcpy(&v, buf, sizeof(U));
    return v;
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_, pos_ = 0;
};

[[noreturn]] void fail(const char* what, const nlohmann::json& detail) {
  std::fprintf(stderr, "rayrobust fuzz: %s\n%s\n", what, detail.dump(1).c_str());
  std::abort();
}

template <class T>
verify::TriangleCase<T> decode(Bytes& in, std::uint8_t head, bool& structured) {
  structured = head & 2;
  verify::TriangleCase<T> c;
  if (!structured) {
    auto vec = [&] { return geom::Vec3<T>{in.take<T>(), in.take<T>(), in.take<T>()}; };
    c.ray = {vec(), vec()};
    c.count = (head & 4) ? 2 : 1;
    for (std::size_t i = 0; i < c.count; ++i) c.triangles[i] = {vec(), vec(), vec()};
    return c;
  }
  const auto cls = verify::triangle_classes[in.take<std::uint8_t>() % std::size(verify::triangle_classes)];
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
void check(const verify::TriangleCase<T>& c, bool structured) {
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
  for (const auto& variant : kernels::triangle_variants) {
    const auto* v = &variant;
    const auto answer = verify::run_kernel(v->template kernel<T>(), c);
    const auto result = verify::classify(truth, answer);
    ++counters.outcomes[static_cast<std::size_t>(result.outcome)];
    const bool claims_finite = true;  // every correct variant claims finite_output
    if (claims_finite && result.outcome == verify::Outcome::nonfinite)
      fail("claim finite_output broken", {{"kernel", v->name}, {"case", verify::case_to_json(c, {})}});
    // Watertightness is claimed for meshes the generators build (the outer rim far
    // from the ray) and only the ray moved.
    bool watertight = false;
    for (const auto& claim : v->claims) watertight = watertight || claim.name == "watertight";
    if (watertight && structured && c.count > 1 && result.outcome == verify::Outcome::leak)
      fail("claim watertight broken", {{"kernel", v->name}, {"case", verify::case_to_json(c, {})}});
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Bytes in(data + 1, size - 1);
  bool structured = false;
  if (data[0] & 1) {
    const auto c = decode<double>(in, data[0], structured);
    check(c, structured);
  } else {
    const auto c = decode<float>(in, data[0], structured);
    check(c, structured);
  }
  return 0;
}
