// Compiled programs (lib/gp/program.cc) give exactly the values of tree evaluation:
// the threaded pure evaluator, block evaluation over points, and constant
// folding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "gp/nodes.hpp"
#include "gp/ops.hpp"
#include "gp/program.hpp"
#include "gp/tree.hpp"
#include "gp_fixture.hpp"

namespace {


// The recursive evaluator, reached by marking a pure tree as side-effecting.
double recursive(const gp::Tree& t, const double* in) {
	gp::Tree copy = t;
	copy.side_effects = true;
	double act[4] = {0, 0, 0, 0};
	return gp::evaluate(copy, in, act);
}

// Tree i of a test's series (SEED): full when i is odd, grown when even.
gp::Tree random_tree(const gp::NodeSet& set, int seed, int i, int limit) {
	gp::Rng rng(uint64_t(seed), 1, std::to_string(i), "t");
	return i % 2 ? gp::full_tree(set, rng, limit) : gp::grow_tree(set, rng, limit);
}

bool same_double(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

TEST(FastEval, PureEvaluatorMatchesRecursiveBitForBit) {
	gp::NodeSet set = standard_xy();
	int compared = 0;
	for (int i = 0; i < 300; i++) {
		gp::Tree t = random_tree(set, 3, i, 80);
		ASSERT_FALSE(t.side_effects);
		for (double x : {-1.5, -0.25, 0.0, 0.7, 3.0}) {
			double in[2] = {x, 1 - x};
			EXPECT_TRUE(same_double(gp::evaluate(t, in, nullptr), recursive(t, in))) << "tree " << i << " x " << x;
			compared++;
		}
	}
	EXPECT_EQ(compared, 1500);
}

TEST(FastEval, PointsMatchOnePointAtATime) {
	gp::NodeSet set = standard_xy();
	std::vector<double> xs, ys;
	for (int j = 0; j < 75; j++) xs.push_back(-2 + 0.05 * j), ys.push_back(std::sin(j));
	const double* cols[2] = {xs.data(), ys.data()};
	for (int i = 0; i < 100; i++) {
		gp::Rng rng(4, 1, std::to_string(i), "t");
		gp::Tree t = gp::full_tree(set, rng, 60);
		std::vector<double> out(xs.size());
		gp::evaluate_points(t, cols, 2, xs.size(), out.data());
		for (size_t j = 0; j < xs.size(); j++) {
			double in[2] = {xs[j], ys[j]};
			ASSERT_TRUE(same_double(out[j], gp::evaluate(t, in, nullptr))) << "tree " << i << " point " << j;
		}
	}
}

TEST(FastEval, PointsMatchAtEveryCountOfPoints) {
	// Blocks of a compile-time number of points, the last padded: every
	// count from 1 to 70 (each tail width, one and two whole blocks), every
	// function of the standard set, constants, and inputs that make NaN,
	// infinities, signed zeros and near-zero divisors, bit for bit as one
	// point at a time.
	gp::NodeSet set = standard_xy();
	std::vector<double> xs, ys;
	const double odd[] = {NAN, INFINITY, -INFINITY, 0.0, -0.0, 1e-7, -1e-7, 1e300, -3.5};
	for (int j = 0; j < 70; j++) {
		xs.push_back(j % 4 == 0 ? odd[(j / 4) % 9] : -2 + 0.06 * j);
		ys.push_back(j % 5 == 1 ? odd[(j / 5 + 3) % 9] : std::cos(j));
	}
	const double* cols[2] = {xs.data(), ys.data()};
	std::vector<gp::Tree> trees;
	for (const char* text : {"x", "y", "1.5", "(+ x 2)", "(max x (min y x))", "(iflz x y (sin x))", "(/ x y)"}) {
		gp::Reader r(text, "t");
		trees.push_back(set.parse(r, r.next_token()));
	}
	for (int i = 0; i < 60; i++) {
		trees.push_back(random_tree(set, 5, i, 40));
	}
	long compared = 0;
	for (const gp::Tree& t : trees)
		for (size_t n = 1; n <= xs.size(); n++) {
			std::vector<double> out(n + 1, 42.0);
			gp::evaluate_points(t, cols, 2, n, out.data());
			ASSERT_EQ(out[n], 42.0) << "written past the points";
			for (size_t j = 0; j < n; j++) {
				double in[2] = {xs[j], ys[j]};
				ASSERT_TRUE(same_double(out[j], gp::evaluate(t, in, nullptr))) << "n " << n << " point " << j;
				compared++;
			}
		}
	EXPECT_EQ(compared, long(trees.size()) * 70 * 71 / 2);
}

TEST(FastEval, PointsOfASideEffectingTreeStillEvaluate) {
	gp::NodeSet set = standard_xy();
	set.add_set("Set", "set", "a", 0);
	gp::Reader r("(set a (+ x y))", "t");
	gp::Tree t = set.parse(r, r.next_token());
	ASSERT_TRUE(t.side_effects);
	double xs[3] = {1, 2, 3}, ys[3] = {10, 20, 30}, out[3];
	const double* cols[2] = {xs, ys};
	gp::evaluate_points(t, cols, 2, 3, out);
	EXPECT_EQ(out[0], 11);
	EXPECT_EQ(out[2], 33);
}

gp::Tree parse(const gp::NodeSet& set, const std::string& text) {
	gp::Reader r(text, "t");
	return set.parse(r, r.next_token());
}

TEST(FoldConstants, FoldsInputFreeSubtrees) {
	gp::NodeSet set = standard_xy();
	gp::Tree t = parse(set, "(+ (* 2 3) (- x (/ 1 4)))");
	gp::Tree f = gp::fold_constants(t);
	std::string text;
	set.write(text, f);
	EXPECT_EQ(text, "(+ 6 (- x 0.25))");
}

TEST(FoldConstants, ConstantConditionKeepsOnlyTheBranchTaken) {
	gp::NodeSet set = standard_xy();
	set.add_set("Set", "set", "a", 0);
	gp::Tree t = parse(set, "(iflz (- 1 2) (set a x) (set a y))");
	gp::Tree f = gp::fold_constants(t);
	std::string text;
	set.write(text, f);
	EXPECT_EQ(text, "(set a x)");
	double in[2] = {5, 7}, act[1] = {0};
	EXPECT_EQ(gp::evaluate(f, in, act), 5);
	EXPECT_EQ(act[0], 5);
}

TEST(FoldConstants, SameValuesFewerNodes) {
	gp::NodeSet set = standard_xy();
	size_t before = 0, after = 0;
	for (int i = 0; i < 300; i++) {
		gp::Rng rng(5, 1, std::to_string(i), "t");
		gp::Tree t = gp::full_tree(set, rng, 100);
		gp::Tree f = gp::fold_constants(t);
		before += t.size(), after += f.size();
		EXPECT_LE(f.size(), t.size());
		for (double x : {-0.9, 0.1, 2.5}) {
			double in[2] = {x, x * x};
			ASSERT_TRUE(same_double(gp::evaluate(t, in, nullptr), gp::evaluate(f, in, nullptr))) << "tree " << i;
		}
	}
	EXPECT_LT(after, before);  // random trees hold constant subtrees
}

TEST(FoldConstants, ATreeWithNothingToFoldComesBackAsFixSizesMakesIt) {
	// fold_constants keeps the sizes of a tree it folds nothing in, and says
	// itself whether it has side effects and locals: both as fix_sizes says.
	gp::NodeSet set = standard_xy();
	set.add_set("Set", "set", "a", 0);
	set.add_oscillator("Osc", "osc", 0);
	for (const char* text : {"(+ x (* y x))", "(set a (iflz x y (- y x)))", "(+ (set a x) (osc y x))", "x",
	                         "(+ x (* 2 3))", "(iflz 1 x y)"}) {
		gp::Tree t = parse(set, text);
		t.side_effects = !t.side_effects;  // stale flags the fold must not keep
		gp::Tree f = gp::fold_constants(t);
		gp::Tree fixed = f;
		gp::fix_sizes(fixed);
		ASSERT_EQ(f.size(), fixed.size()) << text;
		for (size_t i = 0; i < f.size(); i++) EXPECT_EQ(f.nodes[i].size, fixed.nodes[i].size) << text << " node " << i;
		EXPECT_EQ(f.side_effects, fixed.side_effects) << text;
		EXPECT_EQ(f.locals, fixed.locals) << text;
	}
	// Locals: a defined node whose argument is used twice stores it.
	gp::define_nodes(set, gp::parse_all("(node twice (args a) (* a a))", "d.sx"), "d.sx");
	gp::Tree e = set.expand(parse(set, "(twice (+ x y))"));
	ASSERT_GT(e.locals, 0);
	gp::Tree f = gp::fold_constants(e);
	EXPECT_EQ(f.locals, e.locals);
	EXPECT_FALSE(f.side_effects);
}

TEST(FixSizes, SizesOfEveryShapeAndTheForestsLeftOver) {
	gp::NodeSet set = standard_xy();
	for (int i = 0; i < 200; i++) {
		gp::Rng rng(6, 2, std::to_string(i), "t");
		gp::Tree t = i % 2 ? gp::full_tree(set, rng, 60) : gp::grow_tree(set, rng, 60);
		gp::Tree u = t;
		for (gp::Node& n : u.nodes) n.size = 0;
		gp::fix_sizes(u);
		for (size_t k = 0; k < t.size(); k++) ASSERT_EQ(u.nodes[k].size, t.nodes[k].size) << "tree " << i;
		// A node's subtree: itself and its children's subtrees, in order.
		for (size_t k = 0; k < t.size(); k++) {
			size_t end = k + 1;
			for (int c = 0; c < t.nodes[k].arity; c++) end += u.nodes[end].size;
			ASSERT_EQ(end - k, u.nodes[k].size);
		}
	}
	gp::Tree forest = parse(set, "x");
	forest.nodes.push_back(forest.nodes[0]);  // two roots: each its own size
	gp::fix_sizes(forest);
	EXPECT_EQ(forest.nodes[0].size, 1u);
	EXPECT_EQ(forest.nodes[1].size, 1u);
	gp::Tree short_of_children = parse(set, "(+ x y)");
	short_of_children.nodes.pop_back();
	EXPECT_THROW(gp::fix_sizes(short_of_children), std::logic_error);
}

TEST(Program, RunsExactlyAsTheTreeEvaluates) {
	gp::NodeSet set = standard_xy();
	int compared = 0;
	size_t nodes = 0, instructions = 0;
	for (int i = 0; i < 400; i++) {
		gp::Tree t = random_tree(set, 6, i, 120);
		gp::Program p = gp::compile(t);
		ASSERT_TRUE(p.pure);
		nodes += t.size(), instructions += p.code.size();
		for (double x : {-2.0, -0.5, 0.0, 1e-7, 0.3, 4.0}) {
			double in[2] = {x, x - 1};
			ASSERT_TRUE(same_double(gp::run(p, in, nullptr), gp::evaluate(t, in, nullptr))) << "tree " << i << " x " << x;
			compared++;
		}
	}
	EXPECT_EQ(compared, 2400);
	EXPECT_LT(instructions, nodes * 3 / 4);  // leaves fused into their parents
}

TEST(Program, DeepTreesUseAStackBigEnough) {
	gp::NodeSet set = standard_xy();
	// (+ (+ (+ ... x) x) x) nested on the second input, so nothing fuses away the depth.
	std::string text = "x";
	for (int i = 0; i < 300; i++) text = "(- (* x y) " + text + ")";
	gp::Tree t = parse(set, text);
	gp::Program p = gp::compile(t);
	double in[2] = {1.5, 2};
	EXPECT_TRUE(same_double(gp::run(p, in, nullptr), gp::evaluate(t, in, nullptr)));
}

TEST(Program, TreesAsDeepAsTheRecursionAndDeeperCompileAlike) {
	// Trees up to some depth are compiled by recursion, deeper ones a frame
	// at a time (program.cc): on either side of the boundary, the same
	// instructions a level, the same stack, the tree's value.
	gp::NodeSet set = standard_xy();
	double in[2] = {0.3, -1.25};
	for (int levels : {1, 50, 198, 199, 200, 201, 202, 260, 1000}) {
		std::string chain = "x", sines = "x";
		for (int i = 0; i < levels; i++) chain = "(- (* x y) " + chain + ")", sines = "(sin " + sines + ")";
		const gp::Tree a = parse(set, chain), b = parse(set, sines);
		const gp::Program pa = gp::compile(a), pb = gp::compile(b);
		EXPECT_EQ(pa.code.size(), size_t(2 * levels)) << levels;  // x * y as one, then the subtraction
		EXPECT_EQ(pa.depth, levels == 1 ? 1u : 2u) << levels;  // the chain below, then x * y on it
		EXPECT_EQ(pb.code.size(), size_t(levels + 1)) << levels;
		EXPECT_EQ(pb.depth, 1u) << levels;
		EXPECT_TRUE(same_double(gp::run(pa, in, nullptr), gp::evaluate(a, in, nullptr))) << levels;
		EXPECT_TRUE(same_double(gp::run(pb, in, nullptr), gp::evaluate(b, in, nullptr))) << levels;
	}
}

TEST(Program, SideEffectsRunAsTheTree) {
	gp::NodeSet set = standard_xy();
	set.add_set("Set", "set", "a", 0);
	gp::Tree t = parse(set, "(+ (set a x) (iflz y (set a 1) (set a 2)))");
	gp::Program p = gp::compile(t);
	EXPECT_FALSE(p.pure);
	double in[2] = {3, -1}, act[1] = {0};
	EXPECT_EQ(gp::run(p, in, act), 4);
	EXPECT_EQ(act[0], 4);  // 3, then only the branch taken
}

TEST(Program, TwoLanesGiveEachLaneItsOwnRun) {
	// Random trees on two different inputs, so Iflz conditions agree on
	// some steps and part on others (then each lane finishes its branch
	// alone and they go on together): each lane bit for bit its own run.
	gp::NodeSet set = standard_xy();
	const double xs[] = {-2.0, -0.5, -0.0, 0.0, 1e-7, 0.3, 4.0, NAN, INFINITY};
	int parted = 0;
	for (int i = 0; i < 400; i++) {
		gp::Tree t = random_tree(set, 7, i, 120);
		gp::Program p = gp::compile(t);
		ASSERT_TRUE(p.lanes);
		for (double x0 : xs)
			for (double x1 : {-x0, x0, 1 - x0}) {
				double in0[2] = {x0, x0 - 1}, in1[2] = {x1, 0.5 * x1};
				double v[2];
				gp::run2(p, in0, in1, nullptr, v);
				ASSERT_TRUE(same_double(v[0], gp::run(p, in0, nullptr))) << "tree " << i << " x " << x0;
				ASSERT_TRUE(same_double(v[1], gp::run(p, in1, nullptr))) << "tree " << i << " x " << x1;
			}
	}
	// Nested Iflz parting at every level, and a stack deeper than the small one.
	gp::Tree nested = parse(set, "(+ (iflz x (iflz y (* x y) (- x y)) (iflz y (sin x) (max x y))) (iflz y 2 (/ x y)))");
	std::string deep = "x";
	for (int i = 0; i < 100; i++) deep = "(- " + deep + " (iflz y x (* x y)))";
	for (const gp::Tree& t : {nested, parse(set, deep)}) {
		// The deep tree repeats its Iflz, which sharing (share.cc) would
		// read from a local, leaving no depth.
		gp::Program p = gp::compile(t, false);
		if (t.size() > 100) {
			EXPECT_GT(p.depth, 64u);
		}
		for (double x0 : {-1.0, 1.0})
			for (double y0 : {-1.0, 1.0})
				for (double x1 : {-1.0, 1.0})
					for (double y1 : {-1.0, 1.0}) {
						double in0[2] = {x0, y0 * 0.5}, in1[2] = {x1 * 1.5, y1}, v[2];
						gp::run2(p, in0, in1, nullptr, v);
						EXPECT_TRUE(same_double(v[0], gp::evaluate(t, in0, nullptr)));
						EXPECT_TRUE(same_double(v[1], gp::evaluate(t, in1, nullptr)));
						parted += (x0 < 0) != (x1 < 0) || (y0 < 0) != (y1 < 0);
					}
	}
	EXPECT_GT(parted, 0);
}

TEST(Program, TwoLanesOfASideEffectingTreeRunAsTwoTrees) {
	gp::NodeSet set = standard_xy();
	set.add_set("Set", "set", "a", 0);
	gp::Program p = gp::compile(parse(set, "(+ (set a x) y)"));
	EXPECT_FALSE(p.lanes);
	double in0[2] = {3, -1}, in1[2] = {5, 1}, act[1] = {0}, v[2];
	gp::run2(p, in0, in1, act, v);
	EXPECT_EQ(v[0], 2);
	EXPECT_EQ(v[1], 6);
	EXPECT_EQ(act[0], 8);  // both lanes' set, in order
}

TEST(Program, AFunctionOfTwoLeavesIsOneInstruction) {
	// Two inputs, an input and a constant, a constant and an input: one
	// instruction each, with the tree's value (near-zero and zero divisors,
	// NaN and signed zeros among the inputs), alone and in both lanes.
	gp::NodeSet set = standard_xy();
	const double odd[] = {-2.5, -0.0, 0.0, 1e-7, 3.0, NAN, INFINITY};
	int compiled = 0;
	for (const char* f : {"+", "-", "*", "/", "max", "min", "fmod"})
		for (const char* args : {"x y", "x 0.5", "-1.5 y", "y 1e-7"}) {
			std::string text = std::string("(") + f + " " + args + ")";
			gp::Tree t = parse(set, text);
			gp::Program p = gp::compile(t);
			ASSERT_EQ(p.code.size(), 1u) << text;
			compiled++;
			for (double x : odd)
				for (double y : odd) {
					double in0[2] = {x, y}, in1[2] = {y, x}, v[2];
					ASSERT_TRUE(same_double(gp::run(p, in0, nullptr), gp::evaluate(t, in0, nullptr))) << text;
					gp::run2(p, in0, in1, nullptr, v);
					ASSERT_TRUE(same_double(v[0], gp::evaluate(t, in0, nullptr))) << text;
					ASSERT_TRUE(same_double(v[1], gp::evaluate(t, in1, nullptr))) << text;
				}
		}
	EXPECT_EQ(compiled, 28);
	// Inside a tree: (* (+ x y) (- 2 x)) is three instructions, not five.
	EXPECT_EQ(gp::compile(parse(set, "(* (+ x y) (- 2 x))")).code.size(), 3u);
}

TEST(Program, OscillatorsAndIflzOnAnInputRunAsTheTreeEvaluates) {
	// (osc PERIOD PHASE) ends in one instruction (sin (* 2pi (+ X offset)))
	// and an Iflz on an input needs no push of it; random trees with both,
	// run and run2 against the tree's own evaluation, bit for bit.
	gp::NodeSet set = standard_xy();
	set.add_oscillator("Osc", "osc", 2);  // clock in slot 2, phase offset in 3
	EXPECT_EQ(gp::compile(parse(set, "(osc x y)")).code.size(), 3u);  // x/y, + phase, the wave
	EXPECT_EQ(gp::compile(parse(set, "(iflz x 1 (- y 2))")).code.size(), 4u);  // branch, 1, jump, y - 2
	int compared = 0;
	for (int i = 0; i < 300; i++) {
		gp::Tree t = random_tree(set, 8, i, 100);
		gp::Program p = gp::compile(t);
		ASSERT_TRUE(p.lanes);
		for (double x : {-1.5, -0.0, 0.4, 2.0}) {
			double in0[4] = {x, 1 - x, 0.37, 0}, in1[4] = {-x, 0.5 * x, 0.37, 0.5}, v[2];
			ASSERT_TRUE(same_double(gp::run(p, in0, nullptr), gp::evaluate(t, in0, nullptr))) << "tree " << i;
			gp::run2(p, in0, in1, nullptr, v);
			ASSERT_TRUE(same_double(v[0], gp::evaluate(t, in0, nullptr))) << "tree " << i;
			ASSERT_TRUE(same_double(v[1], gp::evaluate(t, in1, nullptr))) << "tree " << i;
			compared++;
		}
	}
	EXPECT_EQ(compared, 1200);
}

TEST(Program, ItsTreeIsTheFoldedTreeWhetherOrNotAnythingFolds) {
	// compile folds trees its own way (program.cc): node for node, sizes
	// and constants' bits, side effects and locals, what fold_constants
	// makes, for trees with and without constant subtrees, Iflz on a
	// constant (nested, and hiding a Set or a Store), oscillators, Set nodes,
	// locals, folds deeper than its recursion goes.
	gp::NodeSet set = standard_xy();
	set.add_set("Set", "set", "a", 0);
	set.add_oscillator("Osc", "osc", 2);
	gp::define_nodes(set, gp::parse_all("(node twice (args a) (* a a))", "d.sx"), "d.sx");
	std::vector<gp::Tree> trees;
	for (const char* text : {"x", "3", "(+ x (* y x))", "(+ x (* 2 3))", "(iflz 1 x y)", "(iflz x 1 y)", "(iflz (- 2 3) x y)",
	                         "(iflz -1 (iflz 2 x (+ y 1)) (set a x))", "(+ y (iflz 1 (set a x) (* (+ 1 2) y)))",
	                         "(iflz 1 (twice x) y)", "(* (fmod 1 0) (iflz (sin 7) (max x 2) (min 3 (cos 4))))",
	                         "(osc x y)", "(+ (osc (* 2 3) y) (- 1 1))", "(set a (iflz x y (- y x)))", "(set a 2)",
	                         "(* x (twice (+ x y)))", "(twice 2)"})
		trees.push_back(set.expand(parse(set, text)));
	for (int levels : {150, 199, 200, 201, 300}) {
		std::string text = "(+ 1 2)";
		for (int i = 0; i < levels; i++) text = "(- x " + text + ")";
		trees.push_back(parse(set, text));
	}
	for (int i = 0; i < 400; i++) trees.push_back(set.expand(random_tree(set, 12, i, 1 + i % 150)));
	int unfolded = 0, folded = 0;
	for (const gp::Tree& t : trees) {
		const gp::Tree f = gp::fold_constants(t);
		const gp::Program p = gp::compile(t, false);
		ASSERT_EQ(p.tree.size(), f.size());
		for (size_t i = 0; i < f.size(); i++) {
			const gp::Node &a = p.tree.nodes[i], &b = f.nodes[i];
			ASSERT_TRUE(a.op == b.op && a.arity == b.arity && a.index == b.index && a.size == b.size &&
			            bits(a.value) == bits(b.value))
			    << "tree " << &t - trees.data() << " node " << i;
		}
		ASSERT_EQ(p.tree.side_effects, f.side_effects) << "tree " << &t - trees.data();
		ASSERT_EQ(p.tree.locals, f.locals) << "tree " << &t - trees.data();
		(f.size() == t.size() ? unfolded : folded)++;
	}
	EXPECT_GT(unfolded, 50);
	EXPECT_GT(folded, 50);
}

}  // namespace

// Machine code a kept Program may still point at from its last compile.
static double planted_native(const double*) { return 0; }
static gp::Pair planted_native2(const gp::Pair*) { return gp::Pair{0, 0}; }

TEST(Program, CompiledIntoAKeptProgramAsAfresh) {
	// An evaluator compiles each individual's trees into the Programs it
	// keeps: the same program as a fresh compile whatever was compiled there
	// before (pure or not, larger or smaller, paired and native pointers
	// set), and no allocation once the storage is big enough.
	gp::NodeSet set = standard_xy();
	set.add_set("SetA", "set", "a", 0);
	std::vector<gp::Tree> trees;
	for (int i = 0; i < 200; i++) trees.push_back(random_tree(set, 11, i, 1 + i % 120));
	trees.push_back(parse(set, "(+ (set a x) y)"));
	trees.push_back(parse(set, "(* 2 3)"));
	gp::Program kept;
	for (const gp::Tree& t : trees) {
		kept.paired = true;
		kept.native = &planted_native;
		kept.native2 = &planted_native2;
		gp::compile(t, kept);
		const gp::Program fresh = gp::compile(t);
		ASSERT_EQ(kept.tree, fresh.tree);
		ASSERT_EQ(kept.tree.side_effects, fresh.tree.side_effects);
		ASSERT_EQ(kept.tree.locals, fresh.tree.locals);
		ASSERT_EQ(kept.code.size(), fresh.code.size());
		for (size_t k = 0; k < kept.code.size(); k++) {
			const gp::Instruction &a = kept.code[k], &b = fresh.code[k];
			ASSERT_TRUE(a.code == b.code && a.index == b.index && a.target == b.target && bits(a.value) == bits(b.value));
		}
		ASSERT_EQ(kept.pure, fresh.pure);
		ASSERT_EQ(kept.depth, fresh.depth);
		ASSERT_EQ(kept.locals, fresh.locals);
		ASSERT_EQ(kept.lanes, fresh.lanes);
		ASSERT_FALSE(kept.paired);
		ASSERT_EQ(kept.native, nullptr);
		ASSERT_EQ(kept.native2, nullptr);
	}
	// Compiled again after the largest, no tree moves its storage.
	const gp::Node* const nodes = kept.tree.nodes.data();
	const gp::Instruction* const code = kept.code.data();
	ASSERT_NE(code, nullptr);
	for (const gp::Tree& t : trees) {
		gp::compile(t, kept);
		ASSERT_EQ(kept.tree.nodes.data(), nodes);
		ASSERT_EQ(kept.code.data(), code);
	}
}
