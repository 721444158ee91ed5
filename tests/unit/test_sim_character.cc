// The character file format (lib/sim/character.cc): what it accepts and the
// errors it gives, (medium ...) among them.
#include <gtest/gtest.h>

#include <cmath>

#include "gp/problem.hpp"
#include "sim/character_problem.hpp"
#include "sim_fixture.hpp"

namespace {

const char* kGood = R"((character (name two)
  (box a (size 1 1 1) (position 0 0.5 0))
  (box b (size 1 1 1) (mass 2) (position 2 0.5 0) (euler 0 90 0))
  (hinge j (bodies a b) (anchor 1 0.5 0) (axis 0 0 1) (limit -10 20) (torque 5))
  (fitness (goal far (map (z a) 10 0 1 0))))
)";

std::unique_ptr<gp::Problem> load(const std::string& text) {
	gp::Config cfg;
	std::vector<gp::Sexp> all = gp::parse_all(text, "bad.sx");
	return sim::load_character(all.at(0), "bad.sx", cfg);
}

// Replaces the first `from` of the good file with `to`, loads it and returns
// "line:col: message" of the error, or "" when it loads.
std::string error_of(const std::string& text) {
	try {
		load(text);
	} catch (const gp::InputError& e) {
		EXPECT_EQ(e.source, "bad.sx");
		return std::to_string(e.line) + ":" + std::to_string(e.col) + ": " + e.what();
	}
	return "";
}

std::string edited(const std::string& from, const std::string& to) {
	std::string s = kGood;
	size_t at = s.find(from);
	EXPECT_NE(at, std::string::npos) << from;
	return s.replace(at, from.size(), to);
}

}  // namespace

TEST(SimFormat, GoodFileLoads) {
	auto p = load(kGood);
	auto* c = dynamic_cast<sim::CharacterProblem*>(p.get());
	ASSERT_NE(c, nullptr);
	const sim::CharacterSpec& s = c->character();
	ASSERT_EQ(s.bodies.size(), 2u);
	EXPECT_EQ(s.bodies[1].mass, 2);
	// euler 0 90 0: a quarter turn about y.
	EXPECT_NEAR(s.bodies[1].quat[0], std::sqrt(0.5), 1e-12);
	EXPECT_NEAR(s.bodies[1].quat[2], std::sqrt(0.5), 1e-12);
	ASSERT_EQ(s.angles.size(), 1u);
	EXPECT_NEAR(s.angles[0].lo, -10 * M_PI / 180, 1e-12);
	EXPECT_NEAR(s.angles[0].hi, 20 * M_PI / 180, 1e-12);
	EXPECT_EQ(s.angles[0].torque, 5);
	EXPECT_EQ(c->term_names(), std::vector<std::string>{"far"});
	EXPECT_EQ(c->controller_names(), std::vector<std::string>{"j"});
}

TEST(SimFormat, UniversalJointNamesItsTwoAngles) {
	auto p = load(edited("(hinge j (bodies a b) (anchor 1 0.5 0) (axis 0 0 1) (limit -10 20) (torque 5))",
	                     "(universal hip (bodies a b) (anchor 1 0.5 0) (angle x (axis 1 0 0) (limit -5 5)) "
	                     "(angle z (axis 0 0 1) (torque 3)))"));
	EXPECT_EQ(p->controller_names(), (std::vector<std::string>{"hip.x", "hip.z"}));
}

// "line:col" of the first `marker` in `text`.
std::string place_of(const std::string& text, const std::string& marker) {
	size_t at = text.find(marker);
	EXPECT_NE(at, std::string::npos) << marker;
	int line = 1, col = 1;
	for (size_t i = 0; i < at; i++) text[i] == '\n' ? (line++, col = 1) : col++;
	return std::to_string(line) + ":" + std::to_string(col);
}

TEST(SimFormat, ErrorsNameTheLineAndColumn) {
	struct Case {
		std::string from, to, marker, message;
	};
	const Case cases[] = {
	    {"(bodies a b)", "(bodies a c)", "c)", "unknown body 'c'"},
	    {"(size 1 1 1) (mass 2)", "(size 1 -1 1) (mass 2)", "-1 1)", "a box side must be greater than 0"},
	    {"(limit -10 20)", "(limit 20 -10)", "(limit 20", "limit LO must not exceed HI"},
	    {"(axis 0 0 1)", "(axis 0 0 0)", "(axis 0 0 0)", "the axis must not be zero"},
	    {"(axis 0 0 1)", "(axis 0 0)", "(axis 0 0)", "(axis ...) takes 3 numbers"},
	    {"(position 0 0.5 0))", "(position 0 0.5 0) (colour red))", "(colour", "unknown field 'colour'"},
	    {"(box b (size", "(box a (size", "a (size 1 1 1) (mass", "duplicate body name 'a'"},
	    {"(torque 5)", "(torque 5) (torque 6)", "(torque 6)", "duplicate field 'torque'"},
	    {"(mass 2)", "(mass 2) (density 3)", "(density 3)", "give a body's density or its mass, not both"},
	    {"(limit -10 20)", "(limit -10 200)", "(limit -10 200)", "limits must lie within -180 and 180"},
	    {"(name two)", "(name two) (wings 2)", "(wings", "unknown field 'wings' in (character ...)"},
	    {"(goal far", "(goal far (+ (z nobody) 1)) (penalty x", "nobody", "unknown body 'nobody'"},
	    {"(position 0 0.5 0)", "(position 0 zero 0)", "zero", "expected a number"},
	    {"(hinge j", "(hinge a", "(hinge a", ""},  // a joint may share a body's name
	    // Starts ODE could not simulate: far off, weightless, or crushing.
	    {"(position 0 0.5 0)", "(position 0 0.5 -1e9)", "-1e9", "(position ...): -1e9 lies outside the world"},
	    {"(anchor 1 0.5 0)", "(anchor 1 20000 0)", "20000", "(anchor ...): 20000 lies outside the world"},
	    {"(size 1 1 1) (mass 2)", "(size 1 1 1e300) (mass 2)", "1e300", "(size ...): 1e300 lies outside the world"},
	    {"(mass 2)", "(mass 1e-300)", "1e-300", "the mass must be from 0.000001 to 1e9"},
	    {"(box a (size 1 1 1)", "(box a (size 1e-3 1e-3 1e-3)", "(box a", "body a weighs 1e-09"},
	    {"(axis 0 0 1)", "(axis 0 0 1e300)", "", ""},  // scaled before it is squared
	};
	for (const Case& c : cases) {
		std::string text = edited(c.from, c.to), got = error_of(text);
		std::string want = c.message.empty() ? "" : place_of(text, c.marker) + ": " + c.message;
		if (want.empty()) EXPECT_EQ(got, "") << "for " << c.to;
		else EXPECT_EQ(got.substr(0, want.size()), want) << "for " << c.to << "\n got: " << got;
	}
}

TEST(SimFormat, BallJointNamesItsThreeAnglesAndFindsTheMiddleAxis) {
	auto p = load(edited("(hinge j (bodies a b) (anchor 1 0.5 0) (axis 0 0 1) (limit -10 20) (torque 5))",
	                     "(ball hip (bodies a b) (anchor 1 0.5 0) (angle x (axis 1 0 0) (limit -5 5)) "
	                     "(angle y (torque 2)) (angle z (axis 0 0 1) (servo 10 1)))"));
	EXPECT_EQ(p->controller_names(), (std::vector<std::string>{"hip.x", "hip.y", "hip.z"}));
	const sim::CharacterSpec& c = dynamic_cast<sim::CharacterProblem*>(p.get())->character();
	ASSERT_EQ(c.joints.size(), 1u);
	EXPECT_TRUE(c.joints[0].ball);
	EXPECT_EQ(c.joints[0].angle_count(), 3);
	// The middle axis is the last x the first: z x x = y; its stops default to +-85 degrees.
	EXPECT_EQ(c.angles[1].dir[0], 0);
	EXPECT_EQ(c.angles[1].dir[1], 1);
	EXPECT_EQ(c.angles[1].dir[2], 0);
	EXPECT_NEAR(c.angles[1].lo, -85 * M_PI / 180, 1e-12);
	EXPECT_NEAR(c.angles[1].hi, 85 * M_PI / 180, 1e-12);
	EXPECT_EQ(c.angles[1].torque, 2);
	EXPECT_TRUE(c.angles[2].servo);
}

TEST(SimFormat, BallJointErrorsAtTheirPlace) {
	const std::string hinge = "(hinge j (bodies a b) (anchor 1 0.5 0) (axis 0 0 1) (limit -10 20) (torque 5))";
	struct Case {
		std::string ball, marker, message;
	};
	const Case cases[] = {
	    {"(ball s (bodies a b) (anchor 1 0.5 0) (angle x (axis 1 0 0)) (angle y) (angle z (axis 1 1 0)))", "(ball s",
	     "the first and last axes of ball joint 's' must be perpendicular"},
	    {"(ball s (bodies a b) (anchor 1 0.5 0) (angle x (axis 1 0 0)) (angle y (axis 0 1 0)) (angle z (axis 0 0 1)))",
	     "(angle y", "the middle (angle ...) of a ball joint takes no axis"},
	    {"(ball s (bodies a b) (anchor 1 0.5 0) (angle x (axis 1 0 0)) (angle y (limit -90 10)) (angle z (axis 0 0 1)))",
	     "(angle y", "the middle angle of a ball joint stays within -85 and 85 degrees"},
	    {"(ball s (bodies a b) (anchor 1 0.5 0) (angle x (axis 1 0 0)) (angle y))", "(ball s",
	     "(ball s ...) needs three (angle NAME ...) forms"},
	    {"(ball s (bodies a b) (anchor 1 0.5 0) (angle x (axis 1 0 0)) (angle y) (angle z (axis 0 0 1)) (angle w (axis 0 0 1)))",
	     "(angle w", "a ball joint has three (angle ...) forms"},
	    {"(ball s (bodies a b) (anchor 1 0.5 0) (angle x) (angle y) (angle z (axis 0 0 1)))", "(angle x)",
	     "(angle ...) needs an (axis X Y Z)"},
	    {"(ball s (bodies a b) (anchor 1 0.5 0) (angle x (axis 1 0 0)) (angle x) (angle z (axis 0 0 1)))", "(angle x)",
	     "duplicate angle name 's.x'"},
	    {"(ball s (bodies world b) (anchor 1 0.5 0) (angle x (axis 1 0 0)) (angle y) (angle z (axis 0 0 1)))", "(ball s",
	     "a ball joint's first body cannot be world: name world second"},
	    {"(ball s (bodies a b) (anchor 1 0.5 0) (axis 1 0 0))", "(axis 1 0 0)",
	     "unknown field 'axis' in (ball ...): expected bodies, anchor, angle"},
	    {"(ball s (bodies a b) (anchor 1 0.5 0) (angle x (axis 1 0 0) (motor 0.01)) (angle y) (angle z (axis 0 0 1)))",
	     "(ball s", "the (motor ...) of joint angle 's.x' needs a (torque T)"},
	    {"(ball s (bodies a world) (anchor 1 0.5 0) (angle x (axis 1 0 0)) (angle y (limit -80 80) (torque 1) (motor 0.02)) "
	     "(angle z (axis 0 0 1)))",
	     "", ""},
	};
	for (const Case& c : cases) {
		std::string text = edited(hinge, c.ball), got = error_of(text);
		std::string want = c.message.empty() ? "" : place_of(text, c.marker) + ": " + c.message;
		if (want.empty()) EXPECT_EQ(got, "") << "for " << c.ball;
		else EXPECT_EQ(got.substr(0, want.size()), want) << "for " << c.ball << "\n got: " << got;
	}
}

// ODE's universal joint with world first complains of a zero-length vector
// and simulates nonsense; the file is refused at the joint instead, and
// world second loads.
TEST(SimFormat, UniversalJointRefusesWorldFirst) {
	const std::string hinge = "(hinge j (bodies a b) (anchor 1 0.5 0) (axis 0 0 1) (limit -10 20) (torque 5))";
	const std::string first = "(universal u (bodies world b) (anchor 1 0.5 0) (angle x (axis 1 0 0)) (angle z (axis 0 0 1)))";
	std::string text = edited(hinge, first);
	EXPECT_EQ(error_of(text), place_of(text, "(universal u") + ": a universal joint's first body cannot be world: name world second");
	EXPECT_EQ(error_of(edited(hinge, "(universal u (bodies b world) (anchor 1 0.5 0) (angle x (axis 1 0 0)) (angle z (axis 0 0 1)))")), "");
}

TEST(SimFormat, StructuralErrors) {
	EXPECT_NE(error_of("(character (name x))").find("at least one (box ...)"), std::string::npos);
	EXPECT_NE(error_of(R"((character (box a (size 1 1 1)) (box b (size 1 1 1))
	  (universal u (bodies a b) (anchor 0 0 0) (angle x (axis 1 0 0)) (angle y (axis 1 1 0)))))")
	              .find("must be perpendicular"),
	          std::string::npos);
	EXPECT_NE(error_of("(character (box a (size 1 1 1)) (hinge h (bodies a world) (axis 1 0 0)))").find("needs (anchor X Y Z)"),
	          std::string::npos);
	EXPECT_NE(error_of("(character (box a (size 1 1 1)) (sensors balance) (controllers single))").find("needs (feet BODY"),
	          std::string::npos);
	EXPECT_NE(error_of("(character (box a (size 1 1 1)) (controllers sideways))").find("(controllers per-joint)"),
	          std::string::npos);
}

TEST(SimFormat, ManPageExampleLoadsAndScores) {
	// The example of gp-character(5), as written there.
	auto p = load(R"((character
  (name pendulum)
  (box arm (size 0.2 2 0.2) (position 0 5 0))
  (hinge swing (bodies world arm) (anchor 0 6 0)
    (axis 0 0 1) (limit -90 90) (torque 20))
  (controllers per-joint)
  (fitness
    (goal height (map (max-of (y arm)) 7 4 1 0))
    (penalty effort (map steps 1000 0 0.5 0)))))");
	EXPECT_EQ(p->term_names(), (std::vector<std::string>{"height", "effort"}));
	gp::Individual ind;
	ind.id = "x";
	ind.controllers.push_back({"swing", p->nodes().parse(gp::parse_all("20", "t")[0], "t")});
	gp::EvalContext ctx;
	gp::Score s = p->make_evaluator()->evaluate(ind, ctx);
	EXPECT_FALSE(s.failed);
	EXPECT_GT(s.terms[0], 0.5);  // it swung up
}

TEST(SimMedium, ErrorsAtTheirPlace) {
	auto fails = [](const std::string& medium, const std::string& what) {
		try {
			load_text(box_in(1, medium));
			ADD_FAILURE() << medium << " was accepted";
		} catch (const gp::InputError& e) {
			EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
		}
	};
	fails("(medium (density 0))", "the density of a medium must be above 0");
	fails("(medium (linear -1))", "a drag coefficient must be from 0 to 1e9");
	fails("(medium (viscosity 1))", "unknown field 'viscosity' in (medium ...)");
	fails("(medium (density 1) (density 2))", "duplicate field 'density'");
	fails("(medium (surface 20000))", "lies outside the world");
	fails("(medium)\n (medium)", "duplicate field 'medium'");
}

TEST(SimFormat, SymmetryNamesEachAnglesPair) {
	sim::SymmetrySpec s;
	s.angles = {{0, 3, 1}, {2, 5, -1}};
	EXPECT_EQ(s.pair_of(0), 0);
	EXPECT_EQ(s.pair_of(2), 1);
	EXPECT_EQ(s.pair_of(3), -1);  // a second angle is driven by its mirror's tree
	EXPECT_EQ(s.pair_of(1), -1);
	EXPECT_TRUE(s.mirrored(5));
	EXPECT_FALSE(s.mirrored(2));
}
