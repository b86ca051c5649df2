// The primary ray-sphere oracle. One decision procedure, `resolve`, is written once
// over a number type N and run in stages (filter.hpp). First, straight (quick_verdict):
// the decision on doubles with their magnitudes (bounded.hpp), float roots on error-bounded
// doubles, double roots on error-bounded long doubles; a root left open there is tried
// again on long doubles with delta in Lagrange's form a r^2 - |u x f|^2 (lagrange_delta),
// whose error does not grow with the origin's distance as h^2 - a k's does, then on the
// quantities made on double words (double_word.hpp, about 106 bits: word_quantities), which
// keep k where an origin near the surface cancels it and delta where a grazing ray does. A
// decision left open goes to the staged filter: Lagrange's delta on error-bounded doubles
// (far origins), the double words, then CGAL::Interval_nt (which settles what is exactly
// zero when every operation happens to be exact, where a bound cannot); where an interval
// cannot settle a sign or a margin bucket, the
// quantities a, h, k, r^2 and h^2 - a k computed exactly on a ring: decided exactly on the
// fixed-point integers of fixed_ring.hpp where the case's inputs span at most 120 bits, else on
// CGAL::Mpzf's values enclosed an ulp wide; and only where those leave it open, exactly on
// dyadic rationals m 2^e (GMP integers: every input is one, and the quantities are sums of their
// products, so no gcd is ever needed; the quotients D, O, X, Z are kept as pairs of integers).
// The roots X -+ sqrt(Z) = (-h -+ sqrt(h^2 - a k)) / a are rounded from the filters'
// enclosures when they settle it, else on the ring by exact signs at the rounding midpoints
// (fixed::rounded_surd, or filter::rounded_surd on Mpzf), else, for subnormal or huge roots,
// by QuadraticSurd (an MPFR candidate fixed up by exact comparisons with midpoints). Contract
// in oracle/sphere_verdict.hpp.
#include "oracle/sphere_oracle.hpp"

#include <gmpxx.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

#include "oracle/bounded.hpp"
#include "oracle/double_word.hpp"
#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"
#include "oracle/fixed_ring.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::oracle {
namespace {

using namespace filter;
// The dyadic overloads below join the filter's, not hide them.
using filter::approx;
using filter::bucket_of;
using filter::sign_of;
using geom::Vec3;

// --- Dyadic rationals, exactly ---------------------------------------------------------
struct Dyadic {
  mpz_class m;  // the value is m 2^e
  long e = 0;

  Dyadic() = default;
  Dyadic(mpz_class mantissa, long exponent) : m(std::move(mantissa)), e(exponent) {}
  // Exact; trailing zero bits are dropped to keep the integers short.
  explicit Dyadic(double x) {
    if (x == 0) return;
    int exponent;
    const double f = std::frexp(x, &exponent);  // |f| in [1/2, 1)
    const double integer = std::ldexp(f, 53);   // exact, |integer| < 2^53
    const int zeros =
        std::countr_zero(static_cast<std::uint64_t>(static_cast<std::int64_t>(std::abs(integer))));
    m = mpz_class(std::ldexp(integer, -zeros));
    e = static_cast<long>(exponent) - 53 + zeros;
  }
};

// a and b as integers over a common exponent: (a', b', e) with a = a' 2^e, b = b' 2^e.
Dyadic shifted(const Dyadic& a, long e) {  // e <= a.e
  return {a.m << static_cast<mp_bitcnt_t>(a.e - e), e};
}
Dyadic operator+(const Dyadic& a, const Dyadic& b) {
  if (sgn(a.m) == 0) return b;
  if (sgn(b.m) == 0) return a;
  if (a.e >= b.e) return {mpz_class(shifted(a, b.e).m + b.m), b.e};
  return {mpz_class(a.m + shifted(b, a.e).m), a.e};
}
Dyadic operator-(const Dyadic& a) { return {mpz_class(-a.m), a.e}; }
Dyadic operator-(const Dyadic& a, const Dyadic& b) { return a + (-b); }
Dyadic operator*(const Dyadic& a, const Dyadic& b) { return {mpz_class(a.m * b.m), a.e + b.e}; }

// num / den for dyadics, den > 0, as a fraction of integers n / d (d > 0).
struct Fraction {
  mpz_class n, d;
};
Fraction fraction(const Dyadic& num, const Dyadic& den) {
  Fraction f{num.m, den.m};
  const long e = num.e - den.e;
  if (e >= 0) {
    f.n <<= static_cast<mp_bitcnt_t>(e);
  } else {
    f.d <<= static_cast<mp_bitcnt_t>(-e);
  }
  return f;
}

// --- What a dyadic can tell (filter.hpp answers for intervals) ------------------------
std::optional<int> sign_of(const Dyadic& x) { return sgn(x.m); }

// floor(log2 |num / den|) for num != 0, den > 0 (exactly known to be).
std::optional<int> bucket_of(const Dyadic& num, const Dyadic& den) {
  // 2^(bn-1) <= |n| < 2^bn and 2^(bd-1) <= d < 2^bd: log2(|n| / d) is in (b-1, b+1).
  const mpz_class n = abs(num.m);
  const mpz_class& d = den.m;
  const long b = static_cast<long>(mpz_sizeinbase(n.get_mpz_t(), 2)) -
                 static_cast<long>(mpz_sizeinbase(d.get_mpz_t(), 2));
  const bool below = b >= 0 ? n < mpz_class(d << static_cast<mp_bitcnt_t>(b))
                            : mpz_class(n << static_cast<mp_bitcnt_t>(-b)) < d;
  return static_cast<int>((below ? b - 1 : b) + num.e - den.e);
}

// num / den for display.
double approx(const Dyadic& num, const Dyadic& den) {
  long en, ed;
  const double fn = mpz_get_d_2exp(&en, num.m.get_mpz_t());
  const double fd = mpz_get_d_2exp(&ed, den.m.get_mpz_t());
  const long e = std::clamp(en - ed + num.e - den.e, -100000L, 100000L);
  return std::ldexp(fn / fd, static_cast<int>(e));
}

// --- The exact quantities (sphere_verdict.hpp) ---------------------------------------
template <class N>
struct Quantities {
  N a, h, k, r2;
  N delta;  // h^2 - a k = a^2 Z
};

template <class N>
Quantities<N> quantities(const geom::Ray<double>& ray, const geom::Sphere<double>& sphere) {
  const Vec3<N> u = lift<N>(ray.direction);
  const Vec3<N> f = input_difference(lift<N>(ray.origin), lift<N>(sphere.centre));
  Quantities<N> q;
  q.a = dot(u, u);
  q.h = dot(u, f);
  q.r2 = N(sphere.radius) * N(sphere.radius);
  q.k = dot(f, f) - q.r2;
  q.delta = q.h * q.h - q.a * q.k;
  return q;
}

// delta = h^2 - a k in Lagrange's form, a r^2 - |u x f|^2 (|u|^2 |f|^2 = (u.f)^2 + |u x f|^2),
// in F with a bound on its error: u x f by magnitudes (Static), the rest with a running
// bound (Bounded), whose |u x f|^2 is off by about 2 |u x f| e rather than by the magnitude
// |u|^2 |f|^2. For a hit, |u x f| <= |u| r: the error is about 4 u_F |u|^2 r |f|, a fraction
// 4 u_F |f| / r of a r^2, where h^2 - a k loses (|f| / r)^2 to cancellation; the roots
// X -+ sqrt(Z) ~ |f| / |u| are then within a few u_F of themselves, however far the origin.
// Inputs liftable (bounded.hpp).
template <class F>
bounded::Bounded<F> lagrange_delta(const geom::Ray<double>& ray,
                                   const geom::Sphere<double>& sphere) {
  using S = bounded::Static<F>;
  const Vec3<S> u = lift<S>(ray.direction);
  const Vec3<S> f = input_difference(lift<S>(ray.origin), lift<S>(sphere.centre));
  const Vec3<S> w = geom::cross(u, f);
  const auto b = [](const S& x) { return bounded::bounded(x); };
  const auto w2 = b(w.x) * b(w.x) + b(w.y) * b(w.y) + b(w.z) * b(w.z);
  const S r(sphere.radius);
  return b(dot(u, u)) * b(r * r) - w2;
}
// Of two enclosures of one value, the narrower.
template <class F>
bounded::Bounded<F> narrower(const bounded::Bounded<F>& x, const bounded::Bounded<F>& y) {
  return y.e < x.e ? y : x;
}

// Which value a t (or the other root) is.
enum class Root { none, zero, x, twice_x, near, far };  // near X - sqrt(Z), far X + sqrt(Z)

struct Plan {
  Root t = Root::none, other = Root::none;
};

// The decision procedure (first match, sphere_verdict.hpp) for a non-degenerate
// case; false when N cannot settle it. `out` must be freshly constructed.
template <class N>
bool resolve(const Quantities<N>& q, SphereVerdict& out, Plan& plan) {
  const auto s_delta = sign_of(q.delta);  // sign of D (a r^2 > 0)
  if (!s_delta) return false;
  const N ar2 = q.a * q.r2;  // D = delta / (a r^2)
  if (*s_delta < 0) {
    const auto b = bucket_of(q.delta, ar2);
    if (!b) return false;
    out.decision = Decision::miss;
    out.margin_bucket = *b;
    out.margin = -std::abs(approx(q.delta, ar2));
    return true;
  }
  const auto s_k = sign_of(q.k);  // sign of O = k / r^2
  if (!s_k) return false;
  if (*s_k == 0) {
    out.decision = Decision::boundary;
    out.boundary = BoundaryKind::origin;
    plan = {Root::zero, Root::twice_x};  // roots 0 and -2h/a = 2X
    return true;
  }
  if (*s_k < 0) {  // inside: the far root (D > 0 here, since h^2 - a k > 0)
    const auto b = bucket_of(q.k, q.r2);
    if (!b) return false;
    out.decision = Decision::hit;
    out.root = 2;
    out.margin_bucket = *b;
    out.margin = std::abs(approx(q.k, q.r2));
    plan = {Root::far, Root::near};
    return true;
  }
  // h's sign matters only outside.
  const auto s_h = sign_of(q.h);
  if (!s_h) return false;
  if (*s_delta == 0) {
    plan.other = Root::x;
    if (*s_h < 0) {
      out.decision = Decision::boundary;
      out.boundary = BoundaryKind::tangent;
      plan.t = Root::x;
      return true;
    }
    const auto b = bucket_of(q.k, q.r2);
    if (!b) return false;
    out.decision = Decision::miss;  // tangent behind the origin
    out.margin_bucket = *b;
    out.margin = -std::abs(approx(q.k, q.r2));
    return true;
  }
  if (*s_h < 0) {  // outside, approaching: the near root; min(D, O) has the min bucket
    const auto bd = bucket_of(q.delta, ar2), bo = bucket_of(q.k, q.r2);
    if (!bd || !bo) return false;
    out.decision = Decision::hit;
    out.root = 1;
    out.margin_bucket = std::min(*bd, *bo);
    out.margin = std::min(approx(q.delta, ar2), approx(q.k, q.r2));
    plan = {Root::near, Root::far};
    return true;
  }
  // Outside, receding: both roots are negative. The contract names no "other" root
  // here; we give the far one, X + sqrt(Z), the root nearest t = 0 (the one a t > 0
  // test would mistake).
  const auto b = bucket_of(q.k, q.r2);
  if (!b) return false;
  out.decision = Decision::miss;
  out.margin_bucket = *b;
  out.margin = -approx(q.k, q.r2);
  plan.other = Root::far;
  return true;
}

template <class F>
Quantities<bounded::Bounded<F>> bounded_quantities(const Quantities<bounded::Static<F>>& q) {
  using bounded::bounded;
  return {bounded(q.a), bounded(q.h), bounded(q.k), bounded(q.r2), bounded(q.delta)};
}

// Whether the origin is over n radii from the centre (|f|^2 > n^2 r^2, by q's magnitude of
// f.f + r^2): only there does Lagrange's delta gain enough over h^2 - a k to be worth its
// cost (near the sphere, or inside, what is left open is left open by k or by a small
// discriminant, which it does not help). Measured (bench/oracle_bench, sphere classes):
// rounding roots gains from 2 radii on, deciding from about 8.
inline bool is_far(const Quantities<bounded::Static<double>>& q, double n) {
  return q.k.m > (n * n + 1) * q.r2.v;
}

// Where resolve on q (doubles with their magnitudes) is left open: the decision again with
// Lagrange's delta, which far from the centre is settled where h^2 - a k cancels. Kept out
// of line, off the path of the cases q settles. `out` and `plan` are made afresh; `qf`
// keeps the quantities (for the float roots) when it decides.
[[gnu::noinline]] bool resolve_far(const geom::Ray<double>& ray, const geom::Sphere<double>& sphere,
                                   const Quantities<bounded::Static<double>>& q, SphereVerdict& out,
                                   Plan& plan,
                                   std::optional<Quantities<bounded::Bounded<double>>>& qf) {
  out = fresh<SphereVerdict>();
  plan = {};
  Quantities<bounded::Bounded<double>> b = bounded_quantities(q);
  b.delta = narrower(b.delta, lagrange_delta<double>(ray, sphere));
  if (!resolve(b, out, plan)) return false;
  qf.emplace(b);
  return true;
}

// --- Roots from the enclosures --------------------------------------------------------
// On intervals (under directed rounding) or error-bounded doubles and long doubles (to
// nearest, bounded.hpp). The cancelling root (sign(X) = -s) as (X^2 - Z) / (X - s sqrt(Z)),
// with X^2 - Z = k / a: no cancellation left. X, sqrt(Z) and k / a are made once for both
// roots (under the same rounding mode as the calls).
template <class N>
class RootEnclosures {
 public:
  explicit RootEnclosures(const Quantities<N>& q) : q_(q), x_(-q.h / q.a) {}

  N operator()(Root which) {
    switch (which) {
      case Root::none:
      case Root::zero: return N(0.0);
      case Root::x: return x_;
      case Root::twice_x: return 2 * x_;
      case Root::near:
      case Root::far: break;
    }
    const int s = which == Root::far ? 1 : -1;
    if (!sqrt_z_) {
      using CGAL::sqrt;
      sqrt_z_ = sqrt(q_.delta) / q_.a;
    }
    const int sx = sign_of(x_).value_or(0);
    if (sx == 0 || sx == s) return x_ + s * *sqrt_z_;
    if (!k_over_a_) k_over_a_ = q_.k / q_.a;
    return *k_over_a_ / (x_ - s * *sqrt_z_);
  }

 private:
  const Quantities<N>& q_;
  N x_;
  std::optional<N> sqrt_z_, k_over_a_;
};

// --- Roots, exactly -------------------------------------------------------------------
// X = -h / a and Z = delta / a^2 (Z >= 0).
class ExactRoots {
 public:
  explicit ExactRoots(const Quantities<Dyadic>& q) : surd_(make_surd(q)) {}

  const QuadraticSurd& surd() const { return surd_; }

  double to_double(Root which) const {
    switch (which) {
      case Root::none: return nan_double;
      case Root::zero: return 0.0;
      case Root::x: return surd_.to_double(1);  // Z = 0
      case Root::twice_x: return round_to_double(mpq_class(2 * surd_.x()));
      case Root::near: return surd_.to_double(-1);
      case Root::far: return surd_.to_double(1);
    }
    return nan_double;
  }
  float to_float(Root which) const {
    switch (which) {
      case Root::none: return nan_float;
      case Root::zero: return 0.0f;
      case Root::x: return surd_.to_float(1);
      case Root::twice_x: return round_to_float(mpq_class(2 * surd_.x()));
      case Root::near: return surd_.to_float(-1);
      case Root::far: return surd_.to_float(1);
    }
    return nan_float;
  }

 private:
  static QuadraticSurd make_surd(const Quantities<Dyadic>& q) {
    Fraction x = fraction(-q.h, q.a), z = fraction(q.delta, q.a * q.a);
    return QuadraticSurd(std::move(x.n), std::move(x.d), std::move(z.n), std::move(z.d));
  }
  QuadraticSurd surd_;
};

// --- The fixed-point ring ------------------------------------------------------------
// Where the inputs span at most fixed::max_span bits, a, h, k, r^2 and h^2 - a k are exact
// integers on one scale 2^E (fixed_ring.hpp: 2 limbs in, 9 at most for the discriminant):
// they decide what the double filters left open, exactly (every quotient the procedure
// reads is of two quantities of one degree, so the scale cancels), and they round the
// roots exactly. Mpzf takes only the cases that do not fit.
struct FixedQuantities {
  Quantities<fixed::Int> q;
  fixed::Int ak;  // a k = h^2 - delta, which the roots' quick test reads (made once here)
};
std::optional<FixedQuantities> fixed_quantities(const geom::Ray<double>& ray,
                                                const geom::Sphere<double>& sphere) {
  fixed::Scale scale;
  for (const auto* v : {&ray.origin, &ray.direction, &sphere.centre})
    for (std::size_t i = 0; i < 3; ++i) scale.add((*v)[i]);
  scale.add(sphere.radius);
  if (!scale.fits()) return std::nullopt;
  // On fixed-width integers (fixed::Exact), then as Ints.
  const auto u = scale.lift(ray.direction);
  const auto f = fixed::difference(scale.lift(ray.origin), scale.lift(sphere.centre));
  const auto r = scale.lift(sphere.radius);
  const auto a = fixed::dot(u, u);
  const auto h = fixed::dot(u, f);
  const auto r2 = r * r;
  const auto k = fixed::dot(f, f) - r2;
  const auto ak = a * k;
  return FixedQuantities{{fixed::to_int(a), fixed::to_int(h), fixed::to_int(k), fixed::to_int(r2),
                          fixed::to_int(h * h - ak)},
                         fixed::to_int(ak)};
}
// A root correctly rounded, exactly: X + s sqrt(Z) = (-h + s sqrt(delta)) / a, with
// (-h)^2 - delta = a k. nullopt only where the result is not a normal T well inside the
// range (or a product would not fit): Mpzf and the dyadics take it then.
template <class T>
std::optional<T> fixed_root(const FixedQuantities& f, Root which) {
  const Quantities<fixed::Int>& q = f.q;
  switch (which) {
    case Root::none: return std::nullopt;
    case Root::zero: return T(0);
    case Root::x: return fixed::rounded_quotient<T>(-q.h, q.a);
    case Root::twice_x: return fixed::rounded_quotient<T>(-(q.h + q.h), q.a);
    case Root::near: return fixed::rounded_surd<T>(-q.h, -1, q.delta, q.a, f.ak);
    case Root::far: return fixed::rounded_surd<T>(-q.h, 1, q.delta, q.a, f.ak);
  }
  return std::nullopt;
}

// --- Roots on the ring --------------------------------------------------------------
// X + s sqrt(Z) = (-h + s sqrt(delta)) / a, correctly rounded from the exact ring values;
// nullopt where the ring cannot round it (filter.hpp: subnormal or huge results).
template <class T>
std::optional<T> ring_root(const Quantities<Ring>& q, Root which) {
  switch (which) {
    case Root::none: return std::nullopt;
    case Root::zero: return T(0);
    case Root::x: return rounded_quotient<T>(-q.h, q.a);
    case Root::twice_x: return rounded_quotient<T>(-(q.h + q.h), q.a);
    case Root::near: return rounded_surd<T>(-q.h, -1, q.delta, q.a);
    case Root::far: return rounded_surd<T>(-q.h, 1, q.delta, q.a);
  }
  return std::nullopt;
}

// The double roots' long double quantities: the same polynomials as q, bounded by q's
// magnitudes and depths (the double magnitude is within 2^-45 of the exact one).
Quantities<bounded::Bounded<long double>> long_double_quantities(
    const geom::Ray<double>& ray, const geom::Sphere<double>& sphere,
    const Quantities<bounded::Static<double>>& q) {
  const Quantities<long double> l = quantities<long double>(ray, sphere);
  const auto at = [](long double x, const bounded::Static<double>& t) {
    constexpr long double slack = bounded::up<long double> * bounded::up<long double>;
    return bounded::Bounded<long double>{
        x, t.d == 0 ? 0.0L : t.m * (t.d * bounded::unit<long double> * slack)};
  };
  return {at(l.a, q.a), at(l.h, q.h), at(l.k, q.k), at(l.r2, q.r2), at(l.delta, q.delta)};
}

// Whether every input may be lifted into the error-bounded types (bounded::liftable).
bool liftable_case(const geom::Ray<double>& ray, const geom::Sphere<double>& sphere) {
  const auto &o = ray.origin, &u = ray.direction, &c = sphere.centre;
  for (const double x : {o.x, o.y, o.z, u.x, u.y, u.z, c.x, c.y, c.z, sphere.radius})
    if (!bounded::liftable(x)) return false;
  return true;
}

// The common case in one straight pass, before the staged filter: decided on doubles with
// their magnitudes, float roots from error-bounded doubles, double roots from error-bounded
// long doubles. `undecided`: the decision is left open (out is to be made afresh);
// `open_roots`: decided, with the roots `missing` flags (t double, t float, other double,
// other float) left to round.
enum class Quick { done, undecided, open_roots };
[[gnu::noinline]] Quick quick_verdict(const geom::Ray<double>& ray,
                                      const geom::Sphere<double>& sphere, const Request& request,
                                      SphereVerdict& out, Plan& plan, bool (&missing)[4],
                                      bool (&far)[2]) {
  if (!liftable_case(ray, sphere)) return Quick::undecided;
  const auto q = quantities<bounded::Static<double>>(ray, sphere);
  far[0] = is_far(q, 2);  // for the roots
  far[1] = is_far(q, 8);  // for the decision
  if (!resolve(q, out, plan)) return Quick::undecided;
  bool open = false;
  // `surds`: whether the roots X -+ sqrt(Z) are tried here. Where k or delta has cancelled,
  // F's enclosure of them (errors near u_F of the magnitudes m) is too wide to round most:
  // the cancelling root reads k / a, off by about u_F m_k / |k| of itself, and both read
  // sqrt(delta), which makes a relative error about u_F sqrt(m_delta / |delta|) of the root.
  // They are left to the later stages at once where that passes 2^(c - 64) (double roots on
  // long doubles, c = 10) or 2^(c - 53) (float roots on doubles, c = 27), beyond which about
  // half would still round; the other roots, 0, X and 2X, read neither.
  const auto cancelled = [&](double c) {
    return std::abs(q.k.v) * c < q.k.m || std::abs(q.delta.v) * (c * c) < q.delta.m;
  };
  const auto round = [&]<class T>(auto& roots, bool surds, T& t, T& other, bool& t_missing,
                                  bool& other_missing) {
    const auto one = [&](Root which, T& value, bool& miss) {
      if (which == Root::none) return;
      const std::optional<T> r = surds || (which != Root::near && which != Root::far)
                                     ? bounded::rounded<T>(roots(which))
                                     : std::nullopt;
      if (r)
        value = *r;
      else
        open = miss = true;
    };
    one(plan.t, t, t_missing);
    one(plan.other, other, other_missing);
  };
  if (request.t_float) {
    const Quantities<bounded::Bounded<double>> b = bounded_quantities(q);
    RootEnclosures<bounded::Bounded<double>> roots(b);
    round(roots, !cancelled(0x1p27), out.t_float, out.other_float, missing[1], missing[3]);
  }
  if (request.t_double) {
    const Quantities<bounded::Bounded<long double>> l = long_double_quantities(ray, sphere, q);
    RootEnclosures<bounded::Bounded<long double>> roots(l);
    round(roots, !cancelled(0x1p10), out.t_double, out.other_double, missing[0], missing[2]);
  }
  return open ? Quick::open_roots : Quick::done;
}

// k = |o - c|^2 - r^2 exactly on the fixed-point ring (fixed_ring.hpp), over the scale of o,
// c and r alone, carried to a long double within 2^-63 of itself (exactly 0 where k is);
// nullopt where those inputs span more than fixed::max_span bits. Inputs liftable.
std::optional<bounded::Bounded<long double>> exact_k(const geom::Ray<double>& ray,
                                                     const geom::Sphere<double>& sphere) {
  fixed::Scale scale;
  for (const auto* v : {&ray.origin, &sphere.centre})
    for (std::size_t i = 0; i < 3; ++i) scale.add((*v)[i]);
  scale.add(sphere.radius);
  if (!scale.fits()) return std::nullopt;
  const auto f = fixed::difference(scale.lift(ray.origin), scale.lift(sphere.centre));
  const auto r = scale.lift(sphere.radius);
  const fixed::Int k = fixed::to_int(fixed::dot(f, f) - r * r);
  // k is an integer times 2^(2E); the inputs are liftable (in [2^-100, 2^100] or zero), so
  // -153 <= E <= 100 and 2^(2E) is within pow2l's exact range.
  const long double v = fixed::approx(k) * fixed::pow2l(2 * scale.exponent());
  return bounded::Bounded<long double>{v, std::abs(v) * 0x1p-62L};
}

// The quantities on double words (double_word.hpp), carried to long doubles: a, h, r^2 and k
// exact but for 2^-100 or so of their magnitudes, delta of h^2's and a k's. Where k cancels
// (an origin on or near the surface: the near root ~ k / 2h, and the decision's sign and
// bucket of O) or delta does (a grazing ray: sqrt(Z), and D), the long doubles of
// long_double_quantities keep 64 bits of the magnitude and so none or few of the value;
// these keep about 100 of the magnitude. `lagrange`: delta also in Lagrange's form (far
// origins, where h^2 and a k are huge beside it). Where k is left wider than 2^-60 of itself
// (an origin within about 2^-40 of the surface, whose near root ~ k / 2h needs k to that), k
// is taken exactly instead (exact_k). Inputs liftable.
Quantities<bounded::Bounded<long double>> word_quantities(const geom::Ray<double>& ray,
                                                          const geom::Sphere<double>& sphere,
                                                          bool lagrange) {
  using bounded::to_long_double;
  const Quantities<bounded::BoundedWord> w = quantities<bounded::BoundedWord>(ray, sphere);
  Quantities<bounded::Bounded<long double>> q{to_long_double(w.a), to_long_double(w.h),
                                              to_long_double(w.k), to_long_double(w.r2),
                                              to_long_double(w.delta)};
  if (!(q.k.e <= 0x1p-60L * std::abs(q.k.v)))
    if (const std::optional<bounded::Bounded<long double>> k = exact_k(ray, sphere)) q.k = *k;
  if (lagrange) q.delta = narrower(q.delta, lagrange_delta<long double>(ray, sphere));
  return q;
}

// The roots on error-bounded long doubles, made on first need, for the stages after
// quick_verdict: an interval's enclosure of a root is a few ulps of a double wide and so
// rounds a double only where the root is exact, where long doubles settle all but about one
// in a thousand. Their quantities: `plain` as long_double_quantities makes them,
// `lagrange` with delta also in Lagrange's form (far origins), `words` from double words
// (word_quantities, with Lagrange's delta too where `lagrange`). nullopt where an input is
// not liftable or the bound leaves the rounding open.
class LongDoubleRoots {
 public:
  LongDoubleRoots(const geom::Ray<double>& ray, const geom::Sphere<double>& sphere, bool lagrange,
                  bool words = false)
      : ray_(ray), sphere_(sphere), lagrange_(lagrange), words_(words) {}

  template <class T>
  std::optional<T> operator()(Root which) {
    if (!roots_) {
      if (!liftable_case(ray_, sphere_)) return std::nullopt;
      if (words_) {
        q_ = word_quantities(ray_, sphere_, lagrange_);
      } else {
        q_ = long_double_quantities(ray_, sphere_,
                                    quantities<bounded::Static<double>>(ray_, sphere_));
        if (lagrange_) q_.delta = narrower(q_.delta, lagrange_delta<long double>(ray_, sphere_));
      }
      roots_.emplace(q_);
    }
    return bounded::rounded<T>((*roots_)(which));
  }

 private:
  const geom::Ray<double>& ray_;
  const geom::Sphere<double>& sphere_;
  bool lagrange_, words_;
  Quantities<bounded::Bounded<long double>> q_;
  std::optional<RootEnclosures<bounded::Bounded<long double>>> roots_;
};

// What quick_verdict left of the roots (`missing`: t double, t float, other double, other
// float), from `roots`: their flags are cleared where it settles them.
void round_missing(LongDoubleRoots& roots, const Plan& plan, SphereVerdict& out,
                   bool (&missing)[4]) {
  const auto round = [&]<class T>(Root which, T& value, bool& miss) {
    if (!miss) return;
    if (const std::optional<T> r = roots.template operator()<T>(which)) {
      value = *r;
      miss = false;
    }
  };
  round(plan.t, out.t_double, missing[0]);
  round(plan.t, out.t_float, missing[1]);
  round(plan.other, out.other_double, missing[2]);
  round(plan.other, out.other_float, missing[3]);
}

// What quick_verdict left of the roots, from long doubles with delta in Lagrange's form
// where the origin is far (lagrange_delta), then from double words (word_quantities). Out
// of line, off the common path.
[[gnu::noinline]] void round_beyond_quick(const geom::Ray<double>& ray,
                                          const geom::Sphere<double>& sphere, const Plan& plan,
                                          bool far, SphereVerdict& out, bool (&missing)[4]) {
  const auto any = [&] { return missing[0] || missing[1] || missing[2] || missing[3]; };
  if (far) {
    LongDoubleRoots roots(ray, sphere, true);
    round_missing(roots, plan, out, missing);
  }
  if (any()) {
    LongDoubleRoots roots(ray, sphere, far, true);
    round_missing(roots, plan, out, missing);
  }
}

// The decision and the roots on double words (word_quantities), for what quick_verdict and
// the far-origin stage left open; false where they leave the decision open. Out of line.
[[gnu::noinline]] bool resolve_on_words(const geom::Ray<double>& ray,
                                        const geom::Sphere<double>& sphere, bool far,
                                        Quantities<bounded::Bounded<long double>>& q,
                                        SphereVerdict& out, Plan& plan) {
  out = fresh<SphereVerdict>();
  plan = {};
  q = word_quantities(ray, sphere, far);
  if (resolve(q, out, plan)) return true;
  out = fresh<SphereVerdict>();
  return false;
}

// judge_sphere into `out` (freshly made): the common case (quick_verdict) writes the
// caller's return value in place; a verdict made and then moved costs the common case a
// fifth of its time (the move's stores and loads of the verdict's strings stall).
void judge_into(const geom::Ray<double>& ray, const geom::Sphere<double>& sphere,
                const Request& request, SphereVerdict& out) {
  const auto& u = ray.direction;
  if (sphere.radius == 0 || (u.x == 0 && u.y == 0 && u.z == 0)) {
    out = degenerate<SphereVerdict>(request);
    return;
  }
  if (!request.exact_strings) {
    const auto &o = ray.origin, &c = sphere.centre;
    if (const int k = rescaling({o.x, o.y, o.z, u.x, u.y, u.z, c.x, c.y, c.z, sphere.radius})) {
      judge_into({rescaled(o, k), rescaled(u, k)}, {rescaled(c, k), std::ldexp(sphere.radius, -k)},
                 request, out);
      return;
    }
  }

  // Rounds what `quick` left of the roots `plan` names (`missing`: t double, t float, other
  // double, other float) on the ring (`known`, or made once, on first need), else from the
  // dyadics. Returns the last stage used. Apart from `finish` below so that its lazily made
  // state (GCC zero-fills an empty std::optional's storage, PR 86173) costs nothing when
  // the filter has rounded everything.
  const auto finish_exactly = [&](SphereVerdict& v, const Plan& plan, const bool(&missing)[4],
                                  const Quantities<Ring>* known, const FixedQuantities* fixed_q) {
    Stage stage = Stage::ring;
    std::optional<Quantities<Ring>> made;
    std::optional<ExactRoots> exact;
    std::optional<FixedQuantities> fixed_made;
    bool fixed_tried = fixed_q != nullptr;
    const auto exactly = [&]<class T>(Root which) -> T {
      if (!fixed_tried) {
        fixed_tried = true;
        if (auto f = fixed_quantities(ray, sphere)) fixed_q = &fixed_made.emplace(*f);
      }
      if (fixed_q)
        if (const std::optional<T> r = fixed_root<T>(*fixed_q, which)) return *r;
      if (!known) known = &made.emplace(quantities<Ring>(ray, sphere));
      if (const std::optional<T> r = ring_root<T>(*known, which)) return *r;
      stage = Stage::rational;
      if (!exact) exact.emplace(quantities<Dyadic>(ray, sphere));
      if constexpr (std::is_same_v<T, float>) {
        return exact->to_float(which);
      } else {
        return exact->to_double(which);
      }
    };
    if (missing[0]) v.t_double = exactly.template operator()<double>(plan.t);
    if (missing[1]) v.t_float = exactly.template operator()<float>(plan.t);
    if (missing[2]) v.other_double = exactly.template operator()<double>(plan.other);
    if (missing[3]) v.other_float = exactly.template operator()<float>(plan.other);
    return stage;
  };
  // The common case straight (quick_verdict), and the roots it leaves: Lagrange's long
  // doubles, then exactly. Only a decision it leaves open goes to the staged filter below.
  bool far[2] = {};  // is_far for the roots and for the decision, as quick_verdict found
  if (!request.exact_strings && request.from == Stage::interval) {
    SphereVerdict& v = out;
    Plan plan;
    bool missing[4] = {};
    const Quick quick = quick_verdict(ray, sphere, request, v, plan, missing, far);
    if (quick != Quick::undecided) {
      Stage stage = Stage::interval;
      if (quick == Quick::open_roots) {
        round_beyond_quick(ray, sphere, plan, far[0], v, missing);
        if (missing[0] || missing[1] || missing[2] || missing[3])
          stage = finish_exactly(v, plan, missing, nullptr, nullptr);
      }
      v.filter_decided = stage == Stage::interval;
      v.decided_by = Stage::interval;
      v.rounded_by = stage;
      return;
    }
  }

  // Rounds the roots `plan` names: by quick.operator()<T>(root) where that settles it (a
  // filter's enclosure), else exactly. Returns the last stage used.
  const auto finish = [&](SphereVerdict& v, const Plan& plan, auto&& quick,
                          const Quantities<Ring>* known = nullptr,
                          const FixedQuantities* fixed_q = nullptr) {
    bool missing[4] = {};
    bool any = false;
    const auto rounded = [&]<class T>(Root which, T& out, bool& miss) {
      if (const std::optional<T> r = quick.template operator()<T>(which))
        out = *r;
      else
        any = miss = true;
    };
    if (plan.t != Root::none) {
      if (request.t_double) rounded(plan.t, v.t_double, missing[0]);
      if (request.t_float) rounded(plan.t, v.t_float, missing[1]);
    }
    if (plan.other != Root::none) {
      if (request.t_double) rounded(plan.other, v.other_double, missing[2]);
      if (request.t_float) rounded(plan.other, v.other_float, missing[3]);
    }
    return any ? finish_exactly(v, plan, missing, known, fixed_q) : Stage::interval;
  };
  // The roots from the intervals' enclosures (made under directed rounding, read after).
  const auto finish_on_intervals = [&](SphereVerdict& v, const Plan& plan,
                                       const Quantities<Interval>& qi,
                                       const Quantities<Ring>* known = nullptr) {
    Interval enclosure[2];  // of plan.t and plan.other
    {
      CGAL::Protect_FPU_rounding<true> protect;
      RootEnclosures<Interval> roots(qi);
      if (plan.t != Root::none) enclosure[0] = roots(plan.t);
      if (plan.other != Root::none) enclosure[1] = roots(plan.other);
    }
    // Then, for what the enclosure leaves, long doubles (double roots) and double words.
    LongDoubleRoots long_doubles(ray, sphere, far[0]), words(ray, sphere, far[0], true);
    const auto quick = [&]<class T>(Root which) -> std::optional<T> {
      const Interval& i = enclosure[which == plan.t ? 0 : 1];
      if constexpr (std::is_same_v<T, float>) {
        if (const std::optional<float> r = as_float(i)) return r;
      } else {
        if (const std::optional<double> r = as_double(i)) return r;
        if (const std::optional<double> r = long_doubles.template operator()<double>(which))
          return r;
      }
      return words.template operator()<T>(which);
    };
    return finish(v, plan, quick, known);
  };

  // Reached where quick_verdict could not decide, for far origins only (is_far): the
  // decision again on error-bounded doubles with Lagrange's delta, the float roots from
  // those, else (and the double roots) from long doubles with Lagrange's delta; the roots
  // they leave go straight to the ring (intervals would not round them either).
  const auto on_bounded = [&](SphereVerdict& v) -> std::optional<Stage> {
    using bounded::Bounded;
    using bounded::Static;
    if (!far[1]) return std::nullopt;  // also where an input was not liftable
    Plan plan;
    const auto q = quantities<Static<double>>(ray, sphere);
    std::optional<Quantities<Bounded<double>>> qf;
    if (!resolve_far(ray, sphere, q, v, plan, qf)) return std::nullopt;
    std::optional<RootEnclosures<Bounded<double>>> rf;
    LongDoubleRoots long_doubles(ray, sphere, true);
    const auto quick = [&]<class T>(Root which) -> std::optional<T> {
      if constexpr (std::is_same_v<T, float>) {
        if (!rf) rf.emplace(*qf);
        if (const auto r = bounded::rounded<float>((*rf)(which))) return r;
      }
      return long_doubles.template operator()<T>(which);
    };
    return finish(v, plan, quick);
  };

  // Reached where quick_verdict and on_bounded could not decide (never for a request that
  // starts later, where quick_verdict did not run): the decision and the roots on double
  // words; the roots they leave go straight to the ring.
  const auto on_words = [&](SphereVerdict& v) -> std::optional<Stage> {
    if (request.exact_strings || request.from != Stage::interval || !liftable_case(ray, sphere))
      return std::nullopt;
    Plan plan;
    Quantities<bounded::Bounded<long double>> q;
    if (!resolve_on_words(ray, sphere, far[0], q, v, plan)) return std::nullopt;
    RootEnclosures<bounded::Bounded<long double>> roots(q);
    const auto quick = [&]<class T>(Root which) { return bounded::rounded<T>(roots(which)); };
    return finish(v, plan, quick);
  };

  const auto on_intervals = [&](SphereVerdict& v) -> std::optional<Stage> {
    if (const std::optional<Stage> stage = on_bounded(v)) return stage;
    v = fresh<SphereVerdict>();
    Plan plan;
    Quantities<Interval> q;
    bool decided;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      q = quantities<Interval>(ray, sphere);
      decided = resolve(q, v, plan);
    }
    if (decided) return finish_on_intervals(v, plan, q);
    return on_words(v);
  };

  // The quantities exact on the ring, enclosed an ulp wide, decided again: on the
  // fixed-point ring where the case fits, else on Mpzf.
  const auto on_ring = [&](SphereVerdict& v) -> std::optional<Stage> {
    if (const std::optional<FixedQuantities> f = fixed_quantities(ray, sphere)) {
      Plan plan;
      if (resolve(f->q, v, plan)) {
        const auto quick = [&]<class T>(Root which) { return fixed_root<T>(*f, which); };
        return std::max(Stage::ring, finish(v, plan, quick, nullptr, &*f));
      }
      v = fresh<SphereVerdict>();
    }
    const Quantities<Ring> ring = quantities<Ring>(ray, sphere);
    const Quantities<Interval> q{enclosure(ring.a), enclosure(ring.h), enclosure(ring.k),
                                 enclosure(ring.r2), enclosure(ring.delta)};
    Plan plan;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      if (!resolve(q, v, plan)) return std::nullopt;
    }
    return std::max(Stage::ring, finish_on_intervals(v, plan, q, &ring));
  };

  const auto exactly = [&](SphereVerdict& v) {
    Plan plan;
    const auto q = quantities<Dyadic>(ray, sphere);
    resolve(q, v, plan);
    if (plan.other == Root::none) return;  // Z >= 0 (every t has an other root)
    const ExactRoots roots(q);
    if (plan.t != Root::none && request.t_double) v.t_double = roots.to_double(plan.t);
    if (plan.t != Root::none && request.t_float) v.t_float = roots.to_float(plan.t);
    if (request.t_double) v.other_double = roots.to_double(plan.other);
    if (request.t_float) v.other_float = roots.to_float(plan.other);
    if (request.exact_strings) {
      v.x_exact = roots.surd().x().get_str();
      v.z_exact = roots.surd().z().get_str();
    }
  };
  out = filtered<SphereVerdict>(request, on_intervals, on_ring, exactly);
}

}  // namespace

SphereVerdict judge_sphere(const geom::Ray<double>& ray, const geom::Sphere<double>& sphere,
                           const Request& request) {
  SphereVerdict v = fresh<SphereVerdict>();
  judge_into(ray, sphere, request, v);
  return v;
}

}  // namespace rayrobust::oracle
