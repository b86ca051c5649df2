#include "rayrobust/verify/sphere_secondary.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "oracle/secondary_oracle.hpp"
#include "oracle/sphere_oracle.hpp"
#include "rayrobust/kernels/sphere_variants.hpp"
#include "rayrobust/policy/offset.hpp"
#include "rayrobust/verify/counter_rng.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {
namespace {

using geom::Vec3;
using V = Vec3<double>;

V random_unit(CounterRng& rng) {
  for (int tries = 0; tries < 64; ++tries) {
    const V v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double l2 = dot(v, v);
    if (l2 > 1e-4 && l2 <= 1) return (1.0 / std::sqrt(l2)) * v;
  }
  return {0, 0, 1};
}

// A unit vector with n . result >= min_cos.
V random_hemisphere(CounterRng& rng, const V& n, double min_cos) {
  for (int tries = 0; tries < 1024; ++tries) {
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
T norm(const Vec3<T>& v) {
  return std::sqrt(dot(v, v));
}
template <class T>
Vec3<T> unit(const Vec3<T>& v) {
  return (T(1) / norm(v)) * v;
}
template <class T>
Vec3<T> abs3(const Vec3<T>& v) {
  return {std::abs(v.x), std::abs(v.y), std::abs(v.z)};
}

const kernels::Variant<kernels::SphereBoundedKernel>* bounded(std::string_view name) {
  for (const auto& v : kernels::sphere_bounded_variants)
    if (v.name == name) return &v;
  return nullptr;
}

template <class T>
kernels::SphereHit<T> trace(std::string_view variant, const geom::Ray<T>& r,
                            const geom::Sphere<T>& s, T t_min) {
  const auto* v = bounded(variant);
  if (!v) throw std::invalid_argument("no bounded sphere kernel " + std::string(variant));
  return v->template kernel<T>()(r, s, kernels::Bounds<T>{t_min, T(0)});
}

// The exact verdict of the float ray as given on a sphere, t rounded to T.
template <class T>
oracle::SphereVerdict judge(const geom::Ray<T>& r, const geom::Sphere<T>& s) {
  oracle::Request req;
  req.t_double = std::is_same_v<T, double>;
  req.t_float = !req.t_double;
  return oracle::judge_sphere(geom::convert<double>(r), geom::convert<double>(s), req);
}
template <class T>
T root_t(const oracle::SphereVerdict& v) {
  return std::is_same_v<T, float> ? T(v.t_float) : T(v.t_double);
}
template <class T>
T other_t(const oracle::SphereVerdict& v) {
  return std::is_same_v<T, float> ? T(v.other_float) : T(v.other_double);
}
// Is t nearer to `want` than to `other`? (In double: for T = double the differences
// round, which matters only for a t within an ULP of halfway between two roots.)
template <class T>
bool nearer(T t, T want, T other) {
  if (std::isnan(double(other))) return true;
  return std::abs(double(t) - double(want)) < std::abs(double(t) - double(other));
}

// The root of S2 that is the genuine contact: entering the inner shell (1), leaving the
// enclosing one (2).
int genuine_root(NearbyKind k) { return k == NearbyKind::shell ? 1 : 2; }

// Exact: does the ray from `origin` along `dir` meet S2 at its genuine root (before
// t_max)? 1 yes, 0 no, -1 no S2.
template <class T>
int contact(const SphereSecondaryCase<T>& c, const Vec3<T>& origin, const Vec3<T>& dir, T t_max) {
  if (c.nearby == NearbyKind::none) return -1;
  const auto v = judge(geom::Ray<T>{origin, dir}, c.near_surface);
  if (v.decision != oracle::Decision::hit || v.root != genuine_root(c.nearby)) return 0;
  return root_t<T>(v) < t_max ? 1 : 0;  // the generator keeps the light far outside S2
}

}  // namespace

template <fp::Scalar T>
ReprojectedPoint<T> reproject(const geom::Sphere<T>& s, const Vec3<T>& p) {
  // pbrt-v4, Sphere::BasicIntersect: pHit *= radius / Distance(pHit, (0, 0, 0)) in the
  // sphere's frame, and the error bound gamma(5) |pHit| per coordinate.
  Vec3<T> local = p - s.centre;
  local = (s.radius / norm(local)) * local;
  Vec3<T> err = fp::gamma<T>(5) * abs3(local);
  // Back to the scene: c + p_local rounds each coordinate once, by at most
  // u |c_i + p_local_i| <= gamma(1) |p_i| of the result (pbrt-v4 gets the same term from
  // its object-to-render transform, a translation here). One more u on it absorbs the
  // rounding of the bound's own arithmetic (gamma(5) |p_local| + gamma(1) |p| rounds by
  // a relative u or so, far below u |p|): gamma(2) |p_i| in all.
  const Vec3<T> world = s.centre + local;
  err = err + fp::gamma<T>(2) * abs3(world);
  return {world, local, err};
}

template <fp::Scalar T>
SphereSecondaryCase<T> generate_sphere_secondary(std::uint64_t seed, std::uint64_t index) {
  CounterRng rng(seed, "sphere", "secondary", index);
  SphereSecondaryCase<T> c;
  const auto st = secondary_stratum_info(secondary_stratum(index));
  c.scale_log2 = st.scale_log2;
  c.distance_log2 = st.distance_log2;
  c.spawn = static_cast<SpawnKind>((index / 18) % 3);
  const bool with_nearby = (index / 54) % 2 == 1;
  c.delta_log2 = secondary_deltas[(index / 108) % 7];
  const double s = std::exp2(st.scale_log2);
  const double dist = st.distance_log2 == 0 ? s * rng.uniform(0, 1) : s * std::exp2(st.distance_log2);
  c.surface = {round_vec<T>(dist * random_unit(rng)), static_cast<T>(s * rng.uniform(0.5, 1.0))};
  // The geometry from here on is built on the sphere as rounded.
  const V centre = geom::convert<double>(c.surface.centre);
  const double r = double(c.surface.radius);
  const double delta = s * std::exp2(c.delta_log2);
  c.nearby = !with_nearby                    ? NearbyKind::none
             : c.spawn == SpawnKind::transmit ? NearbyKind::shell
                                              : NearbyKind::enclosing;
  // The aimed point H = c + r n, approached from the outside within 72 degrees of the
  // normal; within 25 degrees when the ray must go on to meet the inner shell: its chord
  // then passes within 0.44 r of the centre, inside the shell (r - delta >= r / 2).
  const V n = random_unit(rng);
  const V h = centre + r * n;
  const V w = random_hemisphere(rng, n, c.nearby == NearbyKind::shell ? 0.9 : 0.3);
  c.primary = {round_vec<T>(h + (s * rng.uniform(1, 4)) * w), round_vec<T>(-1.0 * w)};
  if (c.nearby != NearbyKind::none)
    c.near_surface = {c.surface.centre,
                      static_cast<T>(c.nearby == NearbyKind::shell ? r - delta : r + delta)};
  // A light above H's horizon: k v from H, k >= 2 s, v . n >= 0.3, so |light - c|^2 >=
  // r^2 + k^2: outside the enclosing shell (r + delta <= 1.25 s), and the segment from H
  // to it meets the sphere only at H.
  if (c.spawn == SpawnKind::shadow)
    c.light = round_vec<T>(h + (s * rng.uniform(2, 8)) * random_hemisphere(rng, n, 0.3));
  return c;
}

template <fp::Scalar T>
SphereSpawn<T> spawn(const SphereSecondaryCase<T>& c, std::string_view variant) {
  SphereSpawn<T> s;
  const auto h = trace<T>(variant, c.primary, c.surface, T(0));
  if (!h.hit) return s;
  s.primary_hit = true;
  const auto& d = c.primary.direction;
  s.p_param = c.primary.origin + h.t * d;
  const auto rp = reproject(c.surface, s.p_param);
  s.p_proj = rp.p;
  s.err = rp.err;
  const Vec3<T> n_param = unit(s.p_param - c.surface.centre);
  const Vec3<T> n_proj = (T(1) / c.surface.radius) * rp.p_local;
  const auto direction_from = [&](const Vec3<T>& p, const Vec3<T>& n, T& t_max) {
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
  s.param_direction = direction_from(s.p_param, n_param, s.param_t_max);
  s.proj_direction = direction_from(s.p_proj, n_proj, s.proj_t_max);
  s.param_normal = dot(s.param_direction, n_param) < T(0) ? -n_param : n_param;
  s.proj_normal = dot(s.proj_direction, n_proj) < T(0) ? -n_proj : n_proj;
  s.contact_param = contact(c, s.p_param, s.param_direction, s.param_t_max);
  s.contact_proj = contact(c, s.p_proj, s.proj_direction, s.proj_t_max);
  return s;
}

template <fp::Scalar T>
SphereSpawnResult<T> defend(const SphereSecondaryCase<T>& c, const SphereSpawn<T>& s,
                            std::string_view variant, const policy::Policy& p) {
  using policy::Kind;
  SphereSpawnResult<T> r;
  const bool offset = policy::offsets_origin(p.kind);
  const Vec3<T> dir = offset ? s.proj_direction : s.param_direction;
  const Vec3<T> n = offset ? s.proj_normal : s.param_normal;
  r.t_max = offset ? s.proj_t_max : s.param_t_max;
  Vec3<T> origin = offset ? s.p_proj : s.p_param;
  switch (p.kind) {
    case Kind::tmin_abs: r.t_min = T(p.param); break;
    case Kind::tmin_rel: {
      // The case's magnitude: the sphere's extent and the hit point.
      T m = 0;
      for (const T x : {c.surface.centre.x, c.surface.centre.y, c.surface.centre.z})
        m = std::max(m, std::abs(x) + c.surface.radius);
      m = std::max({m, std::abs(s.p_param.x), std::abs(s.p_param.y), std::abs(s.p_param.z)});
      r.t_min = T(p.param) * m;
      break;
    }
    case Kind::offset_ulp: origin = policy::offset_ulp(origin, n, p.param); break;
    case Kind::offset_error_bound: origin = policy::offset_error_bound(origin, s.err, n); break;
    case Kind::wrong_offset_side: origin = policy::offset_error_bound(origin, s.err, -n); break;
    default: break;
  }
  r.ray = {origin, dir};
  const auto h1 = trace<T>(variant, r.ray, c.surface, r.t_min);
  r.hit_surface = h1.hit && h1.t < r.t_max;
  r.t_surface = h1.t;
  if (r.hit_surface) {
    if (c.spawn != SpawnKind::transmit) {
      r.self_hit = true;  // no genuine hit on a convex surface left from outside
    } else {
      // Which root the kernel took: the exact near (spawn) root, or the far one.
      const auto v = judge(r.ray, c.surface);
      T near_root = std::numeric_limits<T>::quiet_NaN(), far_root = near_root;
      if (v.decision == oracle::Decision::hit) {
        near_root = v.root == 1 ? root_t<T>(v) : other_t<T>(v);
        far_root = v.root == 1 ? other_t<T>(v) : root_t<T>(v);
      } else if (v.boundary == oracle::BoundaryKind::origin) {
        near_root = 0;  // the origin on the surface: t = 0 and the other root 2X
        far_root = other_t<T>(v);
      }
      r.self_hit = !std::isnan(double(near_root)) && nearer(h1.t, near_root, far_root);
    }
  }
  if (c.nearby != NearbyKind::none) {
    const auto h2 = trace<T>(variant, r.ray, c.near_surface, r.t_min);
    if (h2.hit && h2.t < r.t_max) {
      // Only S2's genuine root is contact: an origin moved past the inner shell reports
      // its far side, one moved past the enclosing shell nothing (or a wrong root).
      const auto v = judge(r.ray, c.near_surface);
      r.hit_near = v.decision == oracle::Decision::hit && v.root == genuine_root(c.nearby) &&
                   nearer(h2.t, root_t<T>(v), other_t<T>(v));
    }
    r.t_near = h2.t;
  }
  // The side the ray leaves for: out for reflection and shadow rays, in for transmission.
  const int leave = c.spawn == SpawnKind::transmit ? -1 : 1;
  r.origin_side = leave * oracle::sphere_side(geom::convert<double>(c.surface), geom::convert<double>(origin));
  const int genuine = offset ? s.contact_proj : s.contact_param;
  if (r.self_hit && !(r.hit_near && r.t_near < r.t_surface)) {
    r.outcome = Outcome::self_hit;
  } else if (genuine == 1) {
    r.outcome = r.hit_near ? Outcome::correct_hit : Outcome::lost_contact;
  } else if (genuine == 0) {
    r.outcome = Outcome::boundary;
  } else if (c.spawn == SpawnKind::transmit) {
    // No S2: the far side is the genuine hit.
    r.outcome = r.hit_surface ? Outcome::correct_hit : Outcome::lost_contact;
  } else {
    r.outcome = Outcome::correct_miss;
  }
  return r;
}

namespace {

template <class T>
nlohmann::json sphere_json(const geom::Sphere<T>& s) {
  return {{"centre", vec_json(s.centre)}, {"radius", hex(s.radius)}};
}

template <class T>
UnitResult run(std::uint64_t seed, std::uint64_t begin, std::uint64_t end,
               const std::vector<std::string>& names, const std::vector<policy::Policy>& policies) {
  using Clock = std::chrono::steady_clock;
  UnitResult r;
  const std::size_t n = end - begin;
  r.oracle = {"sphere", std::string(fp::scalar_name<T>), "secondary", 0, 0, 0};
  std::vector<SphereSecondaryCase<T>> cases(n);
  for (std::size_t i = 0; i < n; ++i) cases[i] = generate_sphere_secondary<T>(seed, begin + i);
  for (const auto& name : names) {
    // Spawning includes the exact contact checks: timed as the oracle's.
    std::vector<SphereSpawn<T>> spawns(n);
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
        if (res.origin_side <= 0) ++tally.counters["origin_not_past_surface"];
        if (p.kind == policy::Kind::offset_error_bound || p.kind == policy::Kind::wrong_offset_side) {
          ++tally.counters["bound_checked"];
          tally.counters["bound_misses_sphere"] +=
              !oracle::error_box_meets_sphere(geom::convert<double>(c.surface),
                                              geom::convert<double>(s.p_proj),
                                              geom::convert<double>(s.err));
        }
        if (res.outcome != Outcome::self_hit && res.outcome != Outcome::lost_contact) continue;
        tally.offer(2, 0, index, [&] {
          return nlohmann::json{
              {"outcome", to_string(res.outcome)},
              {"kernel", name},
              {"policy", policy::label(p)},
              {"input", sphere_secondary_case_json(c, {seed, "secondary", index})},
              {"secondary_ray", ray_json(res.ray)},
              {"t_min", hex(res.t_min)},
              {"hit_surface", res.hit_surface},
              {"t_surface", hex(res.t_surface)},
              {"hit_near", res.hit_near},
              {"exact", {{"margin_bucket", bucket_key(bucket)},
                         {"origin_side", res.origin_side},
                         {"contact", policy::offsets_origin(p.kind) ? s.contact_proj : s.contact_param}}},
              {"replay", "rayrobust replay --family sphere --seed " + std::to_string(seed) +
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
geom::Sphere<T> sphere_from(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_object())
    throw CaseFormatError(std::string("missing object \"") + key + "\"");
  const auto& s = j[key];
  return {vec_from<T>(s.value("centre", nlohmann::json()), std::string(key) + ".centre"),
          scalar_from<T>(s.value("radius", nlohmann::json()), std::string(key) + ".radius")};
}

template <class T>
SphereSecondaryCase<T> secondary_from(const nlohmann::json& j) {
  SphereSecondaryCase<T> c;
  c.surface = sphere_from<T>(j, "sphere");
  c.primary = ray_from<T>(j);
  c.spawn = spawn_from_name(j.value("spawn", std::string()));
  if (c.spawn == SpawnKind::shadow) c.light = vec_from<T>(j.at("light"), "light");
  c.nearby = nearby_from_name(j.value("nearby", std::string("none")), {NearbyKind::shell, NearbyKind::enclosing});
  if (c.nearby != NearbyKind::none) c.near_surface = sphere_from<T>(j, "near_sphere");
  c.scale_log2 = j.value("scale_log2", 0);
  c.distance_log2 = j.value("distance_log2", 0);
  c.delta_log2 = j.value("delta_log2", 0);
  for (const auto& v : {c.surface.centre, c.primary.origin, c.primary.direction, c.light,
                        c.near_surface.centre})
    if (!geom::all_finite(v))
      throw CaseFormatError("secondary cases need finite coordinates (the exact checks read them)");
  if (!std::isfinite(c.surface.radius) || !std::isfinite(c.near_surface.radius))
    throw CaseFormatError("secondary cases need finite radii");
  return c;
}

template <class T>
void replay(const SphereSecondaryCase<T>& c, std::ostream& out) {
  out << sphere_secondary_case_json(c, {}).dump() << "\n";
  out << "spawn " << to_string(c.spawn) << ", nearby " << to_string(c.nearby) << ", scale 2^"
      << c.scale_log2 << ", distance 2^" << c.distance_log2 << " sizes";
  if (c.nearby != NearbyKind::none) out << ", delta 2^" << c.delta_log2 << " sizes";
  out << "\n";
  for (const auto& v : kernels::sphere_bounded_variants) {
    const auto s = spawn(c, v.name);
    out << v.name << ": ";
    if (!s.primary_hit) {
      out << "the primary ray misses; nothing is spawned\n";
      continue;
    }
    out << "hit point " << vec_json(s.p_param).dump() << " (o + t d), " << vec_json(s.p_proj).dump()
        << " (reprojected, error " << vec_json(s.err).dump() << ")\n";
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
nlohmann::json sphere_secondary_case_json(const SphereSecondaryCase<T>& c, const CaseOrigin& origin) {
  auto j = case_json_header<T>("sphere", origin);
  j["class"] = "secondary";
  j["sphere"] = sphere_json(c.surface);
  j["ray"] = ray_json(c.primary);
  j["spawn"] = to_string(c.spawn);
  if (c.spawn == SpawnKind::shadow) j["light"] = vec_json(c.light);
  j["nearby"] = to_string(c.nearby);
  if (c.nearby != NearbyKind::none) j["near_sphere"] = sphere_json(c.near_surface);
  j["scale_log2"] = c.scale_log2;
  j["distance_log2"] = c.distance_log2;
  j["delta_log2"] = c.delta_log2;
  return j;
}

bool is_sphere_secondary_case(const nlohmann::json& j) { return j.is_object() && j.contains("spawn"); }

void replay_sphere_secondary(const nlohmann::json& j, std::ostream& out) {
  const auto h = case_header(j);
  if (h.scalar == "float") replay(secondary_from<float>(j), out);
  else replay(secondary_from<double>(j), out);
}

UnitResult run_sphere_secondary(std::uint64_t seed, const std::string& scalar, std::uint64_t begin,
                                std::uint64_t end, const std::vector<std::string>& names,
                                const std::vector<policy::Policy>& policies) {
  return scalar == "float" ? run<float>(seed, begin, end, names, policies)
                           : run<double>(seed, begin, end, names, policies);
}

template ReprojectedPoint<float> reproject<float>(const geom::Sphere<float>&, const Vec3<float>&);
template ReprojectedPoint<double> reproject<double>(const geom::Sphere<double>&, const Vec3<double>&);
template SphereSecondaryCase<float> generate_sphere_secondary<float>(std::uint64_t, std::uint64_t);
template SphereSecondaryCase<double> generate_sphere_secondary<double>(std::uint64_t, std::uint64_t);
template nlohmann::json sphere_secondary_case_json<float>(const SphereSecondaryCase<float>&, const CaseOrigin&);
template nlohmann::json sphere_secondary_case_json<double>(const SphereSecondaryCase<double>&, const CaseOrigin&);
template SphereSpawn<float> spawn<float>(const SphereSecondaryCase<float>&, std::string_view);
template SphereSpawn<double> spawn<double>(const SphereSecondaryCase<double>&, std::string_view);
template SphereSpawnResult<float> defend<float>(const SphereSecondaryCase<float>&, const SphereSpawn<float>&,
                                                std::string_view, const policy::Policy&);
template SphereSpawnResult<double> defend<double>(const SphereSecondaryCase<double>&,
                                                  const SphereSpawn<double>&, std::string_view,
                                                  const policy::Policy&);

}  // namespace rayrobust::verify
