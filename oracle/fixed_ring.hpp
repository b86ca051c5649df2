// The fixed-point ring: exact integers on one binary scale per case, for oracles whose
// quantities are homogeneous polynomials in the case's coordinates.
//
// Every finite double is m 2^e with an integer m; with E the least such exponent over a
// case's inputs, each input is an integer multiple of 2^E, and a homogeneous polynomial of
// degree k in them (a volume, a numerator of t, a squared length) is an integer times
// 2^(k E). Sums and products of those integers are exact and need no alignment of
// exponents, which is where a floating multiprecision type (CGAL::Mpzf) spends most of
// its time; they run on GMP's mpn layer over a fixed buffer of limbs, with no heap. A
// case fits when its inputs span at most `max_span` bits (from the least significant bit
// of the smallest to the leading bit of the largest); the others go to the next stage.
#pragma once

#include <CGAL/Interval_nt.h>
#include <gmpxx.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>

#include "oracle/ziv.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::oracle::fixed {

// The buffer: inputs of at most 2 limbs, degree-3 values of at most 6, a degree-4 value
// (a squared normal) of at most 8, and a rounding test's shifted product of at most 10.
inline constexpr int limbs = 12;
inline constexpr int max_span = 120;
static_assert(GMP_NUMB_BITS == 64 && sizeof(mp_limb_t) == 8, "the limb loops assume 64-bit limbs");

// A signed integer: |size| limbs in use, least significant first; the sign of size is
// the sign of the value (0 for zero).
struct Int {
  int size = 0;
  mp_limb_t d[limbs];
  Int() = default;
  // Copies move only the limbs in use.
  Int(const Int& o) : size(o.size) { std::copy_n(o.d, o.length(), d); }
  Int& operator=(const Int& o) {
    size = o.size;
    std::copy_n(o.d, o.length(), d);
    return *this;
  }
  int sign() const { return (size > 0) - (size < 0); }
  int length() const { return size < 0 ? -size : size; }
};

namespace detail {
// The double limb for the inline carries (a GCC/Clang extension: __extension__ keeps
// -Wpedantic quiet about it).
__extension__ using Wide = unsigned __int128;
inline void trim(Int& x, int n, bool negative) {
  while (n > 0 && x.d[n - 1] == 0) --n;
  x.size = negative ? -n : n;
}
// |a| + |b| into r, with the given sign. The limb loops are inline: the operands have a
// few limbs, where a call into GMP's mpn layer costs more than the arithmetic.
inline void add_magnitudes(const Int& a, const Int& b, Int& r, bool negative) {
  const bool a_longer = a.length() >= b.length();
  const Int& l = a_longer ? a : b;
  const Int& s = a_longer ? b : a;
  const int nl = l.length(), ns = s.length();
  if (nl + 1 > limbs) std::abort();  // as in operator*: the degrees bound the sizes
  unsigned char carry = 0;
  int i = 0;
  for (; i < ns; ++i) {
    const Wide sum = Wide(l.d[i]) + s.d[i] + carry;
    r.d[i] = mp_limb_t(sum);
    carry = (unsigned char)(sum >> 64);
  }
  for (; i < nl; ++i) {
    const mp_limb_t x = l.d[i] + carry;
    carry = carry && x == 0;
    r.d[i] = x;
  }
  r.d[nl] = carry;
  trim(r, nl + 1, negative);
}
inline int compare_magnitudes(const Int& a, const Int& b) {
  const int na = a.length(), nb = b.length();
  if (na != nb) return na < nb ? -1 : 1;
  for (int i = na - 1; i >= 0; --i)
    if (a.d[i] != b.d[i]) return a.d[i] < b.d[i] ? -1 : 1;
  return 0;
}
// |a| - |b| (|a| >= |b|) into r, with the given sign.
inline void subtract_magnitudes(const Int& a, const Int& b, Int& r, bool negative) {
  const int na = a.length(), nb = b.length();
  unsigned char borrow = 0;
  int i = 0;
  for (; i < nb; ++i) {
    const mp_limb_t x = a.d[i], y = b.d[i];
    const mp_limb_t d = x - y - borrow;
    borrow = (x < y) || (x == y && borrow);
    r.d[i] = d;
  }
  for (; i < na; ++i) {
    const mp_limb_t x = a.d[i];
    r.d[i] = x - borrow;
    borrow = borrow && x == 0;
  }
  trim(r, na, negative);
}
}  // namespace detail

inline Int operator-(Int x) {
  x.size = -x.size;
  return x;
}
namespace detail {
// a + s b for s = +1 or -1.
inline Int add_signed(const Int& a, const Int& b, int s) {
  Int r;
  const int sa = a.sign(), sb = b.sign() * s;
  if (sb == 0) return a;
  if (sa == 0) {
    r = b;
    r.size *= s;
    return r;
  }
  if (sa == sb) {
    add_magnitudes(a, b, r, sa < 0);
  } else {
    const int c = compare_magnitudes(a, b);
    if (c == 0) return r;
    if (c > 0)
      subtract_magnitudes(a, b, r, sa < 0);
    else
      subtract_magnitudes(b, a, r, sb < 0);
  }
  return r;
}
}  // namespace detail
inline Int operator+(const Int& a, const Int& b) { return detail::add_signed(a, b, 1); }
inline Int operator-(const Int& a, const Int& b) { return detail::add_signed(a, b, -1); }
// Schoolbook, inline (a few limbs each: a call into GMP costs more). The callers' degrees
// bound the sizes (the buffer comment above); a product past the buffer is a bug, and
// stops the program rather than write past it.
inline Int operator*(const Int& a, const Int& b) {
  Int r;
  const int na = a.length(), nb = b.length();
  if (na == 0 || nb == 0) return r;
  if (na + nb > limbs) std::abort();
  std::fill_n(r.d, nb, mp_limb_t{0});
  for (int i = 0; i < na; ++i) {
    mp_limb_t carry = 0;
    for (int j = 0; j < nb; ++j) {
      const detail::Wide t = detail::Wide(a.d[i]) * b.d[j] + r.d[i + j] + carry;
      r.d[i + j] = mp_limb_t(t);
      carry = mp_limb_t(t >> 64);
    }
    r.d[i + nb] = carry;
  }
  detail::trim(r, na + nb, (a.size < 0) != (b.size < 0));
  return r;
}
inline bool operator<(const Int& a, const Int& b) { return (a - b).sign() < 0; }

// --- Fixed-width integers, for computing the quantities -------------------------------
// Exact<B>: an integer of magnitude below 2^B, in two's complement over the fewest 64-bit
// limbs that hold B bits and a sign. The bound is part of the type and grows by the rules
// of exact arithmetic (a sum gains a bit, a product adds the bounds), so no operation can
// overflow and none needs a branch, a length or a trim: the loops have constant trip
// counts the compiler unrolls. Int (above) stays the type the roundings read, since their
// shifts and remainders vary in size; `to_int` converts once per quantity.
template <int B>
struct Exact {
  static_assert(B > 0);
  static constexpr int bits = B;
  static constexpr int n = B / 64 + 1;  // B magnitude bits and a sign bit
  mp_limb_t d[n];
  bool negative() const { return static_cast<std::int64_t>(d[n - 1]) < 0; }
};

// The limb loops have constant trip counts; unrolled, they become straight code (rolled,
// GCC -O2 keeps them as loops, several times slower for products of a few limbs).
#define RR_UNROLL _Pragma("GCC unroll 16")

namespace detail {
// Limb i of x sign-extended past its width.
template <int B>
mp_limb_t limb(const Exact<B>& x, int i) {
  return i < Exact<B>::n ? x.d[i] : (x.negative() ? ~mp_limb_t{0} : mp_limb_t{0});
}
// |x| into m[0..n) (|x| < 2^B fits n limbs unsigned), branch-free; returns x < 0.
template <int B>
bool magnitude(const Exact<B>& x, mp_limb_t* m) {
  const bool neg = x.negative();
  const mp_limb_t mask = neg ? ~mp_limb_t{0} : mp_limb_t{0};
  mp_limb_t carry = neg;
  RR_UNROLL for (int i = 0; i < Exact<B>::n; ++i) {
    const Wide s = Wide(x.d[i] ^ mask) + carry;
    m[i] = mp_limb_t(s);
    carry = mp_limb_t(s >> 64);
  }
  return neg;
}
// p[at..nr) -= (x & mask) (x's limbs from its first), modulo 2^(64 nr).
template <int at, int nr, std::size_t nx>
void subtract_at(mp_limb_t* p, const mp_limb_t (&x)[nx], mp_limb_t mask) {
  mp_limb_t borrow = 0;
  RR_UNROLL for (int i = at; i < nr; ++i) {
    const mp_limb_t y = i - at < int(nx) ? x[i - at] & mask : 0;
    const Wide s = Wide(p[i]) - y - borrow;
    p[i] = mp_limb_t(s);
    borrow = mp_limb_t(s >> 64) & 1;
  }
}
}  // namespace detail

template <int A, int B>
Exact<std::max(A, B) + 1> operator+(const Exact<A>& a, const Exact<B>& b) {
  Exact<std::max(A, B) + 1> r;
  mp_limb_t carry = 0;
  RR_UNROLL for (int i = 0; i < r.n; ++i) {
    const detail::Wide s = detail::Wide(detail::limb(a, i)) + detail::limb(b, i) + carry;
    r.d[i] = mp_limb_t(s);
    carry = mp_limb_t(s >> 64);
  }
  return r;
}
template <int A, int B>
Exact<std::max(A, B) + 1> operator-(const Exact<A>& a, const Exact<B>& b) {
  Exact<std::max(A, B) + 1> r;
  mp_limb_t borrow = 0;
  RR_UNROLL for (int i = 0; i < r.n; ++i) {
    const detail::Wide s = detail::Wide(detail::limb(a, i)) - detail::limb(b, i) - borrow;
    r.d[i] = mp_limb_t(s);
    borrow = mp_limb_t(s >> 64) & 1;  // the high half is all ones after a wrap
  }
  return r;
}
template <int B>
Exact<B> operator-(const Exact<B>& x) {
  Exact<B> r;
  mp_limb_t carry = 1;
  RR_UNROLL for (int i = 0; i < x.n; ++i) {
    const detail::Wide s = detail::Wide(~x.d[i]) + carry;
    r.d[i] = mp_limb_t(s);
    carry = mp_limb_t(s >> 64);
  }
  return r;
}
// Schoolbook on the limbs as unsigned, then the signs: with a's limbs read as the
// unsigned U_a, a = U_a - 2^(64 n_a) [a < 0], so modulo 2^(64 n_r) (n_r <= n_a + n_b)
// a b = U_a U_b - 2^(64 n_a) U_b [a < 0] - 2^(64 n_b) U_a [b < 0].
template <int A, int B>
Exact<A + B> operator*(const Exact<A>& a, const Exact<B>& b) {
  constexpr int na = Exact<A>::n, nb = Exact<B>::n, nr = Exact<A + B>::n;
  static_assert(nr <= na + nb);
  mp_limb_t p[na + nb] = {};
  RR_UNROLL for (int i = 0; i < na; ++i) {
    mp_limb_t carry = 0;
    RR_UNROLL for (int j = 0; j < nb; ++j) {
      const detail::Wide t = detail::Wide(a.d[i]) * b.d[j] + p[i + j] + carry;
      p[i + j] = mp_limb_t(t);
      carry = mp_limb_t(t >> 64);
    }
    p[i + nb] = carry;
  }
  const mp_limb_t mask_a = a.negative() ? ~mp_limb_t{0} : 0,
                  mask_b = b.negative() ? ~mp_limb_t{0} : 0;
  detail::subtract_at<na, nr>(p, b.d, mask_a);
  detail::subtract_at<nb, nr>(p, a.d, mask_b);
  Exact<A + B> r;
  RR_UNROLL for (int i = 0; i < nr; ++i) r.d[i] = p[i];
  return r;
}
template <int A, int B>
bool operator<(const Exact<A>& a, const Exact<B>& b) {
  return (a - b).negative();
}

// The same integer as an Int (sign and magnitude, trimmed).
template <int B>
Int to_int(const Exact<B>& x) {
  static_assert(Exact<B>::n <= limbs, "the value would not fit the rounding's buffer");
  Int r;
  const bool neg = detail::magnitude(x, r.d);
  detail::trim(r, Exact<B>::n, neg);
  return r;
}

// Vectors of them, with each product's own bound (called by their qualified names:
// geom's operators would keep the operands' type).
template <int A, int B>
Exact<A + B + 2> dot(const geom::Vec3<Exact<A>>& a, const geom::Vec3<Exact<B>>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <int A, int B>
geom::Vec3<Exact<A + B + 1>> cross(const geom::Vec3<Exact<A>>& a, const geom::Vec3<Exact<B>>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <int A, int B>
geom::Vec3<Exact<std::max(A, B) + 1>> difference(const geom::Vec3<Exact<A>>& a,
                                                 const geom::Vec3<Exact<B>>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <int A, int B>
geom::Vec3<Exact<std::max(A, B) + 1>> sum(const geom::Vec3<Exact<A>>& a,
                                          const geom::Vec3<Exact<B>>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}

#undef RR_UNROLL

// A finite double as m 2^e: |m| < 2^53 an integer, read from the bits (no libm).
struct Parts {
  std::uint64_t magnitude;  // |m|
  int e;
  bool negative;
};
inline Parts parts(double x) {
  const auto b = std::bit_cast<std::uint64_t>(x);
  const int biased = int((b >> 52) & 0x7ff);
  std::uint64_t m = b & ((std::uint64_t{1} << 52) - 1);
  if (biased) m |= std::uint64_t{1} << 52;
  return {m, biased ? biased - 1075 : -1074, (b >> 63) != 0};
}
// 2^k for k in the normal exponents [-1022, 1023], from the bits.
inline double pow2(int k) { return std::bit_cast<double>(std::uint64_t(k + 1023) << 52); }
// y 2^k, exact where the result is a normal double (the callers check the range).
inline double scaled(double y, int k) {
  // In two factors, each normal, so that |k| up to about 2000 stays exact.
  const int h = k / 2;
  return y * pow2(h) * pow2(k - h);
}

// The case's scale: the least exponent E and whether every input fits in max_span bits.
class Scale {
 public:
  // Takes each input coordinate (finite).
  void add(double x) {
    if (x == 0) return;
    const Parts p = parts(x);
    top_ = std::max(top_, p.e + int(std::bit_width(p.magnitude)));   // |x| < 2^top
    least_ = std::min(least_, p.e + std::countr_zero(p.magnitude));  // x's last set bit
  }
  bool fits() const { return top_ == std::numeric_limits<int>::min() || top_ - least_ <= max_span; }
  int exponent() const { return least_ == std::numeric_limits<int>::max() ? 0 : least_; }

  // x / 2^E as an exact integer, below 2^max_span in magnitude (fits() must hold).
  Exact<max_span> lift(double x) const {
    Exact<max_span> r{};
    if (x == 0) return r;
    const Parts p = parts(x);
    std::uint64_t m = p.magnitude;
    int shift = p.e - exponent();
    if (shift < 0) {
      m >>= -shift;
      shift = 0;
    }
    // m < 2^53 and m 2^shift < 2^max_span: shift < 120, so the limbs are 0 and 1.
    if (shift >= 64) {
      r.d[1] = m << (shift - 64);
    } else {
      r.d[0] = m << shift;
      r.d[1] = shift ? m >> (64 - shift) : 0;
    }
    if (p.negative) r = -r;
    return r;
  }
  geom::Vec3<Exact<max_span>> lift(const geom::Vec3<double>& v) const {
    return {lift(v.x), lift(v.y), lift(v.z)};
  }

 private:
  int top_ = std::numeric_limits<int>::min();
  int least_ = std::numeric_limits<int>::max();
};

// The value x 2^e enclosed in an interval one ulp wide (exact where it is a double), or
// nullopt where it is outside the normal doubles (the caller goes on to the next stage).
inline std::optional<CGAL::Interval_nt<false>> enclosure(const Int& x, int e) {
  using I = CGAL::Interval_nt<false>;
  const int n = x.length();
  if (n == 0) return I(0.0);
  // The leading 64 bits t, and whether any bit below them is set.
  const mp_limb_t hi = x.d[n - 1];
  const int lz = std::countl_zero(hi);
  mp_limb_t t = hi << lz;
  bool sticky = false;
  if (n >= 2) {
    if (lz) t |= x.d[n - 2] >> (64 - lz);
    sticky = (x.d[n - 2] << lz) != 0;
    for (int i = 0; i < n - 2 && !sticky; ++i) sticky = x.d[i] != 0;
  }
  // t is m 2^11 + r with r < 2^11: [m 2^11, (m + 1) 2^11] holds t (+ the lower bits).
  const mp_limb_t low = t & 0x7ff;
  const double lo = static_cast<double>(t - low);  // exact: 53 significant bits
  const double up = (low || sticky) ? lo + 2048.0 : lo;
  const int scale = e + (n - 1) * 64 - lz;  // the weight of t's last bit
  // 2^63 <= lo <= up <= 2^64: both stay normal and finite after scaling (exactly) when
  if (scale + 63 < -1022 || scale + 64 > 1023) return std::nullopt;
  const double a = scaled(lo, scale), b = scaled(up, scale);  // exact
  return x.size > 0 ? I(a, b) : I(-b, -a);
}

namespace detail {
// r = a 2^s for s >= 0 (false when it would not fit).
inline bool shifted(const Int& a, int s, Int& r) {
  const int n = a.length(), whole = s / 64, part = s % 64;
  if (n == 0) {
    r.size = 0;
    return true;
  }
  if (n + whole + 1 > limbs) return false;
  std::fill_n(r.d, whole, mp_limb_t{0});
  const mp_limb_t out = part ? mpn_lshift(r.d + whole, a.d, n, unsigned(part))
                             : (std::copy_n(a.d, n, r.d + whole), mp_limb_t{0});
  r.d[whole + n] = out;
  trim(r, whole + n + 1, a.size < 0);
  return true;
}
inline bool times_limb(const Int& a, mp_limb_t m, Int& r) {
  const int n = a.length();
  if (n == 0 || m == 0) {
    r.size = 0;
    return true;
  }
  if (n + 1 > limbs) return false;
  r.d[n] = mpn_mul_1(r.d, a.d, n, m);
  trim(r, n + 1, a.size < 0);
  return true;
}
}  // namespace detail

// The leading 64 bits of |x| and the weight of their last bit: |x| = (t + r) 2^w with
// 0 <= r < 1.
struct Leading {
  std::uint64_t t;
  int w;
};
inline Leading leading(const Int& x) {
  const int n = x.length();
  const mp_limb_t hi = x.d[n - 1];
  const int lz = std::countl_zero(hi);
  mp_limb_t t = hi << lz;
  if (n >= 2 && lz) t |= x.d[n - 2] >> (64 - lz);
  return {t, (n - 1) * 64 - lz};
}

namespace detail {
// |a| compared with |b| 2^s (s >= 0); nullopt when the shift would not fit.
inline std::optional<int> compare_shifted(const Int& a, const Int& b, int s) {
  Int r;
  if (!shifted(b, s, r)) return std::nullopt;
  return compare_magnitudes(a, r);
}
}  // namespace detail

// 2^k as a long double, exact for k in [-2044, 2046] (two normal double factors).
inline long double pow2l(int k) {
  const int h = k / 2;
  return static_cast<long double>(pow2(h)) * static_cast<long double>(pow2(k - h));
}
// x as a long double from its leading 64 bits (exact in a 64-bit significand): a relative
// error below 2^-63, toward zero.
inline long double approx(const Int& x) {
  if (x.sign() == 0) return 0.0L;
  const Leading l = leading(x);
  const long double v = static_cast<long double>(l.t) * pow2l(l.w);
  return x.sign() < 0 ? -v : v;
}

// What an Int can tell, exactly, for a decision procedure run on the ring (filter.hpp
// answers the same for intervals): its sign, and floor(log2 |num / den|) of two Ints on
// one scale (num, den != 0), from their bit lengths and one shifted comparison; nullopt
// where the shift would not fit.
inline std::optional<int> sign_of(const Int& x) { return x.sign(); }
inline std::optional<int> bucket_of(const Int& num, const Int& den) {
  const Leading ln = leading(num), ld = leading(den);
  // |num| in [2^(bn - 1), 2^bn) and |den| likewise: log2 |num / den| is in (b - 1, b + 1).
  const int b = (ln.w + 64 - std::countl_zero(ln.t)) - (ld.w + 64 - std::countl_zero(ld.t));
  const std::optional<int> c =
      b >= 0 ? detail::compare_shifted(num, den, b) : detail::compare_shifted(den, num, -b);
  if (!c) return std::nullopt;
  const bool below = b >= 0 ? *c < 0 : *c > 0;  // |num| < |den| 2^b
  return below ? b - 1 : b;
}
// num / den for display (two Ints on one scale, den != 0).
inline double approx(const Int& num, const Int& den) {
  return static_cast<double>(approx(num) / approx(den));
}

// The quick half of Ziv's test: c = RN(q) to T when q, an estimate of the exact value
// within 2^tol_exponent |q|, is farther than that from both rounding midpoints beside c;
// nullopt when it is not (or c is not a normal T well inside the range).
template <class T>
std::optional<T> settled(long double q, int tol_exponent) {
  static_assert(std::numeric_limits<long double>::digits >= 64,
                "the quick test needs 64-bit long double significands");
  constexpr int digits = std::numeric_limits<T>::digits;
  constexpr T big = std::numeric_limits<T>::max() / 4;
  const T c = static_cast<T>(q);
  if (!std::isnormal(c) || std::abs(c) > big || !std::isnormal(c / 4)) return std::nullopt;
  // The gaps above and below |c| (the one toward zero halves at a power of two).
  const Parts pc = parts(static_cast<double>(c));
  const int f = pc.e + int(std::bit_width(pc.magnitude)) - digits;  // ulp(c) = 2^f
  const long double half_gap = pow2l(f - 1);
  const bool power = (pc.magnitude & (pc.magnitude - 1)) == 0;
  const long double half_gap_in = power ? half_gap / 2 : half_gap;
  const long double lc = c, up = c > 0 ? lc + half_gap : lc + half_gap_in,
                    down = c > 0 ? lc - half_gap_in : lc - half_gap;  // exact
  const long double tol = std::abs(q) * pow2l(tol_exponent);
  if (q - down > tol && up - q > tol) return c;
  return std::nullopt;
}

// x / y (y != 0, both on the same scale) correctly rounded to T, to nearest with ties
// to even, after Ziv.
// 1. From the leading 64 bits of each, in long double (64-bit significands on x86-64):
//    q = tx / ty 2^(wx - wy) has a relative error below 2^-61 (each leading part is
//    within 2^-63 of its integer, the division rounds once), so where q is farther than
//    2^-60 |q| from both rounding midpoints beside c = RN(q), c is the answer (settled).
//    About one quotient in a hundred is that close.
// 2. Else exactly: the remainder R = x - c y, whose sign says on which side of c the
//    quotient lies and whose size against half the gap to the neighbour there
//    (|y| ulp / 2) says whether c is the answer, the neighbour is nearer, or it is a tie.
// nullopt where the answer is not a normal T well inside the range, or a product would
// not fit: the caller goes on to the rationals.
template <class T>
std::optional<T> rounded_quotient(const Int& x, const Int& y) {
  if (x.sign() == 0) return T(0);  // an exact zero is +0
  constexpr int digits = std::numeric_limits<T>::digits;
  constexpr T big = std::numeric_limits<T>::max() / 4;
  const Leading lx = leading(x), ly = leading(y);
  const int k = lx.w - ly.w;  // q = (tx / ty) 2^k, tx / ty in (1/2, 2)
  if (k < -1000 || k > 1000) return std::nullopt;
  const bool negative = (x.sign() < 0) != (y.sign() < 0);
  const long double q0 = static_cast<long double>(lx.t) / static_cast<long double>(ly.t);
  const long double q = (negative ? -q0 : q0) * pow2l(k);
  if (const std::optional<T> quick = settled<T>(q, -60)) return quick;
  T c = static_cast<T>(q);
  for (int step = 0; step < 4; ++step) {
    if (!std::isnormal(c) || std::abs(c) > big || !std::isnormal(c / 4)) return std::nullopt;
    // c = C 2^f with an integer C of `digits` bits; the gap above |c| is 2^f.
    const Parts pc = parts(static_cast<double>(c));
    const int shift = int(std::bit_width(pc.magnitude)) - digits;  // C = |m| >> shift
    const std::uint64_t big_c = pc.magnitude >> shift;
    const int f = pc.e + shift;
    Int cy;
    if (!detail::times_limb(y, mp_limb_t(big_c), cy)) return std::nullopt;
    if (pc.negative) cy.size = -cy.size;
    // R_s = (x - c y) 2^max(-f, 0), compared with the half gap |y| 2^(max(f, 0) - 1).
    Int r;
    if (f >= 0) {
      Int shifted_cy;
      if (!detail::shifted(cy, f, shifted_cy)) return std::nullopt;
      r = x - shifted_cy;
    } else {
      Int shifted_x;
      if (!detail::shifted(x, -f, shifted_x)) return std::nullopt;
      r = shifted_x - cy;
    }
    const int side = r.sign() * y.sign();  // sign(x / y - c)
    if (side == 0) return c;
    const T next = std::nextafter(
        c, side > 0 ? std::numeric_limits<T>::infinity() : -std::numeric_limits<T>::infinity());
    // Toward zero from a power of two the gap is half as wide.
    const bool power = (big_c & (big_c - 1)) == 0;
    const bool narrow = power && (side > 0) != (c > 0);
    Int r2;  // 2 |R_s|, or 4 |R_s| where the gap is narrow
    if (!detail::shifted(r, narrow ? 2 : 1, r2)) return std::nullopt;
    const auto cmp = detail::compare_shifted(r2, y, std::max(f, 0));
    if (!cmp) return std::nullopt;
    if (*cmp < 0) return c;
    if (*cmp == 0) return ziv::even(c) ? c : next;
    c = next;
  }
  return std::nullopt;
}

// (p + sigma sqrt(d)) / den correctly rounded to T (d >= 0, den != 0, and p2_minus_d =
// p^2 - d exact, on consistent scales: a quadratic's root), after Ziv.
// 1. In long double from the leading 64 bits of each, the cancelling form as
//    p2_minus_d / (den (p - sigma sqrt(d))): every operation adds no cancellation, so the
//    estimate is within about 8 roundings of 2^-63, below the 2^-58 |q| the quick test
//    allows (settled).
// 2. Else exactly (ziv::round): against a midpoint m = S 2^g of the target format,
//    sign(v - m) = sign(den) sign(W + sigma sqrt(D')), with W = p 2^-g - S den and
//    D' = d 2^-2g for g < 0 (W = p - S den 2^g and D' = d else), whose sign is W's or
//    sigma's, or W^2 - D''s where they differ.
// nullopt where the answer is not a normal T well inside the range, or a product would
// not fit the buffer: the caller goes on to the next stage.
template <class T>
std::optional<T> rounded_surd(const Int& p, int sigma, const Int& d, const Int& den,
                              const Int& p2_minus_d) {
  const int sp = p.sign();
  if (d.sign() == 0 && sp == 0) return T(0);
  if (sp == -sigma && p2_minus_d.sign() == 0) return T(0);  // p = -sigma sqrt(d)
  const long double lp = approx(p), root = std::sqrt(approx(d)), lden = approx(den);
  const long double q = (sp == 0 || sp == sigma)
                            ? (lp + sigma * root) / lden
                            : approx(p2_minus_d) / (lden * (lp - sigma * root));
  if (!std::isfinite(q)) return std::nullopt;
  if (const std::optional<T> quick = settled<T>(q, -58)) return quick;
  // A sum may carry into one more limb: both operands must leave room for it.
  const auto room = [](const Int& x, const Int& y) {
    return std::max(x.length(), y.length()) + 1 <= limbs;
  };
  const auto side = [&](T a, T b) -> std::optional<int> {
    // (a + b) / 2 = S 2^g exactly: a and b are adjacent normals of one sign, so their
    // exponents differ by at most one and S has at most 55 bits.
    const Parts pa = parts(static_cast<double>(a)), pb = parts(static_cast<double>(b));
    const int low = std::min(pa.e, pb.e);
    const std::uint64_t big_s = (pa.magnitude << (pa.e - low)) + (pb.magnitude << (pb.e - low));
    const int g = low - 1;
    Int s_den;  // S den, with the midpoint's sign
    if (!detail::times_limb(den, mp_limb_t(big_s), s_den)) return std::nullopt;
    if (pa.negative) s_den.size = -s_den.size;
    Int w, d_scaled;
    if (g >= 0) {
      Int shifted_s_den;
      if (!detail::shifted(s_den, g, shifted_s_den) || !room(p, shifted_s_den)) return std::nullopt;
      w = p - shifted_s_den;
      d_scaled = d;
    } else {
      Int shifted_p;
      if (!detail::shifted(p, -g, shifted_p) || !detail::shifted(d, -2 * g, d_scaled) ||
          !room(shifted_p, s_den))
        return std::nullopt;
      w = shifted_p - s_den;
    }
    const int sw = w.sign();
    int surd;  // sign(W + sigma sqrt(D'))
    if (d_scaled.sign() == 0) {
      surd = sw;
    } else if (sw == 0 || sw == sigma) {
      surd = sigma;
    } else {
      if (2 * w.length() + 1 > limbs || !room(d_scaled, d_scaled)) return std::nullopt;
      const int c = (w * w - d_scaled).sign();
      surd = c > 0 ? sw : (c < 0 ? sigma : 0);
    }
    return den.sign() * surd;
  };
  return ziv::round<T>(static_cast<T>(q), side);
}

// x / y exactly, for what the ring cannot round.
inline mpq_class rational_quotient(const Int& x, const Int& y) {
  const auto z = [](const Int& a) {
    mpz_t v;
    mpz_roinit_n(v, a.d, a.size);  // a read-only view (the size's sign is the value's)
    return mpz_class(v);
  };
  mpq_class q(z(x), z(y));
  q.canonicalize();
  return q;
}

}  // namespace rayrobust::oracle::fixed
