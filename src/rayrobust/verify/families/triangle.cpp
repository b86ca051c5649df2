// The triangle family: the truth of a mesh, outcomes and case files.
#include "rayrobust/verify/families/triangle.hpp"

#include <cmath>
#include <limits>

#include "oracle/triangle_oracle.hpp"

namespace rayrobust::verify {

std::int64_t margin_key(int sign, int bucket) {
  if (sign == 0) return 0;
  // Positive margins grow with the bucket, negative ones shrink: offset so that
  // every positive key exceeds every negative one.
  constexpr std::int64_t offset = std::int64_t(1) << 40;
  return sign > 0 ? offset + bucket : -offset - bucket;
}

namespace {
template <class T>
bool finite_case(const TriangleCase<T>& c) {
  if (!geom::all_finite(c.ray.origin) || !geom::all_finite(c.ray.direction)) return false;
  for (const auto& t : c.mesh())
    if (!geom::all_finite(t.v0) || !geom::all_finite(t.v1) || !geom::all_finite(t.v2)) return false;
  return true;
}

int sign_of(oracle::Decision d) {
  return d == oracle::Decision::hit ? 1 : (d == oracle::Decision::miss ? -1 : 0);
}

bool has_point(const oracle::TriangleVerdict& v) {
  return v.decision == oracle::Decision::hit || v.boundary == oracle::BoundaryKind::edge ||
         v.boundary == oracle::BoundaryKind::vertex || v.boundary == oracle::BoundaryKind::origin;
}
}  // namespace

template <class T>
TriangleTruth TriangleSpec::judge(const TriangleCase<T>& c, bool exact_strings) {
  TriangleTruth truth;
  truth.count = c.count;
  if (!finite_case(c)) {
    truth.input_finite = false;
    return truth;
  }
  oracle::Request request;
  request.t_double = std::is_same_v<T, double>;
  request.t_float = std::is_same_v<T, float>;
  request.exact_strings = exact_strings;
  const auto ray = geom::convert<double>(c.ray);
  int boundary_points = 0;
  bool any_hit = false, first = true;
  truth.t_double = std::numeric_limits<double>::infinity();
  truth.t_float = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < c.count; ++i) {
    auto& v = truth.verdicts[i];
    v = oracle::judge_triangle(ray, geom::convert<double>(c.triangles[i]), request);
    truth.stages.add(v, !std::isnan(std::is_same_v<T, float> ? double(v.t_float) : v.t_double));
    any_hit = any_hit || v.decision == oracle::Decision::hit;
    truth.may_hit = truth.may_hit || v.decision == oracle::Decision::boundary;
    if (v.decision == oracle::Decision::boundary && has_point(v) &&
        v.boundary != oracle::BoundaryKind::origin)
      ++boundary_points;
    if (has_point(v)) {
      if (v.t_double < truth.t_double) truth.t_double = v.t_double;
      if (v.t_float < truth.t_float) truth.t_float = v.t_float;
    }
    if (v.facing * truth.verdicts[0].facing < 0) truth.silhouette = true;
    const int s = sign_of(v.decision);
    if (first ||
        margin_key(s, v.margin_bucket) > margin_key(truth.margin_sign, truth.margin_bucket)) {
      truth.margin_sign = s;
      truth.margin_bucket = v.margin_bucket;
      truth.margin = v.margin;
      first = false;
    }
  }
  // In a mesh, a point on an edge or vertex that two triangles report is interior
  // to the mesh (the generators keep the mesh's outer rim far from the ray).
  truth.must_hit = any_hit || (c.count > 1 && boundary_points >= 2);
  if (truth.must_hit) {
    truth.margin_sign = truth.margin_sign < 0 ? 0 : truth.margin_sign;
  }
  return truth;
}

template <fp::Scalar T>
KernelAnswer<T> run_kernel(kernels::TriangleKernel<T> kernel, const TriangleCase<T>& c) {
  return run_kernel_with(kernel, c);
}

template <class T>
CaseResult TriangleSpec::classify(const TriangleTruth& truth, const KernelAnswer<T>& a) {
  using std::isfinite;
  if (a.hit && !(isfinite(a.t) && isfinite(a.b0) && isfinite(a.b1) && isfinite(a.b2)))
    return {Outcome::nonfinite};
  const bool mesh = truth.count > 1;
  if (truth.must_hit) {
    if (!a.hit) return {mesh && !truth.silhouette ? Outcome::leak : Outcome::false_miss};
    if (!std::isfinite(truth.template t<T>())) return {Outcome::correct_hit};
    CaseResult r{Outcome::correct_hit, fp::ulp_distance(a.t, truth.template t<T>())};
    if (const auto b = exact_barycentrics(truth, a)) {
      const auto e = barycentric_errors(*b, a);
      r.param_error = std::max({e[0], e[1], e[2]});
    }
    return r;
  }
  if (truth.may_hit) return {Outcome::boundary};
  return {a.hit ? Outcome::false_hit : Outcome::correct_miss};
}

template TriangleTruth TriangleSpec::judge<float>(const TriangleCase<float>&, bool);
template TriangleTruth TriangleSpec::judge<double>(const TriangleCase<double>&, bool);
template KernelAnswer<float> run_kernel<float>(kernels::TriangleKernel<float>,
                                               const TriangleCase<float>&);
template KernelAnswer<double> run_kernel<double>(kernels::TriangleKernel<double>,
                                                 const TriangleCase<double>&);
template CaseResult TriangleSpec::classify<float>(const TriangleTruth&, const KernelAnswer<float>&);
template CaseResult TriangleSpec::classify<double>(const TriangleTruth&,
                                                   const KernelAnswer<double>&);

namespace {
template <class T>
TriangleCase<T> triangle_case_from(const nlohmann::json& j) {
  TriangleCase<T> c;
  c.ray = ray_from<T>(j);
  if (!j.contains("triangles") || !j["triangles"].is_array() || j["triangles"].empty() ||
      j["triangles"].size() > max_mesh_triangles)
    throw CaseFormatError("\"triangles\" must be an array of 1 to " +
                          std::to_string(max_mesh_triangles) + " triangles");
  c.count = j["triangles"].size();
  for (std::size_t i = 0; i < c.count; ++i) {
    const auto& t = j["triangles"][i];
    const std::string what = "triangles[" + std::to_string(i) + "]";
    if (!t.is_array() || t.size() != 3) throw CaseFormatError(what + " must have 3 vertices");
    c.triangles[i] = {vec_from<T>(t[0], what + "[0]"), vec_from<T>(t[1], what + "[1]"),
                      vec_from<T>(t[2], what + "[2]")};
  }
  return c;
}
}  // namespace

template <class T>
nlohmann::json TriangleSpec::case_to_json(const TriangleCase<T>& c, const CaseOrigin& origin) {
  nlohmann::json tris = nlohmann::json::array();
  for (const auto& t : c.mesh()) tris.push_back({vec_json(t.v0), vec_json(t.v1), vec_json(t.v2)});
  auto j = case_json_header<T>("triangle", origin);
  j["ray"] = ray_json(c.ray);
  j["triangles"] = tris;
  return j;
}
template nlohmann::json TriangleSpec::case_to_json<float>(const TriangleCase<float>&,
                                                          const CaseOrigin&);
template nlohmann::json TriangleSpec::case_to_json<double>(const TriangleCase<double>&,
                                                           const CaseOrigin&);

std::variant<TriangleCase<float>, TriangleCase<double>> TriangleSpec::case_from_json(
    const nlohmann::json& j) {
  if (case_header(j).scalar == "float") return triangle_case_from<float>(j);
  return triangle_case_from<double>(j);
}

}  // namespace rayrobust::verify
