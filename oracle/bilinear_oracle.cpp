// The primary ray-bilinear patch oracle (contract: oracle/bilinear_verdict.hpp), exact
// throughout on GMP rationals. It solves in u: g(u) = det(e(u) - p, f(u) - p, d), whose
// coefficients are sums of triple products of the inputs (exact on rationals). Its roots
// lie in one quadratic field Q(sqrt D), D = g1^2 - 4 g2 g0 (the rationals when D is a
// square); every later quantity is a rational function of a root: the rule line through
// it, e(u) and w(u) = f(u) - e(u), its closest point to the ray's line
//   v = det(e - p, d, n) / n.n,  t = det(e - p, w, n) / n.n,  n = d x w,
// and the margin's terms. Those are computed as elements x + y sqrt(D) of the field
// (products by the rule (x1 x2 + y1 y2 D) + (x1 y2 + x2 y1) sqrt(D), quotients through the
// conjugate), so every decision (u and v against 0 and 1, the sign of t, which point is
// nearer, the ties) is the exact sign of a field element: the sign of x + y sqrt(D) from
// those of x and y, and where they differ from x^2 against y^2 D. t is rounded by
// QuadraticSurd (exact_rounding.hpp) as x + sign(y) sqrt(y^2 D); buckets are found from an
// estimate and settled by exact comparisons with powers of two. For a conjugate pair of
// complex roots (D < 0, the ray misses the surface) the same arithmetic gives the points'
// t formally, t1 - t2 = 2 y_t sqrt(D), so Delta = 4 y_t^2 D |d|^2 / L^2 exactly.
// g's identity with 0 is checked, and h's (the v-quadratic's, whose coefficients are
// formed here too: the contract needs both).
#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "oracle/bilinear_verdict.hpp"
#include "oracle/exact_rounding.hpp"

namespace rayrobust::oracle {
namespace {

using Q = mpq_class;

// ---- the field Q(sqrt D) ---------------------------------------------------------------
// An element x + y sqrt(D). D is never a nonzero square (the roots are then rational and
// D is taken as 0), so an element is zero iff x == y == 0 and its conjugate's product is
// its nonzero norm.
struct Surd {
  Q x, y;
};

struct Field {
  Q D;  // 0: the rationals

  Surd rational(const Q& q) const { return {q, 0}; }
  Surd add(const Surd& a, const Surd& b) const { return {a.x + b.x, a.y + b.y}; }
  Surd sub(const Surd& a, const Surd& b) const { return {a.x - b.x, a.y - b.y}; }
  Surd mul(const Surd& a, const Surd& b) const {
    return {a.x * b.x + a.y * b.y * D, a.x * b.y + a.y * b.x};
  }
  bool zero(const Surd& a) const { return sgn(a.x) == 0 && sgn(a.y) == 0; }
  // a / b, b != 0: a b' / (b b'), b' the conjugate.
  Surd div(const Surd& a, const Surd& b) const {
    const Q norm = b.x * b.x - b.y * b.y * D;
    const Surd num = mul(a, {b.x, -b.y});
    return {num.x / norm, num.y / norm};
  }
  // The exact sign (real fields only, D >= 0).
  int sign(const Surd& a) const {
    const int sx = sgn(a.x), sy = sgn(D) == 0 ? 0 : sgn(a.y);
    if (sy == 0) return sx;
    if (sx == 0 || sx == sy) return sy;
    const int c = cmp(Q(a.x * a.x), Q(a.y * a.y * D));
    return c > 0 ? sx : (c < 0 ? sy : 0);
  }
  int compare(const Surd& a, const Surd& b) const { return sign(sub(a, b)); }
  Surd absolute(const Surd& a) const { return sign(a) < 0 ? Surd{-a.x, -a.y} : a; }

  // floor(log2 a), a > 0: an estimate from x and y sqrt(D), settled by exact comparisons.
  int floor_log2(const Surd& a) const {
    if (sgn(a.y) == 0 || sgn(D) == 0) return oracle::floor_log2(a.x);
    const int root = oracle::floor_log2(Q(a.y * a.y * D)) >> 1;  // of |y| sqrt(D), +-1
    int e = 0;
    if (sgn(a.x) == 0) {
      e = root;
    } else if (sgn(a.x) == sgn(a.y)) {
      e = std::max(oracle::floor_log2(a.x), root);
    } else {  // |x + y sqrt D| = |x^2 - y^2 D| / (|x| + |y| sqrt D)
      e = oracle::floor_log2(Q(a.x * a.x - a.y * a.y * D)) -
          std::max(oracle::floor_log2(a.x), root);
    }
    const auto at_least = [&](int k) {
      const Q p = k >= 0 ? Q(mpz_class(1) << static_cast<mp_bitcnt_t>(k))
                         : Q(mpz_class(1), mpz_class(1) << static_cast<mp_bitcnt_t>(-k));
      return sign(sub(a, rational(p))) >= 0;
    };
    while (!at_least(e)) --e;
    while (at_least(e + 1)) ++e;
    return e;
  }
  template <class T>
  T rounded(const Surd& a) const {
    if (sgn(a.y) == 0 || sgn(D) == 0) {
      if constexpr (std::is_same_v<T, float>) {
        return round_to_float(a.x);
      } else {
        return round_to_double(a.x);
      }
    }
    const QuadraticSurd s(a.x, Q(a.y * a.y * D));
    if constexpr (std::is_same_v<T, float>) {
      return s.to_float(sgn(a.y));
    } else {
      return s.to_double(sgn(a.y));
    }
  }
  double approx(const Surd& a) const {
    return a.x.get_d() + a.y.get_d() * std::sqrt(std::max(0.0, D.get_d()));
  }
};

// ---- rational vectors ----------------------------------------------------------------
struct QVec {
  Q x, y, z;
};
QVec exact(const geom::Vec3<double>& v) { return {Q(v.x), Q(v.y), Q(v.z)}; }
QVec operator-(const QVec& a, const QVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
QVec cross(const QVec& a, const QVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Q dot(const QVec& a, const QVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Q det(const QVec& a, const QVec& b, const QVec& c) { return dot(cross(a, b), c); }
bool is_zero(const QVec& a) { return sgn(a.x) == 0 && sgn(a.y) == 0 && sgn(a.z) == 0; }

// ---- field vectors ---------------------------------------------------------------------
struct SVec {
  Surd x, y, z;
};
struct Geometry {
  const Field& F;
  SVec lift(const QVec& a) const { return {F.rational(a.x), F.rational(a.y), F.rational(a.z)}; }
  SVec add(const SVec& a, const SVec& b) const {
    return {F.add(a.x, b.x), F.add(a.y, b.y), F.add(a.z, b.z)};
  }
  SVec sub(const SVec& a, const SVec& b) const {
    return {F.sub(a.x, b.x), F.sub(a.y, b.y), F.sub(a.z, b.z)};
  }
  SVec scale(const Surd& s, const SVec& a) const {
    return {F.mul(s, a.x), F.mul(s, a.y), F.mul(s, a.z)};
  }
  SVec cross(const SVec& a, const SVec& b) const {
    return {F.sub(F.mul(a.y, b.z), F.mul(a.z, b.y)), F.sub(F.mul(a.z, b.x), F.mul(a.x, b.z)),
            F.sub(F.mul(a.x, b.y), F.mul(a.y, b.x))};
  }
  Surd dot(const SVec& a, const SVec& b) const {
    return F.add(F.add(F.mul(a.x, b.x), F.mul(a.y, b.y)), F.mul(a.z, b.z));
  }
  bool zero(const SVec& a) const { return F.zero(a.x) && F.zero(a.y) && F.zero(a.z); }
};

// An intersection point of the ray's line and the surface.
struct Point {
  Surd u, v, t;
};

// The inputs as rationals.
struct Input {
  QVec p, d, q00, q10, q01, q11;
};

// The point on the rule line at u (a root of g), if the ray's line meets it there: none
// where the ray is parallel to the rule line (or the rule is a point; g and h not
// identically 0, so the ray is not on it).
std::optional<Point> point_at(const Field& F, const Input& in, const Surd& u) {
  const Geometry G{F};
  const SVec eu = G.add(G.lift(in.q00), G.scale(u, G.lift(in.q10 - in.q00)));
  const SVec fu = G.add(G.lift(in.q01), G.scale(u, G.lift(in.q11 - in.q01)));
  const SVec w = G.sub(fu, eu);
  const SVec d = G.lift(in.d);
  const SVec n = G.cross(d, w);
  if (G.zero(n)) return std::nullopt;
  const Surd n2 = G.dot(n, n);
  if (F.zero(n2)) return std::nullopt;  // only for complex u (an isotropic n)
  const SVec to_rule = G.sub(eu, G.lift(in.p));
  return Point{u, F.div(G.dot(G.cross(to_rule, d), n), n2),
               F.div(G.dot(G.cross(to_rule, w), n), n2)};
}

// Whether a rational is the square of a rational, and its root.
std::optional<Q> rational_sqrt(const Q& q) {
  if (sgn(q) < 0) return std::nullopt;
  if (sgn(q) == 0) return Q(0);
  if (!mpz_perfect_square_p(q.get_num_mpz_t()) || !mpz_perfect_square_p(q.get_den_mpz_t()))
    return std::nullopt;
  const mpz_class n = sqrt(q.get_num()), dd = sqrt(q.get_den());
  return Q(n, dd);
}

int half_floor(int b) { return b >> 1; }  // floor(b / 2), b of either sign

}  // namespace

BilinearVerdict judge_bilinear(const geom::Ray<double>& ray,
                               const geom::BilinearPatch<double>& patch, const Request& request) {
  BilinearVerdict verdict = fresh<BilinearVerdict>();
  verdict.u = verdict.v = std::numeric_limits<double>::quiet_NaN();
  verdict.decided_by = verdict.rounded_by = Stage::rational;
  verdict.filter_decided = false;
  const Input in{exact(ray.origin), exact(ray.direction), exact(patch.q00),
                 exact(patch.q10),  exact(patch.q01),     exact(patch.q11)};
  const Q L2 = dot(in.q10 - in.q00, in.q10 - in.q00) + dot(in.q11 - in.q10, in.q11 - in.q10) +
               dot(in.q01 - in.q00, in.q01 - in.q00) + dot(in.q11 - in.q01, in.q11 - in.q01);
  const auto boundary = [&](BoundaryKind k) {
    verdict.decision = Decision::boundary;
    verdict.boundary = k;
    verdict.margin_bucket = zero_margin_bucket;
    verdict.margin = 0;
    return verdict;
  };
  if (is_zero(in.d) || sgn(L2) == 0) return boundary(BoundaryKind::degenerate);

  // g(u) = det(A + u B, C + u E, d) and h(v) = det(A + v C', A' + v E', d).
  const QVec A = in.q00 - in.p, B = in.q10 - in.q00, C = in.q01 - in.p, E = in.q11 - in.q01;
  const QVec Cv = in.q01 - in.q00, Av = in.q10 - in.p, Ev = in.q11 - in.q10;
  const Q g0 = det(A, C, in.d), g1 = det(A, E, in.d) + det(B, C, in.d), g2 = det(B, E, in.d);
  const Q h0 = det(A, Av, in.d), h1 = det(A, Ev, in.d) + det(Cv, Av, in.d), h2 = det(Cv, Ev, in.d);
  const bool g_zero = sgn(g0) == 0 && sgn(g1) == 0 && sgn(g2) == 0;
  const bool h_zero = sgn(h0) == 0 && sgn(h1) == 0 && sgn(h2) == 0;
  if (g_zero || h_zero) return boundary(BoundaryKind::coplanar);

  // gamma^2: how near the ray is to meeting every rule of a ruling (g or h identically 0).
  const auto largest_square = [](const Q& a, const Q& b, const Q& c) {
    return std::max({Q(a * a), Q(b * b), Q(c * c)});
  };
  const Q gamma2 = std::min(largest_square(g0, g1, g2), largest_square(h0, h1, h2)) /
                   ((dot(cross(A, in.d), cross(A, in.d)) + dot(in.d, in.d) * L2) * L2);

  // The roots, in their field, and the points they give.
  Field F;
  std::vector<Point> points;
  bool tangent = false;           // a double point
  std::optional<Surd> complex_t;  // a complex root's t (formal, D < 0)
  if (sgn(g2) == 0) {
    if (sgn(g1) != 0) {
      if (auto pt = point_at(F, in, F.rational(Q(-g0 / g1)))) points.push_back(*pt);
    }
  } else {
    const Q D = g1 * g1 - 4 * g2 * g0;
    const Q centre = -g1 / (2 * g2);
    if (const auto r = rational_sqrt(D)) {
      const Q half = *r / (2 * g2);
      for (const int s : {-1, 1}) {
        if (auto pt = point_at(F, in, F.rational(Q(centre + s * half)))) points.push_back(*pt);
        if (sgn(*r) == 0) break;
      }
      tangent = sgn(*r) == 0 && !points.empty();
      if (tangent) points.push_back(points.front());
    } else {
      F.D = D;
      const Q half = 1 / (2 * g2);
      if (sgn(D) > 0) {
        for (const int s : {-1, 1})
          if (auto pt = point_at(F, in, Surd{centre, Q(s * half)})) points.push_back(*pt);
      } else if (auto pt = point_at(F, in, Surd{centre, half})) {
        complex_t = pt->t;
      }
    }
  }
  verdict.points = static_cast<int>(points.size());
  const QVec& d = in.d;
  const Q d2 = dot(d, d);

  // The terms of the contract, per point.
  const Surd zero = F.rational(0), one = F.rational(1);
  const auto delta = [&](const Point& pt) {
    Surd m = pt.u;
    for (const Surd& x : {F.sub(one, pt.u), pt.v, F.sub(one, pt.v)})
      if (F.compare(x, m) < 0) m = x;
    return m;
  };
  // Buckets: of |x| (x != 0), of tau = |t| |d| / L, of sqrt|Delta|.
  const auto bucket = [&](const Surd& x) { return F.floor_log2(F.absolute(x)); };
  const auto tau_bucket = [&](const Surd& t) {
    const Surd tau2 = F.mul(F.mul(t, t), F.rational(Q(d2 / L2)));
    return half_floor(F.floor_log2(tau2));
  };
  const auto tau_value = [&](const Surd& t) {
    return std::abs(F.approx(t)) * std::sqrt(Q(d2 / L2).get_d());
  };
  // rho: the distance of a point off the hit set to becoming a hit (its bucket and value).
  struct Term {
    int bucket;
    double value;
  };
  const auto rho = [&](const Point& pt) {
    Term r{std::numeric_limits<int>::min(), 0};
    const Surd dl = delta(pt);
    if (F.sign(dl) < 0) r = {bucket(dl), -F.approx(dl)};
    if (F.sign(pt.t) < 0 && tau_bucket(pt.t) > r.bucket) r = {tau_bucket(pt.t), tau_value(pt.t)};
    return r;
  };
  std::optional<Term> separation;  // sqrt|Delta|, where Delta != 0
  if (points.size() == 2 && !tangent) {
    const Surd dt = F.sub(points[0].t, points[1].t);
    const Surd delta2 = F.mul(F.mul(dt, dt), F.rational(Q(d2 / L2)));
    // Two parameter points of one space point (a planar patch's two preimages): no term.
    if (!F.zero(delta2))
      separation =
          Term{half_floor(F.floor_log2(F.absolute(delta2))), std::sqrt(std::abs(F.approx(delta2)))};
  } else if (complex_t && sgn(complex_t->y) != 0) {  // a real t: a planar patch's plane hit
    const Q delta2 = 4 * complex_t->y * complex_t->y * F.D * d2 / L2;  // < 0
    separation = Term{half_floor(oracle::floor_log2(Q(-delta2))), std::sqrt(-delta2.get_d())};
  }

  const Term coplanarity{half_floor(oracle::floor_log2(gamma2)), std::sqrt(gamma2.get_d())};

  // The nearest point on the patch with t >= 0.
  const Point* nearest = nullptr;
  for (const Point& pt : points)
    if (F.sign(delta(pt)) >= 0 && F.sign(pt.t) >= 0 &&
        (nearest == nullptr || F.compare(pt.t, nearest->t) < 0))
      nearest = &pt;

  const auto set_t = [&](const Surd& t, double& out_d, float& out_f) {
    if (request.t_double) out_d = F.rounded<double>(t);
    if (request.t_float) out_f = F.rounded<float>(t);
  };
  if (nearest == nullptr) {  // miss
    Term m = coplanarity;
    m.bucket = std::min(m.bucket, 0);
    m.value = std::min(m.value, 1.0);
    for (const Point& pt : points) {
      const Term r = rho(pt);
      if (r.bucket < m.bucket) m.bucket = r.bucket;
      m.value = std::min(m.value, r.value);
    }
    if (separation) {
      m.bucket = std::min(m.bucket, separation->bucket);
      m.value = std::min(m.value, separation->value);
    }
    verdict.margin_bucket = m.bucket;
    verdict.margin = -m.value;
    return verdict;
  }
  // Correctly rounded (the union's seam rule reads them: both oracles give the same bits).
  verdict.u = F.rounded<double>(nearest->u);
  verdict.v = F.rounded<double>(nearest->v);
  if (F.sign(nearest->t) == 0) {
    boundary(BoundaryKind::origin);
    if (request.t_double) verdict.t_double = 0;
    if (request.t_float) verdict.t_float = 0;
    return verdict;
  }
  const Surd dl = delta(*nearest);
  if (tangent || F.sign(dl) == 0) {
    int ends = 0;
    for (const Surd& x : {nearest->u, F.sub(one, nearest->u), nearest->v, F.sub(one, nearest->v)})
      ends += F.zero(x) ? 1 : 0;
    boundary(tangent ? BoundaryKind::tangent
                     : (ends >= 2 ? BoundaryKind::vertex : BoundaryKind::edge));
    set_t(nearest->t, verdict.t_double, verdict.t_float);
    return verdict;
  }
  // A hit.
  verdict.decision = Decision::hit;
  Term m{0, 1};
  const auto take = [&](const Term& r) {
    m.bucket = std::min(m.bucket, r.bucket);
    m.value = std::min(m.value, r.value);
  };
  verdict.delta_bucket = std::min(0, bucket(dl));
  take({bucket(dl), F.approx(dl)});
  take({tau_bucket(nearest->t), tau_value(nearest->t)});
  take(coplanarity);
  if (separation) take(*separation);
  set_t(nearest->t, verdict.t_double, verdict.t_float);
  for (const Point& pt : points) {
    if (&pt == nearest) continue;
    if (F.compare(pt.t, nearest->t) < 0) take(rho(pt));
    set_t(pt.t, verdict.other_double, verdict.other_float);
  }
  verdict.margin_bucket = m.bucket;
  verdict.margin = m.value;
  return verdict;
}

}  // namespace rayrobust::oracle
