#include "rayrobust/verify/secondary/triangle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "oracle/secondary_oracle.hpp"
#include "oracle/triangle_oracle.hpp"
#include "rayrobust/policy/offset.hpp"
#include "rayrobust/verify/secondary/driver.hpp"

namespace rayrobust::verify::secondary {
namespace {

using geom::Vec3;
using V = Vec3<double>;

V normalized(const V& v) { return (1.0 / std::sqrt(dot(v, v))) * v; }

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
geom::Triangle<T> rounded(const std::array<V, 3>& v) {
  return geom::convert<T>(geom::Triangle<double>{v[0], v[1], v[2]});
}

// The triangle's draws after the placement: the frame, the well-shaped triangle around
// the centre, the aimed point H, the primary ray, S2, the light.
struct Layout {
  std::array<V, 3> frame;  // u1, u2 in the plane, n its normal
  std::array<V, 3> vertices;
  V h, edge_point, edge_dir, inward;  // the last three: corners only
};

// The primary ray hits H from the +n side; for corners H is delta from the edge v0 v1,
// approached from the inner side of the edge.
template <class T>
void aim(CounterRng& rng, const Placement& pl, Case<TriangleSurface, T>& c, Layout& l) {
  const auto& tv = l.vertices;
  const V n = l.frame[2];
  if (c.nearby == NearbyKind::corner) {
    l.edge_dir = normalized(tv[1] - tv[0]);
    const double along = rng.uniform(0.3, 0.7);
    l.edge_point = tv[0] + along * (tv[1] - tv[0]);
    l.inward = normalized(cross(n, l.edge_dir));
    if (dot(l.inward, tv[2] - tv[0]) < 0) l.inward = -1.0 * l.inward;
    l.h = l.edge_point + pl.delta * l.inward;
  } else {
    double b[3];
    for (double& x : b) x = rng.uniform(0.2, 1.0);
    const double sum = b[0] + b[1] + b[2];
    l.h = (b[0] / sum) * tv[0] + (b[1] / sum) * tv[1] + (b[2] / sum) * tv[2];
  }
  V w = sample::hemisphere(rng, n, 0.3, 256);
  if (c.nearby == NearbyKind::corner && dot(w, l.inward) < 0)
    w = w - (2 * dot(w, l.inward)) * l.inward;
  const V origin = l.h + (pl.scale * rng.uniform(1, 4)) * w;
  c.primary = {geom::convert<T>(origin), geom::convert<T>(-1.0 * w)};
}

template <class T>
void nearby_and_light(CounterRng& rng, const Placement& pl, Case<TriangleSurface, T>& c,
                      const Layout& l) {
  const auto& [u1, u2, n] = l.frame;
  const double s = pl.scale;
  switch (c.nearby) {
    case NearbyKind::parallel:
      c.near_surface = rounded<T>(big_triangle(l.h + pl.delta * n, u1, u2, s));
      break;
    case NearbyKind::shell:
      c.near_surface = rounded<T>(big_triangle(l.h - pl.delta * n, u1, u2, s));
      break;
    case NearbyKind::corner: {
      // A wall through the edge's line, tilted outward by up to 30 degrees.
      const double tilt = rng.uniform(0, std::numbers::pi / 6);
      const V up = std::cos(tilt) * n - std::sin(tilt) * l.inward;
      c.near_surface = rounded<T>(big_triangle(l.edge_point, l.edge_dir, up, s));
      break;
    }
    case NearbyKind::none:
    case NearbyKind::enclosing: break;  // not a triangle's
  }
  if (c.spawn == SpawnKind::shadow) {
    const V light =
        c.nearby == NearbyKind::corner
            ? l.edge_point - (s * rng.uniform(1, 3)) * l.inward + (s * rng.uniform(0.25, 0.5)) * n
            : l.h + (s * rng.uniform(2, 8)) * sample::hemisphere(rng, n, 0.3, 256);
    c.light = geom::convert<T>(light);
  }
}

}  // namespace

template <class T>
Case<TriangleSurface, T> TriangleSurface::generate(std::uint64_t seed, std::uint64_t index) {
  CounterRng rng(seed, "triangle", "secondary", index);
  const Placement pl = place(rng, index);
  auto c = placed_case<TriangleSurface, T>(pl);
  Layout l;
  l.frame = sample::random_frame(rng);
  const auto& [u1, u2, n] = l.frame;
  // A well-shaped triangle around the centre.
  const double phase = rng.uniform(0, 2 * std::numbers::pi);
  for (int k = 0; k < 3; ++k) {
    const double phi = phase + 2 * std::numbers::pi * k / 3 + rng.uniform(-0.3, 0.3);
    l.vertices[k] =
        pl.centre + (pl.scale * rng.uniform(0.6, 1.0)) * (std::cos(phi) * u1 + std::sin(phi) * u2);
  }
  c.surface = rounded<T>(l.vertices);
  c.nearby = !pl.with_nearby                 ? NearbyKind::none
             : c.spawn == SpawnKind::reflect ? NearbyKind::parallel
             : c.spawn == SpawnKind::shadow  ? NearbyKind::corner
                                             : NearbyKind::shell;
  aim(rng, pl, c, l);
  nearby_and_light(rng, pl, c, l);
  return c;
}

template <class T>
HitPoint<T> TriangleSurface::hit_point(const Case<TriangleSurface, T>& c,
                                       const kernels::TriangleHit<T>& h, const Vec3<T>&) {
  const auto& [v0, v1, v2] = c.surface;
  const auto bp = policy::barycentric_point(v0, v1, v2, h.b0, h.b1, h.b2);
  const Vec3<T> n = unit(cross(v1 - v0, v2 - v0));
  return {bp.p, bp.err, n, n};
}

// The case's magnitude: the largest coordinate of the vertices and the hit point.
template <class T>
T TriangleSurface::magnitude(const Case<TriangleSurface, T>& c, const Vec3<T>& p_param) {
  T m = 0;
  for (const auto& v : {c.surface.v0, c.surface.v1, c.surface.v2, p_param})
    m = std::max({m, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  return m;
}

// Exact: does the ray from `origin` along `dir` meet S2 before t_max? 1 yes, 0 no.
template <class T>
int TriangleSurface::contact(const Case<TriangleSurface, T>& c, const Vec3<T>& origin,
                             const Vec3<T>& dir, T t_max) {
  oracle::Request req;
  req.t_double = std::is_same_v<T, double>;
  req.t_float = !req.t_double;
  const auto v = oracle::judge_triangle(geom::convert<double>(geom::Ray<T>{origin, dir}),
                                        geom::convert<double>(c.near_surface), req);
  if (v.decision != oracle::Decision::hit) return 0;
  return verdict_t<T>(v) < t_max ? 1 : 0;  // the generator keeps S2 far from the light
}

// The side the ray leaves for, exactly: the sign of n . dir with n the exact normal
// (v1 - v0) x (v2 - v0); the generator keeps dir at 17 degrees or more from the plane,
// so the double dot product has the right sign.
template <class T>
int TriangleSurface::origin_side(const Case<TriangleSurface, T>& c, const Vec3<T>& origin,
                                 const Vec3<T>& dir) {
  const auto& [v0, v1, v2] = c.surface;
  const auto nd = geom::convert<double>(cross(v1 - v0, v2 - v0));
  const int leave = dot(nd, geom::convert<double>(dir)) > 0 ? 1 : -1;
  return leave *
         oracle::plane_side(geom::convert<double>(c.surface), geom::convert<double>(origin));
}

template <class T>
void TriangleSurface::count_error_box(Tally& tally, const Case<TriangleSurface, T>& c,
                                      const Spawn<T>& s) {
  const auto box =
      oracle::check_error_box(geom::convert<double>(c.primary), geom::convert<double>(c.surface),
                              geom::convert<double>(s.boxed.p), geom::convert<double>(s.err));
  tally.counters[std::string(counters.bound_contains_exact_hit)] +=
      box.plane_hit && box.contains_hit;
  tally.counters[std::string(counters.bound_misses_surface)] += !box.meets_plane;
}

template <class T>
nlohmann::json TriangleSurface::primitive_json(const geom::Triangle<T>& t) {
  return {vec_json(t.v0), vec_json(t.v1), vec_json(t.v2)};
}

template <class T>
geom::Triangle<T> TriangleSurface::primitive_from(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3)
    throw CaseFormatError(std::string("\"") + key + "\" must have 3 vertices");
  return {vec_from<T>(j[key][0], std::string(key) + "[0]"),
          vec_from<T>(j[key][1], std::string(key) + "[1]"),
          vec_from<T>(j[key][2], std::string(key) + "[2]")};
}

RAYROBUST_SECONDARY_INSTANTIATE(TriangleSurface)

}  // namespace rayrobust::verify::secondary
