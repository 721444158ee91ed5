// Trees: the node set, parsing and writing prefix notation, subtree sizes,
// and evaluation with protected operators and side-effecting Set nodes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "gp/sexpr.hpp"
#include "gp/tree.hpp"
#include "gp_fixture.hpp"

using namespace gp;

namespace {

// x is input 0 and y input 1; (joint knee.l) is input 2; (set a) and
// (set b) write actuators 0 and 1.
NodeSet test_set() {
	NodeSet s = standard_xy();
	s.add_input("Joint", "joint", "knee.l", 2);
	s.add_set("Set", "set", "a", 0);
	s.add_set("Set", "set", "b", 1);
	return s;
}

Tree parse(const NodeSet& set, const std::string& text) {
	Reader r(text, "tree");
	return set.parse(r, r.next_token());
}

std::string text_of(const NodeSet& set, const Tree& t) {
	std::string out;
	set.write(out, t);
	return out;
}

double eval(const std::string& text, double x = 0, double y = 0) {
	NodeSet set = test_set();
	double in[3] = {x, y, 0.25};
	double act[2] = {0, 0};
	return evaluate(parse(set, text), in, act);
}

// Sizes computed the slow way, by recursion over arities.
uint32_t reference_size(const Tree& t, size_t& i, std::vector<uint32_t>& out) {
	size_t me = i++;
	uint32_t size = 1;
	for (int k = 0; k < t.nodes[me].arity; k++) size += reference_size(t, i, out);
	out[me] = size;
	return size;
}

}  // namespace

// ---------------------------------------------------------------------------
// The node set

TEST(NodeSet, StandardSet) {
	NodeSet s;
	s.add_standard();
	EXPECT_EQ(s.config_names(), (std::vector<std::string>{"Add", "Sub", "Mul", "Div", "Iflz", "Sin", "Cos", "Max", "Min",
	                                                       "Fmod", "Const"}));
	EXPECT_EQ(s.functions().size(), 10u);
	ASSERT_EQ(s.terminals().size(), 1u);
	EXPECT_EQ(s.terminals()[0]->op, Op::Const);
	EXPECT_EQ(s.min_function_arity(), 1);
	for (const NodeKind& k : s.kinds()) EXPECT_TRUE(k.enabled) << k.config_name;
	int arity[] = {2, 2, 2, 2, 3, 1, 1, 2, 2, 2, 0};
	for (size_t i = 0; i < s.kinds().size(); i++) EXPECT_EQ(s.kinds()[i].arity, arity[i]) << s.kinds()[i].config_name;
}

TEST(NodeSet, SwitchingKindsOnAndOff) {
	NodeSet s = test_set();
	EXPECT_TRUE(s.enable("Sin", false));
	EXPECT_TRUE(s.enable("Cos", false));
	EXPECT_FALSE(s.enable("Tan", false));
	for (const NodeKind* k : s.functions()) EXPECT_NE(k->op, Op::Sin);
	EXPECT_EQ(s.min_function_arity(), 1);  // the set nodes take one input
	EXPECT_TRUE(s.enable("Set", false));   // both set nodes share one switch
	for (const NodeKind* k : s.functions()) EXPECT_NE(k->op, Op::Set);
	EXPECT_EQ(s.min_function_arity(), 2);
	EXPECT_TRUE(s.enable("Input", false));
	EXPECT_EQ(s.terminals().size(), 2u);  // Const and the joint
	for (const char* f : {"Add", "Sub", "Mul", "Div", "Iflz", "Max", "Min", "Fmod"}) s.enable(f, false);
	EXPECT_TRUE(s.functions().empty());
	EXPECT_EQ(s.min_function_arity(), 0);
	EXPECT_TRUE(s.enable("Sin", true));
	EXPECT_EQ(s.min_function_arity(), 1);
	EXPECT_TRUE(s.has_config_name("Joint"));
	EXPECT_FALSE(s.has_config_name("Balance"));
}

TEST(NodeSet, ConstantsFollowTheConfiguredNormalDistribution) {
	NodeSet s;
	s.add_standard();
	s.const_mean = 5, s.const_dev = 2;
	const NodeKind* c = s.terminals()[0];
	Rng rng(99);
	double sum = 0, sq = 0;
	const int n = 20000;
	for (int i = 0; i < n; i++) {
		Node node = s.make(*c, rng);
		ASSERT_EQ(node.op, Op::Const);
		sum += node.value, sq += node.value * node.value;
	}
	double mean = sum / n, dev = std::sqrt(sq / n - mean * mean);
	EXPECT_NEAR(mean, 5, 0.05);
	EXPECT_NEAR(dev, 2, 0.05);
}

TEST(NodeSet, KindOfTellsInputsApartByIndex) {
	NodeSet s = test_set();
	Tree t = parse(s, "(+ y (joint knee.l))");
	EXPECT_EQ(s.kind_of(t.nodes[1])->symbol, "y");
	EXPECT_EQ(s.kind_of(t.nodes[2])->param, "knee.l");
	Tree u = parse(s, "(set b x)");
	EXPECT_EQ(s.kind_of(u.nodes[0])->param, "b");
}

// ---------------------------------------------------------------------------
// Prefix notation

TEST(TreeSyntax, ThesisExamples) {
	NodeSet s = test_set();
	Tree t = parse(s, "( + 1 2 )");
	EXPECT_EQ(text_of(s, t), "(+ 1 2)");
	double in[3] = {0, 0, 0};
	EXPECT_EQ(evaluate(t, in, nullptr), 3);
	Tree u = parse(s, "( sin ( + 3 ( * 4 5 ) ) )");
	EXPECT_EQ(text_of(s, u), "(sin (+ 3 (* 4 5)))");
	EXPECT_EQ(evaluate(u, in, nullptr), std::sin(23.0));
	EXPECT_EQ(u.size(), 6u);
}

TEST(TreeSyntax, RoundTrip) {
	NodeSet s = test_set();
	for (const char* text :
	     {"x", "-2.5", "(joint knee.l)", "(iflz (- x y) (set a (* 2 x)) (set b (joint knee.l)))",
	      "(fmod (max x 1e-07) (min (cos y) (/ x 0.1)))", "(+ (+ (+ (+ x x) x) x) x)"}) {
		Tree t = parse(s, text);
		EXPECT_EQ(text_of(s, t), text);
		EXPECT_TRUE(parse(s, text_of(s, t)) == t);
	}
}

// A node of no kind of the set is written "?" in its place, a function of
// none "(? ...)" with its inputs; put() writes what write() appends.
TEST(TreeSyntax, NodesOfNoKindWrittenAsQuestionMarks) {
	NodeSet s = test_set();
	Tree t;
	t.nodes = {Node{Op::Call, 2, 7, 1, 0}, Node{Op::Input, 0, 99, 1, 0}, Node{Op::Add, 2, 0, 1, 0},
	           Node{Op::Input, 0, 0, 1, 0}, Node{Op::Const, 0, 0, 1, 2.5}};
	fix_sizes(t);
	EXPECT_EQ(text_of(s, t), "(? ? (+ x 2.5))");
	std::vector<char> room(s.written_room(t) + 1, '#');
	char* end = s.put(room.data(), t);
	EXPECT_EQ(std::string(room.data(), end), "(? ? (+ x 2.5))");
	Tree leaf;
	leaf.nodes = {Node{Op::Input, 0, 1, 1, 0}};
	EXPECT_EQ(text_of(s, leaf), "y");
	EXPECT_EQ(text_of(s, Tree{}), "");
}

// parse_written's table of one-character symbols: a Set node of one
// character ("(s x)") marks the tree as having side effects, read from the
// characters as by tokens; a digit alone is a constant, not a terminal.
TEST(TreeSyntax, OneCharacterSymbolsReadFromTheCharactersAsByTokens) {
	NodeSet s = standard_xy();
	s.add_set("Set", "s", "", 0);
	s.add_input("Seven", "7", "", 1);
	for (const char* text : {"(+ x (s y))", "(s (s x))", "(* x y)", "(+ 7 x)", "(s 7)"}) {
		Tree by_tokens = parse(s, text);
		Tree written;
		const char* p = text;
		ASSERT_TRUE(s.parse_written(p, text + std::strlen(text), written)) << text;
		EXPECT_EQ(p, text + std::strlen(text)) << text;
		EXPECT_TRUE(written == by_tokens) << text;
		EXPECT_EQ(written.side_effects, by_tokens.side_effects) << text;
		EXPECT_EQ(written.side_effects, std::strchr(text, 's') != nullptr) << text;
		EXPECT_EQ(written.nodes.back().op, text[std::strlen(text) - 2] == '7' ? Op::Const : by_tokens.nodes.back().op) << text;
	}
}

// Trees longer and deeper than parse_written's first buffers (256 nodes,
// 256 open lists), read twice in turn so each read starts from buffers the
// one before grew: the tree parse() reads, with parameters, constants and
// Set nodes along the way; check_written counts the same nodes.
TEST(TreeSyntax, LongAndDeepTreesReadFromTheCharactersAsByTokens) {
	NodeSet s = test_set();
	for (size_t n : {255u, 256u, 257u, 600u, 5000u, 40000u}) {
		// A left spine n lists deep, and a right one: (+ (+ ... x) 1.5) ... and (* x (* y ...)).
		std::string left, right;
		for (size_t i = 0; i < n; i++) left += "(+ ", right += i % 3 ? "(* (joint knee.l) " : "(set a ";
		left += "x";
		right += "-2.25";
		for (size_t i = 0; i < n; i++) left += " 1.5)", right += ")";
		for (const std::string& text : {left, right, left}) {
			Tree by_tokens = parse(s, text);
			Tree written;
			const char* p = text.data();
			ASSERT_TRUE(s.parse_written(p, text.data() + text.size(), written)) << n;
			EXPECT_EQ(p, text.data() + text.size()) << n;
			EXPECT_TRUE(written == by_tokens) << n;
			EXPECT_EQ(written.side_effects, by_tokens.side_effects) << n;
			size_t nodes = 0;
			const char* q = text.data();
			ASSERT_TRUE(s.check_written(q, text.data() + text.size(), nodes)) << n;
			EXPECT_EQ(nodes, by_tokens.size()) << n;
		}
	}
}

// put() copies a kind's text in one block when it fits, and longer ones
// (a long parameter) from the strings, in one tree; a node of no kind of
// the set is "?".
TEST(TreeSyntax, ShortAndLongTextsWrittenInOneTree) {
	NodeSet s = test_set();
	s.add_input("Long", "joint", "hip.left.flexion.angle", 3);
	s.add_set("LongSet", "set", "shoulder.right.torque", 2);
	const std::string text =
	    "(+ (set shoulder.right.torque (joint hip.left.flexion.angle)) (* (joint knee.l) (set a (- x 2.5))))";
	Tree t = parse(s, text);
	EXPECT_EQ(text_of(s, t), text);
	char buf[512];
	EXPECT_EQ(std::string(buf, s.put(buf, t)), text);
	Tree unknown = t;
	unknown.nodes[2].index = 9;   // an input slot no kind reads
	unknown.nodes[1].index = 7;   // an actuator no kind writes
	EXPECT_EQ(text_of(s, unknown), "(+ (? ?) (* (joint knee.l) (set a (- x 2.5))))");
}

TEST(TreeSyntax, ATerminalInParenthesesIsTheTerminal) {
	NodeSet s = test_set();
	EXPECT_TRUE(parse(s, "(+ (x) 1)") == parse(s, "(+ x 1)"));
}

TEST(TreeSyntax, ParsingFromAnSexp) {
	NodeSet s = test_set();
	Sexp e = parse_all("(* x (joint knee.l))", "t")[0];
	Tree t = s.parse(e, "t");
	EXPECT_EQ(text_of(s, t), "(* x (joint knee.l))");
	EXPECT_EQ(to_string(s.to_sexp(t)), "(* x (joint knee.l))");
}

TEST(TreeSyntax, UnknownParameter) {
	NodeSet s = test_set();
	Reader r("(+ x (joint ankle))", "t");
	try {
		s.parse(r, r.next_token());
		FAIL() << "no error";
	} catch (const InputError& e) {
		EXPECT_EQ(e.line, 1);
		EXPECT_EQ(e.col, 7);
		EXPECT_NE(std::string(e.what()).find("unknown node 'joint ankle'"), std::string::npos) << e.what();
	}
}

TEST(TreeSyntax, DisabledKindsStillRead) {
	// A population written before a switch changed must still load.
	NodeSet s = test_set();
	s.enable("Sin", false);
	EXPECT_EQ(parse(s, "(sin x)").size(), 2u);
}

TEST(TreeSyntax, DeepTreesParseWithoutRecursion) {
	NodeSet s = test_set();
	const int depth = 200000;
	std::string text;
	for (int i = 0; i < depth; i++) text += "(sin ";
	text += "x";
	text.append(depth, ')');
	Tree t = parse(s, text);
	ASSERT_EQ(t.size(), size_t(depth) + 1);
	EXPECT_EQ(t.nodes[0].size, uint32_t(depth) + 1);
	EXPECT_EQ(t.nodes[depth].size, 1u);
	// Records refuse it through their node limit before anything walks it.
}

// ---------------------------------------------------------------------------
// Subtree sizes

TEST(FixSizes, MatchesTheArities) {
	NodeSet s = test_set();
	Tree t = parse(s, "(+ (sin x) (iflz x 1 (* x y)))");
	std::vector<uint32_t> want = {9, 2, 1, 6, 1, 1, 3, 1, 1};
	ASSERT_EQ(t.size(), want.size());
	for (size_t i = 0; i < want.size(); i++) EXPECT_EQ(t.nodes[i].size, want[i]) << i;
	for (Node& n : t.nodes) n.size = 77;
	fix_sizes(t);
	for (size_t i = 0; i < want.size(); i++) EXPECT_EQ(t.nodes[i].size, want[i]) << i;
}

TEST(FixSizes, RandomTrees) {
	Rng rng(5);
	for (int trial = 0; trial < 500; trial++) {
		// A random well-formed prefix sequence of arities.
		Tree t;
		int pending = 1;
		while (pending > 0) {
			int arity = t.size() + pending < 60 ? int(rng.below(4)) : 0;
			t.nodes.push_back(Node{arity ? Op::Add : Op::Const, uint8_t(arity), 0, 0, 0});
			pending += arity - 1;
		}
		fix_sizes(t);
		std::vector<uint32_t> want(t.size());
		size_t i = 0;
		reference_size(t, i, want);
		ASSERT_EQ(i, t.size());
		for (size_t k = 0; k < t.size(); k++) ASSERT_EQ(t.nodes[k].size, want[k]);
	}
}

TEST(FixSizes, Empty) {
	Tree t;
	fix_sizes(t);
	EXPECT_EQ(t.size(), 0u);
	EXPECT_EQ(evaluate(t, nullptr, nullptr), 0);
}

TEST(TreeEquality, ComparesShapeKindsAndConstants) {
	NodeSet s = test_set();
	EXPECT_TRUE(parse(s, "(+ x 1)") == parse(s, "(+ x 1)"));
	EXPECT_FALSE(parse(s, "(+ x 1)") == parse(s, "(+ x 2)"));
	EXPECT_FALSE(parse(s, "(+ x 1)") == parse(s, "(+ y 1)"));
	EXPECT_FALSE(parse(s, "(+ x 1)") == parse(s, "(- x 1)"));
	EXPECT_FALSE(parse(s, "(+ x 1)") == parse(s, "(sin x)"));
}

// ---------------------------------------------------------------------------
// Evaluation

TEST(Evaluate, EachOperator) {
	EXPECT_EQ(eval("(+ 2 3)"), 5);
	EXPECT_EQ(eval("(- 2 3)"), -1);
	EXPECT_EQ(eval("(* 2 3)"), 6);
	EXPECT_EQ(eval("(/ 3 2)"), 1.5);
	EXPECT_EQ(eval("(sin 0.5)"), std::sin(0.5));
	EXPECT_EQ(eval("(cos 0.5)"), std::cos(0.5));
	EXPECT_EQ(eval("(max -1 4)"), 4);
	EXPECT_EQ(eval("(max 4 -1)"), 4);
	EXPECT_EQ(eval("(min -1 4)"), -1);
	EXPECT_EQ(eval("(min 4 -1)"), -1);
	EXPECT_EQ(eval("(fmod 7 3)"), 1);
	EXPECT_EQ(eval("(fmod -7 3)"), -1);
	EXPECT_EQ(eval("(fmod 7.5 -2)"), 1.5);
	EXPECT_EQ(eval("-4.25"), -4.25);
	EXPECT_EQ(eval("x", 3, 4), 3);
	EXPECT_EQ(eval("y", 3, 4), 4);
	EXPECT_EQ(eval("(joint knee.l)"), 0.25);
	EXPECT_EQ(eval("(- x y)", 10, 4), 6);  // order of inputs
	EXPECT_EQ(eval("(/ x y)", 10, 4), 2.5);
}

TEST(Evaluate, ProtectedDivide) {
	EXPECT_EQ(eval("(/ 5 0)"), 1);
	EXPECT_EQ(eval("(/ 0 0)"), 1);
	EXPECT_EQ(eval("(/ 5 9e-07)"), 1);
	EXPECT_EQ(eval("(/ 5 -9e-07)"), 1);
	EXPECT_EQ(eval("(/ -5 x)", 1e-300), 1);
	EXPECT_DOUBLE_EQ(eval("(/ 5 1e-06)"), 5e6);  // 1e-6 itself divides
	EXPECT_DOUBLE_EQ(eval("(/ 5 -2e-06)"), -2.5e6);
}

TEST(Evaluate, ProtectedFmodReturnsItsFirstInput) {
	EXPECT_EQ(eval("(fmod 7 0)"), 7);
	EXPECT_EQ(eval("(fmod -7 9e-07)"), -7);
	EXPECT_EQ(eval("(fmod 7 x)", -1e-9), 7);
	EXPECT_DOUBLE_EQ(eval("(fmod 1 3e-06)"), std::fmod(1, 3e-06));
}

TEST(Evaluate, IflzTestsLessThanZero) {
	EXPECT_EQ(eval("(iflz -1 2 3)"), 2);
	EXPECT_EQ(eval("(iflz 0 2 3)"), 3);
	EXPECT_EQ(eval("(iflz 1 2 3)"), 3);
	EXPECT_EQ(eval("(iflz x 2 3)", -1e-300), 2);
	EXPECT_EQ(eval("(iflz x 2 3)", NAN), 3);  // NaN is not less than zero
}

TEST(Evaluate, SetNodesAddToActuatorsAndReturnTheirInput) {
	NodeSet s = test_set();
	double in[3] = {1.5, 0, 0};
	double act[2] = {10, 20};
	Tree t = parse(s, "(+ (set a 2) (+ (set a x) (set b 3)))");
	EXPECT_EQ(evaluate(t, in, act), 6.5);
	EXPECT_EQ(act[0], 13.5);
	EXPECT_EQ(act[1], 23);
}

TEST(Evaluate, IflzRunsOnlyTheBranchItReturns) {
	NodeSet s = test_set();
	Tree t = parse(s, "(iflz x (+ (set a 1) (set a 2)) (* (set b 3) (set b 4)))");
	double in[3] = {-1, 0, 0};
	double act[2] = {0, 0};
	EXPECT_EQ(evaluate(t, in, act), 3);
	EXPECT_EQ(act[0], 3);
	EXPECT_EQ(act[1], 0);
	in[0] = 1, act[0] = act[1] = 0;
	EXPECT_EQ(evaluate(t, in, act), 12);
	EXPECT_EQ(act[0], 0);
	EXPECT_EQ(act[1], 7);
}

TEST(Evaluate, IflzConditionRunsAndEvaluationContinuesAfterIt) {
	NodeSet s = test_set();
	// The condition's side effect happens; after the skipped branch the
	// sibling of the iflz is still evaluated.
	Tree t = parse(s, "(+ (iflz (set b x) (iflz y (set a 100) (set a 200)) (set b 1000)) (set a 7))");
	double in[3] = {-1, 1, 0};
	double act[2] = {0, 0};
	EXPECT_EQ(evaluate(t, in, act), 207);
	EXPECT_EQ(act[0], 207);
	EXPECT_EQ(act[1], -1);
	in[0] = 2, act[0] = act[1] = 0;
	EXPECT_EQ(evaluate(t, in, act), 1007);
	EXPECT_EQ(act[0], 7);
	EXPECT_EQ(act[1], 1002);
}

TEST(Evaluate, NonFiniteValuesPropagateWithoutCrashing) {
	EXPECT_EQ(eval("(* x x)", 1e200), INFINITY);
	EXPECT_EQ(eval("(/ x 1e-05)", 1e308), INFINITY);
	EXPECT_TRUE(std::isnan(eval("(- (* x x) (* x x))", 1e200)));
	EXPECT_TRUE(std::isnan(eval("(sin x)", INFINITY)));
	EXPECT_TRUE(std::isnan(eval("(fmod x 2)", INFINITY)));
	EXPECT_TRUE(std::isnan(eval("(+ x 1)", NAN)));
	EXPECT_TRUE(std::isnan(eval("(/ 1 x)", NAN)));
	EXPECT_EQ(eval("(/ 1 x)", INFINITY), 0);
	EXPECT_TRUE(std::isnan(eval("(/ x x)", INFINITY)));
}
