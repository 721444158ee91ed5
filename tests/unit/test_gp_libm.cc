// The deterministic sin, cos, sincos, atan, atan2, asin, acos and log: close
// to the exact values (the C library's long double functions, which these
// do not replace, stand in for exact), and right at the special values; the
// batched atan2 (atan2_batch), the two-lane atan2_2 and its four- and
// eight-lane atan2_4 and atan2_8 (and atan2_8_avx in AVX's registers) the
// same bits as atan2; and the two-lane sin2 and cos2 each lane the bits of sin and cos, over millions of arguments of every quadrant
// and size, about the 2^19 where the scalar functions start to reduce by
// fmod, and the special values, in either lane with anything in the other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "gp/libm.hpp"
#include "gp/rng.hpp"

namespace {

// Distance in units of the last place of the exact value.
double ulps(double got, long double exact) {
	if (exact == 0) return got == 0 ? 0 : INFINITY;
	int e;
	std::frexp(double(exact), &e);
	return double(std::fabs((long double)got - exact) / std::ldexp(1.0L, e - 53));
}

double uniform(gp::Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }

// atan2_8_avx of eight operands, lane l of the pair of registers y[l / 4]'s
// lane l % 4; false (nothing done) without AVX.
bool atan2_8_avx(const double* y, const double* x, double* out) {
	if (!gp::have_avx()) return false;
	gp::Quad ys[2], xs[2], t[2];
	for (int l = 0; l < 8; l++) ys[l / 4][l % 4] = y[l], xs[l / 4][l % 4] = x[l];
	gp::atan2_8_avx(ys, xs, t);
	for (int l = 0; l < 8; l++) out[l] = t[l / 4][l % 4];
	return true;
}

}  // namespace

TEST(DeterministicMaths, LinkedIntoThisProgram) { EXPECT_EQ(gp::deterministic_maths, 1); }

// The largest of error(rng, i) over many draws.
template <class Error>
double worst_over_draws(const char* tag, Error error) {
	gp::Rng rng(1, 0, tag, "test");
	double worst = 0;
	for (int i = 0; i < 200000; i++) worst = std::max(worst, error(rng, i));
	return worst;
}

TEST(DeterministicMaths, Atan2IsWithinSixUlps) {
	double worst = worst_over_draws("atan2", [](gp::Rng& rng, int i) {
		double y = uniform(rng, -10, 10), x = uniform(rng, -10, 10);
		if (i % 4 == 1) y *= 1e-8;
		if (i % 4 == 2) x *= 1e-8;
		return ulps(std::atan2(y, x), atan2l(y, x));
	});
	EXPECT_LE(worst, 6) << worst;
}

TEST(DeterministicMaths, AsinAcosAtanWithinEightUlps) {
	double worst = worst_over_draws("asin", [](gp::Rng& rng, int) {
		double x = uniform(rng, -1, 1);
		return std::max({ulps(std::asin(x), asinl(x)), ulps(std::acos(x), acosl(x)), ulps(std::atan(x * 50), atanl(x * 50))});
	});
	EXPECT_LE(worst, 8) << worst;
}

TEST(DeterministicMaths, SinCosCloseToExact) {
	gp::Rng rng(3, 0, "sin", "test");
	double worst = 0;
	for (int i = 0; i < 200000; i++) {
		double x = uniform(rng, -1000, 1000);
		if (i % 2) x *= 1e-3;
		// Absolute error against 1: near a zero of sin the value is tiny
		// but the argument's own rounding already costs that much.
		long double s = sinl(x), c = cosl(x);
		double es = double(std::fabs((long double)std::sin(x) - s)), ec = double(std::fabs((long double)std::cos(x) - c));
		double sx, cx;
		sincos(x, &sx, &cx);
		EXPECT_EQ(sx, std::sin(x));
		EXPECT_EQ(cx, std::cos(x));
		worst = std::max({worst, es, ec});
	}
	EXPECT_LE(worst, 4 * 0x1p-53) << worst;
	// Far arguments are reduced modulo a double 2 pi: bounded, if not exact.
	for (double x : {1e6, -3e9, 1e300}) {
		EXPECT_LE(std::fabs(std::sin(x)), 1.0);
		EXPECT_LE(std::fabs(std::cos(x)), 1.0);
	}
}

TEST(DeterministicMaths, LogWithinThreeUlps) {
	double worst = worst_over_draws("log", [](gp::Rng& rng, int i) {
		double x = i % 3 == 0 ? uniform(rng, 0.5, 2) : std::exp2(uniform(rng, -1000, 1000));
		return ulps(std::log(x), logl(x));
	});
	EXPECT_LE(worst, 3) << worst;
	EXPECT_EQ(std::log(1.0), 0.0);
}

TEST(DeterministicMaths, SpecialValues) {
	const double inf = INFINITY, pi = 3.141592653589793;
	EXPECT_TRUE(std::isnan(std::atan2(NAN, 1)));
	EXPECT_EQ(std::atan2(0.0, 1), 0.0);
	EXPECT_TRUE(std::signbit(std::atan2(-0.0, 1)));
	EXPECT_EQ(std::atan2(0.0, -1), pi);
	EXPECT_EQ(std::atan2(-0.0, -0.0), -pi);
	EXPECT_EQ(std::atan2(1, 0.0), pi / 2);
	EXPECT_EQ(std::atan2(-inf, 3), -pi / 2);
	EXPECT_EQ(std::atan2(inf, inf), pi / 4);
	EXPECT_EQ(std::atan2(1, -inf), pi);
	EXPECT_EQ(std::acos(1.0), 0.0);
	EXPECT_EQ(std::acos(-1.0), pi);
	EXPECT_EQ(std::asin(1.0), pi / 2);
	EXPECT_TRUE(std::isnan(std::asin(1.5)));
	EXPECT_TRUE(std::isnan(std::sin(inf)));
	EXPECT_TRUE(std::signbit(std::sin(-0.0)));
	EXPECT_EQ(std::cos(0.0), 1.0);
	EXPECT_EQ(std::log(0.0), -inf);
	EXPECT_TRUE(std::isnan(std::log(-1.0)));
	EXPECT_EQ(std::log(inf), inf);
	EXPECT_NEAR(std::log(4.9e-324), -744.44007192138126, 1e-12);
}

// gp::atan2_batch against atan2 itself, bit for bit.
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

double from_bits(uint64_t u) {
	double d;
	std::memcpy(&d, &u, sizeof d);
	return d;
}

// The lanes where the batch differs from the scalar function, counted; the
// first few reported.  The batch runs on arrays starting `offset` doubles
// into their buffers (8 bytes off a 16-byte boundary for odd offsets).
long batch_mismatches(const std::vector<double>& y, const std::vector<double>& x, size_t offset = 0) {
	const size_t n = y.size();
	std::vector<double> by(n + offset), bx(n + offset), out(n + offset + 1, 7.0);
	std::copy(y.begin(), y.end(), by.begin() + long(offset));
	std::copy(x.begin(), x.end(), bx.begin() + long(offset));
	gp::atan2_batch(by.data() + offset, bx.data() + offset, out.data() + offset, n);
	long bad = 0;
	for (size_t i = 0; i < n; i++) {
		const double want = ::atan2(y[i], x[i]);
		if (same_bits(out[offset + i], want)) continue;
		if (bad++ < 5)
			ADD_FAILURE() << std::hexfloat << "atan2_batch(" << y[i] << ", " << x[i] << ") = " << out[offset + i]
			              << ", atan2 " << want;
	}
	for (size_t i = 0; i < offset; i++) EXPECT_EQ(out[i], 7.0) << "wrote before its output";
	EXPECT_EQ(out[offset + n], 7.0) << "wrote past its output";
	return bad;
}

// A random double of any magnitude (uniform exponent, denormals included),
// either sign.
double any_magnitude(gp::Rng& rng) {
	const uint64_t sign = rng.next() & (uint64_t(1) << 63);
	const uint64_t mantissa = rng.next() >> 12;
	const uint64_t exponent = rng.next() % 2047;  // 0 the denormals, never inf or NaN
	return from_bits(sign | exponent << 52 | mantissa);
}

}  // namespace

TEST(DeterministicMaths, Atan2BatchSameBitsOverRandomPairs) {
	gp::Rng rng(5, 0, "atan2-batch", "random");
	const size_t n = 1 << 16;
	std::vector<double> y(n), x(n);
	long bad = 0;
	for (int round = 0; round < 64; round++) {
		for (size_t i = 0; i < n; i++) {
			const double s = rng.uniform() < 0.5 ? -1 : 1;
			switch (round % 8) {
			case 0:  // any bits at all (some NaN and inf)
				y[i] = from_bits(rng.next()), x[i] = from_bits(rng.next());
				break;
			case 1:  // any magnitudes
				y[i] = any_magnitude(rng), x[i] = any_magnitude(rng);
				break;
			case 2:  // magnitudes within a few powers of two of each other
				x[i] = uniform(rng, -4, 4), y[i] = x[i] * std::ldexp(uniform(rng, -1, 1), int(rng.next() % 9) - 4);
				break;
			case 3: {  // ratios at the edges of the table's steps (2k+1)/16
				x[i] = s * uniform(rng, 0.1, 1e3);
				const double r = (2 * double(rng.next() % 8) + 1) / 16;
				y[i] = x[i] * r * (1 + std::ldexp(uniform(rng, -1, 1), -int(rng.next() % 52)));
				if (rng.uniform() < 0.5) std::swap(y[i], x[i]);
				break;
			}
			case 4:  // ratios near 1, either side
				x[i] = uniform(rng, -1e3, 1e3), y[i] = x[i] * s * (1 + std::ldexp(uniform(rng, -1, 1), -int(rng.next() % 53)));
				break;
			case 5:  // denormal operands, one or both
				y[i] = from_bits(rng.next() >> 12) * s, x[i] = rng.uniform() < 0.5 ? from_bits(rng.next() >> 12) : any_magnitude(rng);
				if (rng.uniform() < 0.5) std::swap(y[i], x[i]);
				break;
			case 6:  // small ratios: the table's first step, and underflow
				x[i] = uniform(rng, -1, 1), y[i] = x[i] * std::ldexp(uniform(rng, -1, 1), -int(rng.next() % 1100));
				break;
			default:  // the angles' own range
				y[i] = uniform(rng, -1, 1), x[i] = uniform(rng, -1, 1);
				break;
			}
		}
		bad += batch_mismatches(y, x, size_t(round % 3));
	}
	EXPECT_EQ(bad, 0);
}

// Every pair of special and ordinary values, in every lane of batches of
// every length up to 5: the special lanes, and the ordinary lanes beside
// them, are the scalar function's.
TEST(DeterministicMaths, Atan2BatchSameBitsAtSpecialValues) {
	const double inf = INFINITY, nan = std::numeric_limits<double>::quiet_NaN();
	const double values[] = {nan, -nan, 0.0, -0.0, inf, -inf, 1.0, -1.0, 0.3, -2.5, 4.9e-324, -4.9e-324,
	                         2.2250738585072014e-308, 1.7976931348623157e308, -1.7976931348623157e308};
	long bad = 0;
	for (double vy : values)
		for (double vx : values)
			for (size_t n = 1; n <= 5; n++)
				for (size_t lane = 0; lane < n; lane++) {
					std::vector<double> y(n, 0.75), x(n, -0.4);
					y[lane] = vy, x[lane] = vx;
					bad += batch_mismatches(y, x, lane % 2);
				}
	EXPECT_EQ(bad, 0);
}

// atan2_2 itself: each lane atan2 of its own, whatever the other holds
// (a special value in one lane sends both to the scalar function).
TEST(DeterministicMaths, Atan2TwoLanesAreAtan2InEachLane) {
	gp::Rng rng(5, 0, "atan2-2", "random");
	const double special[] = {0.0, -0.0, INFINITY, -INFINITY, std::numeric_limits<double>::quiet_NaN(), 4.9e-324};
	long bad = 0;
	for (int i = 0; i < 200000; i++) {
		double y[2], x[2];
		for (int l = 0; l < 2; l++) {
			y[l] = uniform(rng, -1, 1), x[l] = uniform(rng, -1, 1);
			if (i % 7 == l) y[l] = special[rng.next() % 6];
			if (i % 11 == l) x[l] = special[rng.next() % 6];
		}
		const gp::Pair a = gp::atan2_2(gp::Pair{y[0], y[1]}, gp::Pair{x[0], x[1]});
		for (int l = 0; l < 2; l++)
			if (!same_bits(a[l], ::atan2(y[l], x[l])) && bad++ < 5)
				ADD_FAILURE() << std::hexfloat << "atan2_2 lane " << l << ": atan2(" << y[l] << ", " << x[l] << ") = " << a[l];
	}
	EXPECT_EQ(bad, 0);
}

// atan2_4 and atan2_8, two and four pairs at once, and atan2_8_avx, two
// registers of four (where the CPU has AVX): each lane atan2 of its
// own, whatever the other lanes hold (a special value anywhere sends every
// lane to the scalar function), over the angles' range and any magnitudes.
TEST(DeterministicMaths, Atan2FourAndEightLanesAreAtan2InEachLane) {
	gp::Rng rng(5, 0, "atan2-8", "random");
	const double special[] = {0.0, -0.0, INFINITY, -INFINITY, std::numeric_limits<double>::quiet_NaN(), 4.9e-324};
	long bad = 0, compared = 0;
	for (int i = 0; i < 100000; i++) {
		double y[8], x[8];
		for (int l = 0; l < 8; l++) {
			if (i % 3 == 0) y[l] = any_magnitude(rng), x[l] = any_magnitude(rng);
			else y[l] = uniform(rng, -1, 1), x[l] = uniform(rng, -1, 1);
			if (i % 13 == l) y[l] = special[rng.next() % 6];
			if (i % 17 == l) x[l] = special[rng.next() % 6];
		}
		gp::Pair ys[4], xs[4], four[2], eight[4];
		for (int r = 0; r < 4; r++) ys[r] = gp::Pair{y[2 * r], y[2 * r + 1]}, xs[r] = gp::Pair{x[2 * r], x[2 * r + 1]};
		gp::atan2_4(ys, xs, four);
		gp::atan2_8(ys, xs, eight);
		double quads[8];
		const bool avx = atan2_8_avx(y, x, quads);
		for (int l = 0; l < 8; l++) {
			const double want = ::atan2(y[l], x[l]);
			const bool ok = same_bits(eight[l / 2][l % 2], want) && (l >= 4 || same_bits(four[l / 2][l % 2], want)) &&
			                (!avx || same_bits(quads[l], want));
			compared++;
			if (!ok && bad++ < 5)
				ADD_FAILURE() << std::hexfloat << "lane " << l << ": atan2(" << y[l] << ", " << x[l] << ") = " << want
				              << ", atan2_8 " << eight[l / 2][l % 2] << ", atan2_8_avx " << (avx ? quads[l] : want);
		}
	}
	EXPECT_EQ(bad, 0);
	EXPECT_EQ(compared, 800000);
}

// atan2_8 (and atan2_8_avx, where the CPU has AVX) with one operand out of
// the ordinary, y's or x's alone, in each lane in turn and the other lanes
// ordinary: NaN, zeros, infinities, the
// smallest doubles, and ratios below the smallest double (tiny over huge),
// which the eight lanes' one test of the ratio sends to atan2 itself.
TEST(DeterministicMaths, Atan2EightLanesWithOneOddOperand) {
	const double odd[] = {0.0, -0.0, INFINITY, -INFINITY, std::numeric_limits<double>::quiet_NaN(),
	                      -std::numeric_limits<double>::quiet_NaN(), 4.9e-324, -4.9e-324, 1e-300, -1e300, 0x1p-1022, 0x1.fffffffffffffp1023};
	const double plain_y[8] = {0.3, -0.7, 0.9, 0.2, -0.4, 0.5, 0.1, 0.8};
	const double plain_x[8] = {0.6, 0.1, -0.3, 0.9, 0.7, -0.2, 0.95, -0.4};
	long bad = 0, compared = 0;
	for (int l = 0; l < 8; l++)
		for (double v : odd)
			for (int which = 0; which < 2; which++)
				for (double other : {1e300, 1e-300, -0.5}) {
					double y[8], x[8];
					for (int m = 0; m < 8; m++) y[m] = plain_y[m], x[m] = plain_x[m];
					if (which == 0) y[l] = v, x[l] = other;
					else x[l] = v, y[l] = other;
					gp::Pair ys[4], xs[4], out[4];
					for (int r = 0; r < 4; r++) ys[r] = gp::Pair{y[2 * r], y[2 * r + 1]}, xs[r] = gp::Pair{x[2 * r], x[2 * r + 1]};
					gp::atan2_8(ys, xs, out);
					double quads[8];
					const bool avx = atan2_8_avx(y, x, quads);
					for (int m = 0; m < 8; m++) {
						const double want = ::atan2(y[m], x[m]);
						compared++;
						if ((!same_bits(out[m / 2][m % 2], want) || (avx && !same_bits(quads[m], want))) && bad++ < 5)
							ADD_FAILURE() << std::hexfloat << "lane " << m << ": atan2(" << y[m] << ", " << x[m] << ") = " << want
							              << ", atan2_8 " << out[m / 2][m % 2] << ", atan2_8_avx " << (avx ? quads[m] : want);
					}
				}
	EXPECT_EQ(bad, 0);
	EXPECT_EQ(compared, 8 * 12 * 2 * 3 * 8);
}

TEST(DeterministicMaths, Atan2BatchOfNoneOrOne) {
	double out = 7;
	gp::atan2_batch(nullptr, nullptr, &out, 0);
	EXPECT_EQ(out, 7.0);
	const double y = -0.5, x = 0.25;
	gp::atan2_batch(&y, &x, &out, 1);
	EXPECT_TRUE(same_bits(out, ::atan2(y, x)));
}

namespace {

uint64_t bits(double v) {
	uint64_t b;
	std::memcpy(&b, &v, 8);
	return b;
}

// Equal bits, or both NaN.
bool same(double a, double b) { return bits(a) == bits(b) || (std::isnan(a) && std::isnan(b)); }

// Arguments of every kind: plain of each quadrant, near multiples of pi/4
// and pi/2 (where the quadrant and the polynomial change), tiny and
// denormal, about 2^19 and beyond, any bits at all; each either sign.
std::vector<double> arguments(long count) {
	gp::Rng rng(41, 0, "lanes", "sin");
	std::vector<double> xs;
	xs.reserve(size_t(count));
	const double specials[] = {0.0,
	                           -0.0,
	                           NAN,
	                           -NAN,
	                           INFINITY,
	                           -INFINITY,
	                           5e-324,
	                           -5e-324,
	                           2.2250738585072014e-308,
	                           1e-300,
	                           0x1p19,
	                           -0x1p19,
	                           std::nextafter(0x1p19, 0.0),
	                           -std::nextafter(0x1p19, 0.0),
	                           std::nextafter(0x1p19, 1e300),
	                           1e300,
	                           -1.7976931348623157e308,
	                           0x1.921fb54442d18p-1,
	                           0x1.921fb54442d18p+0,
	                           0x1.921fb54442d18p+1};
	for (double s : specials) xs.push_back(s);
	while (long(xs.size()) < count) {
		const long i = long(xs.size());
		double x;
		switch (i % 8) {
		case 0: x = 20 * rng.uniform() - 10; break;                       // a few turns each way
		case 1: x = (rng.uniform() - 0.5) * 1e6; break;                   // up to and past 2^19
		case 2: x = std::ldexp(rng.uniform(), -int(rng.below(1075))); break;  // tiny down to denormal
		case 3: {                                                         // about k pi/4
			const double k = double(long(rng.below(4000)) - 2000);
			x = std::nextafter(k * 0x1.921fb54442d18p-1, rng.chance(0.5) ? 1e300 : -1e300);
			for (int j = int(rng.below(4)); j > 0; j--) x = std::nextafter(x, 0.0);
			break;
		}
		case 4: x = from_bits(rng.next()); break;                         // any bits
		case 5: x = std::nextafter(0x1p19, 0.0) - rng.below(64); break;  // just below 2^19
		case 6: x = 0x1p19 + rng.below(64); break;                       // from 2^19
		default: x = std::ldexp(rng.uniform(), int(rng.below(60))) ; break; // every binade below 2^60
		}
		xs.push_back(rng.chance(0.5) ? -x : x);
	}
	return xs;
}

template <class Scalar, class Two>
long compare_lanes(const std::vector<double>& xs, Scalar scalar, Two two, const char* name) {
	long compared = 0;
	const size_t n = xs.size();
	for (size_t i = 0; i < n; i++) {
		// Lane 0 this argument; lane 1 the next one, then (every 7th) a special
		// or the same, so a special or huge lane meets a plain one either way.
		const double a = xs[i], b = i % 7 == 3 ? xs[i % 20] : i % 7 == 5 ? a : xs[(i + 1) % n];
		const gp::Pair got = two(gp::Pair{a, b});
		const gp::Pair swapped = two(gp::Pair{b, a});
		const double wa = scalar(a), wb = scalar(b);
		if (!same(got[0], wa) || !same(got[1], wb) || !same(swapped[0], wb) || !same(swapped[1], wa)) {
			ADD_FAILURE() << name << " of " << std::hexfloat << a << " and " << b << ": " << got[0] << " "
			              << got[1] << " (swapped " << swapped[0] << " " << swapped[1] << "), scalar " << wa
			              << " " << wb;
			return compared;
		}
		compared += 4;
	}
	return compared;
}

TEST(LibmLanes, Sin2IsSinInEachLane) {
	const std::vector<double> xs = arguments(1500000);
	EXPECT_GT(compare_lanes(xs, [](double x) { return std::sin(x); }, gp::sin2, "sin2"), 5000000);
}

TEST(LibmLanes, Cos2IsCosInEachLane) {
	const std::vector<double> xs = arguments(1500000);
	EXPECT_GT(compare_lanes(xs, [](double x) { return std::cos(x); }, gp::cos2, "cos2"), 5000000);
}

// Arguments whose x 2/pi is exactly halfway between two integers, or the
// double just below 0.5 (which reduce's q + 0.5 rounds up to 1): where the
// lanes' rounding of the quadrant parts from the scalar one and must give
// way to it.
TEST(LibmLanes, QuadrantsHalfwayRoundAsTheScalar) {
	const double two_over_pi = 0x1.45f306dc9c883p-1;
	std::vector<double> xs;
	std::vector<double> targets = {std::nextafter(0.5, 0.0)};
	for (int m = 0; m < 3000; m++) targets.push_back(m + 0.5);
	for (double target : targets) {
		double x = target / two_over_pi;
		for (int j = 0; j < 40; j++) x = std::nextafter(x, 0.0);
		for (int j = 0; j < 80; j++, x = std::nextafter(x, 1e300))
			if (x * two_over_pi == target) xs.push_back(x), xs.push_back(-x);
	}
	ASSERT_GT(xs.size(), 1000u);
	for (size_t i = 0; i < xs.size(); i++) {
		const double a = xs[i], b = xs[(i * 7 + 3) % xs.size()] * 0.75;
		for (const gp::Pair& in : {gp::Pair{a, b}, gp::Pair{b, a}, gp::Pair{a, a}}) {
			const gp::Pair s = gp::sin2(in), c = gp::cos2(in);
			ASSERT_EQ(bits(s[0]), bits(std::sin(in[0]))) << std::hexfloat << in[0];
			ASSERT_EQ(bits(s[1]), bits(std::sin(in[1]))) << std::hexfloat << in[1];
			ASSERT_EQ(bits(c[0]), bits(std::cos(in[0]))) << std::hexfloat << in[0];
			ASSERT_EQ(bits(c[1]), bits(std::cos(in[1]))) << std::hexfloat << in[1];
		}
	}
}

TEST(LibmLanes, SignsOfZeroAndEveryQuadrant) {
	// The sign of a zero kept by sin, cos of zeros 1; each of the four
	// quadrants in each lane, the other lane in every other quadrant.
	gp::Pair z = gp::sin2(gp::Pair{-0.0, 0.0});
	EXPECT_EQ(bits(z[0]), bits(-0.0));
	EXPECT_EQ(bits(z[1]), bits(0.0));
	gp::Pair c = gp::cos2(gp::Pair{-0.0, 0.0});
	EXPECT_EQ(c[0], 1.0);
	EXPECT_EQ(c[1], 1.0);
	const double half_pi = 0x1.921fb54442d18p+0;
	for (int qa = -8; qa < 8; qa++)
		for (int qb = -8; qb < 8; qb++) {
			const double a = (qa + 0.3) * half_pi, b = (qb + 0.6) * half_pi;
			const gp::Pair s = gp::sin2(gp::Pair{a, b}), k = gp::cos2(gp::Pair{a, b});
			EXPECT_EQ(bits(s[0]), bits(std::sin(a))) << qa << " " << qb;
			EXPECT_EQ(bits(s[1]), bits(std::sin(b))) << qa << " " << qb;
			EXPECT_EQ(bits(k[0]), bits(std::cos(a))) << qa << " " << qb;
			EXPECT_EQ(bits(k[1]), bits(std::cos(b))) << qa << " " << qb;
		}
}

}  // namespace
