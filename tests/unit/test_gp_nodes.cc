// Node kinds defined as data (lib/gp/nodes.cc): reading definitions and
// their errors, storing and breeding defined nodes by name, and evaluating
// them (expanded, compiled, over points) exactly as their bodies written out
// by hand; ADFs (gp-nodes(7)): their kinds, the bodies' scope, and calls
// expanded into each individual's own bodies.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "gp/config.hpp"
#include "gp/nodes.hpp"
#include "gp/ops.hpp"
#include "problems/load.hpp"
#include "gp/program.hpp"
#include "gp/tree.hpp"
#include "gp_fixture.hpp"

namespace {

using gp::Individual;
using gp::InputError;
using gp::NodeSet;
using gp::Op;
using gp::Tree;

const char* kDefs =
    "; test definitions\n"
    "(node cube (args x) (* x (* x x)))\n"
    "(node clamp (args (v number) lo hi) (max lo (min hi v)))\n"
    "(node quad (args x) (* x (cube x)))\n"  // uses one defined above
    "(node pick (args a b) (iflz a b (cube b)))\n"
    "(node both (args a b) (+ (mean a b) (twice b)))\n"  // uses ones defined below
    "(node mean (args a b) (* 0.5 (+ a b)))\n"
    "(node twice (args t) (+ t t))\n"
    "(node unused (args a b) (sin b))\n"
    "(node lean () (- x y))\n";

NodeSet defined_xy() {
	NodeSet s = standard_xy();
	gp::define_nodes(s, gp::parse_all(kDefs, "defs.sx"), "defs.sx");
	return s;
}

Tree parse(const NodeSet& s, const std::string& text) {
	gp::Reader r(text, "test");
	return s.parse(r, r.next_token());
}

std::string text(const NodeSet& s, const Tree& t) {
	std::string out;
	s.write(out, t);
	return out;
}

bool same_double(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

InputError define_error(const std::string& defs) {
	NodeSet s = standard_xy();
	try {
		gp::define_nodes(s, gp::parse_all(defs, "bad.sx"), "bad.sx");
	} catch (const InputError& e) {
		return e;
	}
	ADD_FAILURE() << "no error for " << defs;
	return InputError("", 0, 0, "");
}

// A reference evaluator written from the definition of a defined node (its
// arguments evaluated once, first to last, then its body with them bound),
// sharing nothing with the expander.
double reference(const NodeSet& s, const Tree& t, size_t& i, const double* in, double* act,
                 const std::vector<double>* args) {
	const gp::Node& n = t.nodes[i++];
	auto child = [&]() { return reference(s, t, i, in, act, args); };
	switch (n.op) {
	case Op::Const: return n.value;
	case Op::Input: return in[n.index];
	case Op::Arg: return (*args)[n.index];
	case Op::Add: { double a = child(); return a + child(); }
	case Op::Sub: { double a = child(); return a - child(); }
	case Op::Mul: { double a = child(); return a * child(); }
	case Op::Div: { double a = child(), b = child(); return std::fabs(b) < 1e-6 ? 1.0 : a / b; }
	case Op::Max: { double a = child(); return std::max(a, child()); }
	case Op::Min: { double a = child(); return std::min(a, child()); }
	case Op::Fmod: { double a = child(), b = child(); return std::fabs(b) < 1e-6 ? a : std::fmod(a, b); }
	case Op::Sin: return std::sin(child());
	case Op::Cos: return std::cos(child());
	case Op::Iflz: {
		double c = child();
		double a = child(), b = child();  // both: the trees here are pure
		return c < 0 ? a : b;
	}
	case Op::Set: { double v = child(); act[n.index] += v; return v; }
	case Op::Call: {
		std::vector<double> values;
		for (int k = 0; k < n.arity; k++) values.push_back(child());
		const gp::Definition& d = s.definitions()[n.index];
		size_t j = 0;
		return reference(s, d.body, j, in, act, &values);
	}
	default: ADD_FAILURE() << "op " << int(n.op); return 0;
	}
}

double reference(const NodeSet& s, const Tree& t, const double* in) {
	size_t i = 0;
	double act[4] = {0, 0, 0, 0};
	return reference(s, t, i, in, act, nullptr);
}

}  // namespace

TEST(DefinedNodes, ReadAsKindsOfTheNodeSet) {
	NodeSet s = defined_xy();
	ASSERT_EQ(s.definitions().size(), 9u);
	const gp::NodeKind* clamp = s.find("clamp");
	ASSERT_NE(clamp, nullptr);
	EXPECT_EQ(clamp->op, Op::Call);
	EXPECT_EQ(clamp->arity, 3);
	EXPECT_EQ(clamp->config_name, "clamp");
	const gp::NodeKind* lean = s.find("lean");
	ASSERT_NE(lean, nullptr);
	EXPECT_EQ(lean->arity, 0);
	// Switched like the built-in kinds.
	EXPECT_TRUE(s.enable("clamp", false));
	for (const gp::NodeKind* k : s.functions()) EXPECT_NE(k->symbol, "clamp");
	bool lean_terminal = false;
	for (const gp::NodeKind* k : s.terminals()) lean_terminal |= k->symbol == "lean";
	EXPECT_TRUE(lean_terminal);
}

TEST(DefinedNodes, StoredByName) {
	NodeSet s = defined_xy();
	for (const char* t : {"(clamp x -1 1)", "(+ (cube (quad x)) lean)", "(both (pick x y) (twice 2.5))", "lean"}) {
		Tree tree = parse(s, t);
		EXPECT_EQ(text(s, tree), t);
		EXPECT_EQ(parse(s, text(s, tree)), tree);
	}
	// One node each, however large the body.
	EXPECT_EQ(parse(s, "(quad x)").size(), 2u);
}

TEST(DefinedNodes, ExpandToTheBodyWrittenOutByHand) {
	NodeSet s = defined_xy();
	// Leaf arguments are written in place: the very tree written by hand.
	EXPECT_EQ(s.expand(parse(s, "(clamp x -1 1)")), parse(s, "(max -1 (min 1 x))"));
	EXPECT_EQ(s.expand(parse(s, "(quad y)")), parse(s, "(* y (* y (* y y)))"));
	EXPECT_EQ(s.expand(parse(s, "(+ lean 1)")), parse(s, "(+ (- x y) 1)"));
	// An argument used once is written in place too; one never used goes.
	EXPECT_EQ(s.expand(parse(s, "(mean (sin x) (cos y))")), parse(s, "(* 0.5 (+ (sin x) (cos y)))"));
	EXPECT_EQ(s.expand(parse(s, "(unused (sin x) y)")), parse(s, "(sin y)"));
	// An argument used more than once is computed once, into a local.
	Tree shared = s.expand(parse(s, "(cube (+ x 1))"));
	int lets = 0, locals = 0, adds = 0;
	for (const gp::Node& n : shared.nodes) lets += n.op == Op::Let, locals += n.op == Op::Local, adds += n.op == Op::Add;
	EXPECT_EQ(lets, 1);
	EXPECT_EQ(locals, 3);
	EXPECT_EQ(adds, 1);
	EXPECT_EQ(shared.locals, 1);
	// A tree without defined nodes is left as it is, and needs no expanding
	// (an evaluator then compiles it where it is).
	Tree plain = parse(s, "(+ x (sin y))");
	EXPECT_EQ(s.expand(plain), plain);
	EXPECT_FALSE(s.needs_expanding(plain));
	EXPECT_TRUE(s.needs_expanding(parse(s, "(+ x (cube y))")));
	EXPECT_FALSE(standard_xy().needs_expanding(plain));
}

TEST(DefinedNodes, CompiledAsTheirBodiesWrittenOutByHand) {
	NodeSet s = defined_xy();
	gp::Program a = gp::compile(parse(s, "(+ (clamp x -1 1) (cube y))"), s);
	gp::Program b = gp::compile(parse(s, "(+ (max -1 (min 1 x)) (* y (* y y)))"));
	ASSERT_EQ(a.code.size(), b.code.size());
	for (size_t i = 0; i < a.code.size(); i++) {
		EXPECT_EQ(a.code[i].code, b.code[i].code) << i;
		EXPECT_EQ(a.code[i].index, b.code[i].index) << i;
	}
	// A shared argument makes a program shorter than the hand-written one
	// (compiled as written: shared, lib/gp/share.cc, it is as short).
	gp::Program c = gp::compile(parse(s, "(cube (sin (+ x y)))"), s);
	gp::Program d = gp::compile(parse(s, "(* (sin (+ x y)) (* (sin (+ x y)) (sin (+ x y))))"), false);
	EXPECT_LT(c.code.size(), d.code.size());
	EXPECT_EQ(gp::compile(d.tree).code.size(), c.code.size());
	for (double x : {-2.0, -0.3, 0.0, 0.9, 4.0}) {
		double in[2] = {x, 0.5 - x};
		EXPECT_TRUE(same_double(gp::run(c, in, nullptr), gp::run(d, in, nullptr))) << x;
		EXPECT_TRUE(same_double(gp::run(a, in, nullptr), gp::run(b, in, nullptr))) << x;
	}
}

TEST(DefinedNodes, EveryEvaluatorAgreesWithTheDefinition) {
	NodeSet s = defined_xy();
	std::vector<double> xs, ys;
	for (int j = 0; j < 40; j++) xs.push_back(-2 + 0.1 * j), ys.push_back(std::cos(j));
	const double* cols[2] = {xs.data(), ys.data()};
	int with_defined = 0, with_locals = 0;
	for (int i = 0; i < 300; i++) {
		gp::Rng rng(11, 1, std::to_string(i), "t");
		Tree t = i % 2 ? gp::full_tree(s, rng, 40) : gp::grow_tree(s, rng, 40);
		Tree e = s.expand(t);
		bool defined = false;
		for (const gp::Node& n : t.nodes) defined |= n.op == Op::Call;
		with_defined += defined;
		with_locals += e.locals > 0;
		gp::Program p = gp::compile(t, s);
		std::vector<double> out(xs.size());
		gp::evaluate_points(e, cols, 2, xs.size(), out.data());
		Tree folded = gp::fold_constants(e);
		for (size_t j = 0; j < xs.size(); j++) {
			double in[2] = {xs[j], ys[j]};
			double want = reference(s, t, in);
			ASSERT_TRUE(same_double(gp::evaluate(e, in, nullptr), want)) << "tree " << i << ": " << text(s, t);
			ASSERT_TRUE(same_double(gp::run(p, in, nullptr), want)) << "tree " << i << ": " << text(s, t);
			ASSERT_TRUE(same_double(out[j], want)) << "tree " << i << ": " << text(s, t);
			ASSERT_TRUE(same_double(gp::evaluate(folded, in, nullptr), want)) << "tree " << i;
			Tree side = e;
			side.side_effects = true;  // the recursive evaluator
			double act[2] = {0, 0};
			ASSERT_TRUE(same_double(gp::evaluate(side, in, act), want)) << "tree " << i;
		}
	}
	EXPECT_GT(with_defined, 200);
	EXPECT_GT(with_locals, 50);
}

TEST(DefinedNodes, AnArgumentWithASideEffectRunsOnce) {
	NodeSet s;
	s.add_standard();
	s.add_input("Joint", "joint", "a", 0);
	s.add_set("Set", "set", "a", 0);
	gp::define_nodes(s,
	                 gp::parse_all("(node twice (args t) (+ t t))\n"
	                               "(node kick (args v) (set a (* 2 v)))\n"
	                               "(node skip (args c v) (iflz c 0 v))\n",
	                               "fx.sx"),
	                 "fx.sx");
	double in[1] = {0.25};
	double act[1] = {0};
	// Each argument once, first to last, before the body.
	EXPECT_EQ(gp::evaluate(s.expand(parse(s, "(twice (set a 1.5))")), in, act), 3);
	EXPECT_EQ(act[0], 1.5);
	act[0] = 0;
	EXPECT_EQ(gp::run(gp::compile(parse(s, "(twice (set a 1.5))"), s), in, act), 3);
	EXPECT_EQ(act[0], 1.5);
	act[0] = 0;
	EXPECT_EQ(gp::run(gp::compile(parse(s, "(skip -1 (set a 2))"), s), in, act), 0);
	EXPECT_EQ(act[0], 2);  // evaluated though the body does not use it
	act[0] = 0;
	// A behaviour primitive: a body with a side effect of its own.
	EXPECT_EQ(gp::run(gp::compile(parse(s, "(kick (joint a))"), s), in, act), 0.5);
	EXPECT_EQ(act[0], 0.5);
}

TEST(DefinedNodes, SurviveBreedingAsSingleNodes) {
	NodeSet s = defined_xy();
	s.enable("Const", false);
	int calls = 0;
	for (int i = 0; i < 200; i++) {
		gp::Rng rng(5, 2, std::to_string(i), "b");
		Tree a = gp::grow_tree(s, rng, 30), b = gp::full_tree(s, rng, 30);
		gp::crossover(a, b, rng, 30);
		gp::Mutation m;
		gp::mutate_any(a, s, rng, 30, &m);
		for (const Tree* t : {&a, &b}) {
			ASSERT_LE(t->size(), 30u);
			for (const gp::Node& n : t->nodes)
				if (n.op == Op::Call) {
					calls++;
					ASSERT_EQ(n.arity, s.definitions()[n.index].arity);
				}
			ASSERT_EQ(parse(s, text(s, *t)), *t) << text(s, *t);
		}
	}
	EXPECT_GT(calls, 100);
}

TEST(DefinedNodes, ErrorsNameThePlace) {
	struct Case {
		const char* defs;
		int line, col;
		const char* says;
	} cases[] = {
	    {"(node f (args x) (+ x (f x)))", 1, 24, "uses itself"},
	    {"(node f (args x) (g x))\n(node g (args y)\n  (* y (f y)))", 3, 9, "cyclic definitions: f -> g -> f"},
	    {"(node f (args x) (+ x z))", 1, 23, "unknown node 'z'"},
	    {"(node f (args x) (+ x))", 1, 18, "node '+' takes 2 inputs, got 1"},
	    {"(node f (args x) (* x x))\n(node g (args y) (f y y))", 2, 18, "node 'f' takes 1 input, got 2"},
	    {"(node sin (args x) x)", 1, 7, "node 'sin' is already a node"},
	    {"(node x () 1)", 1, 7, "node 'x' is already a node"},
	    {"(node Add () 1)", 1, 7, "already a node"},
	    {"(node population () 1)", 1, 7, "is a config key"},
	    {"(node f () 1)\n(node f () 2)", 2, 7, "defined twice"},
	    {"(node f (args (x int)) x)", 1, 18, "unknown type 'int'"},
	    {"(node f (args x x) x)", 1, 17, "argument 'x' given twice"},
	    {"(node 3f () 1)", 1, 7, "a node's name is a word"},
	    {"(nod f () 1)", 1, 1, "expected (node NAME"},
	    {"(node f (params x) x)", 1, 9, "expected (args"},
	};
	for (const Case& c : cases) {
		InputError e = define_error(c.defs);
		EXPECT_EQ(e.source, "bad.sx") << c.defs;
		EXPECT_EQ(e.line, c.line) << c.defs << ": " << e.what();
		EXPECT_EQ(e.col, c.col) << c.defs << ": " << e.what();
		EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << c.defs << ": " << e.what();
	}
}

// ---------------------------------------------------------------------------
// Through the config and the problem

namespace {

std::string write_file(const std::string& name, const std::string& text) {
	std::string path = scratch_path(name);
	std::ofstream(path) << text;
	return path;
}

}  // namespace

TEST(DefinedNodes, NamedByTheConfigAndSwitchedThere) {
	write_file("shape.sx", "(node cube (args x) (* x (* x x)))\n(node clamp (args x lo hi) (max lo (min hi x)))\n");
	std::string cfg = write_file("nodes.cfg", "character " + gp::share_dir() +
	                                              "/characters/quartic.sx\nnodes shape.sx\nclamp 0\nSin 0\n");
	gp::Config c;
	c.load(cfg);
	auto p = gp::load_problem(c);
	const gp::NodeKind* cube = p->nodes().find("cube");
	const gp::NodeKind* clamp = p->nodes().find("clamp");
	ASSERT_TRUE(cube && clamp);
	EXPECT_TRUE(cube->enabled);
	EXPECT_FALSE(clamp->enabled);
	// The dump names the file by its absolute path and keeps the switch.
	std::string d = c.dump();
	EXPECT_NE(d.find("nodes /"), std::string::npos) << d;
	EXPECT_NE(d.find("clamp 0\n"), std::string::npos) << d;
}

TEST(DefinedNodes, ASwitchForNoNodeIsAnUnknownKey) {
	write_file("shape2.sx", "(node cube (args x) (* x (* x x)))\n");
	std::string cfg = write_file("typo.cfg", "character quartic\nnodes shape2.sx\n\ncubee 0\n");
	gp::Config c;
	c.load(cfg);
	try {
		gp::load_problem(c);
		FAIL() << "no error";
	} catch (const InputError& e) {
		EXPECT_EQ(e.source, cfg);
		EXPECT_EQ(e.line, 4);
		EXPECT_NE(std::string(e.what()).find("unknown key 'cubee'"), std::string::npos) << e.what();
	}
}

TEST(DefinedNodes, InsideTheCharacterFile) {
	std::string dat = gp::share_dir() + "/characters/quartic.dat";
	std::string ch = write_file("q.sx", "(regression (inputs x) (table " + dat +
	                                        ")\n (nodes (node sq (args a) (* a a))\n        (node cube (args a) (* a (sq a)))))\n");
	gp::Config c;
	c.set("character", ch, "test", 1, 1);
	auto p = gp::load_problem(c);
	ASSERT_NE(p->nodes().find("cube"), nullptr);
	std::string bad = write_file("qbad.sx", "(regression (inputs x) (table " + dat + ")\n (nodes (node sq (args a) (* a b))))\n");
	c.set("character", bad, "test", 1, 1);
	try {
		gp::load_problem(c);
		FAIL() << "no error";
	} catch (const InputError& e) {
		EXPECT_EQ(e.source, bad);
		EXPECT_EQ(e.line, 2);
		EXPECT_NE(std::string(e.what()).find("unknown node 'b'"), std::string::npos) << e.what();
	}
}

// ---------------------------------------------------------------------------
// ADFs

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

TEST(Adf, EvaluatedAsTheBodyWrittenOutByHand) {
	NodeSet s = adf_xy(2, 2, 12);
	Individual ind = adf_record(s, "(ind (id a) (adf (adf0 (* a0 (+ a1 a1))) (adf1 (- a1 a0))) (ctl (f (adf0 x (adf1 y x)))))");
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
	Individual other = adf_record(s, "(ind (id b) (adf (adf0 (+ a0 a1)) (adf1 a0)) (ctl (f (adf0 x (adf1 y x)))))");
	double in[2] = {2, 5};
	EXPECT_EQ(gp::evaluate(s.expand(other.controllers[0].tree, other.adf_trees()), in, nullptr), 7);
	// With no bodies given there is no value.
	EXPECT_TRUE(std::isnan(gp::evaluate(s.expand(ind.controllers[0].tree), in, nullptr)));
}
