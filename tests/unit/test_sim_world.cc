// Worlds and replays (lib/sim/world.cc): an individual scores the same whatever was
// scored before it in the process, in a reused world or a new one, through
// an evaluator or a trace; the medium of gp-character(5): buoyancy that
// floats or sinks a box as its density says, drag whose terminal velocity is
// the formula's, forces that are the same bytes on every run; the joints'
// rates read two at a time as planned, the one-by-one rates' bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include <ode/ode.h>

#include "gp/ops.hpp"
#include "gp/problem.hpp"
#include "sim/character_problem.hpp"
#include "sim/world.hpp"
#include "sim_fixture.hpp"

namespace {

std::vector<gp::Individual> random_individuals(const sim::CharacterProblem& p, int n) {
	std::vector<gp::Individual> out;
	for (int i = 0; i < n; i++) {
		std::string id = gp::make_id(1, i);
		gp::Rng rng(5, 1, id, "init");
		gp::Individual ind = gp::random_individual(p.nodes(), p.controller_names(), rng, 40, i % 2 == 1);
		ind.id = id;
		out.push_back(ind);
	}
	return out;
}

gp::EvalContext context() {
	gp::EvalContext c;
	c.seed = 5, c.generation = 2, c.generations = 2;
	return c;
}

// Scores (fitness, steps) by id, in the order given, with `score`.
template <class Score>
std::map<std::string, std::pair<double, long>> scores(const std::vector<gp::Individual>& inds,
                                                      const std::vector<size_t>& order, Score score) {
	std::map<std::string, std::pair<double, long>> out;
	for (size_t i : order) {
		gp::Score s = score(inds[i]);
		out[inds[i].id] = {s.fitness, s.steps};
	}
	return out;
}

}  // namespace

// The state a world keeps from one test to the next must be the state of a
// new world: here, the order in which its collision space pairs geoms.
TEST(SimReplay, ResetWorldCollidesInTheOrderOfANewOne) {
	for (const char* name : {"creature", "biped-feet"}) {
		auto p = load_shipped(name, max_steps(60));
		sim::World fresh(p->character(), p->world_settings());
		sim::World used(p->character(), p->world_settings());
		std::vector<double> torques(p->character().angles.size(), 7.0);
		for (int s = 0; s < 60; s++) {
			used.add_torques(torques.data());
			used.step();
		}
		used.reset();
		EXPECT_EQ(used.collision_order(), fresh.collision_order()) << name;
	}
}

TEST(SimReplay, EveryWayOfScoringGivesTheSameFitness) {
	for (const char* name : {"creature", "biped-feet", "biped-balance-random"}) {
		auto p = load_shipped(name, max_steps(150));
		std::vector<gp::Individual> inds = random_individuals(*p, 6);
		std::vector<size_t> forward{0, 1, 2, 3, 4, 5}, backward{5, 4, 3, 2, 1, 0}, shuffled{3, 0, 5, 1, 4, 2};

		auto reused = p->make_evaluator();
		auto one_world = scores(inds, forward, [&](const gp::Individual& i) { return reused->evaluate(i, context()); });
		auto reused2 = p->make_evaluator();
		auto backwards = scores(inds, backward, [&](const gp::Individual& i) { return reused2->evaluate(i, context()); });
		auto fresh = scores(inds, shuffled, [&](const gp::Individual& i) { return p->make_evaluator()->evaluate(i, context()); });
		auto fresh_problem = scores(inds, backward, [&](const gp::Individual& i) {
			auto q = load_shipped(name, max_steps(150));
			return q->make_evaluator()->evaluate(i, context());
		});
		auto traced = scores(inds, shuffled, [&](const gp::Individual& i) {
			sim::Trace t;
			gp::Score s = p->trace(i, context(), &t);
			EXPECT_EQ(t.fitness, s.fitness);
			return s;
		});
		// A world that stepped others before, then a trace, then the world again.
		auto mixed = scores(inds, backward, [&](const gp::Individual& i) {
			reused->evaluate(inds[(std::stoi(i.id.substr(4)) + 1) % inds.size()], context());
			p->trace(inds[(std::stoi(i.id.substr(4)) + 2) % inds.size()], context(), nullptr);
			return reused->evaluate(i, context());
		});
		EXPECT_EQ(one_world, backwards) << name;
		EXPECT_EQ(one_world, fresh) << name;
		EXPECT_EQ(one_world, fresh_problem) << name;
		EXPECT_EQ(one_world, traced) << name;
		EXPECT_EQ(one_world, mixed) << name;
	}
}

TEST(SimReplay, TraceNamesTheMainBody) {
	auto p = load_shipped("biped-feet", max_steps(20));
	sim::Trace t;
	p->trace(random_individuals(*p, 1)[0], context(), &t);
	EXPECT_EQ(t.main, "pelvis");
	std::string text;
	sim::write_trace(text, t);
	EXPECT_NE(text.find("(main pelvis)"), std::string::npos);
	sim::Trace back = sim::read_trace(text, "t");
	EXPECT_EQ(back.main, "pelvis");
	EXPECT_EQ(back.main_index(), 0u);

	// Optional on read; an unnamed main body is the first.
	sim::Trace old = sim::read_trace("(trace (id a) (bodies (b box 1 1 1) (c box 1 1 1)))\n(frame 0 (b 0 0 0 1 0 0 0) (c 1 0 0 1 0 0 0))\n", "t");
	EXPECT_EQ(old.main, "");
	EXPECT_EQ(old.main_index(), 0u);
	sim::Trace named = sim::read_trace("(trace (id a) (main c) (bodies (b box 1 1 1) (c box 1 1 1)))\n", "t");
	EXPECT_EQ(named.main_index(), 1u);
}

// A trace carries the generation, the phase factor and the fitness terms
// frame by frame; the last frame of a one-test character holds the terms
// the score has, so a viewer can draw them over time.
TEST(SimReplay, TraceCarriesTheTermsStepByStep) {
	auto p = load_shipped("creature", max_steps(60));
	gp::EvalContext ctx = context();
	for (const gp::Individual& ind : random_individuals(*p, 4)) {
		sim::Trace t;
		gp::Score s = p->trace(ind, ctx, &t);
		if (s.failed) continue;
		EXPECT_EQ(t.generation, 2);
		EXPECT_DOUBLE_EQ(t.phi, ctx.phi());
		ASSERT_EQ(t.term_names, p->term_names());
		ASSERT_FALSE(t.frames.empty());
		for (const sim::TraceFrame& f : t.frames) ASSERT_EQ(f.terms.size(), t.term_names.size());
		if (p->character().fitness.tests.size() == 1) {
			for (size_t i = 0; i < s.terms.size(); i++) EXPECT_DOUBLE_EQ(t.frames.back().terms[i], s.terms[i]) << i;
		}
		std::string text;
		sim::write_trace(text, t);
		sim::Trace back = sim::read_trace(text, "t");
		EXPECT_EQ(back.term_names, t.term_names);
		EXPECT_EQ(back.generation, 2);
		EXPECT_EQ(back.frames.back().terms, t.frames.back().terms);
		std::string again;
		sim::write_trace(again, back);
		EXPECT_EQ(again, text);
	}
	sim::Trace named = sim::read_trace("(trace (id a) (sets walk balance) (bodies (b box 1 1 1)))\n", "t");
	EXPECT_EQ(named.sets, (std::vector<std::string>{"walk", "balance"}));
	EXPECT_THROW(sim::read_trace("(trace (id a) (terms x y) (bodies (b box 1 1 1)))\n(frame 0 (terms 1) (b 0 0 0 1 0 0 0))\n", "t"),
	             gp::InputError);
}

// The friction model of gp-character(5): with cMu infinite a body resting on
// the ground cannot slide, however it is pushed short of tipping; with a
// finite cMu it slides once the push passes cMu times its weight.
TEST(SimReplay, InfiniteFrictionHoldsABodyAtRestWhereItIs) {
	// A slab of mass 2 (weight 19.62) with a limp knob on top, pushed along
	// +z at its centre by 30 for 2 s: tipping it would take about 78.
	const std::string slab =
	    "(character (name slab)\n"
	    "  (box slab (size 2 0.5 2) (density 1) (position 0 0.25 0))\n"
	    "  (box knob (size 0.2 0.2 0.2) (density 1) (position 0 0.6 0))\n"
	    "  (hinge h (bodies slab knob) (anchor 0 0.5 0) (axis 1 0 0) (torque 0))\n"
	    "  (fitness (goal z (z slab)) (failure -100) (test pushed (push slab (at 50) (force 30) (direction 0 0 1) (duration 200)))))\n";
	auto travel = [&](const std::string& mu) {
		gp::Config cfg = max_steps(300);
		cfg.set("cMu", mu, "test", 1, 1);
		auto p = load_text(slab, cfg);
		sim::Trace trace;
		p->trace(with_trees(*p, {}), context(), &trace);
		return trace.frames.back().poses[0].pos[2];
	};
	EXPECT_NEAR(travel("infinite"), 0, 1e-3);
	EXPECT_NEAR(travel("100"), 0, 1e-3);   // 100 x 19.62 is far more than 30
	EXPECT_GT(travel("0.5"), 1.0);         // 0.5 x 19.62 = 9.8 < 30: it slides
}

// World::sane() against its definition: every body's position within
// kWorldReach on each axis (NaN is not) and its angular velocity finite,
// over worlds thrown about by forces and torques on one body at a time,
// each stepped until it is not sane (an infinite or NaN push would stop
// ODE itself).
TEST(SimReplay, SaneIsEveryBodyNearAndFinite) {
	auto p = load_shipped("biped-feet", shipped_config("biped-feet"));
	sim::World w(p->character(), p->world_settings());
	auto definition = [&w] {
		for (size_t b = 0; b < w.body_count(); b++) {
			const double *x = w.position(int(b)), *v = w.angular_velocity(int(b));
			for (int k = 0; k < 3; k++)
				if (!(std::fabs(x[k]) < sim::kWorldReach)) return false;
			if (!std::isfinite(v[0] + v[1] + v[2])) return false;
		}
		return true;
	};
	const double sizes[] = {1e3, 1e7, 1e11, -1e11, 1e40, 1e100};
	std::vector<double> torques(p->character().angles.size(), 0);
	int insane = 0, sane = 0;
	for (size_t b = 0; b < w.body_count(); b++)
		for (double size : sizes)
			for (int axis = 0; axis < 4; axis++) {
				w.reset();
				std::fill(torques.begin(), torques.end(), 0.0);
				double force[3] = {0, 0, 0};
				if (axis < 3) force[axis] = size;
				else torques[b % torques.size()] = size;
				for (int s = 0; s < 5; s++) {
					if (axis < 3) w.add_force(int(b), force);
					w.add_torques(torques.data());
					w.step();
					ASSERT_EQ(w.sane(), definition()) << "body " << b << " size " << size << " axis " << axis;
					if (!w.sane()) {
						insane++;
						break;
					}
					sane++;
				}
			}
	EXPECT_GT(sane, 50);
	EXPECT_GT(insane, 50);
}

// ---------------------------------------------------------------------------
// The medium: buoyancy and drag

namespace {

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

// ODE's "LCP internal error" messages (gp-character(5)): each one that ODE
// sends through its message handler is written to stderr and counted for the
// thread, which is what gp-sim --gait's lcp column reads; other messages are
// written but not counted.
TEST(SimReplay, LcpMessagesAreCountedAndWritten) {
	sim::init_ode_for_thread();
	long before = sim::ode_lcp_messages();
	testing::internal::CaptureStderr();
	dMessage(d_ERR_LCP, "LCP internal error, s <= 0 (s=%.4e)", -1.5e-9);
	dMessage(d_ERR_UASSERT + 100, "something else");
	std::string err = testing::internal::GetCapturedStderr();
	EXPECT_EQ(sim::ode_lcp_messages(), before + 1);
	EXPECT_NE(err.find(": ode: LCP internal error, s <= 0 (s=-1.5000e-09)\n"), std::string::npos) << err;
	EXPECT_NE(err.find(": ode: something else\n"), std::string::npos) << err;
}

// The rates World::rates reads two at a time, as planned for every angle
// and for random subsets (a lone last one in both lanes, ball joints' and
// ODE's among them), are World::angle_rate's, bit for bit, over a stepped
// world: the servos' control reads them so.
TEST(SimWorld, PlannedRatesAreTheOneByOneRates) {
	sim::init_ode_for_thread();
	gp::Rng rng(13, 0, "world", "rates");
	for (const char* name : {"biped-walk-staged", "humanoid-walk", "creature", "creature-ball"}) {
		auto p = load_shipped(name);
		const sim::CharacterSpec& spec = p->character();
		sim::World w(spec, p->world_settings());
		w.reset();
		const size_t n = spec.angles.size();
		std::vector<double> torques(n);
		long compared = 0;
		for (int step = 0; step < 200; step++) {
			for (double& t : torques) t = -30 + 60 * rng.uniform();
			w.add_torques(torques.data());
			w.step();
			if (!w.sane()) break;
			std::vector<int> angles;
			for (size_t k = 0; k < n; k++)
				if (step % 3 == 0 || rng.uniform() < 0.5) angles.push_back(int(k));
			sim::World::RatePlan plan;
			w.plan_rates(angles, plan);
			std::vector<double> out(angles.size() + 1, -99.0);
			w.rates(plan, out.data());
			EXPECT_EQ(out.back(), -99.0) << name;
			for (size_t k = 0; k < angles.size(); k++) {
				const double one = w.angle_rate(angles[k]);
				double a = out[k];
				EXPECT_EQ(std::memcmp(&a, &one, sizeof a), 0) << name << " step " << step << " angle " << angles[k] << ": " << a << ", one by one " << one;
				compared++;
			}
		}
		EXPECT_GT(compared, 50 * long(n)) << name;
	}
}
