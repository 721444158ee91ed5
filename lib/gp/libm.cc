// The transcendental functions every simulation and random draw goes
// through, written with + - * / and sqrt only, so that they give the same
// bits on every machine.
//
// glibc picks an implementation of sin, cos, atan2, log ... per CPU (FMA,
// AVX2, plain SSE2 builds), and those differ in the last bit for some
// arguments; a chaotic simulation turns one bit into a different fitness.
// Defined here with C linkage, these replace the C library's for the whole
// program, including the calls the physics engine makes (atan2 for joint
// angles, sincos, asin, acos), because a program's own definitions come
// first when shared libraries' symbols are bound.  They are accurate to a
// few units in the last place (tests/unit/test_gp_libm.cc: at most 6 for
// atan2, 8 for asin and acos, 3 for log, 4e-16 absolute for sin and cos),
// not correctly rounded: what matters is that they are the same everywhere.
//
// No <cmath> here: its declarations of these very functions would clash.
//
// sin2 and cos2 (namespace gp, at the end) are sin and cos of two arguments
// at once, for two-lane native code, and atan2_2 two atan2s, for the joint
// angles: the same operations as the scalar functions on each lane, packed
// (SSE2, which every x86-64 has; plain C++ on each lane elsewhere), so each
// lane has the scalar function's bits.  atan2_8_avx is atan2_8 in AVX's
// four-lane registers, for CPUs that have it (have_avx()): the same
// operations, so the same bits.

#include "gp/libm.hpp"

#if defined(__x86_64__)
#include <emmintrin.h>
#include <immintrin.h>
#endif

namespace {

constexpr double kPi = 0x1.921fb54442d18p+1;
constexpr double kPiOver2 = 0x1.921fb54442d18p+0;
constexpr double kPiOver4 = 0x1.921fb54442d18p-1;
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
// pi/2 in three parts, the first two with 33 significant bits, so k * part
// is exact for the k of any argument below 2^19.
constexpr double kPiOver2_1 = 0x1.921fb54400000p+0;
constexpr double kPiOver2_2 = 0x1.0b4611a600000p-34;
constexpr double kPiOver2_3 = 0x1.3198a2e037073p-69;
constexpr double kTwoPi = 0x1.921fb54442d18p+2;
// ln 2 in two parts, the first with 32 significant bits (e * part exact).
constexpr double kLn2Hi = 0x1.62e42fee00000p-1;
constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;

inline bool is_nan(double x) { return x != x; }
inline bool is_inf(double x) { return x - x != 0 && !is_nan(x); }
inline double abs_of(double x) { return __builtin_fabs(x); }
inline double nan_value() { return __builtin_nan(""); }

// 1/1, 1/3, 1/5 ... 1/23, rounded once by the compiler.
constexpr double kOdd[] = {1.0 / 1,  1.0 / 3,  1.0 / 5,  1.0 / 7,  1.0 / 9,  1.0 / 11,
                           1.0 / 13, 1.0 / 15, 1.0 / 17, 1.0 / 19, 1.0 / 21, 1.0 / 23};

// atan(k/8) for k = 0 .. 8, each as a double and the rest.
constexpr double kAtanHi[] = {0,
                              0x1.fd5ba9aac2f6ep-4,
                              0x1.f5b75f92c80ddp-3,
                              0x1.6f61941e4def1p-2,
                              0x1.dac670561bb4fp-2,
                              0x1.1e00babdefeb4p-1,
                              0x1.4978fa3269ee1p-1,
                              0x1.700a7c5784634p-1,
                              0x1.921fb54442d18p-1};
constexpr double kAtanLo[] = {0,
                              -0x1.cd37686760c17p-59,
                              0x1.8ab6e3cf7afbdp-57,
                              -0x1.c63aae6f6e918p-56,
                              0x1.a2b7f222f65e2p-56,
                              -0x1.928df287a668fp-58,
                              0x1.2419a87f2a458p-56,
                              -0x1.8c34d25aadef6p-56,
                              0x1.1a62633145c07p-55};
constexpr double kPiOver2Lo = 0x1.1a62633145c07p-54;

// atan of t for |t| <= 1/16: its Taylor series to t^15.
double atan_series(double t) {
	double t2 = t * t;
	double p = kOdd[7];
	for (int k = 6; k >= 0; k--) p = kOdd[k] - t2 * p;
	return t * p;
}

// atan of x in [0, 1], from the nearest k/8:
// atan x = atan(k/8) + atan((x - k/8) / (1 + x k/8)).
double atan_unit(double x) {
	int k = int(x * 8 + 0.5);
	if (k == 0) return atan_series(x);
	double c = k * 0.125;
	return kAtanHi[k] + (kAtanLo[k] + atan_series((x - c) / (1 + x * c)));
}

// atan of the ratio small/big of two magnitudes, or pi/2 less that of
// big/small when the first is the larger: one division either way.
double atan_ratio(double num, double den) {
	if (num <= den) return atan_unit(num / den);
	return (kPiOver2 - atan_unit(den / num)) + kPiOver2Lo;
}

// atan of x >= 0 (x / 1 is x, so this is the ratio x : 1).
double atan_nonneg(double x) { return is_inf(x) ? kPiOver2 : atan_ratio(x, 1); }

// sin and cos of r for |r| <= pi/4 (a little more after rounding).
// Their coefficients, shared with the two-lane sin2 and cos2.
constexpr double kSinC[] = {-0x1.5555555555555p-3, 0x1.1111111111111p-7, -0x1.a01a01a01a01ap-13,
                            0x1.71de3a556c734p-19, -0x1.ae64567f544e4p-26, 0x1.6124613a86d09p-33,
                            -0x1.ae7f3e733b81fp-41, 0x1.952c77030ad4ap-49, -0x1.2f49b46814157p-57};
constexpr double kCosC[] = {0x1.5555555555555p-5, -0x1.6c16c16c16c17p-10, 0x1.a01a01a01a01ap-16,
                            -0x1.27e4fb7789f5cp-22, 0x1.1eed8eff8d898p-29, -0x1.93974a8c07c9dp-37,
                            0x1.ae7f3e733b81fp-45, -0x1.6827863b97d97p-53, 0x1.e542ba4020225p-62};

double sin_poly(double r) {
	const double* c = kSinC;
	double r2 = r * r, p = c[8];
	for (int k = 7; k >= 0; k--) p = c[k] + r2 * p;
	return r + r * r2 * p;
}

double cos_poly(double r) {
	const double* c = kCosC;
	double r2 = r * r, p = c[8];
	for (int k = 7; k >= 0; k--) p = c[k] + r2 * p;
	return 1 - 0.5 * r2 + r2 * r2 * p;
}

// Reduces x to r in [-pi/4, pi/4] (a little more after rounding) and
// returns the quadrant n: x = r + n pi/2.
long long reduce(double x, double* r) {
	// Far out, reduce modulo a double 2 pi first: exact (fmod is), if not
	// the true remainder, and the same everywhere.
	if (abs_of(x) >= 0x1p19) x = __builtin_fmod(x, kTwoPi);
	// The nearest multiple of pi/2, rounded half away from zero (an integer
	// conversion, not a library call).
	double q = x * kTwoOverPi;
	long long n = (long long)(q + (q < 0 ? -0.5 : 0.5));
	double k = double(n);
	*r = ((x - k * kPiOver2_1) - k * kPiOver2_2) - k * kPiOver2_3;
	return n;
}

// sin x and cos x from the quadrant n and sin r or cos r: sin runs
// sin r, cos r, -sin r, -cos r over the quadrants, cos runs cos r, -sin r,
// -cos r, sin r.
double sin_in(long long n, double sin_r, double cos_r) {
	double v = n & 1 ? cos_r : sin_r;
	return n & 2 ? -v : v;
}
double cos_in(long long n, double sin_r, double cos_r) {
	double v = n & 1 ? sin_r : cos_r;
	return (n + 1) & 2 ? -v : v;
}

}  // namespace

extern "C" {

double atan(double x) {
	if (is_nan(x)) return x;
	double a = atan_nonneg(abs_of(x));
	return x < 0 ? -a : (x == 0 ? x : a);
}

double atan2(double y, double x) {
	if (is_nan(x) || is_nan(y)) return x + y;
	double a;
	if (y == 0) {
		a = __builtin_signbit(x) ? kPi : 0;
	} else if (x == 0) {
		a = kPiOver2;
	} else if (is_inf(x)) {
		if (is_inf(y)) a = x > 0 ? kPiOver4 : 3 * kPiOver4;
		else a = x > 0 ? 0 : kPi;
	} else if (is_inf(y)) {
		a = kPiOver2;
	} else {
		a = atan_ratio(abs_of(y), abs_of(x));
		if (x < 0) a = kPi - a;
	}
	return __builtin_copysign(a, y);
}

double asin(double x) {
	if (is_nan(x) || abs_of(x) > 1) return nan_value();
	return atan2(x, __builtin_sqrt((1 - x) * (1 + x)));
}

double acos(double x) {
	if (is_nan(x) || abs_of(x) > 1) return nan_value();
	return atan2(__builtin_sqrt((1 - x) * (1 + x)), x);
}

// Each evaluates only the polynomial its quadrant needs.
double sin(double x) {
	if (is_nan(x) || is_inf(x)) return nan_value();
	if (x == 0) return x;  // keeps the sign of zero
	double r;
	long long n = reduce(x, &r);
	return n & 1 ? sin_in(n, 0, cos_poly(r)) : sin_in(n, sin_poly(r), 0);
}

double cos(double x) {
	if (is_nan(x) || is_inf(x)) return nan_value();
	double r;
	long long n = reduce(x, &r);
	return n & 1 ? cos_in(n, sin_poly(r), 0) : cos_in(n, 0, cos_poly(r));
}

void sincos(double x, double* s, double* c) {
	if (is_nan(x) || is_inf(x)) {
		*s = *c = nan_value();
		return;
	}
	double r;
	long long n = reduce(x, &r);
	double sin_r = sin_poly(r), cos_r = cos_poly(r);
	*s = x == 0 ? x : sin_in(n, sin_r, cos_r);
	*c = cos_in(n, sin_r, cos_r);
}

double log(double x) {
	if (is_nan(x) || x < 0) return nan_value();
	if (x == 0) return -__builtin_inf();
	if (is_inf(x)) return x;
	int e;
	double m = __builtin_frexp(x, &e);  // x = m 2^e, m in [0.5, 1)
	if (m < 0x1.6a09e667f3bcdp-1) m *= 2, e--;  // m in [sqrt(1/2), sqrt(2))
	// log m = 2 atanh s, s = (m - 1) / (m + 1), |s| <= 0.172: its series to s^23.
	double s = (m - 1) / (m + 1), s2 = s * s;
	double p = kOdd[11];
	for (int k = 10; k >= 0; k--) p = kOdd[k] + s2 * p;
	return e * kLn2Hi + (e * kLn2Lo + 2 * s * p);
}

}  // extern "C"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace gp {

#if defined(__SSE2__)
namespace {

// Two lanes at a time with SSE2's packed arithmetic, each lane the scalar
// atan2's operations on the way through atan_ratio and atan_unit: the same
// bits (packed +, -, *, / and the conversions round each lane as the scalar
// instructions do).  A step's joint angles are several independent atan2s,
// each a chain of long-latency divisions and a polynomial; two chains in one
// register cost about one, and N registers' chains, each stage written for
// all of them one after another, overlap.  False (nothing stored) when a
// lane has a NaN, zero or infinite operand (rare: the scalar function's
// special cases) or a ratio below the smallest double, which the caller
// sends through atan2 itself.
template <int N>
inline bool atan2_lanes(const Pair* ys, const Pair* xs, Pair* out) {
	const __m128d sign = _mm_set1_pd(-0.0), zero = _mm_setzero_pd();
	__m128d vy[N], ay[N], ax[N], direct[N], t[N], c[N], d[N], s[N];
	int k0[N], k1[N];
	// atan_ratio(|y|, |x|): num <= den divides num by den, else den by
	// num; min and max give those operands (equal magnitudes are the
	// same bits either way).  The ratio is also the one test of the
	// special cases, for all lanes at once: t > 0 (t <= 1 when finite)
	// unless an operand is zero or infinite (t 0, or inf / inf NaN) or
	// NaN (min and max, operands in opposite orders, hand on a NaN: the
	// one of min(a, b) is b's, of max(b, a) a's).  A t of 0 from ordinary
	// operands (a ratio below the smallest double) goes through atan2 too.
	__m128d ordinary = _mm_castsi128_pd(_mm_set1_epi32(-1));
#pragma GCC unroll 4
	for (int r = 0; r < N; r++) {
		vy[r] = __m128d(ys[r]), ay[r] = _mm_andnot_pd(sign, vy[r]), ax[r] = _mm_andnot_pd(sign, __m128d(xs[r]));
		direct[r] = _mm_cmple_pd(ay[r], ax[r]);
		t[r] = _mm_div_pd(_mm_min_pd(ay[r], ax[r]), _mm_max_pd(ax[r], ay[r]));
		ordinary = _mm_and_pd(ordinary, _mm_cmplt_pd(zero, t[r]));
	}
	if (__builtin_expect(_mm_movemask_pd(ordinary) != 3, 0)) return false;
	// atan_unit(t) from the nearest k/8, k = int(t * 8 + 0.5) (a
	// truncation, as the conversion to int).  For k == 0 the general
	// formula gives the series' own bits: t - 0 is t, t / (1 + t 0) is t,
	// and 0 + (0 + s) is s for the s >= 0 of t >= 0.
#pragma GCC unroll 4
	for (int r = 0; r < N; r++) {
		const __m128i k = _mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(t[r], _mm_set1_pd(8)), _mm_set1_pd(0.5)));
		c[r] = _mm_mul_pd(_mm_cvtepi32_pd(k), _mm_set1_pd(0.125));
		k0[r] = _mm_cvtsi128_si32(k), k1[r] = _mm_cvtsi128_si32(_mm_shuffle_epi32(k, 1));
	}
#pragma GCC unroll 4
	for (int r = 0; r < N; r++) d[r] = _mm_div_pd(_mm_sub_pd(t[r], c[r]), _mm_add_pd(_mm_set1_pd(1), _mm_mul_pd(t[r], c[r])));
	// atan_series(d), unrolled.
	__m128d d2[N], p[N];
#pragma GCC unroll 4
	for (int r = 0; r < N; r++) d2[r] = _mm_mul_pd(d[r], d[r]), p[r] = _mm_set1_pd(kOdd[7]);
#pragma GCC unroll 7
	for (int j = 6; j >= 0; j--)
#pragma GCC unroll 4
		for (int r = 0; r < N; r++) p[r] = _mm_sub_pd(_mm_set1_pd(kOdd[j]), _mm_mul_pd(d2[r], p[r]));
#pragma GCC unroll 4
	for (int r = 0; r < N; r++) {
		s[r] = _mm_mul_pd(d[r], p[r]);
		const __m128d u =
		    _mm_add_pd(_mm_set_pd(kAtanHi[k1[r]], kAtanHi[k0[r]]), _mm_add_pd(_mm_set_pd(kAtanLo[k1[r]], kAtanLo[k0[r]]), s[r]));
		// The other ratio's lanes: (pi/2 - u) + its rest.
		const __m128d v = _mm_add_pd(_mm_sub_pd(_mm_set1_pd(kPiOver2), u), _mm_set1_pd(kPiOver2Lo));
		__m128d a = _mm_or_pd(_mm_and_pd(direct[r], u), _mm_andnot_pd(direct[r], v));
		// pi - a where x < 0, then y's sign.
		const __m128d left = _mm_cmplt_pd(__m128d(xs[r]), zero);
		a = _mm_or_pd(_mm_and_pd(left, _mm_sub_pd(_mm_set1_pd(kPi), a)), _mm_andnot_pd(left, a));
		out[r] = Pair(_mm_or_pd(_mm_andnot_pd(sign, a), _mm_and_pd(sign, vy[r])));
	}
	return true;
}

}  // namespace
#endif

#if defined(__x86_64__)
namespace {

// atan2_lanes in AVX's four-lane registers: the same operations on each
// lane (the 256-bit +, -, *, /, sqrt, min, max and conversions round each
// lane as the 128-bit ones do), half the instructions.  A compare's
// predicate is the SSE2 one's: cmple is LE_OS, cmplt LT_OS (false for a NaN).
template <int N>
__attribute__((target("avx"), always_inline)) inline bool atan2_quads(const Quad* ys, const Quad* xs, Quad* out) {
	const __m256d sign = _mm256_set1_pd(-0.0), zero = _mm256_setzero_pd();
	__m256d vy[N], direct[N], t[N], c[N], d[N], s[N];
	alignas(16) int k[N][4];
	__m256d ordinary = _mm256_cmp_pd(zero, zero, _CMP_EQ_OQ);  // all ones
#pragma GCC unroll 2
	for (int r = 0; r < N; r++) {
		vy[r] = __m256d(ys[r]);
		const __m256d ay = _mm256_andnot_pd(sign, vy[r]), ax = _mm256_andnot_pd(sign, __m256d(xs[r]));
		direct[r] = _mm256_cmp_pd(ay, ax, _CMP_LE_OS);
		t[r] = _mm256_div_pd(_mm256_min_pd(ay, ax), _mm256_max_pd(ax, ay));
		ordinary = _mm256_and_pd(ordinary, _mm256_cmp_pd(zero, t[r], _CMP_LT_OS));
	}
	if (__builtin_expect(_mm256_movemask_pd(ordinary) != 15, 0)) return false;
#pragma GCC unroll 2
	for (int r = 0; r < N; r++) {
		const __m128i kr = _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(t[r], _mm256_set1_pd(8)), _mm256_set1_pd(0.5)));
		c[r] = _mm256_mul_pd(_mm256_cvtepi32_pd(kr), _mm256_set1_pd(0.125));
		_mm_store_si128(reinterpret_cast<__m128i*>(k[r]), kr);
	}
#pragma GCC unroll 2
	for (int r = 0; r < N; r++)
		d[r] = _mm256_div_pd(_mm256_sub_pd(t[r], c[r]), _mm256_add_pd(_mm256_set1_pd(1), _mm256_mul_pd(t[r], c[r])));
	__m256d d2[N], p[N];
#pragma GCC unroll 2
	for (int r = 0; r < N; r++) d2[r] = _mm256_mul_pd(d[r], d[r]), p[r] = _mm256_set1_pd(kOdd[7]);
#pragma GCC unroll 7
	for (int j = 6; j >= 0; j--)
#pragma GCC unroll 2
		for (int r = 0; r < N; r++) p[r] = _mm256_sub_pd(_mm256_set1_pd(kOdd[j]), _mm256_mul_pd(d2[r], p[r]));
#pragma GCC unroll 2
	for (int r = 0; r < N; r++) {
		s[r] = _mm256_mul_pd(d[r], p[r]);
		const int* kr = k[r];
		const __m256d hi = _mm256_set_pd(kAtanHi[kr[3]], kAtanHi[kr[2]], kAtanHi[kr[1]], kAtanHi[kr[0]]);
		const __m256d lo = _mm256_set_pd(kAtanLo[kr[3]], kAtanLo[kr[2]], kAtanLo[kr[1]], kAtanLo[kr[0]]);
		const __m256d u = _mm256_add_pd(hi, _mm256_add_pd(lo, s[r]));
		const __m256d v = _mm256_add_pd(_mm256_sub_pd(_mm256_set1_pd(kPiOver2), u), _mm256_set1_pd(kPiOver2Lo));
		__m256d a = _mm256_or_pd(_mm256_and_pd(direct[r], u), _mm256_andnot_pd(direct[r], v));
		const __m256d left = _mm256_cmp_pd(__m256d(xs[r]), zero, _CMP_LT_OS);
		a = _mm256_or_pd(_mm256_and_pd(left, _mm256_sub_pd(_mm256_set1_pd(kPi), a)), _mm256_andnot_pd(left, a));
		out[r] = Quad(_mm256_or_pd(_mm256_andnot_pd(sign, a), _mm256_and_pd(sign, vy[r])));
	}
	return true;
}

}  // namespace
#endif

// Each lane through atan2 itself, not a copy inlined here: for two NaNs
// its x + y gives the first operand's, and an inlined copy may add them
// the other way.
static Pair atan2_each(Pair ys, Pair xs) {
	double (*volatile scalar)(double, double) = atan2;
	return Pair{scalar(ys[0], xs[0]), scalar(ys[1], xs[1])};
}

Pair atan2_2(Pair ys, Pair xs) {
#if defined(__SSE2__)
	Pair a;
	if (__builtin_expect(atan2_lanes<1>(&ys, &xs, &a), 1)) return a;
#endif
	return atan2_each(ys, xs);
}

void atan2_4(const Pair* ys, const Pair* xs, Pair* out) {
#if defined(__SSE2__)
	if (__builtin_expect(atan2_lanes<2>(ys, xs, out), 1)) return;
#endif
	for (int r = 0; r < 2; r++) out[r] = atan2_each(ys[r], xs[r]);
}

void atan2_8(const Pair* ys, const Pair* xs, Pair* out) {
#if defined(__SSE2__)
	if (__builtin_expect(atan2_lanes<4>(ys, xs, out), 1)) return;
#endif
	for (int r = 0; r < 4; r++) out[r] = atan2_each(ys[r], xs[r]);
}

#if defined(__x86_64__)
__attribute__((target("avx"))) void atan2_8_avx(const Quad* ys, const Quad* xs, Quad* out) {
	if (__builtin_expect(atan2_quads<2>(ys, xs, out), 1)) return;
	double (*volatile scalar)(double, double) = atan2;
	for (int r = 0; r < 2; r++)
		for (int l = 0; l < 4; l++) out[r][l] = scalar(ys[r][l], xs[r][l]);
}

bool have_avx() {
	// The CPU's and the system's (it saves the wide registers): libgcc's
	// check looks at both.
	static const bool avx = __builtin_cpu_supports("avx");
	return avx;
}
#else
bool have_avx() { return false; }
#endif

// Pairs through atan2_2, an odd last one through atan2.
void atan2_batch(const double* y, const double* x, double* out, size_t n) {
	double (*volatile scalar)(double, double) = atan2;
	size_t i = 0;
	for (; i + 2 <= n; i += 2) {
		const Pair a = atan2_2(Pair{y[i], y[i + 1]}, Pair{x[i], x[i + 1]});
		out[i] = a[0], out[i + 1] = a[1];
	}
	if (i < n) out[i] = scalar(y[i], x[i]);
}

#if defined(__x86_64__)
namespace {

inline __m128d both(double v) { return _mm_set1_pd(v); }
// m ? a : b, lane by lane (m all ones or all zeros in each lane).
inline __m128d select(__m128d m, __m128d a, __m128d b) { return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)); }

// The coefficients of sin_poly and cos_poly for two lanes, by which lanes
// take cos_poly's (bit l of m set: lane l): one Horner chain serves both
// lanes whichever polynomial each needs.
struct alignas(16) PolyTable {
	double c[4][9][2];
};
constexpr PolyTable poly_table() {
	PolyTable t{};
	for (int m = 0; m < 4; m++)
		for (int k = 0; k < 9; k++)
			for (int l = 0; l < 2; l++) t.c[m][k][l] = (m >> l & 1) ? kCosC[k] : kSinC[k];
	return t;
}
constexpr PolyTable kPolyTable = poly_table();

// sin_poly or cos_poly of each lane, cos_poly's where cos_lanes is set,
// with the same operations in the same order: the chain p, then each
// lane's end.
inline __m128d poly2(__m128d cos_lanes, __m128d r) {
	const double(*c)[2] = kPolyTable.c[_mm_movemask_pd(cos_lanes)];
	const __m128d r2 = _mm_mul_pd(r, r);
	__m128d p = _mm_load_pd(c[8]);
#pragma GCC unroll 8
	for (int k = 7; k >= 0; k--) p = _mm_add_pd(_mm_load_pd(c[k]), _mm_mul_pd(r2, p));
	const __m128d sin_end = _mm_add_pd(r, _mm_mul_pd(_mm_mul_pd(r, r2), p));
	const __m128d cos_end =
	    _mm_add_pd(_mm_sub_pd(both(1), _mm_mul_pd(both(0.5), r2)), _mm_mul_pd(_mm_mul_pd(r2, r2), p));
	return select(cos_lanes, cos_end, sin_end);
}

// reduce of each lane, for |x| < 2^19 (no fmod): r, and the quadrants n as
// 32-bit integers in dwords 0 and 2 (n fits: |n| < 2^19).  reduce makes n
// by truncating q + 0.5 (q - 0.5 below zero), q = x 2/pi; here q + 1.5 2^52
// rounds q to an integer (ties to even), n in the low bits of the sum, and
// taking 1.5 2^52 away again gives it as a double: two additions where the
// conversions there and back took twice as long, on the path every sin
// waits for.  The two roundings part only where q is within a rounding of
// halfway (|q - n| is exact, as q and n are close): a tie, or q + 0.5
// rounded up to the next integer (q = 0.5 - 2^-54); there, rare, reduce's
// own rounding.
inline __m128i reduce2(__m128d x, __m128d* r) {
	const __m128d q = _mm_mul_pd(x, both(kTwoOverPi));
	const __m128d shift = both(0x1.8p52);
	const __m128d sum = _mm_add_pd(q, shift);
	__m128d k = _mm_sub_pd(sum, shift);
	__m128i n = _mm_castpd_si128(sum);
	const __m128d off = _mm_andnot_pd(both(-0.0), _mm_sub_pd(q, k));
	if (__builtin_expect(_mm_movemask_pd(_mm_cmpge_pd(off, both(0x1.fffffffffffffp-2))), 0)) {
		// q < 0 ? -0.5 : 0.5: 0.5 with the sign bit set where q < 0.
		const __m128d half = _mm_or_pd(both(0.5), _mm_and_pd(_mm_cmplt_pd(q, _mm_setzero_pd()), both(-0.0)));
		const __m128i t = _mm_cvttpd_epi32(_mm_add_pd(q, half));  // truncates, as the conversion to long long
		k = _mm_cvtepi32_pd(t);
		n = _mm_shuffle_epi32(t, _MM_SHUFFLE(1, 1, 0, 0));
	}
	*r = _mm_sub_pd(_mm_sub_pd(_mm_sub_pd(x, _mm_mul_pd(k, both(kPiOver2_1))), _mm_mul_pd(k, both(kPiOver2_2))),
	                _mm_mul_pd(k, both(kPiOver2_3)));
	return n;
}

// Each lane all ones where bit b (1 or 2) of its quadrant n is set.
inline __m128d bit_of(__m128i n, int b) {
	const __m128i lanes = _mm_shuffle_epi32(n, _MM_SHUFFLE(2, 2, 0, 0));  // n0 n0 n1 n1
	const __m128i bit = _mm_set1_epi32(b);
	return _mm_castsi128_pd(_mm_cmpeq_epi32(_mm_and_si128(lanes, bit), bit));
}

// Lanes with |x| < 2^19 (so not NaN or infinite) take the packed path;
// with any other lane, both go to the scalar function.
inline bool in_range(__m128d x) {
	return _mm_movemask_pd(_mm_cmplt_pd(_mm_andnot_pd(both(-0.0), x), both(0x1p19))) == 3;
}

}  // namespace

// Each lane the polynomial its quadrant needs (as sin and cos evaluate),
// then its sign.
Pair sin2(Pair xs) {
	const __m128d x = __m128d(xs);
	if (!in_range(x)) return Pair{::sin(xs[0]), ::sin(xs[1])};
	__m128d r;
	const __m128i n = reduce2(x, &r);
	__m128d v = poly2(bit_of(n, 1), r);  // odd quadrants: cos_poly
	v = _mm_xor_pd(v, _mm_and_pd(bit_of(n, 2), both(-0.0)));
	return Pair(select(_mm_cmpeq_pd(x, _mm_setzero_pd()), x, v));  // sin of a zero is that zero
}

Pair cos2(Pair xs) {
	const __m128d x = __m128d(xs);
	if (!in_range(x)) return Pair{::cos(xs[0]), ::cos(xs[1])};
	__m128d r;
	const __m128i n = reduce2(x, &r);
	const __m128d even = _mm_xor_pd(bit_of(n, 1), _mm_castsi128_pd(_mm_set1_epi32(-1)));
	const __m128d v = poly2(even, r);  // even quadrants: cos_poly
	return Pair(_mm_xor_pd(v, _mm_and_pd(bit_of(_mm_add_epi32(n, _mm_set1_epi32(1)), 2), both(-0.0))));
}
#else
Pair sin2(Pair x) { return Pair{::sin(x[0]), ::sin(x[1])}; }
Pair cos2(Pair x) { return Pair{::cos(x[0]), ::cos(x[1])}; }
#endif

// Referenced from the simulation, so every program that simulates links
// these definitions even where its own code calls none of them.
int deterministic_maths = 1;
}  // namespace gp
