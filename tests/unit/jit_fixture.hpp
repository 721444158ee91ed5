// What the tests of native code share (test_gp_jit.cc, test_gp_jit_lanes.cc):
// a node set with every kind of instruction, values that make every corner
// of the functions, and the comparison they make.
#pragma once
#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gp/nodes.hpp"
#include "gp/program_codes.hpp"
#include "gp/sexpr.hpp"
#include "gp/tree.hpp"
#include "gp_fixture.hpp"

inline bool same_double(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

inline gp::Tree parse(const gp::NodeSet& set, const std::string& text) {
	gp::Reader r(text, "t");
	return set.parse(r, r.next_token());
}

// The standard set, an oscillator (clock in slot 2, phase in 3) and defined
// nodes whose shared arguments become locals.
inline gp::NodeSet jit_set() {
	gp::NodeSet s = standard_xy();
	s.add_oscillator("Osc", "osc", 2);
	const char* defs =
	    "(node cube (args x) (* x (* x x)))\n"
	    "(node pick (args a b) (iflz a b (fmod b a)))\n"
	    "(node ratio (args a b) (/ (- a b) (max a (min b a))))\n"
	    "(node wobble (args a) (sin (* a (cos a))))\n";
	std::string all = defs;
	// A local as either input of each function, fused into it (forms fl, sl).
	for (const char* f : {"+", "-", "*", "/", "max", "min", "fmod"})
		all += std::string("(node local") + std::to_string(all.size()) + " (args a) (" + f + " a (" + f +
		       " (sin a) a)))\n";
	gp::define_nodes(s, gp::parse_all(all, "defs.sx"), "defs.sx");
	return s;
}

// Values that make every corner of the functions: NaN, infinities, signed
// zeros, denormals, divisors just inside and outside 1e-6, large and plain.
inline const double kOdd[] = {NAN, INFINITY, -INFINITY, 0.0, -0.0, 5e-324, -2.5e-310, 1e-6, -1e-6,
                              std::nextafter(1e-6, 0.0), -std::nextafter(1e-6, 0.0), std::nextafter(1e-6, 1.0),
                              1e-7, 1e300, -3.5, 0.7, 2.0, -1.25};
constexpr int kOddCount = int(sizeof kOdd / sizeof kOdd[0]);

// Each binary function in each form (stack, fused constant, input or
// local, two leaves), constants among them that decide a guard when
// compiling: the texts of the trees, over inputs x and y.
inline std::vector<std::string> binary_forms() {
	std::vector<std::string> out;
	for (const char* f : {"+", "-", "*", "/", "max", "min", "fmod"})
		for (const char* form : {"(F x y)", "(F x 0.5)", "(F -1.5 y)", "(F y 1e-7)", "(F x 0)", "(F x -0)",
		                         "(F x 1e-6)", "(F x -9.99999e-7)", "(F (sin x) (cos y))", "(F (sin x) y)",
		                         "(F x (cos y))", "(F 3 (cos y))", "(F (sin x) 1e-8)", "(F (sin x) 2)",
		                         "(cube (F x (sin y)))", "(cube (F (sin y) x))", "(cube (F (cos x) (cube y)))",
		                         "(F (F (F (F x y) (F y x)) (F (sin x) y)) (F (F (cos y) x) (F x y)))"}) {
			std::string text = form;
			for (size_t at; (at = text.find('F')) != std::string::npos;) text.replace(at, 1, f);
			out.push_back(text);
		}
	return out;
}

// (F (F (F ... x) ...) g), n levels deep: it nests on the first input,
// which is evaluated last, so each level keeps one more value on the
// stack, with sin, cos, fmod and Iflz at each depth (every live register
// spilled around each call).  Its levels repeat, so that only a program
// compiled without sharing (share.cc) keeps the whole depth.
inline std::string nested_levels(int n) {
	const char* levels[] = {"(- D (sin (+ x y)))", "(fmod D (cos (* x y)))", "(iflz (- y x) D (cube (max x y)))",
	                        "(/ D (iflz x (sin y) (- y x)))", "(max D (* (cos x) y))", "(min D (fmod y (sin x)))",
	                        "(pick (+ D x) (- x y))", "(+ D (osc (sin x) y))"};
	std::string text = "x";
	for (int i = 0; i < n; i++) {
		std::string level = levels[i % 8];
		level.replace(level.find('D'), 1, text);
		text = level;
	}
	return text;
}

// That the random trees ran every instruction code (but a plug-in call).
inline void expect_every_code(const std::set<int>& codes) {
	for (int c = 0; c < gp::codes::code_count; c++) {
		if (c == gp::codes::op_native) continue;
		EXPECT_TRUE(codes.count(c)) << "no random tree ran code " << c;
	}
}
