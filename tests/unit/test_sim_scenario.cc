// Test scenarios (lib/sim/scenario.cc): pushes and tilted starts drawn per
// seed, and the forms that declare them.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "gp/ops.hpp"
#include "gp/problem.hpp"
#include "sim/blend.hpp"
#include "sim/character_problem.hpp"
#include "sim_fixture.hpp"

// The random tests of a balancer.

TEST(SimRandomTests, PushesAreTheSamePerSeedAndDifferBetweenSeeds) {
	auto p = load_shipped("biped-balance-random", max_steps(200));
	const auto& tests = p->character().fitness.tests;
	ASSERT_EQ(tests.size(), 4u);
	auto draw = [&](uint64_t seed, size_t k) {
		gp::Rng rng(seed, 3, "g3.i7", "test-" + std::to_string(k));
		return tests[k].draw(rng);
	};
	std::set<long> steps;
	std::set<double> sides;
	for (uint64_t seed = 1; seed <= 12; seed++) {
		std::vector<sim::Push> a = draw(seed, 0), b = draw(seed, 0);
		ASSERT_EQ(a.size(), 1u);
		EXPECT_EQ(a[0].at, b[0].at);
		EXPECT_EQ(a[0].force[0], b[0].force[0]);
		EXPECT_EQ(a[0].force[2], b[0].force[2]);
		EXPECT_EQ(a[0].force[1], 0);  // a heading is horizontal
		double f = std::hypot(a[0].force[0], a[0].force[2]);
		EXPECT_GE(f, 150);
		EXPECT_LT(f, 250);
		EXPECT_GE(a[0].at, 0);
		EXPECT_LT(a[0].at, 80);
		steps.insert(a[0].at);
		sides.insert(std::atan2(a[0].force[0], a[0].force[2]));
	}
	EXPECT_GE(steps.size(), 8u);
	EXPECT_GE(sides.size(), 12u);
	// Pushed from every quarter.
	std::set<int> quarters;
	for (double s : sides) quarters.insert(int(std::floor((s + M_PI) / (M_PI / 2))));
	EXPECT_EQ(quarters.size(), 4u);
}

TEST(SimRandomTests, RegularPushesRepeatEveryTwoSeconds) {
	auto p = load_shipped("biped-balance-random", max_steps(200));
	gp::Rng rng(5, 1, "g1.i0", "test-1");
	std::vector<sim::Push> pushes = p->character().fitness.tests[1].draw(rng);
	ASSERT_EQ(pushes.size(), 1u);
	EXPECT_EQ(pushes[0].every, 200);
	std::vector<long> on;
	for (long s = 0; s < 700; s++)
		if (pushes[0].active(s)) on.push_back(s);
	ASSERT_EQ(on.size(), 40u);
	EXPECT_EQ(on[0], 50);
	EXPECT_EQ(on[9], 59);
	EXPECT_EQ(on[10], 250);
	EXPECT_EQ(on[39], 659);
}

TEST(SimRandomTests, ATiltedStartLeansTheWholeCharacterOnTheGround) {
	auto p = load_shipped("biped-balance-random", max_steps(200));
	sim::World w(p->character(), p->world_settings());
	double rest_low = 1e9;
	auto lowest_y = [&] {
		double low = 1e9;
		for (size_t b = 0; b < w.body_count(); b++) low = std::min(low, w.position(int(b))[1]);
		return low;
	};
	rest_low = lowest_y();
	double angle0 = w.angle(0);
	sim::Start s;
	s.tilt_heading = 90, s.tilt_angle = 6;
	w.reset(s);
	const double* r = w.rotation(0);
	EXPECT_NEAR(std::acos(r[5]) * 180 / M_PI, 6, 1e-9);  // the pelvis leans 6 degrees
	EXPECT_GT(w.position(0)[0], 0.3);                      // toward +x
	EXPECT_NEAR(w.angle(0), angle0, 1e-9);                 // joints keep their angles
	EXPECT_LT(std::fabs(lowest_y() - rest_low), 0.2);      // still standing on the ground
	// Drawn from the seed: the same per seed, others for other seeds.
	const sim::TestSpec& leaning = p->character().fitness.tests[2];
	std::set<double> angles;
	for (uint64_t seed = 1; seed <= 6; seed++) {
		gp::Rng a(seed, 1, "g1.i0", "test-2"), b(seed, 1, "g1.i0", "test-2");
		leaning.draw(a), leaning.draw(b);
		sim::Start sa = leaning.draw_start(a), sb = leaning.draw_start(b);
		EXPECT_EQ(sa.tilt_angle, sb.tilt_angle);
		EXPECT_EQ(sa.tilt_heading, sb.tilt_heading);
		EXPECT_GE(sa.tilt_angle, 3);
		EXPECT_LT(sa.tilt_angle, 8);
		angles.insert(sa.tilt_angle);
	}
	EXPECT_EQ(angles.size(), 6u);
}

TEST(SimRandomTests, TheFormsAreCheckedWhenRead) {
	auto bad = [](const std::string& test) {
		return std::string("(character (box a (size 1 1 1)) (controllers single) (fitness (goal g (y a)) (failure -1) ") + test + "))";
	};
	for (const char* t : {"(test t (push a (at 0) (every 5) (force 1) (heading 0) (duration 10)))",
	                      "(test t (push a (force 1) (heading 0) (direction 1 0 0)))",
	                      "(test t (tilt (heading 0)))", "(test t (tilt (angle 100)))", "(test t (velocity a 1 2))",
	                      "(test t (spin a))"})
		EXPECT_THROW(load_text(bad(t)), gp::InputError) << t;
	EXPECT_THROW(load_text("(character (box a (size 1 1 1)) (controllers single) (stability (measure (tilt a)) (stable 1) (unstable 1)))"),
	             gp::InputError);
	EXPECT_THROW(load_text("(character (box a (size 1 1 1)) (controllers single) (stability (measure (balance x)) (stable 1) (unstable 2)))"),
	             gp::InputError);  // no feet
	EXPECT_THROW(load_text("(character (box a (size 1 1 1)) (controllers single) (stability (sets a a) (measure 1) (stable 1) (unstable 2)))"),
	             gp::InputError);
	EXPECT_NO_THROW(load_text(bad("(test t (push a (at (random 0 9)) (every 20) (force 1) (heading (random 0 360)) (duration 10)))")));
}
