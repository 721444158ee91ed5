#include "sim/fitness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "sim/interval.hpp"

namespace sim {

using gp::InputError;
using gp::Sexp;

// ---------------------------------------------------------------------------
// Reading the (fitness ...) form

static void check_failure_below_passing(const FitnessSpec& f, const Sexp& at, const std::string& source) {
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

double FitnessSpec::lowest_passing(double phi) const {
	double goal = range_of(terms[0], *this, max_steps, phi).lo, penalty = 0;
	for (size_t i = 1; i < terms.size(); i++) penalty += range_of(terms[i], *this, max_steps, phi).hi;
	return goal - interval_times(phi, penalty);
}

double FitnessSpec::failure_score(double phi) const {
	if (has_failure) return run_constant(failure, phi);
	double low = lowest_passing(phi);
	return std::isfinite(low) ? std::floor(low) - 1 : -1e9;
}

FitnessSpec parse_fitness(const Sexp& form, const std::string& source, const std::vector<std::string>& bodies,
                          const ConfigLookup& config, long max_steps, const BalanceBodies& balance,
                          const ClipNames* clip) {
	FitnessSpec f;
	f.max_steps = max_steps;
	ExprCompiler c{source, bodies, config, {}, {}, f, balance, clip};
	const Sexp* goal = nullptr;
	const Sexp* failure = nullptr;
	auto add_term = [&](const Sexp& s) {
		std::string name = gp::atom_at(s, 1, source, "a term name");
		if (std::find(f.term_names.begin(), f.term_names.end(), name) != f.term_names.end())
			throw InputError(source, s.items[1].line, s.items[1].col, "duplicate term name '" + name + "'");
		if (s.items.size() != 3) throw InputError(source, s.line, s.col, "(" + s.head() + " NAME EXPR) takes a name and one expression");
		f.term_names.push_back(name);
		f.terms.push_back(c.compile(s.items[2], ExprContext::Test));
	};
	for (size_t i = 1; i < form.items.size(); i++) {
		const Sexp& s = form.items[i];
		const std::string& h = s.head();
		if (h == "let") {
			std::string name = gp::atom_at(s, 1, source, "a name");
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
			f.checks.push_back({c.compile(s.items[1], ExprContext::Step), h == "fail"});
		} else if (h == "failure") {
			if (s.items.size() != 2) throw InputError(source, s.line, s.col, "(failure EXPR) takes one expression");
			failure = &s;
			f.failure = c.compile(s.items[1], ExprContext::Constant);
			f.has_failure = true;
		} else if (h == "test") {
			f.tests.push_back(read_test(s, source, bodies));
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
	Expr p;
	p.code.push_back({Op::Pos, 2, 0, main_body});
	p.depth = 1;
	f.terms.push_back(p);
	f.tests.push_back(TestSpec{"main", {}, {}});
	f.has_failure = true;
	f.failure.code.push_back({Op::Num, 0, 0, 0, 0, -1e9});
	f.failure.depth = 1;
	return f;
}

// ---------------------------------------------------------------------------
// Running a test

// The angle between a body's local y axis and world y, in degrees: element
// (1, 1) of the rotation is their dot product.
static double tilt_degrees(const double* rotation) {
	double c = std::min(1.0, std::max(-1.0, rotation[1 * 4 + 1]));
	return std::acos(c) * 57.29577951308232;
}

FitnessTracker::FitnessTracker(const FitnessSpec& spec, std::vector<const double*> positions,
                               std::vector<const double*> rotations, const char* touching)
    : spec_(spec), pos_(std::move(positions)), rot_(std::move(rotations)), touching_(touching) {
	reduced_.assign(spec.reductions.size(), 0);
	stack_.assign(size_t(std::max(spec.depth, 1)), 0);
	anchor_.assign(3 * spec.inactive.size(), 0);
	since_.assign(spec.inactive.size(), 0);
	inactive_.assign(spec.inactive.size(), 0);
	for (const Reduction& r : spec.reductions) reductions_.push_back(Read{direct(r.arg), &r.arg, int(r.kind)});
	for (const Check& c : spec.checks) checks_.push_back(Read{direct(c.cond), &c.cond, c.fail ? 1 : 0});
	// A compared number without phi is the same in every test.
	for (auto* reads : {&reductions_, &checks_})
		for (Read& r : *reads) fold_phi(r);
	for (size_t i = 0; i < reductions_.size(); i++) {
		const Read& r = reductions_[i];
		if (!r.d.at || r.d.op != Op::Num) {
			other_reductions_.push_back(i);
			continue;
		}
		double mask;
		const uint64_t bits = r.d.abs ? ~(uint64_t(1) << 63) : ~uint64_t(0);
		std::memcpy(&mask, &bits, sizeof mask);
		plain_[r.kind].push_back(PlainRead{r.d.at, mask, i});
	}
}

// Whether code [from, to) is numbers, phi and operators that leave one
// value, reading nothing below it.
static bool constant_part(const std::vector<ExprInstr>& c, size_t from, size_t to) {
	int depth = 0;
	for (size_t i = from; i < to; i++) {
		int pops;
		switch (c[i].code) {
		case Op::Num: case Op::Phi: pops = 0; break;
		case Op::Neg: case Op::Abs: case Op::Not: pops = 1; break;
		case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Min: case Op::Max:
		case Op::Less: case Op::Greater: case Op::And: case Op::Or: pops = 2; break;
		case Op::If: pops = 3; break;
		case Op::Map: pops = 5; break;
		default: return false;
		}
		if (depth < pops) return false;
		depth += 1 - pops;
	}
	return depth == 1;
}

FitnessTracker::Direct FitnessTracker::direct(const Expr& p) const {
	Direct d;
	const std::vector<ExprInstr>& c = p.code;
	if (c.empty() || (c[0].code != Op::Pos && c[0].code != Op::Dot)) return d;
	const double* at = c[0].code == Op::Pos ? pos_[c[0].body] + c[0].axis : rot_[c[0].body] + c[0].axis2 * 4 + c[0].axis;
	const Op last = c.back().code;
	const bool abs = c.size() > 1 && c[1].code == Op::Abs;
	const size_t k = abs ? 2 : 1;  // the instructions of the read
	if (c.size() == k) d.at = at, d.abs = abs;
	else if (c.size() >= k + 2 && (last == Op::Less || last == Op::Greater) && constant_part(c, k, c.size() - 1))
		d.at = at, d.abs = abs, d.op = last, d.from = int(k), d.to = int(c.size() - 1);
	return d;
}

// The compared number of a direct read from its code, with the current
// phi: the same operations on the same numbers as running the program.
// One without phi is folded for good.
void FitnessTracker::fold_phi(Read& r) {
	Direct& d = r.d;
	if (d.from == d.to) return;
	const ExprInstr* c = r.p->code.data();
	bool phi = false;
	double* s = stack_.data();
	int top = 0;
	for (int i = d.from; i < d.to; i++) {
		if (c[i].code == Op::Num) s[top++] = c[i].value;
		else if (c[i].code == Op::Phi) s[top++] = phi_, phi = true;
		else apply_operator(c[i].code, s, top);
	}
	d.value = s[0];
	if (!phi) d.from = d.to = 0;
}

size_t FitnessTracker::direct_reads() const {
	size_t n = 0;
	for (auto* reads : {&reductions_, &checks_})
		for (const Read& r : *reads) n += r.d.at != nullptr;
	return n;
}

double FitnessTracker::run(const Expr& p) {
	double* s = stack_.data();
	int top = 0;
	for (const ExprInstr& in : p.code) {
		switch (in.code) {
		case Op::Num: s[top++] = in.value; break;
		case Op::Phi: s[top++] = phi_; break;
		case Op::Steps: s[top++] = double(steps_); break;
		case Op::Pos: s[top++] = pos_[in.body][in.axis]; break;
		// A body's local axis a in world coordinates is column a of its
		// rotation matrix (ODE stores 3 rows of 4), so its dot product with
		// world axis w is one element.
		case Op::Dot: s[top++] = rot_[in.body][in.axis2 * 4 + in.axis]; break;
		case Op::Distance: {
			const double *a = pos_[in.body], *b = pos_[in.body2];
			s[top++] = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
			break;
		}
		case Op::Tilt: s[top++] = tilt_degrees(rot_[in.body]); break;
		case Op::Touches: s[top++] = touching_ && touching_[in.body] ? 1 : 0; break;
		case Op::Reduced: {
			const Reduction& r = spec_.reductions[in.body];
			s[top++] = r.kind == Reduction::Mean ? reduced_[in.body] / double(samples_) : reduced_[in.body];
			break;
		}
		case Op::Inactive: s[top++] = inactive_[in.body]; break;
		case Op::ClipError: s[top++] = clip_error(in.body); break;
		case Op::ClipDistance: s[top++] = clip_distance(); break;
		case Op::GaitSteps: s[top++] = double(feet_[size_t(in.body)].total()); break;
		default: apply_operator(in.code, s, top); break;
		}
	}
	return s[0];
}

// The absolute difference of a tracked angle from its target, in degrees,
// taken the short way round; the mean over every track for -1.
double FitnessTracker::clip_error(int track) const {
	const MocapSpec& m = *clip_;
	size_t lo = track < 0 ? 0 : size_t(track), hi = track < 0 ? m.tracks.size() : lo + 1;
	double sum = 0;
	for (size_t k = lo; k < hi; k++) {
		double d = std::remainder(angles_[m.tracks[k].angle] - m.angle_target(k, steps_), 2 * 3.14159265358979323846);
		sum += std::fabs(d) * 57.29577951308232;
	}
	return sum / double(hi - lo);
}

double FitnessTracker::clip_distance() const {
	const double *p = pos_[size_t(clip_->root_body)], *t = clip_->root_target(steps_);
	return std::sqrt((p[0] - t[0]) * (p[0] - t[0]) + (p[1] - t[1]) * (p[1] - t[1]) + (p[2] - t[2]) * (p[2] - t[2]));
}

// The first sample of a test: each reduction starts at its value.
void FitnessTracker::sample() {
	for (size_t i = 0; i < reductions_.size(); i++) reduced_[i] = read(reductions_[i]);
	samples_ = 1;
}

void FitnessTracker::start(double phi) {
	phi_ = phi;
	steps_ = 0;
	for (size_t i = 0; i < spec_.inactive.size(); i++) {
		const double* p = pos_[spec_.inactive[i].body];
		for (int k = 0; k < 3; k++) anchor_[3 * i + k] = p[k];
		since_[i] = 0;
		inactive_[i] = 0;
	}
	feet_.assign(spec_.step_counts.size(), StepCounter());
	for (auto* reads : {&reductions_, &checks_})
		for (Read& r : *reads)
			if (r.d.from != r.d.to) fold_phi(r);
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
	for (size_t i = 0; i < feet_.size(); i++) {
		const int* f = spec_.step_counts[i].feet;
		const bool touching[2] = {touching_ && touching_[f[0]], touching_ && touching_[f[1]]};
		const double z[2] = {pos_[size_t(f[0])][2], pos_[size_t(f[1])][2]};
		feet_[i].observe(touching, z, StepRule());
	}
	// The reductions, after the first sample (start()); each on its own,
	// so taken kind by kind.  A plain one is its number anded with its mask
	// (fabs clears the sign bit), and maxsd of (v, acc) is v > acc ? v : acc,
	// std::max(acc, v); minsd likewise std::min(acc, v): the same bits.
	double* acc = reduced_.data();
#if defined(__SSE2__)
	for (const PlainRead& r : plain_[Reduction::Max]) {
		const __m128d v = _mm_and_pd(_mm_load_sd(r.at), _mm_load_sd(&r.mask));
		_mm_store_sd(acc + r.acc, _mm_max_sd(v, _mm_load_sd(acc + r.acc)));
	}
	for (const PlainRead& r : plain_[Reduction::Min]) {
		const __m128d v = _mm_and_pd(_mm_load_sd(r.at), _mm_load_sd(&r.mask));
		_mm_store_sd(acc + r.acc, _mm_min_sd(v, _mm_load_sd(acc + r.acc)));
	}
	for (const PlainRead& r : plain_[Reduction::Mean])
		acc[r.acc] += _mm_cvtsd_f64(_mm_and_pd(_mm_load_sd(r.at), _mm_load_sd(&r.mask)));
#else
	for (const PlainRead& r : plain_[Reduction::Max]) acc[r.acc] = std::max(acc[r.acc], read(reductions_[r.acc]));
	for (const PlainRead& r : plain_[Reduction::Min]) acc[r.acc] = std::min(acc[r.acc], read(reductions_[r.acc]));
	for (const PlainRead& r : plain_[Reduction::Mean]) acc[r.acc] += read(reductions_[r.acc]);
#endif
	for (size_t i : other_reductions_) {
		const Read& r = reductions_[i];
		double v = read(r);
		if (r.kind == Reduction::Max) acc[i] = std::max(acc[i], v);
		else if (r.kind == Reduction::Min) acc[i] = std::min(acc[i], v);
		else acc[i] += v;
	}
	samples_++;
	// A hard constraint outranks a plain exit in the same step.
	Verdict v = Verdict::Go;
	for (const Read& c : checks_) {
		if (read(c) == 0) continue;
		if (c.kind) return Verdict::Fail;
		v = Verdict::Exit;
	}
	return v;
}

double FitnessTracker::signal(const Expr& p) {
	// A signal may need a deeper stack than the fitness (grown once).
	if (stack_.size() < size_t(p.depth)) stack_.resize(size_t(p.depth));
	return run(p);
}

void FitnessTracker::finish(long steps, double* terms) {
	steps_ = steps;
	for (size_t i = 0; i < spec_.terms.size(); i++) terms[i] = run(spec_.terms[i]);
}

}  // namespace sim
