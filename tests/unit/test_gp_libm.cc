// The deterministic sin, cos, sincos, atan, atan2, asin, acos and log: close
// to the exact values (the C library's long double functions, which these
// do not replace, stand in for exact), and right at the special values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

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
