#include "sim/fitness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace sim {

using gp::InputError;
using gp::Sexp;

static const double kInf = std::numeric_limits<double>::infinity();
static const double kPi = 3.14159265358979323846;

double map_range(double v, double pmax, double pmin, double outmax, double outmin) {
	if (pmax == pmin) return v >= pmax ? outmax : outmin;
	double lo = std::min(pmin, pmax), hi = std::max(pmin, pmax);
	v = std::min(std::max(v, lo), hi);
	return outmin + (v - pmin) / (pmax - pmin) * (outmax - outmin);
}

// ---------------------------------------------------------------------------
// Compiling expressions

namespace {

// Where an expression is used decides what it may read.
enum class Context {
	Step,      // each step: body signals, steps, (inactive ...)
	Test,      // end of a test: reductions, and body signals of the final state
	Constant,  // numbers, phi and config only
};

struct Compiler {
	const std::string& source;
	const std::vector<std::string>& bodies;
	const ConfigLookup& config;
	std::map<std::string, const Sexp*> lets;
	std::vector<std::string> expanding;  // lets being compiled, to catch cycles
	FitnessSpec& spec;
	const BalanceBodies& balance;

	InputError error(const Sexp& s, const std::string& msg) const { return InputError(source, s.line, s.col, msg); }

	Program compile(const Sexp& s, Context ctx) {
		Program p;
		int depth = 0;
		emit(s, ctx, p, depth);
		spec.depth = std::max(spec.depth, p.depth);
		return p;
	}

	void push(Program& p, int& depth, Instr in, int pops) {
		depth = depth - pops + 1;
		p.depth = std::max(p.depth, depth);
		p.code.push_back(in);
	}

	int body_of(const Sexp& s) const {
		if (!s.is_atom()) throw error(s, "expected a body name");
		for (size_t i = 0; i < bodies.size(); i++)
			if (bodies[i] == s.atom) return int(i);
		throw error(s, "unknown body '" + s.atom + "'");
	}

	uint8_t axis_of(const Sexp& s) const {
		if (s.is_atom() && s.atom.size() == 1 && s.atom[0] >= 'x' && s.atom[0] <= 'z') return uint8_t(s.atom[0] - 'x');
		throw error(s, "expected an axis: x, y or z");
	}

	void arity(const Sexp& s, size_t lo, size_t hi) const {
		size_t n = s.items.size() - 1;
		if (n < lo || n > hi) {
			std::string want = lo == hi ? std::to_string(lo) : hi > 100 ? "at least " + std::to_string(lo)
			                                                            : std::to_string(lo) + " to " + std::to_string(hi);
			throw error(s, "(" + s.head() + " ...) takes " + want + " argument" + (want == "1" ? "" : "s") + ", got " +
			                   std::to_string(n));
		}
	}

	void emit_atom(const Sexp& s, Context ctx, Program& p, int& depth) {
		double v;
		if (gp::parse_number(s.atom, v)) return push(p, depth, {Code::Num, 0, 0, 0, 0, v}, 0);
		if (s.atom == "phi") return push(p, depth, {Code::Phi}, 0);
		if (s.atom == "steps") {
			if (ctx == Context::Constant) throw error(s, "'steps' cannot be used here: only numbers, phi and (config ...)");
			return push(p, depth, {Code::Steps}, 0);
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

	void need_signals(const Sexp& s, Context ctx) const {
		if (ctx == Context::Constant)
			throw error(s, "(" + s.head() + " ...) cannot be used here: only numbers, phi and (config ...)");
	}

	// Emits the arguments, then `code` folding them pairwise (n-ary + * min max and or).
	void emit_fold(const Sexp& s, Context ctx, Program& p, int& depth, Code code) {
		for (size_t i = 1; i < s.items.size(); i++) {
			emit(s.items[i], ctx, p, depth);
			if (i > 1) push(p, depth, {code}, 2);
		}
	}

	void emit_args(const Sexp& s, Context ctx, Program& p, int& depth) {
		for (size_t i = 1; i < s.items.size(); i++) emit(s.items[i], ctx, p, depth);
	}

	void emit(const Sexp& s, Context ctx, Program& p, int& depth) {
		if (s.is_atom()) return emit_atom(s, ctx, p, depth);
		if (s.items.empty() || !s.items[0].is_atom()) throw error(s, "expected an operator at the head of the list");
		const std::string& h = s.head();
		size_t n = s.items.size() - 1;
		if (h == "+" || h == "*" || h == "and" || h == "or") {
			arity(s, 1, 1000);
			Code c = h == "+" ? Code::Add : h == "*" ? Code::Mul : h == "and" ? Code::And : Code::Or;
			return emit_fold(s, ctx, p, depth, c);
		}
		if (h == "min" || h == "max") {
			if (n == 1) throw error(s, "(" + h + " ...) takes at least 2 arguments; for the " + h + "imum over a test use (" + h + "-of ...)");
			arity(s, 2, 1000);
			return emit_fold(s, ctx, p, depth, h == "min" ? Code::Min : Code::Max);
		}
		if (h == "-") {
			arity(s, 1, 2);
			emit_args(s, ctx, p, depth);
			return n == 1 ? push(p, depth, {Code::Neg}, 1) : push(p, depth, {Code::Sub}, 2);
		}
		if (h == "/" || h == "<" || h == ">") {
			arity(s, 2, 2);
			emit_args(s, ctx, p, depth);
			return push(p, depth, {h == "/" ? Code::Div : h == "<" ? Code::Less : Code::Greater}, 2);
		}
		if (h == "abs" || h == "not") {
			arity(s, 1, 1);
			emit_args(s, ctx, p, depth);
			return push(p, depth, {h == "abs" ? Code::Abs : Code::Not}, 1);
		}
		if (h == "map") {
			arity(s, 5, 5);
			emit_args(s, ctx, p, depth);
			return push(p, depth, {Code::Map}, 5);
		}
		if (h == "if") {
			arity(s, 3, 3);
			emit_args(s, ctx, p, depth);
			return push(p, depth, {Code::If}, 3);
		}
		if (h == "config") {
			arity(s, 1, 1);
			double v;
			if (!s.items[1].is_atom() || !config(s.items[1].atom, v))
				throw error(s.items[1], "unknown config key in (config ...)");
			return push(p, depth, {Code::Num, 0, 0, 0, 0, v}, 0);
		}
		if (h == "x" || h == "y" || h == "z") {
			need_signals(s, ctx);
			arity(s, 1, 1);
			return push(p, depth, {Code::Pos, uint8_t(h[0] - 'x'), 0, body_of(s.items[1])}, 0);
		}
		if (h == "dot") {
			need_signals(s, ctx);
			arity(s, 3, 3);
			return push(p, depth, {Code::Dot, axis_of(s.items[2]), axis_of(s.items[3]), body_of(s.items[1])}, 0);
		}
		if (h == "distance") {
			need_signals(s, ctx);
			arity(s, 2, 2);
			return push(p, depth, {Code::Distance, 0, 0, body_of(s.items[1]), body_of(s.items[2])}, 0);
		}
		if (h == "tilt") {
			need_signals(s, ctx);
			arity(s, 1, 1);
			return push(p, depth, {Code::Tilt, 0, 0, body_of(s.items[1])}, 0);
		}
		if (h == "balance") return emit_balance(s, ctx, p, depth);
		if (h == "inactive") return emit_inactive(s, ctx, p, depth);
		if (h == "max-of" || h == "min-of" || h == "mean-of") return emit_reduction(s, ctx, p, depth);
		throw error(s.items[0], "unknown operator '" + h + "' in fitness expression");
	}

	// (balance x|z): the main body's offset from the mean of the feet, as
	// the balance sensor reads it, written out in plain arithmetic.
	void emit_balance(const Sexp& s, Context ctx, Program& p, int& depth) {
		need_signals(s, ctx);
		arity(s, 1, 1);
		uint8_t axis = axis_of(s.items[1]);
		if (axis == 1) throw error(s.items[1], "(balance ...) reads x or z");
		if (balance.feet.empty()) throw error(s, "(balance ...) needs the character's (feet BODY ...)");
		push(p, depth, {Code::Pos, axis, 0, balance.main}, 0);
		for (size_t i = 0; i < balance.feet.size(); i++) {
			push(p, depth, {Code::Pos, axis, 0, balance.feet[i]}, 0);
			if (i > 0) push(p, depth, {Code::Add}, 2);
		}
		push(p, depth, {Code::Num, 0, 0, 0, 0, double(balance.feet.size())}, 0);
		push(p, depth, {Code::Div}, 2);
		push(p, depth, {Code::Sub}, 2);
	}

	void emit_inactive(const Sexp& s, Context ctx, Program& p, int& depth) {
		if (ctx != Context::Step) throw error(s, "(inactive ...) is a per-step check: use it in (exit ...) or (fail ...)");
		arity(s, 3, 3);
		InactiveCheck c;
		c.body = body_of(s.items[1]);
		double steps;
		if (!s.items[2].is_atom() || !gp::parse_number(s.items[2].atom, c.distance) || !(c.distance >= 0))
			throw error(s.items[2], "expected a distance >= 0");
		if (!s.items[3].is_atom() || !gp::parse_number(s.items[3].atom, steps) || !(steps >= 1))
			throw error(s.items[3], "expected a number of steps >= 1");
		c.steps = long(steps);
		spec.inactive.push_back(c);
		push(p, depth, {Code::Inactive, 0, 0, int(spec.inactive.size() - 1)}, 0);
	}

	void emit_reduction(const Sexp& s, Context ctx, Program& p, int& depth) {
		if (ctx != Context::Test)
			throw error(s, "(" + s.head() + " ...) sums up a whole test: use it in (goal ...) or (penalty ...)");
		arity(s, 1, 1);
		Reduction r;
		r.kind = s.head() == "max-of" ? Reduction::Max : s.head() == "min-of" ? Reduction::Min : Reduction::Mean;
		r.arg = compile(s.items[1], Context::Step);
		spec.reductions.push_back(std::move(r));
		push(p, depth, {Code::Reduced, 0, 0, int(spec.reductions.size() - 1)}, 0);
	}
};

// ---------------------------------------------------------------------------
// The lowest value a program can take, by interval arithmetic, so a failed
// individual can be scored below every individual that passes.

struct Interval {
	double lo, hi;
};

double times(double a, double b) { return a == 0 || b == 0 ? 0 : a * b; }

Interval mul(Interval a, Interval b) {
	double p[4] = {times(a.lo, b.lo), times(a.lo, b.hi), times(a.hi, b.lo), times(a.hi, b.hi)};
	return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}

Interval hull(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }

Interval range_of(const Program& p, const FitnessSpec& f, double phi) {
	std::vector<Interval> st;
	auto pop = [&st] { Interval v = st.back(); st.pop_back(); return v; };
	const Interval any{-kInf, kInf}, boolean{0, 1};
	for (const Instr& in : p.code) {
		switch (in.code) {
		case Code::Num: st.push_back({in.value, in.value}); break;
		case Code::Phi: st.push_back({phi, phi}); break;
		case Code::Steps: st.push_back({0, double(f.max_steps)}); break;
		case Code::Pos: st.push_back(any); break;
		case Code::Dot: st.push_back({-1, 1}); break;
		case Code::Distance: st.push_back({0, kInf}); break;
		case Code::Tilt: st.push_back({0, 180}); break;
		case Code::Reduced: st.push_back(range_of(f.reductions[in.body].arg, f, phi)); break;
		case Code::Inactive: st.push_back(boolean); break;
		case Code::Add: { Interval b = pop(), a = pop(); st.push_back({a.lo + b.lo, a.hi + b.hi}); break; }
		case Code::Sub: { Interval b = pop(), a = pop(); st.push_back({a.lo - b.hi, a.hi - b.lo}); break; }
		case Code::Mul: { Interval b = pop(), a = pop(); st.push_back(mul(a, b)); break; }
		case Code::Div: {
			Interval b = pop(), a = pop();
			st.push_back(b.lo <= 0 && b.hi >= 0 ? any : mul(a, {1 / b.hi, 1 / b.lo}));
			break;
		}
		case Code::Neg: { Interval a = pop(); st.push_back({-a.hi, -a.lo}); break; }
		case Code::Min: { Interval b = pop(), a = pop(); st.push_back({std::min(a.lo, b.lo), std::min(a.hi, b.hi)}); break; }
		case Code::Max: { Interval b = pop(), a = pop(); st.push_back({std::max(a.lo, b.lo), std::max(a.hi, b.hi)}); break; }
		case Code::Abs: {
			Interval a = pop();
			double lo = a.lo <= 0 && a.hi >= 0 ? 0 : std::min(std::fabs(a.lo), std::fabs(a.hi));
			st.push_back({lo, std::max(std::fabs(a.lo), std::fabs(a.hi))});
			break;
		}
		case Code::Map: {
			Interval outmin = pop(), outmax = pop();
			pop(), pop(), pop();
			st.push_back(hull(outmin, outmax));
			break;
		}
		case Code::If: { Interval b = pop(), a = pop(); pop(); st.push_back(hull(a, b)); break; }
		case Code::Less: case Code::Greater: case Code::And: case Code::Or: pop(); pop(); st.push_back(boolean); break;
		case Code::Not: pop(); st.push_back(boolean); break;
		}
	}
	return st.back();
}

// The operators both evaluators share; false for a code that reads the
// simulation (each evaluator handles those itself).
static inline bool apply_operator(Code code, double* s, int& top) {
	switch (code) {
	case Code::Add: top--, s[top - 1] += s[top]; break;
	case Code::Sub: top--, s[top - 1] -= s[top]; break;
	case Code::Mul: top--, s[top - 1] *= s[top]; break;
	case Code::Div: top--, s[top - 1] /= s[top]; break;
	case Code::Neg: s[top - 1] = -s[top - 1]; break;
	case Code::Min: top--, s[top - 1] = std::min(s[top - 1], s[top]); break;
	case Code::Max: top--, s[top - 1] = std::max(s[top - 1], s[top]); break;
	case Code::Abs: s[top - 1] = std::fabs(s[top - 1]); break;
	case Code::Map: top -= 4, s[top - 1] = map_range(s[top - 1], s[top], s[top + 1], s[top + 2], s[top + 3]); break;
	case Code::If: top -= 2, s[top - 1] = s[top - 1] != 0 ? s[top] : s[top + 1]; break;
	case Code::Less: top--, s[top - 1] = s[top - 1] < s[top]; break;
	case Code::Greater: top--, s[top - 1] = s[top - 1] > s[top]; break;
	case Code::And: top--, s[top - 1] = s[top - 1] != 0 && s[top] != 0; break;
	case Code::Or: top--, s[top - 1] = s[top - 1] != 0 || s[top] != 0; break;
	case Code::Not: s[top - 1] = s[top - 1] == 0; break;
	default: return false;
	}
	return true;
}

double run_constant(const Program& p, double phi) {
	// A constant program reads nothing but phi.
	std::vector<double> stack(size_t(std::max(p.depth, 1)));
	double* s = stack.data();
	int top = 0;
	for (const Instr& in : p.code) {
		switch (in.code) {
		case Code::Num: s[top++] = in.value; break;
		case Code::Phi: s[top++] = phi; break;
		default:
			if (!apply_operator(in.code, s, top)) s[top++] = 0;  // not reachable: rejected when compiled
			break;
		}
	}
	return s[0];
}

// ---------------------------------------------------------------------------
// Reading the (fitness ...) form

std::string name_at(const Sexp& s, size_t i, const std::string& source, const char* what) {
	if (i >= s.items.size() || !s.items[i].is_atom())
		throw InputError(source, s.line, s.col, std::string("expected ") + what + " in (" + s.head() + " ...)");
	return s.items[i].atom;
}

Draw read_draw(const Sexp& s, const std::string& source, bool whole) {
	Draw d;
	if (s.is_atom()) {
		if (!gp::parse_number(s.atom, d.lo) || !std::isfinite(d.lo)) throw InputError(source, s.line, s.col, "expected a number");
		d.hi = d.lo;
		return d;
	}
	if (s.head() != "random" || s.items.size() != 3)
		throw InputError(source, s.line, s.col, "expected a number or (random LO HI)");
	for (int k = 0; k < 2; k++) {
		const Sexp& v = s.items[1 + k];
		double& out = k == 0 ? d.lo : d.hi;
		if (!v.is_atom() || !gp::parse_number(v.atom, out) || !std::isfinite(out))
			throw InputError(source, v.line, v.col, "expected a number");
	}
	if (d.lo > d.hi) throw InputError(source, s.line, s.col, "(random LO HI) needs LO <= HI");
	if (whole && (d.lo != std::floor(d.lo) || d.hi != std::floor(d.hi)))
		throw InputError(source, s.line, s.col, "expected whole numbers of steps");
	d.random = true;
	return d;
}

PushSpec read_push(const Sexp& s, const std::string& source, Compiler& c) {
	PushSpec p;
	if (s.items.size() < 2) throw InputError(source, s.line, s.col, "(push BODY ...) needs a body");
	p.body = c.body_of(s.items[1]);
	p.at.lo = p.at.hi = 0;
	p.duration.lo = p.duration.hi = 1;
	bool have_force = false, have_dir = false, have_every = false;
	for (size_t i = 2; i < s.items.size(); i++) {
		const Sexp& f = s.items[i];
		const std::string& h = f.head();
		auto one = [&](Draw& d, bool whole) {
			if (f.items.size() != 2) throw InputError(source, f.line, f.col, "(" + h + " ...) takes one value");
			d = read_draw(f.items[1], source, whole);
		};
		if (h == "at") {
			one(p.at, true);
			if (p.at.lo < 0) throw InputError(source, f.line, f.col, "a push cannot start before step 0");
		} else if (h == "duration") {
			one(p.duration, true);
			if (p.duration.lo < 1) throw InputError(source, f.line, f.col, "a push lasts at least 1 step");
		} else if (h == "force") {
			one(p.force, false), have_force = true;
		} else if (h == "every") {
			one(p.every, true);
			if (p.every.lo < 1) throw InputError(source, f.line, f.col, "pushes repeat every 1 step or more");
			have_every = true;
		} else if (h == "direction" || h == "heading") {
			if (have_dir) throw InputError(source, f.line, f.col, "a push has one (direction X Y Z) or (heading DEGREES)");
			if (h == "heading") {
				one(p.heading, false);
				p.by_heading = true;
			} else {
				if (f.items.size() != 4) throw InputError(source, f.line, f.col, "(direction X Y Z) takes three values");
				for (int k = 0; k < 3; k++) p.dir[k] = read_draw(f.items[1 + k], source, false);
			}
			have_dir = true;
		} else {
			throw InputError(source, f.line, f.col,
			                 "unknown field '" + h + "' in (push ...): expected at, every, force, direction, heading or duration");
		}
	}
	if (!have_force || !have_dir)
		throw InputError(source, s.line, s.col, "(push ...) needs (force F) and (direction X Y Z) or (heading DEGREES)");
	if (have_every && p.every.lo < p.duration.hi)
		throw InputError(source, s.line, s.col, "a repeated push must not last longer than the time between pushes");
	if (p.by_heading) return p;
	bool fixed = !p.dir[0].random && !p.dir[1].random && !p.dir[2].random;
	if (fixed && p.dir[0].lo == 0 && p.dir[1].lo == 0 && p.dir[2].lo == 0)
		throw InputError(source, s.line, s.col, "push direction must not be zero");
	return p;
}

// (tilt (heading H) (angle A)): the whole character leaning at the start.
void read_tilt(const Sexp& s, const std::string& source, StartSpec& start) {
	if (start.tilted) throw InputError(source, s.line, s.col, "a test has one (tilt ...)");
	start.tilted = true;
	bool have_angle = false;
	for (size_t i = 1; i < s.items.size(); i++) {
		const Sexp& f = s.items[i];
		const std::string& h = f.head();
		if ((h != "heading" && h != "angle") || f.items.size() != 2)
			throw InputError(source, f.line, f.col, "(tilt ...) takes (heading DEGREES) and (angle DEGREES)");
		Draw d = read_draw(f.items[1], source, false);
		if (h == "angle") {
			if (d.lo < -90 || d.hi > 90) throw InputError(source, f.line, f.col, "a tilt angle lies within -90 and 90 degrees");
			start.angle = d, have_angle = true;
		} else {
			start.heading = d;
		}
	}
	if (!have_angle) throw InputError(source, s.line, s.col, "(tilt ...) needs an (angle DEGREES)");
}

// (velocity BODY X Y Z): a body moving at the start.
void read_velocity(const Sexp& s, const std::string& source, Compiler& c, StartSpec& start) {
	if (s.items.size() != 5) throw InputError(source, s.line, s.col, "(velocity BODY X Y Z) takes a body and three values");
	StartSpec::Velocity v;
	v.body = c.body_of(s.items[1]);
	for (int k = 0; k < 3; k++) v.v[k] = read_draw(s.items[2 + k], source, false);
	start.velocities.push_back(v);
}

TestSpec read_test(const Sexp& s, const std::string& source, Compiler& c) {
	TestSpec t;
	t.name = name_at(s, 1, source, "a test name");
	for (size_t i = 2; i < s.items.size(); i++) {
		const Sexp& e = s.items[i];
		const std::string& h = e.head();
		if (h == "push") t.pushes.push_back(read_push(e, source, c));
		else if (h == "tilt") read_tilt(e, source, t.start);
		else if (h == "velocity") read_velocity(e, source, c, t.start);
		else throw InputError(source, e.line, e.col, "unknown event '" + h + "' in (test ...): expected push, tilt or velocity");
	}
	return t;
}

void check_failure_below_passing(const FitnessSpec& f, const Sexp& at, const std::string& source) {
	for (int k = 0; k <= 20; k++) {
		double phi = k / 20.0, low = f.lowest_passing(phi), fail = run_constant(f.failure, phi);
		// With an unbounded fitness the declared failure score is the author's call.
		if (std::isinf(low) && low < 0) return;
		if (!(fail < low))
			throw InputError(source, at.line, at.col,
			                 "the failure score " + gp::format_number(fail) + " is not below the lowest passing fitness " +
			                     gp::format_number(low) + " at phi " + gp::format_number(phi));
	}
}

}  // namespace

std::vector<Push> TestSpec::draw(gp::Rng& rng) const {
	std::vector<Push> out;
	for (const PushSpec& p : pushes) {
		Push q;
		q.body = p.body;
		q.at = long(std::floor(p.at.take(rng)));
		double magnitude = p.force.take(rng), d[3], len = 0;
		if (p.by_heading) {
			double h = p.heading.take(rng) * kPi / 180;
			d[0] = std::sin(h), d[1] = 0, d[2] = std::cos(h);
		} else {
			for (int k = 0; k < 3; k++) d[k] = p.dir[k].take(rng);
		}
		for (int k = 0; k < 3; k++) len += d[k] * d[k];
		len = std::sqrt(len);
		for (int k = 0; k < 3; k++) q.force[k] = len > 0 ? magnitude * d[k] / len : 0;
		q.duration = std::max(1L, long(std::floor(p.duration.take(rng))));
		// Drawn last, so a push without (every N) draws as it always did.
		q.every = p.every.lo > 0 ? long(std::floor(p.every.take(rng))) : 0;
		out.push_back(q);
	}
	return out;
}

Start TestSpec::draw_start(gp::Rng& rng) const {
	Start s;
	if (start.tilted) {
		s.tilt_heading = start.heading.take(rng);
		s.tilt_angle = start.angle.take(rng);
	}
	for (const StartSpec::Velocity& v : start.velocities) {
		Start::Velocity r{v.body, {0, 0, 0}};
		for (int k = 0; k < 3; k++) r.v[k] = v.v[k].take(rng);
		s.velocities.push_back(r);
	}
	return s;
}

double FitnessSpec::lowest_passing(double phi) const {
	double goal = range_of(terms[0], *this, phi).lo, penalty = 0;
	for (size_t i = 1; i < terms.size(); i++) penalty += range_of(terms[i], *this, phi).hi;
	return goal - times(phi, penalty);
}

double FitnessSpec::failure_score(double phi) const {
	if (has_failure) return run_constant(failure, phi);
	double low = lowest_passing(phi);
	return std::isfinite(low) ? std::floor(low) - 1 : -1e9;
}

Program compile_signal(const Sexp& expr, const std::string& source, const std::vector<std::string>& bodies,
                       const ConfigLookup& config, const BalanceBodies& balance) {
	FitnessSpec scratch;
	Compiler c{source, bodies, config, {}, {}, scratch, balance};
	Program p = c.compile(expr, Context::Step);
	if (!scratch.inactive.empty())
		throw InputError(source, expr.line, expr.col, "(inactive ...) belongs in a fitness's (exit ...) or (fail ...)");
	return p;
}

FitnessSpec parse_fitness(const Sexp& form, const std::string& source, const std::vector<std::string>& bodies,
                          const ConfigLookup& config, long max_steps, const BalanceBodies& balance) {
	FitnessSpec f;
	f.max_steps = max_steps;
	Compiler c{source, bodies, config, {}, {}, f, balance};
	const Sexp* goal = nullptr;
	const Sexp* failure = nullptr;
	auto add_term = [&](const Sexp& s) {
		std::string name = name_at(s, 1, source, "a term name");
		if (std::find(f.term_names.begin(), f.term_names.end(), name) != f.term_names.end())
			throw InputError(source, s.items[1].line, s.items[1].col, "duplicate term name '" + name + "'");
		if (s.items.size() != 3) throw InputError(source, s.line, s.col, "(" + s.head() + " NAME EXPR) takes a name and one expression");
		f.term_names.push_back(name);
		f.terms.push_back(c.compile(s.items[2], Context::Test));
	};
	for (size_t i = 1; i < form.items.size(); i++) {
		const Sexp& s = form.items[i];
		const std::string& h = s.head();
		if (h == "let") {
			std::string name = name_at(s, 1, source, "a name");
			if (s.items.size() != 3) throw InputError(source, s.line, s.col, "(let NAME EXPR) takes a name and one expression");
			if (c.lets.count(name)) throw InputError(source, s.items[1].line, s.items[1].col, "duplicate name '" + name + "'");
			c.lets[name] = &s.items[2];
		} else if (h == "goal") {
			if (goal) throw InputError(source, s.line, s.col, "a fitness has one (goal ...)");
			if (!f.term_names.empty()) throw InputError(source, s.line, s.col, "(goal ...) must come before the penalties");
			goal = &s;
			add_term(s);
		} else if (h == "penalty") {
			if (!goal) throw InputError(source, s.line, s.col, "(goal ...) must come before the penalties");
			add_term(s);
		} else if (h == "fail" || h == "exit") {
			if (s.items.size() != 2) throw InputError(source, s.line, s.col, "(" + h + " CONDITION) takes one condition");
			f.checks.push_back({c.compile(s.items[1], Context::Step), h == "fail"});
		} else if (h == "failure") {
			if (s.items.size() != 2) throw InputError(source, s.line, s.col, "(failure EXPR) takes one expression");
			failure = &s;
			f.failure = c.compile(s.items[1], Context::Constant);
			f.has_failure = true;
		} else if (h == "test") {
			f.tests.push_back(read_test(s, source, c));
			for (size_t k = 0; k + 1 < f.tests.size(); k++)
				if (f.tests[k].name == f.tests.back().name)
					throw InputError(source, s.line, s.col, "duplicate test name '" + f.tests.back().name + "'");
		} else {
			throw InputError(source, s.line, s.col,
			                 "unknown field '" + h + "' in (fitness ...): expected let, goal, penalty, fail, exit, failure or test");
		}
	}
	if (!goal) throw InputError(source, form.line, form.col, "(fitness ...) needs a (goal NAME EXPR)");
	if (f.tests.empty()) f.tests.push_back(TestSpec{"main", {}, {}});
	if (failure) check_failure_below_passing(f, *failure, source);
	else if (!std::isfinite(f.lowest_passing(1)))
		throw InputError(source, form.line, form.col,
		                 "the fitness has no lower bound (use map to bound the terms), so give a (failure EXPR)");
	return f;
}

FitnessSpec default_fitness(int main_body, long max_steps) {
	FitnessSpec f;
	f.max_steps = max_steps;
	f.term_names = {"distance"};
	Program p;
	p.code.push_back({Code::Pos, 2, 0, main_body});
	p.depth = 1;
	f.terms.push_back(p);
	f.tests.push_back(TestSpec{"main", {}, {}});
	f.has_failure = true;
	f.failure.code.push_back({Code::Num, 0, 0, 0, 0, -1e9});
	f.failure.depth = 1;
	return f;
}

// ---------------------------------------------------------------------------
// Running

// The angle between a body's local y axis and world y, in degrees: element
// (1, 1) of the rotation is their dot product.
static double tilt_degrees(const double* rotation) {
	double c = std::min(1.0, std::max(-1.0, rotation[1 * 4 + 1]));
	return std::acos(c) * 57.29577951308232;
}

FitnessTracker::FitnessTracker(const FitnessSpec& spec, std::vector<const double*> positions,
                               std::vector<const double*> rotations)
    : spec_(spec), pos_(std::move(positions)), rot_(std::move(rotations)) {
	reduced_.assign(spec.reductions.size(), 0);
	stack_.assign(size_t(std::max(spec.depth, 1)), 0);
	anchor_.assign(3 * spec.inactive.size(), 0);
	since_.assign(spec.inactive.size(), 0);
	inactive_.assign(spec.inactive.size(), 0);
}

double FitnessTracker::run(const Program& p) {
	double* s = stack_.data();
	int top = 0;
	for (const Instr& in : p.code) {
		switch (in.code) {
		case Code::Num: s[top++] = in.value; break;
		case Code::Phi: s[top++] = phi_; break;
		case Code::Steps: s[top++] = double(steps_); break;
		case Code::Pos: s[top++] = pos_[in.body][in.axis]; break;
		// A body's local axis a in world coordinates is column a of its
		// rotation matrix (ODE stores 3 rows of 4), so its dot product with
		// world axis w is one element.
		case Code::Dot: s[top++] = rot_[in.body][in.axis2 * 4 + in.axis]; break;
		case Code::Distance: {
			const double *a = pos_[in.body], *b = pos_[in.body2];
			s[top++] = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
			break;
		}
		case Code::Tilt: s[top++] = tilt_degrees(rot_[in.body]); break;
		case Code::Reduced: {
			const Reduction& r = spec_.reductions[in.body];
			s[top++] = r.kind == Reduction::Mean ? reduced_[in.body] / double(samples_) : reduced_[in.body];
			break;
		}
		case Code::Inactive: s[top++] = inactive_[in.body]; break;
		default: apply_operator(in.code, s, top); break;
		}
	}
	return s[0];
}

void FitnessTracker::sample() {
	for (size_t i = 0; i < spec_.reductions.size(); i++) {
		const Reduction& r = spec_.reductions[i];
		double v = run(r.arg);
		double& acc = reduced_[i];
		if (samples_ == 0) acc = v;
		else if (r.kind == Reduction::Max) acc = std::max(acc, v);
		else if (r.kind == Reduction::Min) acc = std::min(acc, v);
		else acc += v;
	}
	samples_++;
}

void FitnessTracker::start(double phi) {
	phi_ = phi;
	steps_ = 0;
	samples_ = 0;
	for (size_t i = 0; i < spec_.inactive.size(); i++) {
		const double* p = pos_[spec_.inactive[i].body];
		for (int k = 0; k < 3; k++) anchor_[3 * i + k] = p[k];
		since_[i] = 0;
		inactive_[i] = 0;
	}
	sample();
}

Verdict FitnessTracker::after_step(long steps) {
	steps_ = steps;
	for (size_t i = 0; i < spec_.inactive.size(); i++) {
		const InactiveCheck& c = spec_.inactive[i];
		const double* p = pos_[c.body];
		double* a = &anchor_[3 * i];
		double d2 = (p[0] - a[0]) * (p[0] - a[0]) + (p[1] - a[1]) * (p[1] - a[1]) + (p[2] - a[2]) * (p[2] - a[2]);
		if (d2 > c.distance * c.distance) {
			a[0] = p[0], a[1] = p[1], a[2] = p[2];
			since_[i] = steps;
		}
		inactive_[i] = steps - since_[i] >= c.steps;
	}
	sample();
	// A hard constraint outranks a plain exit in the same step.
	Verdict v = Verdict::Go;
	for (const Check& c : spec_.checks) {
		if (run(c.cond) == 0) continue;
		if (c.fail) return Verdict::Fail;
		v = Verdict::Exit;
	}
	return v;
}

double FitnessTracker::signal(const Program& p) {
	// A signal may need a deeper stack than the fitness (grown once).
	if (stack_.size() < size_t(p.depth)) stack_.resize(size_t(p.depth));
	return run(p);
}

void FitnessTracker::finish(long steps, double* terms) {
	steps_ = steps;
	for (size_t i = 0; i < spec_.terms.size(); i++) terms[i] = run(spec_.terms[i]);
}

}  // namespace sim
