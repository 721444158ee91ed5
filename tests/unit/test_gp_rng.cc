// Keyed random numbers (lib/gp/rng.hpp): the same key gives the same stream.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gp/evolve.hpp"
#include "gp/ops.hpp"
#include "problems/regression.hpp"
#include "gp/rng.hpp"
#include "gp/score.hpp"
#include "problems/load.hpp"

using namespace gp;

// ---------------------------------------------------------------------------
// Random numbers

TEST(Rng, SplitMixReferenceValue) {
	uint64_t state = 0;
	EXPECT_EQ(splitmix64(state), 0xe220a8397b1dcdafULL);
	EXPECT_EQ(splitmix64(state), 0x6e789e6aa1b965f4ULL);
}

TEST(Rng, SameKeySameStream) {
	Rng a(1, 3, "g3.i17", "crossover"), b(1, 3, "g3.i17", "crossover");
	for (int i = 0; i < 1000; i++) ASSERT_EQ(a.next(), b.next());
	// Any part of the key changes the stream.
	uint64_t first = Rng(1, 3, "g3.i17", "crossover").next();
	EXPECT_NE(Rng(2, 3, "g3.i17", "crossover").next(), first);
	EXPECT_NE(Rng(1, 4, "g3.i17", "crossover").next(), first);
	EXPECT_NE(Rng(1, 3, "g3.i18", "crossover").next(), first);
	EXPECT_NE(Rng(1, 3, "g3.i17", "mutation").next(), first);
}

TEST(Rng, BelowStaysInRange) {
	Rng rng(5);
	EXPECT_EQ(rng.below(0), 0u);
	EXPECT_EQ(rng.below(1), 0u);
	for (uint64_t n : {2ULL, 3ULL, 7ULL, 1000ULL, (1ULL << 63) + 1, ~0ULL})
		for (int i = 0; i < 2000; i++) ASSERT_LT(rng.below(n), n);
	for (int i = 0; i < 10000; i++) {
		double u = rng.uniform();
		ASSERT_GE(u, 0.0);
		ASSERT_LT(u, 1.0);
	}
}

TEST(Rng, BelowIsRoughlyUniform) {
	Rng rng(6);
	const int n = 6, draws = 60000;
	int count[n] = {};
	for (int i = 0; i < draws; i++) count[rng.below(n)]++;
	double chi2 = 0;
	for (int c : count) chi2 += (c - draws / n) * (c - draws / n) / double(draws / n);
	EXPECT_LT(chi2, 20.5);  // 5 degrees of freedom, p = 0.001
	// Where plain modulo would be biased: n just over 2^63 makes r % n favour
	// the low half twice over.
	uint64_t big = (1ULL << 63) + (1ULL << 62);
	int low = 0;
	for (int i = 0; i < 20000; i++) low += rng.below(big) < big / 2;
	EXPECT_NEAR(low, 10000, 400);
}

TEST(Rng, NormalDeviates) {
	Rng rng(7);
	double sum = 0, sq = 0;
	const int n = 50000;
	for (int i = 0; i < n; i++) {
		double v = rng.normal(-2, 3);
		ASSERT_TRUE(std::isfinite(v));
		sum += v, sq += v * v;
	}
	double mean = sum / n;
	EXPECT_NEAR(mean, -2, 0.05);
	EXPECT_NEAR(std::sqrt(sq / n - mean * mean), 3, 0.05);
}
