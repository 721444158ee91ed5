// Physics characters against real ODE (lib/sim/character_problem.cc):
// sensors, joints, clamps, pushes, determinism, traces, every shipped
// character, and the means of walking (servo joints, oscillators, symmetry,
// touches).
#include <gtest/gtest.h>

#include <dirent.h>

#include <array>
#include <cmath>
#include <map>

#include "gp/ops.hpp"
#include "gp/problem.hpp"
#include "gp/program.hpp"
#include "problems/load.hpp"
#include "sim/character_problem.hpp"
#include "gp_fixture.hpp"
#include "sim_fixture.hpp"

namespace {

// An individual whose every controller is the same tree.
gp::Individual constant_individual(const sim::CharacterProblem& p, const std::string& tree, const std::string& id = "t1") {
	gp::Individual ind;
	ind.id = id;
	for (const std::string& name : p.controller_names())
		ind.controllers.push_back({name, p.nodes().parse(gp::parse_all(tree, "tree")[0], "tree")});
	return ind;
}

gp::Individual random_individual(const sim::CharacterProblem& p, int index, int limit = 60) {
	gp::Rng rng(11, 0, gp::make_id(0, index), "init");
	gp::Individual ind = gp::random_individual(p.nodes(), p.controller_names(), rng, limit, false);
	ind.id = gp::make_id(0, index);
	return ind;
}

gp::EvalContext context(int g = 10, int G = 20) {
	gp::EvalContext c;
	c.seed = 5, c.generation = g, c.generations = G;
	return c;
}

void expect_same(const gp::Score& a, const gp::Score& b) {
	EXPECT_EQ(a.fitness, b.fitness);
	EXPECT_EQ(a.failed, b.failed);
	EXPECT_EQ(a.steps, b.steps);
	ASSERT_EQ(a.terms.size(), b.terms.size());
	for (size_t i = 0; i < a.terms.size(); i++) EXPECT_EQ(a.terms[i], b.terms[i]) << "term " << i;
}

// One box hanging from the world on a hinge, for joint tests.
const char* kPendulum = R"((character (name pendulum)
  (box arm (size 0.2 2 0.2) (position 0 5 0))
  (hinge swing (bodies world arm) (anchor 0 6 0) (axis 0 0 1) (limit -30 30) (torque 40))
  (controllers per-joint)
  (fitness (goal end (y arm)) (failure -100)))
)";

// A two-legged body with the (body ...) sensors, raw torques, the right hip
// the mirror of the left; `test` is its one scenario.
std::string body_sensor_character(const std::string& test) {
	return R"((character (name lean)
  (box pelvis (size 2 1 1) (position 0 4 0))
  (box leg.l (size 0.5 3 0.5) (position 0.7 1.5 0))
  (box leg.r (size 0.5 3 0.5) (position -0.7 1.5 0))
  (hinge hip.l (bodies pelvis leg.l) (anchor 0.7 3.5 0) (axis 1 0 0) (torque 1000))
  (hinge hip.r (bodies pelvis leg.r) (anchor -0.7 3.5 0) (axis 1 0 0) (torque 1000))
  (main pelvis)
  (symmetry (pair hip.l hip.r))
  (sensors joint body)
  (fitness (goal up (y pelvis)) (failure -100) )" + test + "))";
}

// The first step's sensors and torques of a constant tree on that body.
struct FirstStep {
	std::vector<double> in;
	double left = 0, right = 0;
};
FirstStep first_step(const sim::CharacterProblem& p, const std::string& tree) {
	sim::CharacterEvaluator e(p);
	FirstStep f;
	sim::StepObserver watch = [&](const sim::StepView& v) {
		if (v.step != 0) return;
		f.in.assign(v.inputs, v.inputs + p.input_names().size());
		f.left = v.torques[0], f.right = v.torques[1];
	};
	e.run(constant_individual(p, tree), context(), nullptr, &watch);
	return f;
}

}  // namespace

TEST(SimCharacter, PassiveBipedFallsAndExitsEarly) {
	auto p = load_shipped("biped");
	auto ind = constant_individual(*p, "0");
	sim::Trace trace;
	// Early in a run, so that the phased-in direction check does not fail it first.
	gp::Score s = p->trace(ind, context(1, 100), &trace);
	EXPECT_FALSE(s.failed);
	EXPECT_GT(s.steps, 10);
	EXPECT_LT(s.steps, p->max_steps());
	// It stopped because the pelvis fell below 3.5.
	ASSERT_FALSE(trace.frames.empty());
	EXPECT_LT(trace.frames.back().poses[0].pos[1], 3.5);
	EXPECT_GT(trace.frames.front().poses[0].pos[1], 6.0);
}

TEST(SimCharacter, JointAnglesStayWithinLimitsUnderBigTorques) {
	// Every joint driven at full strength, one way and then the other.
	auto p = load_shipped("biped-feet");
	const auto& angles = p->character().angles;
	for (const char* push : {"1e6", "-1e6", "(iflz (- (fmod time 40) 20) 1e6 -1e6)"}) {
		sim::CharacterEvaluator e(*p);
		std::vector<double> lo(angles.size(), 1e9), hi(angles.size(), -1e9);
		sim::StepObserver watch = [&](const sim::StepView& v) {
			for (size_t a = 0; a < angles.size(); a++) {
				double x = v.world.angle(int(a));
				lo[a] = std::min(lo[a], x), hi[a] = std::max(hi[a], x);
			}
		};
		std::vector<double> last;
		sim::StepObserver watch_last = [&](const sim::StepView& v) {
			watch(v);
			last.assign(angles.size(), 0);
			for (size_t a = 0; a < angles.size(); a++) last[a] = v.world.angle(int(a));
		};
		e.run(constant_individual(*p, push), context(1, 100), nullptr, &watch_last);
		// ODE's stops act once a joint has passed them, so a leg swung hard
		// or hit by a fall passes its stop by a little, then comes back.
		const double overshoot = 0.2, settled = 0.03;
		const bool constant = push[0] != '(';
		for (size_t a = 0; a < angles.size(); a++) {
			EXPECT_LE(hi[a], angles[a].hi + overshoot) << angles[a].name << " " << push;
			EXPECT_GE(lo[a], angles[a].lo - overshoot) << angles[a].name << " " << push;
			if (!constant) continue;  // pressed steadily, it rests at the stop
			EXPECT_LE(last[a], angles[a].hi + settled) << angles[a].name << " " << push;
			EXPECT_GE(last[a], angles[a].lo - settled) << angles[a].name << " " << push;
		}
		// ... and the torque did reach a stop.
		double reach = 0;
		for (size_t a = 0; a < angles.size(); a++)
			reach = std::max(reach, std::max(hi[a] / angles[a].hi, lo[a] / angles[a].lo));
		EXPECT_GT(reach, 0.9) << push;
	}
}

TEST(SimCharacter, PerJointOutputIsClampedToTheTorqueRange) {
	auto p = load_text(kPendulum);
	sim::CharacterEvaluator e(*p);
	std::vector<double> torques;
	sim::StepObserver watch = [&](const sim::StepView& v) { torques.push_back(v.torques[0]); };
	gp::Score huge = e.run(constant_individual(*p, "1000"), context(), nullptr, &watch);
	ASSERT_FALSE(torques.empty());
	for (double t : torques) EXPECT_EQ(t, 40);
	// Clamped before it reaches the joint: the same motion as asking for 40.
	gp::Score exact = e.run(constant_individual(*p, "40"), context(), nullptr, nullptr);
	expect_same(huge, exact);
	gp::Score less = e.run(constant_individual(*p, "39"), context(), nullptr, nullptr);
	EXPECT_NE(less.fitness, exact.fitness);
}

TEST(SimCharacter, SetNodesAddUpButTheirSumIsClamped) {
	std::string text = kPendulum;
	text.replace(text.find("per-joint"), 9, "single arm");
	auto p = load_text(text);
	EXPECT_EQ(p->controller_names(), std::vector<std::string>{"arm"});
	sim::CharacterEvaluator e(*p);
	std::vector<double> torques;
	sim::StepObserver watch = [&](const sim::StepView& v) { torques.push_back(v.torques[0]); };
	e.run(constant_individual(*p, "(+ (set swing 15) (set swing 10))"), context(), nullptr, &watch);
	ASSERT_FALSE(torques.empty());
	EXPECT_EQ(torques[0], 25);  // both set nodes count
	torques.clear();
	e.run(constant_individual(*p, "(+ (set swing 30) (set swing 30))"), context(), nullptr, &watch);
	EXPECT_EQ(torques[0], 40);  // but not beyond the joint's strength
	torques.clear();
	e.run(constant_individual(*p, "(- (set swing -30) (set swing -30))"), context(), nullptr, &watch);
	EXPECT_EQ(torques[0], -40);
}

TEST(SimCharacter, ContactSensorChangesWhenAFootLands) {
	auto p = load_text(R"((character (name drop)
	  (box foot (size 1 0.4 1) (position 0 1.5 0))
	  (box other (size 1 0.4 1) (position 3 5 0))
	  (contact foot other)
	  (controllers single)
	  (fitness (goal end (y foot)) (failure -100))))");
	gp::Config cfg;
	sim::CharacterEvaluator e(*p);
	std::vector<double> foot, other;
	const int slot = p->contact_slot();
	sim::StepObserver watch = [&](const sim::StepView& v) {
		foot.push_back(v.inputs[slot]);
		other.push_back(v.inputs[slot + 1]);
	};
	e.run(constant_individual(*p, "(contact foot)"), context(), nullptr, &watch);
	ASSERT_GT(foot.size(), 100u);
	EXPECT_EQ(foot.front(), -1);  // falling
	EXPECT_EQ(foot.back(), 1);    // landed
	size_t landed = size_t(std::find(foot.begin(), foot.end(), 1.0) - foot.begin());
	// From 1.5 - 0.2 = 1.3 up, it takes about sqrt(2 * 1.3 / 9.81) = 0.51 s.
	EXPECT_NEAR(double(landed), 51, 4);
	// The higher box lands later.
	size_t other_landed = size_t(std::find(other.begin(), other.end(), 1.0) - other.begin());
	EXPECT_GT(other_landed, landed + 30);
}

TEST(SimCharacter, PushMovesTheBalancingBiped) {
	std::string text = gp::read_file(shipped("biped-balance"));
	auto p = load_shipped("biped-balance");
	ASSERT_EQ(p->character().fitness.tests.size(), 4u);
	// The same biped with a fixed push, beside one not pushed.
	auto with = load_text(R"((character (name pushed)
	  (box pelvis (size 2 1 1) (position 0 6.5 0))
	  (box thigh.l (size 0.6 3 0.6) (position 0.7 4.5 0))
	  (box thigh.r (size 0.6 3 0.6) (position -0.7 4.5 0))
	  (universal hip.l (bodies pelvis thigh.l) (anchor 0.7 6 0) (angle x (axis 1 0 0)) (angle z (axis 0 0 1)))
	  (universal hip.r (bodies pelvis thigh.r) (anchor -0.7 6 0) (angle x (axis 1 0 0)) (angle z (axis 0 0 1)))
	  (fitness (goal z (z pelvis)) (failure -100)
	    (test pushed (push pelvis (at 5) (force 200) (direction 0 0 1) (duration 10)))
	    (test still))))");
	sim::Trace trace;
	with->trace(constant_individual(*with, "0"), context(), &trace);
	std::map<int, std::vector<double>> z;
	for (const sim::TraceFrame& f : trace.frames) z[f.test].push_back(f.poses[0].pos[2]);
	ASSERT_GT(z[0].size(), 30u);
	ASSERT_GT(z[1].size(), 30u);
	EXPECT_EQ(z[0][4], z[1][4]);         // the same until the push
	EXPECT_GT(z[0][30] - z[1][30], 0.3);  // then moved along it
}

TEST(SimCharacter, PushesAreDrawnPerIndividualAndTest) {
	auto p = load_shipped("biped-balance");
	const auto& tests = p->character().fitness.tests;
	std::vector<long> first;
	for (size_t k = 0; k < tests.size(); k++) {
		gp::Rng a(5, 10, "g1.i1", "test-" + std::to_string(k)), b(5, 10, "g1.i1", "test-" + std::to_string(k));
		auto pa = tests[k].draw(a), pb = tests[k].draw(b);
		ASSERT_EQ(pa.size(), 1u);
		EXPECT_EQ(pa[0].at, pb[0].at);
		EXPECT_GE(pa[0].at, 0);
		EXPECT_LT(pa[0].at, 80);
		EXPECT_NEAR(std::sqrt(pa[0].force[0] * pa[0].force[0] + pa[0].force[2] * pa[0].force[2]), 200, 1e-9);
		first.push_back(pa[0].at);
	}
	// Other individuals are pushed at other steps.
	int differ = 0;
	for (int i = 2; i < 12; i++) {
		gp::Rng r(5, 10, "g1.i" + std::to_string(i), "test-0");
		differ += tests[0].draw(r)[0].at != first[0];
	}
	EXPECT_GE(differ, 7);
}

TEST(SimDeterminism, ConstantControllerScoresTheSameTwice) {
	auto p = load_shipped("biped-feet");
	auto ind = constant_individual(*p, "(iflz (joint knee.l) 12 -7)");
	auto e1 = p->make_evaluator();
	auto e2 = p->make_evaluator();
	expect_same(e1->evaluate(ind, context()), e2->evaluate(ind, context()));
}

TEST(SimDeterminism, ReusedEvaluatorMatchesAFreshOne) {
	for (const char* name : {"biped-feet", "biped-balance", "creature-ball"}) {
		auto p = load_shipped(name);
		auto reused = p->make_evaluator();
		for (int i = 0; i < 6; i++) {
			gp::Individual ind = random_individual(*p, i);
			gp::Score a = reused->evaluate(ind, context());
			gp::Score b = p->make_evaluator()->evaluate(ind, context());
			expect_same(a, b);
		}
	}
}

TEST(SimDeterminism, TraceScoresAsTheEvaluatorDoes) {
	auto p = load_shipped("biped-balance");
	gp::Individual ind = random_individual(*p, 3);
	sim::Trace trace;
	gp::Score traced = p->trace(ind, context(), &trace);
	expect_same(traced, p->make_evaluator()->evaluate(ind, context()));
	EXPECT_EQ(trace.fitness, traced.fitness);
}

TEST(SimDeterminism, QuickStepperIsRepeatable) {
	gp::Config cfg;
	cfg.set("worldStepper", "quick", "test", 1, 1);
	auto p = load_shipped("biped-feet", cfg);
	EXPECT_TRUE(p->world_settings().quick);
	gp::Individual ind = random_individual(*p, 4);
	gp::Score a = p->make_evaluator()->evaluate(ind, context());
	auto e = p->make_evaluator();
	e->evaluate(random_individual(*p, 5), context());
	expect_same(a, e->evaluate(ind, context()));
}

TEST(SimTrace, OneFramePerStepWithEveryBody) {
	auto p = load_shipped("creature-ball");
	gp::Individual ind = random_individual(*p, 2);
	sim::Trace trace;
	gp::Score s = p->trace(ind, context(), &trace);
	EXPECT_EQ(long(trace.frames.size()), s.steps);
	ASSERT_EQ(trace.shapes.size(), 6u);
	EXPECT_EQ(trace.shapes[5].body, "ball");
	EXPECT_EQ(trace.shapes[5].kind, sim::Shape::Sphere);
	EXPECT_EQ(trace.character, "creature-ball");
	for (size_t i = 0; i < trace.frames.size(); i++) {
		ASSERT_EQ(trace.frames[i].poses.size(), 6u);
		EXPECT_EQ(trace.frames[i].step, long(i));
	}
	// It reads back through the trace format.
	std::string text;
	sim::write_trace(text, trace);
	sim::Trace back = sim::read_trace(text, "trace");
	EXPECT_EQ(back.frames.size(), trace.frames.size());
	EXPECT_EQ(back.frames.back().poses[0].pos[2], trace.frames.back().poses[0].pos[2]);
}

TEST(SimTrace, FourTestsGiveFourRunsOfFrames) {
	auto p = load_shipped("biped-balance");
	sim::Trace trace;
	gp::Score s = p->trace(constant_individual(*p, "0"), context(), &trace);
	EXPECT_EQ(long(trace.frames.size()), s.steps);
	EXPECT_EQ(trace.frames.front().test, 0);
	EXPECT_EQ(trace.frames.back().test, 3);
}

TEST(SimRobustness, NonFiniteControllerOutputFails) {
	auto p = load_shipped("biped");
	gp::Score s = p->make_evaluator()->evaluate(constant_individual(*p, "(* 1e300 1e300)"), context());
	EXPECT_TRUE(s.failed);
	EXPECT_TRUE(std::isfinite(s.fitness));
	EXPECT_LT(s.fitness, p->character().fitness.lowest_passing(context().phi()));
}

TEST(SimRobustness, BlownUpSimulationFailsWithoutCrashing) {
	// An unclamped joint driven with an absurd torque throws the bodies off.
	auto p = load_text(R"((character (name wild)
	  (box a (size 1 1 1) (position 0 3 0))
	  (box b (size 1 1 1) (position 1.5 3 0))
	  (hinge j (bodies a b) (anchor 0.75 3 0) (axis 0 0 1))
	  (fitness (goal up (y a)) (failure -100))))");
	gp::Score s = p->make_evaluator()->evaluate(constant_individual(*p, "1e12"), context());
	EXPECT_TRUE(s.failed);
	EXPECT_EQ(s.fitness, -100);
	EXPECT_LT(s.steps, p->max_steps());
}

TEST(SimRobustness, MissingControllerFails) {
	auto p = load_shipped("biped");
	gp::Individual ind = constant_individual(*p, "0");
	ind.controllers.pop_back();
	EXPECT_TRUE(p->make_evaluator()->evaluate(ind, context()).failed);
}

TEST(SimNodes, SensorsAndSwitchesInTheNodeSet) {
	gp::Config cfg;
	cfg.set("Balance", "0", "test", 1, 1);
	cfg.set("Sin", "0", "test", 2, 1);
	cfg.set("constMean", "3", "test", 3, 1);
	cfg.set("constDeviation", "25", "test", 4, 1);
	auto p = load_shipped("biped-feet", cfg);
	std::vector<std::string> names = p->controller_names();
	EXPECT_EQ(names, (std::vector<std::string>{"hip.l.x", "hip.l.z", "hip.r.x", "hip.r.z", "knee.l", "knee.r", "ankle.l",
	                                           "ankle.r"}));
	std::map<std::string, int> on, all;
	for (const gp::NodeKind& k : p->nodes().kinds()) all[k.config_name]++, on[k.config_name] += k.enabled;
	EXPECT_EQ(all["Joint"], 8);
	EXPECT_EQ(all["Contact"], 2);
	EXPECT_EQ(all["Balance"], 2);
	EXPECT_EQ(on["Balance"], 0);
	EXPECT_EQ(on["Sin"], 0);
	EXPECT_EQ(all["Set"], 0);  // per-joint controllers have no set nodes
	EXPECT_EQ(p->nodes().const_mean, 3);
	EXPECT_EQ(p->nodes().const_dev, 25);

	auto single = load_shipped("biped-feet-single");
	EXPECT_EQ(single->controller_names(), std::vector<std::string>{"body"});
	int sets = 0;
	for (const gp::NodeKind& k : single->nodes().kinds()) sets += k.config_name == "Set";
	EXPECT_EQ(sets, 8);
}

TEST(SimNodes, BalanceAndTimeSensorsRead) {
	auto p = load_shipped("biped-feet");
	sim::CharacterEvaluator e(*p);
	std::vector<double> bx, bz, t;
	sim::StepObserver watch = [&](const sim::StepView& v) {
		bx.push_back(v.inputs[p->balance_slot()]);
		bz.push_back(v.inputs[p->balance_slot() + 1]);
		t.push_back(v.inputs[p->time_slot()]);
	};
	e.run(constant_individual(*p, "0"), context(), nullptr, &watch);
	ASSERT_GT(t.size(), 3u);
	EXPECT_EQ(t[0], 1);
	EXPECT_EQ(t[2], 3);
	// Pelvis centred over the feet in x, behind their centres in z (feet at z 0.3).
	EXPECT_NEAR(bx[0], 0, 1e-9);
	EXPECT_NEAR(bz[0], -0.3, 1e-9);
}

TEST(SimNodes, BodySensorsOnlyWhenDeclared) {
	std::map<std::string, int> kinds;
	auto staged = load_shipped("biped-walk-staged");
	for (const gp::NodeKind& k : staged->nodes().kinds()) kinds[k.config_name]++;
	EXPECT_EQ(kinds["Body"], 0);
	auto p = load_text(body_sensor_character("(test still)"));
	kinds.clear();
	for (const gp::NodeKind& k : p->nodes().kinds()) kinds[k.config_name]++;
	EXPECT_EQ(kinds["Body"], sim::body_sensor_count);
	for (int k = 0; k < sim::body_sensor_count; k++)
		EXPECT_EQ(p->input_names()[size_t(p->body_slot() + k)], std::string("body ") + sim::body_sensor_names[k]);
	// The tree is read by name, as records store it.
	gp::Tree t = p->nodes().parse(gp::parse_all("(+ (body pitch) (body pitch-rate))", "tree")[0], "tree");
	EXPECT_EQ(t.nodes.size(), 3u);
}

TEST(SimNodes, BodySensorsReadLeanTurnAndVelocity) {
	const double deg = 3.14159265358979323846 / 180;
	// Leaning 10 degrees forward (heading 0, toward +z).
	auto fwd = load_text(body_sensor_character("(test lean (tilt (heading 0) (angle 10)))"));
	FirstStep f = first_step(*fwd, "0");
	int b = fwd->body_slot();
	EXPECT_NEAR(f.in[size_t(b + 0)], 10 * deg, 0.02);  // pitch
	EXPECT_NEAR(f.in[size_t(b + 1)], 0, 1e-6);         // roll
	EXPECT_NEAR(f.in[size_t(b + 2)], 0, 1e-6);         // yaw
	EXPECT_GT(f.in[size_t(b + 7)], 3);                 // height
	EXPECT_LT(f.in[size_t(b + 7)], 4);
	// Leaning 10 degrees to the left (+x).
	auto left = load_text(body_sensor_character("(test lean (tilt (heading 90) (angle 10)))"));
	f = first_step(*left, "0");
	EXPECT_NEAR(f.in[size_t(b + 0)], 0, 0.02);
	EXPECT_NEAR(f.in[size_t(b + 1)], 10 * deg, 0.02);
	// Moving forward at 2 and to the left at 1, turning over forward.
	auto moving = load_text(body_sensor_character("(test go (velocity pelvis 1 0 2))"));
	f = first_step(*moving, "0");
	EXPECT_NEAR(f.in[size_t(b + 5)], 2, 0.3);
	EXPECT_NEAR(f.in[size_t(b + 6)], 1, 0.3);
	// The pelvis falling forward pitches forward: the rate is the pitch's derivative.
	auto fall = load_text(body_sensor_character("(test lean (tilt (heading 0) (angle 20)))"));
	sim::CharacterEvaluator e(*fall);
	std::vector<double> pitch, rate;
	sim::StepObserver watch = [&](const sim::StepView& v) {
		pitch.push_back(v.inputs[fall->body_slot()]);
		rate.push_back(v.inputs[fall->body_slot() + 3]);
	};
	e.run(constant_individual(*fall, "0"), context(), nullptr, &watch);
	ASSERT_GT(pitch.size(), 40u);
	EXPECT_GT(pitch[40], pitch[0]);
	EXPECT_NEAR(rate[30], (pitch[31] - pitch[29]) / 0.02, 0.05 + 0.1 * std::fabs(rate[30]));
}

TEST(SimNodes, BodySensorsMirrorLeftAndRight) {
	auto p = load_text(body_sensor_character("(test lean (tilt (heading 90) (angle 10)) (velocity pelvis 1 0 2))"));
	// Roll and sideways speed change sign in the mirror, pitch and forward speed do not.
	FirstStep roll = first_step(*p, "(body roll)");
	EXPECT_GT(roll.left, 0.1);
	EXPECT_NEAR(roll.right, -roll.left, 1e-12);
	FirstStep side = first_step(*p, "(body sideways)");
	EXPECT_GT(side.left, 0.5);
	EXPECT_NEAR(side.right, -side.left, 1e-12);
	FirstStep ahead = first_step(*p, "(body forward)");
	EXPECT_GT(ahead.left, 1);
	EXPECT_EQ(ahead.right, ahead.left);
	FirstStep up = first_step(*p, "(body height)");
	EXPECT_EQ(up.right, up.left);
}

TEST(SimShipped, EveryCharacterLoadsSimulatesAndScores) {
	std::string dir = gp::share_dir() + "/characters";
	DIR* d = opendir(dir.c_str());
	ASSERT_NE(d, nullptr) << dir;
	int count = 0;
	while (dirent* e = readdir(d)) {
		std::string f = e->d_name;
		if (f.size() < 4 || f.substr(f.size() - 3) != ".sx") continue;
		std::string path = dir + "/" + f;
		std::vector<gp::Sexp> all = gp::parse_all(gp::read_file(path), path);
		if (all.empty() || all[0].head() != "character") continue;
		std::string name = f.substr(0, f.size() - 3);
		gp::Config cfg;
		cfg.load(gp::share_dir() + "/configs/" + name + ".cfg");  // every character has a config
		EXPECT_EQ(cfg.str("character"), name);
		auto problem = gp::load_problem(cfg);
		auto* p = dynamic_cast<sim::CharacterProblem*>(problem.get());
		ASSERT_NE(p, nullptr) << name;
		EXPECT_EQ(p->character().name, name);
		ASSERT_FALSE(p->term_names().empty());
		auto ev = p->make_evaluator();
		bool some_moved = false;
		for (int i = 0; i < 4; i++) {
			gp::Score s = ev->evaluate(random_individual(*p, i), context(1, 100));
			EXPECT_TRUE(std::isfinite(s.fitness)) << name;
			EXPECT_EQ(s.terms.size(), p->term_names().size()) << name;
			EXPECT_GT(s.steps, 0) << name;
			if (!s.failed) some_moved = true;
		}
		EXPECT_TRUE(some_moved) << name << ": every random individual failed";
		// A failed individual ranks below any that passes, at every phase.
		for (double phi : {0.1, 0.5, 1.0})
			EXPECT_LT(p->character().fitness.failure_score(phi), p->character().fitness.lowest_passing(phi)) << name;
		count++;
	}
	closedir(d);
	EXPECT_GE(count, 9);
}

// ---------------------------------------------------------------------------
// The means of walking: servo joints, oscillator nodes, left/right symmetry,
// ground contact in fitness.  Scored as in the last generation of a run.

namespace {

gp::EvalContext late() {
	gp::EvalContext c;
	c.seed = 1, c.generation = 40, c.generations = 40;
	return c;
}

}  // namespace

// ---------------------------------------------------------------------------
// Servo joints

TEST(SimServo, TargetAngleIsReachedAndHeld) {
	auto p = load_text(pendulum("(servo 200 20)"));
	ASSERT_TRUE(p->character().angles[0].servo);
	sim::CharacterEvaluator e(*p);
	double last = 0, torque = 0;
	sim::StepObserver watch = [&](const sim::StepView& v) { last = v.world.angle(0), torque = v.torques[0]; };
	for (double target : {0.5, -0.3}) {
		e.run(with_trees(*p, {}, gp::format_number(target)), late(), nullptr, &watch);
		EXPECT_NEAR(last, target, 0.02) << target;
		EXPECT_LT(std::fabs(torque), 5) << target;  // held against the arm's small weight
	}
	// Without (servo ...) the same output is a torque, which gravity balances elsewhere.
	auto raw = load_text(pendulum(""));
	sim::CharacterEvaluator r(*raw);
	sim::StepObserver watch_raw = [&](const sim::StepView& v) { last = v.world.angle(0); };
	r.run(with_trees(*raw, {}, "0.5"), late(), nullptr, &watch_raw);
	EXPECT_GT(std::fabs(last - 0.5), 0.1);
}

TEST(SimServo, TorqueStaysWithinTheJointsLimit) {
	auto p = load_text(pendulum("(servo 1e6 0)"));
	sim::CharacterEvaluator e(*p);
	double most = 0;
	sim::StepObserver watch = [&](const sim::StepView& v) { most = std::max(most, std::fabs(v.torques[0])); };
	e.run(with_trees(*p, {}, "1"), late(), nullptr, &watch);
	EXPECT_EQ(most, 40);
}

TEST(SimServo, BadGainsAreErrors) {
	for (const char* bad : {"(servo -1 2)", "(servo 1)", "(servo 1 2 3)", "(servo a 2)"})
		EXPECT_THROW(load_text(pendulum(bad)), gp::InputError) << bad;
}

// ---------------------------------------------------------------------------
// Motor joints: ODE's joint motor, solved with the step's constraints

namespace {

const char* kArm = R"((character (name arm)
  (box arm (size 0.2 2 0.2) (position 0 5 0))
  (hinge swing (bodies world arm) (anchor 0 6 0) (axis 0 0 1) (limit -90 90) FIELDS)
  (controllers per-joint)
  (fitness (goal end (y arm)) (failure -100)))
)";

std::string arm(const std::string& fields) {
	std::string t = kArm;
	t.replace(t.find("FIELDS"), 6, fields);
	return t;
}

struct Track {
	std::vector<double> angle, output;
};

Track follow(const sim::CharacterProblem& p, const std::string& tree) {
	Track t;
	sim::CharacterEvaluator e(p);
	sim::StepObserver watch = [&](const sim::StepView& v) {
		t.angle.push_back(v.world.angle(0));
		t.output.push_back(v.torques[0]);
	};
	e.run(with_trees(p, {}, tree), late(), nullptr, &watch);
	return t;
}

}  // namespace

TEST(SimMotor, ReachesItsTargetAndHoldsItWhereAServoSags) {
	std::string reversed = arm("(torque 40) (motor 0.01)");
	reversed.replace(reversed.find("(bodies world arm)"), 18, "(bodies arm world)");
	// Either way round: ODE turns a joint fixed to the world first the other way.
	for (const std::string& text : {arm("(torque 40) (motor 0.01)"), reversed}) {
		auto p = load_text(text);
		ASSERT_TRUE(p->character().angles[0].motor);
		EXPECT_FALSE(p->character().angles[0].servo);
		for (double target : {0.5, -0.3}) {
			Track t = follow(*p, gp::format_number(target));
			ASSERT_FALSE(t.angle.empty());
			EXPECT_NEAR(t.angle.back(), target, 1e-4) << target;
			// Its output is the speed asked of the motor, about 0 once there.
			EXPECT_LT(std::fabs(t.output.back()), 0.01) << target;
		}
	}
	// A PD servo of the same torque holds the arm off its target by its weight.
	auto servo = load_text(arm("(torque 40) (servo 20 2)"));
	Track s = follow(*servo, "0.5");
	EXPECT_GT(std::fabs(s.angle.back() - 0.5), 0.01);
}

TEST(SimMotor, FollowsAMovingTargetWithinAStep) {
	// The target moves 0.002 radians a step; motor time one step reaches
	// each step's target by the end of that step.
	auto p = load_text(arm("(torque 40) (motor 0.01)"));
	Track t = follow(*p, "(* 0.002 time)");
	ASSERT_GT(t.angle.size(), 200u);
	double worst = 0;
	for (size_t k = 10; k < 200; k++) worst = std::max(worst, std::fabs(t.angle[k] - 0.002 * double(k + 1)));
	EXPECT_LT(worst, 1e-4);
	// A longer motor time closes only part of the gap each step.
	auto slow = load_text(arm("(torque 40) (motor 0.1)"));
	Track u = follow(*slow, "(* 0.002 time)");
	EXPECT_GT(std::fabs(u.angle[150] - 0.002 * 151), 0.01);
}

TEST(SimMotor, NeverExceedsItsTorque) {
	// The arm weighs 0.08 with its centre 1 from the hinge: holding it at
	// 60 degrees takes 0.68; a motor of 0.2 cannot, one of 2 can.
	auto weak = load_text(arm("(torque 0.2) (motor 0.01)"));
	Track w = follow(*weak, "1.0471975511965976");
	EXPECT_LT(w.angle.back(), 0.5);
	auto strong = load_text(arm("(torque 2) (motor 0.01)"));
	Track s = follow(*strong, "1.0471975511965976");
	EXPECT_NEAR(s.angle.back(), 1.0471975511965976, 1e-3);
}

TEST(SimMotor, ScoresRepeatBitForBitInAReusedWorld) {
	auto p = load_text(arm("(torque 5) (motor 0.02)"));
	sim::CharacterEvaluator e(*p);
	gp::Individual ind = with_trees(*p, {}, "(- 0.7 (* 0.004 time))");
	gp::Score a = e.evaluate(ind, late());
	gp::Score other = e.evaluate(with_trees(*p, {}, "-1.2"), late());
	gp::Score b = e.evaluate(ind, late());
	EXPECT_EQ(bits(a.fitness), bits(b.fitness));
	EXPECT_NE(bits(a.fitness), bits(other.fitness));
	sim::CharacterEvaluator fresh(*p);
	EXPECT_EQ(bits(fresh.evaluate(ind, late()).fitness), bits(a.fitness));
}

TEST(SimMotor, UniversalJointsTakeAMotorPerAngle) {
	// A motor on one angle of a universal joint, a servo on the other.
	auto p = load_text(R"((character (name u)
  (box arm (size 0.2 2 0.2) (position 0 5 0))
  (universal swing (bodies arm world) (anchor 0 6 0)
    (angle x (axis 1 0 0) (limit -60 60) (torque 40) (motor 0.01))
    (angle z (axis 0 0 1) (limit -60 60) (torque 40) (servo 200 20)))
  (controllers per-joint)
  (fitness (goal end (y arm)) (failure -100))))");
	sim::CharacterEvaluator e(*p);
	double x = 0, z = 0;
	sim::StepObserver watch = [&](const sim::StepView& v) { x = v.world.angle(0), z = v.world.angle(1); };
	e.run(with_trees(*p, {{"swing.x", "0.4"}, {"swing.z", "-0.2"}}), late(), nullptr, &watch);
	EXPECT_NEAR(x, 0.4, 1e-4);
	EXPECT_NEAR(z, -0.2, 0.06);  // the servo sags by the arm's weight
}

TEST(SimMotor, BadMotorsAreErrors) {
	for (const char* bad : {"(torque 40) (motor 0)", "(torque 40) (motor -0.01)", "(torque 40) (motor)",
	                        "(torque 40) (motor 0.01 2)", "(torque 40) (motor a)", "(motor 0.01)",
	                        "(torque 40) (motor 0.01) (servo 200 20)"})
		EXPECT_THROW(load_text(arm(bad)), gp::InputError) << bad;
	try {
		load_text(arm("(motor 0.01)"));
		ADD_FAILURE() << "a motor without a torque loaded";
	} catch (const gp::InputError& e) {
		EXPECT_EQ(std::to_string(e.line) + ":" + std::to_string(e.col) + ": " + e.what(),
		          "3:3: the (motor ...) of joint angle 'swing' needs a (torque T)");
	}
}

// ---------------------------------------------------------------------------
// Ball joints: three angles about one point (ODE ball joint, angular motor in Euler mode)

namespace {

// An arm hanging from the world by a ball joint at its top; FIELDS go in
// every angle.
std::string ball_arm(const std::string& x, const std::string& y, const std::string& z) {
	return "(character (name ball)\n"
	       "  (box arm (size 0.2 2 0.4) (position 0 5 0))\n"
	       "  (ball shoulder (bodies arm world) (anchor 0 6 0)\n"
	       "    (angle x (axis 1 0 0) " + x + ")\n"
	       "    (angle y " + y + ")\n"
	       "    (angle z (axis 0 0 1) " + z + "))\n"
	       "  (controllers per-joint)\n"
	       "  (fitness (goal end (y arm)) (failure -100)))\n";
}

// The three angles after every step.
std::vector<std::array<double, 3>> ball_angles(const sim::CharacterProblem& p, const std::map<std::string, std::string>& trees) {
	std::vector<std::array<double, 3>> out;
	sim::StepObserver watch = [&](const sim::StepView& v) { out.push_back({v.world.angle(0), v.world.angle(1), v.world.angle(2)}); };
	sim::CharacterEvaluator e(p);
	e.run(with_trees(p, trees), late(), nullptr, &watch);
	return out;
}

}  // namespace

TEST(SimBall, EachAngleReachesItsTarget) {
	// Motors reach each target exactly, servos within their sag under the
	// arm's weight (the twist about the arm's own length, y, turns so small
	// an inertia that it gets a motor either way).
	struct Drive {
		std::string xz, y;
	};
	for (const Drive& d : {Drive{"(torque 500) (motor 0.05)", "(torque 500) (motor 0.05)"},
	                       Drive{"(torque 50) (servo 20 2)", "(torque 5) (motor 0.05)"}}) {
		const std::string drive = d.xz;
		auto p = load_text(ball_arm(d.xz, "(limit -60 60) " + d.y, d.xz));
		EXPECT_EQ(p->controller_names(), (std::vector<std::string>{"shoulder.x", "shoulder.y", "shoulder.z"}));
		auto a = ball_angles(*p, {{"shoulder.x", "0.4"}, {"shoulder.y", "-0.3"}, {"shoulder.z", "0.5"}});
		ASSERT_EQ(a.size(), 1000u);
		double tolerance = drive.find("motor") != std::string::npos ? 1e-4 : 0.05;
		EXPECT_NEAR(a.back()[0], 0.4, tolerance) << drive;
		EXPECT_NEAR(a.back()[1], -0.3, tolerance) << drive;
		EXPECT_NEAR(a.back()[2], 0.5, tolerance) << drive;
	}
}

TEST(SimBall, LimitsHoldAgainstTorque) {
	// A raw torque of 20 on each angle, stops at 30, 20 and 25 degrees: each
	// settles on its stop (ODE's stops may be passed briefly, so the last
	// half of the test is checked, within a degree).
	auto p = load_text(ball_arm("(limit -30 30)", "(limit -20 20)", "(limit -25 25)"));
	auto a = ball_angles(*p, {{"shoulder.x", "20"}, {"shoulder.y", "20"}, {"shoulder.z", "-20"}});
	ASSERT_EQ(a.size(), 1000u);
	const double deg = M_PI / 180;
	for (size_t k = 500; k < a.size(); k++) {
		EXPECT_LE(std::fabs(a[k][0]), 31 * deg) << k;
		EXPECT_LE(std::fabs(a[k][1]), 21 * deg) << k;
		EXPECT_LE(std::fabs(a[k][2]), 26 * deg) << k;
	}
	// Each reads positive the way a positive torque turns it.
	EXPECT_NEAR(a.back()[0], 30 * deg, 1 * deg);
	EXPECT_NEAR(a.back()[1], 20 * deg, 1 * deg);
	EXPECT_NEAR(a.back()[2], -25 * deg, 1 * deg);
	// Without the stops the same torques turn it further.
	auto free = load_text(ball_arm("", "", ""));
	auto b = ball_angles(*free, {{"shoulder.x", "20"}, {"shoulder.y", "20"}, {"shoulder.z", "-20"}});
	EXPECT_GT(std::fabs(b[300][0]) + std::fabs(b[300][2]), 60 * deg);
}

TEST(SimBall, ScoresRepeatBitForBit) {
	auto p = load_text(ball_arm("(torque 5) (servo 30 2)", "(limit -50 50) (torque 5) (servo 30 2)", "(torque 5) (motor 0.02)"));
	gp::Individual ind = with_trees(*p, {{"shoulder.x", "(* 0.001 time)"}, {"shoulder.y", "-0.4"}, {"shoulder.z", "0.3"}});
	sim::CharacterEvaluator e(*p);
	gp::Score a = e.evaluate(ind, late());
	e.evaluate(with_trees(*p, {}, "1"), late());
	gp::Score b = e.evaluate(ind, late());
	expect_same(a, b);
	EXPECT_EQ(bits(a.fitness), bits(b.fitness));
	sim::CharacterEvaluator fresh(*p);
	EXPECT_EQ(bits(fresh.evaluate(ind, late()).fitness), bits(a.fitness));
}

// ---------------------------------------------------------------------------
// Oscillators

TEST(SimOscillator, PeriodicInSecondsWithItsPhase) {
	gp::Config cfg;
	cfg.set("Osc", "1", "test", 1, 1);
	auto p = load_text(pendulum(""), cfg);
	bool on = false;
	for (const gp::NodeKind& k : p->nodes().kinds()) on |= k.config_name == "Osc" && k.enabled;
	EXPECT_TRUE(on);
	gp::Tree t = p->nodes().parse(gp::parse_all("(osc 0.5 0.25)", "tree")[0], "tree");
	std::vector<double> in(p->input_names().size(), 0);
	const int clock = p->clock_slot();
	gp::Program compiled = gp::compile(t);
	for (double sec : {0.0, 0.1, 0.125, 0.37, 1.0}) {
		in[size_t(clock)] = sec;
		double want = std::sin(2 * M_PI * (sec / 0.5 + 0.25));
		EXPECT_NEAR(gp::evaluate(t, in.data(), nullptr), want, 1e-12) << sec;
		EXPECT_EQ(gp::run(compiled, in.data(), nullptr), gp::evaluate(t, in.data(), nullptr)) << sec;
		in[size_t(clock) + 1] = 0.5;  // the mirrored side: half a period on
		EXPECT_NEAR(gp::evaluate(t, in.data(), nullptr), -want, 1e-12) << sec;
		in[size_t(clock) + 1] = 0;
	}
	// Protected: a vanishing period is no division by zero.
	gp::Tree zero = p->nodes().parse(gp::parse_all("(osc 0 0)", "tree")[0], "tree");
	EXPECT_TRUE(std::isfinite(gp::evaluate(zero, in.data(), nullptr)));
	// The clock runs with the simulation: dt 0.01 per step.
	sim::CharacterEvaluator e(*p);
	std::vector<double> clocks;
	sim::StepObserver watch = [&](const sim::StepView& v) { clocks.push_back(v.inputs[clock]); };
	e.run(with_trees(*p, {}, "0"), late(), nullptr, &watch);
	ASSERT_GT(clocks.size(), 2u);
	EXPECT_DOUBLE_EQ(clocks[0], 0.01);
	EXPECT_DOUBLE_EQ(clocks[2], 0.03);
}

TEST(SimOscillator, OffUnlessSwitchedOn) {
	auto p = load_text(pendulum(""));
	for (const gp::NodeKind* k : p->nodes().functions()) EXPECT_NE(k->config_name, "Osc");
}

// ---------------------------------------------------------------------------
// Symmetry

namespace {

const char* kSymmetry =
    "  (symmetry (pair hip.l.x hip.r.x) (pair hip.l.z hip.r.z -1) (pair knee.l knee.r) (pair ankle.l ankle.r)"
    " (pair foot.l foot.r))\n";

std::string with_symmetry(std::string text, const std::string& layout = "") {
	size_t at = text.find("  (controllers per-joint)");
	if (!layout.empty()) text.replace(at, 25, "  (controllers " + layout + ")");
	text.insert(at, kSymmetry);
	return text;
}

}  // namespace

// The gait clock (cycle sin), (cycle cos): one period for every controller,
// the mirrored side half a period later, off unless declared.
std::string cycle_character(const std::string& extra) {
	std::string c = body_sensor_character("");
	size_t at = c.find("(sensors joint body)");
	return c.replace(at, 20, "(sensors joint body cycle) " + extra);
}

TEST(SimNodes, CycleClockIsSharedAndMirroredHalfAPeriodOn) {
	std::map<std::string, int> kinds;
	auto plain = load_text(body_sensor_character(""));
	for (const gp::NodeKind& k : plain->nodes().kinds()) kinds[k.config_name]++;
	EXPECT_EQ(kinds["Cycle"], 0);
	auto p = load_text(cycle_character("(cycle 0.8)"));
	kinds.clear();
	for (const gp::NodeKind& k : p->nodes().kinds()) kinds[k.config_name]++;
	EXPECT_EQ(kinds["Cycle"], 2);
	EXPECT_EQ(p->input_names()[size_t(p->cycle_slot())], "cycle sin");
	EXPECT_EQ(p->input_names()[size_t(p->cycle_slot() + 1)], "cycle cos");
	const double two_pi = 6.283185307179586;
	sim::CharacterEvaluator e(*p);
	std::vector<double> s, c, left, right;
	sim::StepObserver watch = [&](const sim::StepView& v) {
		s.push_back(v.inputs[p->cycle_slot()]), c.push_back(v.inputs[p->cycle_slot() + 1]);
		left.push_back(v.torques[0]), right.push_back(v.torques[1]);
	};
	e.run(constant_individual(*p, "(* 100 (cycle sin))"), context(), nullptr, &watch);
	ASSERT_GT(s.size(), 100u);
	for (size_t k : {0, 19, 57, 99}) {
		double t = 0.01 * double(k + 1);
		EXPECT_NEAR(s[k], std::sin(two_pi * t / 0.8), 1e-12) << k;
		EXPECT_NEAR(c[k], std::cos(two_pi * t / 0.8), 1e-12) << k;
		EXPECT_NEAR(left[k], 100 * std::sin(two_pi * t / 0.8), 1e-9) << k;
		EXPECT_NEAR(right[k], -left[k], 1e-9) << k;  // half a period on: the sine's sign flips
	}
	// The default period is 1 s.
	auto one = load_text(cycle_character(""));
	FirstStep f = first_step(*one, "(cycle cos)");
	EXPECT_NEAR(f.in[size_t(one->cycle_slot())], std::sin(two_pi * 0.01), 1e-12);
	for (const char* bad : {"(cycle 0)", "(cycle -1)", "(cycle x)", "(cycle 1 2)"})
		EXPECT_THROW(load_text(cycle_character(bad)), gp::InputError) << bad;
}

TEST(SimSymmetry, RightSideHasNoControllerOfItsOwn) {
	auto p = load_text(with_symmetry(shipped_text("biped-walk")));
	EXPECT_EQ(p->controller_names(), (std::vector<std::string>{"hip.l.x", "hip.l.z", "knee.l", "ankle.l"}));
	auto single = load_text(with_symmetry(shipped_text("biped-walk"), "single"));
	std::vector<std::string> sets;
	for (const gp::NodeKind& k : single->nodes().kinds())
		if (k.config_name == "Set") sets.push_back(k.param);
	EXPECT_EQ(sets, (std::vector<std::string>{"hip.l.x", "hip.l.z", "knee.l", "ankle.l"}));
}

// A symmetric record moves as the full record whose right trees are the
// left ones written for the mirrored state by hand.
TEST(SimSymmetry, MirroredSideIsTheLeftTreeOnTheMirroredState) {
	gp::Config cfg = shipped_config("biped-walk");
	cfg.set("Osc", "1", "test", 1, 1);
	auto sym = load_text(with_symmetry(shipped_text("biped-walk")), cfg);
	auto full = load_text(shipped_text("biped-walk"), cfg);
	std::map<std::string, std::string> left = {
	    {"hip.l.x", "(* -20 (osc 1 0))"},
	    {"hip.l.z", "(* 10 (- (joint hip.l.z) (balance x)))"},
	    {"knee.l", "(iflz (contact foot.l) (* 30 (osc 1 0.25)) (* -3 (joint knee.r)))"},
	    {"ankle.l", "(* -5 (joint ankle.l))"}};
	std::map<std::string, std::string> both = left;
	both["hip.r.x"] = "(* -20 (osc 1 0.5))";
	both["hip.r.z"] = "(* -1 (* 10 (- (* -1 (joint hip.r.z)) (* -1 (balance x)))))";
	both["knee.r"] = "(iflz (contact foot.r) (* 30 (osc 1 0.75)) (* -3 (joint knee.l)))";
	both["ankle.r"] = "(* -5 (joint ankle.r))";
	std::vector<double> a, b;
	sim::StepObserver wa = [&](const sim::StepView& v) { a.insert(a.end(), v.torques, v.torques + 8); };
	sim::StepObserver wb = [&](const sim::StepView& v) { b.insert(b.end(), v.torques, v.torques + 8); };
	sim::CharacterEvaluator es(*sym), ef(*full);
	gp::Score ss = es.run(with_trees(*sym, left), late(), nullptr, &wa);
	gp::Score sf = ef.run(with_trees(*full, both), late(), nullptr, &wb);
	EXPECT_EQ(ss.steps, sf.steps);
	ASSERT_EQ(a.size(), b.size());
	ASSERT_GT(a.size(), 80u);
	for (size_t i = 0; i < 80; i++) EXPECT_NEAR(a[i], b[i], 1e-6) << i;
}

// A symmetric character reads only the slots its trees read on either
// side: those they name, and the slots the mirror moves into them (the
// right foot's contact for a left tree's (contact foot.l), ...).  A watcher
// makes it read every slot; the runs must not tell the difference.
TEST(SimSymmetry, ReadingOnlyTheSlotsEitherSideReadsScoresTheSame) {
	const char* const trees[] = {"(contact foot.l)", "(* 0.3 (contact foot.r))", "(* 2 (balance x))", "(balance z)",
	                             "(* 0.5 (body roll))", "(body yaw)", "(* 0.2 (body sideways))", "(body pitch-rate)",
	                             "(iflz (contact foot.l) (body roll-rate) (* -0.1 (balance x)))", "(* 0.5 (clip knee.l))",
	                             "(+ (clip hip.l.z) (* 0.1 (contact foot.r)))"};
	for (const char* name : {"biped-walk-staged", "biped-stride", "biped-stride-single", "biped-mocap"}) {
		auto p = load_shipped(name, max_steps(300));
		ASSERT_TRUE(p->character().symmetry.declared) << name;
		std::vector<gp::Individual> inds;
		for (const char* t : trees) {
			try {
				inds.push_back(constant_individual(*p, t, "g0.i" + std::to_string(inds.size())));
			} catch (const gp::InputError&) {
				// A sensor this character does not have.
			}
		}
		EXPECT_GE(inds.size(), 4u) << name;
		for (int i = 0; i < 6; i++) {
			gp::Rng rng(13, 0, gp::make_id(1, i), "init");
			gp::Individual ind = gp::random_individual(p->nodes(), p->controller_names(), rng, 8, i % 2 == 0);
			ind.id = gp::make_id(1, i);
			inds.push_back(ind);
		}
		sim::CharacterEvaluator e(*p);
		long watched = 0;
		sim::StepObserver watch = [&](const sim::StepView&) { watched++; };
		for (const gp::Individual& ind : inds) {
			gp::Score all = e.run(ind, context(), nullptr, &watch);
			gp::Score own = e.evaluate(ind, context());
			SCOPED_TRACE(std::string(name) + " " + ind.id);
			expect_same(own, all);
		}
		EXPECT_GT(watched, 0) << name;
	}
}

TEST(SimSymmetry, BadPairsAreErrors) {
	std::string text = shipped_text("biped-walk");
	for (const char* bad : {"(symmetry)", "(symmetry (pair hip.l.x hip.l.x))", "(symmetry (pair hip.l.x hip.r.x 2))",
	                        "(symmetry (pair hip.l.x knee.l) (pair knee.l knee.r))", "(symmetry (pair pelvis foot.l))",
	                        "(symmetry (pair hip.l.x nothing))", "(symmetry (pair foot.l foot.r))",
	                        "(symmetry (pair knee.l knee.r) (mirror x))"}) {
		std::string t = text;
		t.insert(t.find("  (controllers per-joint)"), std::string(bad) + "\n");
		EXPECT_THROW(load_text(t), gp::InputError) << bad;
	}
}

// ---------------------------------------------------------------------------
// Ground contact in fitness expressions

TEST(SimTouches, ExitWhenTheTorsoTouchesTheGround) {
	// The passive biped falls; with the touch exit it stops at the step its
	// pelvis lands, not before.
	std::string text = shipped_text("biped-walk");
	text.replace(text.find("(exit (< (y pelvis) 5))"), 23, "(exit (touches pelvis))");
	text.replace(text.find("(fail (< (dot pelvis z z) 0))"), 29, "");
	gp::Config cfg = shipped_config("biped-walk");
	auto p = load_text(text, cfg);
	sim::CharacterEvaluator e(*p);
	std::vector<bool> down;
	std::vector<double> pelvis_y;
	sim::StepObserver watch = [&](const sim::StepView& v) {
		down.push_back(v.world.touching(0));
		pelvis_y.push_back(v.world.position(0)[1]);
	};
	gp::Score s = e.run(with_trees(*p, {}), late(), nullptr, &watch);
	ASSERT_LT(s.steps, 1000);
	ASSERT_EQ(size_t(s.steps), down.size());
	EXPECT_TRUE(down.back());  // it stopped at the first step the pelvis touched
	for (size_t i = 0; i + 1 < down.size(); i++) EXPECT_FALSE(down[i]) << i;
	EXPECT_LT(pelvis_y.back(), 1.5);  // lying on the ground (half its depth is 0.5)
}

TEST(SimTouches, ReadsZeroForABodyInTheAir) {
	std::string text = pendulum("");
	text.replace(text.find("(goal end (y arm))"), 18, "(goal end (max-of (touches arm)))");
	auto p = load_text(text);
	gp::Score s = p->make_evaluator()->evaluate(with_trees(*p, {}), late());
	EXPECT_EQ(s.terms[0], 0);
}
