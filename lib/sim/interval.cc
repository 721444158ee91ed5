#include "sim/interval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace sim {

static const double kInf = std::numeric_limits<double>::infinity();

double interval_times(double a, double b) { return a == 0 || b == 0 ? 0 : a * b; }

static Interval mul(Interval a, Interval b) {
	double p[4] = {interval_times(a.lo, b.lo), interval_times(a.lo, b.hi), interval_times(a.hi, b.lo), interval_times(a.hi, b.hi)};
	return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}

static Interval hull(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }

Interval range_of(const Expr& p, const ExprTables& f, long max_steps, double phi) {
	std::vector<Interval> st;
	auto pop = [&st] { Interval v = st.back(); st.pop_back(); return v; };
	const Interval any{-kInf, kInf}, boolean{0, 1};
	for (const ExprInstr& in : p.code) {
		switch (in.code) {
		case Op::Num: st.push_back({in.value, in.value}); break;
		case Op::Phi: st.push_back({phi, phi}); break;
		case Op::Steps: st.push_back({0, double(max_steps)}); break;
		case Op::Pos: st.push_back(any); break;
		case Op::Dot: st.push_back({-1, 1}); break;
		case Op::Distance: st.push_back({0, kInf}); break;
		case Op::Tilt: st.push_back({0, 180}); break;
		case Op::Touches: st.push_back(boolean); break;
		case Op::Reduced: st.push_back(range_of(f.reductions[in.body].arg, f, max_steps, phi)); break;
		case Op::Inactive: st.push_back(boolean); break;
		case Op::ClipError: st.push_back({0, 180}); break;
		case Op::ClipDistance: st.push_back({0, kInf}); break;
		case Op::GaitSteps: st.push_back({0, double(max_steps)}); break;
		case Op::Add: { Interval b = pop(), a = pop(); st.push_back({a.lo + b.lo, a.hi + b.hi}); break; }
		case Op::Sub: { Interval b = pop(), a = pop(); st.push_back({a.lo - b.hi, a.hi - b.lo}); break; }
		case Op::Mul: { Interval b = pop(), a = pop(); st.push_back(mul(a, b)); break; }
		case Op::Div: {
			Interval b = pop(), a = pop();
			st.push_back(b.lo <= 0 && b.hi >= 0 ? any : mul(a, {1 / b.hi, 1 / b.lo}));
			break;
		}
		case Op::Neg: { Interval a = pop(); st.push_back({-a.hi, -a.lo}); break; }
		case Op::Min: { Interval b = pop(), a = pop(); st.push_back({std::min(a.lo, b.lo), std::min(a.hi, b.hi)}); break; }
		case Op::Max: { Interval b = pop(), a = pop(); st.push_back({std::max(a.lo, b.lo), std::max(a.hi, b.hi)}); break; }
		case Op::Abs: {
			Interval a = pop();
			double lo = a.lo <= 0 && a.hi >= 0 ? 0 : std::min(std::fabs(a.lo), std::fabs(a.hi));
			st.push_back({lo, std::max(std::fabs(a.lo), std::fabs(a.hi))});
			break;
		}
		case Op::Map: {
			Interval outmin = pop(), outmax = pop();
			pop(), pop(), pop();
			st.push_back(hull(outmin, outmax));
			break;
		}
		case Op::If: { Interval b = pop(), a = pop(); pop(); st.push_back(hull(a, b)); break; }
		case Op::Less: case Op::Greater: case Op::And: case Op::Or: pop(); pop(); st.push_back(boolean); break;
		case Op::Not: pop(); st.push_back(boolean); break;
		}
	}
	return st.back();
}

}  // namespace sim
