// The convex polyhedron family's traits for FamilyImpl.
#include <cmath>

#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/convex_case.hpp"
#include "rayrobust/verify/family_impl.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {
namespace {

struct ConvexTraits {
  static constexpr std::string_view name = "convex";
  static constexpr auto& classes = convex_classes;
  static constexpr auto& variants = kernels::convex_variants;
  static constexpr auto& wrong_variants = kernels::convex_wrong_variants;
  static constexpr auto& bounded_variants = kernels::convex_bounded_variants;

  template <class T>
  using Case = ConvexCase<T>;
  using Truth = ConvexTruth;
  template <class T>
  using Answer = kernels::ConvexHit<T>;

  // The slab policies (conservative far parameter, face tolerance) where decisions
  // turn on nearly equal parameters: rays nearly parallel to a face, and aimed at edges
  // and vertices, where the parameters of two faces meet.
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    if (k != policy::Kind::conservative && k != policy::Kind::edge_tolerance) return false;
    return cls == "parallel_plane" || cls == "near_edge" || cls == "near_vertex";
  }
  template <class T>
  static Answer<T> run_bounded(const kernels::Variant<kernels::ConvexBoundedKernel>& v,
                               const Case<T>& c, const policy::Policy& p) {
    kernels::Bounds<T> b;
    b.conservative = p.kind == policy::Kind::conservative;
    if (p.kind == policy::Kind::edge_tolerance) b.edge = T(p.param);
    return v.template kernel<T>()(c.ray, c.poly, b);
  }

  template <class T>
  static Case<T> generate(std::uint64_t seed, const std::string& cls, std::uint64_t index) {
    return generate_convex_case<T>(seed, cls, index);
  }
  template <class T>
  static Answer<T> run(const kernels::ConvexVariant& v, const Case<T>& c) {
    return v.template kernel<T>()(c.ray, c.poly);
  }
  template <class T>
  static nlohmann::json case_to_json(const Case<T>& c, const CaseOrigin& o) {
    auto j = case_json_header<T>("convex", o);
    j["ray"] = ray_json(c.ray);
    nlohmann::json faces = nlohmann::json::array();
    for (std::size_t i = 0; i < std::min(c.poly.count, c.poly.normal.size()); ++i)
      faces.push_back({{"normal", vec_json(c.poly.normal[i])}, {"offset", hex(c.poly.offset[i])}});
    j["faces"] = faces;
    return j;
  }
  template <class T>
  static Case<T> case_from(const nlohmann::json& j) {
    if (!j.contains("faces") || !j["faces"].is_array()) throw CaseFormatError("missing array \"faces\"");
    const auto& faces = j["faces"];
    if (faces.size() > geom::ConvexPolyhedron<T>::max_faces)
      throw CaseFormatError("more than 16 faces");
    Case<T> c{ray_from<T>(j), {}};
    for (const auto& f : faces) {
      if (!f.is_object()) throw CaseFormatError("a face is not an object");
      c.poly.normal[c.poly.count] = vec_from<T>(f.value("normal", nlohmann::json()), "faces.normal");
      c.poly.offset[c.poly.count] = scalar_from<T>(f.value("offset", nlohmann::json()), "faces.offset");
      ++c.poly.count;
    }
    return c;
  }
  static std::variant<Case<float>, Case<double>> case_from_json(const nlohmann::json& j) {
    const auto h = case_header(j);
    if (h.scalar == "float") return case_from<float>(j);
    return case_from<double>(j);
  }
  template <class T>
  static nlohmann::json answer_json(const Answer<T>& a) {
    if (!a.hit) return {{"hit", false}};
    return {{"hit", true}, {"t", hex(a.t)}, {"t_decimal", json_number(double(a.t))}, {"face", a.face}};
  }
  template <class T>
  static nlohmann::json truth_json(const Truth& t) {
    const auto& v = t.verdict;
    nlohmann::json j = {{"decision", oracle::to_string(v.decision)},
                        {"boundary", oracle::to_string(v.boundary)},
                        {"face", v.face},
                        {"entering", v.entering},
                        {"margin", json_number(v.margin)},
                        {"margin_bucket", bucket_key(v.margin_bucket)}};
    if (std::isfinite(t.template t<T>())) j["t"] = hex(t.template t<T>());
    if (std::isfinite(t.template other<T>())) j["other_end"] = hex(t.template other<T>());
    return j;
  }
  template <class T>
  static void describe(const Case<T>&, const Truth& truth, std::ostream& out) {
    if (!truth.input_finite) {
      out << "input has non-finite coordinates: no exact answer exists\n";
      return;
    }
    const auto& v = truth.verdict;
    out << "exact: " << oracle::to_string(v.decision);
    if (v.boundary != oracle::BoundaryKind::none) out << " (" << oracle::to_string(v.boundary) << ")";
    if (v.decision == oracle::Decision::hit)
      out << (v.entering ? ", entering" : ", leaving (origin inside)") << " through face " << v.face;
    out << ", margin " << v.margin << " (bucket " << bucket_key(v.margin_bucket) << ")";
    if (std::isfinite(truth.template t<T>()))
      out << ", t = " << hex(truth.template t<T>()) << " (" << truth.template t<T>() << ")";
    if (!v.lo_exact.empty() || !v.hi_exact.empty())
      out << "; the line is inside on [" << (v.lo_exact.empty() ? "-inf" : v.lo_exact) << ", "
          << (v.hi_exact.empty() ? "+inf" : v.hi_exact) << "]";
    out << "\n";
  }
};

}  // namespace

const Family& convex_family() {
  static const FamilyImpl<ConvexTraits> family;
  return family;
}

}  // namespace rayrobust::verify
