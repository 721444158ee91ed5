// The medium of gp-character(5) against real ODE: buoyancy that floats or
// sinks a box as its density says, drag whose terminal velocity is the
// formula's, forces that are the same bytes on every run, and the file's
// errors at their place.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "gp/ops.hpp"
#include "gp/problem.hpp"
#include "sim/character_problem.hpp"

namespace {

std::unique_ptr<sim::CharacterProblem> load_text(const std::string& text) {
	std::vector<gp::Sexp> all = gp::parse_all(text, "test.sx");
	std::unique_ptr<gp::Problem> p = sim::load_character(all.at(0), "test.sx", gp::Config());
	return std::unique_ptr<sim::CharacterProblem>(dynamic_cast<sim::CharacterProblem*>(p.release()));
}

// One free box (no joints, so a single controller) in a medium.
std::string box_in(double density, const std::string& medium, double y = 5, const std::string& size = "1 1 1") {
	return "(character (name box) (box b (size " + size + ") (density " + gp::format_number(density) + ") (position 0 " +
	       gp::format_number(y) + " 0)) (controllers single) " + medium + ")";
}

// Steps a passive world n times and returns the box's height.
double height_after(sim::World& w, int n) {
	for (int i = 0; i < n; i++) w.step();
	return w.position(0)[1];
}

}  // namespace

TEST(SimMedium, TerminalVelocityIsTheDragFormulas) {
	// Net weight (rho_b - rho_w) V g against A (k1 v + 1/2 rho_w k2 v^2) on
	// the face moving into the water: v solves the quadratic.
	struct Case {
		double body, water, k1, k2;
		std::string size;
	} cases[] = {{2, 1, 1, 1, "1 1 1"}, {3, 1, 0, 2, "1 1 1"}, {1.5, 1, 4, 0, "1 1 1"}, {2, 0.5, 0.5, 1.2, "2 0.5 1"}};
	for (const Case& c : cases) {
		auto p = load_text(box_in(c.body, "(medium (density " + gp::format_number(c.water) + ") (linear " +
		                                      gp::format_number(c.k1) + ") (quadratic " + gp::format_number(c.k2) + "))",
		                          5000, c.size));
		sim::World w(p->character(), p->world_settings());
		const auto& b = p->character().bodies[0];
		double volume = b.size[0] * b.size[1] * b.size[2], area = b.size[0] * b.size[2];
		double net = (c.body - c.water) * volume * 9.81;
		double qa = 0.5 * c.water * c.k2 * area, qb = c.k1 * area;
		double v = qa > 0 ? (-qb + std::sqrt(qb * qb + 4 * qa * net)) / (2 * qa) : net / qb;
		double y0 = height_after(w, 3000);
		double y1 = height_after(w, 100);
		double measured = (y0 - y1) / (100 * 0.01);
		EXPECT_NEAR(measured, v, 0.01 * v) << "box " << c.body << " in " << c.water << ", k1 " << c.k1 << " k2 " << c.k2;
		EXPECT_NEAR(-w.position(0)[1] + y1, 0, 1e-12);  // it falls straight down
	}
}

TEST(SimMedium, ABoxSinksOrFloatsAsItsDensitySays) {
	const std::string water = "(medium (density 1) (linear 1) (quadratic 1) (surface 10))";
	{  // denser than water: down to the sea floor, at rest on it
		auto p = load_text(box_in(2, water));
		sim::World w(p->character(), p->world_settings());
		EXPECT_NEAR(height_after(w, 3000), 0.5, 0.01);
	}
	{  // lighter: up to the surface, floating with the submerged fraction its density gives
		auto p = load_text(box_in(0.25, water));
		sim::World w(p->character(), p->world_settings());
		// A quarter under water: the centre 0.25 above the surface.
		EXPECT_NEAR(height_after(w, 3000), 10.25, 0.01);
	}
	{  // as dense as water: stays where it starts
		auto p = load_text(box_in(1, water));
		sim::World w(p->character(), p->world_settings());
		EXPECT_NEAR(height_after(w, 1000), 5, 1e-9);
	}
	{  // without a medium the same box falls to the ground
		auto p = load_text(box_in(0.25, ""));
		sim::World w(p->character(), p->world_settings());
		EXPECT_NEAR(height_after(w, 1000), 0.5, 0.01);
	}
}

TEST(SimMedium, TheForcesAreTheSameBytesEveryRun) {
	// Two paddles on a hinge, driven back and forth: they turn and tumble
	// through the water, every face in turn meeting it.
	auto p = load_text(R"((character (name paddles)
	  (box a (size 1 0.4 2) (density 1.2) (position 0 5 0))
	  (box b (size 2 0.1 1) (density 0.8) (position 1.6 5 0))
	  (hinge h (bodies a b) (anchor 0.55 5 0) (axis 0 1 0) (limit -60 60))
	  (medium (density 1) (linear 0.5) (quadratic 1))))");
	sim::Pose end[2][2];
	for (auto& e : end) {
		sim::World w(p->character(), p->world_settings());
		for (int i = 0; i < 400; i++) {
			double t = (i / 40) % 2 ? 4.0 : -4.0;
			w.add_torques(&t);
			w.step();
		}
		e[0] = w.pose(0), e[1] = w.pose(1);
	}
	EXPECT_EQ(std::memcmp(end[0], end[1], sizeof end[0]), 0);
	EXPECT_LT(end[0][0].quat[0], 0.9999);  // the body turned
	EXPECT_GT(std::fabs(end[0][0].pos[0]) + std::fabs(end[0][0].pos[2]), 0.01);  // and moved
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
