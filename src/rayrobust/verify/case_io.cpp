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

template <fp::Scalar T>
nlohmann::json vec_json(const geom::Vec3<T>& v) {
  return nlohmann::json::array({hex(v.x), hex(v.y), hex(v.z)});
}

template <fp::Scalar T>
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

template <fp::Scalar T>
nlohmann::json ray_json(const geom::Ray<T>& r) {
  return {{"origin", vec_json(r.origin)}, {"direction", vec_json(r.direction)}};
}

template <fp::Scalar T>
geom::Ray<T> ray_from(const nlohmann::json& j) {
  if (!j.contains("ray") || !j["ray"].is_object()) throw CaseFormatError("missing object \"ray\"");
  return {vec_from<T>(j["ray"].value("origin", nlohmann::json()), "ray.origin"),
          vec_from<T>(j["ray"].value("direction", nlohmann::json()), "ray.direction")};
}

template <fp::Scalar T>
T scalar_from(const nlohmann::json& j, const std::string& what) {
  if (j.is_string()) return parse_scalar<T>(j.get<std::string>());
  if (j.is_number()) return parse_scalar<T>(hex(j.get<double>()));
  throw CaseFormatError(what + " is not a number");
}

CaseHeader case_header(const nlohmann::json& j) {
  if (!j.is_object()) throw CaseFormatError("a case must be a JSON object");
  CaseHeader h;
  if (!j.contains("family") || !j["family"].is_string())
    throw CaseFormatError("missing \"family\" (a family name, see rayrobust list)");
  h.family = j["family"].get<std::string>();
  if (!j.contains("scalar") || !j["scalar"].is_string())
    throw CaseFormatError("missing \"scalar\" (\"float\" or \"double\")");
  h.scalar = j["scalar"].get<std::string>();
  if (h.scalar != "float" && h.scalar != "double")
    throw CaseFormatError("scalar must be \"float\" or \"double\", not \"" + h.scalar + "\"");
  h.origin.seed = j.value("seed", std::uint64_t(0));
  h.origin.cls = j.value("class", std::string());
  h.origin.index = j.value("index", std::uint64_t(0));
  return h;
}

template <fp::Scalar T>
nlohmann::json case_json_header(std::string_view family, const CaseOrigin& origin) {
  return {{"family", family},
          {"scalar", fp::scalar_name<T>},
          {"seed", origin.seed},
          {"class", origin.cls},
          {"index", origin.index}};
}

template std::string hex<float>(float);
template std::string hex<double>(double);
template float parse_scalar<float>(const std::string&);
template double parse_scalar<double>(const std::string&);

}  // namespace rayrobust::verify

namespace rayrobust::verify {
#define RAYROBUST_CASE_IO(T)                                                     \
  template nlohmann::json vec_json<T>(const geom::Vec3<T>&);                     \
  template geom::Vec3<T> vec_from<T>(const nlohmann::json&, const std::string&); \
  template nlohmann::json ray_json<T>(const geom::Ray<T>&);                      \
  template geom::Ray<T> ray_from<T>(const nlohmann::json&);                      \
  template T scalar_from<T>(const nlohmann::json&, const std::string&);          \
  template nlohmann::json case_json_header<T>(std::string_view, const CaseOrigin&);
RAYROBUST_CASE_IO(float)
RAYROBUST_CASE_IO(double)
#undef RAYROBUST_CASE_IO
}  // namespace rayrobust::verify
