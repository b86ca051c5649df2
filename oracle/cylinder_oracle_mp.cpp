// The Boost.Multiprecision ray-cylinder oracle (see cylinder_oracle_mp.hpp; the contract
// is oracle/cylinder_verdict.hpp).
//
// Method: every input double is read as an exact rational (an integer times a power of
// two). The clip of cylinder_verdict.hpp is computed on a list of candidate ends, each a
// rational or a side root (-B -+ sqrt(Delta)) / A; two ends are compared by the sign of
// an integer combination K + s sqrt(W) (detail::sign_of_sum). Roots and buckets of
// numbers P + Q sqrt(Z) are rounded from the integer form (A' + s sqrt(W')) / a'
// (detail::round_root, detail::floor_log2_root): integers only between the exact value
// and the result.
#include "oracle/cylinder_oracle_mp.hpp"

#include <algorithm>
#include <boost/multiprecision/cpp_int.hpp>
#include <climits>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "oracle/mp_exact.hpp"

namespace rayrobust::oracle::mp {
namespace {

using namespace detail;  // oracle/mp_exact.hpp
struct V {
  Rational x, y, z;
};
V sub(const V& a, const V& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V add(const V& a, const V& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V scale(const Rational& s, const V& a) { return {s * a.x, s * a.y, s * a.z}; }
Rational dot(const V& a, const V& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V cross(const V& a, const V& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
V lift(const geom::Vec3<double>& v) { return {rational(v.x), rational(v.y), rational(v.z)}; }

int sign(const Rational& x) { return x.sign(); }

// P + s sqrt(W) for rationals P, W >= 0, as (A + s sqrt(Wi)) / a with integers.
struct IntSurd {
  BigInt A, W, a;
  int s;
};
IntSurd integer_form(const Rational& p, int s, const Rational& w) {
  const BigInt pn = numerator(p), pd = denominator(p), wn = numerator(w), wd = denominator(w);
  return {BigInt(pn * wd), BigInt(pd * pd * wn * wd), BigInt(pd * wd), s};
}
int surd_sign(const Rational& p, int s, const Rational& w) {
  const IntSurd v = integer_form(p, s, w);
  return sign_of_sum(v.A, v.s, v.W);
}
// floor(log2 |P + Q sqrt(Z)|), nonzero.
int surd_log2(const Rational& p, const Rational& q, const Rational& z) {
  const int sq = q.sign();
  IntSurd v = integer_form(p, sq == 0 ? 1 : sq, Rational(q * q * z));
  const int sg = sign_of_sum(v.A, v.s, v.W);
  if (sg < 0) {
    v.A = -v.A;
    v.s = -v.s;
  }
  return static_cast<int>(floor_log2_root(v.A, v.s, v.W, v.a));
}
int log2_abs(const Rational& x) {
  return static_cast<int>(floor_log2(BigInt(abs(numerator(x))), BigInt(denominator(x))));
}
double to_display(const Rational& x) {
  return round_ratio<double>(BigInt(numerator(x)), BigInt(denominator(x)));
}

template <class T>
T round_rational(const Rational& x) {
  return round_ratio<T>(BigInt(numerator(x)), BigInt(denominator(x)));
}
template <class T>
T round_surd(const Rational& x, int s, const Rational& z) {
  const IntSurd v = integer_form(x, s, z);
  return round_root<T>(v.A, v.s, v.W, v.a);
}

// One end of an interval of the line: a rational (cap plane `part` 1 or 2) or the side
// root X + sigma sqrt(Z) (part 0).
struct End {
  int part;
  Rational value;  // caps
  int sigma;       // side
};

class Judge {
 public:
  Judge(const geom::Ray<double>& ray, const geom::Cylinder<double>& cyl) {
    const V u = lift(ray.direction), w = lift(cyl.axis), f = sub(lift(ray.origin), lift(cyl.base));
    ww = dot(w, w);
    uu = dot(u, u);
    uw = dot(u, w);
    fw = dot(f, w);
    const Rational r = rational(cyl.radius);
    r2ww = r * r * ww;
    m = cross(f, w);
    n = cross(u, w);
    A = dot(n, n);
    B = dot(m, n);
    C = dot(m, m) - r2ww;
    Delta = B * B - A * C;
    if (A.sign() > 0) {
      X = -B / A;
      Z = Delta / (A * A);
    }
  }

  // sign(a - b)
  int compare(const End& a, const End& b) const {
    if (a.part != 0 && b.part != 0) return sign(a.value - b.value);
    if (a.part == 0 && b.part == 0)
      return Z.sign() == 0 ? 0 : (a.sigma > b.sigma) - (a.sigma < b.sigma);
    if (a.part == 0) return surd_sign(Rational(X - b.value), a.sigma, Z);
    return -surd_sign(Rational(X - a.value), b.sigma, Z);
  }
  int sign_of(const End& e) const { return compare(e, End{1, Rational(0), 0}); }

  template <class T>
  T round(const End& e) const {
    return e.part == 0 ? round_surd<T>(X, e.sigma, Z) : round_rational<T>(e.value);
  }

  // Margin terms: floor(log2) and a display value.
  struct Term {
    int bucket;
    double value;
  };
  std::vector<Term> terms;
  void rational_term(const Rational& x) { terms.push_back({log2_abs(x), std::abs(to_display(x))}); }
  void origin_term(int part) {
    if (part == 0)
      rational_term(Rational(-C / r2ww));
    else
      rational_term(part == 1 ? Rational(fw / ww) : Rational((ww - fw) / ww));
  }
  void axial_terms(int sigma) {
    const Rational p = (fw + X * uw) / ww, q = Rational(sigma) * uw / ww;
    for (const auto& [pp, qq] : {std::pair<Rational, Rational>{p, q},
                                 std::pair<Rational, Rational>{Rational(1 - p), Rational(-q)}}) {
      const double d = to_display(pp) + to_display(qq) * std::sqrt(std::max(0.0, to_display(Z)));
      terms.push_back({surd_log2(pp, qq, Z), std::abs(d)});
    }
  }
  void radial_term(const Rational& t) {
    const V v = add(m, scale(t, n));
    rational_term(Rational((r2ww - dot(v, v)) / r2ww));
  }
  void quality_terms(const End& e) {
    if (e.part == 0) {
      rational_term(Rational(Delta / (A * r2ww)));
      axial_terms(e.sigma);
      return;
    }
    const Rational s2 = uw * uw / (uu * ww);
    terms.push_back({log2_abs(s2) >> 1, std::sqrt(to_display(s2))});
    radial_term(e.value);
  }
  void close(CylinderVerdict& v, int sign_of_margin) const {
    v.margin_bucket = INT_MAX;
    double value = std::numeric_limits<double>::infinity();
    for (const Term& t : terms) {
      v.margin_bucket = std::min(v.margin_bucket, t.bucket);
      value = std::min(value, t.value);
    }
    v.margin = sign_of_margin * value;
  }

  Rational ww, uu, uw, fw, r2ww, A, B, C, Delta, X, Z;
  V m, n;
};

// Each constraint: every t, no t, or an interval [front, back].
struct Constraints {
  std::vector<End> fronts, backs;
  bool slab_none = false, side_none = false, in_surface = false;
};

Constraints constraints(const Judge& j) {
  Constraints k;
  if (j.uw.sign() != 0) {
    const End t0{1, Rational(-j.fw / j.uw), 0}, t1{2, Rational((j.ww - j.fw) / j.uw), 0};
    k.fronts.push_back(j.uw.sign() > 0 ? t0 : t1);
    k.backs.push_back(j.uw.sign() > 0 ? t1 : t0);
  } else {
    const int lo = j.fw.sign(), hi = Rational(j.ww - j.fw).sign();
    k.slab_none = lo < 0 || hi < 0;
    k.in_surface = !k.slab_none && (lo == 0 || hi == 0);
  }
  if (j.A.sign() > 0) {
    k.side_none = j.Delta.sign() < 0;
    if (!k.side_none) {
      k.fronts.push_back({0, Rational(0), -1});
      k.backs.push_back({0, Rational(0), 1});
    }
  } else {
    k.side_none = j.C.sign() > 0;
    k.in_surface = k.in_surface || j.C.sign() == 0;
  }
  return k;
}

// The clip: fmax the latest front end, bmin the earliest back end; ties (the rim)
// remembered.
struct Clip {
  std::size_t fi = 0, bi = 0;
  bool front_tie = false, back_tie = false;
};

Clip clip(const Judge& j, const Constraints& k) {
  Clip c;
  for (std::size_t i = 1; i < k.fronts.size(); ++i) {
    const int s = j.compare(k.fronts[i], k.fronts[c.fi]);
    c.front_tie = s == 0;
    if (s > 0) c.fi = i;
  }
  for (std::size_t i = 1; i < k.backs.size(); ++i) {
    const int s = j.compare(k.backs[i], k.backs[c.bi]);
    c.back_tie = s == 0;
    if (s < 0) c.bi = i;
  }
  return c;
}

// A nonempty clip ending at or after t = 0: the boundaries, else the hit and its margin.
CylinderVerdict judge_clip(Judge& j, const Constraints& k, const Clip& c, int gap,
                           const Request& request, CylinderVerdict v) {
  const End& fmax = k.fronts[c.fi];
  const End& bmin = k.backs[c.bi];
  const int sf = j.sign_of(fmax), sb = j.sign_of(bmin);
  const auto boundary = [&](BoundaryKind kind, const End* at) {
    v.decision = Decision::boundary;
    v.boundary = kind;
    if (request.t_double) v.t_double = at ? j.round<double>(*at) : 0.0;
    if (request.t_float) v.t_float = at ? j.round<float>(*at) : 0.0f;
    return v;
  };
  if (sf == 0 || sb == 0 || (k.in_surface && sf < 0))
    return boundary(BoundaryKind::origin, nullptr);
  if (k.in_surface) return boundary(BoundaryKind::coplanar, &fmax);
  if (gap == 0)
    return boundary(j.A.sign() > 0 && j.Z.sign() == 0 ? BoundaryKind::tangent : BoundaryKind::edge,
                    &fmax);
  const bool entering = sf > 0;
  if (entering ? c.front_tie : c.back_tie)
    return boundary(BoundaryKind::edge, entering ? &fmax : &bmin);
  const End& at = entering ? fmax : bmin;
  const End& other = entering ? bmin : fmax;
  j.quality_terms(at);
  if (entering) {
    j.origin_term(at.part);
  } else {
    for (int part : {0, 1, 2}) j.origin_term(part);
  }
  v.decision = Decision::hit;
  v.part = at.part;
  j.close(v, 1);
  if (request.t_double) v.t_double = j.round<double>(at);
  if (request.t_float) v.t_float = j.round<float>(at);
  v.other_double = j.round<double>(other);
  v.other_float = j.round<float>(other);
  return v;
}

}  // namespace

CylinderVerdict judge_cylinder(const geom::Ray<double>& ray, const geom::Cylinder<double>& cyl,
                               const Request& request) {
  if (!geom::all_finite(ray.origin) || !geom::all_finite(ray.direction) ||
      !geom::all_finite(cyl.base) || !geom::all_finite(cyl.axis) || !std::isfinite(cyl.radius)) {
    throw std::invalid_argument("rayrobust::oracle::mp::judge_cylinder: non-finite input");
  }
  CylinderVerdict v = fresh<CylinderVerdict>();
  const auto zero = [](const geom::Vec3<double>& x) { return x.x == 0 && x.y == 0 && x.z == 0; };
  if (cyl.radius == 0 || zero(cyl.axis) || zero(ray.direction)) {
    return degenerate<CylinderVerdict>();
  }
  Judge j(ray, cyl);
  if (request.exact_strings && j.A.sign() > 0 && j.Delta.sign() >= 0) {
    v.x_exact = j.X.str();
    v.z_exact = j.Z.str();
  }

  const Constraints k = constraints(j);
  const auto finish_miss = [&] {
    v.decision = Decision::miss;
    j.close(v, -1);
    return v;
  };
  if (k.side_none || k.slab_none) {
    if (k.side_none)
      j.rational_term(j.A.sign() > 0 ? Rational(j.Delta / (j.A * j.r2ww)) : Rational(j.C / j.r2ww));
    if (k.slab_none) j.origin_term(1), j.origin_term(2);
    return finish_miss();
  }
  const Clip c = clip(j, k);
  const End& fmax = k.fronts[c.fi];
  const End& bmin = k.backs[c.bi];
  const int gap = j.compare(fmax, bmin);
  if (gap > 0) {
    j.axial_terms(-1);
    j.axial_terms(1);
    j.radial_term(k.fronts[0].value);
    j.radial_term(k.backs[0].value);
    return finish_miss();
  }
  if (j.sign_of(bmin) < 0) {
    for (const End& e : k.backs)
      if (j.compare(e, bmin) == 0) j.origin_term(e.part);
    return finish_miss();
  }
  return judge_clip(j, k, c, gap, request, v);
}

}  // namespace rayrobust::oracle::mp
