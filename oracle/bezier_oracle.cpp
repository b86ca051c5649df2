// The primary ray-Bezier patch oracle: exact Bernstein subdivision on integers, exclusion by
// exact signs, Krawczyk's operator for existence and uniqueness, exact refinement by
// blossoming. The decision procedure and the margin are defined in bezier_verdict.hpp.
#include <CGAL/Interval_nt.h>
#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <boost/container/small_vector.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "oracle/bezier_verdict.hpp"
#include "oracle/exact_rounding.hpp"

namespace rayrobust::oracle {
namespace {

using Int = mpz_class;
using Interval = CGAL::Interval_nt<false>;
// A polynomial of degree m x n in the Bernstein basis over a box: coefficient (i, j) at
// (n + 1) i + j, i along u (the patch's layout, geom/bezier.hpp); a bicubic's 16 kept
// without a heap allocation.
struct Coefs {
  int m = 3, n = 3;
  boost::container::small_vector<Int, 16> c;
  Coefs() = default;
  Coefs(int m_, int n_) : m(m_), n(n_), c(std::size_t((m_ + 1) * (n_ + 1))) {}
  std::size_t size() const { return c.size(); }
  std::size_t stride() const { return std::size_t(n + 1); }  // from (i, j) to (i + 1, j)
  Int& operator[](std::size_t k) { return c[k]; }
  const Int& operator[](std::size_t k) const { return c[k]; }
  auto begin() const { return c.begin(); }
  auto end() const { return c.end(); }
};
// The largest degree of the patch, and so the longest line of coefficients.
constexpr int max_degree = geom::BezierPatch<double>::max_degree;
constexpr double nan_double = std::numeric_limits<double>::quiet_NaN();
constexpr float nan_float = std::numeric_limits<float>::quiet_NaN();
constexpr int width_limit = 62;      // boxes narrower than 2^-62 are left undecided
constexpr int refine_limit = 64;     // a root's box narrower than 2^-64 stops refining its side
constexpr int rounding_limit = 400;  // ... and its t's rounding (a t at a midpoint)

// A double as m 2^e with an integer m.
struct Dyadic {
  Int m;
  long e;
};
Dyadic dyadic(double x) {
  if (x == 0) return {Int(0), 0};
  int e = 0;
  const double f = std::frexp(x, &e);
  return {Int(std::ldexp(f, 53)), long(e) - 53};
}
Int scaled(const Dyadic& d, long e_min) {
  Int out = d.m;
  if (d.m != 0)
    mpz_mul_2exp(out.get_mpz_t(), out.get_mpz_t(), static_cast<mp_bitcnt_t>(d.e - e_min));
  return out;
}

// The case on integers: f, g, h's coefficients, d.d, and the power of two t carries:
// t = (h / dd) 2^t_exponent.
struct Setup {
  Coefs f, g, h;
  Int dd;
  long t_exponent = 0;
  long double n1_over_d = 0, n2_over_d = 0;  // |n1| / |d|, |n2| / |d| (for s)
};

std::optional<Setup> setup(const geom::Ray<double>& ray, const geom::BezierPatch<double>& b) {
  const std::size_t count = b.count();
  std::vector<Dyadic> pos(3 + 3 * count);
  std::array<Dyadic, 3> dir;
  for (int k = 0; k < 3; ++k) {
    pos[std::size_t(k)] = dyadic(ray.origin[std::size_t(k)]);
    dir[std::size_t(k)] = dyadic(ray.direction[std::size_t(k)]);
    for (std::size_t i = 0; i < count; ++i)
      pos[3 + 3 * i + std::size_t(k)] = dyadic(b.net[i][std::size_t(k)]);
  }
  auto least = [](const auto& v) {
    long e = std::numeric_limits<long>::max();
    for (const auto& d : v)
      if (d.m != 0) e = std::min(e, d.e);
    return e == std::numeric_limits<long>::max() ? 0 : e;
  };
  const long ep = least(pos), ed = least(dir);
  std::array<Int, 3> D{scaled(dir[0], ed), scaled(dir[1], ed), scaled(dir[2], ed)};
  if (D[0] == 0 && D[1] == 0 && D[2] == 0) return std::nullopt;
  // n1 = D x e_k, e_k the axis least along D; n2 = D x n1.
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (abs(D[std::size_t(i)]) < abs(D[std::size_t(k)])) k = i;
  std::array<Int, 3> e{0, 0, 0};
  e[std::size_t(k)] = 1;
  auto cross = [](const std::array<Int, 3>& a, const std::array<Int, 3>& c) {
    return std::array<Int, 3>{a[1] * c[2] - a[2] * c[1], a[2] * c[0] - a[0] * c[2],
                              a[0] * c[1] - a[1] * c[0]};
  };
  auto dot = [](const std::array<Int, 3>& a, const std::array<Int, 3>& c) {
    return Int(a[0] * c[0] + a[1] * c[1] + a[2] * c[2]);
  };
  const auto n1 = cross(D, e), n2 = cross(D, n1);
  Setup s;
  s.f = s.g = s.h = Coefs(b.degree_u, b.degree_v);
  const std::array<Int, 3> P{scaled(pos[0], ep), scaled(pos[1], ep), scaled(pos[2], ep)};
  for (std::size_t i = 0; i < count; ++i) {
    const std::array<Int, 3> R{scaled(pos[3 + 3 * i], ep) - P[0], scaled(pos[4 + 3 * i], ep) - P[1],
                               scaled(pos[5 + 3 * i], ep) - P[2]};
    s.f[i] = dot(n1, R);
    s.g[i] = dot(n2, R);
    s.h[i] = dot(D, R);
  }
  s.dd = dot(D, D);
  s.t_exponent = ep - ed;
  auto as_long_double = [](const Int& x) {
    long exp = 0;
    const double m = mpz_get_d_2exp(&exp, x.get_mpz_t());
    return std::ldexp(static_cast<long double>(m), static_cast<int>(exp));
  };
  const long double dd = as_long_double(s.dd);
  s.n1_over_d = std::sqrt(as_long_double(dot(n1, n1)) / dd);
  s.n2_over_d = std::sqrt(as_long_double(dot(n2, n2)) / dd);
  return s;
}

int sign_of(const Coefs& c) {  // +1 or -1 if every coefficient has that strict sign, else 0
  const int s = sgn(c[0]);
  if (s == 0) return 0;
  for (const auto& x : c)
    if (sgn(x) != s) return 0;
  return s;
}
bool all_zero(const Coefs& c) {
  return std::all_of(c.begin(), c.end(), [](const Int& x) { return x == 0; });
}
long double approximate(const Int& x, long shift) {
  long exp = 0;
  const double m = mpz_get_d_2exp(&exp, x.get_mpz_t());
  return std::ldexp(static_cast<long double>(m), static_cast<int>(exp - shift));
}
// Whether the origin lies outside the convex hull of the points (f_ij, g_ij), proved by a
// direction w with w . (f_ij, g_ij) > 0 for every point, checked exactly on the integers.
// The direction is found in floating point (the hull of the points scaled to about 1, by
// Andrew's monotone chain; the outward normal of an edge that the origin lies beyond):
// a wrong guess only fails the exact check.
bool hull_misses_origin(const Coefs& f, const Coefs& g) {
  const long sf = long(
      mpz_sizeinbase(std::max_element(f.begin(), f.end(),
                                      [](const Int& a, const Int& b) { return abs(a) < abs(b); })
                         ->get_mpz_t(),
                     2));
  const long sg = long(
      mpz_sizeinbase(std::max_element(g.begin(), g.end(),
                                      [](const Int& a, const Int& b) { return abs(a) < abs(b); })
                         ->get_mpz_t(),
                     2));
  struct P {
    long double x, y;
  };
  const std::size_t count = f.size();
  boost::container::small_vector<P, 16> pts(count);
  for (std::size_t i = 0; i < count; ++i) pts[i] = {approximate(f[i], sf), approximate(g[i], sg)};
  std::sort(pts.begin(), pts.end(),
            [](const P& a, const P& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  auto turn = [](const P& o, const P& a, const P& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  boost::container::small_vector<P, 33> hull(2 * count + 1);
  std::size_t k = 0;
  for (std::size_t i = 0; i < count; ++i) {
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = count - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  // Counterclockwise edges a -> b: the origin beyond one has turn(a, b, 0) < 0; w is that
  // edge's inward normal (-(b - a).y, (b - a).x), on which every point is >= w . a.
  for (std::size_t i = 0; i + 1 < k; ++i) {
    const P& a = hull[i];
    const P& b = hull[i + 1];
    if (!(turn(a, b, P{0, 0}) < 0)) continue;
    long double wx = -(b.y - a.y), wy = b.x - a.x;
    const long double scale = std::max(std::abs(wx), std::abs(wy));
    if (!(scale > 0)) continue;
    // w in integers of about 40 bits, then undone the points' scaling: w . (f 2^-sf, g 2^-sg)
    // has the sign of (wx 2^sg) f + (wy 2^sf) g.
    const Int ix(std::ldexp(static_cast<double>(wx / scale), 40)),
        iy(std::ldexp(static_cast<double>(wy / scale), 40));
    Int wxf = ix, wyg = iy;
    if (sg > sf) mpz_mul_2exp(wxf.get_mpz_t(), wxf.get_mpz_t(), static_cast<mp_bitcnt_t>(sg - sf));
    if (sf > sg) mpz_mul_2exp(wyg.get_mpz_t(), wyg.get_mpz_t(), static_cast<mp_bitcnt_t>(sf - sg));
    bool all = true;
    for (std::size_t j = 0; j < count && all; ++j) all = sgn(Int(wxf * f[j] + wyg * g[j])) < 0;
    if (all) return true;
  }
  return false;
}
// No zero of (f, g), or h < 0, anywhere on the box.
bool excluded(const Coefs& f, const Coefs& g, const Coefs& h) {
  if (sign_of(f) != 0 || sign_of(g) != 0 || sign_of(h) < 0) return true;
  return hull_misses_origin(f, g);
}

// de Casteljau at 1/2 of one line of degree d (a row, stride 1, along v, or a column,
// stride n + 1, along u), with sums for halvings: with L_0 = the line and
// L_k[i] = L_(k-1)[i] + L_(k-1)[i + 1], the halves are lo[k] = 2^(d - k) L_k[0] and
// hi[k] = 2^k L_(d - k)[k], both carrying the factor 2^d.
void split_line(const Int* in, std::size_t stride, int d, Int* lo, Int* hi) {
  std::array<Int, max_degree + 1> x;
  for (int i = 0; i <= d; ++i) x[std::size_t(i)] = in[std::size_t(i) * stride];
  lo[0] = x[0] << static_cast<mp_bitcnt_t>(d);
  hi[std::size_t(d) * stride] = x[std::size_t(d)] << static_cast<mp_bitcnt_t>(d);
  for (int k = 1; k <= d; ++k) {
    for (int i = 0; i + k <= d; ++i) x[std::size_t(i)] += x[std::size_t(i) + 1];
    lo[std::size_t(k) * stride] = x[0] << static_cast<mp_bitcnt_t>(d - k);
    hi[std::size_t(d - k) * stride] = x[std::size_t(d - k)] << static_cast<mp_bitcnt_t>(d - k);
  }
}
void split(const Coefs& c, bool along_u, Coefs& lo, Coefs& hi) {
  for (Coefs* x : {&lo, &hi}) x->m = c.m, x->n = c.n, x->c.resize(c.size());
  const std::size_t lines = std::size_t(along_u ? c.n + 1 : c.m + 1);
  for (std::size_t r = 0; r < lines; ++r) {
    const std::size_t first = along_u ? r : c.stride() * r, stride = along_u ? c.stride() : 1;
    split_line(&c[first], stride, along_u ? c.m : c.n, &lo[first], &hi[first]);
  }
}

// The restriction of one line of degree d to the parameter interval [a, a + w] / 2^q, by
// blossoming: output k is the blossom at (a, ..) (d - k times) and (a + w, ..) (k times),
// each de Casteljau level ((2^q - t) x + t y) on integers (a common factor 2^(d q)).
void restrict_line(const Int* in, std::size_t stride, int d, const Int& a, const Int& w, long q,
                   Int* out) {
  Int one;
  mpz_ui_pow_ui(one.get_mpz_t(), 2, static_cast<unsigned long>(q));
  const Int b = a + w;
  std::array<Int, max_degree + 1> x;  // reused: each assignment keeps its limbs
  for (int k = 0; k <= d; ++k) {
    for (int i = 0; i <= d; ++i) x[std::size_t(i)] = in[std::size_t(i) * stride];
    for (int level = 0; level < d; ++level) {
      const Int& t = level < d - k ? a : b;
      for (int i = 0; i + level < d; ++i)
        x[std::size_t(i)] = (one - t) * x[std::size_t(i)] + t * x[std::size_t(i) + 1];
    }
    out[std::size_t(k) * stride] = x[0];
  }
}
// The restriction to [au, au + wu] x [av, av + wv] / 2^q: a factor 2^((m + n) q).
Coefs restrict_to(const Coefs& c, const Int& au, const Int& wu, const Int& av, const Int& wv,
                  long q) {
  Coefs mid(c.m, c.n), out(c.m, c.n);
  const std::size_t stride = c.stride();
  for (std::size_t r = 0; r <= std::size_t(c.n); ++r)
    restrict_line(&c[r], stride, c.m, au, wu, q, &mid[r]);
  for (std::size_t r = 0; r <= std::size_t(c.m); ++r)
    restrict_line(&mid[stride * r], 1, c.n, av, wv, q, &out[stride * r]);
  return out;
}

// The coefficients as double intervals, scaled by one power of two (2^-shift) so that the
// largest has at most 52 bits: exact below that, floor and floor + 1 above.
long shift_for(std::initializer_list<const Coefs*> cs) {
  size_t bits = 0;
  for (const auto* c : cs)
    for (const auto& x : *c) bits = std::max(bits, mpz_sizeinbase(x.get_mpz_t(), 2));
  return long(bits) - 52;
}
// In the layout of Coefs, with its degrees.
struct Intervals {
  int m = 3, n = 3;
  boost::container::small_vector<Interval, 16> c;
};
Intervals intervals(const Coefs& c, long shift) {
  Intervals iv{c.m, c.n, boost::container::small_vector<Interval, 16>(c.size())};
  auto& out = iv.c;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (shift <= 0) {
      out[i] = Interval(c[i].get_d());
      continue;
    }
    Int y;
    mpz_fdiv_q_2exp(y.get_mpz_t(), c[i].get_mpz_t(), static_cast<mp_bitcnt_t>(shift));
    const double lo = y.get_d();
    out[i] = Interval(lo, lo + 1);
  }
  return iv;
}

// de Casteljau in intervals at a point parameter s over the d + 1 values x: an enclosure of
// the polynomial's value.
Interval casteljau(std::array<Interval, max_degree + 1> x, int d, double s) {
  for (int level = 1; level <= d; ++level)
    for (int i = 0; i + level <= d; ++i)
      x[std::size_t(i)] = (1 - s) * x[std::size_t(i)] + s * x[std::size_t(i) + 1];
  return x[0];
}
Interval value_at(const Intervals& iv, double u, double v) {
  const auto& c = iv.c;
  const std::size_t stride = std::size_t(iv.n + 1);
  std::array<Interval, max_degree + 1> rows{}, row{};
  for (std::size_t i = 0; i <= std::size_t(iv.m); ++i) {
    for (std::size_t j = 0; j < stride; ++j) row[j] = c[stride * i + j];
    rows[i] = casteljau(row, iv.n, v);
  }
  return casteljau(rows, iv.m, u);
}
// The range of a partial derivative over the box: the hull of its Bernstein coefficients,
// m (c_{i+1, j} - c_{i, j}) along u, n (c_{i, j+1} - c_{i, j}) along v (the convex hull
// property).
Interval derivative_range(const Intervals& iv, bool along_u) {
  const auto& c = iv.c;
  const int stride = iv.n + 1;
  const int along = along_u ? iv.m : iv.n, across = along_u ? iv.n : iv.m;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < along; ++i)
    for (int j = 0; j <= across; ++j) {
      const std::size_t a =
          along_u ? std::size_t(stride * (i + 1) + j) : std::size_t(stride * j + i + 1);
      const std::size_t b = along_u ? std::size_t(stride * i + j) : std::size_t(stride * j + i);
      const Interval d = along * (c[a] - c[b]);
      lo = std::min(lo, d.inf());
      hi = std::max(hi, d.sup());
    }
  return Interval(lo, hi);
}

// Krawczyk's operator over the coefficients' own box X = [0, 1]^2:
// K = m - Y F(m) + (I - Y J(X)) (X - m), m the middle, Y an approximate inverse of J there.
// Every root in X lies in K; K inside X's interior proves that X holds exactly one.
struct Krawczyk {
  bool unique = false, finite = false;
  std::array<Interval, 2> k;
};
Krawczyk krawczyk(const Intervals& f, const Intervals& g) {
  Krawczyk out;
  const Interval F0 = value_at(f, 0.5, 0.5), F1 = value_at(g, 0.5, 0.5);
  const Interval J[4] = {derivative_range(f, true), derivative_range(f, false),
                         derivative_range(g, true), derivative_range(g, false)};
  auto mid = [](const Interval& x) { return 0.5 * (x.inf() + x.sup()); };
  const double a = mid(J[0]), b = mid(J[1]), c = mid(J[2]), d = mid(J[3]);
  const double det = a * d - b * c;
  if (!(std::abs(det) > 0) || !std::isfinite(det)) return out;
  const double Y[4] = {d / det, -b / det, -c / det, a / det};
  const Interval dx(-0.5, 0.5);
  out.finite = out.unique = true;
  for (int r = 0; r < 2; ++r) {
    const Interval yf = Y[2 * r] * F0 + Y[2 * r + 1] * F1;
    // Row r of I - Y J.
    const Interval c0 = (r == 0 ? 1.0 : 0.0) - (Y[2 * r] * J[0] + Y[2 * r + 1] * J[2]);
    const Interval c1 = (r == 1 ? 1.0 : 0.0) - (Y[2 * r] * J[1] + Y[2 * r + 1] * J[3]);
    const Interval K = 0.5 - yf + c0 * dx + c1 * dx;
    out.k[std::size_t(r)] = K;
    out.finite = out.finite && std::isfinite(K.inf()) && std::isfinite(K.sup());
    out.unique = out.unique && out.finite && K.inf() > 0 && K.sup() < 1;
  }
  return out;
}

// A box of the subdivision: [a, a + 1] x [b, b + 1] / 2^k with its coefficients.
struct Box {
  Coefs f, g, h;
  Int a, b;
  long k;
};

// A dyadic box [au, au + wu] x [av, av + wv] / 2^q, with q >= 0.
struct Dbox {
  Int au, wu, av, wv;
  long q;
};

// A certified root: a dyadic box that holds it, and the widened box (global, as a Dbox of
// the same grain) in which it is the only root.
struct Root {
  Dbox at, only;
  bool refined = false;
  // Decisions (undecided: nullopt).
  std::optional<int> side;  // +1 inside (open square), -1 outside, 0 never (boundary kept apart)
  bool on_boundary_u = false, on_boundary_v = false;
  std::optional<int> t_sign;
  mpq_class t_lo, t_hi;
  double t_double = nan_double;
  float t_float = nan_float;
  bool t_rounded = false;
  std::optional<int> delta_bucket;  // of min(u, 1 - u, v, 1 - v) (inside) or the distance out
  double u = nan_double, v = nan_double;
  long double sine = 0;
  int steps = 0;
};

Int pow2(long q) {
  Int x;
  mpz_ui_pow_ui(x.get_mpz_t(), 2, static_cast<unsigned long>(q));
  return x;
}
mpq_class ratio(const Int& n, long q) {
  mpq_class x(n, pow2(q));
  x.canonicalize();
  return x;
}
// A local interval [lo, hi] of the dyadic interval [a, a + w] / 2^q as a dyadic interval of
// about 2^20 units, outward.
void narrow(const Int& a, const Int& w, long q, double lo, double hi, long r, Int& a2, Int& w2) {
  // a2 = a 2^r + floor(lo w 2^r), w2 = ceil(hi w 2^r) - floor(lo w 2^r).
  const mpq_class W(w * pow2(r));
  mpq_class L = W * mpq_class(lo), H = W * mpq_class(hi);
  Int fl, ce;
  mpz_fdiv_q(fl.get_mpz_t(), L.get_num_mpz_t(), L.get_den_mpz_t());
  mpz_cdiv_q(ce.get_mpz_t(), H.get_num_mpz_t(), H.get_den_mpz_t());
  a2 = a * pow2(r) + fl;
  w2 = ce - fl;
  (void)q;
}
double to_double(const Int& n, long q) {
  long exp = 0;
  const double m = mpz_get_d_2exp(&exp, n.get_mpz_t());
  return std::ldexp(m, static_cast<int>(exp - q));
}

// The range of min(x, 1 - x) over [a, a + w] / 2^q inside (0, 1) or the distance outside.
int side_of(const Int& a, const Int& w, long q) {  // +1 inside (0, 1), -1 outside [0, 1], 0 unsure
  const Int one = pow2(q);
  if (a > 0 && a + w < one) return 1;
  if (a + w < 0 || a > one) return -1;
  return 0;
}

// The Bernstein weights of degree d at x, or their derivatives, in long double (for the
// sine, a display bucket); the cubic's closed forms kept as they were.
std::array<long double, max_degree + 1> bernstein_weights(long double x, int d, bool derivative) {
  std::array<long double, max_degree + 1> w{};
  const long double y = 1 - x;
  if (d == 3) {
    if (derivative)
      w = {-3 * y * y, 3 * y * (y - 2 * x), 3 * x * (2 * y - x), 3 * x * x};
    else
      w = {y * y * y, 3 * x * y * y, 3 * x * x * y, x * x * x};
    return w;
  }
  // B^k_i(x) by the recurrence B^k_i = y B^(k-1)_i + x B^(k-1)_(i-1), up to k = d (or d - 1
  // for the derivative, d (B^(d-1)_(i-1) - B^(d-1)_i)).
  const int k_end = derivative ? d - 1 : d;
  std::array<long double, max_degree + 1> b{};
  b[0] = 1;
  for (int k = 1; k <= k_end; ++k)
    for (int i = k; i >= 0; --i)
      b[std::size_t(i)] =
          (i < k ? y * b[std::size_t(i)] : 0) + (i > 0 ? x * b[std::size_t(i) - 1] : 0);
  if (!derivative) return b;
  for (int i = 0; i <= d; ++i)
    w[std::size_t(i)] = d * ((i > 0 ? b[std::size_t(i) - 1] : 0) - (i < d ? b[std::size_t(i)] : 0));
  return w;
}

class Judge {
 public:
  Judge(const Setup& s, const Request& r) : s_(s), request_(r) {}

  BezierVerdict run() {
    BezierVerdict v = fresh<BezierVerdict>();
    v.decided_by = Stage::ring;
    v.rounded_by = Stage::rational;
    subdivide();
    for (auto& r : roots_) refine(r);
    v.boxes = boxes_;
    v.depth = int(deepest_);
    v.roots = int(roots_.size());
    v.u = v.v = nan_double;
    for (const auto& r : roots_) v.refinements += r.steps;
    decide(v);
    return v;
  }

 private:
  const Setup& s_;
  Request request_;
  std::vector<Root> roots_;
  std::vector<Box> undecided_;
  bool coplanar_ = false;
  bool over_budget_ = false;
  int boxes_ = 0;
  long deepest_ = 0;
  long narrowest_excluded_ = 0;

  void subdivide() {
    std::vector<Box> stack;
    // The search square: [0, 1]^2 widened by a quarter on each side, so that the roots just
    // outside the patch are found (their distance is a miss's margin).
    const Int six(6), less(-1);
    stack.push_back({restrict_to(s_.f, less, six, less, six, 2),
                     restrict_to(s_.g, less, six, less, six, 2),
                     restrict_to(s_.h, less, six, less, six, 2), 0, 0, 0});
    while (!stack.empty()) {
      Box box = std::move(stack.back());
      stack.pop_back();
      ++boxes_;
      deepest_ = std::max(deepest_, box.k);
      if (excluded(box.f, box.g, box.h)) {
        narrowest_excluded_ = std::max(narrowest_excluded_, box.k);
        continue;
      }
      if (all_zero(box.f) || all_zero(box.g)) {
        coplanar_ = true;
        continue;
      }
      // Krawczyk on the box itself first (no restriction): K outside it proves no root;
      // only a K well inside the widened box is worth the widened test.
      // (Certified first: a root just outside the square, found in the widened box, is a
      // margin of the verdict.)
      const auto own = own_krawczyk(box);
      const bool promising = own.finite && own.k[0].inf() > -0.25 && own.k[0].sup() < 1.25 &&
                             own.k[1].inf() > -0.25 && own.k[1].sup() < 1.25;
      if (promising && certify(box)) continue;
      if (own.finite &&
          (own.k[0].sup() < 0 || own.k[0].inf() > 1 || own.k[1].sup() < 0 || own.k[1].inf() > 1)) {
        narrowest_excluded_ = std::max(narrowest_excluded_, box.k);
        continue;
      }
      if (box.k >= width_limit || boxes_ + long(stack.size()) >= bezier_box_budget) {
        if (!meets_square(box)) continue;  // only roots outside the patch: no decision there
        over_budget_ = over_budget_ || box.k < width_limit;
        undecided_.push_back(std::move(box));
        continue;
      }
      Coefs flo, fhi, glo, ghi, hlo, hhi;
      split(box.f, true, flo, fhi);
      split(box.g, true, glo, ghi);
      split(box.h, true, hlo, hhi);
      for (int half = 0; half < 2; ++half) {
        Coefs f2[2], g2[2], h2[2];
        split(half ? fhi : flo, false, f2[0], f2[1]);
        split(half ? ghi : glo, false, g2[0], g2[1]);
        split(half ? hhi : hlo, false, h2[0], h2[1]);
        for (int q = 0; q < 2; ++q)
          stack.push_back({f2[q], g2[q], h2[q], 2 * box.a + half, 2 * box.b + q, box.k + 1});
      }
    }
  }

  // Krawczyk on the box widened by a quarter each side, [4a - 1, 4a + 5] / 2^(k + 2) (its
  // coefficients restricted there exactly); a new root is kept unless one kept already lies
  // in its widened box (the same root: each widened box holds only one).
  bool certify(const Box& box) {
    // The box [a, a + 1] / 2^k of the search square is u in [6 a - 2^k, 6 a + 6 - 2^k] /
    // 2^(k + 2); widened by a quarter, [12 a - 3 - 2^(k + 1), + 18] / 2^(k + 3).
    const Int six(6), eighteen(18);
    const Int wa = 12 * box.a - 3 - pow2(box.k + 1), wb = 12 * box.b - 3 - pow2(box.k + 1);
    const long wq = box.k + 3;
    const Coefs wf = restrict_to(box.f, Int(-1), six, Int(-1), six, 2);
    const Coefs wg = restrict_to(box.g, Int(-1), six, Int(-1), six, 2);
    CGAL::Protect_FPU_rounding<true> protect;
    // Each equation scaled apart (Krawczyk's operator does not change under that).
    const auto kr = krawczyk(intervals(wf, shift_for({&wf})), intervals(wg, shift_for({&wg})));
    if (!kr.unique) return false;
    constexpr long r = 20;
    Root root;
    narrow(wa, eighteen, wq, kr.k[0].inf(), kr.k[0].sup(), r, root.at.au, root.at.wu);
    narrow(wb, eighteen, wq, kr.k[1].inf(), kr.k[1].sup(), r, root.at.av, root.at.wv);
    root.at.q = wq + r;
    root.only = {wa, eighteen, wb, eighteen, wq};
    for (const auto& kept : roots_)
      if (inside(kept.at, root.only) || inside(root.at, kept.only)) return true;
    roots_.push_back(std::move(root));
    return true;
  }
  // Whether the box (of the search square) meets the closed square [0, 1]^2.
  static bool meets_square(const Box& box) {
    const Int one = pow2(box.k);
    auto meets = [&](const Int& a) { return 6 * (a + 1) - one >= 0 && 6 * a - one <= 4 * one; };
    return meets(box.a) && meets(box.b);
  }
  // Krawczyk's operator on the box itself: every root in it lies in K, so K outside the box
  // (in u or in v) proves it holds none (interval Newton's exclusion).
  static Krawczyk own_krawczyk(const Box& box) {
    CGAL::Protect_FPU_rounding<true> protect;
    return krawczyk(intervals(box.f, shift_for({&box.f})), intervals(box.g, shift_for({&box.g})));
  }
  // Whether dyadic box x lies within y.
  static bool inside(const Dbox& x, const Dbox& y) {
    const long q = std::max(x.q, y.q);
    auto up = [&](const Int& n, long from) { return Int(n * pow2(q - from)); };
    return up(x.au, x.q) >= up(y.au, y.q) && up(x.au + x.wu, x.q) <= up(y.au + y.wu, y.q) &&
           up(x.av, x.q) >= up(y.av, y.q) && up(x.av + x.wv, x.q) <= up(y.av + y.wv, y.q);
  }

  bool wants_t() const { return request_.t_double || request_.t_float || request_.exact_strings; }

  // Refines a root's box until what the verdict needs of it is decided, or the box is
  // narrower than 2^-refine_limit.
  // The dyadic with the fewest bits in [a, a + w] (as a numerator over 2^q).
  static Int simplest(const Int& a, const Int& w, long q) {
    for (long s = q; s > 0; --s) {
      Int step = pow2(s), c;
      mpz_cdiv_q(c.get_mpz_t(), a.get_mpz_t(), step.get_mpz_t());
      c *= step;
      if (c <= a + w) return c;
    }
    return a;
  }
  // Whether the root is exactly the simplest dyadic point of B (f and g vanish there,
  // exactly: B's coefficients restricted to the point are its values): then B becomes it.
  bool snap(Dbox& B) const {
    const Int cu = simplest(B.au, B.wu, B.q), cv = simplest(B.av, B.wv, B.q), zero(0);
    const Coefs f = restrict_to(s_.f, cu, zero, cv, zero, B.q);
    if (f[0] != 0) return false;
    if (restrict_to(s_.g, cu, zero, cv, zero, B.q)[0] != 0) return false;
    B = {cu, zero, cv, zero, B.q};
    return true;
  }

  void refine(Root& r) {
    bool snapped = false;
    for (;;) {
      Dbox& B = r.at;
      if (!snapped &&
          long(mpz_sizeinbase(std::max(B.wu, B.wv).get_mpz_t(), 2)) - B.q < -refine_limit)
        snapped = snap(B);
      const Coefs f = restrict_to(s_.f, B.au, B.wu, B.av, B.wv, B.q);
      const Coefs g = restrict_to(s_.g, B.au, B.wu, B.av, B.wv, B.q);
      const Coefs h = restrict_to(s_.h, B.au, B.wu, B.av, B.wv, B.q);
      const int su = side_of(B.au, B.wu, B.q), sv = side_of(B.av, B.wv, B.q);
      if (su > 0 && sv > 0)
        r.side = 1;
      else if (su < 0 || sv < 0)
        r.side = -1;
      else
        r.side.reset();
      r.on_boundary_u = su == 0;
      r.on_boundary_v = sv == 0;
      const auto [hmin, hmax] =
          std::minmax_element(h.begin(), h.end(), [](const Int& a, const Int& b) { return a < b; });
      r.t_sign = sgn(*hmin) > 0   ? std::optional<int>(1)
                 : sgn(*hmax) < 0 ? std::optional<int>(-1)
                                  : std::nullopt;
      // t's enclosure over B: h's coefficient hull / dd, times 2^t_exponent, over the
      // restriction's factor 2^((m + n) q).
      const long e = s_.t_exponent - long(h.m + h.n) * B.q;
      auto t_of = [&](const Int& hv) {
        mpq_class x(hv, s_.dd);
        if (e > 0) mpq_mul_2exp(x.get_mpq_t(), x.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
        if (e < 0) mpq_div_2exp(x.get_mpq_t(), x.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
        x.canonicalize();
        return x;
      };
      r.t_lo = t_of(*hmin);
      r.t_hi = t_of(*hmax);
      bool t_done = true;
      // Inside or undecided (a boundary's t is reported), ahead: t rounded.
      if (r.t_sign && *r.t_sign > 0 && (!r.side || *r.side > 0) && wants_t()) {
        if (request_.t_double) {
          const double lo = round_to_double(r.t_lo), hi = round_to_double(r.t_hi);
          t_done = t_done && lo == hi;
          r.t_double = lo;
        }
        if (request_.t_float) {
          const float lo = round_to_float(r.t_lo), hi = round_to_float(r.t_hi);
          t_done = t_done && lo == hi;
          r.t_float = lo;
        }
      }
      if (!(request_.t_double || request_.t_float)) {
        r.t_double = round_to_double(r.t_lo);
        r.t_float = round_to_float(r.t_lo);
      }
      r.t_rounded = t_done;
      // The distance to the boundary: inside, min(u, 1 - u, v, 1 - v); outside, the
      // larger overshoot of u or v. Its bucket, decided when both ends of B agree.
      const long width_log2 = long(mpz_sizeinbase(std::max(B.wu, B.wv).get_mpz_t(), 2)) - B.q;
      // A distance within 2^-64 of a power of two (an exact dyadic root, as 1/2) keeps the
      // bucket of B's lower end.
      r.delta_bucket = delta_bucket(B, r.side, width_log2 < -refine_limit && !snapped);
      r.u = to_double(B.au, B.q);
      r.v = to_double(B.av, B.q);
      // What the verdict needs of this root: its side and t's sign; inside and ahead, t
      // rounded; ahead, its distance's bucket.
      const bool ahead = r.t_sign && *r.t_sign > 0;
      const bool done = r.side && r.t_sign && (!ahead || r.delta_bucket) &&
                        (*r.side < 0 || !ahead || r.t_rounded);
      const bool at_boundary = !r.side || !r.t_sign;
      if (done || snapped || (at_boundary && width_log2 < -refine_limit) ||
          width_log2 < -rounding_limit) {
        r.sine = sine(r.u, r.v);
        return;
      }
      // Krawczyk in B's coordinates: B holds the root, so K does.
      CGAL::Protect_FPU_rounding<true> protect;
      const auto kr = krawczyk(intervals(f, shift_for({&f})), intervals(g, shift_for({&g})));
      ++r.steps;
      const double klu = kr.finite ? std::max(0.0, kr.k[0].inf()) : 0.0;
      const double khu = kr.finite ? std::min(1.0, kr.k[0].sup()) : 1.0;
      const double klv = kr.finite ? std::max(0.0, kr.k[1].inf()) : 0.0;
      const double khv = kr.finite ? std::min(1.0, kr.k[1].sup()) : 1.0;
      if (!kr.finite || std::max(khu - klu, khv - klv) > 0.75) {
        // No contraction in double intervals (a near-singular root): stop undecided.
        r.sine = sine(r.u, r.v);
        return;
      }
      constexpr long grain = 20;
      const double wl = std::max({khu - klu, khv - klv, 0x1p-60});
      const long rbits = std::max<long>(
          1, grain - std::ilogb(wl) - long(mpz_sizeinbase(std::max(B.wu, B.wv).get_mpz_t(), 2)));
      Dbox next;
      narrow(B.au, B.wu, B.q, klu, khu, rbits, next.au, next.wu);
      narrow(B.av, B.wv, B.q, klv, khv, rbits, next.av, next.wv);
      next.q = B.q + rbits;
      B = next;
    }
  }

  static std::optional<int> delta_bucket(const Dbox& B, const std::optional<int>& side,
                                         bool lower_end) {
    if (!side) return std::nullopt;
    const Int one = pow2(B.q);
    // Each coordinate's distance range [lo, hi] to the nearer end (inside) or its overshoot.
    std::optional<int> bucket;
    if (*side > 0) {
      // min over the four of the lower ends, and of the upper ends.
      const Int lo = std::min<Int>({B.au, one - B.au - B.wu, B.av, one - B.av - B.wv});
      const Int hi = std::min<Int>({B.au + B.wu, one - B.au, B.av + B.wv, one - B.av});
      const int a = floor_log2(ratio(lo, B.q)), b = floor_log2(ratio(hi, B.q));
      if (a == b || lower_end) bucket = a;
      return bucket;
    }
    auto over = [&](const Int& a, const Int& w, Int& lo, Int& hi) {
      if (a + w < 0)
        lo = -(a + w), hi = -a;
      else if (a > one)
        lo = a - one, hi = a + w - one;
      else
        lo = hi = 0;
    };
    Int lu, hu, lv, hv;
    over(B.au, B.wu, lu, hu);
    over(B.av, B.wv, lv, hv);
    const Int lo = std::max(lu, lv), hi = std::max(hu, hv);
    if (lo <= 0) return std::nullopt;
    const int a = floor_log2(ratio(lo, B.q)), b = floor_log2(ratio(hi, B.q));
    if (a == b || lower_end) bucket = a;
    return bucket;
  }

  // s = |d.(q_u x q_v)| / (|d| |q_u| |q_v|) at the root's (u, v), in long double, from the
  // derivatives in the ray's orthogonal frame (n1, n2, d): q_u = (f_u / |n1|, g_u / |n2|,
  // h_u / |d|) times one common scale, which cancels.
  long double sine(double u, double v) const {
    const long shift = std::max(0L, shift_for({&s_.f, &s_.g, &s_.h}));
    auto partial = [&](const Coefs& c, bool along_u) {
      const auto wu = bernstein_weights(u, c.m, along_u), wv = bernstein_weights(v, c.n, !along_u);
      long double out = 0;
      for (std::size_t i = 0; i <= std::size_t(c.m); ++i)
        for (std::size_t j = 0; j <= std::size_t(c.n); ++j)
          out += wu[i] * wv[j] * approximate(c[c.stride() * i + j], shift);
      return out;
    };
    const long double fu = partial(s_.f, true) / s_.n1_over_d,
                      fv = partial(s_.f, false) / s_.n1_over_d;
    const long double gu = partial(s_.g, true) / s_.n2_over_d,
                      gv = partial(s_.g, false) / s_.n2_over_d;
    const long double hu = partial(s_.h, true), hv = partial(s_.h, false);
    const long double qu = std::sqrt(fu * fu + gu * gu + hu * hu);
    const long double qv = std::sqrt(fv * fv + gv * gv + hv * hv);
    if (!(qu > 0 && qv > 0)) return 0;
    return std::abs(fu * gv - fv * gu) / (qu * qv);
  }

  void decide(BezierVerdict& v) {
    // Every boundary here but the coplanar one is one the refinement stopped at: its width
    // limit, or its budget where an undecided box was left for want of it.
    auto boundary = [&](BoundaryKind k) {
      v.decision = Decision::boundary;
      v.boundary = k;
      v.limit = k == BoundaryKind::coplanar ? Limit::none : Limit::width;
      v.margin = 0;
      v.margin_bucket = zero_margin_bucket;
      v.t_double = nan_double;
      v.t_float = nan_float;
      v.other_double = nan_double;
      v.other_float = nan_float;
    };
    if (coplanar_) return boundary(BoundaryKind::coplanar);
    // The hits, nearest first by t's enclosure.
    std::vector<const Root*> hits;
    for (const auto& r : roots_)
      if (r.side && *r.side > 0 && r.t_sign && *r.t_sign > 0) hits.push_back(&r);
    std::sort(hits.begin(), hits.end(),
              [](const Root* a, const Root* b) { return a->t_lo < b->t_lo; });
    const Root* nearest = hits.empty() ? nullptr : hits.front();
    // Anything undecided that could come before the nearest hit makes a boundary.
    auto before = [&](const mpq_class& t_lo) { return !nearest || t_lo < nearest->t_hi; };
    if (!undecided_.empty()) {
      v.unresolved = over_budget_;
      boundary(BoundaryKind::tangent);
      if (over_budget_) v.limit = Limit::budget;
      return;
    }
    for (const auto& r : roots_) {
      if (!r.side && (!r.t_sign || *r.t_sign > 0) && before(r.t_lo)) {
        boundary(r.on_boundary_u && r.on_boundary_v ? BoundaryKind::vertex : BoundaryKind::edge);
        // The point on the boundary curve, where its t was rounded (a surface of two patches
        // joins there: verify/families/bezier.hpp).
        if (r.t_rounded && r.t_sign) {
          v.t_double = r.t_double;
          v.t_float = r.t_float;
          v.u = r.u;
          v.v = r.v;
        }
        return;
      }
      if (r.side && *r.side > 0 && !r.t_sign) return boundary(BoundaryKind::origin);
    }
    if (hits.size() > 1 && !(hits[0]->t_hi < hits[1]->t_lo)) return boundary(BoundaryKind::vertex);
    if (nearest && (!nearest->t_rounded || !nearest->delta_bucket))
      return boundary(BoundaryKind::edge);
    // Roots just outside the square ahead, and nearer than the hit: their distance.
    std::optional<int> outside;
    for (const auto& r : roots_)
      if (r.side && *r.side < 0 && r.t_sign && *r.t_sign > 0 && before(r.t_lo) && r.delta_bucket)
        outside = outside ? std::min(*outside, *r.delta_bucket) : *r.delta_bucket;
    if (nearest) {
      v.decision = Decision::hit;
      v.t_double = nearest->t_double;
      v.t_float = nearest->t_float;
      v.u = nearest->u;
      v.v = nearest->v;
      int bucket = *nearest->delta_bucket;
      const long double s = nearest->sine;
      const int sine_bucket = s > 0 ? std::ilogb(s) : zero_margin_bucket;
      v.delta_bucket = bucket;
      v.sine_bucket = sine_bucket;
      bucket = std::min(bucket, sine_bucket);
      if (outside) bucket = std::min(bucket, *outside);
      v.margin_bucket = bucket;
      v.margin = bucket == zero_margin_bucket ? 0 : std::ldexp(1.0, bucket);
      if (hits.size() > 1) {
        v.other_double = hits[1]->t_double;
        v.other_float = hits[1]->t_float;
      }
      if (request_.exact_strings)
        v.t_exact = "[" + nearest->t_lo.get_str() + ", " + nearest->t_hi.get_str() + "]";
      return;
    }
    v.decision = Decision::miss;
    int bucket = -int(narrowest_excluded_);
    if (outside) bucket = std::min(bucket, *outside);
    v.margin_bucket = bucket;
    v.margin = -std::ldexp(1.0, bucket);
  }
};

}  // namespace

BezierVerdict judge_bezier(const geom::Ray<double>& ray, const geom::BezierPatch<double>& patch,
                           const Request& request) {
  if (!patch.valid_degree(patch.degree_u) || !patch.valid_degree(patch.degree_v))
    throw std::invalid_argument("bezier oracle: a degree outside 1 .. " +
                                std::to_string(patch.max_degree));
  const auto s = setup(ray, patch);
  if (!s) {
    BezierVerdict v = fresh<BezierVerdict>();
    v.decision = Decision::boundary;
    v.boundary = BoundaryKind::degenerate;
    v.u = v.v = nan_double;
    return v;
  }
  return Judge(*s, request).run();
}

}  // namespace rayrobust::oracle
