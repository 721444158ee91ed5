// The two-lane sin2 and cos2 (lib/gp/libm.cc) give each lane exactly the
// bits of the scalar sin and cos: over millions of arguments of every
// quadrant and size, negative, tiny, huge, about the 2^19 where the scalar
// functions start to reduce by fmod, and the special values, in either
// lane with anything in the other.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "gp/libm.hpp"
#include "gp/rng.hpp"

namespace {

uint64_t bits(double v) {
	uint64_t b;
	std::memcpy(&b, &v, 8);
	return b;
}

double from_bits(uint64_t b) {
	double v;
	std::memcpy(&v, &b, 8);
	return v;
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
