// The primary ray-cylinder oracle. One decision procedure, `resolve`, is written once
// over a number type N and run in three stages (filter.hpp): on CGAL::Interval_nt (the
// filter); where an interval cannot settle a sign or a bucket, on the polynomial
// quantities computed exactly on the ring (CGAL::Mpzf) and enclosed an ulp wide; and only
// where those leave it open, on GMP rationals. A t (and the other end) is rounded on the
// ring by exact signs at rounding midpoints (filter::rounded_quotient, rounded_surd), on the
// rationals only where its result is subnormal or huge. Every parameter of the clip is a rational
// (the cap planes) or X -+ sqrt(Z) (the side), compared exactly through the signs of P + s sqrt(Z).
// Contract in oracle/cylinder_verdict.hpp.
#include "oracle/cylinder_oracle.hpp"

#include <gmpxx.h>
#include <mpfr.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <optional>

#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::oracle {
namespace {

using namespace filter;
using geom::Vec3;
using Sign = std::optional<int>;
using Bucket = std::optional<int>;

// The sign of P + s sqrt(Z), Z >= 0 (known).
template <class N>
Sign surd_sign(const N& p, int s, const N& z) {
  const Sign sz = sign_of(z), sp = sign_of(p);
  if (!sz || !sp) return std::nullopt;
  if (*sz == 0) return *sp;
  if (*sp == 0 || *sp == s) return s;
  const Sign c = sign_of(N(p * p - z));
  if (!c) return std::nullopt;
  return *c > 0 ? *sp : (*c < 0 ? s : 0);
}

// floor(log2 |P + Q sqrt(Z)|), the value nonzero.
Bucket surd_bucket(const Interval& p, const Interval& q, const Interval& z) {
  return bucket_of(Interval(p + q * CGAL::sqrt(z)));
}
Bucket surd_bucket(const mpq_class& p, const mpq_class& q, const mpq_class& z) {
  if (sgn(q) == 0 || sgn(z) == 0) return floor_log2(p);
  // |P + Q sqrt(Z)| = |X + s sqrt(W)| with X = +-P, W = Q^2 Z, made positive.
  const int sign = *surd_sign(p, sgn(q), mpq_class(q * q * z));
  const mpq_class x = sign > 0 ? p : mpq_class(-p);
  const int s = sign > 0 ? sgn(q) : -sgn(q);
  const QuadraticSurd v(x, q * q * z);
  // An estimate from MPFR (the cancelling form, so it is accurate), then exact steps.
  mpfr_t a, b;
  mpfr_inits2(128, a, b, static_cast<mpfr_ptr>(nullptr));
  mpfr_set_q(b, mpq_class(q * q * z).get_mpq_t(), MPFR_RNDN);
  mpfr_sqrt(b, b, MPFR_RNDN);
  mpfr_set_q(a, x.get_mpq_t(), MPFR_RNDN);
  if (sgn(x) == 0 || sgn(x) == s) {
    mpfr_abs(a, a, MPFR_RNDN);
    mpfr_add(a, a, b, MPFR_RNDN);
  } else {
    mpfr_abs(a, a, MPFR_RNDN);
    mpfr_add(b, a, b, MPFR_RNDN);
    mpfr_set_q(a, mpq_class(x * x - q * q * z).get_mpq_t(), MPFR_RNDN);
    mpfr_abs(a, a, MPFR_RNDN);
    mpfr_div(a, a, b, MPFR_RNDN);
  }
  long e = static_cast<long>(mpfr_get_exp(a)) - 1;  // mpfr: a = m 2^exp, m in [1/2, 1)
  mpfr_clears(a, b, static_cast<mpfr_ptr>(nullptr));
  const auto pow2 = [](long k) {
    mpq_class r(1);
    if (k >= 0)
      r.get_num() <<= static_cast<mp_bitcnt_t>(k);
    else
      r.get_den() <<= static_cast<mp_bitcnt_t>(-k);
    return r;
  };
  while (v.sign_minus(s, pow2(e)) < 0) --e;
  while (v.sign_minus(s, pow2(e + 1)) >= 0) ++e;
  return static_cast<int>(e);
}

double surd_approx(double p, double q, double z) { return p + q * std::sqrt(std::max(z, 0.0)); }

// --- The exact quantities (cylinder_verdict.hpp) ----------------------------------------
template <class N>
struct Quantities {
  N ww, uu, uw, fw, r2, a, b, c, delta;
  Vec3<N> m, n;
};

template <class N>
Quantities<N> quantities(const geom::Ray<double>& ray, const geom::Cylinder<double>& cyl) {
  const Vec3<N> u = lift<N>(ray.direction), w = lift<N>(cyl.axis);
  const Vec3<N> f = lift<N>(ray.origin) - lift<N>(cyl.base);
  Quantities<N> q;
  q.ww = dot(w, w);
  q.uu = dot(u, u);
  q.uw = dot(u, w);
  q.fw = dot(f, w);
  q.r2 = N(cyl.radius) * N(cyl.radius);
  q.m = cross(f, w);
  q.n = cross(u, w);
  q.a = dot(q.n, q.n);
  q.b = dot(q.m, q.n);
  q.c = N(dot(q.m, q.m) - q.r2 * q.ww);
  q.delta = N(q.b * q.b - q.a * q.c);
  return q;
}

// A parameter of the clip: a rational value (a cap plane) or X + sigma sqrt(Z) (a side
// root), with the part it belongs to.
template <class N>
struct Param {
  bool surd = false;
  N value;        // the rational value, or X
  int sigma = 0;  // for surds
  int part = 0;
};

// The margin: the minimum of terms, bucket by bucket.
struct Margin {
  int bucket = INT_MAX;
  double value = std::numeric_limits<double>::infinity();
  bool ok = true;
  void add(Bucket b, double v) {
    if (!b) {
      ok = false;
      return;
    }
    bucket = std::min(bucket, *b);
    value = std::min(value, std::abs(v));
  }
};

template <class N>
struct Plan {
  std::optional<Param<N>> t, other;
  bool t_zero = false;
};

template <class N>
class Resolver {
 public:
  explicit Resolver(const Quantities<N>& q) : q_(q) {}

  // False when N cannot settle the case; `out` must be freshly constructed.
  bool resolve(CylinderVerdict& out, Plan<N>& plan) {
    const Sign s_uw = sign_of(q_.uw), s_a = sign_of(q_.a);
    if (!s_uw || !s_a) return false;
    Constraints k;
    if (!slab(*s_uw, k) || !side(*s_a, k)) return false;

    Margin margin;
    if (k.side_none || k.slab_none) {
      const N r2ww = q_.r2 * q_.ww;
      if (k.side_none && *s_a > 0)
        margin.add(bucket_of(N(q_.delta / (q_.a * r2ww))), approx(N(q_.delta / (q_.a * r2ww))));
      if (k.side_none && *s_a == 0) margin.add(bucket_of(N(q_.c / r2ww)), approx(N(q_.c / r2ww)));
      if (k.slab_none) add_origin_cap(margin, 1), add_origin_cap(margin, 2);
      return miss(out, margin);
    }

    // I = [fmax, bmin]; ties between slab and side are the rim.
    Clip c;
    if (k.slab_all) {
      c.fmax = k.side_in, c.bmin = k.side_out;
    } else if (k.side_all) {
      c.fmax = k.slab_in, c.bmin = k.slab_out;
    } else {
      const Sign cf = compare(k.slab_in, k.side_in), cb = compare(k.slab_out, k.side_out);
      if (!cf || !cb) return false;
      c.fmax = *cf >= 0 ? k.slab_in : k.side_in;
      c.bmin = *cb <= 0 ? k.slab_out : k.side_out;
      c.front_tie = *cf == 0;
      c.back_tie = *cb == 0;
      const Sign gap = compare(c.fmax, c.bmin);
      if (!gap) return false;
      if (*gap > 0) {  // disjoint: the line passes beyond the rim
        for (int sigma : {-1, 1}) add_axial(margin, sigma);
        add_radial(margin, k.slab_in), add_radial(margin, k.slab_out);
        return miss(out, margin);
      }
    }
    return resolve_clip(k, c, margin, out, plan);
  }

  const N& x() const { return x_; }
  const N& z() const { return z_; }

 private:
  // Each constraint: every t (all), no t (none), or an interval [in, out].
  struct Constraints {
    bool slab_all = false, slab_none = false, in_plane = false;
    Param<N> slab_in, slab_out;
    bool side_all = false, side_none = false, on_surface = false, double_root = false;
    Param<N> side_in, side_out;
  };
  struct Clip {
    Param<N> fmax, bmin;
    bool front_tie = false, back_tie = false;
  };

  // The slab between the cap planes, from the sign of u.w.
  bool slab(int s_uw, Constraints& k) const {
    if (s_uw == 0) {
      const Sign s0 = sign_of(q_.fw), s1 = sign_of(N(q_.ww - q_.fw));
      if (!s0 || !s1) return false;
      k.slab_none = *s0 < 0 || *s1 < 0;
      k.slab_all = !k.slab_none;
      k.in_plane = k.slab_all && (*s0 == 0 || *s1 == 0);
      return true;
    }
    const Param<N> t0{false, N(-q_.fw / q_.uw), 0, 1}, t1{false, N((q_.ww - q_.fw) / q_.uw), 0, 2};
    k.slab_in = s_uw > 0 ? t0 : t1;
    k.slab_out = s_uw > 0 ? t1 : t0;
    return true;
  }

  // The infinite side, from the sign of a; sets X and Z.
  bool side(int s_a, Constraints& k) {
    if (s_a == 0) {
      const Sign sc = sign_of(q_.c);
      if (!sc) return false;
      k.side_none = *sc > 0;
      k.side_all = !k.side_none;
      k.on_surface = *sc == 0;
      return true;
    }
    const Sign sd = sign_of(q_.delta);
    if (!sd) return false;
    k.side_none = *sd < 0;
    k.double_root = *sd == 0;
    x_ = N(-q_.b / q_.a);
    z_ = N(q_.delta / (q_.a * q_.a));
    k.side_in = {true, x_, -1, 0};
    k.side_out = {true, x_, 1, 0};
    return true;
  }

  // A nonempty clip: behind, the boundaries, else the hit and its margin.
  bool resolve_clip(const Constraints& k, const Clip& c, Margin& margin, CylinderVerdict& out,
                    Plan<N>& plan) const {
    const Param<N>&fmax = c.fmax, &bmin = c.bmin;
    const Sign s_f = param_sign(fmax), s_b = param_sign(bmin), s_fb = compare(fmax, bmin);
    if (!s_f || !s_b || !s_fb) return false;
    if (*s_b < 0) {  // behind: the origin's distance from where the line leaves
      // At a back tie (the rim) bmin is the slab's end (clip above), and the side's is
      // the other: both count (before, slab_out was added twice and the side never, a
      // margin 16 times too large, found by the grid class's rim cases).
      add_origin(margin, bmin.part);
      if (c.back_tie) add_origin(margin, k.side_out.part);
      return miss(out, margin);
    }
    const bool in_surface = k.in_plane || k.on_surface;
    if (*s_f == 0 || *s_b == 0 || (in_surface && *s_f <= 0)) {
      out.decision = Decision::boundary;
      out.boundary = BoundaryKind::origin;
      plan.t_zero = true;
      return true;
    }
    if (in_surface || *s_fb == 0 || (*s_f > 0 && c.front_tie)) {
      out.decision = Decision::boundary;
      out.boundary =
          in_surface ? BoundaryKind::coplanar
                     : (*s_fb == 0 && k.double_root ? BoundaryKind::tangent : BoundaryKind::edge);
      plan.t = fmax;
      return true;
    }
    if (*s_f > 0) {  // entering
      add_quality(margin, fmax);
      add_origin(margin, fmax.part);
      out.decision = Decision::hit;
      out.part = fmax.part;
      plan = {fmax, bmin, false};
    } else {  // the origin inside: leaving
      if (c.back_tie) {
        out.decision = Decision::boundary;
        out.boundary = BoundaryKind::edge;
        plan.t = bmin;
        return true;
      }
      add_quality(margin, bmin);
      for (int part : {0, 1, 2}) add_origin(margin, part);
      out.decision = Decision::hit;
      out.part = bmin.part;
      plan = {bmin, fmax, false};
    }
    if (!margin.ok) return false;
    out.margin_bucket = margin.bucket;
    out.margin = margin.value;
    return true;
  }

  // The sign of a - b.
  Sign compare(const Param<N>& a, const Param<N>& b) const {
    if (!a.surd && !b.surd) return sign_of(N(a.value - b.value));
    if (a.surd && !b.surd) return surd_sign(N(x_ - b.value), a.sigma, z_);
    if (!a.surd && b.surd) {
      const Sign s = surd_sign(N(x_ - a.value), b.sigma, z_);
      if (!s) return s;
      return -*s;
    }
    if (a.sigma == b.sigma) return 0;
    const Sign sz = sign_of(z_);
    if (!sz) return sz;
    return *sz == 0 ? 0 : (a.sigma > b.sigma ? 1 : -1);
  }
  Sign param_sign(const Param<N>& a) const { return compare(a, Param<N>{false, N(0), 0, 0}); }

  void add_origin_cap(Margin& margin, int part) const {
    const N o = part == 1 ? N(q_.fw / q_.ww) : N((q_.ww - q_.fw) / q_.ww);
    margin.add(bucket_of(o), approx(o));
  }
  void add_origin(Margin& margin, int part) const {
    if (part != 0) return add_origin_cap(margin, part);
    const N o = -q_.c / (q_.r2 * q_.ww);
    margin.add(bucket_of(o), approx(o));
  }
  // min(D, H) for a side root, min(S, |R|) for a cap crossing.
  void add_quality(Margin& margin, const Param<N>& p) const {
    if (p.part == 0) {
      const N d = q_.delta / (q_.a * q_.r2 * q_.ww);
      margin.add(bucket_of(d), approx(d));
      add_axial(margin, p.sigma);
      return;
    }
    const N s2 = q_.uw * q_.uw / (q_.uu * q_.ww);
    margin.add(sqrt_bucket_of(s2), std::sqrt(approx(s2)));
    add_radial(margin, p);
  }
  // H: the axial position s = P + Q sqrt(Z) of a side root, from the nearer cap plane.
  void add_axial(Margin& margin, int sigma) const {
    const N p = (q_.fw + x_ * q_.uw) / q_.ww, qq = N(sigma) * q_.uw / q_.ww;
    const N p1 = N(1) - p, q1 = -qq;
    margin.add(surd_bucket(p, qq, z_), surd_approx(approx(p), approx(qq), approx(z_)));
    margin.add(surd_bucket(p1, q1, z_), surd_approx(approx(p1), approx(q1), approx(z_)));
  }
  // R = 1 - rho^2 / r^2 where the line crosses a cap plane (rational t).
  void add_radial(Margin& margin, const Param<N>& p) const {
    const Vec3<N> v = q_.m + p.value * q_.n;
    const N r2ww = q_.r2 * q_.ww;
    const N r = (r2ww - dot(v, v)) / r2ww;
    margin.add(bucket_of(r), approx(r));
  }
  static bool miss(CylinderVerdict& out, const Margin& margin) {
    if (!margin.ok) return false;
    out.decision = Decision::miss;
    out.margin_bucket = margin.bucket;
    out.margin = -margin.value;
    return true;
  }

  const Quantities<N>& q_;
  N x_{}, z_{};
};

// Correct rounding of a parameter.
template <class T>
T rounded(const Param<mpq_class>& p, const mpq_class& x, const mpq_class& z) {
  if (!p.surd) {
    if constexpr (std::is_same_v<T, float>)
      return round_to_float(p.value);
    else
      return round_to_double(p.value);
  }
  if constexpr (std::is_same_v<T, float>)
    return round_to_float(x, p.sigma, z);
  else
    return round_to_double(x, p.sigma, z);
}

// --- The ring stage ------------------------------------------------------------------
// The quantities exact on the ring, enclosed an ulp wide (rounding to nearest: filter.hpp).
Quantities<Interval> enclosed(const Quantities<Ring>& q) {
  const auto v = [](const Vec3<Ring>& x) {
    return Vec3<Interval>{enclosure(x.x), enclosure(x.y), enclosure(x.z)};
  };
  Quantities<Interval> e;
  e.ww = enclosure(q.ww), e.uu = enclosure(q.uu), e.uw = enclosure(q.uw), e.fw = enclosure(q.fw);
  e.r2 = enclosure(q.r2), e.a = enclosure(q.a), e.b = enclosure(q.b), e.c = enclosure(q.c);
  e.delta = enclosure(q.delta), e.m = v(q.m), e.n = v(q.n);
  return e;
}

// A parameter correctly rounded from the ring: a side root X + sigma sqrt(Z) =
// (-b + sigma sqrt(delta)) / a (a > 0 where the side has roots), a cap plane's
// -fw / uw or (ww - fw) / uw; nullopt where the ring cannot round it (filter.hpp).
template <class T>
std::optional<T> ring_rounded(const Param<Interval>& p, const Quantities<Ring>& q) {
  if (p.surd) return rounded_surd<T>(-q.b, p.sigma, q.delta, q.a);
  return rounded_quotient<T>(p.part == 1 ? Ring(-q.fw) : Ring(q.ww - q.fw), q.uw);
}

// Rounds what `plan` names on the ring; false where the ring cannot (the rational stage
// then redoes the case).
bool round_on_ring(CylinderVerdict& v, const Plan<Interval>& plan, const Quantities<Ring>& q,
                   const Request& request) {
  if (plan.t_zero && request.t_double) v.t_double = 0.0;
  if (plan.t_zero && request.t_float) v.t_float = 0.0f;
  const auto one = [&]<class T>(const Param<Interval>& p, T& out) {
    const std::optional<T> r = ring_rounded<T>(p, q);
    if (r) out = *r;
    return r.has_value();
  };
  if (plan.t && request.t_double && !one(*plan.t, v.t_double)) return false;
  if (plan.t && request.t_float && !one(*plan.t, v.t_float)) return false;
  if (plan.other && !(one(*plan.other, v.other_double) && one(*plan.other, v.other_float)))
    return false;
  return true;
}

}  // namespace

CylinderVerdict judge_cylinder(const geom::Ray<double>& ray, const geom::Cylinder<double>& cyl,
                               const Request& request) {
  const auto zero = [](const Vec3<double>& v) { return v.x == 0 && v.y == 0 && v.z == 0; };
  if (cyl.radius == 0 || zero(cyl.axis) || zero(ray.direction))
    return degenerate<CylinderVerdict>(request);
  if (!request.exact_strings) {
    const auto &o = ray.origin, &u = ray.direction, &a = cyl.base, &w = cyl.axis;
    if (const int k = rescaling({o.x, o.y, o.z, u.x, u.y, u.z, a.x, a.y, a.z, w.x, w.y, w.z,
                                 cyl.radius}))  // every length and u: t unchanged
      return judge_cylinder({rescaled(o, k), rescaled(u, k)},
                            {rescaled(a, k), rescaled(w, k), std::ldexp(cyl.radius, -k)}, request);
  }

  // Decides on the intervals q; a miss is finished, a t is rounded on the ring.
  const auto decide = [&](CylinderVerdict& v, const Quantities<Interval>& q, Stage stage,
                          const Quantities<Ring>* ring) -> std::optional<Stage> {
    Resolver<Interval> resolver(q);
    Plan<Interval> plan;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      if (!resolver.resolve(v, plan)) return std::nullopt;
    }
    if (v.decision == Decision::miss) return stage;  // only misses need no t
    std::optional<Quantities<Ring>> made;
    if (!ring) ring = &made.emplace(quantities<Ring>(ray, cyl));
    if (!round_on_ring(v, plan, *ring, request)) return std::nullopt;
    return Stage::ring;
  };

  const auto on_intervals = [&](CylinderVerdict& v) -> std::optional<Stage> {
    Quantities<Interval> q;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      q = quantities<Interval>(ray, cyl);
    }
    return decide(v, q, Stage::interval, nullptr);
  };

  const auto on_ring = [&](CylinderVerdict& v) -> std::optional<Stage> {
    const auto ring = quantities<Ring>(ray, cyl);
    return decide(v, enclosed(ring), Stage::ring, &ring);
  };

  const auto exactly = [&](CylinderVerdict& v) {
    const auto q = quantities<mpq_class>(ray, cyl);
    Resolver<mpq_class> resolver(q);
    Plan<mpq_class> plan;
    resolver.resolve(v, plan);
    if (plan.t_zero && request.t_double) v.t_double = 0.0;
    if (plan.t_zero && request.t_float) v.t_float = 0.0f;
    if (plan.t) {
      if (request.t_double) v.t_double = rounded<double>(*plan.t, resolver.x(), resolver.z());
      if (request.t_float) v.t_float = rounded<float>(*plan.t, resolver.x(), resolver.z());
    }
    if (plan.other) {
      v.other_double = rounded<double>(*plan.other, resolver.x(), resolver.z());
      v.other_float = rounded<float>(*plan.other, resolver.x(), resolver.z());
    }
    if (request.exact_strings && sgn(q.a) > 0 && sgn(q.delta) >= 0) {
      v.x_exact = resolver.x().get_str();
      v.z_exact = resolver.z().get_str();
    }
  };
  return filtered<CylinderVerdict>(request, on_intervals, on_ring, exactly);
}

}  // namespace rayrobust::oracle
