// The independent ray-Bezier patch check, for a patch of any degree m x n (geom/bezier.hpp;
// 1 <= m, n <= max_degree): Boost.Multiprecision only, sharing nothing with
// the primary (no subdivision, no intervals, no integers). Newton's method on
// q(u, v) - p - t d = 0 (long double to settle, then 200-bit binary floating point), from a 10 x 10
// grid of starts over
// [-1/16, 17/16]^2, and each converged point certified by the Newton-Kantorovich theorem
// (L. V. Kantorovich 1948; J. M. Ortega, "The Newton-Kantorovich theorem", Amer. Math.
// Monthly 75, 1968): with beta = |J(x)^-1|, eta = |J(x)^-1 F(x)| and L a Lipschitz constant
// of J (max norms), beta L eta <= 1/2 proves a unique root within 2 eta of x. The nearest
// certified root in the square with t > 0 is the hit; t rounded from x's t, decided when
// t -+ 2 eta round alike. A start grid can miss roots, so a miss, and a hit as the nearest,
// stand only where the square's cells clear every other root (Check::only_found: the ray's
// plane functions, a combination of the two, or t bounded over each cell by Lipschitz
// constants or Taylor's second-order form; with Lipschitz bounds alone it decided 5 of 40
// grazing cases in float, with both and the combination 36); before that check the
// grid's miss was taken as decided, and on 9 of 600 degenerate double cases (rays nearly in a
// planar patch's plane) it missed a root that Newton from the primary's (u, v, t) converges to
// in 300 bits (residual 1e-89, a simple root well inside the square): the primary was right.
// It cannot decide a root within 2 eta of the square's boundary, a tangent or a double root,
// nor a point where Newton converged but the theorem failed (near-singular), nor what its
// cells cannot clear: those verdicts are `decided = false` (boundary). The agreement tests compare
// the decided verdicts of both oracles: decision and t, bit for bit.
#include <array>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "oracle/bezier_verdict.hpp"

namespace rayrobust::oracle::mp {
namespace {

using Real = boost::multiprecision::number<
    boost::multiprecision::cpp_bin_float<200, boost::multiprecision::digit_base_2>,
    boost::multiprecision::et_off>;
template <class N>
struct V3T {
  N x, y, z;
};
using V3 = V3T<Real>;
template <class N>
V3T<N> operator-(const V3T<N>& a, const V3T<N>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
V3 lift(const geom::Vec3<double>& v) { return {Real(v.x), Real(v.y), Real(v.z)}; }
Real norm_max(const V3& a) { return std::max({abs(a.x), abs(a.y), abs(a.z)}); }
using std::abs;

using Patch = geom::BezierPatch<double>;
constexpr int max_degree = Patch::max_degree;
constexpr std::size_t max_count = Patch::capacity;  // (max_degree + 1)^2

// Bernstein weights B^k_i(s) and their derivatives of degree k (1 <= k <= max_degree) at s,
// i = 0..k. Cubic: the closed forms. Otherwise B^{k-1} by the recurrence
// B^j_i = s B^{j-1}_{i-1} + (1 - s) B^{j-1}_i (from B^0_0 = 1), then
// B^k_i = s B^{k-1}_{i-1} + (1 - s) B^{k-1}_i and B^k_i' = k (B^{k-1}_{i-1} - B^{k-1}_i)
// (B^{k-1}_{-1} = B^{k-1}_k = 0). For s in [0, 1] every term is nonnegative: each weight
// is within about 2k roundings (relative) of itself.
template <class N>
void weights(int k, const N& s, N w[max_degree + 1], N dw[max_degree + 1]) {
  const N r = 1 - s;
  if (k == 3) {
    w[0] = r * r * r, w[1] = 3 * s * r * r, w[2] = 3 * s * s * r, w[3] = s * s * s;
    dw[0] = -3 * r * r, dw[1] = 3 * r * (r - 2 * s), dw[2] = 3 * s * (2 * r - s), dw[3] = 3 * s * s;
    return;
  }
  N b[max_degree];  // B^{k-1}_0..k-1
  b[0] = N(1);
  for (int j = 1; j < k; ++j) {
    b[j] = s * b[j - 1];
    for (int i = j - 1; i > 0; --i) b[i] = s * b[i - 1] + r * b[i];
    b[0] = r * b[0];
  }
  w[0] = r * b[0], dw[0] = -(k * b[0]);
  for (int i = 1; i < k; ++i) w[i] = s * b[i - 1] + r * b[i], dw[i] = k * (b[i - 1] - b[i]);
  w[k] = s * b[k - 1], dw[k] = k * b[k - 1];
}

// A certified root: within `radius` of (u, v, t), and the only root within `alone` of it
// (the theorem's uniqueness radius, taken as 1 / (beta L)).
struct Root {
  Real u, v, t, radius, alone;
};

// A polynomial's Bernstein coefficients of degree m x n over [0, 1]^2 (the patch's), row
// u = i, column v = j at (n + 1) i + j (the patch's stride; 4 i + j for a bicubic).
struct Coefficients {
  int m = 3, n = 3;
  std::array<long double, max_count> c{};
  long double& operator[](std::size_t k) { return c[k]; }
  const long double& operator[](std::size_t k) const { return c[k]; }
  long double at(int i, int j) const {
    return c[std::size_t(i) * std::size_t(n + 1) + std::size_t(j)];
  }
};

// The Bernstein weights of degrees m (in u) and n (in v) and their derivatives at a cell's
// centre (u, v).
struct Weights {
  long double wu[max_degree + 1], dwu[max_degree + 1], wv[max_degree + 1], dwv[max_degree + 1];
  Weights(int m, int n, long double u, long double v) {
    weights(m, u, wu, dwu);
    weights(n, v, wv, dwv);
  }
};

// A function's range over a cell, and its derivatives at the centre.
struct Range {
  long double lo, hi, du, dv;
  bool clear() const { return lo > 0 || hi < 0; }  // no zero there
};

// The range of a polynomial b of degree m x n over the cells of the square, rigorously for
// the polynomial whose coefficients are within `carried` (in value over the square) of b's:
// b's value at the centre -+ the lesser of two bounds -+ the long double evaluation's error.
// The bounds: b's Lipschitz constants times the half-width r (the first Bernstein
// differences' largest, times m along u, times n along v: b_u = m sum_ij
// (b_{i+1,j} - b_ij) B^{m-1}_i B^n_j), or Taylor's second-order form (|b_u| + |b_v|) r at the
// centre + (M_uu + 2 M_uv + M_vv) r^2 / 2, with M the second derivatives' bounds over the
// square (the second Bernstein differences' largest, times m (m - 1) for b_uu and
// n (n - 1) for b_vv, the mixed differences' times m n for b_uv; for a bicubic 6, 6 and 9),
// which shrinks as r^2 where the gradient is small. Degree 1 along u has no second
// difference there: M_uu = 0.
class Enclosure {
 public:
  long double big = 0, err = 0;  // the largest |coefficient|; the value's error
  Enclosure(const Coefficients& b, long double carried) {
    const int m = b.m, n = b.n;
    long double muu = 0, mvv = 0, muv = 0;
    const auto at = [&](int i, int j) { return b.at(i, j); };
    for (int i = 0; i <= m; ++i)
      for (int j = 0; j <= n; ++j) {
        big = std::max(big, std::abs(at(i, j)));
        if (i < m) lu_ = std::max(lu_, m * std::abs(at(i + 1, j) - at(i, j)));
        if (j < n) lv_ = std::max(lv_, n * std::abs(at(i, j + 1) - at(i, j)));
        if (i < m - 1) muu = std::max(muu, std::abs(at(i + 2, j) - 2 * at(i + 1, j) + at(i, j)));
        if (j < n - 1) mvv = std::max(mvv, std::abs(at(i, j + 2) - 2 * at(i, j + 1) + at(i, j)));
        if (i < m && j < n)
          muv = std::max(muv, std::abs(at(i + 1, j + 1) - at(i + 1, j) - at(i, j + 1) + at(i, j)));
      }
    // The coefficients' rounding to long double and the evaluation's (weights summing to 1,
    // at most (max_degree + 1)^2 = 64 terms, each weight within about 2k roundings of itself:
    // about a hundred roundings of 2^-64 each, against the 2^12 allowed), generously, beside
    // what is carried; for the derivatives at the centre (the weights' derivatives of degree
    // k sum to at most 2k in magnitude: 2m along u, 2n along v), 2m and 2n times that. A
    // difference of two long doubles is within 2^-64 of itself, a second difference within
    // 2^-63 of its operands (an absolute term); both widened generously.
    err = big * 0x1p-52L + carried;
    derr_u_ = 2 * m * err, derr_v_ = 2 * n * err;
    lu_ *= 1 + 0x1p-52L, lv_ *= 1 + 0x1p-52L;
    curve_ = (m * (m - 1) * muu + 2 * m * n * muv + n * (n - 1) * mvv) / 2 * (1 + 0x1p-50L) +
             big * 0x1p-52L;
  }
  Range over(const Coefficients& b, const Weights& w, long double r) const {
    long double x = 0, xu = 0, xv = 0;
    for (int i = 0; i <= b.m; ++i)
      for (int j = 0; j <= b.n; ++j) {
        const long double k = b.at(i, j);
        x += w.wu[i] * w.wv[j] * k, xu += w.dwu[i] * w.wv[j] * k, xv += w.wu[i] * w.dwv[j] * k;
      }
    const long double lipschitz = (lu_ + lv_) * r;
    const long double taylor =
        ((std::abs(xu) + std::abs(xv) + (derr_u_ + derr_v_)) * r + curve_ * r * r) * (1 + 0x1p-50L);
    const long double spread = std::min(lipschitz, taylor) + err;
    return {x - spread, x + spread, xu, xv};
  }

 private:
  long double lu_ = 0, lv_ = 0, curve_ = 0, derr_u_ = 0, derr_v_ = 0;
};

// A Lipschitz constant of J = [q_u q_v -d] over [-1, 2]^2, in units of S (Check), for a
// patch of degree m x n (the derivation: Check's constructor). Exact in double: integers
// below 2^53.
double lipschitz_units(int m, int n) {
  const auto pow3 = [](int e) {
    double x = 1;
    for (int k = 0; k < e; ++k) x *= 3;
    return x;
  };
  // Bounds on the sums of |B^k_i|, |B^k_i'| and |B^k_i''| over [-1, 2].
  const auto sum0 = [&](int k) { return pow3(k); };
  const auto sum1 = [&](int k) { return 2.0 * k * pow3(k - 1); };
  const auto sum2 = [&](int k) { return k >= 2 ? 4.0 * k * (k - 1) * pow3(k - 2) : 0.0; };
  const double quu = sum2(m) * sum0(n), quv = sum1(m) * sum1(n), qvv = sum0(m) * sum2(n);
  return quu + 2 * quv + qvv;
}

class Check {
 public:
  Check(const geom::Ray<double>& ray, const Patch& b)
      : m_(b.degree_u),
        n_(b.degree_v),
        count_(b.count()),
        p_(lift(ray.origin)),
        d_(lift(ray.direction)) {
    for (std::size_t i = 0; i < count_; ++i) q_[i] = lift(b.net[i]);
    auto lift_long = [](const geom::Vec3<double>& x) { return V3T<long double>{x.x, x.y, x.z}; };
    pl_ = lift_long(ray.origin), dl_ = lift_long(ray.direction);
    for (std::size_t i = 0; i < count_; ++i) ql_[i] = lift_long(b.net[i]);
    // L: a Lipschitz constant of J = [q_u q_v -d] in the max (row-sum) norm over the box
    // [-1, 2]^2, for degrees m (in u) and n (in v). For s there, with
    // mu = |1 - s| + |s| <= 3, the Bernstein weights of degree k sum in magnitude to
    // (|s| + |1 - s|)^k = mu^k <= 3^k, their derivatives (k (B^{k-1}_{i-1} - B^{k-1}_i)) to
    // at most 2k mu^(k-1) <= 2k 3^(k-1) and their second derivatives
    // (k (k - 1) (B^{k-2}_{i-2} - 2 B^{k-2}_{i-1} + B^{k-2}_i), zero for k = 1) to at most
    // 4k (k - 1) mu^(k-2) <= 4k (k - 1) 3^(k-2). With the weights' derivatives summing to
    // zero, q's second derivatives are sums over (P_ij - P_00), S the largest |P_ij - P_00|,
    // per coordinate:
    //   |q_uu| <= 4m (m - 1) 3^(m-2) 3^n S,  |q_uv| <= 2m 3^(m-1) 2n 3^(n-1) S,
    //   |q_vv| <= 3^m 4n (n - 1) 3^(n-2) S.
    // A row of J(x) - J(y) is then at most (|q_uu| + 2 |q_uv| + |q_vv|) |x - y|:
    //   L = (4m (m - 1) 3^(m+n-2) + 8 m n 3^(m+n-2) + 4n (n - 1) 3^(m+n-2)) S
    //     = 4 (m (m - 1) + 2 m n + n (n - 1)) 3^(m+n-2) S = 4 ((m + n)^2 - m - n) 3^(m+n-2) S
    // (lipschitz_units): 9720 S for the bicubic (1944 + 2 * 2916 + 1944), 8 S for the
    // bilinear (q_uu = q_vv = 0, |q_uv| <= 4 S), 728 * 3^12 S for 7 x 7.
    Real spread = 0;
    for (std::size_t i = 0; i < count_; ++i) spread = std::max(spread, norm_max(q_[i] - q_[0]));
    lipschitz_ = lipschitz_units(m_, n_) * spread;
  }

  // Whether a start converged, near the square, to a point the theorem could not certify.
  bool uncertified() const { return uncertified_; }

  // Whether every root (u, v, t) with (u, v) in the closed square and t >= 0 is either one of
  // `found` or has t > t_beyond: what a miss (t_beyond infinite) or a nearest hit (t_beyond
  // its t plus its radius) needs, since a start grid can miss roots. Cells of the square,
  // halved from the whole, are cleared where f = n1 . (q - p) or g = n2 . (q - p) (n1, n2
  // perpendicular to d) has no zero, or a combination of the two has none (below); where
  // every point on the ray's line has t < 0 or t > t_beyond (t = h / |d|^2 there,
  // h = d . (q - p)); or where the cell lies within a found root's uniqueness radius in u, v
  // and t (its only root is that one). Ranges over cells: Enclosure. Near a tangent, and for
  // a ray near a planar patch's plane, f and g vanish along nearly the same curve, which no
  // cell of a feasible size separates; but with (f_u, f_v) and (g_u, g_v) nearly parallel at
  // the cell's centre, k = g_u f - f_u g (or g_v f - f_v g, the larger pair) has a gradient
  // near zero there and keeps the sign of the curves' gap. false when 2^16 cells do not
  // clear the square.
  bool only_found(const std::vector<Root>& found, const Real& t_beyond) const {
    const std::size_t m =
        abs(d_.x) >= abs(d_.y) && abs(d_.x) >= abs(d_.z) ? 0 : (abs(d_.y) >= abs(d_.z) ? 1 : 2);
    const Real d[3] = {d_.x, d_.y, d_.z};
    const std::size_t a = m == 0 ? 1 : 0, b = m == 2 ? 1 : 2;
    Real n[2][3] = {};  // d_m e_a - d_a e_m and d_m e_b - d_b e_m: d . n = 0
    n[0][a] = d[m], n[0][m] = -d[a];
    n[1][b] = d[m], n[1][m] = -d[b];
    // The coefficients of f, g and h (functions 0, 1, 2), in Real, then long double, whose
    // rounding each function's enclosure takes as its error.
    Coefficients c[3];
    for (auto& x : c) x.m = m_, x.n = n_;
    for (std::size_t k = 0; k < count_; ++k) {
      const V3 e = q_[k] - p_;
      const Real x[3] = {e.x, e.y, e.z};
      const Real f[3] = {n[0][0] * x[0] + n[0][1] * x[1] + n[0][2] * x[2],
                         n[1][0] * x[0] + n[1][1] * x[1] + n[1][2] * x[2],
                         d[0] * x[0] + d[1] * x[1] + d[2] * x[2]};
      for (int w = 0; w < 3; ++w) c[w][k] = static_cast<long double>(f[w]);
    }
    const Enclosure e[3] = {Enclosure(c[0], 0), Enclosure(c[1], 0), Enclosure(c[2], 0)};
    const long double dd = static_cast<long double>(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const auto scaled = [&](const Real& t, long double slack) {  // t |d|^2, moved by slack
      const long double x = static_cast<long double>(t) * dd;
      return x + slack * std::abs(x) * 0x1p-52L;
    };
    const bool bounded = boost::multiprecision::isfinite(t_beyond);
    const long double h_beyond = bounded ? scaled(t_beyond, 1) : 0;
    struct Cell {
      long double u, v, r;  // centre and half-width
    };
    std::vector<Cell> open{{0.5L, 0.5L, 0.5L}};
    for (int cells = 0; !open.empty(); ++cells) {
      if (cells == 1 << 16) return false;
      const Cell cell = open.back();
      open.pop_back();
      const Weights at(m_, n_, cell.u, cell.v);
      Range x[3];
      for (int w = 0; w < 3; ++w) x[w] = e[w].over(c[w], at, cell.r);
      bool clear = x[0].clear() || x[1].clear() || x[2].hi < 0 || (bounded && x[2].lo > h_beyond);
      for (const Root& r : found) {
        if (clear) break;
        const long double ru = static_cast<long double>(r.u), rv = static_cast<long double>(r.v);
        const long double alone = static_cast<long double>(r.alone) * (1 - 0x1p-50L);
        clear = std::abs(cell.u - ru) + cell.r < alone && std::abs(cell.v - rv) + cell.r < alone &&
                x[2].lo > scaled(r.t - r.alone, 1) && x[2].hi < scaled(r.t + r.alone, -1);
      }
      if (!clear) {
        const bool by_u = std::max(std::abs(x[0].du), std::abs(x[1].du)) >=
                          std::max(std::abs(x[0].dv), std::abs(x[1].dv));
        const long double l0 = by_u ? x[1].du : x[1].dv, l1 = -(by_u ? x[0].du : x[0].dv);
        const long double scale = std::max(std::abs(l0), std::abs(l1));
        if (scale > 0 && std::isfinite(scale)) {
          Coefficients k;
          k.m = m_, k.n = n_;
          for (std::size_t i = 0; i < count_; ++i)
            k[i] = l0 / scale * c[0][i] + l1 / scale * c[1][i];
          // k's coefficients against those of (l0 f + l1 g) / scale: the two roundings of each,
          // and the error f's and g's own enclosures carry.
          const long double carried =
              (std::abs(l0 / scale) * e[0].big + std::abs(l1 / scale) * e[1].big) * 0x1p-62L +
              std::abs(l0 / scale) * e[0].err + std::abs(l1 / scale) * e[1].err;
          clear = Enclosure(k, carried).over(k, at, cell.r).clear();
        }
      }
      if (clear) continue;
      const long double h = cell.r / 2;
      if (h < 0x1p-40L) return false;
      for (const long double du : {-h, h})
        for (const long double dv : {-h, h}) open.push_back({cell.u + du, cell.v + dv, h});
    }
    return true;
  }
  std::vector<Root> roots() const {
    std::vector<Root> out;
    constexpr int n = 10;
    // Starts that settle in long double first; only if none does (a ray nearly in a planar
    // patch's plane), every start in 200 bits.
    std::vector<std::array<Real, 2>> starts;
    std::vector<bool> settles;
    bool any = false;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        starts.push_back({Real(-1) / 16 + (Real(9) / 8) * (Real(i) + Real(1) / 2) / n,
                          Real(-1) / 16 + (Real(9) / 8) * (Real(j) + Real(1) / 2) / n});
        long double lu = static_cast<long double>(starts.back()[0]);
        long double lv = static_cast<long double>(starts.back()[1]), lt = 0;
        settles.push_back(rough(lu, lv, lt));
        any = any || settles.back();
      }
    for (std::size_t k = 0; k < starts.size(); ++k) {
      if (any && !settles[k]) continue;
      const Real u = starts[k][0], v = starts[k][1];
      {
        // Settled in long double well within a certified root's uniqueness radius: that root.
        long double lu = static_cast<long double>(u), lv = static_cast<long double>(v), lt = 0;
        bool known = false;
        if (rough(lu, lv, lt))
          for (const auto& o : out)
            known =
                known || (abs(o.u - Real(lu)) < o.alone / 4 && abs(o.v - Real(lv)) < o.alone / 4 &&
                          abs(o.t - Real(lt)) < o.alone / 4);
        if (known) continue;
        Root r;
        if (!newton(u, v, r)) continue;
        bool seen = false;
        for (const auto& o : out)
          if (abs(o.u - r.u) <= o.radius + r.radius && abs(o.v - r.v) <= o.radius + r.radius &&
              abs(o.t - r.t) <= o.radius + r.radius)
            seen = true;
        if (!seen) out.push_back(r);
      }
    }
    return out;
  }

 private:
  mutable bool uncertified_ = false;
  int m_, n_;          // the degrees in u and v
  std::size_t count_;  // (m + 1)(n + 1) points, row by row at (n + 1) i + j
  V3 p_, d_;
  std::array<V3, max_count> q_;
  V3T<long double> pl_, dl_;
  std::array<V3T<long double>, max_count> ql_;
  Real lipschitz_;

  // F = q - p - t d and J = [q_u q_v -d] at (u, v, t), in N (long double for the first
  // iterations, Real for the last).
  template <class N>
  void eval(const N& u, const N& v, const N& t, N F[3], N J[3][3]) const {
    N wu[max_degree + 1], dwu[max_degree + 1], wv[max_degree + 1], dwv[max_degree + 1];
    weights(m_, u, wu, dwu);
    weights(n_, v, wv, dwv);
    V3T<N> q{0, 0, 0}, qu{0, 0, 0}, qv{0, 0, 0};
    const auto& points = points_in<N>();
    const V3T<N>&p_ = point_in<N>(0), &d_ = point_in<N>(1);
    for (int i = 0; i <= m_; ++i)
      for (int j = 0; j <= n_; ++j) {
        const V3T<N>& c = points[std::size_t(i) * std::size_t(n_ + 1) + std::size_t(j)];
        const N a = wu[i] * wv[j], b = dwu[i] * wv[j], e = wu[i] * dwv[j];
        q = {q.x + a * c.x, q.y + a * c.y, q.z + a * c.z};
        qu = {qu.x + b * c.x, qu.y + b * c.y, qu.z + b * c.z};
        qv = {qv.x + e * c.x, qv.y + e * c.y, qv.z + e * c.z};
      }
    F[0] = q.x - p_.x - t * d_.x, F[1] = q.y - p_.y - t * d_.y, F[2] = q.z - p_.z - t * d_.z;
    const N* cols[3][3] = {{&qu.x, &qv.x, &d_.x}, {&qu.y, &qv.y, &d_.y}, {&qu.z, &qv.z, &d_.z}};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) J[r][c] = c == 2 ? -*cols[r][c] : *cols[r][c];
  }
  template <class N>
  const std::array<V3T<N>, max_count>& points_in() const {
    if constexpr (std::is_same_v<N, Real>) {
      return q_;
    } else {
      return ql_;
    }
  }
  template <class N>
  const V3T<N>& point_in(int which) const {
    if constexpr (std::is_same_v<N, Real>) {
      return which == 0 ? p_ : d_;
    } else {
      return which == 0 ? pl_ : dl_;
    }
  }
  // The inverse of J (false if singular).
  template <class N>
  static bool invert(const N J[3][3], N I[3][3]) {
    const N det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                  J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                  J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    if (det == 0) return false;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
        I[r][c] = (J[r1][c1] * J[r2][c2] - J[r1][c2] * J[r2][c1]) / det;
      }
    return true;
  }
  // Newton's iterations in long double from (u, v), t from the projection of q there on
  // the ray: where they settle (steps below 2^-28, at most 64), the point, else false.
  bool rough(long double& u, long double& v, long double& t) const {
    long double F[3], J[3][3], I[3][3];
    t = 0;
    eval(u, v, t, F, J);
    const long double dd = dl_.x * dl_.x + dl_.y * dl_.y + dl_.z * dl_.z;
    t = (F[0] * dl_.x + F[1] * dl_.y + F[2] * dl_.z) / dd;
    for (int k = 0; k < 64; ++k) {
      eval(u, v, t, F, J);
      if (!invert(J, I)) return false;
      long double step[3];
      for (int r = 0; r < 3; ++r) step[r] = I[r][0] * F[0] + I[r][1] * F[1] + I[r][2] * F[2];
      u -= step[0], v -= step[1], t -= step[2];
      if (!(std::abs(u) < 8 && std::abs(v) < 8) || !std::isfinite(t)) return false;
      const long double size = std::max(1.0L, std::abs(t));
      // Settled to about 2^-28 (a far origin leaves long double no more), the rest is the
      // 200-bit iterations'.
      if (std::max({std::abs(step[0]), std::abs(step[1]), std::abs(step[2]) / size}) < 0x1p-28L)
        return true;
    }
    return false;
  }
  bool newton(Real u0, Real v0, Root& out) const {
    // Settled in long double, then 24 steps in 200 bits; not settled there (an
    // ill-conditioned root, a ray nearly in a planar patch's plane: long double's rounding
    // times the condition exceeds 2^-28), 60 steps in 200 bits from the start itself.
    long double lu = static_cast<long double>(u0), lv = static_cast<long double>(v0), lt = 0;
    const bool settled = rough(lu, lv, lt);
    Real F[3], J[3][3], I[3][3];
    Real u = u0, v = v0, t = 0;
    if (settled) {
      u = lu, v = lv, t = lt;
    } else {
      eval(u, v, t, F, J);  // F = q - p at t = 0: t from its projection on d
      const Real dd = d_.x * d_.x + d_.y * d_.y + d_.z * d_.z;
      t = (F[0] * d_.x + F[1] * d_.y + F[2] * d_.z) / dd;
    }
    for (int k = 0; k < (settled ? 24 : 60); ++k) {
      eval(u, v, t, F, J);
      if (!invert(J, I)) return false;
      Real step[3];
      for (int r = 0; r < 3; ++r) step[r] = I[r][0] * F[0] + I[r][1] * F[1] + I[r][2] * F[2];
      u -= step[0], v -= step[1], t -= step[2];
      if (abs(u) > 8 || abs(v) > 8) return false;
      const Real size = std::max({Real(1), abs(t)});
      if (std::max({abs(step[0]), abs(step[1]), abs(step[2]) / size}) < Real("1e-50")) {
        // Kantorovich at the converged point.
        eval(u, v, t, F, J);
        if (!invert(J, I)) return false;
        Real beta = 0, eta = 0;
        for (int r = 0; r < 3; ++r) {
          beta = std::max(beta, abs(I[r][0]) + abs(I[r][1]) + abs(I[r][2]));
          eta = std::max(eta, abs(I[r][0] * F[0] + I[r][1] * F[1] + I[r][2] * F[2]));
        }
        if (!(beta * lipschitz_ * eta <= Real(1) / 2)) {
          // Converged in 200 bits but not proved (a near-singular root): undecidable here.
          uncertified_ = uncertified_ || (abs(u - Real(1) / 2) <= 1 && abs(v - Real(1) / 2) <= 1);
          return false;
        }
        out = {u, v, t, 2 * eta, 1 / (beta * lipschitz_)};
        return true;
      }
    }
    return false;
  }
};

}  // namespace

BezierVerdict judge_bezier(const geom::Ray<double>& ray, const geom::BezierPatch<double>& patch,
                           const Request& request) {
  auto finite = [](const geom::Vec3<double>& x) {
    return std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z);
  };
  if (!Patch::valid_degree(patch.degree_u) || !Patch::valid_degree(patch.degree_v))
    throw std::invalid_argument("bezier mp oracle: degree outside 1..max_degree");
  bool ok = finite(ray.origin) && finite(ray.direction);
  for (const auto& x : patch.used()) ok = ok && finite(x);
  if (!ok) throw std::invalid_argument("bezier mp oracle: non-finite input");
  BezierVerdict v = fresh<BezierVerdict>();
  v.u = v.v = std::numeric_limits<double>::quiet_NaN();
  v.decided_by = v.rounded_by = Stage::rational;
  auto undecided = [&] {
    v.decision = Decision::boundary;
    v.decided = false;
    return v;
  };
  if (ray.direction.x == 0 && ray.direction.y == 0 && ray.direction.z == 0) {
    v.decision = Decision::boundary;
    v.boundary = BoundaryKind::degenerate;
    return v;
  }
  const Check check(ray, patch);
  const auto roots = check.roots();
  v.roots = int(roots.size());
  if (check.uncertified()) return undecided();
  const Root* nearest = nullptr;
  for (const auto& r : roots) {
    const bool near_edge = abs(r.u) <= r.radius || abs(1 - r.u) <= r.radius ||
                           abs(r.v) <= r.radius || abs(1 - r.v) <= r.radius;
    const bool inside = r.u > 0 && r.u < 1 && r.v > 0 && r.v < 1;
    if (near_edge || abs(r.t) <= r.radius) return undecided();
    if (!inside || r.t < 0) continue;
    if (nearest && abs(nearest->t - r.t) <= nearest->radius + r.radius) return undecided();
    if (!nearest || r.t < nearest->t) nearest = &r;
  }
  // What the start grid found must be all there is (only_found): else the check cannot tell.
  if (!nearest) {
    if (!check.only_found(roots, std::numeric_limits<Real>::infinity())) return undecided();
    v.decision = Decision::miss;
    return v;
  }
  if (!check.only_found(roots, nearest->t + nearest->radius)) return undecided();
  v.decision = Decision::hit;
  v.u = static_cast<double>(nearest->u);
  v.v = static_cast<double>(nearest->v);
  const Real lo = nearest->t - nearest->radius, hi = nearest->t + nearest->radius;
  if (request.t_double) {
    if (static_cast<double>(lo) != static_cast<double>(hi)) return undecided();
    v.t_double = static_cast<double>(lo);
  }
  if (request.t_float) {
    if (static_cast<float>(lo) != static_cast<float>(hi)) return undecided();
    v.t_float = static_cast<float>(lo);
  }
  return v;
}

}  // namespace rayrobust::oracle::mp
