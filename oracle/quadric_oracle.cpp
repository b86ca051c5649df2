// The primary ray-quadric oracle. One decision procedure, `resolve`, is written once
// over a number type N and run in three stages (filter.hpp): on CGAL::Interval_nt (the
// filter); where an interval cannot settle a sign or a margin bucket, on the quantities
// computed exactly on the ring (CGAL::Mpzf) and enclosed an ulp wide; and only where
// those leave it open, on GMP rationals. Roots are rounded from the intervals when both
// ends agree (floats, or exact point intervals), else on the ring by exact signs at the
// rounding midpoints (filter::rounded_quotient, rounded_surd), else, for subnormal or
// huge roots, exactly (QuadraticSurd for X -+ sqrt(Z), MPFR for rationals). Contract in
// oracle/quadric_verdict.hpp.
#include "oracle/quadric_oracle.hpp"

#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"

namespace rayrobust::oracle {
namespace {

using namespace filter;

// num / den for display. Unlike the other families, the exact path rounds to nearest
// (filter::approx truncates): kept, so that reported margins stay as they were.
double display(const Interval& num, const Interval& den) { return approx(num, den); }
double display(const mpq_class& num, const mpq_class& den) {
  return round_to_double(mpq_class(num / den));
}

// --- The exact quantities (quadric_verdict.hpp) --------------------------------------
template <class N>
struct Quantities {
  N a, b, c, disc;
  N s_a, s_b, s_c;  // sums of |monomials| of a, b and c
  N disc_scale;     // b^2 + 4 |a c|
};

template <class N>
Quantities<N> quantities(const geom::Ray<double>& ray, const geom::Quadric<double>& quadric) {
  const N px(ray.origin.x), py(ray.origin.y), pz(ray.origin.z);
  const N ux(ray.direction.x), uy(ray.direction.y), uz(ray.direction.z);
  const N A(quadric.A), B(quadric.B), C(quadric.C), D(quadric.D), E(quadric.E), F(quadric.F);
  const N G(quadric.G), H(quadric.H), J(quadric.J), K(quadric.K);
  Quantities<N> q;
  const N a_terms[] = {A * ux * ux, B * uy * uy, C * uz * uz,
                       D * ux * uy, E * ux * uz, F * uy * uz};
  const N b_terms[] = {2 * A * px * ux, 2 * B * py * uy, 2 * C * pz * uz, D * px * uy,
                       D * py * ux,     E * px * uz,     E * pz * ux,     F * py * uz,
                       F * pz * uy,     G * ux,          H * uy,          J * uz};
  const N c_terms[] = {A * px * px, B * py * py, C * pz * pz, D * px * py, E * px * pz,
                       F * py * pz, G * px,      H * py,      J * pz,      K};
  q.a = N(0);
  q.s_a = N(0);
  for (const N& t : a_terms) {
    q.a = q.a + t;
    q.s_a = q.s_a + magnitude(t);
  }
  q.b = N(0);
  q.s_b = N(0);
  for (const N& t : b_terms) {
    q.b = q.b + t;
    q.s_b = q.s_b + magnitude(t);
  }
  q.c = N(0);
  q.s_c = N(0);
  for (const N& t : c_terms) {
    q.c = q.c + t;
    q.s_c = q.s_c + magnitude(t);
  }
  const N four_ac = 4 * q.a * q.c;
  q.disc = q.b * q.b - four_ac;
  q.disc_scale = q.b * q.b + magnitude(four_ac);
  return q;
}

// Which value a t (or the other root) is.
enum class Root { none, zero, x, minus_b_over_a, linear, near, far };

struct Plan {
  Root t = Root::none, other = Root::none;
};

// A term of the margin, |x| / S_x: its exact bucket and a value for display. |O| =
// |c| / S_c is the origin's relative distance from the surface.
struct Term {
  int bucket;
  double value;
};

void set_margin(QuadricVerdict& out, int sign, int bucket, double value) {
  out.margin_bucket = bucket;
  out.margin = sign * std::abs(value);
}
void set_margin(QuadricVerdict& out, int sign, Term term) {
  set_margin(out, sign, term.bucket, term.value);
}

// |Q| = |a| / S_a, for a decision that turns with the sign of a (quadric_verdict.hpp):
// zero when a == 0 but S_a != 0; none when S_a == 0 (a vanishes monomial by monomial,
// under any rounding). nullopt: N cannot tell.
template <class N>
std::optional<std::optional<Term>> a_term(const Quantities<N>& q, int sa) {
  const auto s = sign_of(q.s_a);
  if (!s) return std::nullopt;
  if (*s == 0) return std::optional<Term>{};
  if (sa == 0) return std::optional<Term>{Term{zero_margin_bucket, 0.0}};
  const auto bq = bucket_of(q.a, q.s_a);
  if (!bq) return std::nullopt;
  return std::optional<Term>{Term{*bq, display(q.a, q.s_a)}};
}

// The margin's magnitude, `term` folded in when it is set and strictly smaller.
Term min_term(Term margin, const std::optional<Term>& term) {
  return term && term->bucket < margin.bucket ? *term : margin;
}

// a == 0, b != 0: the root -c / b; margin +-min(|O|, |L|), and for a miss |Q| too
// (zero unless S_a == 0: an a of either sign puts the far root ahead or behind).
template <class N>
bool resolve_linear(const Quantities<N>& q, int sb, int sc, Term o, const std::optional<Term>& qa,
                    QuadricVerdict& out, Plan& plan) {
  const auto bl = bucket_of(q.b, q.s_b);
  if (!bl) return false;
  const bool ahead = sb != sc;  // -c / b > 0
  out.decision = ahead ? Decision::hit : Decision::miss;
  out.root = ahead ? 1 : 0;
  const Term margin = o.bucket <= *bl ? o : Term{*bl, display(q.b, q.s_b)};
  set_margin(out, ahead ? 1 : -1, ahead ? margin : min_term(margin, qa));
  plan = ahead ? Plan{Root::linear, Root::none} : Plan{Root::none, Root::linear};
  return true;
}

// a != 0, c != 0, disc >= 0: the real roots against the origin. Every miss here, and a
// hit of root 2 unless b / a > 0, turns with the sign of a: margin terms |Q|.
template <class N>
bool resolve_real_roots(const Quantities<N>& q, int sa, int sb, int sc, bool tangent, Term o,
                        const std::optional<Term>& qa, QuadricVerdict& out, Plan& plan) {
  const int sx = -sb * sa;  // sign of X = -b / 2a
  if (tangent) {
    plan.other = Root::x;
    if (sx > 0) {
      out.decision = Decision::boundary;
      out.boundary = BoundaryKind::tangent;
      plan.t = Root::x;
      return true;
    }
    out.decision = Decision::miss;
    set_margin(out, -1, min_term(o, qa));
    return true;
  }
  if (sc * sa < 0) {  // a root on each side of the origin
    out.decision = Decision::hit;
    out.root = 2;
    set_margin(out, 1, sb * sa > 0 ? o : min_term(o, qa));
    plan = {Root::far, Root::near};
    return true;
  }
  if (sx > 0) {  // both roots ahead
    const auto bn = bucket_of(q.disc, q.disc_scale);
    if (!bn) return false;
    out.decision = Decision::hit;
    out.root = 1;
    set_margin(out, 1, *bn < o.bucket ? Term{*bn, display(q.disc, q.disc_scale)} : o);
    plan = {Root::near, Root::far};
    return true;
  }
  out.decision = Decision::miss;  // both roots behind
  set_margin(out, -1, min_term(o, qa));
  plan.other = Root::far;
  return true;
}

// The decision procedure (first match, quadric_verdict.hpp) once u != 0; false when N
// cannot settle it. `out` must be freshly constructed.
template <class N>
bool resolve(const Quantities<N>& q, QuadricVerdict& out, Plan& plan) {
  const auto sa = sign_of(q.a), sb = sign_of(q.b), sc = sign_of(q.c);
  if (!sa || !sb || !sc) return false;
  if (*sa == 0 && *sb == 0 && *sc == 0) {
    out.decision = Decision::boundary;
    out.boundary = BoundaryKind::coplanar;
    return true;
  }
  if (*sc == 0) {
    out.decision = Decision::boundary;
    out.boundary = BoundaryKind::origin;
    plan = {Root::zero, *sa != 0 ? Root::minus_b_over_a : Root::none};
    return true;
  }
  const auto bo = bucket_of(q.c, q.s_c);
  const auto qa = a_term(q, *sa);
  if (!bo || !qa) return false;
  const Term o{*bo, display(q.c, q.s_c)};
  if (*sa == 0 && *sb == 0) {
    // Nonzero b or a of the right sign would make a root ahead: zero unless S_b and S_a
    // are both zero.
    const auto sb_scale = sign_of(q.s_b);
    if (!sb_scale) return false;
    out.decision = Decision::miss;
    set_margin(out, -1, *sb_scale != 0 ? Term{zero_margin_bucket, 0.0} : min_term(o, *qa));
    return true;
  }
  if (*sa == 0) return resolve_linear(q, *sb, *sc, o, *qa, out, plan);
  const auto sd = sign_of(q.disc);
  if (!sd) return false;
  if (*sd < 0) {
    const auto bn = bucket_of(q.disc, q.disc_scale);
    if (!bn) return false;
    out.decision = Decision::miss;
    set_margin(out, -1, min_term(Term{*bn, display(q.disc, q.disc_scale)}, *qa));
    return true;
  }
  return resolve_real_roots(q, *sa, *sb, *sc, *sd == 0, o, *qa, out, plan);
}

// --- Roots from the intervals --------------------------------------------------------
// The Press form: q = -(b + sign(b) sqrt(disc)) / 2, roots q / a and c / q, neither
// cancelling; which is the smaller is read from the enclosures.
std::optional<Interval> root_interval(const Quantities<Interval>& q, Root which) {
  switch (which) {
    case Root::none:
    case Root::zero: return Interval(0);
    case Root::x: return -q.b / (2 * q.a);
    case Root::minus_b_over_a: return -q.b / q.a;
    case Root::linear: return -q.c / q.b;
    case Root::near:
    case Root::far: break;
  }
  const auto sb = sign_of(q.b);
  if (!sb || *sb == 0) return std::nullopt;
  const Interval s = CGAL::sqrt(q.disc);
  const Interval h = -(q.b + (*sb < 0 ? -s : s)) / 2;
  const Interval r1 = h / q.a, r2 = q.c / h;
  if (!finite(r1) || !finite(r2)) return std::nullopt;
  const bool r1_smaller = r1.sup() < r2.inf();
  if (!r1_smaller && !(r2.sup() < r1.inf())) return std::nullopt;
  const Interval& smaller = r1_smaller ? r1 : r2;
  const Interval& larger = r1_smaller ? r2 : r1;
  return which == Root::near ? smaller : larger;
}

// --- Roots, exactly ------------------------------------------------------------------
class ExactRoots {
 public:
  explicit ExactRoots(const Quantities<mpq_class>& q) : q_(q) {}

  template <class T>
  T rounded(Root which) const {
    switch (which) {
      case Root::none: return std::numeric_limits<T>::quiet_NaN();
      case Root::zero: return T(0);
      case Root::x: return round<T>(mpq_class(-q_.b / (2 * q_.a)));
      case Root::minus_b_over_a: return round<T>(mpq_class(-q_.b / q_.a));
      case Root::linear: return round<T>(mpq_class(-q_.c / q_.b));
      case Root::near:
      case Root::far: break;
    }
    if (!surd_) {
      surd_.emplace(mpq_class(-q_.b / (2 * q_.a)), mpq_class(q_.disc / (4 * q_.a * q_.a)));
    }
    const int s = which == Root::far ? 1 : -1;
    if constexpr (std::is_same_v<T, float>) {
      return surd_->to_float(s);
    } else {
      return surd_->to_double(s);
    }
  }

 private:
  template <class T>
  static T round(const mpq_class& x) {
    if constexpr (std::is_same_v<T, float>) {
      return round_to_float(x);
    } else {
      return round_to_double(x);
    }
  }
  const Quantities<mpq_class>& q_;
  mutable std::optional<QuadraticSurd> surd_;
};

// --- Roots on the ring ---------------------------------------------------------------
// The quantities exact on the ring, enclosed an ulp wide (rounding to nearest: filter.hpp).
Quantities<Interval> enclosed(const Quantities<Ring>& q) {
  return {enclosure(q.a),   enclosure(q.b),   enclosure(q.c),   enclosure(q.disc),
          enclosure(q.s_a), enclosure(q.s_b), enclosure(q.s_c), enclosure(q.disc_scale)};
}

// A root correctly rounded from the ring; nullopt where the ring cannot round it
// (filter.hpp). X + s sqrt(Z), with X = -b / 2a and Z = disc / 4a^2, is
// (-b + s sgn(a) sqrt(disc)) / 2a.
template <class T>
std::optional<T> ring_root(const Quantities<Ring>& q, Root which) {
  switch (which) {
    case Root::none: return std::nullopt;
    case Root::zero: return T(0);
    case Root::x: return rounded_quotient<T>(-q.b, q.a + q.a);
    case Root::minus_b_over_a: return rounded_quotient<T>(-q.b, q.a);
    case Root::linear: return rounded_quotient<T>(-q.c, q.b);
    case Root::near:
    case Root::far: break;
  }
  const int s = which == Root::far ? 1 : -1;
  return rounded_surd<T>(-q.b, s * int(q.a.sign()), q.disc, q.a + q.a);
}

}  // namespace

QuadricVerdict judge_quadric(const geom::Ray<double>& ray, const geom::Quadric<double>& quadric,
                             const Request& request) {
  const auto& u = ray.direction;
  if (u.x == 0 && u.y == 0 && u.z == 0) return degenerate<QuadricVerdict>(request);
  if (!request.exact_strings) {
    const auto& q = quadric;  // the coefficients: the roots and N, O, L, Q unchanged
    if (const int k = rescaling({q.A, q.B, q.C, q.D, q.E, q.F, q.G, q.H, q.J, q.K})) {
      geom::Quadric<double> r;
      for (std::size_t i = 0; i < geom::Quadric<double>::size; ++i) r[i] = std::ldexp(q[i], -k);
      return judge_quadric(ray, r, request);
    }
  }
  const bool want_t = request.t_double || request.t_float;

  // Decides on the intervals q, then rounds the roots the plan names: from their
  // enclosures when those settle it, else on the ring (made on first need), else on the
  // rationals. Returns the last stage used, at least `stage`.
  const auto decide = [&](QuadricVerdict& v, const Quantities<Interval>& q, Stage stage,
                          std::optional<Quantities<Ring>>& ring) -> std::optional<Stage> {
    Plan plan;
    std::optional<Interval> t_enclosure, other_enclosure;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      if (!resolve(q, v, plan)) return std::nullopt;
      if (want_t && plan.t != Root::none) t_enclosure = root_interval(q, plan.t);
      if (plan.other != Root::none) other_enclosure = root_interval(q, plan.other);
    }
    std::optional<Quantities<mpq_class>> exact_q;
    std::optional<ExactRoots> exact;
    const auto fill = [&]<class T>(Root which, const std::optional<Interval>& enclosure) -> T {
      return rounded_from<T>(enclosure, [&] {
        if (!ring) ring.emplace(quantities<Ring>(ray, quadric));
        if (const std::optional<T> r = ring_root<T>(*ring, which)) {
          stage = std::max(stage, Stage::ring);
          return *r;
        }
        stage = Stage::rational;
        if (!exact) {
          exact_q.emplace(quantities<mpq_class>(ray, quadric));
          exact.emplace(*exact_q);
        }
        return exact->template rounded<T>(which);
      });
    };
    if (plan.t != Root::none && request.t_double)
      v.t_double = fill.template operator()<double>(plan.t, t_enclosure);
    if (plan.t != Root::none && request.t_float)
      v.t_float = fill.template operator()<float>(plan.t, t_enclosure);
    if (plan.other != Root::none) {
      v.other_double = fill.template operator()<double>(plan.other, other_enclosure);
      v.other_float = fill.template operator()<float>(plan.other, other_enclosure);
    }
    return stage;
  };

  const auto on_intervals = [&](QuadricVerdict& v) -> std::optional<Stage> {
    Quantities<Interval> q;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      q = quantities<Interval>(ray, quadric);
    }
    std::optional<Quantities<Ring>> ring;
    return decide(v, q, Stage::interval, ring);
  };

  const auto on_ring = [&](QuadricVerdict& v) -> std::optional<Stage> {
    std::optional<Quantities<Ring>> ring = quantities<Ring>(ray, quadric);
    return decide(v, enclosed(*ring), Stage::ring, ring);
  };

  const auto exactly = [&](QuadricVerdict& v) {
    Plan plan;
    const auto q = quantities<mpq_class>(ray, quadric);
    resolve(q, v, plan);
    const ExactRoots roots(q);
    if (plan.t != Root::none && request.t_double) v.t_double = roots.rounded<double>(plan.t);
    if (plan.t != Root::none && request.t_float) v.t_float = roots.rounded<float>(plan.t);
    if (plan.other != Root::none) {
      v.other_double = roots.rounded<double>(plan.other);
      v.other_float = roots.rounded<float>(plan.other);
    }
    if (request.exact_strings) {
      v.a_exact = q.a.get_str();
      v.b_exact = q.b.get_str();
      v.c_exact = q.c.get_str();
    }
  };
  return filtered<QuadricVerdict>(request, on_intervals, on_ring, exactly);
}

}  // namespace rayrobust::oracle
