#include "sim/gait.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "gp/sexpr.hpp"
#include "sim/steps.hpp"

namespace sim {

std::vector<GaitFacts> measure_gait_tests(const CharacterProblem& problem, const gp::Individual& ind,
                                          const gp::EvalContext& ctx, const GaitRules& rules) {
	const CharacterSpec& c = problem.character();
	if (c.feet.size() != 2) throw std::runtime_error("character '" + c.name + "' needs (feet A B) to measure a gait");
	const int foot[2] = {c.feet[0], c.feet[1]};
	for (int f : foot)
		if (std::find(c.contact_bodies.begin(), c.contact_bodies.end(), f) == c.contact_bodies.end())
			throw std::runtime_error("character '" + c.name + "': foot " + c.bodies[size_t(f)].name +
			                         " is not in (contact ...), so its steps cannot be seen");
	const BodySpec& main = c.bodies[size_t(c.main_body)];
	const double rear0 = std::min(c.bodies[size_t(foot[0])].pos[2], c.bodies[size_t(foot[1])].pos[2]);
	const double x0 = main.pos[0];
	// What one test's replay has shown so far.
	struct Watch {
		GaitFacts g;
		StepCounter feet;
		double rear = 0, x = 0;
		long lcp = 0;
	};
	const std::vector<TestSpec>& specs = c.fitness.tests;
	std::vector<Watch> tests(specs.size());
	for (size_t k = 0; k < tests.size(); k++) {
		GaitFacts& g = tests[k].g;
		g.test = specs[k].name;
		g.max_steps = problem.max_steps();
		g.height = rules.min_height >= 0 ? rules.min_height : 0.75 * main.pos[1];
		g.min_height = g.min_up = std::numeric_limits<double>::infinity();
		tests[k].rear = rear0, tests[k].x = x0;
	}
	// ODE's messages of a step come before its observer call: counted for that step's test.
	long seen = ode_lcp_messages();
	StepRule step_rule;
	step_rule.min_stride = rules.min_stride, step_rule.min_flight = rules.min_flight;

	StepObserver watch = [&](const StepView& v) {
		if (v.test < 0 || size_t(v.test) >= tests.size()) return;
		Watch& t = tests[size_t(v.test)];
		long now = ode_lcp_messages();
		t.lcp += now - seen, seen = now;
		GaitFacts& g = t.g;
		const World& world = v.world;
		g.steps = v.step + 1;
		const double* p = world.position(c.main_body);
		const double* r = world.rotation(c.main_body);
		g.min_height = std::min(g.min_height, p[1]);
		g.min_up = std::min(g.min_up, r[5]);  // row 1, column 1: local y along world y
		t.x = p[0];
		const bool touching[2] = {world.touching(foot[0]), world.touching(foot[1])};
		const double z[2] = {world.position(foot[0])[2], world.position(foot[1])[2]};
		t.feet.observe(touching, z, step_rule);
		t.rear = std::min(world.position(foot[0])[2], world.position(foot[1])[2]);
	};

	CharacterEvaluator e(problem);
	gp::Score s = e.run(ind, ctx, nullptr, &watch);
	std::vector<GaitFacts> out;
	for (Watch& t : tests) {
		GaitFacts& g = t.g;
		g.fitness = s.fitness;
		g.lcp = t.lcp;
		g.foot_steps[0] = t.feet.steps(0), g.foot_steps[1] = t.feet.steps(1);
		g.rear = t.rear - rear0;
		g.drift = t.x - x0;
		if (g.steps == 0) g.min_height = main.pos[1], g.min_up = 1;
		g.upright = g.steps == g.max_steps && g.min_height >= g.height && g.min_up >= rules.min_up;
		out.push_back(g);
	}
	return out;
}

GaitFacts measure_gait(const CharacterProblem& problem, const gp::Individual& ind, const gp::EvalContext& ctx,
                       const GaitRules& rules) {
	return measure_gait_tests(problem, ind, ctx, rules).at(0);
}

std::string gait_header() {
	return "id fitness steps upright min_height min_up rear drift steps_1 steps_2 lcp walks";
}

std::string gait_tests_header() {
	std::string h = gait_header();
	return h.insert(h.find(' '), " test");
}

std::string gait_line(const std::string& id, const GaitFacts& g, bool with_test) {
	auto num = [](double v) {
		char b[32];
		std::snprintf(b, sizeof b, "%.3f", std::fabs(v) < 5e-4 ? 0.0 : v);
		return std::string(b);
	};
	std::string out = id;
	if (with_test) out += ' ' + g.test;
	out += ' ' + gp::format_number(g.fitness);
	out += ' ' + std::to_string(g.steps);
	out += g.upright ? " yes" : " no";
	out += ' ' + num(g.min_height) + ' ' + num(g.min_up) + ' ' + num(g.rear) + ' ' + num(g.drift);
	out += ' ' + std::to_string(g.foot_steps[0]) + ' ' + std::to_string(g.foot_steps[1]);
	out += ' ' + std::to_string(g.lcp);
	out += g.walks() ? " yes" : " no";
	return out;
}

}  // namespace sim
