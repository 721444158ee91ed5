// A recorded motion: the shapes of a character and the pose of every body
// at every step.  Written by `gp-sim --trace`, read by ghost-render.
//
// Text form, one S-expression per line:
//   (trace (id g3.i17) (character biped) (fitness 4.31) (dt 0.01) (main pelvis)
//          (bodies (pelvis box 2 1 1) (thigh.l box 0.5 2 0.5) (ball sphere 0.8)))
//   (frame 0 (test 0) (driver 0) (pelvis 0 6.5 0 1 0 0 0) (thigh.l ...) ...)
// A frame's body entries follow the header's order: position x y z, then the
// orientation quaternion w x y z.  (driver K) names the controller set that
// drove that step (0 unless the individual is a blend); (blend W) is the
// weight of the second set.  (main BODY) names the body whose travel is the
// character's (optional; the first body when absent).  (water Y) says the
// character moves in a medium whose surface is at height Y (or `infinite`,
// all water); absent on land.
// Optional, for a motion gp-sim replayed: (generation N) in the header, the
// generation the individual was scored in; (phi F) the phase factor of the
// fitness; (terms GOAL PENALTY ...) the names of the fitness terms, and then
// in every frame (terms V ...) their values as they stand after that step
// (what the test would score if it ended there); (sets A B) a blend's two
// controller sets, the ones (driver 0) and (driver 1) name.
#pragma once
#include <string>
#include <vector>

namespace sim {

struct Shape {
	std::string body;
	enum Kind { Box, Sphere } kind = Box;
	double size[3] = {1, 1, 1};  // box sides, or radius in size[0]
};

struct Pose {
	double pos[3] = {0, 0, 0};
	double quat[4] = {1, 0, 0, 0};  // w x y z, as ODE
};

struct TraceFrame {
	int test = 0;
	long step = 0;
	int driver = 0;
	double blend = 0;
	std::vector<double> terms;  // one per Trace::term_names, or none
	std::vector<Pose> poses;    // one per shape, in header order
};

struct Trace {
	std::string id, character;
	std::string main;  // the main body's name; may be empty
	double fitness = 0;
	double dt = 0.01;
	bool water = false;    // in a medium (gp-character(5), medium)
	double surface = 0;    // its surface height; +inf when it fills the world
	int generation = 0;                   // 0: not known
	double phi = 0;                       // 0: not known
	std::vector<std::string> term_names;  // goal first, then penalties
	std::vector<std::string> sets;        // a blend's two controller sets, or none
	std::vector<Shape> shapes;
	std::vector<TraceFrame> frames;

	// Index of the main body among the shapes: 0 when unnamed or unknown.
	size_t main_index() const;
};

void write_trace(std::string& out, const Trace& t);
// Throws gp::InputError on a malformed trace.
Trace read_trace(const std::string& text, const std::string& source);

}  // namespace sim

#include "gp/problem.hpp"

namespace sim {

// A problem that can record the motion it scores (physics characters).
// ghost-render and `gp-sim --trace` reach it by dynamic_cast from gp::Problem.
class TracingProblem {
public:
	virtual ~TracingProblem() = default;
	// Scores exactly as an Evaluator would, recording every step of every
	// test into *trace (when not null).
	virtual gp::Score trace(const gp::Individual& ind, const gp::EvalContext& ctx, Trace* trace) const = 0;
};

}  // namespace sim
