// Fitness as data: the `(fitness ...)` form of a character file, its terms
// compiled to expressions (expression.hpp) over tests (scenario.hpp), and
// the tracker that runs them during a test.
//
//   fitness = goal - phi * (sum of penalties), averaged over the tests.
//
// See gp-character(5) for the full language.
#pragma once
#include <string>
#include <vector>

#include "gp/sexpr.hpp"
#include "sim/expression.hpp"
#include "sim/mocap.hpp"
#include "sim/scenario.hpp"
#include "sim/steps.hpp"

namespace sim {

struct Check {
	Expr cond;
	bool fail;  // a hard constraint; otherwise the test just stops
};

// The reductions and inactivity checks the terms and checks read, and the
// deepest stack, are the ExprTables part.
struct FitnessSpec : ExprTables {
	std::vector<std::string> term_names;  // goal first, then penalties
	std::vector<Expr> terms;
	std::vector<Check> checks;
	bool has_failure = false;
	Expr failure;
	std::vector<TestSpec> tests;  // never empty
	long max_steps = 1000;

	// The fitness a failed individual gets at this phase factor: the
	// declared (failure ...), else one below the lowest passing fitness.
	double failure_score(double phi) const;
	// The lowest fitness an individual that passes can get (may be -inf).
	double lowest_passing(double phi) const;
};

// Reads `(fitness ...)`.  `bodies` are the character's body names, in index order.
FitnessSpec parse_fitness(const gp::Sexp& form, const std::string& source, const std::vector<std::string>& bodies,
                          const ConfigLookup& config, long max_steps, const BalanceBodies& balance = {},
                          const ClipNames* clip = nullptr);

// A fitness with no terms but the distance walked along z, for characters
// that declare none.
FitnessSpec default_fitness(int main_body, long max_steps);

enum class Verdict { Go, Exit, Fail };

// Runs the per-step part of a fitness during one test.  The body pointers
// stay valid for the life of the world (ODE keeps them in place).
class FitnessTracker {
public:
	// `touching`, when given, holds one flag per body: it touched the ground
	// in the last step ((touches BODY) reads it; 0 without it).
	FitnessTracker(const FitnessSpec& spec, std::vector<const double*> positions, std::vector<const double*> rotations,
	               const char* touching = nullptr);
	// Starts a test: clears the reductions and samples the starting state.
	void start(double phi);
	// Samples the state after a step; `steps` is how many steps are done.
	Verdict after_step(long steps);
	// The terms (goal first) from the state at the end of the test.
	void finish(long steps, double* terms);
	// The value of a signal program (compile_signal) in the current state.
	double signal(const Expr& p);
	// Follows a clip: (clip-error) reads the joint angles (radians, one per
	// character angle, the tracked ones kept current by the caller) and
	// (clip-distance) the root body's position, against the clip's targets.
	void watch_clip(const MocapSpec* clip, const double* angles) { clip_ = clip, angles_ = angles; }
	// How many of the reductions and checks a step reads without running
	// their programs.
	size_t direct_reads() const;

private:
	// A program that reads one number of the state, perhaps its magnitude
	// ((y pelvis), (abs (x pelvis)), (dot pelvis z z)), or compares one
	// with a number or a sum of numbers and phi ((< (y pelvis) 3.5),
	// (< (dot pelvis z z) (+ -0.5 phi)), (> (abs (x pelvis)) 9)): where
	// the number is, so that a step reads it without running the program
	// (the same value).  at is null for any other program.
	struct Direct {
		const double* at = nullptr;
		bool abs = false;  // its magnitude
		Op op = Op::Num;  // Num: the number itself; Less or Greater than value
		double value = 0;
		// A compared number of phi: code [from, to) of the program, which
		// start() runs into value once a test.
		int from = 0, to = 0;
	};
	// A reduction or check as a step reads it: kind is the reduction's
	// (Reduction::Kind), or for a check 1 when it fails the test.
	struct Read {
		Direct d;
		const Expr* p;
		int kind;
	};
	Direct direct(const Expr& p) const;
	double read(const Read& r) {
		const Direct& d = r.d;
		if (!d.at) return run(*r.p);
		double v = d.abs ? std::fabs(*d.at) : *d.at;
		if (d.op == Op::Less) return v < d.value;
		if (d.op == Op::Greater) return v > d.value;
		return v;
	}
	void fold_phi(Read& r);
	double run(const Expr& p);
	double clip_error(int track) const;
	double clip_distance() const;
	void sample();

	const FitnessSpec& spec_;
	std::vector<const double*> pos_, rot_;
	const char* touching_;
	const MocapSpec* clip_ = nullptr;
	const double* angles_ = nullptr;
	std::vector<double> reduced_, stack_;
	std::vector<double> anchor_;   // 3 per inactive check
	std::vector<long> since_;      // step the body last moved
	std::vector<double> inactive_; // 1 when inactive
	std::vector<StepCounter> feet_; // one per (gait-steps A B)
	std::vector<Read> reductions_, checks_;  // one per reduction and check, in the spec's order
	// The reductions that are a number of the state or its magnitude,
	// by kind (Reduction::Kind), as after_step takes them: where the number
	// is, the mask that keeps its bits (all of them, or all but the sign)
	// and its place in reduced_; the other reductions' places.
	struct PlainRead {
		const double* at;
		double mask;
		size_t acc;
	};
	std::vector<PlainRead> plain_[3];
	std::vector<size_t> other_reductions_;
	double phi_ = 0;
	long steps_ = 0, samples_ = 0;
};

}  // namespace sim
