// Gait facts: what a replay of one record shows about its walking, measured
// from the simulation itself rather than read from its fitness.  Used by
// `gp-sim --gait` and the census (bench/census).
#pragma once
#include <string>
#include <vector>

#include "gp/individual.hpp"
#include "gp/problem.hpp"
#include "sim/character_problem.hpp"

namespace sim {

// What counts as upright and as a step.
struct GaitRules {
	double min_height = -1;  // the main body's lowest allowed height; < 0: 3/4 of its starting height
	double min_up = 0.5;     // lowest (main local y . world y): 0.5 is 60 degrees from vertical
	double min_stride = 0.5; // a step lands at least this far forward (z) of where the foot lifted off
	int min_flight = 3;      // a step keeps the foot off the ground at least this many steps
};

struct GaitFacts {
	std::string test;               // the test replayed (its name in the fitness)
	double fitness = 0;             // the record's, over all its tests
	long steps = 0, max_steps = 0;  // steps simulated in the test, of max_steps
	double height = 0;              // threshold used: the main body's lowest allowed height
	double min_height = 0, min_up = 0;  // lowest main-body height and uprightness seen
	double rear = 0;                // forward (z) travel of the rear foot, end against start
	double drift = 0;               // sideways (x) offset of the main body at the end
	int foot_steps[2] = {0, 0};     // alternating steps of the first and second foot
	long lcp = 0;                   // ODE "LCP internal error" messages during the replay
	bool upright = false;           // all max_steps steps, never below height, never tipped past min_up

	// The census's walker: upright, rear foot >= distance forward, >= steps with each foot.
	bool walks(double distance = 10, int steps_each = 3) const {
		return upright && rear >= distance && foot_steps[0] >= steps_each && foot_steps[1] >= steps_each;
	}
};

// Replays the first test of `ind` as it is scored and measures it.  The
// character needs (feet A B); throws std::runtime_error otherwise.
GaitFacts measure_gait(const CharacterProblem& problem, const gp::Individual& ind, const gp::EvalContext& ctx,
                       const GaitRules& rules = GaitRules());

// Replays every test of `ind` as it is scored (one simulation, as gp-sim
// scores it) and measures each: one GaitFacts a test, in the fitness's
// order.  Tests after a failed one are not run; their facts say 0 steps.
std::vector<GaitFacts> measure_gait_tests(const CharacterProblem& problem, const gp::Individual& ind,
                                          const gp::EvalContext& ctx, const GaitRules& rules = GaitRules());

// The column names of gait_line, space-separated; gait_tests_header adds
// the column "test" after "id".
std::string gait_header();
std::string gait_tests_header();
// One whitespace-separated line (no newline): id, the test's name when
// with_test, then the facts.
std::string gait_line(const std::string& id, const GaitFacts& g, bool with_test = false);

}  // namespace sim
