#include "rayrobust/verify/ulp_maps.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

#include "rayrobust/kernels/bezier.hpp"
#include "rayrobust/kernels/extra_variants.hpp"
#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/policy/offset.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/families/bezier.hpp"
#include "rayrobust/verify/families/sphere.hpp"
#include "rayrobust/verify/families/triangle.hpp"
#include "rayrobust/verify/family.hpp"
#include "rayrobust/verify/isolation.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/parallel.hpp"

namespace rayrobust::verify {

namespace {

using geom::Vec3;
using Wide = long double;  // 64-bit significand on x86: aims are rounded once, to T

// The configurations, as double constants rounded to the scalar mapped. They sit about
// ten sizes from the coordinate origin: a kernel's rounding errors scale with its
// coordinates, one direction step with the case's own size, so a failure band several
// cells wide appears in float (at the origin it would be a cell or two).
// Non-dyadic vertices, about 1.5 across, seen from about 5 away; from there the
// corner at v2 spans about 73 degrees of the (ULP-scaled) grid.
constexpr Vec3<double> triangle_v0{10.1, -6.3, 12.7};
constexpr Vec3<double> triangle_v1{11.3, -6.9, 12.9};
constexpr Vec3<double> triangle_v2{10.6, -5.2, 13.6};
constexpr Vec3<double> triangle_origin{7.7, -9.3, 11.9};
// triangle_edge aims at this fraction of the way from v0 to v1.
constexpr Wide edge_fraction = 0.4L;
// A sphere of radius 1.3 seen from about 13 radii.
constexpr Vec3<double> sphere_centre{10.7, -3.3, 7.9};
constexpr double sphere_radius = 1.3;
constexpr Vec3<double> sphere_origin{-2.1, 5.9, 1.7};
// The plane of tangency points is fixed by the origin, centre and this vector.
constexpr Vec3<double> sphere_tangent_side{0.3, 1.0, 0.2};

template <class U, class T>
Vec3<U> to(const Vec3<T>& v) {
  return geom::convert<U>(v);
}

Wide length(const Vec3<Wide>& v) { return std::sqrt(geom::dot(v, v)); }

template <fp::Scalar T>
Vec3<T> round_to(const Vec3<Wide>& v) {
  return {static_cast<T>(v.x), static_cast<T>(v.y), static_cast<T>(v.z)};
}

template <fp::Scalar T>
TriangleCase<T> triangle_base(std::string_view map) {
  TriangleCase<T> c;
  c.triangles[0] = {to<T>(triangle_v0), to<T>(triangle_v1), to<T>(triangle_v2)};
  c.ray.origin = to<T>(triangle_origin);
  const auto& t = c.triangles[0];
  // The aim point from the rounded vertices, so it is on the edge (or is the vertex) of
  // the triangle actually judged; the direction is rounded once.
  const Vec3<Wide> aim = map == "triangle_edge"
                             ? to<Wide>(t.v0) + edge_fraction * (to<Wide>(t.v1) - to<Wide>(t.v0))
                             : to<Wide>(t.v2);
  c.ray.direction = round_to<T>(aim - to<Wide>(c.ray.origin));
  return c;
}

template <fp::Scalar T>
SphereCase<T> sphere_base(std::string_view) {
  SphereCase<T> c;
  c.sphere = {to<T>(sphere_centre), static_cast<T>(sphere_radius)};
  c.ray.origin = to<T>(sphere_origin);
  // The unit tangent direction cos(a) f/|f| + sin(a) w, sin(a) = r/|f|, with w the unit
  // vector perpendicular to f = centre - origin in the plane of f and the side vector.
  const Vec3<Wide> f = to<Wide>(c.sphere.centre) - to<Wide>(c.ray.origin);
  const Wide l = length(f), r = c.sphere.radius;
  const Vec3<Wide> side = to<Wide>(sphere_tangent_side);
  Vec3<Wide> w = side - (geom::dot(side, f) / (l * l)) * f;
  w = (1 / length(w)) * w;
  const Wide sin_a = r / l, cos_a = std::sqrt(1 - sin_a * sin_a);
  c.ray.direction = round_to<T>((cos_a / l) * f + sin_a * w);
  return c;
}

// A Bezier patch, the dome of tests/kernels/bezier_test.cpp (control points 0.5 apart, the
// four inner ones raised by 1) with its corner about ten sizes from the origin, and the ray
// tangent to it at q(0.4, 0.55), along qu + 0.3 qv (both in long double), from 5 back: a
// silhouette, the ray over the dome's shoulder. Stepped, the ray dips into the dome (two
// crossings, close together) or passes over it.
constexpr Vec3<double> bezier_corner{10.1, -6.3, 12.7};
constexpr Wide bezier_u = 0.4L, bezier_v = 0.55L, bezier_along_v = 0.3L, bezier_back = 5;

template <fp::Scalar T>
BezierCase<T> bezier_base(std::string_view) {
  BezierCase<T> c;
  geom::BezierPatch<Wide> wide;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const bool inner = (i == 1 || i == 2) && (j == 1 || j == 2);
      const Vec3<T> p = to<T>(bezier_corner + Vec3<double>{0.5 * i, 0.5 * j, inner ? 1.0 : 0.0});
      c.surface.first.point(i, j) = p;
      wide.point(i, j) = to<Wide>(p);
    }
  const auto e = kernels::bezier_detail::evaluate(wide, bezier_u, bezier_v);
  Vec3<Wide> along = e.qu + bezier_along_v * e.qv;
  along = (1 / length(along)) * along;
  c.ray.direction = round_to<T>(along);
  c.ray.origin = round_to<T>(e.q - bezier_back * along);
  return c;
}

// The two components stepped: the other than the largest, in index order.
struct Axes {
  std::size_t i, j;
};

template <class T>
Axes axes_of(const Vec3<T>& d) {
  const std::size_t major = geom::max_dimension(d);
  return {major == 0 ? 1u : 0u, major == 2 ? 1u : 2u};
}

template <class T>
Vec3<T> stepped(Vec3<T> d, Axes a, int i, int j, int size) {
  d[a.i] = policy::step_ulps_fast(d[a.i], i - size / 2);
  d[a.j] = policy::step_ulps_fast(d[a.j], j - size / 2);
  return d;
}

char code_of(Outcome o) {
  const auto it = std::find(ulp_map_legend.begin(), ulp_map_legend.end(), o);
  if (it == ulp_map_legend.end())
    throw std::logic_error("ulp map: outcome " + std::string(to_string(o)) + " has no code");
  return static_cast<char>('0' + (it - ulp_map_legend.begin()));
}

constexpr const char* axis_name(std::size_t k) { return k == 0 ? "x" : (k == 1 ? "y" : "z"); }

// The exact answers of one (map, scalar)'s cells, kept for the process where the map's kind
// asks for it (MapKind::keep_truths: an oracle of milliseconds a cell). Each plugin kernel's
// maps are made in a child process forked after the built-in kernels' maps and after
// `warm_truths`, so every child reads the parent's truths instead of judging each cell again
// (what a child adds dies with it). Each cell is written by the one thread that computes its
// row; the vectors are made, single-threaded, before the rows run.
template <class Truth>
std::vector<std::optional<Truth>>* kept_truths(std::string_view map, bool is_float,
                                               std::size_t cells) {
  static std::mutex mutex;
  static std::map<std::pair<std::string, bool>, std::shared_ptr<void>> kept;
  const std::lock_guard lock(mutex);
  auto& slot = kept[{std::string(map), is_float}];
  if (!slot) slot = std::make_shared<std::vector<std::optional<Truth>>>(cells);
  return static_cast<std::vector<std::optional<Truth>>*>(slot.get());
}

// Row j of one map in one scalar, for every kernel: the cell judged once (or read from
// `truths`, where the map keeps them), each kernel classified against that truth.
template <class Spec, class Case, class V, class Truth>
void map_row(const Case& base, Axes axes, int size, const std::vector<const V*>& variants,
             const std::vector<UlpMap*>& out, std::vector<std::optional<Truth>>* truths, int j) {
  for (int i = 0; i < size; ++i) {
    Case c = base;
    c.ray.direction = stepped(base.ray.direction, axes, i, j, size);
    std::optional<Truth> made;
    std::optional<Truth>& slot =
        truths ? (*truths)[std::size_t(j) * std::size_t(size) + std::size_t(i)] : made;
    if (!slot) slot = Spec::judge(c, false);
    const Truth& truth = *slot;
    for (std::size_t k = 0; k < variants.size(); ++k)
      if (out[k])  // a plugin's kernel in the other scalar only has no map
        out[k]->codes[std::size_t(j) * std::size_t(size) + std::size_t(i)] =
            code_of(Spec::classify(truth, Spec::run(*variants[k], c)).outcome);
  }
}

// The family's variants among `kernels`, correct ones first.
template <class Spec>
auto selected(const std::vector<std::string>& kernels) {
  using V = std::remove_cvref_t<decltype(Spec::variants[0])>;
  std::vector<const V*> out;
  const auto take = [&](const V& v) {
    if (std::find(kernels.begin(), kernels.end(), v.name) != kernels.end()) out.push_back(&v);
  };
  for (const auto& v : Spec::variants) take(v);
  for (const auto& v : Spec::wrong_variants) take(v);
  for (const auto& v : kernels::extra_variants<V>())
    if (v.info().family() == Spec::name) take(v);
  return out;
}

// One (map, scalar): computes row j of every kernel's map; `rows` of them.
struct Job {
  std::function<void(int j)> row;
  int rows = 0;
};

// Fills in the maps' descriptions (maps[first + k * stride] for kernel k); the job fills
// in their codes.
template <class Spec, fp::Scalar T, class Case, class V>
Job make_job(std::string_view map, const Case& base, const std::vector<const V*>& variants,
             std::vector<UlpMap>& maps, std::size_t first, std::size_t stride, bool keep_truths) {
  const Axes axes = axes_of(base.ray.direction);
  const int size = ulp_map_size_of(map), centre = size / 2;
  using Truth = decltype(Spec::judge(base, false));
  std::vector<std::optional<Truth>>* truths =
      keep_truths
          ? kept_truths<Truth>(map, std::is_same_v<T, float>, std::size_t(size) * std::size_t(size))
          : nullptr;
  const CaseOrigin origin{0, "ulp_map." + std::string(map),
                          std::uint64_t(centre) * std::uint64_t(size) + std::uint64_t(centre)};
  const auto ulp = [&](std::size_t k) {
    const T d = base.ray.direction[k];
    return hex(std::abs(fp::next_up(d) - d));
  };
  std::vector<UlpMap*> out;
  for (std::size_t k = 0; k < variants.size(); ++k) {
    UlpMap& m = maps[first + k * stride];
    if (!variants[k]->template kernel<T>()) {  // left empty, and dropped
      out.push_back(nullptr);
      continue;
    }
    m.map = std::string(map);
    m.kernel = std::string(variants[k]->name);
    m.scalar = fp::scalar_name<T>;
    m.size = size;
    m.codes.assign(std::size_t(size) * std::size_t(size), '?');
    m.i_axis = axis_name(axes.i);
    m.j_axis = axis_name(axes.j);
    m.base_case = Spec::case_to_json(base, origin);
    const std::string c = std::to_string(centre);
    m.step = "cell (i, j): the ray direction's " + m.i_axis + " moved by i - " + c +
             " ULPs (one is " + ulp(axes.i) + " at the base) and its " + m.j_axis + " by j - " + c +
             " ULPs (" + ulp(axes.j) + "); the largest component fixed";
    out.push_back(&m);
  }
  return {[base, axes, size, variants, out, truths](int j) {
            map_row<Spec>(base, axes, size, variants, out, truths, j);
          },
          size};
}

// A map: its family and its base case (a function of the map's name and the scalar), its
// cells per side, a plugin kernel's time limit per cell (processor seconds) in a worker, and
// whether its cells' truths are kept for the plugins' children (kept_truths).
struct MapKind {
  std::string_view name;
  int size;
  double cell_limit;
  bool keep_truths;
  std::size_t (*count)(const std::vector<std::string>& kernels);
  Job (*make)(std::string_view map, bool is_float, const std::vector<std::string>& kernels,
              std::vector<UlpMap>& maps, std::size_t first, std::size_t stride, bool keep);
};

template <class Spec, auto& base_float, auto& base_double>
constexpr MapKind map_kind(std::string_view name, int size, double cell_limit,
                           bool keep_truths = false) {
  return {name,
          size,
          cell_limit,
          keep_truths,
          [](const std::vector<std::string>& kernels) { return selected<Spec>(kernels).size(); },
          [](std::string_view map, bool is_float, const std::vector<std::string>& kernels,
             std::vector<UlpMap>& maps, std::size_t first, std::size_t stride, bool keep) {
            const auto variants = selected<Spec>(kernels);
            return is_float ? make_job<Spec, float>(map, base_float(map), variants, maps, first,
                                                    stride, keep)
                            : make_job<Spec, double>(map, base_double(map), variants, maps, first,
                                                     stride, keep);
          }};
}

// In the order of ulp_map_names. A cell takes some microseconds, the patch's about a
// millisecond (its certified oracle at a silhouette; hence its smaller map): the limits are
// 100 us and 20 ms a cell.
constexpr MapKind map_kinds[] = {
    map_kind<TriangleSpec, triangle_base<float>, triangle_base<double>>("triangle_edge",
                                                                        ulp_map_size, 1e-4),
    map_kind<TriangleSpec, triangle_base<float>, triangle_base<double>>("triangle_vertex",
                                                                        ulp_map_size, 1e-4),
    map_kind<SphereSpec, sphere_base<float>, sphere_base<double>>("sphere_grazing", ulp_map_size,
                                                                  1e-4),
    map_kind<BezierSpec, bezier_base<float>, bezier_base<double>>("bezier_silhouette", 64, 2e-2,
                                                                  true),
};
static_assert(std::ranges::equal(map_kinds, ulp_map_names, {}, &MapKind::name),
              "map_kinds lists ulp_map_names, in order");

// Runs the jobs' rows on `threads` threads (0: one per core). Units are (job, row); each
// writes its own cells, so no merge is needed.
void run_jobs(const std::vector<Job>& jobs, unsigned threads) {
  std::vector<std::pair<std::size_t, int>> units;
  for (std::size_t k = 0; k < jobs.size(); ++k)
    for (int j = 0; j < jobs[k].rows; ++j) units.emplace_back(k, j);
  const unsigned n = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
  std::atomic<std::size_t> next{0};
  const auto worker = [&](unsigned) {
    for (std::size_t u; (u = next.fetch_add(1)) < units.size();)
      jobs[units[u].first].row(units[u].second);
  };
  run_on_threads(n, worker, [&] { next = units.size(); });
}

// The kept truths (kept_truths) of every map that one of `kernels` (the plugins') has, made
// here before their children fork; where the built-in kernels' maps made them, nothing is
// judged again.
void warm_truths(const std::vector<std::string>& kernels, const std::vector<std::string>& scalars,
                 unsigned threads) {
  std::vector<Job> jobs;
  std::vector<UlpMap> none;
  for (const auto& kind : map_kinds)
    if (kind.keep_truths && kind.count(kernels) > 0)
      for (const auto& s : scalars)
        jobs.push_back(kind.make(kind.name, s == "float", {}, none, 0, 1, true));
  run_jobs(jobs, threads);
}

std::vector<UlpMap> in_process(const std::vector<std::string>& kernels,
                               const std::vector<std::string>& scalars, unsigned threads) {
  std::vector<UlpMap> maps;
  std::vector<Job> jobs;
  // Maps in (map, kernel, scalar) order: map m's block, kernel k, scalar s at
  // block + k * scalars + s. Every map is allocated before any job is made, so the
  // jobs' pointers stay valid.
  std::size_t total = 0;
  for (const auto& kind : map_kinds) total += kind.count(kernels) * scalars.size();
  maps.resize(total);
  std::size_t block = 0;
  for (const auto& kind : map_kinds) {
    const std::size_t count = kind.count(kernels);
    if (count == 0) continue;
    for (std::size_t s = 0; s < scalars.size(); ++s)
      jobs.push_back(kind.make(kind.name, scalars[s] == "float", kernels, maps, block + s,
                               scalars.size(), kind.keep_truths));
    block += count * scalars.size();
  }

  run_jobs(jobs, threads);
  std::erase_if(maps, [](const UlpMap& m) { return m.codes.empty(); });
  return maps;
}

}  // namespace

int ulp_map_size_of(std::string_view map) {
  const auto it = std::ranges::find(map_kinds, map, &MapKind::name);
  return it == std::end(map_kinds) ? 0 : it->size;
}

// Built-in kernels here; each plugin's kernel in a child process (verify/isolation.hpp),
// whose maps join the others in (map, kernel, scalar) order.
std::vector<UlpMap> compute_ulp_maps(const std::vector<std::string>& kernels,
                                     const std::vector<std::string>& scalars, unsigned threads,
                                     std::vector<UlpMapFailure>* failures) {
  std::vector<std::string> builtin, from_plugin;
  for (const auto& k : kernels) {
    const auto* v = find_variant(k);
    (v && !v->plugin.empty() ? from_plugin : builtin).push_back(k);
  }
  std::vector<UlpMap> maps = in_process(builtin, scalars, threads);
  warm_truths(from_plugin, scalars, threads);
  for (const auto& k : from_plugin) {
    // A hang's limit: 10 s of processor time and each map's limit per cell.
    std::size_t count = 0;
    double limit = 10.0;
    for (const auto& kind : map_kinds) {
      const std::size_t n = kind.count({k}) * scalars.size();
      count += n;
      limit += double(n) * double(kind.size) * double(kind.size) * kind.cell_limit;
    }
    if (count == 0) continue;
    auto child = run_in_child(
        [&] {
          nlohmann::json j = nlohmann::json::array();
          for (const auto& m : in_process({k}, scalars, threads)) j.push_back(ulp_map_json(m));
          return j.dump();
        },
        limit);
    if (!child.output) {
      if (!failures) throw std::runtime_error("ULP maps of " + k + ": " + child.failure);
      failures->push_back({k, child.failure});
      continue;
    }
    for (const auto& j : nlohmann::json::parse(*child.output)) maps.push_back(ulp_map_from_json(j));
  }
  // (map, kernel, scalar): maps in ulp_map_names order, the built-in kernels before the
  // plugins' (stable), scalars as asked.
  const auto map_index = [](const UlpMap& m) {
    return std::ranges::find(ulp_map_names, m.map) - std::begin(ulp_map_names);
  };
  std::ranges::stable_sort(maps, {}, map_index);
  return maps;
}

std::string ulp_map_runs(const std::string& codes) {
  std::string out;
  for (std::size_t i = 0; i < codes.size();) {
    std::size_t end = i;
    while (end < codes.size() && codes[end] == codes[i]) ++end;
    out += std::to_string(end - i);
    out += char('a' + (codes[i] - '0'));
    i = end;
  }
  return out;
}

std::string ulp_map_codes(const std::string& runs, std::size_t cells, std::size_t legend) {
  std::string codes;
  for (std::size_t i = 0; i < runs.size();) {
    std::size_t length = 0, digits = 0;
    for (; i < runs.size() && runs[i] >= '0' && runs[i] <= '9' && digits < 7; ++i, ++digits)
      length = 10 * length + std::size_t(runs[i] - '0');
    if (digits == 0 || length == 0 || i == runs.size() || runs[i] < 'a' ||
        runs[i] >= char('a' + legend) || codes.size() + length > cells)
      throw std::invalid_argument(
          "\"runs\" of a ULP map: not runs of a length from 1 and a "
          "code from a to " +
          std::string(1, char('a' + legend - 1)) + " adding up to " + std::to_string(cells) +
          " cells, at offset " + std::to_string(i));
    codes.append(length, char('0' + (runs[i] - 'a')));
    ++i;
  }
  if (codes.size() != cells)
    throw std::invalid_argument("\"runs\" of a ULP map: " + std::to_string(codes.size()) +
                                " cells, not " + std::to_string(cells));
  return codes;
}

UlpMap ulp_map_from_json(const nlohmann::json& j) {
  UlpMap m;
  m.map = j.at("map");
  m.kernel = j.at("kernel");
  m.scalar = j.at("scalar");
  m.size = ulp_map_size_of(m.map);
  if (m.size == 0) throw std::invalid_argument("\"map\": no ULP map is named " + m.map);
  if (whole_at<int>(j, "width") != m.size || whole_at<int>(j, "height") != m.size)
    throw std::invalid_argument("ULP map " + m.map + " is " + std::to_string(m.size) + " x " +
                                std::to_string(m.size) + " cells");
  m.codes =
      ulp_map_codes(j.at("runs").get<std::string>(), std::size_t(m.size) * std::size_t(m.size));
  m.i_axis = j.at("i_axis");
  m.j_axis = j.at("j_axis");
  m.base_case = j.at("base_case");
  m.step = j.at("step");
  return m;
}

nlohmann::json ulp_map_json(const UlpMap& m) {
  nlohmann::json legend = nlohmann::json::array();
  nlohmann::json counts = nlohmann::json::object();
  for (std::size_t k = 0; k < ulp_map_legend.size(); ++k) {
    const std::string name(to_string(ulp_map_legend[k]));
    legend.push_back(name);
    counts[name] = std::count(m.codes.begin(), m.codes.end(), char('0' + k));
  }
  return {{"map", m.map},
          {"kernel", m.kernel},
          {"scalar", m.scalar},
          {"width", m.size},
          {"height", m.size},
          {"legend", legend},
          {"runs", ulp_map_runs(m.codes)},
          {"counts", counts},
          {"base_case", m.base_case},
          {"i_axis", m.i_axis},
          {"j_axis", m.j_axis},
          {"step", m.step}};
}

}  // namespace rayrobust::verify
