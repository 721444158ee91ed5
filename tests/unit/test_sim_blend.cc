// Blends (thesis 6.8, lib/sim/blend.cc): two controller sets weighted by a
// stability measure, and the blend record.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "gp/ops.hpp"
#include "gp/problem.hpp"
#include "sim/blend.hpp"
#include "sim/character_problem.hpp"
#include "sim_fixture.hpp"

namespace {

// A post on a foot, leaning 2 degrees at the start so it falls over: its
// lean in degrees is the stability measure, stable below 5, unstable past 15.
const char* kPost = R"((character (name post)
  (box foot (size 3 0.2 3) (position 0 0.1 0))
  (box post (size 0.4 4 0.4) (position 0 2.2 0))
  (hinge ankle (bodies foot post) (anchor 0 0.2 0) (axis 1 0 0) (limit -85 85) (torque 30))
  (main post)
  (controllers per-joint)
  (stability (measure (tilt post)) (stable 5) (unstable 15))
  (fitness (goal up (y post)) (failure -100)
    (test lean (tilt (heading 0) (angle 2))))))";

gp::Tree tree(const sim::CharacterProblem& p, const std::string& text) {
	return p.nodes().parse(gp::parse_all(text, "tree")[0], "tree");
}

// A blend whose every walk controller is `walk` and every balance one `balance`.
gp::Individual constant_blend(const sim::CharacterProblem& p, const std::string& walk, const std::string& balance) {
	gp::Individual ind;
	ind.id = "g1.i0";
	for (const std::string& n : p.base_controller_names()) {
		ind.controllers.push_back({sim::set_controller_name("walk", n), tree(p, walk)});
		ind.controllers.push_back({sim::set_controller_name("balance", n), tree(p, balance)});
	}
	return ind;
}

gp::EvalContext context(uint64_t seed = 5) {
	gp::EvalContext c;
	c.seed = seed, c.generation = 10, c.generations = 20;
	return c;
}

struct Seen {
	std::vector<double> measure, blend, torque, tilt_after;
};

Seen watch(const sim::CharacterProblem& p, const gp::Individual& ind, sim::Trace* trace = nullptr) {
	Seen s;
	sim::StepObserver obs = [&](const sim::StepView& v) {
		s.measure.push_back(v.measure);
		s.blend.push_back(v.blend);
		s.torque.push_back(v.torques[0]);
		const double* r = v.world.rotation(1);
		s.tilt_after.push_back(std::acos(std::min(1.0, r[5])) * 180 / M_PI);
	};
	sim::CharacterEvaluator e(p);
	e.run(ind, context(), trace, &obs);
	return s;
}

double expected_weight(double m) { return std::min(1.0, std::max(0.0, (m - 5) / 10)); }

}  // namespace

TEST(SimBlend, SwitchesPastTheThresholdAndInterpolatesInTheBand) {
	auto p = load_text(kPost);
	ASSERT_TRUE(p->character().stability.declared);
	EXPECT_EQ(p->controller_names(), (std::vector<std::string>{"walk:ankle", "balance:ankle"}));
	sim::Trace trace;
	Seen s = watch(*p, constant_blend(*p, "3", "-2"), &trace);
	ASSERT_GT(s.measure.size(), 50u);
	int stable = 0, band = 0, unstable = 0;
	for (size_t k = 0; k < s.measure.size(); k++) {
		// The measure is the lean before the step: the lean after the one before.
		if (k > 0) {
			EXPECT_NEAR(s.measure[k], s.tilt_after[k - 1], 1e-9) << "step " << k;
		}
		double w = expected_weight(s.measure[k]);
		EXPECT_DOUBLE_EQ(s.blend[k], w) << "step " << k;
		EXPECT_NEAR(s.torque[k], (1 - w) * 3 + w * -2, 1e-12) << "step " << k;
		if (w == 0) {
			EXPECT_EQ(s.torque[k], 3);
			stable++;
		} else if (w == 1) {
			EXPECT_EQ(s.torque[k], -2);
			unstable++;
		} else {
			band++;
		}
		EXPECT_EQ(trace.frames[k].blend, s.blend[k]);
		EXPECT_EQ(trace.frames[k].driver, w >= 0.5 ? 1 : 0);
	}
	// The post falls from stable, through the band, to unstable.
	EXPECT_GT(stable, 3);
	EXPECT_GT(band, 3);
	EXPECT_GT(unstable, 3);
}

TEST(SimBlend, EachSetIsClampedBeforeTheMix) {
	auto p = load_text(kPost);
	Seen s = watch(*p, constant_blend(*p, "100", "-70"), nullptr);
	int band = 0;
	for (size_t k = 0; k < s.measure.size(); k++) {
		double w = expected_weight(s.measure[k]);
		EXPECT_NEAR(s.torque[k], (1 - w) * 30 + w * -30, 1e-12) << "step " << k;
		band += w > 0 && w < 1;
	}
	EXPECT_GT(band, 0);
}

TEST(SimBlend, ThePlainRecordDrivesABlendCharacterAlone) {
	auto p = load_text(kPost);
	gp::Individual plain;
	plain.id = "g1.i1";
	plain.controllers.push_back({"ankle", tree(*p, "3")});
	Seen s = watch(*p, plain);
	ASSERT_GT(s.torque.size(), 50u);
	for (size_t k = 0; k < s.torque.size(); k++) EXPECT_EQ(s.torque[k], 3);
	for (double b : s.blend) EXPECT_EQ(b, 0);
}

TEST(SimBlend, TheBlendFieldNamesOtherSets) {
	auto p = load_text(kPost);
	gp::Individual a, b;
	a.id = "x", b.id = "y";
	a.controllers.push_back({"ankle", tree(*p, "3")});
	b.controllers.push_back({"ankle", tree(*p, "-2")});
	gp::Individual blend = sim::make_blend(a, b, "calm", "rescue", p->base_controller_names());
	std::string line;
	gp::write_individual(line, blend, p->nodes());
	EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);
	EXPECT_NE(line.find("(blend calm rescue)"), std::string::npos);
	EXPECT_NE(line.find("(calm:ankle 3)"), std::string::npos);
	EXPECT_NE(line.find("(rescue:ankle -2)"), std::string::npos);
	EXPECT_NE(line.find("(parents x y)"), std::string::npos);
	// It reads back and drives as the walk/balance blend of the same trees.
	gp::Individual back = gp::read_individual(gp::parse_all(line, "t")[0], p->nodes(), "t", 0);
	std::string sets[2];
	ASSERT_TRUE(sim::blend_field(back, sets));
	EXPECT_EQ(sets[0], "calm");
	EXPECT_EQ(sets[1], "rescue");
	Seen named = watch(*p, back), standard = watch(*p, constant_blend(*p, "3", "-2"));
	EXPECT_EQ(named.torque, standard.torque);

	// Only plain records with every controller blend.
	EXPECT_THROW(sim::make_blend(back, b, "walk", "balance", {}), std::runtime_error);
	gp::Individual empty;
	empty.id = "z";
	EXPECT_THROW(sim::make_blend(empty, b, "walk", "balance", p->base_controller_names()), std::runtime_error);
	EXPECT_THROW(sim::make_blend(a, b, "walk", "walk", {}), std::runtime_error);
	EXPECT_THROW(sim::make_blend(a, b, "wa lk", "balance", {}), std::runtime_error);
}

TEST(SimBlend, ABlendOnACharacterWithoutStabilityIsAnError) {
	auto p = load_shipped("biped-feet", max_steps(200));
	gp::Individual a;
	a.id = "a";
	for (const std::string& n : p->controller_names()) a.controllers.push_back({n, tree(*p, "1")});
	gp::Individual blend = sim::make_blend(a, a, "walk", "balance", p->controller_names());
	EXPECT_THROW(p->make_evaluator()->evaluate(blend, context()), std::runtime_error);
}

TEST(SimBlend, CrossoverPairsOnlyControllersOfTheSameSet) {
	auto p = load_shipped("biped-balance-blend", max_steps(200));
	auto make = [&](const char* walk, const char* balance, const char* id) {
		gp::Individual ind = constant_blend(*p, walk, balance);
		ind.id = id;
		return ind;
	};
	for (int k = 0; k < 40; k++) {
		gp::Individual a = make("1", "2", "a"), b = make("3", "4", "b");
		gp::Rng rng(7, 1, "x", "cross-" + std::to_string(k));
		gp::crossover_individuals(a, b, rng, 100, p->nodes());
		for (const gp::Individual* ind : {&a, &b})
			for (const gp::Controller& c : ind->controllers)
				for (const gp::Node& n : c.tree.nodes) {
					bool walk = c.name.compare(0, 5, "walk:") == 0;
					if (n.op != gp::Op::Const) continue;
					EXPECT_TRUE(walk ? n.value == 1 || n.value == 3 : n.value == 2 || n.value == 4) << c.name;
				}
	}
}

TEST(SimBlend, ShippedBlendCharacterScoresBlendsRepeatably) {
	auto p = load_shipped("biped-balance-blend", max_steps(200));
	ASSERT_EQ(p->controller_names().size(), 16u);
	gp::Rng rng(5, 1, "g1.i0", "init");
	gp::Individual ind = gp::random_individual(p->nodes(), p->controller_names(), rng, 30, false);
	ind.id = "g1.i0";
	gp::Score a = p->make_evaluator()->evaluate(ind, context());
	sim::Trace t;
	gp::Score b = p->trace(ind, context(), &t);
	EXPECT_EQ(a.fitness, b.fitness);
	EXPECT_EQ(a.steps, b.steps);
}
