#include "sim/character.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/blend.hpp"

namespace sim {

using gp::InputError;
using gp::Sexp;

static const double kInf = std::numeric_limits<double>::infinity();
static const double kMiddleLimit = 85 * 3.14159265358979323846 / 180;
static const double kPi = 3.14159265358979323846;
static const size_t kMaxFitnessDepth = 1000;

double StabilitySpec::weight(double measured) const {
	if (!std::isfinite(measured)) return 1;
	double w = (measured - stable) / (unstable - stable);
	return std::min(1.0, std::max(0.0, w));
}

bool SymmetrySpec::mirrored(int a) const {
	for (const AnglePair& p : angles)
		if (p.second == a) return true;
	return false;
}

int SymmetrySpec::pair_of(int a) const {
	for (size_t k = 0; k < angles.size(); k++)
		if (angles[k].first == a) return int(k);
	return -1;
}

MediumSpec::MediumSpec() : surface(kInf) {}

int CharacterSpec::body_index(const std::string& name) const {
	for (size_t i = 0; i < bodies.size(); i++)
		if (bodies[i].name == name) return int(i);
	return -1;
}

namespace {

struct FileReader {
	const std::string& source;

	InputError error(const Sexp& s, const std::string& msg) const { return InputError(source, s.line, s.col, msg); }

	double number(const Sexp& s) const {
		double v;
		if (s.is_atom() && s.atom == "infinite") return kInf;
		if (!s.is_atom() || !gp::parse_number(s.atom, v) || std::isnan(v)) throw error(s, "expected a number");
		return v;
	}

	double finite(const Sexp& s) const {
		double v = number(s);
		if (!std::isfinite(v)) throw error(s, "expected a finite number");
		return v;
	}

	// (field N1 ... Nk): exactly k finite numbers.
	void numbers(const Sexp& f, double* out, size_t k) const {
		if (f.items.size() != k + 1)
			throw error(f, "(" + f.head() + " ...) takes " + std::to_string(k) + " number" + (k == 1 ? "" : "s"));
		for (size_t i = 0; i < k; i++) out[i] = finite(f.items[i + 1]);
	}

	// Each field of a form once.
	void once(std::vector<std::string>& seen, const Sexp& f) const {
		if (!f.is_list || f.items.empty() || !f.items[0].is_atom()) throw error(f, "expected a (field ...) list");
		if (std::find(seen.begin(), seen.end(), f.head()) != seen.end()) throw error(f, "duplicate field '" + f.head() + "'");
		seen.push_back(f.head());
	}

	// (field X Y Z) of a place or an extent: the world reaches 10000 from
	// its origin (beyond, a body counts as flown off), so nothing starts there.
	void place(const Sexp& f, double* out, size_t k) const {
		numbers(f, out, k);
		for (size_t i = 0; i < k; i++)
			if (std::fabs(out[i]) > kWorldReach) throw error(f.items[i + 1], "(" + f.head() + " ...): " + f.items[i + 1].atom +
				                                " lies outside the world (beyond 10000 from the origin)");
	}

	void unit_vector(const Sexp& f, double* v) const {
		numbers(f, v, 3);
		normalise(f, v, "the axis must not be zero");
	}

	// Scales v to length 1; the largest component first, so that no square
	// overflows.
	void normalise(const Sexp& f, double* v, const char* zero) const {
		double big = std::max({std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])});
		if (big < 1e-9) throw error(f, zero);
		for (int k = 0; k < 3; k++) v[k] /= big;
		double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
		for (int k = 0; k < 3; k++) v[k] /= len;
	}
};

void quat_multiply(const double* a, const double* b, double* out) {
	double r[4] = {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
	               a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
	               a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
	               a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
	std::copy(r, r + 4, out);
}

void axis_angle_quat(const double* axis, double degrees, double* q) {
	double half = degrees * kPi / 360.0, s = std::sin(half);
	q[0] = std::cos(half), q[1] = axis[0] * s, q[2] = axis[1] * s, q[3] = axis[2] * s;
}

// Rotation about world x, then world y, then world z.
void euler_quat(const double* deg, double* q) {
	static const double ax[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
	double qx[4], qy[4], qz[4], t[4];
	axis_angle_quat(ax[0], deg[0], qx);
	axis_angle_quat(ax[1], deg[1], qy);
	axis_angle_quat(ax[2], deg[2], qz);
	quat_multiply(qy, qx, t);
	quat_multiply(qz, t, q);
}

void read_rotation(const FileReader& r, const Sexp& f, BodySpec& b, bool& rotated) {
	if (rotated) throw r.error(f, "a body has one rotation: axis-angle or euler");
	rotated = true;
	if (f.head() == "euler") {
		double deg[3];
		r.numbers(f, deg, 3);
		euler_quat(deg, b.quat);
	} else {
		double v[4];
		r.numbers(f, v, 4);
		r.normalise(f, v, "the rotation axis must not be zero");
		axis_angle_quat(v, v[3], b.quat);
	}
}

BodySpec read_body(const FileReader& r, const Sexp& s) {
	BodySpec b;
	b.sphere = s.head() == "sphere";
	b.name = gp::atom_at(s, 1, r.source, "a body name");
	std::vector<std::string> seen;
	bool sized = false, rotated = false;
	for (size_t i = 2; i < s.items.size(); i++) {
		const Sexp& f = s.items[i];
		r.once(seen, f);
		const std::string& h = f.head();
		if (h == "size" && !b.sphere) {
			r.place(f, b.size, 3);
			for (int k = 0; k < 3; k++)
				if (b.size[k] <= 0) throw r.error(f.items[k + 1], "a box side must be greater than 0");
			sized = true;
		} else if (h == "radius" && b.sphere) {
			r.place(f, b.size, 1);
			if (b.size[0] <= 0) throw r.error(f.items[1], "a radius must be greater than 0");
			b.size[1] = b.size[2] = b.size[0];
			sized = true;
		} else if (h == "density" || h == "mass") {
			if (std::count(seen.begin(), seen.end(), "density") + std::count(seen.begin(), seen.end(), "mass") > 1)
				throw r.error(f, "give a body's density or its mass, not both");
			double v;
			r.numbers(f, &v, 1);
			// Far lighter or heavier than the rest, a body makes ODE's
			// equations singular.
			if (!(v >= 1e-6 && v <= 1e9)) throw r.error(f.items[1], "the " + h + " must be from 0.000001 to 1e9");
			(h == "mass" ? b.mass : b.density) = v;
		} else if (h == "position") {
			r.place(f, b.pos, 3);
		} else if (h == "axis-angle" || h == "euler") {
			read_rotation(r, f, b, rotated);
		} else {
			throw r.error(f, "unknown field '" + h + "' in (" + s.head() + " ...): expected " +
			                     (b.sphere ? "radius" : "size") + ", density, mass, position, axis-angle or euler");
		}
	}
	if (!sized) throw r.error(s, std::string("(") + s.head() + " " + b.name + " ...) needs " + (b.sphere ? "(radius R)" : "(size X Y Z)"));
	if (b.mass <= 0) {
		double volume = b.sphere ? 4.0 / 3.0 * M_PI * b.size[0] * b.size[0] * b.size[0] : b.size[0] * b.size[1] * b.size[2];
		double mass = b.density * volume;
		if (!(mass >= 1e-6 && mass <= 1e9))
			throw r.error(s, "body " + b.name + " weighs " + gp::format_number(mass) +
			                     " (density times volume): a mass must be from 0.000001 to 1e9");
	}
	return b;
}

int body_ref(const FileReader& r, const CharacterSpec& c, const Sexp& s, bool allow_world) {
	if (!s.is_atom()) throw r.error(s, "expected a body name");
	if (allow_world && s.atom == "world") return -1;
	int i = c.body_index(s.atom);
	if (i < 0) throw r.error(s, "unknown body '" + s.atom + "'");
	return i;
}

// The axis, limits and torque of one degree of freedom.
void read_angle_field(const FileReader& r, const Sexp& f, AngleSpec& a, bool& has_axis) {
	const std::string& h = f.head();
	if (h == "axis") {
		r.unit_vector(f, a.dir);
		has_axis = true;
	} else if (h == "limit") {
		if (f.items.size() != 3) throw r.error(f, "(limit LO HI) takes 2 numbers, in degrees");
		double lo = r.number(f.items[1]), hi = r.number(f.items[2]);
		if (lo > hi) throw r.error(f, "limit LO must not exceed HI");
		if (lo < -180 || hi > 180) throw r.error(f, "limits must lie within -180 and 180 degrees");
		a.lo = lo * kPi / 180, a.hi = hi * kPi / 180;
	} else if (h == "torque") {
		if (f.items.size() != 2) throw r.error(f, "(torque T) takes 1 number");
		a.torque = r.number(f.items[1]);
		if (!(a.torque >= 0)) throw r.error(f.items[1], "the torque limit must be 0 or more");
	} else if (h == "servo") {
		double g[2];
		r.numbers(f, g, 2);
		if (g[0] < 0 || g[1] < 0) throw r.error(f, "(servo KP KD): the gains must be 0 or more");
		a.servo = true, a.kp = g[0], a.kd = g[1];
	} else if (h == "motor") {
		double time;
		r.numbers(f, &time, 1);
		if (!(time > 0)) throw r.error(f.items[1], "(motor TIME): the time must be more than 0 seconds");
		a.motor = true, a.motor_time = time;
	} else {
		throw r.error(f, "unknown field '" + h + "': expected axis, limit, torque, servo or motor");
	}
}

AngleSpec fresh_angle(const std::string& name) {
	AngleSpec a;
	a.name = name;
	a.lo = -kInf, a.hi = kInf, a.torque = kInf;
	return a;
}

void read_joint(const FileReader& r, const Sexp& s, CharacterSpec& c) {
	JointSpec j;
	j.universal = s.head() == "universal";
	j.ball = s.head() == "ball";
	// Universal and ball joints give their angles in (angle ...) forms.
	const bool multi = j.universal || j.ball;
	const size_t wanted = j.ball ? 3 : 2;
	j.name = gp::atom_at(s, 1, r.source, "a joint name");
	for (const JointSpec& o : c.joints)
		if (o.name == j.name) throw r.error(s.items[1], "duplicate joint name '" + j.name + "'");
	j.first_angle = int(c.angles.size());
	std::vector<std::string> seen;
	std::vector<AngleSpec> angles;
	bool has_bodies = false, has_anchor = false, has_axis = false;
	if (!multi) angles.push_back(fresh_angle(j.name));
	for (size_t i = 2; i < s.items.size(); i++) {
		const Sexp& f = s.items[i];
		const std::string& h = f.head();
		if (h != "angle") r.once(seen, f);
		if (h == "bodies") {
			if (f.items.size() != 3) throw r.error(f, "(bodies A B) names two bodies (or one and world)");
			j.body1 = body_ref(r, c, f.items[1], true);
			j.body2 = body_ref(r, c, f.items[2], true);
			if (j.body1 == j.body2) throw r.error(f, "a joint needs two different bodies");
			has_bodies = true;
		} else if (h == "anchor") {
			r.place(f, j.anchor, 3);
			has_anchor = true;
		} else if (multi && h == "angle") {
			if (angles.size() == wanted)
				throw r.error(f, j.ball ? "a ball joint has three (angle ...) forms" : "a universal joint has two (angle ...) forms");
			AngleSpec a = fresh_angle(j.name + "." + gp::atom_at(f, 1, r.source, "an angle name"));
			bool axis = false;
			std::vector<std::string> angle_seen;
			for (size_t k = 2; k < f.items.size(); k++) {
				r.once(angle_seen, f.items[k]);
				read_angle_field(r, f.items[k], a, axis);
			}
			if (j.ball && angles.size() == 1) {
				// The middle angle of a ball joint turns about the cross product of the others.
				if (axis) throw r.error(f, "the middle (angle ...) of a ball joint takes no axis: it is perpendicular to the other two");
				if (std::isfinite(a.lo) && (a.lo < -kMiddleLimit - 1e-12 || a.hi > kMiddleLimit + 1e-12))
					throw r.error(f, "the middle angle of a ball joint stays within -85 and 85 degrees");
				if (!std::isfinite(a.lo)) a.lo = -kMiddleLimit, a.hi = kMiddleLimit;
			} else if (!axis) {
				throw r.error(f, "(angle ...) needs an (axis X Y Z)");
			}
			for (const AngleSpec& o : angles)
				if (o.name == a.name) throw r.error(f, "duplicate angle name '" + a.name + "'");
			angles.push_back(a);
		} else if (!multi && (h == "axis" || h == "limit" || h == "torque" || h == "servo" || h == "motor")) {
			read_angle_field(r, f, angles[0], has_axis);
		} else {
			throw r.error(f, "unknown field '" + h + "' in (" + s.head() + " ...): expected bodies, anchor, " +
			                     (multi ? "angle" : "axis, limit, torque, servo, motor"));
		}
	}
	if (!has_bodies) throw r.error(s, "(" + s.head() + " " + j.name + " ...) needs (bodies A B)");
	if (!has_anchor) throw r.error(s, "(" + s.head() + " " + j.name + " ...) needs (anchor X Y Z)");
	if (!multi && !has_axis) throw r.error(s, "(hinge " + j.name + " ...) needs (axis X Y Z)");
	if (j.universal) {
		if (angles.size() != 2) throw r.error(s, "(universal " + j.name + " ...) needs two (angle NAME (axis X Y Z) ...) forms");
		// ODE's universal joint cannot take world as its first body (its axes
		// would be set on a missing body: "zero length vector in dRFrom2Axes").
		if (j.body1 < 0) throw r.error(s, "a universal joint's first body cannot be world: name world second");
		const double *a = angles[0].dir, *b = angles[1].dir;
		if (std::fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) > 1e-6)
			throw r.error(s, "the two axes of universal joint '" + j.name + "' must be perpendicular");
	}
	if (j.ball) {
		if (angles.size() != 3)
			throw r.error(s, "(ball " + j.name + " ...) needs three (angle NAME ...) forms, the first and last with (axis X Y Z)");
		if (j.body1 < 0) throw r.error(s, "a ball joint's first body cannot be world: name world second");
		const double *a = angles[0].dir, *b = angles[2].dir;
		if (std::fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) > 1e-6)
			throw r.error(s, "the first and last axes of ball joint '" + j.name + "' must be perpendicular");
		// The middle axis at the starting pose: last x first, as ODE's Euler mode has it.
		double* m = angles[1].dir;
		m[0] = b[1] * a[2] - b[2] * a[1], m[1] = b[2] * a[0] - b[0] * a[2], m[2] = b[0] * a[1] - b[1] * a[0];
	}
	for (const AngleSpec& a : angles) {
		if (a.motor && a.servo) throw r.error(s, "joint angle '" + a.name + "' has both a (servo ...) and a (motor ...)");
		if (a.motor && !std::isfinite(a.torque)) throw r.error(s, "the (motor ...) of joint angle '" + a.name + "' needs a (torque T)");
	}
	for (size_t k = 0; k < angles.size(); k++) {
		for (const AngleSpec& o : c.angles)
			if (o.name == angles[k].name) throw r.error(s, "duplicate joint angle name '" + o.name + "'");
		angles[k].joint = int(c.joints.size());
		angles[k].axis = int(k);
		c.angles.push_back(angles[k]);
	}
	c.joints.push_back(j);
}

std::vector<int> body_list(const FileReader& r, const CharacterSpec& c, const Sexp& f) {
	std::vector<int> out;
	for (size_t i = 1; i < f.items.size(); i++) {
		int b = body_ref(r, c, f.items[i], false);
		if (std::find(out.begin(), out.end(), b) != out.end()) throw r.error(f.items[i], "body listed twice");
		out.push_back(b);
	}
	return out;
}

void read_controllers(const FileReader& r, const Sexp& f, CharacterSpec& c) {
	std::string mode = gp::atom_at(f, 1, r.source, "per-joint or single");
	if (mode == "per-joint" && f.items.size() == 2) {
		c.layout = Layout::PerJoint;
	} else if (mode == "single" && f.items.size() <= 3) {
		c.layout = Layout::Single;
		if (f.items.size() == 3) c.single_name = gp::atom_at(f, 2, r.source, "a controller name");
	} else {
		throw r.error(f, "expected (controllers per-joint) or (controllers single [NAME])");
	}
}

void read_sensors(const FileReader& r, const Sexp& f, CharacterSpec& c) {
	c.sense_joint = c.sense_contact = c.sense_balance = c.sense_time = c.sense_body = c.sense_cycle = false;
	for (size_t i = 1; i < f.items.size(); i++) {
		std::string s = gp::atom_at(f, i, r.source, "a sensor kind");
		if (s == "joint") c.sense_joint = true;
		else if (s == "contact") c.sense_contact = true;
		else if (s == "balance") c.sense_balance = true;
		else if (s == "time") c.sense_time = true;
		else if (s == "body") c.sense_body = true;
		else if (s == "cycle") c.sense_cycle = true;
		else throw r.error(f.items[i], "unknown sensor '" + s + "': expected joint, contact, balance, time, body or cycle");
	}
}

bool read_yes_no(const FileReader& r, const Sexp& f) {
	std::string v = gp::atom_at(f, 1, r.source, "yes or no");
	if (f.items.size() != 2 || (v != "yes" && v != "no")) throw r.error(f, "expected (" + f.head() + " yes) or (" + f.head() + " no)");
	return v == "yes";
}

// (stability (sets STABLE UNSTABLE) (measure EXPR) (stable S) (unstable U))
void read_stability(const FileReader& r, const Sexp& f, CharacterSpec& c, const ConfigLookup& lookup_config) {
	StabilitySpec& st = c.stability;
	st.declared = true;
	std::vector<std::string> seen;
	const Sexp* measure = nullptr;
	bool has_stable = false, has_unstable = false;
	for (size_t i = 1; i < f.items.size(); i++) {
		const Sexp& e = f.items[i];
		r.once(seen, e);
		const std::string& h = e.head();
		if (h == "sets") {
			if (e.items.size() != 3) throw r.error(e, "(sets STABLE UNSTABLE) names two controller sets");
			for (int k = 0; k < 2; k++) {
				st.sets[k] = gp::atom_at(e, size_t(k + 1), r.source, "a set name");
				if (!is_set_name(st.sets[k])) throw r.error(e.items[size_t(k + 1)], "a set name is a plain word (letters, digits, - and _)");
			}
			if (st.sets[0] == st.sets[1]) throw r.error(e, "the two sets need different names");
		} else if (h == "measure") {
			if (e.items.size() != 2) throw r.error(e, "(measure EXPR) takes one expression");
			measure = &e.items[1];
		} else if (h == "stable" || h == "unstable") {
			double v;
			r.numbers(e, &v, 1);
			(h == "stable" ? st.stable : st.unstable) = v;
			(h == "stable" ? has_stable : has_unstable) = true;
		} else {
			throw r.error(e, "unknown field '" + h + "' in (stability ...): expected sets, measure, stable or unstable");
		}
	}
	if (!measure || !has_stable || !has_unstable)
		throw r.error(f, "(stability ...) needs (measure EXPR), (stable S) and (unstable U)");
	if (st.stable == st.unstable) throw r.error(f, "(stable S) and (unstable U) must differ");
	std::vector<std::string> names;
	for (const BodySpec& b : c.bodies) names.push_back(b.name);
	ClipNames clip;
	if (c.mocap.declared) {
		std::vector<std::string> angle_names;
		for (const AngleSpec& a : c.angles) angle_names.push_back(a.name);
		clip.angles = c.mocap.track_names(angle_names);
		clip.root = c.mocap.root_body >= 0;
	}
	st.measure = compile_signal(*measure, r.source, names, lookup_config, BalanceBodies{c.main_body, c.feet},
	                            c.mocap.declared ? &clip : nullptr);
}

int angle_ref(const FileReader& r, const CharacterSpec& c, const Sexp& s) {
	if (s.is_atom())
		for (size_t i = 0; i < c.angles.size(); i++)
			if (c.angles[i].name == s.atom) return int(i);
	return -1;
}

// (symmetry (pair A B [SIGN]) ... (shift F)): A and B joint angles (SIGN 1
// or -1, default 1) or two bodies of (contact ...).
void read_symmetry(const FileReader& r, const Sexp& f, CharacterSpec& c) {
	SymmetrySpec& sym = c.symmetry;
	sym.declared = true;
	std::vector<int> used_angles, used_bodies;
	bool shifted = false;
	for (size_t i = 1; i < f.items.size(); i++) {
		const Sexp& e = f.items[i];
		const std::string& h = e.head();
		if (h == "shift") {
			if (shifted) throw r.error(e, "(shift F) given twice");
			shifted = true;
			r.numbers(e, &sym.shift, 1);
		} else if (h == "pair") {
			if (e.items.size() != 3 && e.items.size() != 4) throw r.error(e, "(pair A B [SIGN]) names two joint angles or two bodies");
			int a = angle_ref(r, c, e.items[1]), b = angle_ref(r, c, e.items[2]);
			if (a >= 0 && b >= 0) {
				double sign = 1;
				if (e.items.size() == 4) {
					sign = r.finite(e.items[3]);
					if (sign != 1 && sign != -1) throw r.error(e.items[3], "the sign of a pair is 1 or -1");
				}
				for (int k : {a, b})
					if (std::count(used_angles.begin(), used_angles.end(), k)) throw r.error(e, "joint angle '" + c.angles[size_t(k)].name + "' is in two pairs");
				if (a == b) throw r.error(e, "a pair needs two different joint angles");
				used_angles.push_back(a), used_angles.push_back(b);
				sym.angles.push_back({a, b, sign});
				continue;
			}
			if (e.items.size() == 4) throw r.error(e.items[3], "a pair of bodies takes no sign");
			int x = body_ref(r, c, e.items[1], false), y = body_ref(r, c, e.items[2], false);
			for (int k : {x, y}) {
				if (std::find(c.contact_bodies.begin(), c.contact_bodies.end(), k) == c.contact_bodies.end())
					throw r.error(e, "body '" + c.bodies[size_t(k)].name + "' is not in (contact ...): only contact bodies are mirrored");
				if (std::count(used_bodies.begin(), used_bodies.end(), k)) throw r.error(e, "body '" + c.bodies[size_t(k)].name + "' is in two pairs");
			}
			if (x == y) throw r.error(e, "a pair needs two different bodies");
			used_bodies.push_back(x), used_bodies.push_back(y);
			sym.bodies.push_back({x, y});
		} else {
			throw r.error(e, "unknown field '" + h + "' in (symmetry ...): expected pair or shift");
		}
	}
	if (sym.angles.empty()) throw r.error(f, "(symmetry ...) needs at least one (pair A B) of joint angles");
}

// (medium (density D) (linear K1) (quadratic K2) (surface Y))
void read_medium(const FileReader& r, const Sexp& f, CharacterSpec& c) {
	MediumSpec& m = c.medium;
	m.declared = true;
	std::vector<std::string> seen;
	for (size_t i = 1; i < f.items.size(); i++) {
		const Sexp& e = f.items[i];
		r.once(seen, e);
		const std::string& h = e.head();
		double v;
		if (h == "density" || h == "linear" || h == "quadratic") {
			r.numbers(e, &v, 1);
			if (h == "density" && !(v > 0 && v <= 1e9)) throw r.error(e.items[1], "the density of a medium must be above 0 and at most 1e9");
			if (h != "density" && !(v >= 0 && v <= 1e9)) throw r.error(e.items[1], "a drag coefficient must be from 0 to 1e9");
			(h == "density" ? m.density : h == "linear" ? m.linear : m.quadratic) = v;
		} else if (h == "surface") {
			if (e.items.size() != 2) throw r.error(e, "(surface Y) takes 1 number, or infinite");
			v = r.number(e.items[1]);
			if (std::isfinite(v) && std::fabs(v) > kWorldReach)
				throw r.error(e.items[1], "(surface ...): " + e.items[1].atom + " lies outside the world (beyond 10000 from the origin)");
			if (v == -kInf) throw r.error(e.items[1], "the surface must be a height or infinite");
			m.surface = v;
		} else {
			throw r.error(e, "unknown field '" + h + "' in (medium ...): expected density, linear, quadratic or surface");
		}
	}
}

std::string stem(const std::string& path) {
	size_t slash = path.find_last_of('/');
	std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
	size_t dot = base.rfind(".sx");
	return dot != std::string::npos && dot + 3 == base.size() ? base.substr(0, dot) : base;
}

}  // namespace

CharacterSpec parse_character(const Sexp& root, const std::string& source, const ConfigLookup& lookup_config) {
	FileReader r{source};
	if (root.head() != "character") throw r.error(root, "expected (character ...)");
	CharacterSpec c;
	c.source = source;
	c.name = stem(source);
	const Sexp *fitness = nullptr, *main = nullptr, *feet = nullptr, *sensors = nullptr, *stability = nullptr,
	           *symmetry = nullptr, *mocap = nullptr;
	std::vector<std::string> seen;
	bool has_contact = false;
	for (size_t i = 1; i < root.items.size(); i++) {
		const Sexp& f = root.items[i];
		if (!f.is_list || f.items.empty() || !f.items[0].is_atom()) throw r.error(f, "expected a (field ...) list");
		const std::string& h = f.head();
		bool repeatable = h == "box" || h == "sphere" || h == "hinge" || h == "universal" || h == "ball";
		if (!repeatable) r.once(seen, f);
		if (h == "name") {
			c.name = gp::atom_at(f, 1, r.source, "a name");
		} else if (h == "box" || h == "sphere") {
			BodySpec b = read_body(r, f);
			if (b.name == "world") throw r.error(f.items[1], "'world' is reserved for joints fixed to the world");
			if (c.body_index(b.name) >= 0) throw r.error(f.items[1], "duplicate body name '" + b.name + "'");
			if (!c.joints.empty()) throw r.error(f, "declare bodies before the joints");
			c.bodies.push_back(b);
		} else if (h == "hinge" || h == "universal" || h == "ball") {
			read_joint(r, f, c);
		} else if (h == "contact") {
			c.contact_bodies = body_list(r, c, f);
			has_contact = true;
		} else if (h == "feet") {
			feet = &f;
			c.feet = body_list(r, c, f);
		} else if (h == "main") {
			main = &f;
			if (f.items.size() != 2) throw r.error(f, "(main BODY) names one body");
			c.main_body = body_ref(r, c, f.items[1], false);
		} else if (h == "self-collide") {
			c.self_collide = read_yes_no(r, f);
		} else if (h == "controllers") {
			read_controllers(r, f, c);
		} else if (h == "sensors") {
			sensors = &f;
		} else if (h == "cycle") {
			double p;
			if (f.items.size() != 2 || !f.items[1].is_atom() || !gp::parse_number(f.items[1].atom, p) || !(p > 0) ||
			    !std::isfinite(p))
				throw r.error(f, "expected (cycle PERIOD), a period in seconds > 0");
			c.cycle_period = p;
		} else if (h == "fitness") {
			fitness = &f;
		} else if (h == "stability") {
			stability = &f;
		} else if (h == "symmetry") {
			symmetry = &f;
		} else if (h == "medium") {
			read_medium(r, f, c);
		} else if (h == "mocap") {
			mocap = &f;
		} else {
			throw r.error(f, "unknown field '" + h + "' in (character ...): expected name, box, sphere, hinge, universal, ball, "
			                 "contact, feet, main, self-collide, controllers, sensors, cycle, stability, symmetry, medium, mocap or fitness");
		}
	}
	if (c.bodies.empty()) throw r.error(root, "a character needs at least one (box ...) or (sphere ...)");
	if (!main) c.main_body = 0;
	if (sensors) read_sensors(r, *sensors, c);
	else c.sense_balance = feet != nullptr;
	if (c.sense_balance && c.feet.empty())
		throw r.error(sensors ? *sensors : root, "the balance sensor needs (feet BODY ...)");
	if (c.sense_contact && !has_contact) c.sense_contact = false;
	if (c.layout == Layout::PerJoint && c.angles.empty()) throw r.error(root, "(controllers per-joint) needs at least one joint");

	double max_steps = 1000;
	lookup_config("maxSteps", max_steps);
	std::vector<std::string> names;
	for (const BodySpec& b : c.bodies) names.push_back(b.name);
	// A clip to follow, read before the fitness that may score it.
	ClipNames clip;
	if (mocap) {
		std::vector<std::string> angle_names;
		for (const AngleSpec& a : c.angles) angle_names.push_back(a.name);
		c.mocap = parse_mocap(*mocap, source, angle_names, names);
		clip.angles = c.mocap.track_names(angle_names);
		clip.root = c.mocap.root_body >= 0;
	}
	// The fitness compiler walks expressions recursively: deeper nesting than
	// any fitness needs is refused where it starts.
	if (fitness)
		if (const Sexp* deep = gp::deeper_than(*fitness, kMaxFitnessDepth))
			throw r.error(*deep, "fitness expression nested more than " + std::to_string(kMaxFitnessDepth) +
			                         " lists deep");
	c.fitness = fitness ? parse_fitness(*fitness, source, names, lookup_config, long(max_steps),
	                                    BalanceBodies{c.main_body, c.feet}, mocap ? &clip : nullptr)
	                    : default_fitness(c.main_body, long(max_steps));
	if (stability) read_stability(r, *stability, c, lookup_config);
	if (symmetry) read_symmetry(r, *symmetry, c);
	return c;
}

}  // namespace sim
