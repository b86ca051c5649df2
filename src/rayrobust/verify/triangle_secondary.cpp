#include "rayrobust/verify/triangle_secondary.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "oracle/secondary_oracle.hpp"
#include "oracle/triangle_oracle.hpp"
#include "rayrobust/kernels/triangle_variants.hpp"
#include "rayrobust/policy/offset.hpp"
#include "rayrobust/verify/counter_rng.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {

std::string_view to_string(SpawnKind k) {
  switch (k) {
    case SpawnKind::reflect: return "reflect";
    case SpawnKind::shadow: return "shadow";
    case SpawnKind::transmit: return "transmit";
  }
  return "?";
}
std::string_view to_string(NearbyKind k) {
  switch (k) {
    case NearbyKind::none: return "none";
    case NearbyKind::parallel: return "parallel";
    case NearbyKind::corner: return "corner";
    case NearbyKind::shell: return "shell";
    case NearbyKind::enclosing: return "enclosing";
  }
  return "?";
}

SpawnKind spawn_from_name(const std::string& name) {
  for (const auto k : {SpawnKind::reflect, SpawnKind::shadow, SpawnKind::transmit})
    if (to_string(k) == name) return k;
  throw CaseFormatError("\"spawn\" must be reflect, shadow or transmit");
}

NearbyKind nearby_from_name(const std::string& name, std::initializer_list<NearbyKind> allowed) {
  std::string names = "none";
  for (const auto k : allowed) names += std::string(", ") + std::string(to_string(k));
  if (name == "none") return NearbyKind::none;
  for (const auto k : allowed)
    if (to_string(k) == name) return k;
  throw CaseFormatError("\"nearby\" must be one of " + names);
}

namespace {

using geom::Vec3;
using V = Vec3<double>;

double length(const V& v) { return std::sqrt(dot(v, v)); }
V normalized(const V& v) { return (1.0 / length(v)) * v; }

V random_unit(CounterRng& rng) {
  for (int tries = 0; tries < 64; ++tries) {
    const V v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double l2 = dot(v, v);
    if (l2 > 1e-4 && l2 <= 1) return (1.0 / std::sqrt(l2)) * v;
  }
  return {0, 0, 1};
}

// A unit vector a + b n (a in the plane's frame) with n . result >= min_cos.
V random_hemisphere(CounterRng& rng, const V& n, double min_cos) {
  for (int tries = 0; tries < 256; ++tries) {
    const V w = random_unit(rng);
    const double c = dot(w, n);
    if (c >= min_cos) return w;
    if (-c >= min_cos) return -1.0 * w;
  }
  return n;
}

template <class T>
Vec3<T> round_vec(const V& v) {
  return {static_cast<T>(v.x), static_cast<T>(v.y), static_cast<T>(v.z)};
}
template <class T>
geom::Triangle<T> round_tri(const V& a, const V& b, const V& c) {
  return {round_vec<T>(a), round_vec<T>(b), round_vec<T>(c)};
}

// A big triangle (size 8 s) centred at q in the plane spanned by the unit vectors a, b.
std::array<V, 3> big_triangle(const V& q, const V& a, const V& b, double s) {
  std::array<V, 3> out;
  for (int k = 0; k < 3; ++k) {
    const double phi = 2 * std::numbers::pi * k / 3 + 0.3;
    out[k] = q + (8 * s) * (std::cos(phi) * a + std::sin(phi) * b);
  }
  return out;
}

template <class T>
T norm(const Vec3<T>& v) {
  return std::sqrt(dot(v, v));
}
template <class T>
Vec3<T> unit(const Vec3<T>& v) {
  return (T(1) / norm(v)) * v;
}

const kernels::Variant<kernels::TriangleBoundedKernel>* bounded(std::string_view name) {
  for (const auto& v : kernels::triangle_bounded_variants)
    if (v.name == name) return &v;
  return nullptr;
}

template <class T>
kernels::TriangleHit<T> trace(std::string_view variant, const geom::Ray<T>& r,
                              const geom::Triangle<T>& tri, T t_min) {
  const auto* v = bounded(variant);
  if (!v) throw std::invalid_argument("no bounded triangle kernel " + std::string(variant));
  return v->template kernel<T>()(r, tri, kernels::Bounds<T>{t_min, T(0)});
}

// Exact: does the ray from `origin` along `dir` meet S2 (before t_max)? 1 yes, 0 no.
template <class T>
int contact(const TriangleSecondaryCase<T>& c, const Vec3<T>& origin, const Vec3<T>& dir,
            T t_max) {
  if (c.nearby == NearbyKind::none) return -1;
  oracle::Request req;
  req.t_double = std::is_same_v<T, double>;
  req.t_float = !req.t_double;
  const auto v = oracle::judge_triangle(geom::convert<double>(geom::Ray<T>{origin, dir}),
                                        geom::convert<double>(c.near_surface), req);
  if (v.decision != oracle::Decision::hit) return 0;
  const T t = std::is_same_v<T, float> ? T(v.t_float) : T(v.t_double);
  return t < t_max ? 1 : 0;  // the generator keeps S2 far from the light
}

}  // namespace

template <fp::Scalar T>
TriangleSecondaryCase<T> generate_triangle_secondary(std::uint64_t seed, std::uint64_t index) {
  CounterRng rng(seed, "triangle", "secondary", index);
  TriangleSecondaryCase<T> c;
  const auto st = secondary_stratum_info(secondary_stratum(index));
  c.scale_log2 = st.scale_log2;
  c.distance_log2 = st.distance_log2;
  c.spawn = static_cast<SpawnKind>((index / 18) % 3);
  const bool with_nearby = (index / 54) % 2 == 1;
  c.delta_log2 = secondary_deltas[(index / 108) % 7];
  const double s = std::exp2(st.scale_log2);
  const double dist = st.distance_log2 == 0 ? s * rng.uniform(0, 1) : s * std::exp2(st.distance_log2);
  const V centre = dist * random_unit(rng);
  // Frame: u1, u2 in the plane, n its normal.
  const V n = random_unit(rng);
  V u1 = cross(n, random_unit(rng));
  if (dot(u1, u1) < 1e-6) u1 = cross(n, V{1, 0, 0});
  if (dot(u1, u1) < 1e-6) u1 = cross(n, V{0, 1, 0});
  u1 = normalized(u1);
  const V u2 = cross(n, u1);
  // A well-shaped triangle around the centre.
  std::array<V, 3> tv;
  const double phase = rng.uniform(0, 2 * std::numbers::pi);
  for (int k = 0; k < 3; ++k) {
    const double phi = phase + 2 * std::numbers::pi * k / 3 + rng.uniform(-0.3, 0.3);
    tv[k] = centre + (s * rng.uniform(0.6, 1.0)) * (std::cos(phi) * u1 + std::sin(phi) * u2);
  }
  c.surface = round_tri<T>(tv[0], tv[1], tv[2]);
  const double delta = s * std::exp2(c.delta_log2);
  c.nearby = !with_nearby ? NearbyKind::none
             : c.spawn == SpawnKind::reflect ? NearbyKind::parallel
             : c.spawn == SpawnKind::shadow  ? NearbyKind::corner
                                             : NearbyKind::shell;
  // The aimed point H: well inside, or delta from the edge v0 v1 for corners.
  V h;
  V edge_point{}, edge_dir{}, inward{};
  if (c.nearby == NearbyKind::corner) {
    edge_dir = normalized(tv[1] - tv[0]);
    const double along = rng.uniform(0.3, 0.7);
    edge_point = tv[0] + along * (tv[1] - tv[0]);
    inward = normalized(cross(n, edge_dir));
    if (dot(inward, tv[2] - tv[0]) < 0) inward = -1.0 * inward;
    h = edge_point + delta * inward;
  } else {
    double b[3];
    for (double& x : b) x = rng.uniform(0.2, 1.0);
    const double sum = b[0] + b[1] + b[2];
    h = (b[0] / sum) * tv[0] + (b[1] / sum) * tv[1] + (b[2] / sum) * tv[2];
  }
  // The primary ray comes from the +n side; for corners from the inner side of the edge.
  V w = random_hemisphere(rng, n, 0.3);
  if (c.nearby == NearbyKind::corner && dot(w, inward) < 0) w = w - (2 * dot(w, inward)) * inward;
  const V origin = h + (s * rng.uniform(1, 4)) * w;
  c.primary = {round_vec<T>(origin), round_vec<T>(-1.0 * w)};
  switch (c.nearby) {
    case NearbyKind::parallel: {
      const auto b = big_triangle(h + delta * n, u1, u2, s);
      c.near_surface = round_tri<T>(b[0], b[1], b[2]);
      break;
    }
    case NearbyKind::shell: {
      const auto b = big_triangle(h - delta * n, u1, u2, s);
      c.near_surface = round_tri<T>(b[0], b[1], b[2]);
      break;
    }
    case NearbyKind::corner: {
      // A wall through the edge's line, tilted outward by up to 30 degrees.
      const double tilt = rng.uniform(0, std::numbers::pi / 6);
      const V up = std::cos(tilt) * n - std::sin(tilt) * inward;
      const auto b = big_triangle(edge_point, edge_dir, up, s);
      c.near_surface = round_tri<T>(b[0], b[1], b[2]);
      break;
    }
    case NearbyKind::none:
    case NearbyKind::enclosing: break;  // not a triangle's
  }
  if (c.spawn == SpawnKind::shadow) {
    const V light = c.nearby == NearbyKind::corner
                        ? edge_point - (s * rng.uniform(1, 3)) * inward + (s * rng.uniform(0.25, 0.5)) * n
                        : h + (s * rng.uniform(2, 8)) * random_hemisphere(rng, n, 0.3);
    c.light = round_vec<T>(light);
  }
  return c;
}

template <fp::Scalar T>
Spawn<T> spawn(const TriangleSecondaryCase<T>& c, std::string_view variant) {
  Spawn<T> s;
  const auto h = trace<T>(variant, c.primary, c.surface, T(0));
  if (!h.hit) return s;
  s.primary_hit = true;
  const auto& d = c.primary.direction;
  s.p_param = c.primary.origin + h.t * d;
  const auto bp = policy::barycentric_point(c.surface.v0, c.surface.v1, c.surface.v2, h.b0, h.b1, h.b2);
  s.p_bary = bp.p;
  s.err = bp.err;
  const Vec3<T> n = unit(cross(c.surface.v1 - c.surface.v0, c.surface.v2 - c.surface.v0));
  const auto direction_from = [&](const Vec3<T>& p, T& t_max) {
    t_max = std::numeric_limits<T>::infinity();
    switch (c.spawn) {
      case SpawnKind::reflect: return unit(d - (T(2) * dot(d, n)) * n);
      case SpawnKind::shadow: {
        const Vec3<T> l = c.light - p;
        t_max = norm(l);
        return (T(1) / t_max) * l;
      }
      case SpawnKind::transmit: return d;
    }
    return d;
  };
  s.param_direction = direction_from(s.p_param, s.param_t_max);
  s.bary_direction = direction_from(s.p_bary, s.bary_t_max);
  s.normal = dot(s.bary_direction, n) < T(0) ? -n : n;
  s.contact_param = contact(c, s.p_param, s.param_direction, s.param_t_max);
  s.contact_bary = contact(c, s.p_bary, s.bary_direction, s.bary_t_max);
  return s;
}

template <fp::Scalar T>
SpawnResult<T> defend(const TriangleSecondaryCase<T>& c, const Spawn<T>& s,
                      std::string_view variant, const policy::Policy& p) {
  using policy::Kind;
  SpawnResult<T> r;
  const bool offset = policy::offsets_origin(p.kind);
  const Vec3<T> dir = offset ? s.bary_direction : s.param_direction;
  r.t_max = offset ? s.bary_t_max : s.param_t_max;
  Vec3<T> origin = offset ? s.p_bary : s.p_param;
  switch (p.kind) {
    case Kind::tmin_abs: r.t_min = T(p.param); break;
    case Kind::tmin_rel: {
      T m = 0;
      for (const auto& v : {c.surface.v0, c.surface.v1, c.surface.v2, s.p_param})
        m = std::max({m, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
      r.t_min = T(p.param) * m;
      break;
    }
    case Kind::offset_ulp: origin = policy::offset_ulp(origin, s.normal, p.param); break;
    case Kind::offset_error_bound: origin = policy::offset_error_bound(origin, s.err, s.normal); break;
    case Kind::wrong_offset_side: origin = policy::offset_error_bound(origin, s.err, -s.normal); break;
    default: break;
  }
  r.ray = {origin, dir};
  const auto h1 = trace<T>(variant, r.ray, c.surface, r.t_min);
  r.hit_surface = h1.hit && h1.t < r.t_max;
  r.t_surface = h1.t;
  if (c.nearby != NearbyKind::none) {
    const auto h2 = trace<T>(variant, r.ray, c.near_surface, r.t_min);
    r.hit_near = h2.hit && h2.t < r.t_max;
    r.t_near = h2.t;
  }
  // The side the ray leaves for, exactly: the sign of n . dir with n the exact normal
  // (v1 - v0) x (v2 - v0); the generator keeps dir at 17 degrees or more from the plane,
  // so the double dot product has the right sign.
  const auto nd = geom::convert<double>(cross(c.surface.v1 - c.surface.v0, c.surface.v2 - c.surface.v0));
  const int leave = dot(nd, geom::convert<double>(dir)) > 0 ? 1 : -1;
  r.origin_side = leave * oracle::plane_side(geom::convert<double>(c.surface), geom::convert<double>(origin));
  const int genuine = offset ? s.contact_bary : s.contact_param;
  if (r.hit_surface && !(r.hit_near && r.t_near < r.t_surface)) {
    r.outcome = Outcome::self_hit;
  } else if (genuine == 1) {
    r.outcome = r.hit_near ? Outcome::correct_hit : Outcome::lost_contact;
  } else if (genuine == 0) {
    r.outcome = Outcome::boundary;
  } else {
    r.outcome = Outcome::correct_miss;
  }
  return r;
}

namespace {

template <class T>
nlohmann::json tri_json(const geom::Triangle<T>& t) {
  return {vec_json(t.v0), vec_json(t.v1), vec_json(t.v2)};
}

template <class T>
UnitResult run(std::uint64_t seed, std::uint64_t begin, std::uint64_t end,
               const std::vector<std::string>& names, const std::vector<policy::Policy>& policies) {
  using Clock = std::chrono::steady_clock;
  UnitResult r;
  const std::size_t n = end - begin;
  r.oracle = {"triangle", std::string(fp::scalar_name<T>), "secondary", 0, 0, 0};
  std::vector<TriangleSecondaryCase<T>> cases(n);
  for (std::size_t i = 0; i < n; ++i) cases[i] = generate_triangle_secondary<T>(seed, begin + i);
  for (const auto& name : names) {
    // Spawning includes the exact contact checks: timed as the oracle's.
    std::vector<Spawn<T>> spawns(n);
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < n; ++i) spawns[i] = spawn(cases[i], name);
    r.oracle.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    r.oracle.cases += n;
    for (const auto& p : policies) {
      Tally tally;
      tally.kernel = name;
      tally.scalar = fp::scalar_name<T>;
      tally.cls = "secondary";
      tally.policy = std::string(policy::name(p.kind));
      tally.param = p.param;
      tally.worst_limit = 1;
      const auto k0 = Clock::now();
      for (std::size_t i = 0; i < n; ++i) {
        const auto& c = cases[i];
        const auto& s = spawns[i];
        const std::uint64_t index = begin + i;
        if (!s.primary_hit) {
          ++tally.counters["primary_missed"];
          continue;
        }
        const auto res = defend(c, s, name, p);
        const int bucket = c.nearby == NearbyKind::none ? no_margin_bucket : c.delta_log2;
        tally.add(res.outcome, bucket, 0, secondary_stratum(index));
        if (res.origin_side <= 0) ++tally.counters["origin_not_past_plane"];
        if (p.kind == policy::Kind::offset_error_bound || p.kind == policy::Kind::wrong_offset_side) {
          const auto box = oracle::check_error_box(geom::convert<double>(c.primary),
                                                   geom::convert<double>(c.surface),
                                                   geom::convert<double>(s.p_bary),
                                                   geom::convert<double>(s.err));
          ++tally.counters["bound_checked"];
          tally.counters["bound_contains_exact_hit"] += box.plane_hit && box.contains_hit;
          tally.counters["bound_misses_plane"] += !box.meets_plane;
        }
        if (res.outcome != Outcome::self_hit && res.outcome != Outcome::lost_contact) continue;
        tally.offer(2, 0, index, [&] {
          return nlohmann::json{
              {"outcome", to_string(res.outcome)},
              {"kernel", name},
              {"policy", policy::label(p)},
              {"input", secondary_case_json(c, {seed, "secondary", index})},
              {"secondary_ray", ray_json(res.ray)},
              {"t_min", hex(res.t_min)},
              {"hit_surface", res.hit_surface},
              {"t_surface", hex(res.t_surface)},
              {"hit_near", res.hit_near},
              {"exact", {{"margin_bucket", bucket_key(bucket)},
                         {"origin_side", res.origin_side},
                         {"contact", policy::offsets_origin(p.kind) ? s.contact_bary : s.contact_param}}},
              {"replay", "rayrobust replay --family triangle --seed " + std::to_string(seed) +
                             " --class secondary --index " + std::to_string(index) +
                             " --scalar " + fp::scalar_name<T>}};
        });
      }
      r.kernel_seconds.push_back(std::chrono::duration<double>(Clock::now() - k0).count());
      r.tallies.push_back(std::move(tally));
    }
  }
  return r;
}

template <class T>
TriangleSecondaryCase<T> secondary_from(const nlohmann::json& j) {
  TriangleSecondaryCase<T> c;
  const auto tri = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3)
      throw CaseFormatError(std::string("\"") + key + "\" must have 3 vertices");
    return geom::Triangle<T>{vec_from<T>(j[key][0], std::string(key) + "[0]"),
                             vec_from<T>(j[key][1], std::string(key) + "[1]"),
                             vec_from<T>(j[key][2], std::string(key) + "[2]")};
  };
  c.surface = tri("surface");
  c.primary = ray_from<T>(j);
  c.spawn = spawn_from_name(j.value("spawn", std::string()));
  if (c.spawn == SpawnKind::shadow) c.light = vec_from<T>(j.at("light"), "light");
  c.nearby = nearby_from_name(j.value("nearby", std::string("none")),
                              {NearbyKind::parallel, NearbyKind::corner, NearbyKind::shell});
  if (c.nearby != NearbyKind::none) c.near_surface = tri("near_surface");
  c.scale_log2 = j.value("scale_log2", 0);
  c.distance_log2 = j.value("distance_log2", 0);
  c.delta_log2 = j.value("delta_log2", 0);
  for (const auto& v : {c.surface.v0, c.surface.v1, c.surface.v2, c.primary.origin, c.primary.direction,
                        c.light, c.near_surface.v0, c.near_surface.v1, c.near_surface.v2})
    if (!geom::all_finite(v))
      throw CaseFormatError("secondary cases need finite coordinates (the exact checks read them)");
  return c;
}

template <class T>
void replay(const TriangleSecondaryCase<T>& c, std::ostream& out) {
  out << secondary_case_json(c, {}).dump() << "\n";
  out << "spawn " << to_string(c.spawn) << ", nearby " << to_string(c.nearby) << ", scale 2^"
      << c.scale_log2 << ", distance 2^" << c.distance_log2 << " sizes";
  if (c.nearby != NearbyKind::none) out << ", delta 2^" << c.delta_log2 << " sizes";
  out << "\n";
  for (const auto& v : kernels::triangle_bounded_variants) {
    const auto s = spawn(c, v.name);
    out << v.name << ": ";
    if (!s.primary_hit) {
      out << "the primary ray misses; nothing is spawned\n";
      continue;
    }
    out << "hit point " << vec_json(s.p_param).dump() << " (o + t d), " << vec_json(s.p_bary).dump()
        << " (barycentric, error " << vec_json(s.err).dump() << ")\n";
    for (const auto kind : policy::secondary_kinds)
      for (const auto& p : policy::sweep(std::span(&kind, 1), std::is_same_v<T, float>)) {
        const auto r = defend(c, s, v.name, p);
        out << "  " << policy::label(p) << ": " << to_string(r.outcome) << " (origin "
            << vec_json(r.ray.origin).dump() << ", exact side " << r.origin_side << ")\n";
      }
  }
}

}  // namespace

template <fp::Scalar T>
nlohmann::json secondary_case_json(const TriangleSecondaryCase<T>& c, const CaseOrigin& origin) {
  auto j = case_json_header<T>("triangle", origin);
  j["class"] = "secondary";
  j["surface"] = tri_json(c.surface);
  j["ray"] = ray_json(c.primary);
  j["spawn"] = to_string(c.spawn);
  if (c.spawn == SpawnKind::shadow) j["light"] = vec_json(c.light);
  j["nearby"] = to_string(c.nearby);
  if (c.nearby != NearbyKind::none) j["near_surface"] = tri_json(c.near_surface);
  j["scale_log2"] = c.scale_log2;
  j["distance_log2"] = c.distance_log2;
  j["delta_log2"] = c.delta_log2;
  return j;
}

bool is_secondary_case(const nlohmann::json& j) { return j.is_object() && j.contains("surface"); }

void replay_triangle_secondary(const nlohmann::json& j, std::ostream& out) {
  const auto h = case_header(j);
  if (h.scalar == "float") replay(secondary_from<float>(j), out);
  else replay(secondary_from<double>(j), out);
}

UnitResult run_triangle_secondary(std::uint64_t seed, const std::string& scalar,
                                  std::uint64_t begin, std::uint64_t end,
                                  const std::vector<std::string>& names,
                                  const std::vector<policy::Policy>& policies) {
  return scalar == "float" ? run<float>(seed, begin, end, names, policies)
                           : run<double>(seed, begin, end, names, policies);
}

template TriangleSecondaryCase<float> generate_triangle_secondary<float>(std::uint64_t, std::uint64_t);
template TriangleSecondaryCase<double> generate_triangle_secondary<double>(std::uint64_t, std::uint64_t);
template nlohmann::json secondary_case_json<float>(const TriangleSecondaryCase<float>&, const CaseOrigin&);
template nlohmann::json secondary_case_json<double>(const TriangleSecondaryCase<double>&, const CaseOrigin&);
template Spawn<float> spawn<float>(const TriangleSecondaryCase<float>&, std::string_view);
template Spawn<double> spawn<double>(const TriangleSecondaryCase<double>&, std::string_view);
template SpawnResult<float> defend<float>(const TriangleSecondaryCase<float>&, const Spawn<float>&,
                                          std::string_view, const policy::Policy&);
template SpawnResult<double> defend<double>(const TriangleSecondaryCase<double>&, const Spawn<double>&,
                                            std::string_view, const policy::Policy&);

}  // namespace rayrobust::verify
