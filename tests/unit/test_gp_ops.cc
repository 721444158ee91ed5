// Tree generation (grow, full, the ramp) and the genetic operators
// (lib/gp/ops.cc): crossover and the four mutations of the thesis, all within
// a node limit; with ADFs, one branch bred at a time and no ADF split.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "gp/config.hpp"
#include "gp/evolve.hpp"
#include "gp/ops.hpp"
#include "gp/problem.hpp"
#include "gp/tree.hpp"
#include "gp_fixture.hpp"

using namespace gp;

namespace {


// Checks the prefix array is one complete tree with correct sizes and only
// kinds the set has switched on.
::testing::AssertionResult well_formed(const Tree& t, const NodeSet& set, size_t limit) {
	if (t.size() == 0) return ::testing::AssertionFailure() << "empty tree";
	if (t.size() > limit) return ::testing::AssertionFailure() << t.size() << " nodes, over " << limit;
	long pending = 1;
	for (size_t i = 0; i < t.size(); i++) {
		if (pending <= 0) return ::testing::AssertionFailure() << "nodes after the tree ends at " << i;
		pending += t.nodes[i].arity - 1;
		const NodeKind* k = set.kind_of(t.nodes[i]);
		if (!k || !k->enabled || k->arity != t.nodes[i].arity)
			return ::testing::AssertionFailure() << "node " << i << " is not an enabled kind";
	}
	if (pending != 0) return ::testing::AssertionFailure() << "tree is not complete";
	Tree copy = t;
	fix_sizes(copy);
	for (size_t i = 0; i < t.size(); i++)
		if (copy.nodes[i].size != t.nodes[i].size) return ::testing::AssertionFailure() << "wrong size at " << i;
	return ::testing::AssertionSuccess();
}

// Node identity for structure checks: (op, index, value).
using Key = std::tuple<int, int, double>;
Key key(const Node& n) { return Key(int(n.op), n.index, n.op == Op::Const ? n.value : 0.0); }
std::multiset<Key> keys(const Tree& t) {
	std::multiset<Key> s;
	for (const Node& n : t.nodes) s.insert(key(n));
	return s;
}

// Gives every node its own tag (in `index`) so that where a node went can
// be followed; the tree stays structurally the same.
Tree tagged(Tree t, int base) {
	for (size_t i = 0; i < t.size(); i++) {
		t.nodes[i].index = uint16_t(base + i);
		if (t.nodes[i].op == Op::Input) t.nodes[i].op = Op::Const;  // inputs are known by index
		if (t.nodes[i].op == Op::Const) t.nodes[i].value = base + i;
	}
	return t;
}

std::vector<uint16_t> tags(const Tree& t, size_t from, size_t count) {
	std::vector<uint16_t> v;
	for (size_t i = from; i < from + count; i++) v.push_back(t.nodes[i].index);
	return v;
}

std::vector<int> arities(const Tree& t) {
	std::vector<int> v;
	for (const Node& n : t.nodes) v.push_back(n.arity);
	return v;
}

size_t functions_in(const Tree& t) {
	size_t n = 0;
	for (const Node& x : t.nodes) n += x.arity > 0;
	return n;
}

// A problem for init_population: the standard set with inputs x and y.
class XYProblem : public Problem {
public:
	NodeSet set = standard_xy();
	std::vector<std::string> names{"f"};
	const NodeSet& nodes() const override { return set; }
	std::vector<std::string> controller_names() const override { return names; }
	std::vector<std::string> term_names() const override { return {"error"}; }
	std::unique_ptr<Evaluator> make_evaluator() const override { return nullptr; }
};

}  // namespace

// ---------------------------------------------------------------------------
// Grow and full

TEST(Grow, RespectsTheLimitOverManySeeds) {
	NodeSet set = standard_xy();
	for (int limit : {1, 2, 3, 4, 7, 20, 100, 150}) {
		size_t biggest = 0;
		for (uint64_t seed = 0; seed < 300; seed++) {
			Rng rng(seed, 1, "grow", std::to_string(limit));
			Tree t = grow_tree(set, rng, limit);
			ASSERT_TRUE(well_formed(t, set, size_t(limit))) << "limit " << limit << " seed " << seed;
			biggest = std::max(biggest, t.size());
		}
		if (limit >= 3) {
			EXPECT_GT(biggest, 1u) << "limit " << limit;
		}
	}
}

TEST(Grow, UsesOnlyEnabledKinds) {
	NodeSet set = standard_xy();
	for (const char* off : {"Sin", "Cos", "Iflz", "Const"}) set.enable(off, false);
	for (uint64_t seed = 0; seed < 200; seed++) {
		Rng rng(seed);
		Tree t = grow_tree(set, rng, 50);
		ASSERT_TRUE(well_formed(t, set, 50));
		for (const Node& n : t.nodes) {
			ASSERT_NE(n.op, Op::Sin);
			ASSERT_NE(n.op, Op::Iflz);
			ASSERT_NE(n.op, Op::Const);
		}
	}
}

TEST(Full, ReachesTheLimitExactlyWithUnaryFunctions) {
	NodeSet set = standard_xy();
	for (int limit : {1, 2, 3, 10, 57, 150})
		for (uint64_t seed = 0; seed < 200; seed++) {
			Rng rng(seed, 2, "full", std::to_string(limit));
			Tree t = full_tree(set, rng, limit);
			ASSERT_TRUE(well_formed(t, set, size_t(limit)));
			ASSERT_EQ(t.size(), size_t(limit)) << "seed " << seed;
		}
}

TEST(Full, EndsWithinTheSmallestArityOfTheLimit) {
	NodeSet binary = standard_xy();
	binary.enable("Sin", false), binary.enable("Cos", false);
	NodeSet ternary = standard_xy();
	for (const char* off : {"Add", "Sub", "Mul", "Div", "Sin", "Cos", "Max", "Min", "Fmod"}) ternary.enable(off, false);
	ASSERT_EQ(ternary.min_function_arity(), 3);
	for (const NodeSet* set : {&binary, &ternary}) {
		const int m = set->min_function_arity();
		std::set<size_t> seen;
		for (int limit : {3, 10, 31, 100})
			for (uint64_t seed = 0; seed < 200; seed++) {
				Rng rng(seed, 3, "full", std::to_string(limit));
				Tree t = full_tree(*set, rng, limit);
				ASSERT_TRUE(well_formed(t, *set, size_t(limit)));
				ASSERT_GT(int(t.size()) + m, limit) << "arity " << m << " limit " << limit << " size " << t.size();
				if (limit == 100) seen.insert(t.size());
			}
		EXPECT_TRUE(seen.count(100)) << "arity " << m;
	}
}

TEST(Full, OnlyTerminals) {
	NodeSet set;
	set.add_input("Input", "x", "", 0);
	Rng rng(1);
	Tree t = full_tree(set, rng, 50);
	EXPECT_EQ(t.size(), 1u);
}

TEST(Ramp, InitialSizesSpreadFromThreeToTheNodeLimit) {
	XYProblem p;
	Config cfg;
	cfg.set_override("population=200");
	cfg.set_override("nodeLimit=60");
	cfg.set_override("seed=4");
	auto pop = init_population(p, cfg, nullptr);
	ASSERT_EQ(pop.size(), 200u);
	std::vector<size_t> full, grown;
	for (const Individual& ind : pop) {
		ASSERT_EQ(ind.controllers.size(), 1u);
		ASSERT_TRUE(well_formed(ind.controllers[0].tree, p.set, 60));
		if (ind.op == "init-full") full.push_back(ind.node_count());
		else grown.push_back(ind.node_count());
		EXPECT_TRUE(ind.op == "init-full" || ind.op == "init-grow") << ind.op;
	}
	// Half grown, half full.
	EXPECT_EQ(full.size(), 100u);
	EXPECT_EQ(grown.size(), 100u);
	// Full trees reach their ramped limits: evenly from 3 to 60.
	std::sort(full.begin(), full.end());
	EXPECT_EQ(full.front(), 3u);
	EXPECT_EQ(full.back(), 60u);
	int quarter[4] = {0, 0, 0, 0};
	for (size_t s : full) quarter[std::min<size_t>(3, (s - 3) * 4 / 58)]++;
	for (int q : quarter) EXPECT_NEAR(q, 25, 3);
	for (size_t k = 0; k < full.size(); k++) EXPECT_EQ(full[k], size_t(3 + std::llround(57.0 * double(k) / 99))) << k;
	// Grown trees never pass their own limit, so the small ones are small.
	std::sort(grown.begin(), grown.end());
	EXPECT_LE(grown.front(), 3u);
	EXPECT_LE(grown[9], 9u);
}

// ---------------------------------------------------------------------------
// Crossover

TEST(Crossover, SwapsOneSubtreeEachWayWithinTheLimit) {
	NodeSet set = standard_xy();
	int swapped = 0;
	for (uint64_t seed = 0; seed < 1000; seed++) {
		Rng rng(seed, 1, "cross", "");
		int limit = 5 + int(rng.below(40));
		Tree a = tagged(grow_tree(set, rng, limit), 1), b = tagged(grow_tree(set, rng, limit), 1001);
		Tree a0 = a, b0 = b;
		auto before = keys(a);
		for (const Key& k : keys(b)) before.insert(k);
		bool ok = crossover(a, b, rng, limit);
		if (!ok) {
			EXPECT_TRUE(a == a0 && b == b0);
			continue;
		}
		swapped++;
		ASSERT_LE(a.size(), size_t(limit));
		ASSERT_LE(b.size(), size_t(limit));
		ASSERT_EQ(a.size() + b.size(), a0.size() + b0.size());
		auto after = keys(a);
		for (const Key& k : keys(b)) after.insert(k);
		ASSERT_EQ(after, before);
		// a = a0[0, pa) + b0 subtree at pb + a0 after its subtree at pa, and
		// b the other way round.
		size_t pa = 0;
		while (a.nodes[pa].index == a0.nodes[pa].index) pa++;
		size_t pb = 0;
		while (b.nodes[pb].index == b0.nodes[pb].index) pb++;
		size_t sa = a0.nodes[pa].size, sb = b0.nodes[pb].size;
		ASSERT_EQ(tags(a, pa, sb), tags(b0, pb, sb));
		ASSERT_EQ(tags(b, pb, sa), tags(a0, pa, sa));
		ASSERT_EQ(tags(a, pa + sb, a.size() - pa - sb), tags(a0, pa + sa, a0.size() - pa - sa));
		ASSERT_EQ(tags(b, pb + sa, b.size() - pb - sa), tags(b0, pb + sb, b0.size() - pb - sb));
		Tree ua = a, ub = b;
		for (Node& n : ua.nodes) n.index = 0;
		for (Node& n : ub.nodes) n.index = 0;
		ASSERT_TRUE(well_formed(ua, set, size_t(limit)));
		ASSERT_TRUE(well_formed(ub, set, size_t(limit)));
	}
	EXPECT_GT(swapped, 900);
}

TEST(Crossover, FullTreesAtTheLimit) {
	// Trees at the limit can only trade subtrees of equal size; that must
	// still succeed nearly always, or a bloated population stops recombining.
	NodeSet set = standard_xy();
	for (int limit : {30, 150}) {
		int ok = 0;
		for (uint64_t seed = 0; seed < 300; seed++) {
			Rng rng(seed, 2, "cross", "");
			Tree a = full_tree(set, rng, limit), b = full_tree(set, rng, limit);
			ok += crossover(a, b, rng, limit);
			ASSERT_EQ(a.size(), size_t(limit));
			ASSERT_EQ(b.size(), size_t(limit));
		}
		EXPECT_GE(ok, 295) << "limit " << limit;
	}
}

TEST(Crossover, NoFittingPairLeavesTheParentsAlone) {
	NodeSet set = standard_xy();
	Rng rng(3);
	Tree a = full_tree(set, rng, 10), b = full_tree(set, rng, 10);
	Tree a0 = a, b0 = b;
	// Any swap leaves one child with at least 10 nodes.
	EXPECT_FALSE(crossover(a, b, rng, 5));
	EXPECT_TRUE(a == a0);
	EXPECT_TRUE(b == b0);
}

TEST(Crossover, OnlyControllersOfTheSameNameRecombine) {
	NodeSet set;
	set.add_standard();
	set.enable("Const", false);
	const char* inputs[] = {"p", "q", "r", "s"};
	for (int i = 0; i < 4; i++) set.add_input("Input", inputs[i], "", i);
	// Each tree reads only its own input, so mixing is visible.
	auto only = [&](int input, Rng& rng) {
		NodeSet one;
		one.add_standard();
		one.enable("Const", false);
		one.add_input("Input", inputs[input], "", input);
		return grow_tree(one, rng, 25);
	};
	auto inputs_of = [](const Tree& t) {
		std::set<int> s;
		for (const Node& n : t.nodes)
			if (n.op == Op::Input) s.insert(n.index);
		return s;
	};
	int mixed = 0;
	for (uint64_t seed = 0; seed < 300; seed++) {
		Rng rng(seed);
		Individual a, b;
		// Same names in a different order, and one name each of their own.
		a.controllers = {{"knee", only(0, rng)}, {"hip", only(1, rng)}, {"elbow", only(3, rng)}};
		b.controllers = {{"hip", only(2, rng)}, {"knee", only(3, rng)}, {"wrist", only(0, rng)}};
		Individual a0 = a, b0 = b;
		if (!crossover_individuals(a, b, rng, 40, NodeSet())) continue;
		EXPECT_TRUE(a.controller("elbow")->tree == a0.controller("elbow")->tree);
		EXPECT_TRUE(b.controller("wrist")->tree == b0.controller("wrist")->tree);
		EXPECT_EQ(a.controllers[0].name, "knee");  // order and names kept
		EXPECT_EQ(b.controllers[0].name, "hip");
		for (int i : inputs_of(a.controller("knee")->tree)) EXPECT_TRUE(i == 0 || i == 3);
		for (int i : inputs_of(b.controller("knee")->tree)) EXPECT_TRUE(i == 0 || i == 3);
		for (int i : inputs_of(a.controller("hip")->tree)) EXPECT_TRUE(i == 1 || i == 2);
		for (int i : inputs_of(b.controller("hip")->tree)) EXPECT_TRUE(i == 1 || i == 2);
		// One controller pair changed, the other pair did not.
		bool knee = !(a.controller("knee")->tree == a0.controller("knee")->tree);
		bool hip = !(a.controller("hip")->tree == a0.controller("hip")->tree);
		EXPECT_NE(knee, hip);
		mixed++;
	}
	EXPECT_GT(mixed, 250);
}

TEST(Crossover, NoSharedControllerName) {
	NodeSet set = standard_xy();
	Rng rng(8);
	Individual a, b;
	a.controllers = {{"left", grow_tree(set, rng, 10)}};
	b.controllers = {{"right", grow_tree(set, rng, 10)}};
	Individual a0 = a, b0 = b;
	EXPECT_FALSE(crossover_individuals(a, b, rng, 10, set));
	EXPECT_TRUE(a.controllers[0].tree == a0.controllers[0].tree);
	EXPECT_TRUE(b.controllers[0].tree == b0.controllers[0].tree);
}

// ---------------------------------------------------------------------------
// Mutations

TEST(Mutation, Names) {
	EXPECT_STREQ(mutation_name(Mutation::Grow), "grow");
	EXPECT_STREQ(mutation_name(Mutation::Shrink), "shrink");
	EXPECT_STREQ(mutation_name(Mutation::Switch), "switch");
	EXPECT_STREQ(mutation_name(Mutation::Cycle), "cycle");
}

TEST(Mutation, GrowReplacesOneTerminalWithANewBranch) {
	NodeSet set = standard_xy();
	int applied = 0;
	for (uint64_t seed = 0; seed < 500; seed++) {
		Rng rng(seed, 1, "mut", "grow");
		Tree t0 = tagged(grow_tree(set, rng, 20), 1000);
		Tree t = t0;
		if (!mutate(t, Mutation::Grow, set, rng, 30)) {
			EXPECT_TRUE(t == t0);
			continue;
		}
		applied++;
		ASSERT_LE(t.size(), 30u);
		ASSERT_GE(t.size(), t0.size() + 1);
		size_t p = 0;
		while (t.nodes[p].index == t0.nodes[p].index) p++;
		ASSERT_EQ(t0.nodes[p].arity, 0) << "the point was a terminal";
		size_t grown = t.size() - t0.size() + 1;
		ASSERT_GT(t.nodes[p].arity, 0) << "the new branch starts with a function";
		ASSERT_EQ(t.nodes[p].size, grown);
		ASSERT_EQ(tags(t, 0, p), tags(t0, 0, p));
		ASSERT_EQ(tags(t, p + grown, t.size() - p - grown), tags(t0, p + 1, t0.size() - p - 1));
		Tree branch;
		branch.nodes.assign(t.nodes.begin() + long(p), t.nodes.begin() + long(p + grown));
		ASSERT_TRUE(well_formed(branch, set, 30));
	}
	EXPECT_GT(applied, 450);
}

TEST(Mutation, GrowDoesNotApplyAtTheLimit) {
	NodeSet set = standard_xy();
	Rng rng(2);
	Tree t = full_tree(set, rng, 25), t0 = t;
	EXPECT_FALSE(mutate(t, Mutation::Grow, set, rng, 25));
	EXPECT_TRUE(t == t0);
}

TEST(Mutation, ShrinkReplacesABranchWithATerminal) {
	NodeSet set = standard_xy();
	int applied = 0;
	for (uint64_t seed = 0; seed < 500; seed++) {
		Rng rng(seed, 1, "mut", "shrink");
		Tree t0 = tagged(grow_tree(set, rng, 30), 1000);
		Tree t = t0;
		if (!mutate(t, Mutation::Shrink, set, rng, 30)) {
			EXPECT_EQ(functions_in(t0), 0u);
			EXPECT_TRUE(t == t0);
			continue;
		}
		applied++;
		ASSERT_LT(t.size(), t0.size());
		ASSERT_LT(functions_in(t), functions_in(t0));
		size_t p = 0;
		while (p < t.size() && t.nodes[p].index == t0.nodes[p].index) p++;
		// The new leaf has index 0 (a fresh node); the removed branch was a function's.
		ASSERT_LT(p, t.size());
		ASSERT_EQ(t.nodes[p].arity, 0);
		ASSERT_GT(t0.nodes[p].arity, 0);
		size_t removed = t0.nodes[p].size;
		ASSERT_EQ(t.size(), t0.size() - removed + 1);
		ASSERT_EQ(tags(t, p + 1, t.size() - p - 1), tags(t0, p + removed, t0.size() - p - removed));
	}
	EXPECT_GT(applied, 300);
}

TEST(Mutation, ShrinkNeedsAFunction) {
	NodeSet set = standard_xy();
	Rng rng(1);
	Tree t;
	t.nodes.push_back(Node{Op::Input, 0, 0, 1, 0});
	EXPECT_FALSE(mutate(t, Mutation::Shrink, set, rng, 10));
	EXPECT_EQ(t.size(), 1u);
}

TEST(Mutation, SwitchSwapsTwoDisjointSubtrees) {
	NodeSet set = standard_xy();
	int applied = 0;
	for (uint64_t seed = 0; seed < 500; seed++) {
		Rng rng(seed, 1, "mut", "switch");
		Tree t0 = tagged(full_tree(set, rng, 3 + int(rng.below(25))), 1);
		Tree t = t0;
		if (!mutate(t, Mutation::Switch, set, rng, 30)) {
			EXPECT_TRUE(t == t0);
			continue;
		}
		applied++;
		ASSERT_EQ(t.size(), t0.size());
		ASSERT_EQ(keys(t), keys(t0));  // the same nodes, moved
		ASSERT_FALSE(t == t0);
		// Some disjoint i < j explain the result exactly.
		bool explained = false;
		size_t n = t0.size();
		for (size_t i = 0; i < n && !explained; i++)
			for (size_t j = i + t0.nodes[i].size; j < n && !explained; j++) {
				size_t si = t0.nodes[i].size, sj = t0.nodes[j].size;
				std::vector<uint16_t> want = tags(t0, 0, i);
				for (auto part : {tags(t0, j, sj), tags(t0, i + si, j - i - si), tags(t0, i, si), tags(t0, j + sj, n - j - sj)})
					want.insert(want.end(), part.begin(), part.end());
				explained = want == tags(t, 0, n);
			}
		ASSERT_TRUE(explained) << "seed " << seed;
	}
	EXPECT_GT(applied, 300);
}

TEST(Mutation, SwitchNeedsTwoDisjointSubtrees) {
	NodeSet set = standard_xy();
	Rng rng(1);
	Tree chain;  // (sin (cos x)): every pair of nodes nests
	chain.nodes = {Node{Op::Sin, 1, 0, 0, 0}, Node{Op::Cos, 1, 0, 0, 0}, Node{Op::Input, 0, 0, 0, 0}};
	fix_sizes(chain);
	Tree c0 = chain;
	EXPECT_FALSE(mutate(chain, Mutation::Switch, set, rng, 10));
	EXPECT_TRUE(chain == c0);
}

TEST(Mutation, CycleKeepsTheShape) {
	NodeSet set = standard_xy();
	int applied = 0;
	for (uint64_t seed = 0; seed < 500; seed++) {
		Rng rng(seed, 1, "mut", "cycle");
		Tree t0 = grow_tree(set, rng, 30);
		Tree t = t0;
		if (!mutate(t, Mutation::Cycle, set, rng, 30)) continue;
		applied++;
		ASSERT_EQ(arities(t), arities(t0));
		ASSERT_TRUE(well_formed(t, set, 30));
		for (size_t i = 0; i < t.size(); i++) ASSERT_EQ(t.nodes[i].size, t0.nodes[i].size);
		// Exactly one node changed: to another kind, or a constant to a fresh value.
		int changed = 0;
		for (size_t i = 0; i < t.size(); i++)
			if (key(t.nodes[i]) != key(t0.nodes[i])) {
				changed++;
				bool both_const = t.nodes[i].op == Op::Const && t0.nodes[i].op == Op::Const;
				EXPECT_TRUE(both_const || set.kind_of(t.nodes[i]) != set.kind_of(t0.nodes[i]));
			}
		ASSERT_EQ(changed, 1) << "seed " << seed;
	}
	EXPECT_GT(applied, 450);
}

TEST(Mutation, CycleNeedsAnotherKindOfTheSameArity) {
	NodeSet set;
	set.add_standard();
	for (const char* off : {"Sub", "Mul", "Div", "Iflz", "Sin", "Cos", "Max", "Min", "Fmod", "Const"}) set.enable(off, false);
	set.add_input("Input", "x", "", 0);
	Rng rng(1);
	Tree t;  // (+ x x): no other binary function, no other terminal
	t.nodes = {Node{Op::Add, 2, 0, 0, 0}, Node{Op::Input, 0, 0, 0, 0}, Node{Op::Input, 0, 0, 0, 0}};
	fix_sizes(t);
	for (int i = 0; i < 20; i++) EXPECT_FALSE(mutate(t, Mutation::Cycle, set, rng, 10));
}

TEST(Mutation, CycleIntoASetNodeActuates) {
	// A pure tree that cycles a one-input function into a Set node must
	// evaluate the new side effect.
	NodeSet set = standard_xy();
	set.add_set("Set", "set", "a", 0);
	int became_set = 0;
	for (uint64_t seed = 0; seed < 200; seed++) {
		Rng rng(seed);
		Tree t;
		t.nodes = {Node{Op::Sin, 1, 0, 0, 0}, Node{Op::Input, 0, 0, 0, 0}};
		fix_sizes(t);
		if (!mutate(t, Mutation::Cycle, set, rng, 10) || t.nodes[0].op != Op::Set) continue;
		became_set++;
		double in[2] = {0.75, 0}, act[1] = {0};
		EXPECT_EQ(evaluate(t, in, act), 0.75);
		EXPECT_EQ(act[0], 0.75);
	}
	EXPECT_GT(became_set, 20);
}

TEST(Mutation, AnyReportsTheOneUsed) {
	NodeSet set = standard_xy();
	std::map<Mutation, int> used;
	for (uint64_t seed = 0; seed < 400; seed++) {
		Rng rng(seed);
		Tree t = grow_tree(set, rng, 20), t0 = t;
		Mutation m;
		ASSERT_TRUE(mutate_any(t, set, rng, 30, &m));
		used[m]++;
		ASSERT_TRUE(well_formed(t, set, 30));
		if (m == Mutation::Grow) {
			ASSERT_GT(t.size(), t0.size());
		} else if (m == Mutation::Shrink) {
			ASSERT_LT(t.size(), t0.size());
		} else {
			ASSERT_EQ(t.size(), t0.size());
		}
	}
	for (Mutation m : {Mutation::Grow, Mutation::Shrink, Mutation::Switch, Mutation::Cycle})
		EXPECT_GT(used[m], 50) << mutation_name(m);
}

TEST(Mutation, IndividualChangesOneController) {
	NodeSet set = standard_xy();
	for (uint64_t seed = 0; seed < 200; seed++) {
		Rng rng(seed);
		Individual ind = random_individual(set, {"a", "b", "c"}, rng, 15, true);
		Individual before = ind;
		std::string op;
		ASSERT_TRUE(mutate_individual(ind, set, rng, 30, &op));
		EXPECT_TRUE(op == "grow" || op == "shrink" || op == "switch" || op == "cycle") << op;
		int changed = 0;
		for (size_t c = 0; c < 3; c++) changed += !(ind.controllers[c].tree == before.controllers[c].tree);
		// A switch of two equal subtrees changes nothing visible.
		EXPECT_EQ(changed, op == "switch" ? changed & 1 : 1) << op;
		EXPECT_LE(changed, 1);
	}
}

TEST(RandomIndividual, OneTreePerControllerInOrder) {
	NodeSet set = standard_xy();
	Rng rng(11);
	Individual g = random_individual(set, {"knee.l", "hip.l.x"}, rng, 40, false);
	EXPECT_EQ(g.op, "init-grow");
	ASSERT_EQ(g.controllers.size(), 2u);
	EXPECT_EQ(g.controllers[0].name, "knee.l");
	EXPECT_EQ(g.controllers[1].name, "hip.l.x");
	for (const Controller& c : g.controllers) EXPECT_TRUE(well_formed(c.tree, set, 40));
	Individual f = random_individual(set, {"knee.l", "hip.l.x"}, rng, 40, true);
	EXPECT_EQ(f.op, "init-full");
	for (const Controller& c : f.controllers) EXPECT_EQ(c.tree.size(), 40u);
}

// ---------------------------------------------------------------------------
// ADFs

TEST(Adf, BreedingKeepsThemWhole) {
	NodeSet s = adf_xy(2, 2, 12);
	int crossed_adf = 0, crossed_ctl = 0, mutated_adf = 0;
	for (uint64_t seed = 0; seed < 400; seed++) {
		gp::Rng rng(seed);
		// adf0 bodies read only x, adf1 only y: a body that crosses with
		// the other ADF would show the other input.
		auto make = [&](const char* id, const char* ctl) {
			Individual i = adf_record(s, std::string("(ind (id ") + id + ") (adf (adf0 (+ x (* a0 x))) (adf1 (- y (* a1 y)))) " + ctl + ")");
			for (int k = 0; k < 2; k++) {
				gp::Mutation m;
				gp::mutate_any(i.adfs[size_t(k)].tree, s.adf_scope(), rng, s.adf_limit(), &m);
			}
			// Keep each ADF's input apart.
			for (gp::Node& n : i.adfs[0].tree.nodes)
				if (n.op == Op::Input) n.index = 0;
			for (gp::Node& n : i.adfs[1].tree.nodes)
				if (n.op == Op::Input) n.index = 1;
			return i;
		};
		Individual a = make("a", "(ctl (f (adf0 x y)) (g (adf1 y x)))");
		Individual b = make("b", "(ctl (f (sin (adf1 (* x y) (cos y)))) (g (- (adf0 x x) (adf1 (+ y y) y))))");
		Individual a0 = a, b0 = b;
		if (seed % 2 == 0) {
			if (!gp::crossover_individuals(a, b, rng, 30, s)) continue;
		} else {
			std::string op;
			if (!gp::mutate_individual(a, s, rng, 30, &op)) continue;
		}
		for (const Individual* ind : {&a, &b}) {
			ASSERT_EQ(ind->adfs.size(), 2u);
			EXPECT_EQ(ind->adfs[0].name, "adf0");
			for (int k = 0; k < 2; k++) {
				const Tree& t = ind->adfs[size_t(k)].tree;
				EXPECT_LE(t.size(), 12u);
				EXPECT_FALSE(has_op(t, Op::Call));
				if (seed % 2 == 0)
					for (const gp::Node& n : t.nodes)
						if (n.op == Op::Input) {
							EXPECT_EQ(n.index, k) << "adf" << k << " crossed with another ADF";
						}
			}
			for (const gp::Controller& c : ind->controllers) {
				EXPECT_FALSE(has_op(c.tree, Op::Arg));
				EXPECT_LE(c.tree.size(), 30u);
			}
			// Whatever changed, the record reads back as it is written.
			Individual copy = *ind;
			copy.id = "c";
			EXPECT_EQ(adf_text(s, adf_record(s, adf_text(s, copy))), adf_text(s, copy));
		}
		bool adf_changed = !(a.adfs[0].tree == a0.adfs[0].tree) || !(a.adfs[1].tree == a0.adfs[1].tree);
		bool ctl_changed = !(a.controllers[0].tree == a0.controllers[0].tree) ||
		                   !(a.controllers[1].tree == a0.controllers[1].tree);
		EXPECT_FALSE(adf_changed && ctl_changed) << "one branch per operation";
		if (seed % 2 == 0) {
			crossed_adf += adf_changed;
			crossed_ctl += ctl_changed;
		} else {
			mutated_adf += adf_changed;
		}
	}
	EXPECT_GT(crossed_adf, 50);
	EXPECT_GT(crossed_ctl, 50);
	EXPECT_GT(mutated_adf, 30);
}

TEST(Adf, DeterministicDraws) {
	NodeSet s = adf_xy();
	gp::Rng r1(11), r2(11);
	Individual a = gp::random_individual(s, {"f"}, r1, 25, true);
	Individual b = gp::random_individual(s, {"f"}, r2, 25, true);
	EXPECT_EQ(adf_text(s, a), adf_text(s, b));
}

// ---------------------------------------------------------------------------
// Constant mutation

TEST(ConstantMutation, ChangesOnlyOneToFourConstants) {
	NodeSet set = standard_xy();
	int with_consts = 0;
	std::map<int, int> changed_counts;
	for (uint64_t seed = 0; seed < 300; seed++) {
		Rng rng(seed);
		Individual ind = random_individual(set, {"a", "b"}, rng, 25, true);
		ind.ctl_text = " (ctl stale)";  // as a reader that kept the text would leave it
		Individual before = ind;
		size_t consts = 0;
		for (const Controller& c : ind.controllers)
			for (const Node& n : c.tree.nodes) consts += n.op == Op::Const;
		bool done = perturb_constants(ind, rng, 0.1);
		ASSERT_EQ(done, consts > 0) << seed;
		if (!done) {
			for (size_t c = 0; c < 2; c++) EXPECT_EQ(ind.controllers[c].tree, before.controllers[c].tree);
			continue;
		}
		with_consts++;
		EXPECT_EQ(ind.ctl_text, "");  // written from the trees, not as read
		int changed = 0;
		for (size_t c = 0; c < 2; c++) {
			const Tree &t = ind.controllers[c].tree, &t0 = before.controllers[c].tree;
			ASSERT_EQ(t.size(), t0.size());
			for (size_t i = 0; i < t.size(); i++) {
				ASSERT_EQ(t.nodes[i].op, t0.nodes[i].op);
				ASSERT_EQ(t.nodes[i].arity, t0.nodes[i].arity);
				ASSERT_EQ(t.nodes[i].index, t0.nodes[i].index);
				ASSERT_EQ(t.nodes[i].size, t0.nodes[i].size);
				if (t.nodes[i].op != Op::Const) continue;
				if (t.nodes[i].value != t0.nodes[i].value) {
					changed++;
					EXPECT_LT(std::abs(t.nodes[i].value - t0.nodes[i].value), 1.0);  // ten deviations
				}
			}
		}
		EXPECT_GE(changed, 1);
		EXPECT_LE(changed, int(std::min<size_t>(4, consts)));
		changed_counts[changed]++;
	}
	EXPECT_GT(with_consts, 200);
	for (int k = 1; k <= 4; k++) EXPECT_GT(changed_counts[k], 10) << k;
}

TEST(ConstantMutation, ReachesTheAdfBodiesAndIsDeterministic) {
	NodeSet set = adf_xy(1, 2, 20);
	bool adf_changed = false;
	for (uint64_t seed = 0; seed < 200; seed++) {
		Rng r0(seed);
		Individual ind = random_individual(set, {"a"}, r0, 15, true);
		Individual a = ind, b = ind;
		Rng ra(seed, 4, "g4.i1", "constant"), rb(seed, 4, "g4.i1", "constant");
		ASSERT_EQ(perturb_constants(a, ra, 0.3), perturb_constants(b, rb, 0.3));
		ASSERT_EQ(a.controllers[0].tree, b.controllers[0].tree);
		ASSERT_EQ(a.adfs[0].tree, b.adfs[0].tree);
		adf_changed |= !(a.adfs[0].tree == ind.adfs[0].tree);
	}
	EXPECT_TRUE(adf_changed);
}

TEST(Splice, SizesAndFlagsAsFixSizesMakesThem) {
	// Crossover and every mutation splice a subtree in and fix only the
	// sizes it changes: the tree is the one fix_sizes makes of it, its
	// side effects (a Set node that came or went) too.
	NodeSet set = standard_xy();
	set.add_set("Set", "set", "hip.l", 0);
	Rng rng(51, 1, "splice", "test");
	long changed = 0;
	for (int round = 0; round < 200; round++) {
		int limit = 5 + int(rng.below(80));
		Tree a = rng.below(2) ? grow_tree(set, rng, limit) : full_tree(set, rng, limit);
		Tree b = grow_tree(set, rng, limit);
		for (int step = 0; step < 20; step++) {
			bool done = false;
			if (rng.below(2)) {
				done = crossover(a, b, rng, limit);
			} else {
				Mutation used;
				done = mutate_any(a, set, rng, limit, &used);
			}
			changed += done;
			for (const Tree* t : {&a, &b}) {
				ASSERT_TRUE(well_formed(*t, set, size_t(limit)));
				Tree copy = *t;
				fix_sizes(copy);
				ASSERT_EQ(copy.side_effects, t->side_effects);
				ASSERT_EQ(copy.locals, t->locals);
			}
		}
	}
	EXPECT_GT(changed, 2000);
}

TEST(Crossover, ChildrenFromTheParentsAsFromCrossedCopies) {
	// crossover_children makes the children without copying the trees it
	// crosses: the same children, drawing the same numbers, as copies of
	// the parents crossed in place, for single and several controllers
	// (some names shared, in another order), ADF bodies, failed crossovers
	// and no shared name.
	NodeSet plain = standard_xy();
	plain.add_set("Set", "set", "hip.l", 0);
	NodeSet adfs = adf_xy(2, 2, 12);
	int crossed = 0, refused = 0;
	for (uint64_t seed = 0; seed < 600; seed++) {
		Rng rng(seed, 1, "children", "test");
		const NodeSet& set = seed % 3 == 2 ? adfs : plain;
		int limit = 3 + int(rng.below(60));
		auto make = [&](std::vector<std::string> names) {
			Individual ind = random_individual(set, names, rng, limit, rng.below(2) == 1);
			ind.ctl_text = " (ctl (text as read))";
			return ind;
		};
		Individual a, b;
		switch (seed % 4) {
		case 0: a = make({"f"}), b = make({"f"}); break;
		case 1: a = make({"knee", "hip", "elbow"}), b = make({"hip", "knee", "wrist"}); break;
		case 2: a = make({"f", "g"}), b = make({"g", "f"}); break;
		default: a = make({"left"}), b = make({seed % 8 == 3 ? "right" : "left"}); break;
		}
		// Some pairs cannot cross within a tight limit.
		int cross_limit = seed % 5 == 4 ? 2 : limit;
		Individual ca = a, cb = b;
		Rng r1(seed, 2, "g2.i0", "crossover"), r2(seed, 2, "g2.i0", "crossover");
		bool in_place = crossover_individuals(ca, cb, r1, cross_limit, set);
		Individual da, db;
		da.controllers = {{"stale", grow_tree(plain, rng, 5)}};
		bool direct = crossover_children(a, b, r2, cross_limit, set, da, db);
		ASSERT_EQ(in_place, direct) << "seed " << seed;
		ASSERT_EQ(r1.next(), r2.next()) << "seed " << seed;
		for (auto [x, y] : {std::pair<Individual*, Individual*>{&ca, &da}, {&cb, &db}}) {
			ASSERT_EQ(x->controllers.size(), y->controllers.size());
			for (size_t i = 0; i < x->controllers.size(); i++) {
				EXPECT_EQ(x->controllers[i].name, y->controllers[i].name);
				const Tree &p = x->controllers[i].tree, &q = y->controllers[i].tree;
				EXPECT_TRUE(p == q) << "seed " << seed;
				EXPECT_EQ(p.side_effects, q.side_effects);
				EXPECT_EQ(p.locals, q.locals);
				EXPECT_TRUE(well_formed(q, set, size_t(std::max(limit, cross_limit))));
			}
			ASSERT_EQ(x->adfs.size(), y->adfs.size());
			for (size_t k = 0; k < x->adfs.size(); k++) EXPECT_TRUE(x->adfs[k].tree == y->adfs[k].tree);
			EXPECT_EQ(x->ctl_text, y->ctl_text);
		}
		(direct ? crossed : refused)++;
	}
	EXPECT_GT(crossed, 300);
	EXPECT_GT(refused, 50);
}

TEST(Splice, InPlaceOverTheWholeTreeAndItsEnds) {
	// A mutation splices in place, moving the nodes after the subtree: at
	// the root, at the last leaf and in between, growing and shrinking.
	NodeSet set = standard_xy();
	Rng rng(77, 1, "in-place", "test");
	long grown = 0, shrunk = 0;
	for (int round = 0; round < 400; round++) {
		Tree t = full_tree(set, rng, 3 + int(rng.below(40)));
		size_t before = t.size();
		Mutation m = round % 2 ? Mutation::Grow : Mutation::Shrink;
		if (!mutate(t, m, set, rng, 60)) continue;
		ASSERT_TRUE(well_formed(t, set, 60));
		grown += t.size() > before, shrunk += t.size() < before;
	}
	EXPECT_GT(grown, 100);
	EXPECT_GT(shrunk, 100);
}
