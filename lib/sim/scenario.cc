// Reading a fitness's tests, and drawing their pushes and starts.
#include "sim/scenario.hpp"

#include <algorithm>
#include <cmath>

#include "sim/expression.hpp"

namespace sim {

using gp::InputError;
using gp::Sexp;

static const double kPi = 3.14159265358979323846;

namespace {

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

PushSpec read_push(const Sexp& s, const std::string& source, const std::vector<std::string>& bodies) {
	PushSpec p;
	if (s.items.size() < 2) throw InputError(source, s.line, s.col, "(push BODY ...) needs a body");
	p.body = body_index(s.items[1], source, bodies);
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
void read_velocity(const Sexp& s, const std::string& source, const std::vector<std::string>& bodies, StartSpec& start) {
	if (s.items.size() != 5) throw InputError(source, s.line, s.col, "(velocity BODY X Y Z) takes a body and three values");
	StartSpec::Velocity v;
	v.body = body_index(s.items[1], source, bodies);
	for (int k = 0; k < 3; k++) v.v[k] = read_draw(s.items[2 + k], source, false);
	start.velocities.push_back(v);
}

}  // namespace

TestSpec read_test(const Sexp& s, const std::string& source, const std::vector<std::string>& bodies) {
	TestSpec t;
	t.name = gp::atom_at(s, 1, source, "a test name");
	for (size_t i = 2; i < s.items.size(); i++) {
		const Sexp& e = s.items[i];
		const std::string& h = e.head();
		if (h == "push") t.pushes.push_back(read_push(e, source, bodies));
		else if (h == "tilt") read_tilt(e, source, t.start);
		else if (h == "velocity") read_velocity(e, source, bodies, t.start);
		else throw InputError(source, e.line, e.col, "unknown event '" + h + "' in (test ...): expected push, tilt or velocity");
	}
	return t;
}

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

}  // namespace sim
