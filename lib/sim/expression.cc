// The expression compiler: s-expressions to postfix programs, with the
// checks that keep each kind of expression to what it may read.
#include "sim/expression.hpp"

namespace sim {

using gp::InputError;
using gp::Sexp;

InputError ExprCompiler::error(const Sexp& s, const std::string& msg) const { return InputError(source, s.line, s.col, msg); }

Expr ExprCompiler::compile(const Sexp& s, ExprContext ctx) {
	Expr p;
	int depth = 0;
	emit(s, ctx, p, depth);
	tables.depth = std::max(tables.depth, p.depth);
	return p;
}

void ExprCompiler::push(Expr& p, int& depth, ExprInstr in, int pops) {
	depth = depth - pops + 1;
	p.depth = std::max(p.depth, depth);
	p.code.push_back(in);
}

int body_index(const Sexp& s, const std::string& source, const std::vector<std::string>& bodies) {
	if (!s.is_atom()) throw InputError(source, s.line, s.col, "expected a body name");
	for (size_t i = 0; i < bodies.size(); i++)
		if (bodies[i] == s.atom) return int(i);
	throw InputError(source, s.line, s.col, "unknown body '" + s.atom + "'");
}

int ExprCompiler::body_of(const Sexp& s) const { return body_index(s, source, bodies); }

uint8_t ExprCompiler::axis_of(const Sexp& s) const {
	if (s.is_atom() && s.atom.size() == 1 && s.atom[0] >= 'x' && s.atom[0] <= 'z') return uint8_t(s.atom[0] - 'x');
	throw error(s, "expected an axis: x, y or z");
}

void ExprCompiler::arity(const Sexp& s, size_t lo, size_t hi) const {
	size_t n = s.items.size() - 1;
	if (n < lo || n > hi) {
		std::string want = lo == hi ? std::to_string(lo) : hi > 100 ? "at least " + std::to_string(lo)
		                                                            : std::to_string(lo) + " to " + std::to_string(hi);
		throw error(s, "(" + s.head() + " ...) takes " + want + " argument" + (want == "1" ? "" : "s") + ", got " +
		                   std::to_string(n));
	}
}

void ExprCompiler::emit_atom(const Sexp& s, ExprContext ctx, Expr& p, int& depth) {
	double v;
	if (gp::parse_number(s.atom, v)) return push(p, depth, {Op::Num, 0, 0, 0, 0, v}, 0);
	if (s.atom == "phi") return push(p, depth, {Op::Phi}, 0);
	if (s.atom == "steps") {
		if (ctx == ExprContext::Constant) throw error(s, "'steps' cannot be used here: only numbers, phi and (config ...)");
		return push(p, depth, {Op::Steps}, 0);
	}
	auto let = lets.find(s.atom);
	if (let != lets.end()) {
		if (std::find(expanding.begin(), expanding.end(), s.atom) != expanding.end())
			throw error(s, "'" + s.atom + "' is defined in terms of itself");
		expanding.push_back(s.atom);
		emit(*let->second, ctx, p, depth);
		expanding.pop_back();
		return;
	}
	throw error(s, "unknown name '" + s.atom + "' in fitness expression");
}

void ExprCompiler::need_signals(const Sexp& s, ExprContext ctx) const {
	if (ctx == ExprContext::Constant)
		throw error(s, "(" + s.head() + " ...) cannot be used here: only numbers, phi and (config ...)");
}

// Emits the arguments, then `code` folding them pairwise (n-ary + * min max and or).
void ExprCompiler::emit_fold(const Sexp& s, ExprContext ctx, Expr& p, int& depth, Op code) {
	for (size_t i = 1; i < s.items.size(); i++) {
		emit(s.items[i], ctx, p, depth);
		if (i > 1) push(p, depth, {code}, 2);
	}
}

void ExprCompiler::emit_args(const Sexp& s, ExprContext ctx, Expr& p, int& depth) {
	for (size_t i = 1; i < s.items.size(); i++) emit(s.items[i], ctx, p, depth);
}

void ExprCompiler::emit(const Sexp& s, ExprContext ctx, Expr& p, int& depth) {
	if (s.is_atom()) return emit_atom(s, ctx, p, depth);
	if (s.items.empty() || !s.items[0].is_atom()) throw error(s, "expected an operator at the head of the list");
	const std::string& h = s.head();
	size_t n = s.items.size() - 1;
	if (h == "+" || h == "*" || h == "and" || h == "or") {
		arity(s, 1, 1000);
		Op c = h == "+" ? Op::Add : h == "*" ? Op::Mul : h == "and" ? Op::And : Op::Or;
		return emit_fold(s, ctx, p, depth, c);
	}
	if (h == "min" || h == "max") {
		if (n == 1) throw error(s, "(" + h + " ...) takes at least 2 arguments; for the " + h + "imum over a test use (" + h + "-of ...)");
		arity(s, 2, 1000);
		return emit_fold(s, ctx, p, depth, h == "min" ? Op::Min : Op::Max);
	}
	if (h == "-") {
		arity(s, 1, 2);
		emit_args(s, ctx, p, depth);
		return n == 1 ? push(p, depth, {Op::Neg}, 1) : push(p, depth, {Op::Sub}, 2);
	}
	if (h == "/" || h == "<" || h == ">") {
		arity(s, 2, 2);
		emit_args(s, ctx, p, depth);
		return push(p, depth, {h == "/" ? Op::Div : h == "<" ? Op::Less : Op::Greater}, 2);
	}
	if (h == "abs" || h == "not") {
		arity(s, 1, 1);
		emit_args(s, ctx, p, depth);
		return push(p, depth, {h == "abs" ? Op::Abs : Op::Not}, 1);
	}
	if (h == "map") {
		arity(s, 5, 5);
		emit_args(s, ctx, p, depth);
		return push(p, depth, {Op::Map}, 5);
	}
	if (h == "if") {
		arity(s, 3, 3);
		emit_args(s, ctx, p, depth);
		return push(p, depth, {Op::If}, 3);
	}
	if (h == "config") {
		arity(s, 1, 1);
		double v;
		if (!s.items[1].is_atom() || !config(s.items[1].atom, v))
			throw error(s.items[1], "unknown config key in (config ...)");
		return push(p, depth, {Op::Num, 0, 0, 0, 0, v}, 0);
	}
	if (h == "x" || h == "y" || h == "z") {
		need_signals(s, ctx);
		arity(s, 1, 1);
		return push(p, depth, {Op::Pos, uint8_t(h[0] - 'x'), 0, body_of(s.items[1])}, 0);
	}
	if (h == "dot") {
		need_signals(s, ctx);
		arity(s, 3, 3);
		return push(p, depth, {Op::Dot, axis_of(s.items[2]), axis_of(s.items[3]), body_of(s.items[1])}, 0);
	}
	if (h == "distance") {
		need_signals(s, ctx);
		arity(s, 2, 2);
		return push(p, depth, {Op::Distance, 0, 0, body_of(s.items[1]), body_of(s.items[2])}, 0);
	}
	if (h == "tilt") {
		need_signals(s, ctx);
		arity(s, 1, 1);
		return push(p, depth, {Op::Tilt, 0, 0, body_of(s.items[1])}, 0);
	}
	if (h == "touches") {
		need_signals(s, ctx);
		arity(s, 1, 1);
		return push(p, depth, {Op::Touches, 0, 0, body_of(s.items[1])}, 0);
	}
	if (h == "balance") return emit_balance(s, ctx, p, depth);
	if (h == "inactive") return emit_inactive(s, ctx, p, depth);
	if (h == "max-of" || h == "min-of" || h == "mean-of") return emit_reduction(s, ctx, p, depth);
	if (h == "gait-steps") return emit_gait_steps(s, ctx, p, depth);
	if (h == "clip-error" || h == "clip-distance") return emit_clip(s, ctx, p, depth);
	throw error(s.items[0], "unknown operator '" + h + "' in fitness expression");
}

// (balance x|z): the main body's offset from the mean of the feet, as
// the balance sensor reads it, written out in plain arithmetic.
void ExprCompiler::emit_balance(const Sexp& s, ExprContext ctx, Expr& p, int& depth) {
	need_signals(s, ctx);
	arity(s, 1, 1);
	uint8_t axis = axis_of(s.items[1]);
	if (axis == 1) throw error(s.items[1], "(balance ...) reads x or z");
	if (balance.feet.empty()) throw error(s, "(balance ...) needs the character's (feet BODY ...)");
	push(p, depth, {Op::Pos, axis, 0, balance.main}, 0);
	for (size_t i = 0; i < balance.feet.size(); i++) {
		push(p, depth, {Op::Pos, axis, 0, balance.feet[i]}, 0);
		if (i > 0) push(p, depth, {Op::Add}, 2);
	}
	push(p, depth, {Op::Num, 0, 0, 0, 0, double(balance.feet.size())}, 0);
	push(p, depth, {Op::Div}, 2);
	push(p, depth, {Op::Sub}, 2);
}

void ExprCompiler::emit_inactive(const Sexp& s, ExprContext ctx, Expr& p, int& depth) {
	if (ctx != ExprContext::Step) throw error(s, "(inactive ...) is a per-step check: use it in (exit ...) or (fail ...)");
	arity(s, 3, 3);
	InactiveCheck c;
	c.body = body_of(s.items[1]);
	double steps;
	if (!s.items[2].is_atom() || !gp::parse_number(s.items[2].atom, c.distance) || !(c.distance >= 0))
		throw error(s.items[2], "expected a distance >= 0");
	if (!s.items[3].is_atom() || !gp::parse_number(s.items[3].atom, steps) || !(steps >= 1))
		throw error(s.items[3], "expected a number of steps >= 1");
	c.steps = long(steps);
	tables.inactive.push_back(c);
	push(p, depth, {Op::Inactive, 0, 0, int(tables.inactive.size() - 1)}, 0);
}

void ExprCompiler::emit_reduction(const Sexp& s, ExprContext ctx, Expr& p, int& depth) {
	if (ctx != ExprContext::Test)
		throw error(s, "(" + s.head() + " ...) sums up a whole test: use it in (goal ...) or (penalty ...)");
	arity(s, 1, 1);
	Reduction r;
	r.kind = s.head() == "max-of" ? Reduction::Max : s.head() == "min-of" ? Reduction::Min : Reduction::Mean;
	r.arg = compile(s.items[1], ExprContext::Step);
	tables.reductions.push_back(std::move(r));
	push(p, depth, {Op::Reduced, 0, 0, int(tables.reductions.size() - 1)}, 0);
}

// (gait-steps A B): how many steps feet A and B took in turn during the
// test, counted as the census counts them (steps.hpp).
void ExprCompiler::emit_gait_steps(const Sexp& s, ExprContext ctx, Expr& p, int& depth) {
	if (ctx != ExprContext::Test)
		throw error(s, "(gait-steps ...) sums up a whole test: use it in (goal ...) or (penalty ...)");
	arity(s, 2, 2);
	StepCount c{{body_of(s.items[1]), body_of(s.items[2])}};
	if (c.feet[0] == c.feet[1]) throw error(s.items[2], "(gait-steps A B) needs two different feet");
	tables.step_counts.push_back(c);
	push(p, depth, {Op::GaitSteps, 0, 0, int(tables.step_counts.size() - 1)}, 0);
}

// (clip-error [ANGLE]): how far, in degrees, the tracked joint angles (or
// the one named) are from the clip's at this step, the mean of their
// absolute differences; (clip-distance): how far the root body is from the
// clip root's place.
void ExprCompiler::emit_clip(const Sexp& s, ExprContext ctx, Expr& p, int& depth) {
	need_signals(s, ctx);
	if (!clip) throw error(s, "(" + s.head() + " ...) needs the character's (mocap ...)");
	if (s.head() == "clip-distance") {
		arity(s, 0, 0);
		if (!clip->root) throw error(s, "(clip-distance) needs (root BODY JOINT) in the character's (mocap ...)");
		return push(p, depth, {Op::ClipDistance}, 0);
	}
	arity(s, 0, 1);
	if (clip->angles.empty()) throw error(s, "(clip-error) needs (angle ...) maps in the character's (mocap ...)");
	int track = -1;
	if (s.items.size() == 2) {
		const Sexp& a = s.items[1];
		if (!a.is_atom()) throw error(a, "expected a joint angle");
		auto it = std::find(clip->angles.begin(), clip->angles.end(), a.atom);
		if (it == clip->angles.end()) throw error(a, "joint angle '" + a.atom + "' follows no channel of the clip");
		track = int(it - clip->angles.begin());
	}
	push(p, depth, {Op::ClipError, 0, 0, track}, 0);
}

double run_constant(const Expr& p, double phi) {
	// A constant program reads nothing but phi.
	std::vector<double> stack(size_t(std::max(p.depth, 1)));
	double* s = stack.data();
	int top = 0;
	for (const ExprInstr& in : p.code) {
		switch (in.code) {
		case Op::Num: s[top++] = in.value; break;
		case Op::Phi: s[top++] = phi; break;
		default:
			if (!apply_operator(in.code, s, top)) s[top++] = 0;  // not reachable: rejected when compiled
			break;
		}
	}
	return s[0];
}

Expr compile_signal(const Sexp& expr, const std::string& source, const std::vector<std::string>& bodies,
                    const ConfigLookup& config, const BalanceBodies& balance, const ClipNames* clip) {
	ExprTables scratch;
	ExprCompiler c{source, bodies, config, {}, {}, scratch, balance, clip};
	Expr p = c.compile(expr, ExprContext::Step);
	if (!scratch.inactive.empty())
		throw InputError(source, expr.line, expr.col, "(inactive ...) belongs in a fitness's (exit ...) or (fail ...)");
	return p;
}

}  // namespace sim
