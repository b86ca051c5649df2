// The independent ray-bilinear patch oracle (contract: oracle/bilinear_verdict.hpp),
// Boost.Multiprecision only, sharing no computation with the primary.
//
// Method. It solves in v rather than u: the ray's line meets the rule line
// r(v) = {e'(v) + u w'(v)}, e'(v) = lerp(v, q00, q01), w'(v) = lerp(v, q10, q11) - e'(v),
// iff h(v) = ((e'(v) - p) x (f'(v) - p)) . d = 0. At a root, the point is found from the
// normal equations of p + t d = e' + u w' (the Gram system of w' and d, whose determinant
// (w'.d)^2 - |w'|^2 |d|^2 = -|w' x d|^2 vanishes exactly where the ray is parallel to the
// rule line, or the rule is a point):
//   u = ((w'.d)(d.r) - (w'.r)(d.d)) / G,  t = ((w'.w')(d.r) - (w'.r)(w'.d)) / G,  r = p - e'.
// Every quantity is an element x + y sqrt(D') of Q(sqrt D'), D' = h1^2 - 4 h2 h0 (reduced
// rationals, cpp_rational), D' taken as 0 where it is a rational square. Signs, buckets and
// roundings come from the element written as (A + s sqrt(W)) / a with integers A, W >= 0,
// a > 0 (mp_exact.hpp: sign_of_sum, floor_log2_root, round_root: integers only).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "oracle/bilinear_verdict.hpp"
#include "oracle/mp_exact.hpp"

namespace rayrobust::oracle::mp {
namespace {

using namespace detail;  // oracle/mp_exact.hpp

struct Elem {
  Rational x, y;  // x + y sqrt(D)
};

// (A + s sqrt(W)) / a of an element.
struct IntegerForm {
  BigInt A, W, a;
  int s = 1;
};

struct Ring {
  Rational D;

  Elem of(const Rational& q) const { return {q, Rational(0)}; }
  Elem plus(const Elem& a, const Elem& b) const { return {a.x + b.x, a.y + b.y}; }
  Elem minus(const Elem& a, const Elem& b) const { return {a.x - b.x, a.y - b.y}; }
  Elem times(const Elem& a, const Elem& b) const {
    return {a.x * b.x + D * a.y * b.y, a.x * b.y + a.y * b.x};
  }
  bool is_zero(const Elem& a) const { return a.x.is_zero() && a.y.is_zero(); }
  Elem over(const Elem& a, const Elem& b) const {
    const Rational n = b.x * b.x - D * b.y * b.y;
    const Elem c = times(a, Elem{b.x, -b.y});
    return {c.x / n, c.y / n};
  }
  IntegerForm integers(const Elem& e) const {
    const BigInt xn = numerator(e.x), xd = denominator(e.x);
    if (e.y.is_zero() || D.is_zero()) return {xn, BigInt(0), xd, 1};
    const BigInt yn = numerator(e.y), yd = denominator(e.y);
    const BigInt dn = numerator(D), dd = denominator(D);
    IntegerForm f;
    f.A = xn * yd * dd;
    f.W = yn * yn * xd * xd * dn * dd;
    f.a = xd * yd * dd;
    f.s = yn.sign() < 0 ? -1 : 1;
    return f;
  }
  int sign(const Elem& e) const {  // D >= 0
    const IntegerForm f = integers(e);
    return sign_of_sum(f.A, f.s, f.W);
  }
  int cmp(const Elem& a, const Elem& b) const { return sign(minus(a, b)); }
  Elem magnitude(const Elem& e) const { return sign(e) < 0 ? Elem{-e.x, -e.y} : e; }
  long log2_floor(const Elem& e) const {  // e > 0
    const IntegerForm f = integers(e);
    return floor_log2_root(f.A, f.s, f.W, f.a);
  }
  template <class T>
  T round(const Elem& e) const {
    const IntegerForm f = integers(e);
    return round_root<T>(f.A, f.s, f.W, f.a);
  }
  double approx(const Elem& e) const { return round<double>(e); }
};

struct RVec {
  Rational x, y, z;
};
RVec vec(const geom::Vec3<double>& v) { return {rational(v.x), rational(v.y), rational(v.z)}; }
RVec minus(const RVec& a, const RVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Rational inner(const RVec& a, const RVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
RVec outer(const RVec& a, const RVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

struct EVec {
  Elem x, y, z;
};

struct Crossing {
  Elem u, v, t;
};

struct Case {
  RVec p, d, q00, q10, q01, q11;
};

// The crossing on the rule line at v, by the Gram system; none where G == 0.
std::optional<Crossing> crossing_at(const Ring& R, const Case& c, const Elem& v) {
  const auto lerp = [&](const RVec& a, const RVec& b) {
    const auto one = [&](const Rational& s, const Rational& t) {
      return R.plus(R.of(s), R.times(v, R.of(Rational(t - s))));
    };
    return EVec{one(a.x, b.x), one(a.y, b.y), one(a.z, b.z)};
  };
  const EVec e = lerp(c.q00, c.q01), f = lerp(c.q10, c.q11);
  const EVec w{R.minus(f.x, e.x), R.minus(f.y, e.y), R.minus(f.z, e.z)};
  const EVec r{R.minus(R.of(c.p.x), e.x), R.minus(R.of(c.p.y), e.y), R.minus(R.of(c.p.z), e.z)};
  const EVec d{R.of(c.d.x), R.of(c.d.y), R.of(c.d.z)};
  const auto ip = [&](const EVec& a, const EVec& b) {
    return R.plus(R.plus(R.times(a.x, b.x), R.times(a.y, b.y)), R.times(a.z, b.z));
  };
  const Elem ww = ip(w, w), wd = ip(w, d), dd = ip(d, d), wr = ip(w, r), dr = ip(d, r);
  const Elem G = R.minus(R.times(wd, wd), R.times(ww, dd));
  if (R.is_zero(G)) return std::nullopt;
  const Elem u = R.over(R.minus(R.times(wd, dr), R.times(wr, dd)), G);
  const Elem t = R.over(R.minus(R.times(ww, dr), R.times(wr, wd)), G);
  return Crossing{u, v, t};
}

// A rational's rational square root, where it has one.
std::optional<Rational> square_root(const Rational& q) {
  if (q.sign() < 0) return std::nullopt;
  const BigInt n = numerator(q), d = denominator(q);
  const BigInt rn = isqrt(n), rd = isqrt(d);
  if (rn * rn != n || rd * rd != d) return std::nullopt;
  return Rational(rn, rd);
}

long floor_div2(long b) { return b >= 0 ? b / 2 : -((-b + 1) / 2); }

}  // namespace

BilinearVerdict judge_bilinear(const geom::Ray<double>& ray,
                               const geom::BilinearPatch<double>& patch, const Request& request) {
  for (const auto* v :
       {&ray.origin, &ray.direction, &patch.q00, &patch.q10, &patch.q01, &patch.q11})
    if (!geom::all_finite(*v))
      throw std::invalid_argument("rayrobust::oracle::mp::judge_bilinear: non-finite input");
  BilinearVerdict out = fresh<BilinearVerdict>();
  out.u = out.v = std::numeric_limits<double>::quiet_NaN();
  out.filter_decided = false;
  const Case c{vec(ray.origin), vec(ray.direction), vec(patch.q00),
               vec(patch.q10),  vec(patch.q01),     vec(patch.q11)};
  const auto on_boundary = [&](BoundaryKind k) {
    out.decision = Decision::boundary;
    out.boundary = k;
    out.margin_bucket = zero_margin_bucket;
    out.margin = 0;
  };
  Rational size2 = 0;
  for (const auto& [a, b] : {std::pair{&c.q00, &c.q10}, std::pair{&c.q10, &c.q11},
                             std::pair{&c.q11, &c.q01}, std::pair{&c.q01, &c.q00}}) {
    const RVec e = minus(*b, *a);
    size2 += inner(e, e);
  }
  const Rational dd = inner(c.d, c.d);
  if (dd.is_zero() || size2.is_zero()) {
    on_boundary(BoundaryKind::degenerate);
    return out;
  }

  // h(v): e'(v) - p = P0 + v P1, f'(v) - p = R0 + v R1; and g(u), for its identity alone.
  const RVec P0 = minus(c.q00, c.p), P1 = minus(c.q01, c.q00), R0 = minus(c.q10, c.p),
             R1 = minus(c.q11, c.q10);
  const auto triple = [&](const RVec& a, const RVec& b) { return inner(outer(a, b), c.d); };
  const Rational h2 = triple(P1, R1), h1 = triple(P0, R1) + triple(P1, R0), h0 = triple(P0, R0);
  const RVec S0 = minus(c.q01, c.p), S1 = minus(c.q11, c.q01), T1 = minus(c.q10, c.q00);
  const Rational g2 = triple(T1, S1), g1 = triple(P0, S1) + triple(T1, S0), g0 = triple(P0, S0);
  if ((h2.is_zero() && h1.is_zero() && h0.is_zero()) ||
      (g2.is_zero() && g1.is_zero() && g0.is_zero())) {
    on_boundary(BoundaryKind::coplanar);
    return out;
  }

  // gamma^2 = min(max g_i^2, max h_i^2) / ((|(q00 - p) x d|^2 + |d|^2 L^2) L^2).
  const auto peak = [](const Rational& a, const Rational& b, const Rational& c) {
    return std::max({Rational(a * a), Rational(b * b), Rational(c * c)});
  };
  const Rational g_near = std::min(peak(h0, h1, h2), peak(g0, g1, g2)) /
                          ((inner(outer(P0, c.d), outer(P0, c.d)) + dd * size2) * size2);

  Ring R;
  std::vector<Crossing> xs;
  bool double_point = false;
  std::optional<Elem> complex_t;
  if (h2.is_zero()) {
    if (!h1.is_zero())
      if (auto x = crossing_at(R, c, R.of(Rational(-h0 / h1)))) xs.push_back(*x);
  } else {
    const Rational disc = h1 * h1 - 4 * h2 * h0;
    const Rational mid = -h1 / (2 * h2);
    if (const auto root = square_root(disc)) {
      const Rational off = *root / (2 * h2);
      if (root->is_zero()) {
        if (auto x = crossing_at(R, c, R.of(mid))) {
          xs.push_back(*x);
          xs.push_back(*x);
          double_point = true;
        }
      } else {
        for (const Rational& v : {Rational(mid - off), Rational(mid + off)})
          if (auto x = crossing_at(R, c, R.of(v))) xs.push_back(*x);
      }
    } else {
      R.D = disc;
      const Rational off = 1 / (2 * h2);
      if (disc.sign() > 0) {
        for (const Rational& y : {Rational(-off), off})
          if (auto x = crossing_at(R, c, Elem{mid, y})) xs.push_back(*x);
      } else if (auto x = crossing_at(R, c, Elem{mid, off})) {
        complex_t = x->t;
      }
    }
  }
  out.points = static_cast<int>(xs.size());
  const Rational scale = dd / size2;  // tau^2 = t^2 scale

  const Elem one = R.of(Rational(1));
  const auto side = [&](const Crossing& x) {  // min(u, 1 - u, v, 1 - v)
    Elem m = x.v;
    for (const Elem& e : {x.u, R.minus(one, x.u), R.minus(one, x.v)})
      if (R.cmp(e, m) < 0) m = e;
    return m;
  };
  struct Part {
    long bucket;
    double value;
  };
  const auto part_of_abs = [&](const Elem& e) {
    const Elem m = R.magnitude(e);
    return Part{R.log2_floor(m), R.approx(m)};
  };
  const auto part_of_tau = [&](const Elem& t) {
    const Elem t2 = R.times(R.times(t, t), R.of(scale));
    return Part{floor_div2(R.log2_floor(t2)), std::sqrt(R.approx(t2))};
  };
  const auto to_hit = [&](const Crossing& x) {  // rho
    Part p{std::numeric_limits<long>::min(), 0};
    const Elem s = side(x);
    if (R.sign(s) < 0) p = part_of_abs(s);
    if (R.sign(x.t) < 0) {
      const Part q = part_of_tau(x.t);
      if (q.bucket > p.bucket) p = q;
    }
    return p;
  };
  std::optional<Part> apart;
  if (xs.size() == 2 && !double_point) {
    const Elem dt = R.minus(xs[0].t, xs[1].t);
    const Elem sq = R.times(R.times(dt, dt), R.of(scale));
    if (!R.is_zero(sq)) {  // else one space point, two (u, v): a planar patch folded
      const Part q = part_of_abs(sq);
      apart = Part{floor_div2(q.bucket), std::sqrt(q.value)};
    }
  } else if (complex_t && !complex_t->y.is_zero()) {  // else a real t (a planar patch)
    const Rational sq = -(4 * complex_t->y * complex_t->y * R.D * scale);  // |Delta|
    const BigInt n = numerator(sq), d = denominator(sq);
    apart = Part{floor_div2(floor_log2(n, d)), std::sqrt(round_quotient<double>(false, n, d))};
  }

  const Crossing* first = nullptr;
  for (const Crossing& x : xs)
    if (R.sign(side(x)) >= 0 && R.sign(x.t) >= 0 && (first == nullptr || R.cmp(x.t, first->t) < 0))
      first = &x;
  const auto rounded_t = [&](const Elem& t, double& td, float& tf) {
    if (request.t_double) td = R.round<double>(t);
    if (request.t_float) tf = R.round<float>(t);
  };
  const BigInt gn = numerator(g_near), gd = denominator(g_near);
  Part m{std::min(0L, floor_div2(floor_log2(gn, gd))),
         std::min(1.0, std::sqrt(round_quotient<double>(false, gn, gd)))};
  const auto keep = [&](const Part& p) {
    m.bucket = std::min(m.bucket, p.bucket);
    m.value = std::min(m.value, p.value);
  };
  if (first == nullptr) {
    for (const Crossing& x : xs) keep(to_hit(x));
    if (apart) keep(*apart);
    out.margin_bucket = static_cast<int>(m.bucket);
    out.margin = -m.value;
    return out;
  }
  out.u = R.approx(first->u);
  out.v = R.approx(first->v);
  if (R.sign(first->t) == 0) {
    on_boundary(BoundaryKind::origin);
    if (request.t_double) out.t_double = 0;
    if (request.t_float) out.t_float = 0;
    return out;
  }
  const Elem s = side(*first);
  if (double_point || R.sign(s) == 0) {
    int at_ends = 0;
    for (const Elem& e : {first->u, R.minus(one, first->u), first->v, R.minus(one, first->v)})
      if (R.is_zero(e)) ++at_ends;
    on_boundary(double_point ? BoundaryKind::tangent
                             : (at_ends >= 2 ? BoundaryKind::vertex : BoundaryKind::edge));
    rounded_t(first->t, out.t_double, out.t_float);
    return out;
  }
  out.decision = Decision::hit;
  const Part own = part_of_abs(s);
  out.delta_bucket = static_cast<int>(std::min(0L, own.bucket));
  keep(own);
  keep(part_of_tau(first->t));
  if (apart) keep(*apart);
  rounded_t(first->t, out.t_double, out.t_float);
  for (const Crossing& x : xs) {
    if (&x == first) continue;
    if (R.cmp(x.t, first->t) < 0) keep(to_hit(x));
    rounded_t(x.t, out.other_double, out.other_float);
  }
  out.margin_bucket = static_cast<int>(m.bucket);
  out.margin = m.value;
  return out;
}

}  // namespace rayrobust::oracle::mp
