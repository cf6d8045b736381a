// The FMA-port square root and reciprocal (granular/simd/exact_roots.hpp) against the hardware's
// correctly rounded vsqrtpd and vdivpd, bit for bit. Random inputs almost never fall near a rounding
// midpoint, where a wrong decision would show; so most inputs here are built, in exact integer
// arithmetic, to have their root within 2^-20 ulp or less of a midpoint between two doubles, and the
// estimates are also perturbed anywhere within the 2^-14 their instructions are specified to
// (another CPU's vrsqrt14pd / vrcp14pd may return other bits than this one's).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <random>
#include <vector>

#include "granular/simd/exact_roots.hpp"

#if defined(FL_MULTI_TARGET)
using namespace fl::granular;

namespace {

bool avx512_here() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("x86-64-v4");
}
std::uint64_t bits(double d) { std::uint64_t b; std::memcpy(&b, &d, 8); return b; }
double next_up(double y) { return std::nextafter(y, INFINITY); }


using u128 = unsigned __int128;

// Inputs whose root lies within a tiny fraction of an ulp of a rounding midpoint (rounding x to a
// double would lose that: x must be built exactly).
// sqrt: with y in [1/2, 1) (ulp 2^-53) a midpoint is m = M 2^-54, M odd; x = X 2^-54 (or 2^-53 in
// the upper binade), X a 53-bit integer, is next to m^2 when M^2 = X 2^54 + t (2^55) for a small t:
// M is a square root of t modulo 2^54 (t = 1 mod 8), found bit by bit (Hensel). Then
// sqrt(x) = m sqrt(1 - t/M^2) is |t| / (2 M^2) of m from it: ~2^-90 m for |t| < 2^18.
std::vector<double> sqrt_midpoint_cases(int count, std::mt19937_64& g) {
  std::vector<double> out;
  for (long t = -(1L << 17) + 1; static_cast<int>(out.size()) < count; t += 8) {  // t = 1 mod 8, either sign
    for (int bits : {54, 55}) {
      const u128 mod = u128(1) << bits;
      const u128 tr = t >= 0 ? u128(t) : mod - u128(-t);
      u128 r = 1;  // r^2 = t mod 8
      for (int i = 3; i < bits; ++i)
        if (((r * r - tr) & ((u128(1) << (i + 1)) - 1)) != 0) r += u128(1) << (i - 1);
      for (u128 M : {r, mod - r, (r + mod / 2) % mod, (mod / 2 + mod - r) % mod}) {
        const u128 M2 = M * M;  // M < 2^55
        if ((M & 1) == 0 || M2 < tr) continue;
        const u128 X = (M2 - u128(t >= 0 ? t : 0) + u128(t < 0 ? -t : 0)) >> bits;
        if (X < (u128(1) << 52) || X >= (u128(1) << 53)) continue;
        out.push_back(std::ldexp(static_cast<double>(static_cast<std::uint64_t>(X)), -(bits == 54 ? 54 : 53) - 2 * static_cast<int>(g() % 20)));
      }
    }
  }
  out.resize(count);
  return out;
}
// 1/d: with q in (1, 2) (ulp 2^-52) a midpoint is m = M 2^-53, M odd; d = D 2^-53 is next to 1/m when
// D M = 2^106 + t for a small t. Write M = 2^53 + a, D = 2^53 - b with b = a - c: then
// t = 2^53 c - a (a - c), small for a near the root of a^2 - c a - 2^53 c; 1/d is |t| 2^-106 m from
// m, ~2^-20 of an ulp for |t| < 2^32.
std::vector<double> reciprocal_midpoint_cases(int count, std::mt19937_64& g) {
  std::vector<double> out;
  for (long c = 1; static_cast<int>(out.size()) < count; ++c) {
    const double a0 = 0.5 * (c + std::sqrt(double(c) * c + 4.0 * std::ldexp(double(c), 53)));
    for (long a = static_cast<long>(a0) - 3; a <= static_cast<long>(a0) + 3; ++a) {
      if ((a & 1) == 0) continue;  // M odd
      const long b = a - c;
      const std::uint64_t D = (std::uint64_t(1) << 53) - static_cast<std::uint64_t>(b);
      out.push_back(std::ldexp(static_cast<double>(D), -53 + static_cast<int>(g() % 9) - 4));
    }
  }
  out.resize(count);
  return out;
}
std::vector<double> random_inputs(int count, double lo, double hi, std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(lo, hi);
  std::vector<double> v(count);
  for (double& x : v) x = U(g);
  return v;
}
// The hard cases, random ones in the force loop's range, the powers of two 2^e0 .. 2^e1 (the ulp
// changes below them) with their neighbours, and the extra values: a whole number of vectors
std::vector<double> test_inputs(std::vector<double> v, const std::vector<double>& random, int e0, int e1,
                                std::initializer_list<double> extra) {
  v.insert(v.end(), random.begin(), random.end());
  for (int e = e0; e <= e1; ++e) {
    const double p = std::ldexp(1.0, e);
    v.insert(v.end(), {p, std::nextafter(p, 0.0), next_up(p)});
  }
  v.insert(v.end(), extra);
  v.resize(v.size() / 8 * 8);
  return v;
}

// Lanes where the FMA-port sqrt(x) (Sqrt) or 1/x differs from the hardware's; the estimate is the
// instruction's own (spread = 0) or the exact value times (1 + eps), |eps| <= 2^-spread; faithful:
// the value before the rounding decision
struct Mismatch { long lanes = 0; double first = 0; };
template <bool Sqrt>
FL_TARGET_AVX512 Mismatch compare(const std::vector<double>& x, int spread, std::mt19937_64& g, bool faithful = false) {
  std::uniform_real_distribution<double> E(-1.0, 1.0);
  Mismatch m;
  for (std::size_t k = 0; k + 8 <= x.size(); k += 8) {
    const __m512d v = _mm512_loadu_pd(&x[k]);
    __m512d est = Sqrt ? _mm512_rsqrt14_pd(v) : _mm512_rcp14_pd(v);
    if (spread) {
      alignas(64) double e[8];
      for (int l = 0; l < 8; ++l) e[l] = (Sqrt ? 1 / std::sqrt(x[k + l]) : 1 / x[k + l]) * (1 + std::ldexp(E(g), -spread));
      est = _mm512_load_pd(e);
    }
    alignas(64) double a[8], b[8];
    if constexpr (Sqrt) {
      _mm512_store_pd(a, (faithful ? exact::faithful_sqrt(v, est) : exact::sqrt(v, est)).v);
      _mm512_store_pd(b, _mm512_sqrt_pd(v));
    } else {
      _mm512_store_pd(a, (faithful ? exact::faithful_reciprocal(v, est) : exact::reciprocal(v, est)).v);
      _mm512_store_pd(b, _mm512_div_pd(_mm512_set1_pd(1.0), v));
    }
    for (int l = 0; l < 8; ++l)
      if (bits(a[l]) != bits(b[l]) && m.lanes++ == 0) m.first = x[k + l];
  }
  return m;
}

// No lane differs from the hardware's, with this CPU's estimate and with perturbed ones
template <bool Sqrt>
void check_hardware_bits(const std::vector<double>& inputs, const char* estimate, std::mt19937_64& g) {
  for (int spread : {0, 14}) {
    const Mismatch m = compare<Sqrt>(inputs, spread, g);
    INFO((spread ? "perturbed estimates" : estimate) << ": first mismatch at " << m.first);
    CHECK(m.lanes == 0);
  }
}

}  // namespace

TEST_CASE("the square root on the FMA ports has the bits of the hardware's correctly rounded one, next to the rounding midpoints and for any estimate within its 2^-14") {
  if (!avx512_here()) { WARN("no AVX-512 on this CPU: not run"); return; }
  std::mt19937_64 g(20261221);
  // the force loop takes square roots of d^2, h and sqrt(h), all in [0, 1)
  const std::vector<double> x = test_inputs(sqrt_midpoint_cases(200000, g), random_inputs(100000, 0.0, 1.0, g), -60, 2,
                                            {0.0, 0.25, 1.0, 1.0 - std::ldexp(1.0, -53), std::ldexp(1.0, -53)});
  check_hardware_bits<true>(x, "this CPU's vrsqrt14pd", g);
}

TEST_CASE("the reciprocal on the FMA ports has the bits of the hardware's correctly rounded division, next to the rounding midpoints and for any estimate within its 2^-14") {
  if (!avx512_here()) { WARN("no AVX-512 on this CPU: not run"); return; }
  std::mt19937_64 g(1221);
  // the force loop takes the reciprocal of the contact distance d in (1/2, 1)
  const std::vector<double> d = test_inputs(reciprocal_midpoint_cases(200000, g), random_inputs(100000, 0.5, 1.0, g), -12, 2,
                                            {1.0 - std::ldexp(1.0, -53)});
  check_hardware_bits<false>(d, "this CPU's vrcp14pd", g);
}

TEST_CASE("the midpoint inputs catch a root that is within an ulp but not correctly rounded, which random inputs mostly miss") {
  // What the two tests above can detect: the refined values before the rounding decision are within
  // an ulp (faithful); next to a midpoint such a value is wrong whenever its error points across the
  // midpoint, at random rarely. (The reciprocal with estimates perturbed within their 2^-14: this
  // CPU's vrcp14pd is so much better than specified that two Newton steps nearly always round right.)
  if (!avx512_here()) { WARN("no AVX-512 on this CPU: not run"); return; }
  std::mt19937_64 g(7);
  const std::vector<double> hard_x = sqrt_midpoint_cases(100000, g), hard_d = reciprocal_midpoint_cases(100000, g);
  const std::vector<double> easy = random_inputs(100000, 0.5, 1.0, g);
  const long sx = compare<true>(hard_x, 0, g, true).lanes, sr = compare<true>(easy, 0, g, true).lanes;
  const long rx = compare<false>(hard_d, 14, g, true).lanes, rr = compare<false>(easy, 14, g, true).lanes;
  INFO("faithful sqrt: " << sx << " of 100000 wrong next to midpoints, " << sr << " at random; reciprocal: " << rx << ", " << rr);
  CHECK(sx > 10000);
  CHECK(rx > 10000);
  CHECK(sx > 5 * sr);
  CHECK(rx > 5 * rr);
}

#else
TEST_CASE("the square root and reciprocal on the FMA ports (AVX-512 builds with GCC only)") {
  WARN("exact_roots.hpp is not compiled in this build");
}
#endif
