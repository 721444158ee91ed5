// Automatically defined functions (gp-nodes(7)): every individual's own
// ADF bodies, stored in the record's (adf ...) field, read back byte for
// byte, bred branch by branch so that no crossover splits one, and
// evaluated as their bodies written out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "gp/individual.hpp"
#include "gp/ops.hpp"
#include "gp/program.hpp"
#include "gp/tree.hpp"
#include "gp_fixture.hpp"

namespace {

using gp::Individual;
using gp::InputError;
using gp::NodeSet;
using gp::Op;
using gp::Tree;

NodeSet adf_xy(int count = 2, int arity = 2, int limit = 12) {
	NodeSet s = standard_xy();
	s.add_adfs(count, arity, limit);
	return s;
}

std::string record_text(const NodeSet& s, const Individual& ind) {
	std::string out;
	gp::write_individual(out, ind, s);
	return out;
}

Individual read(const NodeSet& s, const std::string& text, int limit = 40) {
	gp::Reader r(text, "test.sx");
	return gp::read_individual(r, r.next_token(), s, limit);
}

std::string read_error(const NodeSet& s, const std::string& text) {
	try {
		read(s, text);
	} catch (const InputError& e) {
		return e.what();
	}
	return "";
}

Tree parse(const NodeSet& s, const std::string& text) {
	gp::Reader r(text, "test");
	return s.parse(r, r.next_token());
}

bool has_op(const Tree& t, Op op) {
	for (const gp::Node& n : t.nodes)
		if (n.op == op) return true;
	return false;
}

TEST(Adf, KindsAndScope) {
	NodeSet s = adf_xy(2, 3, 12);
	EXPECT_EQ(s.adf_count(), 2);
	EXPECT_EQ(s.adf_limit(), 12);
	const gp::NodeKind* k = s.find("adf1");
	ASSERT_NE(k, nullptr);
	EXPECT_EQ(k->arity, 3);
	// The bodies' scope has the arguments and no ADF.
	EXPECT_NE(s.adf_scope().find("a2"), nullptr);
	EXPECT_EQ(s.adf_scope().find("adf0"), nullptr);
	EXPECT_EQ(s.find("a0"), nullptr);
	// Without ADFs the set is as it was.
	NodeSet plain = standard_xy();
	plain.add_adfs(0, 2, 12);
	EXPECT_EQ(plain.adf_count(), 0);
	EXPECT_EQ(plain.kinds().size(), standard_xy().kinds().size());
}

TEST(Adf, RandomIndividualsRoundTripByteForByte) {
	NodeSet s = adf_xy();
	for (uint64_t seed = 0; seed < 50; seed++) {
		gp::Rng rng(seed);
		Individual ind = gp::random_individual(s, {"f", "g"}, rng, 30, seed % 2);
		ind.id = gp::make_id(1, long(seed));
		ASSERT_EQ(ind.adfs.size(), 2u);
		for (const gp::Controller& a : ind.adfs) {
			EXPECT_LE(a.tree.size(), 12u);
			EXPECT_FALSE(has_op(a.tree, Op::Call));  // no ADF calls another
		}
		for (const gp::Controller& c : ind.controllers) EXPECT_FALSE(has_op(c.tree, Op::Arg));
		std::string text = record_text(s, ind);
		EXPECT_NE(text.find(" (adf (adf0 "), std::string::npos) << text;
		Individual back = read(s, text);
		EXPECT_EQ(record_text(s, back), text);
		ASSERT_EQ(back.adfs.size(), 2u);
		EXPECT_TRUE(back.adfs[1].tree == ind.adfs[1].tree);
	}
}

TEST(Adf, RecordsWithoutAdfsAreUnchanged) {
	NodeSet s = standard_xy();
	gp::Rng rng(3);
	Individual ind = gp::random_individual(s, {"f"}, rng, 20, false);
	ind.id = "g1.i0";
	EXPECT_TRUE(ind.adfs.empty());
	EXPECT_EQ(record_text(s, ind).find("(adf"), std::string::npos);
}

TEST(Adf, ReadErrorsNameThePlace) {
	NodeSet s = adf_xy(2, 2, 5);
	EXPECT_NE(read_error(s, "(ind (id a) (ctl (f (adf0 x y))))").find("has no (adf ...)"), std::string::npos);
	EXPECT_NE(read_error(s, "(ind (id a) (adf (adf0 a0)) (ctl (f x)))").find("has 1 of this config's 2 ADFs"),
	          std::string::npos);
	EXPECT_NE(read_error(s, "(ind (id a) (adf (adf1 a0) (adf0 a1)) (ctl (f x)))").find("expected ADF 'adf0'"),
	          std::string::npos);
	EXPECT_NE(read_error(s, "(ind (id a) (adf (adf0 a0) (adf1 a1) (adf2 x)) (ctl (f x)))").find("not one of"),
	          std::string::npos);
	EXPECT_NE(read_error(s, "(ind (id a) (adf (adf0 (+ a0 (+ a1 (+ x y)))) (adf1 a1)) (ctl (f x)))")
	              .find("over adfNodeLimit 5"),
	          std::string::npos);
	// An argument is a terminal of the bodies only; an ADF a node of the controllers only.
	EXPECT_NE(read_error(s, "(ind (id a) (adf (adf0 a0) (adf1 a1)) (ctl (f a0)))").find("unknown node 'a0'"),
	          std::string::npos);
	EXPECT_NE(read_error(s, "(ind (id a) (adf (adf0 (adf1 x y)) (adf1 a1)) (ctl (f x)))").find("unknown node"),
	          std::string::npos);
	EXPECT_EQ(read_error(s, "(ind (id a) (adf (adf0 a0) (adf1 a1)) (ctl (f x)))"), "") << "a good record reads";
	// Where the config has no ADFs the field passes through as any unknown one.
	NodeSet plain = standard_xy();
	Individual p = read(plain, "(ind (id a) (adf (adf0 a0)) (ctl (f x)))");
	EXPECT_TRUE(p.adfs.empty());
	EXPECT_EQ(p.extra.size(), 1u);
}

TEST(Adf, EvaluatedAsTheBodyWrittenOutByHand) {
	NodeSet s = adf_xy(2, 2, 12);
	Individual ind = read(s, "(ind (id a) (adf (adf0 (* a0 (+ a1 a1))) (adf1 (- a1 a0))) (ctl (f (adf0 x (adf1 y x)))))");
	Tree expanded = s.expand(ind.controllers[0].tree, ind.adf_trees());
	EXPECT_FALSE(has_op(expanded, Op::Call));
	Tree by_hand = parse(s, "(* x (+ (- x y) (- x y)))");
	gp::Program pe = gp::compile(expanded), ph = gp::compile(by_hand);
	for (double x : {-2.0, 0.5, 3.0})
		for (double y : {-1.0, 0.0, 4.0}) {
			double in[2] = {x, y};
			EXPECT_EQ(gp::evaluate(expanded, in, nullptr), gp::evaluate(by_hand, in, nullptr));
			EXPECT_EQ(gp::run(pe, in, nullptr), gp::run(ph, in, nullptr));
			EXPECT_EQ(gp::evaluate(expanded, in, nullptr), x * ((x - y) + (x - y)));
		}
	// The same controller with another individual's bodies computes another function.
	Individual other = read(s, "(ind (id b) (adf (adf0 (+ a0 a1)) (adf1 a0)) (ctl (f (adf0 x (adf1 y x)))))");
	double in[2] = {2, 5};
	EXPECT_EQ(gp::evaluate(s.expand(other.controllers[0].tree, other.adf_trees()), in, nullptr), 7);
	// With no bodies given there is no value.
	EXPECT_TRUE(std::isnan(gp::evaluate(s.expand(ind.controllers[0].tree), in, nullptr)));
}

TEST(Adf, BreedingKeepsThemWhole) {
	NodeSet s = adf_xy(2, 2, 12);
	int crossed_adf = 0, crossed_ctl = 0, mutated_adf = 0;
	for (uint64_t seed = 0; seed < 400; seed++) {
		gp::Rng rng(seed);
		// adf0 bodies read only x, adf1 only y: a body that crosses with
		// the other ADF would show the other input.
		auto make = [&](const char* id, const char* ctl) {
			Individual i = read(s, std::string("(ind (id ") + id + ") (adf (adf0 (+ x (* a0 x))) (adf1 (- y (* a1 y)))) " + ctl + ")");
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
						if (n.op == Op::Input) EXPECT_EQ(n.index, k) << "adf" << k << " crossed with another ADF";
			}
			for (const gp::Controller& c : ind->controllers) {
				EXPECT_FALSE(has_op(c.tree, Op::Arg));
				EXPECT_LE(c.tree.size(), 30u);
			}
			// Whatever changed, the record reads back as it is written.
			Individual copy = *ind;
			copy.id = "c";
			EXPECT_EQ(record_text(s, read(s, record_text(s, copy))), record_text(s, copy));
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
	EXPECT_EQ(record_text(s, a), record_text(s, b));
}

}  // namespace
