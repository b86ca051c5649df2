// The one libFuzzer target, over a family's fuzz hooks: bytes -> a case, every correct
// kernel run and judged by the oracle, the oracle cross-checked by the independent one,
// every claim checked. It aborts only on a broken claim, an oracle disagreement or a
// crash; everything else is counted (fuzz_counters.hpp).
//
// Decoding (first byte, `head`):
//   bit 0: scalar (0 float, 1 double)
//   bit 1: 0 raw bit patterns: the ray's origin and direction, then the primitive's
//          scalars in field order (Hooks::decode_raw; missing bytes are 0, so NaN,
//          infinities and subnormals all occur); 1 structured: a generated campaign case,
//          its class, seed (4 bytes) and index (2 bytes) read in that order, then the
//          ray's origin and direction moved by signed ULP steps read from the bytes, then
//          whatever the family nudges of its primitive (Hooks::nudge_primitive).
//   higher bits: the family's own (the triangle's second triangle, the plane generator's
//          family).
// Raw bytes keep only the claims over every class; structured cases also their class's,
// unless the family's nudge leaves what the class's generator draws.
//
// Hooks (PrimitiveFuzz<Spec> gives the defaults of a one-primitive family):
//   Specs                 std::tuple of the family specs judged on each case
//   classes               the generated classes structured inputs pick from
//   decode_raw<T>, generate<T>(head, seed, cls, index), nudge_primitive(case, bytes, cls)
//   origin_is_a_class_premise (optional)    true: a nudged origin leaves the class
//   cross_check<Spec>(case, case_json)        the two oracles, on everything both state
//   max_input_size()      the longest input the decoder reads (a raw double case; a
//                         structured one is shorter): libFuzzer's max_len in the target's
//                         .options (fuzz_dictionary.hpp). Every input is checked against it.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>

#include "fuzz/fuzz_common.hpp"
#include "fuzz/fuzz_dictionary.hpp"
#include "oracle/verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/verify/family_spec.hpp"

namespace rayrobust::fuzz {

// Moves x by the signed number of ULPs the next byte says.
template <fp::Scalar T>
void nudge(T& x, Bytes& in) {
  x = fp::step_ulps(x, in.take<std::int8_t>());
}
template <fp::Scalar T>
void nudge(geom::Vec3<T>& v, Bytes& in) {
  for (std::size_t i = 0; i < 3; ++i) nudge(v[i], in);
}
template <fp::Scalar T>
geom::Vec3<T> take_vec(Bytes& in) {
  geom::Vec3<T> v;
  for (std::size_t i = 0; i < 3; ++i) v[i] = in.take<T>();
  return v;
}

inline bool same(double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; }

// The verdict fields every oracle states: decision, boundary, margin bucket, t and, where
// the family has one, the other root or end.
template <class V>
bool same_core(const V& a, const V& b) {
  bool ok = a.decision == b.decision && a.boundary == b.boundary &&
            a.margin_bucket == b.margin_bucket && same(a.t_double, b.t_double) &&
            same(a.t_float, b.t_float);
  if constexpr (requires { a.other_double; })
    ok = ok && same(a.other_double, b.other_double) && same(a.other_float, b.other_float);
  return ok;
}
template <class V>
nlohmann::json core_json(const V& v) {
  return {oracle::to_string(v.decision), oracle::to_string(v.boundary), v.margin_bucket,
          v.t_double};
}

// The two oracles on one primitive: the primary with and without exact strings (its
// filter path and its exact path) against the independent one, on the core fields and
// `Hooks::decided(v)`, and on `Hooks::exact_strings(v)` where strings were asked for.
template <class Hooks, class Primary, class Independent>
void cross_check_oracles(Primary&& primary, Independent&& independent, std::string_view family,
                         const nlohmann::json& case_json) {
  oracle::Request request;
  request.exact_strings = true;
  const auto a = primary(request);
  const auto f = primary(oracle::Request{});
  const auto b = independent(request);
  for (const auto* v : {&a, &f})
    if (!same_core(*v, b) || Hooks::decided(*v) != Hooks::decided(b))
      fail("the two oracles disagree", {{"family", family},
                                        {"case", case_json},
                                        {"primary", {core_json(*v), Hooks::decided(*v)}},
                                        {"independent", {core_json(b), Hooks::decided(b)}}});
  if (Hooks::exact_strings(a) != Hooks::exact_strings(b))
    fail("the two oracles disagree on exact values", {{"family", family},
                                                      {"case", case_json},
                                                      {"primary", Hooks::exact_strings(a)},
                                                      {"independent", Hooks::exact_strings(b)}});
}

// The defaults of a family of one ray and one primitive (verify/primitive_spec.hpp);
// Hooks derives from it and gives `independent_oracle`, the independent oracle's judge
// (or independent<Spec>(ray, primitive, request) where it depends on the spec).
template <class Spec, class Hooks>
struct PrimitiveFuzz {
  using Specs = std::tuple<Spec>;
  template <class T>
  using Case = typename Spec::template Case<T>;
  using Verdict = typename Spec::Verdict;
  static constexpr auto& classes = verify::generated_classes<Spec>();

  template <class S, class Ray, class Primitive>
  static auto independent(const Ray& ray, const Primitive& primitive, const oracle::Request& q) {
    return Hooks::independent_oracle(ray, primitive, q);
  }
  // What the two oracles must agree on beyond the core fields: the verdict's own fields,
  // as results.json holds them (Spec::verdict_json), and its exact values, as replay
  // prints them (Spec::describe_exact).
  static nlohmann::json decided(const Verdict& v) {
    nlohmann::json j = nlohmann::json::object();
    Spec::verdict_json(v, j);
    return j;
  }
  static std::string exact_strings(const Verdict& v) {
    std::ostringstream out;
    Spec::describe_exact(v, out);
    return out.str();
  }

  // The head byte, then the ray and the primitive's scalars, in double.
  static std::size_t max_input_size() {
    Case<double> c{};
    std::size_t scalars = 6;
    Spec::for_each_scalar(Spec::primitive(c), [&](double&) { ++scalars; });
    return 1 + scalars * sizeof(double);
  }

  template <class T>
  static Case<T> decode_raw(Bytes& in, std::uint8_t) {
    Case<T> c{};
    c.ray.origin = take_vec<T>(in);
    c.ray.direction = take_vec<T>(in);
    Spec::for_each_scalar(Spec::primitive(c), [&](T& x) { x = in.take<T>(); });
    return c;
  }
  template <class T>
  static Case<T> generate(std::uint8_t, std::uint32_t seed, std::string_view cls,
                          std::uint16_t index) {
    return Spec::template generate<T>(seed, std::string(cls), index);
  }
  // Structured cases move the primitive's scalar fields (a radius, a plane's offset),
  // in field order; a family that moves more or other fields gives its own.
  template <class T>
  static void nudge_primitive(Case<T>& c, Bytes& in, std::string_view&) {
    Spec::fields(Spec::primitive(c), [&](const char*, auto& member) {
      if constexpr (!requires { member.x; }) nudge(member, in);
    });
  }
  template <class S, class C>
  static void cross_check(const C& c, const nlohmann::json& case_json) {
    using geom::convert;  // and, by argument-dependent lookup, the primitive's
    const auto ray = convert<double>(c.ray);
    const auto prim = convert<double>(S::primitive(c));
    cross_check_oracles<Hooks>(
        [&](const oracle::Request& q) { return S::oracle(ray, prim, q); },
        [&](const oracle::Request& q) { return Hooks::template independent<S>(ray, prim, q); },
        S::name, case_json);
  }
};

// Classes whose premise is the generated case itself, bit for bit: grid (every operation of
// every kernel exact) and axis_lattice (a ray along an axis over exact lattice coordinates).
// Their claims (grid_decisions, grid_values, grid_boundaries, axis_decisions) hold for those
// cases only, so a case any nudge moved has left the class.
inline bool exact_class(std::string_view cls) { return cls == "grid" || cls == "axis_lattice"; }

template <class Hooks, class T>
auto decode(Bytes& in, std::uint8_t head, std::string_view& cls) {
  cls = {};
  if (!(head & 2)) return Hooks::template decode_raw<T>(in, head);
  cls = Hooks::classes[in.take<std::uint8_t>() % std::size(Hooks::classes)];
  const auto seed = in.take<std::uint32_t>();
  const auto index = in.take<std::uint16_t>();
  auto c = Hooks::template generate<T>(head, seed, cls, index);
  using CaseSpec = std::tuple_element_t<0, typename Hooks::Specs>;  // its case file
  const auto generated = exact_class(cls) ? CaseSpec::case_to_json(c, {}) : nlohmann::json();
  const geom::Vec3<T> generated_origin = c.ray.origin;
  nudge(c.ray.origin, in);
  nudge(c.ray.direction, in);
  // A family whose class premises are about where the origin is, beyond what the margin
  // measures, says so; a moved origin then leaves the class (its claims are not checked).
  if constexpr (requires { Hooks::origin_is_a_class_premise; }) {
    if (Hooks::origin_is_a_class_premise &&
        std::memcmp(&generated_origin, &c.ray.origin, sizeof generated_origin) != 0)
      cls = {};
  }
  Hooks::nudge_primitive(c, in, cls);
  if (exact_class(cls) && CaseSpec::case_to_json(c, {}) != generated) cls = {};
  return c;
}

template <class Spec, class Case>
void run_all(const Case& c) {
  for (const auto& v : Spec::variants) (void)Spec::run(v, c);
}

// Judges the case with one spec and checks its claims; false for non-finite input (no
// exact answer exists, and nothing is checked).
template <class Hooks, class Spec, class Case>
bool check_spec(const Case& c, std::string_view cls) {
  const auto truth = Spec::judge(c, false);
  if (!truth.input_finite) return false;
  const auto case_json = Spec::case_to_json(c, {});
  Hooks::template cross_check<Spec>(c, case_json);
  for (const auto& v : Spec::variants) {
    const auto answer = Spec::run(v, c);
    const auto result = Spec::classify(truth, answer);
    check_claims(v, cls, result.outcome, truth.margin_bucket, case_json);
    using T = decltype(answer.t);
    if (verify::states_t_positive(v.claims, cls, Spec::name) &&
        verify::breaks_t_positive(answer.hit, answer.t, result.outcome, truth.template t<T>()))
      fail("claim broken", {{"kernel", v.name},
                            {"claim", kernels::claims::t_positive.name},
                            {"t", verify::hex(answer.t)},
                            {"case", case_json}});
    if (verify::states_claim(v.claims, kernels::claims::conservative.counter, cls, Spec::name) &&
        verify::conservative_verdict(truth, answer, result.outcome).value_or(false))
      fail("claim broken", {{"kernel", v.name},
                            {"claim", kernels::claims::conservative.name},
                            {"outcome", to_string(result.outcome)},
                            {"case", case_json}});
  }
  return true;
}

template <class Hooks, class Case>
void check(const Case& c, std::string_view cls) {
  auto& counters = fuzz::counters();
  ++counters.cases;
  // Kernels must survive anything; non-finite input has no exact answer.
  std::apply([&](auto... spec) { (run_all<decltype(spec)>(c), ...); }, typename Hooks::Specs{});
  const bool judged =
      std::apply([&](auto... spec) { return (check_spec<Hooks, decltype(spec)>(c, cls) && ...); },
                 typename Hooks::Specs{});
  if (!judged) ++counters.nonfinite_input;
}

template <class Hooks, class T>
void decode_and_check(Bytes& in, std::uint8_t head) {
  std::string_view cls;
  const auto c = decode<Hooks, T>(in, head, cls);
  // Bytes past the options' max_len would never be fuzzed: they would always read as zeros.
  static const std::size_t max_len = Hooks::max_input_size();
  if (1 + in.requested() > max_len)
    fail("the decoder reads past max_input_size()",
         {{"requested", 1 + in.requested()}, {"max_input_size", max_len}});
  check<Hooks>(c, cls);
}

template <class Hooks>
int test_one_input(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Bytes in(data + 1, size - 1);
  if (data[0] & 1) {
    decode_and_check<Hooks, double>(in, data[0]);
  } else {
    decode_and_check<Hooks, float>(in, data[0]);
  }
  return 0;
}

}  // namespace rayrobust::fuzz

// The target's entry point for the hooks `Hooks`, and its description (its max_len and the
// dictionary of the scalars' magic values).
#define RAYROBUST_FUZZ_TARGET(Hooks)                                                  \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    return ::rayrobust::fuzz::test_one_input<Hooks>(data, size);                      \
  }                                                                                   \
  ::rayrobust::fuzz::Description rayrobust::fuzz::describe() {                        \
    return {Hooks::max_input_size(), ::rayrobust::fuzz::scalar_dictionary()};         \
  }
