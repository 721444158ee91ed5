// Stream records (lib/gp/individual.cc): reading, writing and their errors,
// the (adf ...) field of ADF bodies among them.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "gp_fixture.hpp"
#include "gp/individual.hpp"
#include "gp/ops.hpp"
#include "gp/rng.hpp"
#include "gp/sexpr.hpp"
#include "gp/tree.hpp"

using namespace gp;

namespace {

NodeSet standard_with_x() {
	NodeSet s;
	s.add_standard();
	s.add_input("Input", "x", "", 0);
	return s;
}

Individual read_one(const std::string& text, const NodeSet& set, int limit = 0) {
	Reader r(text, "in.sx");
	return read_individual(r, r.next_token(), set, limit);
}

std::string written(const Individual& ind, const NodeSet& set) {
	std::string out;
	write_individual(out, ind, set);
	return out;
}

// Changes t at `at` by one character of `some`: erased, inserted or put in
// its place, or, of four ways, cut short there.
void change_at(std::string& t, size_t at, std::string_view some, Rng& rng, int ways = 3) {
	switch (rng.below(ways)) {
	case 0: t.erase(at, 1); break;
	case 1: t.insert(at, 1, some[rng.below(some.size())]); break;
	case 2: t[at] = some[rng.below(some.size())]; break;
	default: t.resize(at); break;
	}
}

}  // namespace

// ---------------------------------------------------------------------------
// InlineVector: a record's parents, terms and controllers

TEST(InlineVector, FirstElementsInsideThenOnTheHeap) {
	gp::InlineVector<std::string, 2> v;
	const char* inside = reinterpret_cast<const char*>(&v);
	auto in_v = [&](const void* at) {
		const char* c = static_cast<const char*>(at);
		return c >= inside && c < inside + sizeof v;
	};
	v.push_back("a long parent id, longer than a short string");
	v.emplace_back("b");
	EXPECT_EQ(v.capacity(), 2u);
	EXPECT_TRUE(in_v(v.data()));
	v.push_back(v[0]);  // an element of its own, read before the move
	ASSERT_EQ(v.size(), 3u);
	EXPECT_FALSE(in_v(v.data()));
	EXPECT_EQ(v[2], v[0]);
	EXPECT_EQ(v.back(), "a long parent id, longer than a short string");
	v.pop_back();
	EXPECT_EQ(v, (gp::InlineVector<std::string, 2>{"a long parent id, longer than a short string", "b"}));
}

TEST(InlineVector, CopiesMovesAndAssignments) {
	using V = gp::InlineVector<std::string, 2>;
	for (size_t n : {0u, 1u, 2u, 3u, 9u}) {
		V a;
		for (size_t i = 0; i < n; i++) a.push_back("id" + std::to_string(i) + std::string(i * 7, 'x'));
		V copy(a);
		EXPECT_EQ(copy, a) << n;
		V moved(std::move(copy));
		EXPECT_EQ(moved, a) << n;
		EXPECT_TRUE(copy.empty()) << n;
		copy.push_back("again");  // usable after the move
		EXPECT_EQ(copy.size(), 1u);
		V assigned = {"x", "y", "z"};
		assigned = a;
		EXPECT_EQ(assigned, a) << n;
		assigned = std::move(moved);
		EXPECT_EQ(assigned, a) << n;
		assigned = {"q"};
		EXPECT_EQ(assigned, V{"q"});
		assigned.resize(4);
		EXPECT_EQ(assigned, (V{"q", "", "", ""}));
		assigned.resize(0);
		EXPECT_TRUE(assigned.empty());
		EXPECT_NE(a, V{"other"});
	}
}

// ---------------------------------------------------------------------------
// Records

TEST(Records, ARegressionRecordsFewFieldsAreInsideIt) {
	// Its parents, terms and controller are read into the record's own
	// room: no allocation of their own.
	NodeSet set = standard_with_x();
	Individual ind = read_one(
	    "(ind (id g3.i17) (gen 3) (group 0) (op crossover) (parents g2.i4 g2.i90) (fitness -4.31)"
	    " (terms (error 4.31) (hits 3)) (steps 20) (ctl (f (+ x 0.5))))",
	    set);
	auto inside = [&](const void* at) {
		const char* c = static_cast<const char*>(at);
		return c >= reinterpret_cast<const char*>(&ind) && c < reinterpret_cast<const char*>(&ind) + sizeof ind;
	};
	ASSERT_EQ(ind.parents.size(), 2u);
	ASSERT_EQ(ind.terms.size(), 2u);
	ASSERT_EQ(ind.controllers.size(), 1u);
	EXPECT_TRUE(inside(ind.parents.data()));
	EXPECT_TRUE(inside(ind.terms.data()));
	EXPECT_TRUE(inside(ind.controllers.data()));
	EXPECT_EQ(ind.terms[1], std::make_pair(std::string("hits"), 3.0));
}

TEST(Records, KnownFields) {
	NodeSet set = standard_with_x();
	Individual ind = read_one(
	    "(ind (id g3.i17) (gen 3) (group 2) (op crossover) (parents g2.i4 g2.i90) (fitness 4.31)"
	    " (terms (distance 2.3) (high 0.1)) (ctl (f (+ x 0.5)) (g (iflz x -50 7.2))))",
	    set);
	EXPECT_EQ(ind.id, "g3.i17");
	EXPECT_EQ(ind.gen, 3);
	EXPECT_EQ(ind.group, 2);
	EXPECT_EQ(ind.op, "crossover");
	EXPECT_EQ(ind.parents, (gp::Parents{"g2.i4", "g2.i90"}));
	EXPECT_TRUE(ind.scored);
	EXPECT_EQ(ind.fitness, 4.31);
	ASSERT_EQ(ind.terms.size(), 2u);
	EXPECT_EQ(ind.terms[0].first, "distance");
	EXPECT_EQ(ind.terms[1].second, 0.1);
	ASSERT_EQ(ind.controllers.size(), 2u);
	EXPECT_EQ(ind.controllers[1].name, "g");
	EXPECT_EQ(ind.controllers[1].tree.size(), 4u);
	EXPECT_EQ(ind.node_count(), 7u);
	ASSERT_NE(ind.controller("g"), nullptr);
	EXPECT_EQ(ind.controller("h"), nullptr);
}

TEST(Records, UnscoredRecordsWriteNoFitness) {
	NodeSet set = standard_with_x();
	Individual ind = read_one("(ind (id a) (ctl (f x)))", set);
	EXPECT_FALSE(ind.scored);
	EXPECT_EQ(written(ind, set), "(ind (id a) (gen 0) (group 0) (ctl (f x)))\n");
}

TEST(Records, MultiLineInputOneLineOutput) {
	NodeSet set = standard_with_x();
	std::string text =
	    "; a record spread over lines\n"
	    "(ind\n"
	    "  (id g1.i0)   ; its id\n"
	    "  (gen 1)\n"
	    "  (ctl\n"
	    "    (f (+ x\n"
	    "          (* 2 x)))))\n";
	std::string out = written(read_one(text, set), set);
	EXPECT_EQ(out, "(ind (id g1.i0) (gen 1) (group 0) (ctl (f (+ x (* 2 x)))))\n");
	EXPECT_EQ(out.find('\n'), out.size() - 1);
}

TEST(Records, UnknownFieldsPassThroughUnchangedInOrder) {
	NodeSet set = standard_with_x();
	std::string text =
	    "(ind (zeta 1.50) (id a) (note \"two words; not a comment\")\n"
	    "  (gen 2) (nested (x (y 3) ()) z) (ctl (f x)) (omega))";
	Individual ind = read_one(text, set);
	ASSERT_EQ(ind.extra.size(), 4u);
	std::string out = written(ind, set);
	EXPECT_EQ(out,
	          "(ind (id a) (gen 2) (group 0) (zeta 1.50) (note \"two words; not a comment\") (nested (x (y 3) ()) z)"
	          " (omega) (ctl (f x)))\n");
	// A second pass changes nothing.
	EXPECT_EQ(written(read_one(out, set), set), out);
}

TEST(Records, RoundTripIsStable) {
	NodeSet set = standard_with_x();
	std::string text =
	    "(ind (id g2.i5) (gen 2) (group 1) (op grow) (parents g1.i3) (fitness -0.25) (terms (error 0.25) (hits 3))"
	    " (ctl (f (fmod (sin x) (max (min x 1e-07) (cos (/ x -3.5)))))))\n";
	EXPECT_EQ(written(read_one(text, set), set), text);
}

TEST(Records, ReadPopulationReadsEveryRecord) {
	NodeSet set = standard_with_x();
	std::string path = scratch_path("gp_sexpr_pop.sx");
	FILE* f = std::fopen(path.c_str(), "w");
	ASSERT_NE(f, nullptr);
	std::fputs("(ind (id a) (ctl (f x)))\n; comment\n(ind (id b)\n (ctl (f 1)))", f);
	std::fclose(f);
	auto pop = read_population(path, set, 10);
	ASSERT_EQ(pop.size(), 2u);
	EXPECT_EQ(pop[1].id, "b");

	f = std::fopen(path.c_str(), "w");
	std::fputs("; nothing here\n", f);
	std::fclose(f);
	auto e = error_of([&] { read_population(path, set, 10); });
	EXPECT_TRUE(contains(e.what(), "no records"));
	std::remove(path.c_str());
}

TEST(Records, NodeLimitRejectsLargerControllers) {
	NodeSet set = standard_with_x();
	std::string text = "(ind (id a)\n (ctl (f (+ x (* x x)))))";
	EXPECT_EQ(read_one(text, set, 5).node_count(), 5u);
	EXPECT_EQ(read_one(text, set, 0).node_count(), 5u);  // 0: no limit
	auto e = error_of([&] { read_one(text, set, 4); });
	EXPECT_EQ(e.where(), "in.sx:2:7");
	EXPECT_TRUE(contains(e.what(), "controller 'f' has 5 nodes, over nodeLimit 4")) << e.what();
}

TEST(Records, TooManyInputsNamesTheList) {
	NodeSet set = standard_with_x();
	auto e = error_of([&] { read_one("(ind (id a)\n  (ctl (f (+ x (sin x x)))))", set); });
	EXPECT_EQ(e.where(), "in.sx:2:16");
	EXPECT_TRUE(contains(e.what(), "node 'sin' takes 1 input, got 2")) << e.what();
}

TEST(Records, TooFewInputsNamesTheList) {
	NodeSet set = standard_with_x();
	auto e = error_of([&] { read_one("(ind (id a) (ctl (f\n (iflz x 1))))", set); });
	EXPECT_EQ(e.where(), "in.sx:2:2");
	EXPECT_TRUE(contains(e.what(), "node 'iflz' takes 3 inputs, got 2")) << e.what();
}

TEST(Records, UnknownNodesNameTheToken) {
	NodeSet set = standard_with_x();
	auto e = error_of([&] { read_one("(ind (id a) (ctl (f (+ x\n   (tan x)))))", set); });
	EXPECT_EQ(e.where(), "in.sx:2:5");
	EXPECT_TRUE(contains(e.what(), "unknown node 'tan'")) << e.what();

	e = error_of([&] { read_one("(ind (id a) (ctl (f (+ x y))))", set); });
	EXPECT_EQ(e.where(), "in.sx:1:26");
	EXPECT_TRUE(contains(e.what(), "unknown node 'y'")) << e.what();
}

TEST(Records, FunctionWrittenAsAnAtom) {
	NodeSet set = standard_with_x();
	auto e = error_of([&] { read_one("(ind (id a) (ctl (f sin)))", set); });
	EXPECT_EQ(e.where(), "in.sx:1:21");
	EXPECT_TRUE(contains(e.what(), "takes 1 input")) << e.what();
}

TEST(Records, NonFiniteConstantsAreRejected) {
	NodeSet set = standard_with_x();
	auto e = error_of([&] { read_one("(ind (id a) (ctl (f (+ x inf))))", set); });
	EXPECT_EQ(e.where(), "in.sx:1:26");
	EXPECT_TRUE(contains(e.what(), "not finite")) << e.what();
}

TEST(Records, MalformedRecords) {
	NodeSet set = standard_with_x();
	struct Case {
		const char* text;
		int line, col;
		const char* message;
	} cases[] = {
	    {"(ind (gen 1) (ctl (f x)))", 1, 1, "no (id"},
	    {"(ind (id a))", 1, 1, "no (ctl"},
	    {"(individual (id a))", 1, 2, "expected a record"},
	    {"x", 1, 1, "expected a record"},
	    {"(ind (id a) (gen x) (ctl (f x)))", 1, 18, "is not a number"},
	    {"(ind (id a) (gen 1.5) (ctl (f x)))", 1, 18, "is not an integer"},
	    {"(ind (id a b) (ctl (f x)))", 1, 12, "takes one value"},
	    {"(ind (id a) (parents (b)) (ctl (f x)))", 1, 22, "a parent is an id"},
	    {"(ind (id a) (terms (e x)) (ctl (f x)))", 1, 23, "is not a number"},
	    {"(ind (id a) (ctl (f x y)))", 1, 23, "one tree"},
	    {"(ind (id a) (ctl f))", 1, 18, "a controller is (name tree)"},
	    {"(ind (id a) junk (ctl (f x)))", 1, 13, "expected a field"},
	    {"(ind (id a) ((x) 1) (ctl (f x)))", 1, 14, "expected a field name"},
	    {"(ind (id a) (ctl (f x))", 1, 24, "opened at 1:1"},
	    {")", 1, 1, "unexpected ')'"},
	};
	for (const Case& c : cases) {
		auto e = error_of([&] { read_one(c.text, set); });
		EXPECT_EQ(e.line, c.line) << c.text;
		EXPECT_EQ(e.col, c.col) << c.text;
		EXPECT_TRUE(contains(e.what(), c.message)) << c.text << ": " << e.what();
	}
}

TEST(Records, ErrorInALaterRecordOfAStream) {
	NodeSet set = standard_with_x();
	std::string path = scratch_path("gp_sexpr_bad.sx");
	FILE* f = std::fopen(path.c_str(), "w");
	ASSERT_NE(f, nullptr);
	std::fputs("(ind (id a) (ctl (f x)))\n(ind (id b) (ctl (f x)))\n(ind (id c) (ctl (f (+ x))))\n", f);
	std::fclose(f);
	auto e = error_of([&] { read_population(path, set, 0); });
	EXPECT_EQ(e.where(), path + ":3:21");
	std::remove(path.c_str());
}

TEST(Records, MakeIdAndOrdering) {
	EXPECT_EQ(make_id(3, 17), "g3.i17");
	EXPECT_EQ(make_id(100, 0), "g100.i0");
	Individual a, b;
	a.id = "g1.i2", b.id = "g1.i1";
	a.fitness = 2, b.fitness = 1;
	EXPECT_TRUE(fitter(a, b));
	EXPECT_FALSE(fitter(b, a));
	b.fitness = 2;  // a tie goes to the smaller id
	EXPECT_TRUE(fitter(b, a));
	EXPECT_FALSE(fitter(a, b));
	EXPECT_FALSE(fitter(a, a));
}

TEST(Records, NanFitnessRanksLast) {
	// A record may carry (fitness nan); ordering must stay a strict weak
	// order or sorting a population is undefined.
	Individual a, b, c;
	a.id = "a", b.id = "b", c.id = "c";
	a.fitness = NAN, b.fitness = -1e30, c.fitness = NAN;
	EXPECT_TRUE(fitter(b, a));
	EXPECT_FALSE(fitter(a, b));
	EXPECT_TRUE(fitter(a, c));  // two NaNs: by id
	EXPECT_FALSE(fitter(c, a));
	EXPECT_FALSE(fitter(a, a));
}

TEST(Numbers, RoundTripThroughARecord) {
	NodeSet set = standard_with_x();
	Individual ind;
	ind.id = "g1.i0";
	ind.scored = true;
	ind.fitness = 1e300;
	ind.terms = {{"tiny", 4.9406564584124654e-324}, {"tenth", 0.1}, {"third", 1.0 / 3}, {"negzero", -0.0}};
	Tree t;
	Rng rng(7);
	for (int i = 0; i < 5; i++) t.nodes.push_back(Node{Op::Add, 2, 0, 1, 0});
	for (int i = 0; i < 6; i++) t.nodes.push_back(Node{Op::Const, 0, 0, 1, rng.normal(0, 1e5) * rng.uniform()});
	fix_sizes(t);
	ind.controllers.push_back({"f", t});
	std::string text = written(ind, set);
	Individual back = read_one(text, set);
	EXPECT_EQ(bits(back.fitness), bits(1e300));
	ASSERT_EQ(back.terms.size(), 4u);
	EXPECT_EQ(bits(back.terms[0].second), bits(4.9406564584124654e-324));
	EXPECT_EQ(bits(back.terms[1].second), bits(0.1));
	EXPECT_EQ(bits(back.terms[2].second), bits(1.0 / 3));
	EXPECT_EQ(bits(back.terms[3].second), bits(0.0));
	EXPECT_TRUE(back.controllers[0].tree == t);
	for (size_t i = 0; i < t.size(); i++) EXPECT_EQ(bits(back.controllers[0].tree.nodes[i].value), bits(t.nodes[i].value));
	EXPECT_EQ(written(back, set), text);
}

// ---------------------------------------------------------------------------
// ADF bodies: the record's (adf ...) field

namespace {

std::string adf_read_error(const NodeSet& s, const std::string& text) {
	try {
		adf_record(s, text);
	} catch (const InputError& e) {
		return e.what();
	}
	return "";
}

}  // namespace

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
		std::string text = adf_text(s, ind);
		EXPECT_NE(text.find(" (adf (adf0 "), std::string::npos) << text;
		Individual back = adf_record(s, text);
		EXPECT_EQ(adf_text(s, back), text);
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
	EXPECT_EQ(adf_text(s, ind).find("(adf"), std::string::npos);
}

TEST(Adf, ReadErrorsNameThePlace) {
	NodeSet s = adf_xy(2, 2, 5);
	EXPECT_NE(adf_read_error(s, "(ind (id a) (ctl (f (adf0 x y))))").find("has no (adf ...)"), std::string::npos);
	EXPECT_NE(adf_read_error(s, "(ind (id a) (adf (adf0 a0)) (ctl (f x)))").find("has 1 of this config's 2 ADFs"),
	          std::string::npos);
	EXPECT_NE(adf_read_error(s, "(ind (id a) (adf (adf1 a0) (adf0 a1)) (ctl (f x)))").find("expected ADF 'adf0'"),
	          std::string::npos);
	EXPECT_NE(adf_read_error(s, "(ind (id a) (adf (adf0 a0) (adf1 a1) (adf2 x)) (ctl (f x)))").find("not one of"),
	          std::string::npos);
	EXPECT_NE(adf_read_error(s, "(ind (id a) (adf (adf0 (+ a0 (+ a1 (+ x y)))) (adf1 a1)) (ctl (f x)))")
	              .find("over adfNodeLimit 5"),
	          std::string::npos);
	// An argument is a terminal of the bodies only; an ADF a node of the controllers only.
	EXPECT_NE(adf_read_error(s, "(ind (id a) (adf (adf0 a0) (adf1 a1)) (ctl (f a0)))").find("unknown node 'a0'"),
	          std::string::npos);
	EXPECT_NE(adf_read_error(s, "(ind (id a) (adf (adf0 (adf1 x y)) (adf1 a1)) (ctl (f x)))").find("unknown node"),
	          std::string::npos);
	EXPECT_EQ(adf_read_error(s, "(ind (id a) (adf (adf0 a0) (adf1 a1)) (ctl (f x)))"), "") << "a good record reads";
	// Where the config has no ADFs the field passes through as any unknown one.
	NodeSet plain = standard_xy();
	Individual p = adf_record(plain, "(ind (id a) (adf (adf0 a0)) (ctl (f x)))");
	EXPECT_TRUE(p.adfs.empty());
	EXPECT_EQ(p.extra.size(), 1u);
}

// ---------------------------------------------------------------------------
// The two ways of reading: records as written, from the characters
// (read_written), and any record token by token (read_tokens)

namespace {

// A node set with every kind of node the readers meet: the standard set,
// inputs with and without a parameter ("(joint knee.l)"), and Set nodes.
NodeSet every_kind() {
	NodeSet s = standard_xy();
	s.add_input("Joint", "joint", "knee.l", 2);
	s.add_input("Joint", "joint", "knee.r", 3);
	s.add_set("Set", "set", "hip.l", 0);
	return s;
}

// Everything a record holds, fields, trees and the trees' flags.
std::string held(const Individual& ind, const NodeSet& set) {
	std::string s = written(ind, set);
	for (const Controller& c : ind.controllers) {
		s += c.tree.side_effects ? " se" : " pure";
		s += " " + std::to_string(c.tree.locals);
		for (const Node& n : c.tree.nodes) s += " " + std::to_string(n.size);
	}
	return s;
}

// read_tokens's record, or its message.
std::string by_tokens(const std::string& text, const NodeSet& set, int limit) {
	try {
		Reader r(text, "in.sx");
		return held(read_tokens(r, r.next_token(), set, limit), set);
	} catch (const InputError& e) {
		return std::string("error ") + e.what();
	}
}

// read_written reads the record t as read_tokens does, or declines it:
// then the token reader reads it (another layout) or words its error.
void expect_as_by_tokens(const std::string& t, const NodeSet& set) {
	Individual f;
	size_t n = read_written(std::string_view(t).substr(1), set, 0, f);
	std::string tokens = by_tokens(t, set, 0);
	if (n) {
		EXPECT_EQ(n, t.size() - 1) << t;
		EXPECT_EQ(held(f, set), tokens) << t;
	} else {
		EXPECT_FALSE(tokens.empty()) << t;
	}
}

}  // namespace

TEST(Records, WrittenRecordsReadFromTheCharactersAsByTokens) {
	NodeSet set = every_kind();
	Rng rng(21, 1, "records", "test");
	long accepted = 0, declined = 0;
	for (int i = 0; i < 400; i++) {
		Individual ind = random_individual(set, {"f", "g"}, rng, 40, i % 2);
		ind.id = make_id(3, i), ind.gen = 3, ind.group = int(rng.below(3)), ind.op = i % 3 ? "crossover" : "";
		if (i % 4) ind.parents = {make_id(2, i), make_id(2, i + 1)};
		if (i % 5) {
			ind.scored = true, ind.fitness = rng.normal(0, 10);
			ind.terms = {{"error", -ind.fitness}, {"hits", double(rng.below(20))}};
			ind.steps = i % 7 ? long(rng.below(1000)) : -1, ind.failed = i % 11 == 0;
		}
		std::string text = written(ind, set);
		// As written: read from the characters, the same record as by tokens.
		Individual fast;
		ASSERT_EQ(read_written(std::string_view(text).substr(1), set, 0, fast), text.size() - 2) << text;
		ASSERT_EQ(held(fast, set), by_tokens(text, set, 0)) << text;
		ASSERT_EQ(held(fast, set), held(ind, set));
		// Changed by a character: either the same record as by tokens, or
		// left to them (every error is theirs).
		for (int k = 0; k < 20; k++) {
			std::string t = text;
			size_t at = 1 + rng.below(t.size() - 2);
			change_at(t, at, "() x1.-e\"\t;\nag", rng);
			int limit = k % 2 ? 0 : 30;
			Individual f;
			size_t n = read_written(std::string_view(t).substr(1), set, limit, f);
			if (n == 0) {
				declined++;
				continue;
			}
			accepted++;
			ASSERT_EQ(held(f, set), by_tokens(t.substr(0, 1 + n), set, limit)) << t;
		}
	}
	EXPECT_GT(accepted, 400);
	EXPECT_GT(declined, 4000);
}

// A term whose text is the record's fitness, or it negated, is read as
// that value by its sign: bit for bit the number its own text is.
TEST(Records, TermsRepeatingTheFitnessReadAsTheirOwnText) {
	NodeSet set = every_kind();
	const std::vector<std::string> fitnesses = {"-8.4665", "8.4665", "-5.551115123125783e-16", "0", "-0", "1e5",
	                                            "-11.681443489504302", "20"};
	for (const std::string& fitness : fitnesses) {
		std::string magnitude = fitness[0] == '-' ? fitness.substr(1) : fitness;
		for (const std::string& term : {fitness, magnitude, "-" + magnitude, magnitude + "1", magnitude.substr(0, 2),
		                                "--" + magnitude, magnitude + "x", std::string("20")}) {
			std::string t = "(ind (id a) (fitness " + fitness + ") (terms (error " + term + ") (hits " + term +
			                ")) (ctl (f x)))";
			Individual f;
			size_t n = read_written(std::string_view(t).substr(1), set, 0, f);
			std::string tokens = by_tokens(t, set, 0);
			double v;
			if (!parse_number(term, v)) {
				EXPECT_EQ(tokens.rfind("error ", 0), 0u) << t;
				continue;
			}
			ASSERT_EQ(n, t.size() - 1) << t;
			EXPECT_EQ(held(f, set), tokens) << t;
			ASSERT_EQ(f.terms.size(), 2u) << t;
			for (const auto& got : f.terms) EXPECT_EQ(std::memcmp(&got.second, &v, sizeof v), 0) << t << " " << got.first;
		}
	}
}

// A record is written in one buffer: strings of any length around the
// 16 characters copied at once, and many controllers, write what the
// fields hold.
TEST(Records, WrittenWhateverTheLengthsOfTheirStrings) {
	NodeSet set = every_kind();
	for (size_t len : {0, 1, 15, 16, 17, 40}) {
		std::string id = "i" + std::string(len, 'd'), op = "o" + std::string(len, 'p'), name = "c" + std::string(len, 'n');
		Individual ind;
		ind.id = id, ind.gen = 2, ind.group = 1, ind.op = op, ind.parents = {id + "a", id + "b", "q"};
		ind.scored = true, ind.fitness = -1.25, ind.terms = {{name, 1.25}, {"e" + name, 3}}, ind.steps = 9;
		std::string ctl;
		for (int k = 0; k < 5; k++) {
			std::string each = name + std::to_string(k);
			Reader r("(+ x (* y (joint knee.l)))", "tree");
			ind.controllers.push_back({each, set.parse(r, r.next_token())});
			ctl += " (" + each + " (+ x (* y (joint knee.l))))";
		}
		std::string want = "(ind (id " + id + ") (gen 2) (group 1) (op " + op + ") (parents " + id + "a " + id + "b q)" +
		                   " (fitness -1.25) (terms (" + name + " 1.25) (e" + name + " 3)) (steps 9) (ctl" + ctl + "))\n";
		EXPECT_EQ(written(ind, set), want);
		std::string twice = "x";
		write_individual(twice, ind, set);
		write_individual(twice, ind, set);
		EXPECT_EQ(twice, "x" + want + want);
		// Its (ctl ...) text kept: copied as it is.
		ind.ctl_text = " (ctl" + ctl + ")";
		ind.controllers.clear();
		EXPECT_EQ(written(ind, set), want);
	}
}

TEST(Records, OtherLayoutsAreReadByTokens) {
	NodeSet set = every_kind();
	Individual ind;
	for (const char* text : {"(ind  (id a) (ctl (f x)))", "(ind (id a) (ctl (f x))) ", "(ind (id a)\n (ctl (f x)))",
	                         "(ind (id a) (ctl (f (x))))", "(ind (id a) (zz 1) (ctl (f x)))", "(ind (id \"a\") (ctl (f x)))",
	                         "(ind (id a) (ctl (f ( + x y))))", "(ind (id a) (ctl (f x)) ;c\n)"}) {
		std::string t = text;
		size_t n = read_written(std::string_view(t).substr(1), set, 0, ind);
		if (n) {
			EXPECT_EQ(t.substr(1 + n), " ") << t;  // the record itself was as written
		}
		EXPECT_EQ(read_one(t, set).id, t.find("\"a\"") == std::string::npos ? "a" : "\"a\"") << t;
	}
	Individual plain;
	EXPECT_EQ(read_written("ind (id a) (ctl (f (joint knee.r))))", set, 0, plain), 36u);
	EXPECT_EQ(plain.controllers[0].tree.nodes[0].index, 3);
}

// Field names told apart by their first character, and counts read digit
// by digit: near misses of both read as the tokens read them, or are left to them.
TEST(Records, FieldNamesAndCountsNearTheWrittenOnes) {
	NodeSet set = every_kind();
	for (const char* text :
	     {"(ind (id a) (gen 7) (group 2) (steps 30) (ctl (f x)))", "(ind (id a) (gen 0012) (ctl (f x)))",
	      "(ind (id a) (gen 999999999) (ctl (f x)))", "(ind (id a) (gen 1000000000) (ctl (f x)))",
	      "(ind (id a) (gen 1000000001) (ctl (f x)))",
	      "(ind (id a) (gen -1) (ctl (f x)))", "(ind (id a) (group -3) (ctl (f x)))",
	      "(ind (id a) (group 1.0) (ctl (f x)))", "(ind (id a) (gen 7.5) (ctl (f x)))",
	      "(ind (id a) (steps 12345678901) (ctl (f x)))", "(ind (id a) (steps 2e3) (ctl (f x)))",
	      "(ind (id a) (gen 3 ) (ctl (f x)))", "(ind (id a) (gen 3x) (ctl (f x)))", "(ind (id a) (gen) (ctl (f x)))",
	      "(ind (id a) (gene 3) (ctl (f x)))", "(ind (id a) (ge 3) (ctl (f x)))", "(ind (id a) (groups 3) (ctl (f x)))",
	      "(ind (idx a) (id a) (ctl (f x)))", "(ind (i a) (ctl (f x)))", "(ind (id a) (ops b) (ctl (f x)))",
	      "(ind (id a) (ctl (f x)) (ctlx 1))", "(ind (id a) (fitnesses 1) (ctl (f x)))", "(ind (id a) (failed 1) (ctl (f x)))",
	      "(ind (id a) (gen 1) (gen 2) (ctl (f x)))", "(ind (id a) (terms (error 1)) (term 2) (ctl (f x)))",
	      "(ind (id a) (steps 4) (step 4) (ctl (f x)))", "(ind (id a) (parentsx b) (ctl (f x)))",
	      "(ind (id a) (fitness -0) (ctl (f x)))", "(ind (id a) (fitness 1e400) (ctl (f x)))",
	      "(ind (id a) (fitness 1.5x) (ctl (f x)))", "(ind (id a) (fitness -) (ctl (f x)))",
	      "(ind (id a) (fitness 0x10) (ctl (f x)))", "(ind (id a) (fitness 00.5) (ctl (f x)))",
	      "(ind (id a) (fitness 1.) (ctl (f x)))", "(ind (id a) (fitness -inf) (ctl (f x)))",
	      "(ind (id a) (fitness nan) (ctl (f x)))", "(ind (id a) (fitness -11.681443489504302) (ctl (f x)))",
	      "(ind (id a) (terms (error 1e-400) (hits 20)) (ctl (f x)))", "(ind (id a) (terms (error 2.5e+3)) (ctl (f x)))",
	      "(ind (id a) (terms (error 1e5 )) (ctl (f x)))", "(ind (id a) (terms (error -1.5e-7)) (ctl (f x)))"}) {
		expect_as_by_tokens(text, set);
	}
	// The counts as numbers, and the near names as fields of their own.
	Individual f;
	ASSERT_GT(read_written("ind (id a) (gen 0012) (group 2) (steps 30) (ctl (f x)))", set, 0, f), 0u);
	EXPECT_EQ(f.gen, 12);
	EXPECT_EQ(f.group, 2);
	EXPECT_EQ(f.steps, 30);
	EXPECT_EQ(by_tokens("(ind (id a) (gen 1000000001) (ctl (f x)))", set, 0).rfind("error ", 0), 0u);
	EXPECT_EQ(by_tokens("(ind (id a) (gene 3) (ctl (f x)))", set, 0).find("(gene 3)") != std::string::npos, true);
}

// The fields are looked for first in the order the writer writes them,
// then in any order: records with fields left out, in other orders or given
// twice (before and after the writer's place) read as the tokens read them,
// or are left to them.
TEST(Records, FieldsInTheWritersOrderAndInAnyOther) {
	NodeSet set = every_kind();
	const std::string scored = " (fitness -2.5) (terms (error 2.5) (hits 3)) (steps 20)";
	for (const std::string& t : std::vector<std::string>{
	         "(ind (id a) (gen 2) (group 1) (op grow) (parents b c)" + scored + " (failed 1) (ctl (f (+ x y))))",
	         "(ind (id a) (op grow)" + scored + " (ctl (f x)))",
	         "(ind (id a) (parents b) (ctl (f x)) (gen 3))",
	         "(ind (gen 2) (id a) (ctl (f x)))",
	         "(ind (ctl (f x)) (id a))",
	         "(ind (id a) (steps 4) (gen 2) (op x) (group 1) (ctl (f x)))",
	         "(ind (id a) (terms (hits 3)) (fitness 1) (ctl (f x)))",
	         "(ind (id a) (gen 1) (id b) (ctl (f x)))",
	         "(ind (id a) (gen 1) (ctl (f x)) (gen 2))",
	         "(ind (id a) (ctl (f x)) (ctl (f y)))",
	         "(ind (id a) (gen 1) (group 0) (gen 1) (ctl (f x)))",
	         "(ind (id a) (ctl (f x)) (steps 1) (steps 1))",
	         "(ind (id a)(gen 1) (ctl (f x)))",
	         "(ind (id a) (gen 1) (ctl (f x)))",
	         "(ind (id a) (ctl (f x)))"})
		expect_as_by_tokens(t, set);
	// Read from the characters whatever the order; a field given twice is
	// the tokens' error, wherever the first one was.
	Individual f;
	std::string t = "(ind (gen 2) (id a) (ctl (f x)) (group 1))";
	ASSERT_EQ(read_written(std::string_view(t).substr(1), set, 0, f), t.size() - 1);
	EXPECT_EQ(f.id, "a");
	EXPECT_EQ(f.gen, 2);
	EXPECT_EQ(f.group, 1);
	for (const char* twice : {"(ind (id a) (gen 1) (id b) (ctl (f x)))", "(ind (gen 1) (id a) (gen 2) (ctl (f x)))",
	                          "(ind (id a) (ctl (f x)) (ctl (f y)))"}) {
		Individual g;
		EXPECT_EQ(read_written(std::string_view(twice).substr(1), set, 0, g), 0u) << twice;
		EXPECT_NE(by_tokens(twice, set, 0).find("given twice"), std::string::npos) << twice;
	}
}

// ---------------------------------------------------------------------------
// The (ctl ...) text kept by tools that change no tree, and records read
// once for every line that repeats them

namespace {

std::string ctl_field(const std::string& record) {
	size_t at = record.find(" (ctl ");
	return record.substr(at, record.size() - 2 - at);  // without the record's ")\n"
}

}  // namespace

TEST(Records, KeptControllerTextIsWhatTheWriterWrites) {
	NodeSet set = every_kind();
	Rng rng(22, 1, "ctl-text", "test");
	long kept = 0, changed = 0;
	for (int i = 0; i < 400; i++) {
		Individual ind = random_individual(set, {"f", "g"}, rng, 40, i % 2);
		ind.id = make_id(3, i), ind.gen = 3;
		std::string text = written(ind, set);
		Individual f;
		ASSERT_EQ(read_written(std::string_view(text).substr(1), set, 0, f, true), text.size() - 2) << text;
		ASSERT_EQ(f.ctl_text, ctl_field(text)) << text;
		ASSERT_EQ(written(f, set), text);
		Individual plain;
		ASSERT_EQ(read_written(std::string_view(text).substr(1), set, 0, plain), text.size() - 2);
		EXPECT_TRUE(plain.ctl_text.empty());
		// Changed by a character: whatever is kept is what the writer writes.
		for (int k = 0; k < 20; k++) {
			std::string t = text;
			size_t at = t.find(" (ctl ") + 1 + rng.below(t.size() - t.find(" (ctl ") - 3);
			change_at(t, at, "() x1.-e05+", rng);
			Individual g;
			if (!read_written(std::string_view(t).substr(1), set, 0, g, true)) continue;
			std::string as_kept = written(g, set);
			g.ctl_text.clear();
			ASSERT_EQ(as_kept, written(g, set)) << t;
			(as_kept == t ? kept : changed)++;
		}
	}
	EXPECT_GT(kept, 100);
	EXPECT_GT(changed, 10);  // numbers such as "1.50": written again, not copied
}

TEST(Records, NumbersWrittenAnotherWayAreWrittenAgain) {
	NodeSet set = standard_with_x();
	for (const char* tree : {"1.50", "-0", "1e0", "+2", "0.1e1", "007"}) {
		std::string text = std::string("(ind (id a) (gen 1) (group 0) (ctl (f (+ x ")+ tree + "))))\n";
		Individual ind;
		ASSERT_GT(read_written(std::string_view(text).substr(1), set, 0, ind, true), 0u) << text;
		EXPECT_TRUE(ind.ctl_text.empty()) << text;
		EXPECT_NE(written(ind, set), text);
	}
	std::string text = "(ind (id a) (gen 1) (group 0) (ctl (f (+ x 1.5))))\n";
	Individual ind;
	ASSERT_GT(read_written(std::string_view(text).substr(1), set, 0, ind, true), 0u);
	EXPECT_EQ(ind.ctl_text, " (ctl (f (+ x 1.5)))");
	EXPECT_EQ(written(ind, set), text);
}

TEST(Records, ChangingATreeDropsTheKeptText) {
	NodeSet set = standard_with_x();
	Rng rng(23, 1, "ctl-text", "ops");
	std::string text = "(ind (id a) (gen 1) (group 0) (ctl (f (+ (* x x) (- x (/ x x))))))\n";
	Individual a = parse_population(text, "in.sx", set, 0, true)[0];
	ASSERT_FALSE(a.ctl_text.empty());
	Individual b = a, c = a;
	for (int i = 0; i < 50 && written(b, set) == text; i++) {
		b = a, c = a;
		crossover_individuals(b, c, rng, 100, set);
	}
	EXPECT_TRUE(b.ctl_text.empty());
	EXPECT_TRUE(c.ctl_text.empty());
	Individual m = a;
	std::string op;
	ASSERT_TRUE(mutate_individual(m, set, rng, 100, &op));
	EXPECT_TRUE(m.ctl_text.empty());
	EXPECT_NE(written(m, set), text);
}

// N random records of generation GEN with controllers f and g of at most
// NODES nodes, written as the tools write them; SCORED gives each a fitness
// and its error term.
static std::vector<std::string> random_lines(const NodeSet& set, Rng& rng, int n, int gen, int nodes, bool scored) {
	std::vector<std::string> lines;
	for (int i = 0; i < n; i++) {
		Individual ind = random_individual(set, {"f", "g"}, rng, nodes, i % 2);
		ind.id = make_id(gen, i), ind.gen = gen;
		if (scored) {
			ind.scored = true, ind.fitness = rng.normal(0, 5);
			ind.terms = {{"error", -ind.fitness}};
		}
		lines.push_back(written(ind, set));
	}
	return lines;
}

TEST(Records, RepeatedLinesAreReadOnceAndPlacedAtTheirOwnLines) {
	NodeSet set = every_kind();
	Rng rng(24, 1, "repeats", "test");
	std::vector<std::string> lines = random_lines(set, rng, 30, 2, 30, true);
	std::string text;
	for (int i = 0; i < 200; i++) {
		std::string l = lines[rng.below(lines.size())];
		if (i % 17 == 0) l = "  " + l;                              // not at column 1
		if (i % 23 == 0) l.insert(l.size() - 1, " ; note");          // more on the line
		if (i % 29 == 0) l.replace(l.find(" (gen"), 1, "\n");         // over two lines
		text += l;
	}
	auto shared = parse_population(text, "in.sx", set, 0, false, true);
	auto plain = parse_population(text, "in.sx", set, 0);
	ASSERT_EQ(shared.size(), plain.size());
	for (size_t i = 0; i < plain.size(); i++) {
		ASSERT_EQ(held(shared[i], set), held(plain[i], set)) << i;
		ASSERT_EQ(shared[i].line, plain[i].line) << i;
		ASSERT_EQ(shared[i].col, plain[i].col) << i;
	}
	// A repeated bad line is refused at the first of them, as without sharing.
	std::string bad = lines[0].substr(0, lines[0].size() - 3) + " 7))\n";
	for (bool share : {false, true}) {
		try {
			parse_population(lines[1] + bad + bad, "in.sx", set, 0, false, share);
			FAIL() << "accepted";
		} catch (const InputError& e) {
			EXPECT_EQ(e.line, 2) << e.where() << ": " << e.what();
		}
	}
}

// With an order list, a repeated line is not copied: the records come back
// once each and the list places every record read; the records it names are
// those read with copies, placed at the first line of each.  A text that
// starts further down its source counts its lines from there.
TEST(Records, RepeatsHeldOnceInReadingOrder) {
	NodeSet set = every_kind();
	Rng rng(31, 1, "order", "test");
	std::vector<std::string> lines = random_lines(set, rng, 20, 3, 25, false);
	std::string text;
	for (int i = 0; i < 150; i++) {
		std::string l = lines[rng.below(lines.size())];
		if (i % 19 == 0) l = " " + l;  // not at column 1: read again
		text += l;
	}
	std::vector<size_t> order;
	auto once = parse_population(text, "in.sx", set, 0, false, true, 1, &order);
	auto copies = parse_population(text, "in.sx", set, 0, false, true);
	ASSERT_EQ(order.size(), copies.size());
	EXPECT_LT(once.size(), copies.size());
	std::vector<bool> used(once.size());
	for (size_t i = 0; i < order.size(); i++) {
		ASSERT_LT(order[i], once.size());
		used[order[i]] = true;
		ASSERT_EQ(held(once[order[i]], set), held(copies[i], set)) << i;
	}
	for (size_t k = 0; k < once.size(); k++) EXPECT_TRUE(used[k]) << k;
	// Lines from 41 on: every record and every error 40 lines down.
	auto later = parse_population(text, "in.sx", set, 0, false, false, 41);
	auto first = parse_population(text, "in.sx", set, 0);
	ASSERT_EQ(later.size(), first.size());
	for (size_t i = 0; i < first.size(); i++) {
		ASSERT_EQ(later[i].line, first[i].line + 40) << i;
		ASSERT_EQ(later[i].col, first[i].col) << i;
	}
	try {
		parse_population(lines[0] + lines[1] + "(ind (id x) (ctl (f (+ x))))\n", "in.sx", set, 0, false, true, 41);
		FAIL() << "accepted";
	} catch (const InputError& e) {
		EXPECT_EQ(e.line, 43) << e.where() << ": " << e.what();
	}
}

// A serving tool reads every generation into the vector of the one before
// (parse_population_into): each record comes out as read anew, whatever
// the record held there before — more or fewer controllers, fields,
// terms, parents, kept text, another layout read by tokens — in every
// mode (kept text, shared repeats, an order list).
TEST(Records, ReadIntoReusedRoomAsReadAnew) {
	NodeSet set = every_kind();
	Rng rng(41, 1, "reuse", "test");
	// Generations of different sizes and kinds of records.
	std::vector<std::string> gens;
	for (int g = 0; g < 8; g++) {
		std::string text;
		int n = 5 + int(rng.below(40));
		for (int i = 0; i < n; i++) {
			std::vector<std::string> names = rng.below(2) ? std::vector<std::string>{"f", "g"} : std::vector<std::string>{"g"};
			Individual ind = random_individual(set, names, rng, 5 + int(rng.below(60)), rng.below(2));
			ind.id = make_id(g, i), ind.gen = g, ind.group = int(rng.below(3));
			if (rng.below(2)) ind.op = "crossover", ind.parents = {make_id(g, i + 1), make_id(g, i + 2)};
			if (rng.below(3)) {
				ind.scored = true, ind.fitness = rng.normal(0, 10), ind.failed = rng.below(5) == 0;
				ind.terms = {{"error", -ind.fitness}};
				if (rng.below(2)) ind.terms.push_back({"hits", double(rng.below(20))}), ind.steps = long(rng.below(900));
			}
			std::string l = written(ind, set);
			switch (rng.below(8)) {
			case 0: l = " " + l; break;                                 // not at column 1
			case 1: l.insert(l.find(" (ctl"), " (zz 1 2)"); break;      // a field passed through
			case 2: l.insert(l.find(" (ctl") + 6, " "); break;          // another layout
			case 3: {                                                    // a number written another way
				size_t at = l.find(".");
				if (at != std::string::npos && at > l.find(" (ctl")) l.insert(at + 1, "0");
				break;
			}
			default: break;
			}
			try {
				parse_population(l, "in.sx", set, 0);
			} catch (const InputError&) {
				continue;  // a change that made it no record
			}
			// A parent chosen twice: the same line again.
			text += l;
			if (rng.below(4) == 0) text += l;
		}
		gens.push_back(text);
	}
	for (int mode = 0; mode < 8; mode++) {
		bool keep = mode & 1, share = mode & 2, ordered = mode & 4;
		std::vector<Individual> pop;
		std::vector<size_t> order, fresh_order;
		for (size_t g = 0; g < gens.size(); g++) {
			parse_population_into(pop, gens[g], "in.sx", set, 0, keep, share, 3, ordered ? &order : nullptr);
			auto fresh = parse_population(gens[g], "in.sx", set, 0, keep, share, 3, ordered ? &fresh_order : nullptr);
			ASSERT_EQ(pop.size(), fresh.size()) << mode << " " << g;
			if (ordered) {
				ASSERT_EQ(order, fresh_order) << mode << " " << g;
			}
			for (size_t i = 0; i < pop.size(); i++) {
				const Individual &a = pop[i], &b = fresh[i];
				ASSERT_EQ(held(a, set), held(b, set)) << mode << " " << g << " " << i;
				ASSERT_EQ(a.line, b.line) << mode << " " << g << " " << i;
				ASSERT_EQ(a.col, b.col);
				ASSERT_EQ(a.ctl_text, b.ctl_text);
				ASSERT_EQ(a.controllers.size(), b.controllers.size());
				ASSERT_EQ(a.extra.size(), b.extra.size());
				ASSERT_EQ(a.steps, b.steps);
				ASSERT_EQ(a.failed, b.failed);
				ASSERT_EQ(a.scored, b.scored);
			}
		}
	}
	// An error in a later generation is the same as read anew.
	std::vector<Individual> pop;
	parse_population_into(pop, gens[0], "in.sx", set, 0);
	std::string bad = gens[1] + "(ind (id x) (ctl (f (+ x))))\n";
	std::string want, got;
	try {
		parse_population(bad, "in.sx", set, 0);
	} catch (const InputError& e) {
		want = e.where() + ": " + e.what();
	}
	try {
		parse_population_into(pop, bad, "in.sx", set, 0);
	} catch (const InputError& e) {
		got = e.where() + ": " + e.what();
	}
	EXPECT_FALSE(want.empty());
	EXPECT_EQ(got, want);
}

// ---------------------------------------------------------------------------
// Trees checked without being built (kCtlTextOnly, gp-select)

TEST(Records, TreesCheckedWithoutBuildingAsParseWrittenReadsThem) {
	NodeSet set = every_kind();
	Rng rng(43, 1, "check-written", "test");
	long same = 0, declined = 0;
	for (int i = 0; i < 300; i++) {
		Individual ind = random_individual(set, {"f"}, rng, 2 + int(rng.below(60)), i % 2);
		std::string tree;
		set.write(tree, ind.controllers[0].tree);
		for (int k = 0; k < 25; k++) {
			std::string t = tree;
			if (k > 0) {
				// Changed by a character, or cut short: numbers written
				// another way ("1.50"), other layouts, broken trees.
				size_t at = rng.below(t.size());
				change_at(t, at, "() x1.-e05+\"\tjoint", rng, 4);
			}
			t += k % 3 ? ")" : ") (g x))";  // what follows a tree in a record
			const char* const b = t.data();
			const char* const e = b + t.size();
			const char *p = b, *q = b;
			Tree built;
			bool as_written = true;
			bool parsed = set.parse_written(p, e, built, &as_written);
			size_t nodes = 0;
			bool checked = set.check_written(q, e, nodes);
			ASSERT_EQ(checked, parsed && as_written) << t;
			if (!checked) {
				declined++;
				continue;
			}
			same++;
			ASSERT_EQ(q, p) << t;
			ASSERT_EQ(nodes, built.size()) << t;
		}
	}
	EXPECT_GT(same, 600);
	EXPECT_GT(declined, 1000);
}

namespace {

// Every record of a text read with kept text and trees, and read with
// kCtlTextOnly: each record's fields, kept text and writing, or the error.
std::string read_as(const std::string& text, const NodeSet& set, int limit, int mode, std::vector<Individual>* room) {
	std::string s;
	try {
		std::vector<Individual> fresh;
		std::vector<Individual>& pop = room ? *room : fresh;
		parse_population_into(pop, text, "in.sx", set, limit, mode, false, 2);
		for (const Individual& ind : pop) {
			s += std::to_string(ind.line) + ":" + std::to_string(ind.col) + " " + written(ind, set);
			s += "kept " + ind.ctl_text + "\n";
			for (const Controller& c : ind.controllers) {
				s += c.name;
				// Without kept text the trees are built either way.
				if (ind.ctl_text.empty()) s += " " + held(ind, set);
				else if (mode == kCtlTextOnly && !c.tree.nodes.empty()) s += " a tree was built";
				s += "\n";
			}
		}
	} catch (const InputError& e) {
		s = std::string("error ") + e.where() + ": " + e.what();
	}
	return s;
}

}  // namespace

TEST(Records, TextOnlyReadsTheRecordsAndErrorsOfKeptText) {
	NodeSet set = every_kind();
	Rng rng(44, 1, "text-only", "test");
	std::vector<Individual> room_kept, room_text;
	long errors = 0, read = 0, kept = 0;
	for (int round = 0; round < 150; round++) {
		std::string text;
		int n = 1 + int(rng.below(8));
		for (int i = 0; i < n; i++) {
			std::vector<std::string> names = rng.below(2) ? std::vector<std::string>{"f", "g"} : std::vector<std::string>{"g"};
			Individual ind = random_individual(set, names, rng, 2 + int(rng.below(50)), rng.below(2));
			ind.id = make_id(4, i), ind.gen = 4;
			if (rng.below(2)) ind.scored = true, ind.fitness = rng.normal(0, 3), ind.terms = {{"error", -ind.fitness}};
			text += written(ind, set);
		}
		for (int k = 0; k < 8; k++) {
			std::string t = text;
			if (k > 0) {
				size_t at = rng.below(t.size());
				change_at(t, at, "() x1.-e05+\"\n;gf", rng);
			}
			int limit = k % 2 ? 0 : 30;
			std::string want = read_as(t, set, limit, 1, nullptr);
			ASSERT_EQ(read_as(t, set, limit, kCtlTextOnly, nullptr), want) << t;
			// Into the room of the records read before, as gp-select reads.
			ASSERT_EQ(read_as(t, set, limit, 1, &room_kept), want) << t;
			ASSERT_EQ(read_as(t, set, limit, kCtlTextOnly, &room_text), want) << t;
			if (want.compare(0, 6, "error ") == 0) errors++;
			else read++, kept += want.find("kept  (ctl") != std::string::npos;
		}
	}
	EXPECT_GT(errors, 100);
	EXPECT_GT(read, 150);
	EXPECT_GT(kept, 150);
}
