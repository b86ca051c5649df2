// The definitions behind secondary.hpp: spawn, defend, the run loop, the case file and
// the replay, written once over a Surface hook type. Included only by the surfaces'
// .cpp files, which define their hooks and instantiate these for themselves.
#pragma once

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <span>
#include <stdexcept>
#include <type_traits>

#include "rayrobust/kernels/extra_variants.hpp"
#include "rayrobust/policy/apply.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/claim_check.hpp"
#include "rayrobust/verify/counter_rng.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/progress.hpp"
#include "rayrobust/verify/sample/sample.hpp"
#include "rayrobust/verify/secondary/secondary.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify::secondary {

// What every surface's generator draws first, in this order: the stratum's scale and
// distance from the index, the distance within one size when the stratum is 0 (one
// draw), then the surface's centre that far from the origin (a unit_vector).
struct Placement {
  int scale_log2, distance_log2, delta_log2;
  SpawnKind spawn;
  bool with_nearby;
  double scale, delta;  // the scene size 2^scale_log2 and S2's distance in it
  geom::Vec3<double> centre;
};
inline Placement place(CounterRng& rng, std::uint64_t index) {
  const auto st = secondary_stratum_info(secondary_stratum(index));
  Placement pl{st.scale_log2,
               st.distance_log2,
               secondary_deltas[(index / 108) % 7],
               static_cast<SpawnKind>((index / 18) % 3),
               (index / 54) % 2 == 1,
               0,
               0,
               {}};
  pl.scale = std::exp2(pl.scale_log2);
  pl.delta = pl.scale * std::exp2(pl.delta_log2);
  const double dist =
      pl.distance_log2 == 0 ? pl.scale * rng.uniform(0, 1) : pl.scale * std::exp2(pl.distance_log2);
  pl.centre = dist * sample::unit_vector(rng);
  return pl;
}
// The case's strata and spawn kind from its placement.
template <class Surface, fp::Scalar T>
Case<Surface, T> placed_case(const Placement& pl) {
  Case<Surface, T> c;
  c.scale_log2 = pl.scale_log2;
  c.distance_log2 = pl.distance_log2;
  c.delta_log2 = pl.delta_log2;
  c.spawn = pl.spawn;
  return c;
}

template <class T>
T norm(const geom::Vec3<T>& v) {
  return std::sqrt(dot(v, v));
}
template <class T>
geom::Vec3<T> unit(const geom::Vec3<T>& v) {
  return (T(1) / norm(v)) * v;
}

// The exact t of an oracle verdict, rounded to T.
template <class T, class Verdict>
T verdict_t(const Verdict& v) {
  return std::is_same_v<T, float> ? T(v.t_float) : T(v.t_double);
}

// The named bounded kernel of the surface on ray r under bounds b.
template <class Surface, fp::Scalar T>
auto trace(std::string_view variant, const geom::Ray<T>& r,
           const typename Surface::template Primitive<T>& prim, const kernels::Bounds<T>& b) {
  for (const auto& v : Surface::variants)
    if (v.name == variant && v.has_bounded()) return v.template bounded<T>()(r, prim, b);
  // Variants added at run time (kernels/extra_variants.hpp) spawn rays too.
  using Variant = std::remove_cvref_t<decltype(Surface::variants[0])>;
  for (const auto& v : kernels::extra_variants<Variant>())
    if (v.name == variant && v.has_bounded()) return v.template bounded<T>()(r, prim, b);
  throw std::invalid_argument("no bounded " + std::string(Surface::name) + " kernel " +
                              std::string(variant));
}

// The plugin a variant comes from (its path), or "" for a built-in one.
template <class Surface>
std::string_view plugin_of(std::string_view variant) {
  using Variant = std::remove_cvref_t<decltype(Surface::variants[0])>;
  for (const auto& v : kernels::extra_variants<Variant>())
    if (v.name == variant) return v.plugin;
  return {};
}

// Whether the variant can run under policy point p: one that does not report its hit's
// surface parameters is not run under the policies that spawn from them (on a surface that
// spawns from them), in every unit alike.
template <class Surface>
bool runs_under(std::string_view variant, const policy::Policy& p) {
  if constexpr (requires { Surface::spawns_from_parameters; }) {
    if (!policy::offsets_origin(p.kind)) return true;
    using Variant = std::remove_cvref_t<decltype(Surface::variants[0])>;
    for (const auto& v : kernels::extra_variants<Variant>())
      if (v.name == variant) return v.reports_parameters;
  }
  return true;
}

// Every variant of the surface that spawns rays: the built-in ones, then those added at run
// time (a plugin's in the scalar T only where it has that scalar).
template <class Surface, fp::Scalar T, class F>
void for_each_spawning(F&& f) {
  for (const auto& v : Surface::variants)
    if (v.has_bounded()) f(v);
  using Variant = std::remove_cvref_t<decltype(Surface::variants[0])>;
  for (const auto& v : kernels::extra_variants<Variant>())
    if (v.has_bounded() && v.template bounded<T>() && v.info().family() == Surface::name) f(v);
}

// The secondary ray from p with the surface's normal n there (either orientation).
template <class Surface, fp::Scalar T>
SpawnPoint<T> spawn_point(const Case<Surface, T>& c, const geom::Vec3<T>& p,
                          const geom::Vec3<T>& n) {
  SpawnPoint<T> s;
  s.p = p;
  const auto& d = c.primary.direction;
  s.t_max = std::numeric_limits<T>::infinity();
  switch (c.spawn) {
    case SpawnKind::reflect: s.direction = unit(d - (T(2) * dot(d, n)) * n); break;
    case SpawnKind::shadow: {
      const geom::Vec3<T> l = c.light - p;
      s.t_max = norm(l);
      s.direction = (T(1) / s.t_max) * l;
      break;
    }
    case SpawnKind::transmit: s.direction = d; break;
  }
  s.normal = dot(s.direction, n) < T(0) ? -n : n;
  s.contact = c.nearby == NearbyKind::none ? -1 : Surface::contact(c, p, s.direction, s.t_max);
  return s;
}

template <class Surface, fp::Scalar T>
Spawn<T> spawn(const Case<Surface, T>& c, std::string_view variant) {
  Spawn<T> s;
  const auto h = trace<Surface>(variant, c.primary, c.surface, kernels::Bounds<T>{});
  if (!h.hit) return s;
  s.primary_hit = true;
  const geom::Vec3<T> p_param = c.primary.origin + h.t * c.primary.direction;
  const auto hp = Surface::hit_point(c, h, p_param);
  s.err = hp.err;
  s.param = spawn_point(c, p_param, hp.param_normal);
  s.boxed = spawn_point(c, hp.p, hp.normal);
  return s;
}

// The outcome from what the defended ray reported and the exact contact from its point.
template <class Surface, fp::Scalar T>
Outcome classify(const Case<Surface, T>& c, const SpawnResult<T>& r, int contact) {
  if (r.self_hit && !(r.hit_near && r.t_near < r.t_surface)) return Outcome::self_hit;
  if (contact == 1) return r.hit_near ? Outcome::correct_hit : Outcome::lost_contact;
  if (contact == 0) return Outcome::boundary;
  // No S2: a closed surface's far side is the genuine hit of a transmitted ray.
  if (Surface::far_side_genuine && c.spawn == SpawnKind::transmit)
    return r.hit_surface ? Outcome::correct_hit : Outcome::lost_contact;
  return Outcome::correct_miss;
}

template <class Surface, fp::Scalar T>
SpawnResult<T> defend(const Case<Surface, T>& c, const Spawn<T>& s, std::string_view variant,
                      const policy::Policy& p) {
  SpawnResult<T> r;
  const SpawnPoint<T>& from = s.under(p);
  const auto bounds = policy::bounds_for<T>(p, [&] { return Surface::magnitude(c, s.param.p); });
  r.t_min = bounds.t_min;
  r.t_max = from.t_max;
  r.ray = {policy::spawn_origin(p, from.p, s.err, from.normal), from.direction};
  const auto h1 = trace<Surface>(variant, r.ray, c.surface, bounds);
  r.hit_surface = h1.hit && h1.t < r.t_max;
  r.t_surface = h1.t;
  r.self_hit = r.hit_surface && Surface::self_hit(c, r.ray, h1.t);
  // Every hit the kernel reports, for the t_min contract (tmin_respected).
  const auto count_t_min = [&](bool hit, T t) {
    if (!hit || std::isnan(t)) return;
    ++r.t_min_checked;
    r.t_min_violated += breaks_t_min(t, r.t_min);
  };
  count_t_min(h1.hit, h1.t);
  if (c.nearby != NearbyKind::none) {
    const auto h2 = trace<Surface>(variant, r.ray, c.near_surface, bounds);
    if (h2.hit && h2.t < r.t_max) r.hit_near = Surface::genuine_near(c, r.ray, h2.t);
    r.t_near = h2.t;
    count_t_min(h2.hit, h2.t);
  }
  r.origin_side = Surface::origin_side(c, r.ray.origin, r.ray.direction);
  r.outcome = classify(c, r, from.contact);
  return r;
}

template <class Surface, fp::Scalar T>
nlohmann::json case_to_json(const Case<Surface, T>& c, const CaseOrigin& origin) {
  auto j = case_json_header<T>(Surface::name, origin);
  j["class"] = "secondary";
  j[Surface::primitive_key] = Surface::primitive_json(c.surface);
  j["ray"] = ray_json(c.primary);
  j["spawn"] = to_string(c.spawn);
  if (c.spawn == SpawnKind::shadow) j["light"] = vec_json(c.light);
  j["nearby"] = to_string(c.nearby);
  if (c.nearby != NearbyKind::none) j[Surface::near_key] = Surface::primitive_json(c.near_surface);
  j["scale_log2"] = c.scale_log2;
  j["distance_log2"] = c.distance_log2;
  j["delta_log2"] = c.delta_log2;
  return j;
}

// A secondary case file's string field, or a CaseFormatError naming it.
inline std::string string_field(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_string())
    throw CaseFormatError(std::string("a secondary case needs \"") + key + "\" (a string)");
  return j[key].get<std::string>();
}

// A power-of-two exponent of a secondary case file (scale, distance, delta): a whole
// number of at most 200 in magnitude (every stratum is within 2^+-30; 2^+-200 keeps the
// arithmetic on it far from overflow), or a CaseFormatError naming it.
inline int exponent_field(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number_integer())
    throw CaseFormatError(std::string("a secondary case needs \"") + key + "\" (a whole number)");
  const auto v = j[key].get<std::int64_t>();
  if (j[key].is_number_unsigned() && j[key].get<std::uint64_t>() > 200)
    throw CaseFormatError(std::string("\"") + key + "\" must be from -200 to 200");
  if (v < -200 || v > 200)
    throw CaseFormatError(std::string("\"") + key + "\" must be from -200 to 200");
  return static_cast<int>(v);
}

template <class Surface, fp::Scalar T>
Case<Surface, T> case_from(const nlohmann::json& j) {
  Case<Surface, T> c;
  c.surface = Surface::template primitive_from<T>(j, Surface::primitive_key);
  c.primary = ray_from<T>(j);
  // Every field the case runs on is named: nothing defaults.
  c.spawn = spawn_from_name(string_field(j, "spawn"));
  if (c.spawn == SpawnKind::shadow) {
    if (!j.contains("light")) throw CaseFormatError("a shadow case needs \"light\"");
    c.light = vec_from<T>(j["light"], "light");
  }
  c.nearby = nearby_from_name(string_field(j, "nearby"), Surface::nearby_kinds);
  if (c.nearby != NearbyKind::none)
    c.near_surface = Surface::template primitive_from<T>(j, Surface::near_key);
  c.scale_log2 = exponent_field(j, "scale_log2");
  c.distance_log2 = exponent_field(j, "distance_log2");
  c.delta_log2 = exponent_field(j, "delta_log2");
  bool finite = geom::all_finite(c.primary.origin) && geom::all_finite(c.primary.direction) &&
                geom::all_finite(c.light);
  for (const auto& prim : {c.surface, c.near_surface})
    for (const auto& v : Surface::points(prim)) finite = finite && geom::all_finite(v);
  if (!finite)
    throw CaseFormatError("secondary cases need finite coordinates (the exact checks read them)");
  Surface::check_extent(c);
  return c;
}

// A tally of one kernel under one policy point.
template <fp::Scalar T>
Tally secondary_tally(const std::string& kernel, const policy::Policy& p) {
  Tally tally;
  tally.kernel = kernel;
  tally.scalar = fp::scalar_name<T>;
  tally.cls = "secondary";
  tally.policy = std::string(policy::name(p.kind));
  tally.param = p.param;
  tally.worst_limit = 1;
  return tally;
}

// What a worst case records: the whole case in hexadecimal, the defended ray, both
// answers, the exact facts and how to replay it.
template <class Surface, fp::Scalar T>
nlohmann::json worst_json(std::uint64_t seed, std::uint64_t index, const std::string& kernel,
                          const policy::Policy& p, const Case<Surface, T>& c, const Spawn<T>& s,
                          const SpawnResult<T>& res, int bucket) {
  return nlohmann::json{{"outcome", to_string(res.outcome)},
                        {"kernel", kernel},
                        {"policy", policy::label(p)},
                        {"input", case_to_json(c, {seed, "secondary", index})},
                        {"secondary_ray", ray_json(res.ray)},
                        {"t_min", hex(res.t_min)},
                        {"hit_surface", res.hit_surface},
                        {"t_surface", hex(res.t_surface)},
                        {"hit_near", res.hit_near},
                        {"exact",
                         {{"margin_bucket", bucket_key(bucket)},
                          {"origin_side", res.origin_side},
                          {"contact", s.under(p).contact}}},
                        {"replay", replay_command(Surface::name, {seed, "secondary", index},
                                                  fp::scalar_name<T>, plugin_of<Surface>(kernel))}};
}

// One case under one policy point into the tally.
template <class Surface, fp::Scalar T>
void count_case(Tally& tally, std::uint64_t seed, std::uint64_t index, const std::string& kernel,
                const policy::Policy& p, const Case<Surface, T>& c, const Spawn<T>& s) {
  if (!s.primary_hit) {
    ++tally.counters[std::string(Surface::counters.primary_missed)];
    return;
  }
  const auto res = defend(c, s, kernel, p);
  const int bucket = c.nearby == NearbyKind::none ? no_margin_bucket : c.delta_log2;
  tally.add(res.outcome, bucket, 0, secondary_stratum(index));
  if (res.origin_side <= 0) ++tally.counters[std::string(Surface::counters.origin_not_past)];
  if (policy::sets_t_min(p.kind))
    tally.count_claim(policy::claims::tmin_respected.name, res.t_min_checked, res.t_min_violated);
  if (p.kind == policy::Kind::offset_error_bound || p.kind == policy::Kind::wrong_offset_side) {
    ++tally.counters[std::string(Surface::counters.bound_checked)];
    Surface::count_error_box(tally, c, s);
  }
  if (res.outcome != Outcome::self_hit && res.outcome != Outcome::lost_contact) return;
  tally.offer(2, 0, index, [&] { return worst_json(seed, index, kernel, p, c, s, res, bucket); });
}

template <class Surface, fp::Scalar T>
UnitResult run_scalar(std::uint64_t seed, std::uint64_t begin, std::uint64_t end,
                      const std::vector<std::string>& names,
                      const std::vector<policy::Policy>& points) {
  using Clock = std::chrono::steady_clock;
  const auto since = [](Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  UnitResult r;
  const std::size_t n = end - begin;
  r.oracle.family = Surface::name;
  r.oracle.scalar = fp::scalar_name<T>;
  r.oracle.cls = "secondary";
  r.oracle.staged = false;  // its exact checks are no one verdict's stages
  std::vector<Case<Surface, T>> cases(n);
  for (std::size_t i = 0; i < n; ++i) cases[i] = generate<Surface, T>(seed, begin + i);
  for (const auto& name : names) {
    // Spawning includes the exact contact checks: timed as the oracle's.
    std::vector<Spawn<T>> spawns(n);
    // A case on which the kernel failed (verify/progress.hpp) goes into the crashes of the
    // first point's tally when spawning, else of the point's.
    std::map<std::size_t, std::string> failed;
    const double cpu0 = thread_cpu_seconds();
    for (std::size_t i = 0; i < n; ++i) {
      progress::at_case(begin + i);
      try {
        spawns[i] = spawn(cases[i], name);
      } catch (const progress::KernelFailure& e) {
        failed[i] = e.what();
      }
    }
    const auto crash = [&](std::size_t i, const std::string& failure) {
      return crash_json(Surface::name, {seed, "secondary", begin + i}, fp::scalar_name<T>,
                        plugin_of<Surface>(name), failure);
    };
    bool first = true;
    r.oracle.seconds += thread_cpu_seconds() - cpu0;
    r.oracle.cases += n;
    for (const auto& p : points) {
      if (!runs_under<Surface>(name, p)) continue;
      Tally tally = secondary_tally<T>(name, p);
      if (first)
        for (const auto& [i, failure] : failed) tally.crash(begin + i, crash(i, failure));
      first = false;
      const auto k0 = Clock::now();
      for (std::size_t i = 0; i < n; ++i) {
        if (!failed.empty() && failed.count(i)) continue;
        progress::at_case(begin + i);
        try {
          count_case(tally, seed, begin + i, name, p, cases[i], spawns[i]);
        } catch (const progress::KernelFailure& e) {
          tally.crash(begin + i, crash(i, e.what()));
        }
      }
      r.kernel_seconds.push_back(since(k0));
      r.tallies.push_back(std::move(tally));
    }
  }
  return r;
}

template <class Surface, fp::Scalar T>
void replay_case(const Case<Surface, T>& c, const CaseOrigin& origin, std::ostream& out) {
  out << case_to_json(c, origin).dump() << "\n";  // the case run, and where it came from
  out << "spawn " << to_string(c.spawn) << ", nearby " << to_string(c.nearby) << ", scale 2^"
      << c.scale_log2 << ", distance 2^" << c.distance_log2 << " sizes";
  if (c.nearby != NearbyKind::none) out << ", delta 2^" << c.delta_log2 << " sizes";
  out << "\n";
  for_each_spawning<Surface, T>([&](const auto& v) {
    const auto s = spawn(c, v.name);
    out << v.name << ": ";
    if (!s.primary_hit) {
      out << "the primary ray misses; nothing is spawned\n";
      return;
    }
    out << "hit point " << vec_json(s.param.p).dump() << " (o + t d), "
        << vec_json(s.boxed.p).dump() << " (" << Surface::boxed_label << ", error "
        << vec_json(s.err).dump() << ")\n";
    for (const auto kind : policy::secondary_kinds)
      for (const auto& p : policy::sweep(std::span(&kind, 1), std::is_same_v<T, float>)) {
        if (!runs_under<Surface>(v.name, p)) continue;
        const auto r = defend(c, s, v.name, p);
        out << "  " << policy::label(p) << ": " << to_string(r.outcome) << " (origin "
            << vec_json(r.ray.origin).dump() << ", exact side " << r.origin_side << ")\n";
      }
  });
}

template <class Surface>
UnitResult run_unit(std::uint64_t seed, const std::string& scalar, std::uint64_t begin,
                    std::uint64_t end, const std::vector<std::string>& variant_names,
                    const std::vector<policy::Policy>& points) {
  return scalar == "float" ? run_scalar<Surface, float>(seed, begin, end, variant_names, points)
                           : run_scalar<Surface, double>(seed, begin, end, variant_names, points);
}

template <class Surface>
nlohmann::json case_json(std::uint64_t seed, std::uint64_t index, const std::string& scalar) {
  const CaseOrigin o{seed, "secondary", index};
  return scalar == "float" ? case_to_json(generate<Surface, float>(seed, index), o)
                           : case_to_json(generate<Surface, double>(seed, index), o);
}

template <class Surface>
bool is_case(const nlohmann::json& case_file) {
  return case_file.is_object() && case_file.contains(Surface::case_marker);
}

template <class Surface>
void replay(const nlohmann::json& case_file, std::ostream& out) {
  const CaseHeader h = case_header(case_file);
  if (h.scalar == "float")
    replay_case(case_from<Surface, float>(case_file), h.origin, out);
  else
    replay_case(case_from<Surface, double>(case_file), h.origin, out);
}

template <class Surface, fp::Scalar T>
Case<Surface, T> generate(std::uint64_t seed, std::uint64_t index) {
  return Surface::template generate<T>(seed, index);
}

// Everything secondary.hpp declares, for one surface.
#define RAYROBUST_SECONDARY_INSTANTIATE_SCALAR(S, T)                                         \
  template Case<S, T> generate<S, T>(std::uint64_t, std::uint64_t);                          \
  template Spawn<T> spawn<S, T>(const Case<S, T>&, std::string_view);                        \
  template SpawnResult<T> defend<S, T>(const Case<S, T>&, const Spawn<T>&, std::string_view, \
                                       const policy::Policy&);                               \
  template nlohmann::json case_to_json<S, T>(const Case<S, T>&, const CaseOrigin&);
#define RAYROBUST_SECONDARY_INSTANTIATE(S)                                                         \
  RAYROBUST_SECONDARY_INSTANTIATE_SCALAR(S, float)                                                 \
  RAYROBUST_SECONDARY_INSTANTIATE_SCALAR(S, double)                                                \
  template UnitResult run_unit<S>(std::uint64_t, const std::string&, std::uint64_t, std::uint64_t, \
                                  const std::vector<std::string>&,                                 \
                                  const std::vector<policy::Policy>&);                             \
  template nlohmann::json case_json<S>(std::uint64_t, std::uint64_t, const std::string&);          \
  template bool is_case<S>(const nlohmann::json&);                                                 \
  template void replay<S>(const nlohmann::json&, std::ostream&);

}  // namespace rayrobust::verify::secondary
