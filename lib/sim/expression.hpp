// The expression language of character files, compiled to flat postfix
// programs over the simulation state that run once per step with no
// allocation.  A fitness (fitness.hpp) and a blend's stability measure
// (character.hpp) are written in it:
//
// body signals ((y pelvis), (dot pelvis z z), (distance a b), (tilt pelvis),
// (balance x), (touches pelvis)), reductions over a test ((max-of e), (min-of e), (mean-of e),
// (gait-steps foot.l foot.r)),
// `steps`, `phi`, (config KEY), arithmetic, (map v pmax pmin outmax outmin),
// comparisons and (let NAME EXPR) names.  See gp-character(5).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "gp/sexpr.hpp"

namespace sim {

// Resolves (config KEY); false when the key is unknown.
using ConfigLookup = std::function<bool(const std::string& key, double& value)>;

// An instruction's operation.  Pos, Dot, Distance, Tilt, Touches, Steps,
// Reduced, Inactive, ClipError, ClipDistance and GaitSteps read the
// simulation; the rest are numbers and operators.
enum class Op : uint8_t {
	Num, Phi, Steps, Pos, Dot, Distance, Tilt, Touches, Reduced, Inactive, ClipError, ClipDistance, GaitSteps,
	Add, Sub, Mul, Div, Neg, Min, Max, Abs, Map, If, Less, Greater, And, Or, Not,
};

struct ExprInstr {
	Op code;
	uint8_t axis = 0, axis2 = 0;  // Pos: world axis; Dot: local axis, world axis
	int body = 0, body2 = 0;      // bodies, the slot of a Reduced/Inactive/GaitSteps value, a ClipError's track (-1 all)
	double value = 0;             // Num
};

// A compiled expression.
struct Expr {
	std::vector<ExprInstr> code;  // postfix
	int depth = 0;                // stack slots it needs
};

struct Reduction {
	enum Kind { Max, Min, Mean } kind;
	Expr arg;
};

// (gait-steps A B): the steps feet A and B take in turn (steps.hpp).
struct StepCount {
	int feet[2];
};

struct InactiveCheck {
	int body;
	double distance;
	long steps;
};

// What the expressions of one form share beyond their code: the reductions
// and inactivity checks they read (Reduced and Inactive slots index these),
// and the deepest stack any of them needs.
struct ExprTables {
	std::vector<Reduction> reductions;
	std::vector<InactiveCheck> inactive;
	std::vector<StepCount> step_counts;
	int depth = 1;
};

// The bodies the balance signal reads: the main body's offset from the mean
// of the feet.  No feet: (balance ...) is not available.
struct BalanceBodies {
	int main = 0;
	std::vector<int> feet;
};

// What a character's (mocap ...) offers the expressions: (clip-error
// [ANGLE]) over the tracked angles, in track order, and (clip-distance)
// when a body follows the clip's root.
struct ClipNames {
	std::vector<std::string> angles;
	bool root = false;
};

// Where an expression is used decides what it may read.
enum class ExprContext {
	Step,      // each step: body signals, steps, (inactive ...)
	Test,      // end of a test: reductions, and body signals of the final state
	Constant,  // numbers, phi and config only
};

// Compiles the expressions of one form, collecting their reductions and
// inactivity checks into `tables`.
struct ExprCompiler {
	const std::string& source;
	const std::vector<std::string>& bodies;
	const ConfigLookup& config;
	std::map<std::string, const gp::Sexp*> lets;  // (let NAME EXPR), expanded where used
	std::vector<std::string> expanding;           // lets being compiled, to catch cycles
	ExprTables& tables;
	const BalanceBodies& balance;
	const ClipNames* clip = nullptr;  // null: the character follows no clip

	Expr compile(const gp::Sexp& s, ExprContext ctx);
	int body_of(const gp::Sexp& s) const;

private:
	gp::InputError error(const gp::Sexp& s, const std::string& msg) const;
	void push(Expr& p, int& depth, ExprInstr in, int pops);
	uint8_t axis_of(const gp::Sexp& s) const;
	void arity(const gp::Sexp& s, size_t lo, size_t hi) const;
	void need_signals(const gp::Sexp& s, ExprContext ctx) const;
	void emit(const gp::Sexp& s, ExprContext ctx, Expr& p, int& depth);
	void emit_atom(const gp::Sexp& s, ExprContext ctx, Expr& p, int& depth);
	void emit_fold(const gp::Sexp& s, ExprContext ctx, Expr& p, int& depth, Op code);
	void emit_args(const gp::Sexp& s, ExprContext ctx, Expr& p, int& depth);
	void emit_balance(const gp::Sexp& s, ExprContext ctx, Expr& p, int& depth);
	void emit_inactive(const gp::Sexp& s, ExprContext ctx, Expr& p, int& depth);
	void emit_reduction(const gp::Sexp& s, ExprContext ctx, Expr& p, int& depth);
	void emit_gait_steps(const gp::Sexp& s, ExprContext ctx, Expr& p, int& depth);
	void emit_clip(const gp::Sexp& s, ExprContext ctx, Expr& p, int& depth);
};

// Compiles one expression of the state at a step (body signals, steps,
// numbers, config), outside a fitness: a blend's stability measure.
Expr compile_signal(const gp::Sexp& expr, const std::string& source, const std::vector<std::string>& bodies,
                    const ConfigLookup& config, const BalanceBodies& balance, const ClipNames* clip = nullptr);

// The index of the body a name atom names, or InputError at the atom.
int body_index(const gp::Sexp& s, const std::string& source, const std::vector<std::string>& bodies);

// Runs an expression compiled in the Constant context (it reads phi only).
double run_constant(const Expr& p, double phi);

// Map(value, pmax, pmin, outmax, outmin) of thesis 6.2.1: the value clamped
// to its range, then mapped linearly onto the output range.
inline double map_range(double v, double pmax, double pmin, double outmax, double outmin) {
	if (pmax == pmin) return v >= pmax ? outmax : outmin;
	double lo = std::min(pmin, pmax), hi = std::max(pmin, pmax);
	v = std::min(std::max(v, lo), hi);
	return outmin + (v - pmin) / (pmax - pmin) * (outmax - outmin);
}

// The operators both evaluators share; false for a code that reads the
// simulation (each evaluator handles those itself).
inline bool apply_operator(Op code, double* s, int& top) {
	switch (code) {
	case Op::Add: top--, s[top - 1] += s[top]; break;
	case Op::Sub: top--, s[top - 1] -= s[top]; break;
	case Op::Mul: top--, s[top - 1] *= s[top]; break;
	case Op::Div: top--, s[top - 1] /= s[top]; break;
	case Op::Neg: s[top - 1] = -s[top - 1]; break;
	case Op::Min: top--, s[top - 1] = std::min(s[top - 1], s[top]); break;
	case Op::Max: top--, s[top - 1] = std::max(s[top - 1], s[top]); break;
	case Op::Abs: s[top - 1] = std::fabs(s[top - 1]); break;
	case Op::Map: top -= 4, s[top - 1] = map_range(s[top - 1], s[top], s[top + 1], s[top + 2], s[top + 3]); break;
	case Op::If: top -= 2, s[top - 1] = s[top - 1] != 0 ? s[top] : s[top + 1]; break;
	case Op::Less: top--, s[top - 1] = s[top - 1] < s[top]; break;
	case Op::Greater: top--, s[top - 1] = s[top - 1] > s[top]; break;
	case Op::And: top--, s[top - 1] = s[top - 1] != 0 && s[top] != 0; break;
	case Op::Or: top--, s[top - 1] = s[top - 1] != 0 || s[top] != 0; break;
	case Op::Not: s[top - 1] = s[top - 1] == 0; break;
	default: return false;
	}
	return true;
}

}  // namespace sim
