// A tree compiled for evaluation in a loop (every simulation step): its
// constant subtrees folded, its repeated ones computed once, each binary function fused with an operand that
// is a leaf, so a leaf costs no dispatch of its own, and Iflz compiled to
// jumps, so only the branch taken runs.  Running a Program
// gives exactly the value (and side effects) of evaluating its tree; run2
// runs it on two sets of inputs at once (a symmetric character's two
// sides), each lane's value exactly that of its own run.
#pragma once
#include <cstdint>
#include <vector>

#include "gp/libm.hpp"
#include "gp/tree.hpp"

namespace gp {

struct Instruction {
	uint8_t code;
	uint16_t index;       // input slot of a fused or pushed input
	uint32_t target = 0;  // where a jump goes (Iflz's branches)
	double value = 0;     // constant of a fused or pushed constant
};

struct Program {
	std::vector<Instruction> code;  // pure trees: run in order on a value stack
	Tree tree;                      // trees with side effects run as trees
	bool pure = true;
	size_t depth = 0;               // stack slots needed
	uint16_t locals = 0;            // local slots (defined nodes' arguments)
	bool lanes = false;             // run2 runs both lanes together (pure, no plug-in calls)
	// The same program as machine code (gp::Jit, lib/gp/jit.hpp), which run
	// and run2 call when set: owned by that Jit, valid until its next compile.
	double (*native)(const double* inputs) = nullptr;
	// Set by the program's user when run2 runs it (a paired tree of a
	// symmetric character): the Jit then makes two-lane code instead, both
	// lanes' values at once, which run2 calls (and run, with one input twice).
	// Its inputs are pairs: in[i] holds input i of lane 0, then of lane 1
	// (a symmetric character's user writes them so; run2 interleaves its two
	// arrays).
	bool paired = false;
	Pair (*native2)(const Pair* in) = nullptr;
};

// Compiles an expanded tree (one with no defined nodes, see NodeSet::expand):
// a pure one with its repeated subtrees computed once each (share_subtrees,
// lib/gp/share.hpp) unless share is false, which gives the same values.
Program compile(const Tree& t, bool share = true);
// The same into p, whose storage is reused: an evaluator compiles its
// controllers into the same Programs for every individual it scores, so
// that no allocation is made once they are big enough.
void compile(const Tree& t, Program& p, bool share = true);
// Expands the defined nodes of t, then compiles it.
Program compile(const Tree& t, const NodeSet& set);
double run(const Program& p, const double* inputs, double* actuators);
// out[0] = run(p, in0, actuators), out[1] = run(p, in1, actuators), with one
// dispatch per instruction for both while their Iflz conditions agree.
void run2(const Program& p, const double* in0, const double* in1, double* actuators, double out[2]);

}  // namespace gp
