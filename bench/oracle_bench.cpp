// Every family's primary oracle beside CGAL, its independent oracle, its code from before
// issue 13 and its first float kernel, timed on the same generated cases in one run. Per
// family, class and scalar (the campaign's seed 1 and case indices 0..cases-1):
//   verdict               the primary oracle as the campaign asks it (decision, margin
//                         bucket, t correctly rounded to the scalar)
//   decision_and_margin   the primary without any t
//   rational_only         the primary's exact stage alone (its rational or dyadic
//                         evaluation, the plain exact evaluation of the decision procedure)
//   independent           the independent oracle (Boost.Multiprecision rationals)
//   before_verdict, before_decision_and_margin
//                         the primary oracle of commit RAYROBUST_BEFORE_COMMIT (bench/
//                         CMakeLists.txt), where the build has it
//   epick, epeck, gmpq    CGAL's do_intersect in Epick, Epeck and Simple_cartesian<Gmpq>,
//                         where CGAL has the predicate (triangle, sphere, ray-plane, box)
//   epeck_intersection    Epeck's intersection() with its result's coordinates made exact
//                         (triangle, ray-plane, box)
//   kernel                the family's first float kernel (its name in the row)
// Each benchmark runs over the same cases per iteration (items_per_second counts cases). At
// the end a table gives each one's CPU time per case and its ratio to Epick's do_intersect
// (or, where CGAL has none, to the independent oracle) on the same cases. Options: Google
// Benchmark's (--benchmark_filter=REGEX, --benchmark_out=FILE --benchmark_out_format=json,
// --benchmark_min_time=S, --benchmark_repetitions=N), and --cases=N (default 2048).
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/intersections.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "oracle/aabb_verdict.hpp"
#include "oracle/convex_oracle_mp.hpp"
#include "oracle/cylinder_oracle_mp.hpp"
#include "oracle/plane_oracle_mp.hpp"
#include "oracle/quadric_oracle_mp.hpp"
#include "oracle/sphere_oracle_mp.hpp"
#include "oracle/triangle_oracle.hpp"
#include "oracle/triangle_oracle_mp.hpp"
#include "rayrobust/verify/families/aabb.hpp"
#include "rayrobust/verify/families/convex.hpp"
#include "rayrobust/verify/families/cylinder.hpp"
#include "rayrobust/verify/families/plane.hpp"
#include "rayrobust/verify/families/quadric.hpp"
#include "rayrobust/verify/families/sphere.hpp"
#include "rayrobust/verify/families/triangle.hpp"
#include "rayrobust/verify/primitive_spec.hpp"
#ifdef RAYROBUST_BENCH_BEFORE
#include "before/oracle/aabb_verdict.hpp"
#include "before/oracle/convex_oracle.hpp"
#include "before/oracle/cylinder_oracle.hpp"
#include "before/oracle/plane_oracle.hpp"
#include "before/oracle/quadric_oracle.hpp"
#include "before/oracle/sphere_oracle.hpp"
#include "before/oracle/triangle_oracle.hpp"
#endif

namespace rr = rayrobust;
namespace ro = rayrobust::oracle;
namespace rv = rayrobust::verify;
namespace rg = rayrobust::geom;
namespace {

std::size_t cases_per_run = 2048;

template <class S, class T>
using CaseOf = typename S::template Case<T>;

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using Gmpq = CGAL::Simple_cartesian<CGAL::Gmpq>;

template <class K>
typename K::Point_3 point(const rg::Vec3<double>& v) {
  return {v.x, v.y, v.z};
}
template <class K>
typename K::Ray_3 ray_of(const rg::Ray<double>& r) {
  return {point<K>(r.origin), typename K::Vector_3(r.direction.x, r.direction.y, r.direction.z)};
}

// What a family's benchmarks need beyond its spec: its primitive in a case, its oracles, and
// CGAL's object for it (has_cgal false: CGAL has no predicate for it).
struct NoCgal {
  static constexpr bool has_cgal = false, has_intersection = false;
};

struct TriangleBench {
  using Spec = rv::TriangleSpec;
  static constexpr std::string_view family = "triangle";
  // The one-triangle classes (the mesh classes need the whole mesh, which CGAL's single
  // predicate does not judge).
  static constexpr std::string_view classes[] = {"generic", "near_edge", "near_vertex",
                                                 "parallel_plane", "far_origin"};
  static constexpr bool has_cgal = true, has_intersection = true;
  template <class C>
  static const auto& primitive(const C& c) {
    return c.triangles[0];
  }
  template <class C>
  static bool finite(const C& c) {
    const auto& t = c.triangles[0];
    return rg::all_finite(c.ray.origin) && rg::all_finite(c.ray.direction) &&
           rg::all_finite(t.v0) && rg::all_finite(t.v1) && rg::all_finite(t.v2);
  }
  static auto primary(const rg::Ray<double>& r, const rg::Triangle<double>& p,
                      const ro::Request& q) {
    return ro::judge_triangle(r, p, q);
  }
  static auto independent(const rg::Ray<double>& r, const rg::Triangle<double>& p) {
    return ro::mp::judge_triangle(r, p);
  }
#ifdef RAYROBUST_BENCH_BEFORE
  static auto before(const rg::Ray<double>& r, const rg::Triangle<double>& p,
                     const rr::before::Request& q) {
    return rr::before::judge_triangle(r, p, q);
  }
#endif
  template <class K>
  static typename K::Triangle_3 cgal(const rg::Triangle<double>& p) {
    return {point<K>(p.v0), point<K>(p.v1), point<K>(p.v2)};
  }
};

// The families whose spec names its primitive and oracle (verify/primitive_spec.hpp).
template <class S>
struct SpecBench {
  using Spec = S;
  static constexpr auto& classes = rv::generated_classes<S>();
  template <class C>
  static const auto& primitive(const C& c) {
    return S::primitive(c);
  }
  template <class C>
  static bool finite(const C& c) {
    return S::finite(c);
  }
  template <class P>
  static auto primary(const rg::Ray<double>& r, const P& p, const ro::Request& q) {
    return S::oracle(r, p, q);
  }
};

struct SphereBench : SpecBench<rv::SphereSpec> {
  static constexpr std::string_view family = "sphere";
  static constexpr bool has_cgal = true, has_intersection = false;
  static auto independent(const rg::Ray<double>& r, const rg::Sphere<double>& p) {
    return ro::mp::judge_sphere(r, p);
  }
#ifdef RAYROBUST_BENCH_BEFORE
  static auto before(const rg::Ray<double>& r, const rg::Sphere<double>& p,
                     const rr::before::Request& q) {
    return rr::before::judge_sphere(r, p, q);
  }
#endif
  // The squared radius is exact in Epeck and Gmpq; in Epick it is r * r rounded.
  template <class K>
  static typename K::Sphere_3 cgal(const rg::Sphere<double>& p) {
    return {point<K>(p.centre), typename K::FT(p.radius) * typename K::FT(p.radius)};
  }
};

template <ro::PlaneSemantics semantics>
struct PlaneBench : SpecBench<rv::PlaneSpec<semantics>> {
  static constexpr bool is_ray = semantics == ro::PlaneSemantics::ray;
  static constexpr std::string_view family = is_ray ? "ray_plane" : "line_plane";
  static constexpr bool has_cgal = is_ray, has_intersection = is_ray;
  static auto independent(const rg::Ray<double>& r, const rg::Plane<double>& p) {
    return ro::mp::judge_plane(r, p, semantics);
  }
#ifdef RAYROBUST_BENCH_BEFORE
  static auto before(const rg::Ray<double>& r, const rg::Plane<double>& p,
                     const rr::before::Request& q) {
    return rr::before::judge_plane(
        r, p, is_ray ? rr::before::PlaneSemantics::ray : rr::before::PlaneSemantics::line, q);
  }
#endif
  // {x : x . n = offset} is a x + b y + c z + d = 0 with d = -offset (exact).
  template <class K>
  static typename K::Plane_3 cgal(const rg::Plane<double>& p) {
    return {p.normal.x, p.normal.y, p.normal.z, -p.offset};
  }
};

struct QuadricBench : SpecBench<rv::QuadricSpec>, NoCgal {
  static constexpr std::string_view family = "quadric";
  static auto independent(const rg::Ray<double>& r, const rg::Quadric<double>& p) {
    return ro::mp::judge_quadric(r, p);
  }
#ifdef RAYROBUST_BENCH_BEFORE
  static auto before(const rg::Ray<double>& r, const rg::Quadric<double>& p,
                     const rr::before::Request& q) {
    return rr::before::judge_quadric(r, p, q);
  }
#endif
};

struct ConvexBench : SpecBench<rv::ConvexSpec>, NoCgal {
  static constexpr std::string_view family = "convex";
  static auto independent(const rg::Ray<double>& r, const rg::ConvexPolyhedron<double>& p) {
    return ro::mp::judge_convex(r, p);
  }
#ifdef RAYROBUST_BENCH_BEFORE
  static auto before(const rg::Ray<double>& r, const rg::ConvexPolyhedron<double>& p,
                     const rr::before::Request& q) {
    return rr::before::judge_convex(r, p, q);
  }
#endif
};

struct CylinderBench : SpecBench<rv::CylinderSpec>, NoCgal {
  static constexpr std::string_view family = "cylinder";
  static auto independent(const rg::Ray<double>& r, const rg::Cylinder<double>& p) {
    return ro::mp::judge_cylinder(r, p);
  }
#ifdef RAYROBUST_BENCH_BEFORE
  static auto before(const rg::Ray<double>& r, const rg::Cylinder<double>& p,
                     const rr::before::Request& q) {
    return rr::before::judge_cylinder(r, p, q);
  }
#endif
};

struct AabbBench : SpecBench<rv::AabbSpec> {
  static constexpr std::string_view family = "aabb";
  static constexpr bool has_cgal = true, has_intersection = true;
  static auto independent(const rg::Ray<double>& r, const rg::Aabb<double>& p) {
    return ro::mp::judge_aabb(r, p);
  }
#ifdef RAYROBUST_BENCH_BEFORE
  static auto before(const rg::Ray<double>& r, const rg::Aabb<double>& p,
                     const rr::before::Request& q) {
    return rr::before::judge_aabb(r, p, q);
  }
#endif
  template <class K>
  static typename K::Iso_cuboid_3 cgal(const rg::Aabb<double>& p) {
    return {point<K>(p.lo), point<K>(p.hi)};
  }
};

// items_per_second counts cases; the table at the end gives ns per case.
void finish(benchmark::State& state) {
  state.SetItemsProcessed(state.iterations() * std::int64_t(cases_per_run));
}

// Makes an exact result's coordinates exact (Epeck's lazy numbers are computed on demand).
template <class Object>
void touch_exact(const Object& o) {
  if constexpr (requires { o.x(); }) {
    benchmark::DoNotOptimize(CGAL::exact(o.x()));
  } else if constexpr (requires { o.source(); }) {
    benchmark::DoNotOptimize(CGAL::exact(o.source().x()));
  }
}

template <class B, class K, class T>
void register_cgal(const std::string& what, const std::string& at,
                   const std::shared_ptr<std::vector<CaseOf<typename B::Spec, T>>>& cs) {
  using Object = decltype(B::template cgal<K>(rg::convert<double>(B::primitive((*cs)[0]))));
  struct Pair {
    typename K::Ray_3 ray;
    Object object;
  };
  auto pairs = std::make_shared<std::vector<Pair>>();
  for (const auto& c : *cs)
    pairs->push_back({ray_of<K>(rg::convert<double>(c.ray)),
                      B::template cgal<K>(rg::convert<double>(B::primitive(c)))});
  benchmark::RegisterBenchmark((what + at).c_str(), [pairs](benchmark::State& state) {
    for (auto _ : state)
      for (const auto& p : *pairs) benchmark::DoNotOptimize(CGAL::do_intersect(p.ray, p.object));
    finish(state);
  });
  if constexpr (B::has_intersection && std::is_same_v<K, Epeck>) {
    benchmark::RegisterBenchmark(
        ("epeck_intersection" + at).c_str(), [pairs](benchmark::State& state) {
          // Cases whose rounding to double made the primitive degenerate are outside
          // CGAL's preconditions; on some of them intersection() fails an assertion: counted.
          double assertions = 0;
          for (auto _ : state)
            for (const auto& p : *pairs) {
              try {
                if (const auto x = CGAL::intersection(p.ray, p.object))
                  boost::apply_visitor([](const auto& o) { touch_exact(o); }, *x);
              } catch (const CGAL::Failure_exception&) {
                ++assertions;
              }
            }
          state.counters["cgal_assertions_per_run"] = assertions / double(state.iterations());
          finish(state);
        });
  }
}

// The median over the cases of each one's time (the least of three calls by the steady
// clock), for the claim "per case median".
template <class B, class Cases, class Call>
double median_ns(const Cases& cs, Call&& call) {
  std::vector<double> ns;
  for (const auto& c : cs) {
    const auto ray = rg::convert<double>(c.ray);
    const auto prim = rg::convert<double>(B::primitive(c));
    double least = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const auto start = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(call(ray, prim));
      const auto stop = std::chrono::steady_clock::now();
      least = std::min(least, std::chrono::duration<double, std::nano>(stop - start).count());
    }
    ns.push_back(least);
  }
  std::nth_element(ns.begin(), ns.begin() + std::ptrdiff_t(ns.size() / 2), ns.end());
  return ns[ns.size() / 2];
}

template <class B, class T>
void register_class(std::string_view cls) {
  using S = typename B::Spec;
  const std::string scalar = std::is_same_v<T, float> ? "float" : "double";
  const std::string at = "/" + std::string(B::family) + "/" + std::string(cls) + "/" + scalar;
  auto cs = std::make_shared<std::vector<CaseOf<S, T>>>();
  // The class's cases in order, leaving out those with non-finite coordinates (no exact
  // answer; CGAL's number types refuse them).
  for (std::uint64_t i = 0; cs->size() < cases_per_run; ++i) {
    auto c = S::template generate<T>(1, std::string(cls), i);
    if (B::finite(c)) cs->push_back(std::move(c));
  }

  const auto primary = [cs](ro::Request request) {
    return [cs, request](benchmark::State& state) {
      for (auto _ : state)
        for (const auto& c : *cs)
          benchmark::DoNotOptimize(B::primary(rg::convert<double>(c.ray),
                                              rg::convert<double>(B::primitive(c)), request));
      // Outside the timing above: which stage settled the decisions and the roundings, as
      // fractions of the cases.
      double decided[3] = {}, rounded[3] = {};
      for (const auto& c : *cs) {
        const auto v =
            B::primary(rg::convert<double>(c.ray), rg::convert<double>(B::primitive(c)), request);
        decided[int(v.decided_by)] += 1.0 / double(cs->size());
        rounded[int(v.rounded_by)] += 1.0 / double(cs->size());
      }
      state.counters["median_ns"] = median_ns<B>(
          *cs, [&](const auto& ray, const auto& prim) { return B::primary(ray, prim, request); });
      for (const auto stage : {ro::Stage::interval, ro::Stage::ring, ro::Stage::rational}) {
        const std::string name(ro::to_string(stage));
        state.counters["decided_" + name] = decided[int(stage)];
        state.counters["rounded_" + name] = rounded[int(stage)];
      }
      finish(state);
    };
  };
  ro::Request rational = rv::request_for<T>(false);
  rational.from = ro::Stage::rational;
  benchmark::RegisterBenchmark(("verdict" + at).c_str(), primary(rv::request_for<T>(false)));
  benchmark::RegisterBenchmark(("decision_and_margin" + at).c_str(),
                               primary(ro::Request{false, false, false}));
  benchmark::RegisterBenchmark(("rational_only" + at).c_str(), primary(rational));
  benchmark::RegisterBenchmark(("independent" + at).c_str(), [cs](benchmark::State& state) {
    for (auto _ : state)
      for (const auto& c : *cs)
        benchmark::DoNotOptimize(
            B::independent(rg::convert<double>(c.ray), rg::convert<double>(B::primitive(c))));
    finish(state);
  });
#ifdef RAYROBUST_BENCH_BEFORE
  const auto before = [cs](rr::before::Request request) {
    return [cs, request](benchmark::State& state) {
      for (auto _ : state)
        for (const auto& c : *cs)
          benchmark::DoNotOptimize(
              B::before(rg::convert<double>(c.ray), rg::convert<double>(B::primitive(c)), request));
      state.counters["median_ns"] = median_ns<B>(
          *cs, [&](const auto& ray, const auto& prim) { return B::before(ray, prim, request); });
      finish(state);
    };
  };
  benchmark::RegisterBenchmark(
      ("before_verdict" + at).c_str(),
      before(rr::before::Request{std::is_same_v<T, double>, std::is_same_v<T, float>, false}));
  benchmark::RegisterBenchmark(("before_decision_and_margin" + at).c_str(),
                               before(rr::before::Request{false, false, false}));
#endif
  if constexpr (B::has_cgal) {
    register_cgal<B, Epick, T>("epick", at, cs);
    register_cgal<B, Epeck, T>("epeck", at, cs);
    register_cgal<B, Gmpq, T>("gmpq", at, cs);
  }
  const auto& variant = S::variants[0];
  benchmark::RegisterBenchmark(("kernel" + at).c_str(), [cs, &variant](benchmark::State& state) {
    for (auto _ : state)
      for (const auto& c : *cs) benchmark::DoNotOptimize(S::run(variant, c));
    finish(state);
  });
}

template <class B>
void register_family() {
  for (std::string_view cls : B::classes) {
    register_class<B, float>(cls);
    register_class<B, double>(cls);
  }
}

// The console's rows, then a table: per family, class and scalar, each benchmark's CPU
// time per case and its ratio to Epick's do_intersect (else to the independent oracle).
class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs)
      if (r.run_type == Run::RT_Iteration && !r.error_occurred) {
        const std::string name = r.benchmark_name();
        const auto slash = name.find('/');
        auto& row = rows_[name.substr(slash + 1)];
        const std::string what = name.substr(0, slash);
        row[what] = r.GetAdjustedCPUTime() * (1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit)) /
                    double(cases_per_run);
        if (const auto m = r.counters.find("median_ns"); m != r.counters.end())
          row[what + "_median"] = m->second;
      }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    static const char* const columns[] = {
        "verdict",        "verdict_median",        "decision_and_margin",
        "before_verdict", "before_verdict_median", "before_decision_and_margin",
        "rational_only",  "independent",           "epick",
        "epeck",          "epeck_intersection",    "gmpq",
        "kernel"};
    std::printf(
        "\nns per case (CPU), and x the base: Epick's do_intersect, or (*) the "
        "independent oracle where CGAL has no predicate\n\n| family/class/scalar |");
    for (const char* c : columns) std::printf(" %s |", c);
    std::printf("\n|---|");
    for (std::size_t i = 0; i < std::size(columns); ++i) std::printf("---|");
    std::printf("\n");
    for (const auto& [row, times] : rows_) {
      const bool epick = times.count("epick") != 0;
      const auto base = times.find(epick ? "epick" : "independent");
      std::printf("| %s%s |", row.c_str(), epick ? "" : " (*)");
      for (const char* c : columns) {
        const auto it = times.find(c);
        if (it == times.end())
          std::printf(" |");
        else if (base == times.end())
          std::printf(" %.0f |", it->second);
        else
          std::printf(" %.0f (%.2f) |", it->second, it->second / base->second);
      }
      std::printf("\n");
    }
  }

 private:
  std::map<std::string, std::map<std::string, double>> rows_;
};

}  // namespace

int main(int argc, char** argv) {
  // --cases=N, ours; the rest is Google Benchmark's.
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--cases=", 8) == 0) {
      char* end = nullptr;
      const unsigned long n = std::strtoul(argv[i] + 8, &end, 10);
      if (*end != '\0' || n == 0 || n > 1000000) {
        std::fprintf(stderr, "oracle_bench: --cases wants a whole number in 1..1000000\n");
        return 2;
      }
      cases_per_run = n;
      continue;
    }
    args.push_back(argv[i]);
  }
  int count = static_cast<int>(args.size());
  register_family<TriangleBench>();
  register_family<SphereBench>();
  register_family<PlaneBench<ro::PlaneSemantics::ray>>();
  register_family<PlaneBench<ro::PlaneSemantics::line>>();
  register_family<QuadricBench>();
  register_family<ConvexBench>();
  register_family<CylinderBench>();
  register_family<AabbBench>();
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
