// The means of walking and the measure of it, against real ODE: gait facts
// of a replay (gp-sim --gait, the census), servo joints, oscillator nodes and
// left/right symmetry.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "gp/ops.hpp"
#include "gp/problem.hpp"
#include "gp/program.hpp"
#include "sim/gait.hpp"
#include "sim/character_problem.hpp"
#include "gp_fixture.hpp"
#include "sim_fixture.hpp"

namespace {

std::string shipped_text(const std::string& name) { return gp::read_file(gp::share_dir() + "/characters/" + name + ".sx"); }

gp::Config config_file(const std::string& name) {
	gp::Config cfg;
	cfg.load(gp::share_dir() + "/configs/" + name + ".cfg");
	return cfg;
}

gp::Individual read_record(const sim::CharacterProblem& p, const std::string& text) {
	gp::Reader r(text, "record");
	gp::Sexp s;
	EXPECT_TRUE(r.next(s));
	return gp::read_individual(s, p.nodes(), "record", 100000);
}

gp::Individual with_trees(const sim::CharacterProblem& p, const std::map<std::string, std::string>& trees,
                          const std::string& rest = "0") {
	gp::Individual ind;
	ind.id = "t1";
	for (const std::string& name : p.controller_names()) {
		auto it = trees.find(name);
		std::string text = it == trees.end() ? rest : it->second;
		ind.controllers.push_back({name, p.nodes().parse(gp::parse_all(text, "tree")[0], "tree")});
	}
	return ind;
}

gp::EvalContext context(int g = 40, int G = 40) {
	gp::EvalContext c;
	c.seed = 1, c.generation = g, c.generations = G;
	return c;
}

const char* kPendulum = R"((character (name pendulum)
  (box arm (size 0.2 2 0.2) (position 0 5 0))
  (hinge swing (bodies world arm) (anchor 0 6 0) (axis 0 0 1) (limit -60 60) (torque 40) SERVO)
  (controllers per-joint)
  (fitness (goal end (y arm)) (failure -100)))
)";

std::string pendulum(const std::string& servo) {
	std::string t = kPendulum;
	t.replace(t.find("SERVO"), 5, servo);
	return t;
}

}  // namespace

// The shipped walker, measured on its replay: every fact is checked against
// the trace of the same replay (the renderer's record of every body).
TEST(SimGait, ShippedWalkerMeasuredOnItsReplay) {
	gp::Config cfg = config_file("biped-walk");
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
	gp::Config cfg = config_file("biped-walk");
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

// ---------------------------------------------------------------------------
// Servo joints

TEST(SimServo, TargetAngleIsReachedAndHeld) {
	auto p = load_text(pendulum("(servo 200 20)"));
	ASSERT_TRUE(p->character().angles[0].servo);
	sim::CharacterEvaluator e(*p);
	double last = 0, torque = 0;
	sim::StepObserver watch = [&](const sim::StepView& v) { last = v.world.angle(0), torque = v.torques[0]; };
	for (double target : {0.5, -0.3}) {
		e.run(with_trees(*p, {}, gp::format_number(target)), context(), nullptr, &watch);
		EXPECT_NEAR(last, target, 0.02) << target;
		EXPECT_LT(std::fabs(torque), 5) << target;  // held against the arm's small weight
	}
	// Without (servo ...) the same output is a torque, which gravity balances elsewhere.
	auto raw = load_text(pendulum(""));
	sim::CharacterEvaluator r(*raw);
	sim::StepObserver watch_raw = [&](const sim::StepView& v) { last = v.world.angle(0); };
	r.run(with_trees(*raw, {}, "0.5"), context(), nullptr, &watch_raw);
	EXPECT_GT(std::fabs(last - 0.5), 0.1);
}

TEST(SimServo, TorqueStaysWithinTheJointsLimit) {
	auto p = load_text(pendulum("(servo 1e6 0)"));
	sim::CharacterEvaluator e(*p);
	double most = 0;
	sim::StepObserver watch = [&](const sim::StepView& v) { most = std::max(most, std::fabs(v.torques[0])); };
	e.run(with_trees(*p, {}, "1"), context(), nullptr, &watch);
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
	e.run(with_trees(p, {}, tree), context(), nullptr, &watch);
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
	gp::Score a = e.evaluate(ind, context());
	gp::Score other = e.evaluate(with_trees(*p, {}, "-1.2"), context());
	gp::Score b = e.evaluate(ind, context());
	EXPECT_EQ(bits(a.fitness), bits(b.fitness));
	EXPECT_NE(bits(a.fitness), bits(other.fitness));
	sim::CharacterEvaluator fresh(*p);
	EXPECT_EQ(bits(fresh.evaluate(ind, context()).fitness), bits(a.fitness));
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
	e.run(with_trees(*p, {{"swing.x", "0.4"}, {"swing.z", "-0.2"}}), context(), nullptr, &watch);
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
	e.run(with_trees(*p, {}, "0"), context(), nullptr, &watch);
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
	gp::Config cfg = config_file("biped-walk");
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
	gp::Score ss = es.run(with_trees(*sym, left), context(), nullptr, &wa);
	gp::Score sf = ef.run(with_trees(*full, both), context(), nullptr, &wb);
	EXPECT_EQ(ss.steps, sf.steps);
	ASSERT_EQ(a.size(), b.size());
	ASSERT_GT(a.size(), 80u);
	for (size_t i = 0; i < 80; i++) EXPECT_NEAR(a[i], b[i], 1e-6) << i;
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
	gp::Config cfg = config_file("biped-walk");
	auto p = load_text(text, cfg);
	sim::CharacterEvaluator e(*p);
	std::vector<bool> down;
	std::vector<double> pelvis_y;
	sim::StepObserver watch = [&](const sim::StepView& v) {
		down.push_back(v.world.touching(0));
		pelvis_y.push_back(v.world.position(0)[1]);
	};
	gp::Score s = e.run(with_trees(*p, {}), context(), nullptr, &watch);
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
	gp::Score s = p->make_evaluator()->evaluate(with_trees(*p, {}), context());
	EXPECT_EQ(s.terms[0], 0);
}
