// The measure of walking (lib/sim/gait.cc), against real ODE: the gait facts
// of a replay (gp-sim --gait, the census).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "gp/problem.hpp"
#include "sim/gait.hpp"
#include "sim/character_problem.hpp"
#include "sim_fixture.hpp"

namespace {

gp::Individual read_record(const sim::CharacterProblem& p, const std::string& text) {
	gp::Reader r(text, "record");
	gp::Sexp s;
	EXPECT_TRUE(r.next(s));
	return gp::read_individual(s, p.nodes(), "record", 100000);
}

gp::EvalContext context(int g = 40, int G = 40) {
	gp::EvalContext c;
	c.seed = 1, c.generation = g, c.generations = G;
	return c;
}

}  // namespace

// The shipped walker, measured on its replay: every fact is checked against
// the trace of the same replay (the renderer's record of every body).
TEST(SimGait, ShippedWalkerMeasuredOnItsReplay) {
	gp::Config cfg = shipped_config("biped-walk");
	std::vector<gp::Sexp> all = gp::parse_all(shipped_text("biped-walk"), "biped-walk.sx");
	auto problem = sim::load_character(all.at(0), "biped-walk.sx", cfg);
	auto* p = dynamic_cast<sim::CharacterProblem*>(problem.get());
	gp::Individual ind = read_record(*p, gp::read_file(gp::share_dir() + "/blends/walker.sx"));
	sim::GaitFacts g = sim::measure_gait(*p, ind, context());
	sim::Trace trace;
	gp::Score s = p->trace(ind, context(), &trace);
	EXPECT_EQ(g.fitness, s.fitness);
	EXPECT_EQ(g.steps, 1000);
	EXPECT_TRUE(g.upright);
	ASSERT_EQ(trace.frames.size(), 1000u);
	const auto& c = p->character();
	int pelvis = c.main_body, fl = c.feet[0], fr = c.feet[1];
	double low = 1e9, up = 1e9;
	for (const sim::TraceFrame& f : trace.frames) {
		low = std::min(low, f.poses[size_t(pelvis)].pos[1]);
		const double* q = f.poses[size_t(pelvis)].quat;
		// Row 1, column 1 of the rotation matrix of quaternion w x y z.
		up = std::min(up, 1 - 2 * (q[1] * q[1] + q[3] * q[3]));
	}
	EXPECT_DOUBLE_EQ(g.min_height, low);
	EXPECT_NEAR(g.min_up, up, 1e-9);
	const sim::TraceFrame& last = trace.frames.back();
	double rear0 = std::min(c.bodies[size_t(fl)].pos[2], c.bodies[size_t(fr)].pos[2]);
	EXPECT_DOUBLE_EQ(g.rear, std::min(last.poses[size_t(fl)].pos[2], last.poses[size_t(fr)].pos[2]) - rear0);
	EXPECT_DOUBLE_EQ(g.drift, last.poses[size_t(pelvis)].pos[0] - c.bodies[size_t(pelvis)].pos[0]);
	// What the README says of it: upright throughout, a short way forward,
	// one foot leading and the other following: one step each.
	EXPECT_NEAR(g.rear, 1.883, 0.001);
	EXPECT_EQ(g.foot_steps[0], 1);
	EXPECT_EQ(g.foot_steps[1], 1);
	EXPECT_EQ(g.lcp, 0);
	EXPECT_FALSE(g.walks());
	EXPECT_EQ(sim::gait_line("x", g).substr(0, 2), "x ");
}

TEST(SimGait, AFallingBipedIsNotUprightAndTakesNoSteps) {
	gp::Config cfg = shipped_config("biped-walk");
	auto p = load_text(shipped_text("biped-walk"), cfg);
	sim::GaitFacts g = sim::measure_gait(*p, with_trees(*p, {}), context());
	EXPECT_LT(g.steps, 1000);
	EXPECT_FALSE(g.upright);
	EXPECT_EQ(g.foot_steps[0] + g.foot_steps[1], 0);
	// Stepping in place (feet lifted and put down where they were) is no step either.
	sim::GaitFacts stamp = sim::measure_gait(*p, with_trees(*p, {{"knee.l", "(iflz (- (fmod time 60) 30) -50 50)"},
	                                                            {"knee.r", "(iflz (- (fmod time 60) 30) 50 -50)"}}),
	                                          context());
	EXPECT_EQ(stamp.foot_steps[0] + stamp.foot_steps[1], 0);
}

TEST(SimGait, NeedsTwoFeetThatSenseContact) {
	auto p = load_text(pendulum(""));
	EXPECT_THROW(sim::measure_gait(*p, with_trees(*p, {}), context()), std::runtime_error);
}

// Every test of a fitness measured on its own: the balance study's four
// pushes, each test's facts checked against that test's frames in the trace
// of the same record, the first the same as measure_gait's.
TEST(SimGait, EveryTestMeasuredOnItsOwnFrames) {
	// 300 steps: every push comes in the first 80.
	gp::Config cfg = shipped_config("biped-balance-push");
	cfg.set("maxSteps", "300", "test", 1, 1);
	auto p = load_text(shipped_text("biped-balance-push"), cfg);
	// A standing posture controller (share/blends/balancer-hand.sx); and
	// one that holds every joint straight, without feedback.
	for (bool feedback : {true, false}) {
		gp::Individual ind = feedback ? with_trees(*p, {{"hip.l.x", "0.3"},
		                                                {"hip.l.z", "(* -3 (balance x))"},
		                                                {"knee.l", "-0.6"},
		                                                {"ankle.l", "(+ 0.25 (* -3 (+ (balance z) 0.3)))"}})
		                              : with_trees(*p, {});
		std::vector<sim::GaitFacts> all = sim::measure_gait_tests(*p, ind, context());
		sim::Trace trace;
		gp::Score s = p->trace(ind, context(), &trace);
		ASSERT_EQ(all.size(), 4u);
		const char* names[] = {"front", "back", "left", "right"};
		const int pelvis = p->character().main_body;
		for (int k = 0; k < 4; k++) {
			const sim::GaitFacts& g = all[size_t(k)];
			EXPECT_EQ(g.test, names[k]);
			EXPECT_EQ(g.fitness, s.fitness);
			long steps = 0;
			double low = 1e9, x = 0;
			for (const sim::TraceFrame& f : trace.frames)
				if (f.test == k) steps++, low = std::min(low, f.poses[size_t(pelvis)].pos[1]), x = f.poses[size_t(pelvis)].pos[0];
			EXPECT_EQ(g.steps, steps) << names[k];
			EXPECT_DOUBLE_EQ(g.min_height, low) << names[k];
			EXPECT_DOUBLE_EQ(g.drift, x) << names[k];
			EXPECT_EQ(g.upright, steps == 300 && low >= 0.75 * 6.5 && g.min_up >= 0.5) << names[k];
		}
		EXPECT_EQ(sim::gait_line("x", all[0]), sim::gait_line("x", sim::measure_gait(*p, ind, context())));
		EXPECT_EQ(sim::gait_line("x", all[1], true).substr(0, 7), "x back ");
		// The posture controller stands through all four pushes; held straight, the body does not.
		int upright = 0;
		for (const sim::GaitFacts& g : all) upright += g.upright;
		if (feedback) EXPECT_EQ(upright, 4);
		else EXPECT_LT(upright, 4);
	}
	EXPECT_EQ(sim::gait_tests_header().substr(0, 8), "id test ");
}
