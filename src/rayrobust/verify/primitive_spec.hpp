// What the one-primitive families (a ray and a sphere, a plane, a quadric, a convex
// polyhedron, a cylinder) share, written once: the truth over the oracle's verdict, the
// finite-input guard, the request, the outcome of an answer, and the case, answer and
// truth JSON. A family's spec derives from PrimitiveSpec<Spec> and gives only what is
// its own:
//   primitive(case)              the primitive of a case (const and non-const): the case
//                                template, given to the base, has it beside `ray`
//   primitive_key                the case file's key of the primitive's object
//   fields(primitive, f)         f(name, member) for each Vec3 or scalar member, in order:
//                                JSON in and out, the finite guard and tmin_rel's
//                                magnitude all read them
//   oracle                       the primary oracle, (ray, primitive, request) -> Verdict
//   verdict_json(verdict, json)  the verdict's own fields (root, face, ...)
//   describe_decision(verdict, out), describe_exact(verdict, out)
// and may give t_error_bound(case, truth, answer) (its kernels' derived t bound: the
// claim t_accuracy) or running_kernels (its kernels evaluated on error_bound::Running: the
// claim t_accuracy_running), and may replace primitive_to_json / primitive_from_json (the
// polyhedron's faces), answer_extras_json, judge_hit (the outcome of a hit answering a hit) or
// unrepresentable_t_is_boundary.
#pragma once

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "oracle/verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/kernels/running_error.hpp"
#include "rayrobust/policy/apply.hpp"
#include "rayrobust/policy/policy.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family_spec.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/oracle_stats.hpp"
#include "rayrobust/verify/outcome.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {

// The exact answer for a one-primitive case; Spec names the family that classifies it.
template <class Verdict, class FamilySpec>
struct PrimitiveTruth {
  using Spec = FamilySpec;
  Verdict verdict;
  // A non-finite input keeps the zero bucket (no exact answer, so below every claim's
  // margin), as its verdict's; 0 would count it among the best-conditioned cases.
  int margin_bucket = oracle::zero_margin_bucket;
  CaseStages stages;         // the verdict's (none of them for a non-finite input)
  bool input_finite = true;  // false: non-finite input, no exact answer exists

  template <class T>
  T t() const {
    return in<T>(verdict.t_double, verdict.t_float);
  }
  template <class T>
  T other() const {
    return in<T>(verdict.other_double, verdict.other_float);
  }
  // The t at which the kernels' convention hits an exact boundary (the claim
  // grid_boundaries), NaN where none is claimed: a boundary point ahead that inclusive
  // tests accept (an edge, a vertex, the rim, a tangent point; t > 0; or where a ray that
  // lies in the surface enters the closed solid, for verdicts that give that t: the
  // cylinder's ray in a cap plane or on the side surface, the polyhedron's in a face's
  // plane), or, for an origin
  // exactly on the surface, the other end of the line's interval when it lies ahead (the
  // ray enters the solid at its origin and leaves there).
  template <class T>
  T boundary_hit() const {
    using K = oracle::BoundaryKind;
    constexpr T none = std::numeric_limits<T>::quiet_NaN();
    if (verdict.decision != oracle::Decision::boundary) return none;
    const auto k = verdict.boundary;
    if ((k == K::edge || k == K::vertex || k == K::tangent || k == K::coplanar) && t<T>() > 0)
      return t<T>();
    if (k == K::origin && other<T>() > 0 && std::isfinite(other<T>())) return other<T>();
    return none;
  }

 private:
  template <class T>
  static T in(double d, float f) {
    if constexpr (std::is_same_v<T, float>) {
      return f;
    } else {
      return d;
    }
  }
};

// The oracle request of a case in T: t correctly rounded to T only.
template <fp::Scalar T>
oracle::Request request_for(bool exact_strings) {
  oracle::Request request;
  request.t_double = std::is_same_v<T, double>;
  request.t_float = std::is_same_v<T, float>;
  request.exact_strings = exact_strings;
  return request;
}

inline void describe_nonfinite_input(std::ostream& out) {
  out << "input has non-finite coordinates: no exact answer exists\n";
}

// The scalar of a case.
template <class Case>
using scalar_of = std::remove_cvref_t<decltype(std::declval<Case>().ray.origin.x)>;

// The base of a one-primitive family's spec: Spec (the derived spec), its case template,
// the oracle's verdict and the kernels' hit type.
template <class Spec, template <class> class CaseT, class VerdictT, template <class> class HitT>
struct PrimitiveSpec {
  template <class T>
  using Case = CaseT<T>;
  using Verdict = VerdictT;
  using Truth = PrimitiveTruth<VerdictT, Spec>;
  template <class T>
  using Answer = HitT<T>;

  // Visits every scalar of a primitive, in field order.
  template <class P, class F>
  static void for_each_scalar(P& prim, F&& f) {
    Spec::fields(prim, [&](const char*, auto& member) {
      if constexpr (requires { member.x; }) {
        for (std::size_t i = 0; i < 3; ++i) f(member[i]);
      } else {
        f(member);
      }
    });
  }

  template <class C, class T = scalar_of<C>>
  static bool finite(const C& c) {
    bool ok = geom::all_finite(c.ray.origin) && geom::all_finite(c.ray.direction);
    for_each_scalar(Spec::primitive(c), [&](const T& x) { ok = ok && std::isfinite(x); });
    return ok;
  }

  template <class C, class T = scalar_of<C>>
  static auto judge(const C& c, bool exact_strings) {
    typename Spec::Truth truth;
    if (!Spec::finite(c)) {
      truth.input_finite = false;
      return truth;
    }
    using geom::convert;  // and, by argument-dependent lookup, the primitive's
    truth.verdict = Spec::oracle(convert<double>(c.ray), convert<double>(Spec::primitive(c)),
                                 request_for<T>(exact_strings));
    truth.margin_bucket = truth.verdict.margin_bucket;
    truth.stages.add(truth.verdict, !std::isnan(truth.template t<T>()));
    return truth;
  }

  // A hit answering a hit: a t nearer (in ULPs) to the other root, or the other end of
  // the interval, than to the right one is a wrong root.
  template <class Truth, fp::Scalar T>
  static CaseResult judge_hit(const Truth& truth, T t) {
    const auto error = fp::ulp_distance(t, truth.template t<T>());
    const T other = truth.template other<T>();
    if (std::isfinite(other) && fp::ulp_distance(t, other) < error) return {Outcome::wrong_root};
    return {Outcome::correct_hit, error};
  }
  // A hit whose exact t rounds to infinity in T has no finite answer; families whose
  // kernels then report a miss say so (either answer is accepted).
  static constexpr bool unrepresentable_t_is_boundary = false;

  template <class Truth, class Answer>
  static CaseResult classify(const Truth& truth, const Answer& a) {
    using T = decltype(a.t);
    if (a.hit && !std::isfinite(a.t)) return {Outcome::nonfinite};
    switch (truth.verdict.decision) {
      case oracle::Decision::boundary: return {Outcome::boundary};
      case oracle::Decision::miss: return {a.hit ? Outcome::false_hit : Outcome::correct_miss};
      case oracle::Decision::hit:
        if (Spec::unrepresentable_t_is_boundary && !std::isfinite(truth.template t<T>()))
          return {Outcome::boundary};
        if (!a.hit) return {Outcome::false_miss};
        return Spec::judge_hit(truth, a.t);
    }
    return {Outcome::correct_miss};
  }

  // The accuracy claim t_accuracy, for a family whose spec gives its kernels' derived bound
  // as t_error_bound(case, truth, answer) (ULPs of T; UINT64_MAX where none follows).
  // (The spec's Truth, which the plane and line families share, is named through S: the
  // spec is complete only where these are instantiated.)
  template <class T, class S = Spec>
  using Hook = AccuracyHook<CaseT<T>, typename S::Truth, HitT<T>>;
  template <class T, class V, class S = Spec>
  requires requires(const CaseT<T>& c, const typename S::Truth& t, const HitT<T>& a) {
    S::t_error_bound(c, t, a);
  }
  static std::array<Hook<T, S>, 1> accuracy_checks_for(const V&) {
    return {Hook<T, S>{"t_accuracy", &t_accuracy_measure<T, S>}};
  }
  // The accuracy claim t_accuracy_running, for a family whose spec lists its correct
  // kernels evaluated on error_bound::Running (running_kernels, kernels/running_error.hpp):
  // the bound of the kernel a variant is (or imitates: wrong variants, mutants), evaluated
  // as contracted for an FMA twin. A kernel without one has a null measure.
  template <class T, class V, class S = Spec>
  requires requires { S::running_kernels; }
  static std::array<Hook<T, S>, 1> accuracy_checks_for(const V& v) {
    const std::string_view of = v.imitates.empty() ? v.name : v.imitates;
    const std::string_view kernel = of.substr(0, of.find('@'));
    return {Hook<T, S>{kernels::claims::t_accuracy_running.counter,
                       running_measure<T, S>(kernel, !v.build.empty())}};
  }
  template <class T, class S>
  static auto running_measure(std::string_view kernel, bool contracted) {
    using E = kernels::error_bound::Evaluation;
    decltype(&running_t_measure<T, S, 0, E::as_written>) out = nullptr;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      ((S::running_kernels[I].name == kernel
            ? void(out = contracted ? &running_t_measure<T, S, I, E::contracted>
                                    : &running_t_measure<T, S, I, E::as_written>)
            : void()),
       ...);
    }
    (std::make_index_sequence<std::size(S::running_kernels)>{});
    return out;
  }
  // The kernel evaluated on Running along its own path: the bound on its t, in ULPs from
  // the exact t rounded (none where that path misses, a value on it overflows, or an exact
  // test on it is uncertain).
  template <class T, class S, std::size_t I, kernels::error_bound::Evaluation E>
  static AccuracyMeasure running_t_measure(const CaseT<T>& c, const typename S::Truth& truth,
                                           const HitT<T>&, const CaseResult& res) {
    using R = kernels::error_bound::Running<T, E>;
    const kernels::error_bound::PathCheck path;
    const auto h = S::running_kernels[I].template kernel<T, E>()(
        geom::convert<R>(c.ray), geom::convert<R>(Spec::primitive(c)));
    if (!h.hit || !path.certain()) return {};
    return {res.ulp_error, kernels::error_bound::ulps_of_absolute<T>(
                               h.t.distance_bound(), double(truth.template t<T>()))};
  }
  template <class T, class S = Spec>
  static AccuracyMeasure t_accuracy_measure(const CaseT<T>& c, const typename S::Truth& truth,
                                            const HitT<T>& a, const CaseResult& res) {
    return {res.ulp_error, S::t_error_bound(c, truth, a)};
  }

  template <class V, class C, class T = scalar_of<C>>
  static auto run(const V& v, const C& c) {
    return v.template kernel<T>()(c.ray, Spec::primitive(c));
  }
  // The case's magnitude: the largest |coordinate| of the ray's origin and the
  // primitive (what tmin_rel scales by).
  template <class C, class T = scalar_of<C>>
  static T magnitude(const C& c) {
    T m = std::max({std::abs(c.ray.origin.x), std::abs(c.ray.origin.y), std::abs(c.ray.origin.z)});
    for_each_scalar(Spec::primitive(c), [&](const T& x) { m = std::max(m, std::abs(x)); });
    return m;
  }
  template <class V, class C, class T = scalar_of<C>>
  static auto run_bounded(const V& v, const C& c, const policy::Policy& p) {
    return v.template bounded<T>()(c.ray, Spec::primitive(c),
                                   policy::bounds_for<T>(p, [&] { return Spec::magnitude(c); }));
  }

  // --- Case files --------------------------------------------------------------------
  template <fp::Scalar T, class P>
  static void primitive_to_json(const P& prim, nlohmann::json& j) {
    nlohmann::json o = nlohmann::json::object();
    Spec::fields(prim, [&](const char* name, const auto& member) {
      if constexpr (requires { member.x; }) {
        o[name] = vec_json(member);
      } else {
        o[name] = hex(member);
      }
    });
    j[std::string(Spec::primitive_key)] = o;
  }
  // Checked before the ray is read, so a file missing both is told of the primitive.
  static void require_primitive(const nlohmann::json& j) {
    const std::string key(Spec::primitive_key);
    if (!j.contains(key) || !j[key].is_object())
      throw CaseFormatError("missing object \"" + key + "\"");
  }
  template <fp::Scalar T, class P>
  static void primitive_from_json(const nlohmann::json& j, P& prim) {
    const std::string key(Spec::primitive_key);
    const auto& o = j[key];
    Spec::fields(prim, [&](const char* name, auto& member) {
      const auto& value = o.value(name, nlohmann::json());
      if constexpr (requires { member.x; }) {
        member = vec_from<T>(value, key + "." + name);
      } else {
        member = scalar_from<T>(value, key + "." + name);
      }
    });
  }
  template <class C, class T = scalar_of<C>>
  static nlohmann::json case_to_json(const C& c, const CaseOrigin& o) {
    auto j = case_json_header<T>(Spec::name, o);
    j["ray"] = ray_json(c.ray);
    Spec::template primitive_to_json<T>(Spec::primitive(c), j);
    return j;
  }
  template <fp::Scalar T, class S = Spec>
  static typename S::template Case<T> case_from(const nlohmann::json& j) {
    Spec::require_primitive(j);
    typename S::template Case<T> c{};
    c.ray = ray_from<T>(j);
    Spec::template primitive_from_json<T>(j, Spec::primitive(c));
    return c;
  }
  template <class S = Spec>
  static std::variant<typename S::template Case<float>, typename S::template Case<double>>
  case_from_json(const nlohmann::json& j) {
    if (case_header(j).scalar == "float") return case_from<float>(j);
    return case_from<double>(j);
  }

  template <class Answer>
  static void answer_extras_json(const Answer&, nlohmann::json&) {}
  template <class Answer>
  static nlohmann::json answer_json(const Answer& a) {
    if (!a.hit) return {{"hit", false}};
    nlohmann::json j = {{"hit", true}, {"t", hex(a.t)}, {"t_decimal", json_number(double(a.t))}};
    Spec::answer_extras_json(a, j);
    return j;
  }

  template <fp::Scalar T, class Truth>
  static nlohmann::json truth_json(const Truth& t) {
    const auto& v = t.verdict;
    nlohmann::json j = {{"decision", oracle::to_string(v.decision)},
                        {"boundary", oracle::to_string(v.boundary)},
                        {"margin", json_number(v.margin)},
                        {"margin_bucket", bucket_key(v.margin_bucket)}};
    if (std::isfinite(t.template t<T>())) j["t"] = hex(t.template t<T>());
    Spec::verdict_json(v, j);
    if constexpr (requires { Spec::other_key; }) {
      if (std::isfinite(t.template other<T>()))
        j[std::string(Spec::other_key)] = hex(t.template other<T>());
    }
    return j;
  }

  template <class C, class Truth, class T = scalar_of<C>>
  static void describe(const C&, const Truth& truth, std::ostream& out) {
    if (!truth.input_finite) return describe_nonfinite_input(out);
    const auto& v = truth.verdict;
    out << "exact: " << oracle::to_string(v.decision);
    if (v.boundary != oracle::BoundaryKind::none)
      out << " (" << oracle::to_string(v.boundary) << ")";
    Spec::describe_decision(v, out);
    out << ", margin " << v.margin << " (bucket " << bucket_key(v.margin_bucket) << ")";
    if (std::isfinite(truth.template t<T>()))
      out << ", t = " << hex(truth.template t<T>()) << " (" << truth.template t<T>() << ")";
    Spec::describe_exact(v, out);
    out << "\n";
  }
};

}  // namespace rayrobust::verify
