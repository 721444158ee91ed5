// Fitness as data: a small expression language read from the `(fitness ...)`
// part of a character file, compiled to flat postfix programs that run once
// per simulation step with no allocation.
//
//   fitness = goal - phi * (sum of penalties), averaged over the tests.
//
// Expressions read body signals ((y pelvis), (dot pelvis z z), (distance a b),
// (tilt pelvis), (balance x)),
// reductions over a test ((max-of e), (min-of e), (mean-of e)), `steps`,
// `phi`, (config KEY) and arithmetic, (map v pmax pmin outmax outmin) and
// comparisons.  See gp-character(5) for the full language.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gp/rng.hpp"
#include "gp/sexpr.hpp"

namespace sim {

// Resolves (config KEY); false when the key is unknown.
using ConfigLookup = std::function<bool(const std::string& key, double& value)>;

enum class Code : uint8_t {
	Num, Phi, Steps, Pos, Dot, Distance, Tilt, Reduced, Inactive,
	Add, Sub, Mul, Div, Neg, Min, Max, Abs, Map, If, Less, Greater, And, Or, Not,
};

struct Instr {
	Code code;
	uint8_t axis = 0, axis2 = 0;  // Pos: world axis; Dot: local axis, world axis
	int body = 0, body2 = 0;      // bodies, or the slot of a Reduced/Inactive value
	double value = 0;             // Num
};

struct Program {
	std::vector<Instr> code;  // postfix
	int depth = 0;            // stack slots it needs
};

struct Reduction {
	enum Kind { Max, Min, Mean } kind;
	Program arg;
};

struct InactiveCheck {
	int body;
	double distance;
	long steps;
};

struct Check {
	Program cond;
	bool fail;  // a hard constraint; otherwise the test just stops
};

// A number in a test, fixed or drawn uniformly from [lo, hi).
struct Draw {
	double lo = 0, hi = 0;
	bool random = false;
	double take(gp::Rng& rng) const { return random ? lo + (hi - lo) * rng.uniform() : lo; }
};

// The bodies the balance signal reads: the main body's offset from the mean
// of the feet.  No feet: (balance ...) is not available.
struct BalanceBodies {
	int main = 0;
	std::vector<int> feet;
};

struct PushSpec {
	int body = 0;
	Draw at, force, duration, every;
	Draw dir[3];
	bool by_heading = false;  // direction from `heading` (degrees about y, 0 = +z, 90 = +x)
	Draw heading;
};

// A resolved push of one test: a force on a body for steps [at, at + duration),
// again every `every` steps when every > 0.
struct Push {
	int body;
	long at, duration, every;
	double force[3];
	bool active(long step) const {
		if (step < at) return false;
		return every > 0 ? (step - at) % every < duration : step < at + duration;
	}
};

// How a test starts away from the character's rest pose: the whole character
// tilted by `angle` degrees toward `heading` (about the ground point below its
// main body, lifted clear of the ground), and bodies set moving.
struct StartSpec {
	bool tilted = false;
	Draw heading, angle;
	struct Velocity {
		int body;
		Draw v[3];
	};
	std::vector<Velocity> velocities;
};

// A resolved start of one test.
struct Start {
	double tilt_heading = 0, tilt_angle = 0;  // degrees
	struct Velocity {
		int body;
		double v[3];
	};
	std::vector<Velocity> velocities;
	bool perturbed() const { return tilt_angle != 0 || !velocities.empty(); }
};

struct TestSpec {
	std::string name;
	std::vector<PushSpec> pushes;
	StartSpec start;
	// Draws this test's pushes; the same rng state gives the same pushes.
	std::vector<Push> draw(gp::Rng& rng) const;
	// Draws its start (after the pushes, from the same rng).
	Start draw_start(gp::Rng& rng) const;
};

struct FitnessSpec {
	std::vector<std::string> term_names;  // goal first, then penalties
	std::vector<Program> terms;
	std::vector<Reduction> reductions;
	std::vector<InactiveCheck> inactive;
	std::vector<Check> checks;
	bool has_failure = false;
	Program failure;
	std::vector<TestSpec> tests;  // never empty
	long max_steps = 1000;
	int depth = 1;  // the deepest program

	// The fitness a failed individual gets at this phase factor: the
	// declared (failure ...), else one below the lowest passing fitness.
	double failure_score(double phi) const;
	// The lowest fitness an individual that passes can get (may be -inf).
	double lowest_passing(double phi) const;
};

// Reads `(fitness ...)`.  `bodies` are the character's body names, in index order.
FitnessSpec parse_fitness(const gp::Sexp& form, const std::string& source, const std::vector<std::string>& bodies,
                          const ConfigLookup& config, long max_steps, const BalanceBodies& balance = {});

// Compiles one expression of the state at a step (body signals, steps,
// numbers, config), outside a fitness: a blend's stability measure.
Program compile_signal(const gp::Sexp& expr, const std::string& source, const std::vector<std::string>& bodies,
                       const ConfigLookup& config, const BalanceBodies& balance);

// A fitness with no terms but the distance walked along z, for characters
// that declare none.
FitnessSpec default_fitness(int main_body, long max_steps);

enum class Verdict { Go, Exit, Fail };

// Runs the per-step part of a fitness during one test.  The body pointers
// stay valid for the life of the world (ODE keeps them in place).
class FitnessTracker {
public:
	FitnessTracker(const FitnessSpec& spec, std::vector<const double*> positions, std::vector<const double*> rotations);
	// Starts a test: clears the reductions and samples the starting state.
	void start(double phi);
	// Samples the state after a step; `steps` is how many steps are done.
	Verdict after_step(long steps);
	// The terms (goal first) from the state at the end of the test.
	void finish(long steps, double* terms);
	// The value of a signal program (compile_signal) in the current state.
	double signal(const Program& p);

private:
	double run(const Program& p);
	void sample();

	const FitnessSpec& spec_;
	std::vector<const double*> pos_, rot_;
	std::vector<double> reduced_, stack_;
	std::vector<double> anchor_;   // 3 per inactive check
	std::vector<long> since_;      // step the body last moved
	std::vector<double> inactive_; // 1 when inactive
	double phi_ = 0;
	long steps_ = 0, samples_ = 0;
};

// Map(value, pmax, pmin, outmax, outmin) of thesis 6.2.1: the value clamped
// to its range, then mapped linearly onto the output range.
double map_range(double v, double pmax, double pmin, double outmax, double outmin);

}  // namespace sim
