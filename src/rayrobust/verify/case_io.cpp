#include "rayrobust/verify/case_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>

namespace rayrobust::verify {

template <fp::Scalar T>
std::string hex(T x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", static_cast<double>(x));
  return buf;
}

template <fp::Scalar T>
T parse_scalar(const std::string& s) {
  if (s.empty()) throw CaseFormatError("empty number");
  const char* begin = s.c_str();
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(begin, &end);
  if (end != begin + s.size()) throw CaseFormatError("not a number: \"" + s + "\"");
  const T x = static_cast<T>(d);
  // A float case must name floats exactly: reject values that would round.
  if (!std::isnan(d) && static_cast<double>(x) != d)
    throw CaseFormatError("\"" + s + "\" is not exactly representable as " +
                          std::string(fp::scalar_name<T>));
  return x;
}

namespace {
template <class T>
nlohmann::json vec_json(const geom::Vec3<T>& v) {
  return nlohmann::json::array({hex(v.x), hex(v.y), hex(v.z)});
}

template <class T>
geom::Vec3<T> vec_from(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3)
    throw CaseFormatError(what + " must be an array of 3 numbers");
  geom::Vec3<T> v;
  for (std::size_t i = 0; i < 3; ++i) {
    if (j[i].is_string()) {
      v[i] = parse_scalar<T>(j[i].get<std::string>());
    } else if (j[i].is_number()) {
      v[i] = parse_scalar<T>(hex(j[i].get<double>()));
    } else {
      throw CaseFormatError(what + "[" + std::to_string(i) + "] is not a number");
    }
  }
  return v;
}

template <class T>
TriangleCase<T> triangle_case_from(const nlohmann::json& j) {
  TriangleCase<T> c;
  if (!j.contains("ray") || !j["ray"].is_object()) throw CaseFormatError("missing object \"ray\"");
  c.ray.origin = vec_from<T>(j["ray"].value("origin", nlohmann::json()), "ray.origin");
  c.ray.direction = vec_from<T>(j["ray"].value("direction", nlohmann::json()), "ray.direction");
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

template <fp::Scalar T>
nlohmann::json case_to_json(const TriangleCase<T>& c, const CaseOrigin& origin) {
  nlohmann::json tris = nlohmann::json::array();
  for (const auto& t : c.mesh()) tris.push_back({vec_json(t.v0), vec_json(t.v1), vec_json(t.v2)});
  return {{"family", "triangle"},
          {"scalar", fp::scalar_name<T>},
          {"seed", origin.seed},
          {"class", origin.cls},
          {"index", origin.index},
          {"ray", {{"origin", vec_json(c.ray.origin)}, {"direction", vec_json(c.ray.direction)}}},
          {"triangles", tris}};
}

LoadedCase case_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw CaseFormatError("a case must be a JSON object");
  LoadedCase out;
  out.family = j.value("family", std::string("triangle"));
  if (out.family != "triangle") throw CaseFormatError("unknown family \"" + out.family + "\"");
  if (!j.contains("scalar") || !j["scalar"].is_string())
    throw CaseFormatError("missing \"scalar\" (\"float\" or \"double\")");
  out.scalar = j["scalar"].get<std::string>();
  out.origin.seed = j.value("seed", std::uint64_t(0));
  out.origin.cls = j.value("class", std::string());
  out.origin.index = j.value("index", std::uint64_t(0));
  if (out.scalar == "float") {
    out.triangle_case = triangle_case_from<float>(j);
  } else if (out.scalar == "double") {
    out.triangle_case = triangle_case_from<double>(j);
  } else {
    throw CaseFormatError("scalar must be \"float\" or \"double\", not \"" + out.scalar + "\"");
  }
  return out;
}

template std::string hex<float>(float);
template std::string hex<double>(double);
template float parse_scalar<float>(const std::string&);
template double parse_scalar<double>(const std::string&);
template nlohmann::json case_to_json<float>(const TriangleCase<float>&, const CaseOrigin&);
template nlohmann::json case_to_json<double>(const TriangleCase<double>&, const CaseOrigin&);

}  // namespace rayrobust::verify
