#include "rayrobust/verify/secondary/sphere.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "oracle/secondary_oracle.hpp"
#include "oracle/sphere_oracle.hpp"
#include "rayrobust/verify/secondary/driver.hpp"

namespace rayrobust::verify::secondary {
namespace {

using geom::Vec3;
using V = Vec3<double>;

template <class T>
Vec3<T> abs3(const Vec3<T>& v) {
  return {std::abs(v.x), std::abs(v.y), std::abs(v.z)};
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

template <class T>
Case<SphereSurface, T> SphereSurface::generate(std::uint64_t seed, std::uint64_t index) {
  CounterRng rng(seed, "sphere", "secondary", index);
  const Placement pl = place(rng, index);
  auto c = placed_case<SphereSurface, T>(pl);
  const double s = pl.scale;
  c.surface = {geom::convert<T>(pl.centre), static_cast<T>(s * rng.uniform(0.5, 1.0))};
  // The geometry from here on is built on the sphere as rounded, but for H's centre as the
  // campaign has always built it: the code before the one driver meant the rounded centre
  // (convert<double>(c.surface.centre)), yet GCC 12.2 at -O2 (SLP-vectorised) dropped the
  // float round trip of x and y and kept only z's, so the float cases were built on the
  // drawn x and y. Building on the rounded centre would renumber them; the double cases
  // are the same either way.
  const V centre{pl.centre.x, pl.centre.y, double(c.surface.centre.z)};
  const double r = double(c.surface.radius);
  c.nearby = !pl.with_nearby                  ? NearbyKind::none
             : c.spawn == SpawnKind::transmit ? NearbyKind::shell
                                              : NearbyKind::enclosing;
  // The aimed point H = c + r n, approached from the outside within 72 degrees of the
  // normal; within 25 degrees when the ray must go on to meet the inner shell: its chord
  // then passes within 0.44 r of the centre, inside the shell (r - delta >= r / 2).
  const V n = sample::unit_vector(rng);
  const V h = centre + r * n;
  const V w = sample::hemisphere(rng, n, c.nearby == NearbyKind::shell ? 0.9 : 0.3, 1024);
  c.primary = {geom::convert<T>(h + (s * rng.uniform(1, 4)) * w), geom::convert<T>(-1.0 * w)};
  if (c.nearby != NearbyKind::none)
    c.near_surface = {c.surface.centre,
                      static_cast<T>(c.nearby == NearbyKind::shell ? r - pl.delta : r + pl.delta)};
  // A light above H's horizon: k v from H, k >= 2 s, v . n >= 0.3, so |light - c|^2 >=
  // r^2 + k^2: outside the enclosing shell (r + delta <= 1.25 s), and the segment from H
  // to it meets the sphere only at H.
  if (c.spawn == SpawnKind::shadow)
    c.light = geom::convert<T>(h + (s * rng.uniform(2, 8)) * sample::hemisphere(rng, n, 0.3, 1024));
  return c;
}

template <class T>
HitPoint<T> SphereSurface::hit_point(const Case<SphereSurface, T>& c, const kernels::SphereHit<T>&,
                                     const Vec3<T>& p_param) {
  const auto rp = reproject(c.surface, p_param);
  return {rp.p, rp.err, (T(1) / c.surface.radius) * rp.p_local, unit(p_param - c.surface.centre)};
}

// The case's magnitude: the sphere's extent and the hit point.
template <class T>
T SphereSurface::magnitude(const Case<SphereSurface, T>& c, const Vec3<T>& p_param) {
  T m = 0;
  for (const T x : {c.surface.centre.x, c.surface.centre.y, c.surface.centre.z})
    m = std::max(m, std::abs(x) + c.surface.radius);
  return std::max({m, std::abs(p_param.x), std::abs(p_param.y), std::abs(p_param.z)});
}

// Exact: does the ray from `origin` along `dir` meet S2 at its genuine root (before
// t_max)? 1 yes, 0 no.
template <class T>
int SphereSurface::contact(const Case<SphereSurface, T>& c, const Vec3<T>& origin,
                           const Vec3<T>& dir, T t_max) {
  const auto v = judge(geom::Ray<T>{origin, dir}, c.near_surface);
  if (v.decision != oracle::Decision::hit || v.root != genuine_root(c.nearby)) return 0;
  return verdict_t<T>(v) < t_max ? 1 : 0;  // the generator keeps the light far outside S2
}

template <class T>
bool SphereSurface::self_hit(const Case<SphereSurface, T>& c, const geom::Ray<T>& ray, T t) {
  if (c.spawn != SpawnKind::transmit) return true;  // a convex surface left from outside
  // Which root the kernel took: the exact near (spawn) root, or the far one.
  const auto v = judge(ray, c.surface);
  T near_root = std::numeric_limits<T>::quiet_NaN(), far_root = near_root;
  if (v.decision == oracle::Decision::hit) {
    near_root = v.root == 1 ? verdict_t<T>(v) : other_t<T>(v);
    far_root = v.root == 1 ? other_t<T>(v) : verdict_t<T>(v);
  } else if (v.boundary == oracle::BoundaryKind::origin) {
    near_root = 0;  // the origin on the surface: t = 0 and the other root 2X
    far_root = other_t<T>(v);
  }
  return !std::isnan(double(near_root)) && nearer(t, near_root, far_root);
}

// Only S2's genuine root is contact: an origin moved past the inner shell reports its
// far side, one moved past the enclosing shell nothing (or a wrong root).
template <class T>
bool SphereSurface::genuine_near(const Case<SphereSurface, T>& c, const geom::Ray<T>& ray, T t) {
  const auto v = judge(ray, c.near_surface);
  return v.decision == oracle::Decision::hit && v.root == genuine_root(c.nearby) &&
         nearer(t, verdict_t<T>(v), other_t<T>(v));
}

// The side the ray leaves for: out for reflection and shadow rays, in for transmission.
template <class T>
int SphereSurface::origin_side(const Case<SphereSurface, T>& c, const Vec3<T>& origin,
                               const Vec3<T>&) {
  const int leave = c.spawn == SpawnKind::transmit ? -1 : 1;
  return leave *
         oracle::sphere_side(geom::convert<double>(c.surface), geom::convert<double>(origin));
}

template <class T>
void SphereSurface::count_error_box(Tally& tally, const Case<SphereSurface, T>& c,
                                    const Spawn<T>& s) {
  tally.counters[std::string(counters.bound_misses_surface)] += !oracle::error_box_meets_sphere(
      geom::convert<double>(c.surface), geom::convert<double>(s.boxed.p),
      geom::convert<double>(s.err));
}

template <class T>
nlohmann::json SphereSurface::primitive_json(const geom::Sphere<T>& s) {
  return {{"centre", vec_json(s.centre)}, {"radius", hex(s.radius)}};
}

template <class T>
geom::Sphere<T> SphereSurface::primitive_from(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_object())
    throw CaseFormatError(std::string("missing object \"") + key + "\"");
  const auto& s = j[key];
  return {vec_from<T>(s.value("centre", nlohmann::json()), std::string(key) + ".centre"),
          scalar_from<T>(s.value("radius", nlohmann::json()), std::string(key) + ".radius")};
}

template <class T>
void SphereSurface::check_extent(const Case<SphereSurface, T>& c) {
  if (!std::isfinite(c.surface.radius) || !std::isfinite(c.near_surface.radius))
    throw CaseFormatError("secondary cases need finite radii");
}

template ReprojectedPoint<float> reproject<float>(const geom::Sphere<float>&, const Vec3<float>&);
template ReprojectedPoint<double> reproject<double>(const geom::Sphere<double>&,
                                                    const Vec3<double>&);
RAYROBUST_SECONDARY_INSTANTIATE(SphereSurface)

}  // namespace rayrobust::verify::secondary
