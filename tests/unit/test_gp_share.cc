// Shared subtrees (lib/gp/share.cc): a repeated subtree is computed once,
// bound where the tree evaluates it anyway, and every path that runs a
// program (the tree, the interpreter one lane and two, native code one lane
// and two) gives the bits of the program compiled without sharing.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gp/jit.hpp"
#include "gp/ops.hpp"
#include "gp/program.hpp"
#include "gp/share.hpp"
#include "gp/tree.hpp"
#include "jit_fixture.hpp"

namespace {

int count(const gp::Tree& t, gp::Op op) {
	int k = 0;
	for (const gp::Node& n : t.nodes) k += n.op == op;
	return k;
}

gp::Tree folded(const gp::NodeSet& set, const std::string& text) { return gp::fold_constants(parse(set, text)); }

TEST(Share, ARepeatIsComputedOnceAndReadTwice) {
	gp::NodeSet set = standard_xy();
	gp::Tree t = folded(set, "(+ (sin (* x y)) (- (sin (* x y)) y))");
	ASSERT_TRUE(gp::share_subtrees(t));
	EXPECT_EQ(count(t, gp::Op::Sin), 1);
	EXPECT_EQ(count(t, gp::Op::Let), 1);
	EXPECT_EQ(count(t, gp::Op::Local), 2);
	EXPECT_EQ(t.nodes[0].op, gp::Op::Let);
	EXPECT_EQ(t.locals, 1);
	EXPECT_FALSE(t.side_effects);
}

TEST(Share, NestedRepeatsOnceEachInnerFirst) {
	gp::NodeSet set = standard_xy();
	// (sin x) inside the repeated sum and once more outside it.
	gp::Tree t = folded(set, "(* (+ (sin x) (cos (sin x))) (max (sin x) (+ (sin x) (cos (sin x)))))");
	ASSERT_TRUE(gp::share_subtrees(t));
	EXPECT_EQ(count(t, gp::Op::Sin), 1);
	EXPECT_EQ(count(t, gp::Op::Cos), 1);
	EXPECT_EQ(count(t, gp::Op::Let), 2);
	for (double x : {-1.0, 0.0, 0.5}) {
		double in[2] = {x, 2};
		gp::Tree plain = folded(set, "(* (+ (sin x) (cos (sin x))) (max (sin x) (+ (sin x) (cos (sin x)))))");
		EXPECT_TRUE(same_double(gp::evaluate(t, in, nullptr), gp::evaluate(plain, in, nullptr)));
	}
}

TEST(Share, CopiesInBranchesOfWhichOneRunsStayInTheirBranches) {
	gp::NodeSet set = standard_xy();
	// One copy each side of an Iflz: at most one runs, so nothing to share.
	gp::Tree apart = folded(set, "(iflz x (sin (* y y)) (- 1 (sin (* y y))))");
	const gp::Tree before = apart;
	EXPECT_FALSE(gp::share_subtrees(apart));
	EXPECT_TRUE(apart == before);
	// Two copies in one branch: bound there, not above the Iflz.
	gp::Tree inside = folded(set, "(iflz x (+ (sin y) (sin y)) (cos y))");
	ASSERT_TRUE(gp::share_subtrees(inside));
	EXPECT_EQ(inside.nodes[0].op, gp::Op::Iflz);
	EXPECT_EQ(count(inside, gp::Op::Sin), 1);
	// A copy the tree evaluates anyway (in the condition) serves the one in a branch.
	gp::Tree cond = folded(set, "(iflz (sin y) x (* (sin y) x))");
	ASSERT_TRUE(gp::share_subtrees(cond));
	EXPECT_EQ(cond.nodes[0].op, gp::Op::Let);
	EXPECT_EQ(count(cond, gp::Op::Sin), 1);
}

TEST(Share, NothingWorthItLeavesTheTreeAsItIs) {
	gp::NodeSet set = standard_xy();
	for (const char* text : {"(+ (* x y) (* x y))",  // one instruction each: a read is no cheaper
	                         "(sin (+ x y))", "(+ (sin x) (sin y))"}) {
		gp::Tree t = folded(set, text);
		const gp::Tree before = t;
		EXPECT_FALSE(gp::share_subtrees(t)) << text;
		EXPECT_TRUE(t == before) << text;
	}
}

// A random tree with copies of a few random subtrees planted at some of its
// leaves: repeats inside and outside Iflz branches, nested in each other.
gp::Tree planted(const gp::NodeSet& set, gp::Rng& rng, int limit) {
	std::vector<gp::Tree> pool;
	for (int k = 0; k < 3; k++) pool.push_back(gp::grow_tree(set, rng, 4 + int(rng.below(10))));
	// One of them an oscillator's sin; a later pool tree may hold an earlier one.
	pool[0].nodes.insert(pool[0].nodes.begin(), gp::Node{gp::Op::Sin, 1, 0, 0, 0});
	gp::fix_sizes(pool[0]);
	for (size_t k = 1; k < pool.size(); k++)
		for (size_t i = 0; i < pool[k].size(); i++)
			if (pool[k].nodes[i].arity == 0 && rng.chance(0.3)) {
				std::vector<gp::Node> nodes(pool[k].nodes.begin(), pool[k].nodes.begin() + long(i));
				nodes.insert(nodes.end(), pool[k - 1].nodes.begin(), pool[k - 1].nodes.end());
				nodes.insert(nodes.end(), pool[k].nodes.begin() + long(i) + 1, pool[k].nodes.end());
				pool[k].nodes = nodes;
				gp::fix_sizes(pool[k]);
				break;
			}
	gp::Tree skeleton = rng.chance(0.5) ? gp::grow_tree(set, rng, limit) : gp::full_tree(set, rng, limit);
	gp::Tree out;
	for (const gp::Node& n : skeleton.nodes) {
		if (n.arity == 0 && n.op != gp::Op::Arg && rng.chance(0.4)) {
			const gp::Tree& p = pool[rng.below(pool.size())];
			out.nodes.insert(out.nodes.end(), p.nodes.begin(), p.nodes.end());
		} else {
			out.nodes.push_back(n);
		}
	}
	gp::fix_sizes(out);
	return out;
}

TEST(Share, PlantedRepeatsGiveTheUnsharedBitsOnEveryPath) {
	ASSERT_TRUE(gp::jit_enabled()) << "tests run where native code is made (x86-64, GP_JIT unset)";
	// Odd trees: oscillators, and defined nodes with locals of their own
	// (subtrees that read a local are not shared); even ones: the standard set.
	const gp::NodeSet sets[2] = {standard_xy(), jit_set()};
	gp::Jit jit;
	int shared = 0, sins_before = 0, sins_after = 0, parted = 0;
	long compared = 0;
	for (int i = 0; i < 1500; i++) {
		gp::Rng rng(31, 1, std::to_string(i), "share");
		const gp::NodeSet& set = sets[i % 2];
		gp::Tree t = set.expand(planted(set, rng, 8 + int(i % 5) * 12));
		std::vector<gp::Program> plain{gp::compile(t, false)}, one{gp::compile(t)}, two{gp::compile(t)};
		if (plain[0].code.empty()) continue;
		const bool did = one[0].tree.size() != plain[0].tree.size() || one[0].locals != plain[0].locals;
		shared += did;
		if (i % 2 == 0) sins_before += count(plain[0].tree, gp::Op::Sin), sins_after += count(one[0].tree, gp::Op::Sin);
		ASSERT_TRUE(one[0].lanes) << "tree " << i;
		two[0].paired = true;
		std::vector<gp::Program> interpreted = one;
		jit.compile({&one, &two});
		ASSERT_NE(one[0].native, nullptr) << "tree " << i;
		ASSERT_NE(two[0].native2, nullptr) << "tree " << i;
		gp::Rng pick(31, 2, std::to_string(i), "inputs");
		for (int k = 0; k < 10; k++) {
			double in0[4], in1[4];
			for (int j = 0; j < 4; j++) {
				in0[j] = pick.uniform() < 0.2 ? kOdd[pick.below(kOddCount)] : 4 * pick.uniform() - 2;
				in1[j] = pick.uniform() < 0.2 ? kOdd[pick.below(kOddCount)] : 4 * pick.uniform() - 2;
			}
			parted += (in0[0] < 0) != (in1[0] < 0);
			const double want0 = gp::run(plain[0], in0, nullptr), want1 = gp::run(plain[0], in1, nullptr);
			ASSERT_TRUE(same_double(gp::evaluate(t, in0, nullptr), want0)) << "tree " << i;
			ASSERT_TRUE(same_double(gp::evaluate(one[0].tree, in0, nullptr), want0)) << "tree " << i;
			ASSERT_TRUE(same_double(gp::run(interpreted[0], in0, nullptr), want0)) << "tree " << i;
			double v[2];
			gp::run2(interpreted[0], in0, in1, nullptr, v);
			ASSERT_TRUE(same_double(v[0], want0) && same_double(v[1], want1)) << "tree " << i << " run2";
			ASSERT_TRUE(same_double(gp::run(one[0], in0, nullptr), want0)) << "tree " << i << " native";
			gp::run2(two[0], in0, in1, nullptr, v);
			ASSERT_TRUE(same_double(v[0], want0) && same_double(v[1], want1)) << "tree " << i << " native2";
			compared++;
		}
	}
	EXPECT_GT(compared, 10000);
	EXPECT_GT(shared, 500);
	EXPECT_LT(sins_after, sins_before / 2);
	EXPECT_GT(parted, 1000);
}

}  // namespace
