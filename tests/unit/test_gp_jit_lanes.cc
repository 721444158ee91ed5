// Two-lane machine code (lib/gp/jit_lanes.cc) gives exactly the values of
// run2's interpreter, lane by lane: random trees of every instruction code,
// lanes that agree and part at every Iflz, stacks deeper than the
// registers, locals of defined nodes, and inputs that make NaN, infinities,
// signed zeros, denormals and divisors about 1e-6.  The Jit makes it for
// paired programs only, and none where native code is off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>

#include "gp/jit.hpp"
#include "gp/nodes.hpp"
#include "gp/ops.hpp"
#include "gp/program.hpp"
#include "gp/program_codes.hpp"
#include "gp/tree.hpp"
#include "jit_fixture.hpp"

namespace {

// Compiles one paired program; whether it got two-lane code.
bool jit_paired(gp::Jit& jit, std::vector<gp::Program>& one) {
	one[0].paired = true;
	jit.compile({&one});
	return one[0].native2 != nullptr && one[0].native == nullptr;
}

// p's two-lane code against run2's interpreter (and each lane's own run) on
// in0 and in1; and run of p, which calls the two-lane code with in0 twice.
::testing::AssertionResult agrees(const gp::Program& p, const double* in0, const double* in1) {
	gp::Program interpreted = p;
	interpreted.native = nullptr, interpreted.native2 = nullptr;
	double want[2];
	gp::run2(interpreted, in0, in1, nullptr, want);
	const double alone0 = gp::run(interpreted, in0, nullptr), alone1 = gp::run(interpreted, in1, nullptr);
	double got[2];
	gp::run2(p, in0, in1, nullptr, got);
	const double one = gp::run(p, in0, nullptr);
	if (same_double(got[0], want[0]) && same_double(got[1], want[1]) && same_double(want[0], alone0) &&
	    same_double(want[1], alone1) && same_double(one, alone0))
		return ::testing::AssertionSuccess();
	char buf[240];
	std::snprintf(buf, sizeof buf, "two-lane %a %a, run %a; interpreted run2 %a %a, run %a %a", got[0], got[1], one,
	              want[0], want[1], alone0, alone1);
	return ::testing::AssertionFailure() << buf;
}

// An input of the kind i picks: mostly plain values (both branches of each
// Iflz), an odd value now and then.
double draw(gp::Rng& pick) { return pick.uniform() < 0.3 ? kOdd[pick.below(kOddCount)] : 4 * pick.uniform() - 2; }

TEST(JitLanes, RandomTreesOfEveryCodeMatchRun2BitForBit) {
	ASSERT_TRUE(gp::jit_enabled()) << "tests run where native code is made (x86-64, GP_JIT unset)";
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	std::set<int> codes;
	long compared = 0;
	int with_locals = 0, deeper_than_registers = 0, with_iflz = 0;
	for (int i = 0; i < 3000; i++) {
		gp::Rng rng(23, 1, std::to_string(i), "lanes");
		const int limit = 10 + int(i % 7) * 40;
		gp::Tree t = i % 2 ? gp::full_tree(set, rng, limit) : gp::grow_tree(set, rng, limit);
		if (i % 5 == 4) {
			// A spine of random functions, each on the one below as its first
			// input (evaluated last) and a small random tree: a deep stack.
			std::string text;
			set.write(text, t);
			const char* fs[] = {"+", "-", "*", "/", "max", "min", "fmod", "pick", "ratio"};
			for (int level = int(rng.below(50)); level >= 0; level--) {
				std::string small;
				set.write(small, gp::grow_tree(set, rng, 6));
				const char* f = fs[rng.below(9)];
				if (rng.chance(0.1)) text = "(sin (* 1.5 (+ " + text + " y)))";  // an oscillator's wave
				else if (rng.chance(0.2)) text = "(iflz " + small + " " + text + " (sin " + small + "))";
				else text = std::string("(") + f + " " + text + " (cos " + small + "))";
			}
			t = parse(set, text);
		}
		std::vector<gp::Program> one{gp::compile(t, set)};
		const gp::Program& p = one[0];
		if (p.code.empty()) continue;
		ASSERT_TRUE(jit_paired(jit, one)) << "tree " << i;
		bool iflz = false;
		for (const gp::Instruction& ins : p.code) {
			codes.insert(ins.code);
			iflz |= ins.code == gp::codes::op_branch || ins.code == gp::codes::op_branch_i;
		}
		with_locals += p.locals > 0;
		deeper_than_registers += p.depth > 12;
		with_iflz += iflz;
		gp::Rng pick(23, 2, std::to_string(i), "inputs");
		for (int k = 0; k < 16; k++) {
			// The lanes alike (every Iflz agrees), one input's sign turned
			// (some part), or each drawn on its own.
			double in0[4], in1[4];
			for (int j = 0; j < 4; j++) in0[j] = draw(pick), in1[j] = draw(pick);
			if (k % 4 == 0) std::memcpy(in1, in0, sizeof in0);
			if (k % 4 == 1) std::memcpy(in1, in0, sizeof in0), in1[pick.below(4)] *= -1;
			ASSERT_TRUE(agrees(p, in0, in1)) << "tree " << i << " input set " << k;
			compared++;
		}
	}
	EXPECT_GT(compared, 40000);
	EXPECT_GT(with_locals, 100);
	EXPECT_GT(with_iflz, 1000);
	EXPECT_GT(deeper_than_registers, 0);
	expect_every_code(codes);
}

TEST(JitLanes, EveryFunctionOnEveryPairOfOddValuesInEachLane) {
	// Each binary function in each form, constants among them that decide a
	// guard when compiling; lane 0 on (x, y), lane 1 on every other pair.
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	int programs = 0;
	for (const std::string& text : binary_forms()) {
		std::vector<gp::Program> one{gp::compile(parse(set, text), set)};
		if (one[0].code.empty()) continue;
		ASSERT_TRUE(jit_paired(jit, one)) << text;
		programs++;
		for (int a = 0; a < kOddCount; a++)
			for (int b = 0; b < kOddCount; b++) {
				const int c = (a * 5 + b * 7 + 3) % kOddCount, e = (a * 11 + b) % kOddCount;
				double in0[4] = {kOdd[a], kOdd[b], 0.25, 0}, in1[4] = {kOdd[c], kOdd[e], 0.5, 0.125};
				ASSERT_TRUE(agrees(one[0], in0, in1)) << text << " x " << kOdd[a] << " y " << kOdd[b];
				ASSERT_TRUE(agrees(one[0], in1, in0)) << text << " x " << kOdd[a] << " y " << kOdd[b];
			}
	}
	EXPECT_GE(programs, 7 * 15);
}

TEST(JitLanes, LanesAgreeingAndPartingAtEveryNestedIflz) {
	// Every combination of signs (and NaN, zeros) of x and y in each lane:
	// each Iflz, nested in then and else branches and in its condition, sees
	// its lanes both below 0, both not, and one of each.
	gp::NodeSet set = jit_set();
	const char* trees[] = {
	    "(+ (iflz x (iflz y (* x y) (- x y)) (iflz (- y x) (sin x) (iflz y (max x y) 2)))"
	    " (iflz y 2 (iflz (cos x) (/ x y) (iflz x y (fmod y x)))))",
	    "(iflz (iflz x y (- 0 y)) (iflz y (cos x) (sin y)) (/ (iflz (* x y) x y) (iflz x (cube y) (pick y x))))",
	    "(max (iflz x (iflz y (iflz (+ x y) 1 2) 3) 4) (min (iflz y 5 (iflz x 6 (iflz (- x y) 7 8))) (osc x y)))",
	    "(- (pick x (iflz y (ratio x y) (wobble x))) (iflz (sin y) (pick (cos x) y) (iflz x (/ 1 y) (/ y x))))"};
	const double values[] = {-2.5, -0.5, -1e-7, -0.0, 0.0, 1e-7, 0.5, 3.0, NAN, -INFINITY, INFINITY};
	gp::Jit jit;
	long compared = 0;
	for (const char* text : trees) {
		std::vector<gp::Program> one{gp::compile(parse(set, text), set)};
		ASSERT_TRUE(jit_paired(jit, one)) << text;
		for (double x0 : values)
			for (double y0 : values)
				for (double x1 : values)
					for (double y1 : values) {
						double in0[4] = {x0, y0, 0.1, 0.2}, in1[4] = {x1, y1, 0.3, -0.4};
						ASSERT_TRUE(agrees(one[0], in0, in1)) << text << ": " << x0 << " " << y0 << " | " << x1 << " " << y1;
						compared++;
					}
	}
	EXPECT_EQ(compared, 4 * 11 * 11 * 11 * 11);
}

TEST(JitLanes, LanesPartingAtAnyOfHundredsOfNestedIflzAndInputsFarApart) {
	// Iflz nested 3 to 200 deep, the deeper ones in the then branch and in
	// the else branch by turns: level i goes deeper while x < c_i, c_i
	// falling from 1 to -1, so two lanes of different x go down together
	// and part where the greater x leaves (the level held as a byte below
	// 128, as four bytes from there on), the other lane going on alone.
	// Inputs in slots whose pairs lie beyond a byte's displacement.
	gp::NodeSet set = jit_set();
	set.add_input("Input", "a", "", 9);
	set.add_input("Input", "b", "", 20);
	gp::Jit jit;
	long compared = 0;
	for (int n : {3, 127, 128, 129, 200}) {
		std::string text = "(sin (* a b))";
		for (int i = n - 1; i >= 0; i--) {
			char k[32];
			std::snprintf(k, sizeof k, "%.17g", 1 - 2.0 * i / n);
			text = i % 2 ? std::string("(iflz (- ") + k + " x) (* b y) (- " + text + " b))"
			             : std::string("(iflz (- x ") + k + ") (+ " + text + " a) (- b x))";
		}
		std::vector<gp::Program> one{gp::compile(parse(set, text), set)};
		ASSERT_TRUE(jit_paired(jit, one)) << n;
		for (int j = 0; j <= 48; j++)
			for (int m = 0; m <= 48; m += 3) {
				double in0[21] = {0.05 * j - 1.2, 0.5}, in1[21] = {0.05 * m - 1.2, -0.25};
				in0[9] = 0.75, in1[9] = kOdd[m % kOddCount], in0[20] = kOdd[j % kOddCount], in1[20] = -1.5;
				ASSERT_TRUE(agrees(one[0], in0, in1)) << "depth " << n << " x " << in0[0] << " | " << in1[0];
				compared++;
			}
	}
	EXPECT_EQ(compared, 5 * 49 * 17);
}

TEST(JitLanes, StacksDeeperThanTheRegistersAndCallsAtEveryDepth) {
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	for (int n : {3, 11, 12, 13, 14, 40, 300}) {
		const std::string text = nested_levels(n);
		// Shared, the stack stays shallow: the deep stack is the program
		// compiled without sharing.
		for (bool share : {false, true}) {
			std::vector<gp::Program> one{gp::compile(set.expand(parse(set, text)), share)};
			ASSERT_TRUE(jit_paired(jit, one)) << n;
			if (n >= 40 && !share) {
				EXPECT_GT(one[0].depth, 12u) << n;
			}
			for (int j = 0; j < kOddCount; j++)
				for (double y : {-0.75, 0.5, 3.0, kOdd[(j * 7) % kOddCount]}) {
					double in0[4] = {kOdd[j], y, 0.3, 0.1}, in1[4] = {y, -kOdd[j], 0.6, 0.2};
					ASSERT_TRUE(agrees(one[0], in0, in1)) << "depth " << n << " x " << kOdd[j] << " y " << y;
					ASSERT_TRUE(agrees(one[0], in0, in0)) << "depth " << n << " x " << kOdd[j] << " y " << y;
				}
		}
	}
}

TEST(JitLanes, OnlyPairedProgramsAndOnlyWhereNativeCodeIsMade) {
	gp::NodeSet set = jit_set();
	std::vector<gp::Program> list{gp::compile(parse(set, "(+ (sin x) (* x y))"), set),
	                              gp::compile(parse(set, "(- (cos y) (iflz x y 2))"), set)};
	list[1].paired = true;
	gp::Jit jit;
	jit.compile({&list});
	EXPECT_NE(list[0].native, nullptr);
	EXPECT_EQ(list[0].native2, nullptr);
	EXPECT_EQ(list[1].native, nullptr);
	EXPECT_NE(list[1].native2, nullptr);
	std::vector<uint8_t> code;
	EXPECT_TRUE(gp::jit_emit_lanes(list[1], code));
	double in0[4] = {-1.5, 2, 0, 0}, in1[4] = {1.5, -2, 0, 0}, v[2];
	gp::run2(list[1], in0, in1, nullptr, v);
	EXPECT_TRUE(same_double(v[0], std::cos(2.0) - 2));
	EXPECT_TRUE(same_double(v[1], std::cos(-2.0) - 2));
	// Forced off: nothing compiled, what an earlier compile made dropped.
	ASSERT_EQ(setenv("GP_JIT", "0", 1), 0);
	jit.compile({&list});
	EXPECT_EQ(list[1].native2, nullptr);
	gp::run2(list[1], in0, in1, nullptr, v);
	EXPECT_TRUE(same_double(v[0], std::cos(2.0) - 2));
	EXPECT_TRUE(same_double(v[1], std::cos(-2.0) - 2));
	ASSERT_EQ(unsetenv("GP_JIT"), 0);
	// Side effects: no two-lane code (run2 runs the tree once a side).
	set.add_set("Set", "set", "a", 0);
	std::vector<gp::Program> impure{gp::compile(parse(set, "(+ (set a x) y)"), set)};
	impure[0].paired = true;
	jit.compile({&impure});
	EXPECT_EQ(impure[0].native2, nullptr);
	EXPECT_FALSE(gp::jit_emit_lanes(impure[0], code));
}

}  // namespace
