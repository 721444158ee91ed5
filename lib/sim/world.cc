#include "sim/world.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <string>

#include "gp/libm.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sim {

static const double kInf = std::numeric_limits<double>::infinity();
WorldSettings::WorldSettings() : max_correcting_vel(kInf), mu(kInf) {}

WorldSettings WorldSettings::from_config(const gp::Config& cfg) {
	WorldSettings w;
	auto num = [&cfg](const char* key, double& out) {
		if (cfg.has(key)) out = cfg.number(key);
	};
	num("stepSize", w.step_size);
	num("worldGravity", w.gravity);
	num("worldCFM", w.cfm);
	num("worldERP", w.erp);
	num("worldSurfaceLayer", w.surface_layer);
	num("worldMCVel", w.max_correcting_vel);
	num("cSoftCFM", w.soft_cfm);
	num("cSoftERP", w.soft_erp);
	num("cMu", w.mu);
	num("cBounce", w.bounce);
	num("cBounceVel", w.bounce_vel);
	if (cfg.has("worldStepper")) {
		std::string s = cfg.str("worldStepper");
		if (s == "quick") w.quick = true;
		else if (s != "step") throw gp::InputError("config", 0, 0, "worldStepper must be 'step' or 'quick', not '" + s + "'");
	}
	return w;
}

// ODE's messages go to standard error as "tool: ode: ...", never to the
// stream on standard output.
static void log_ode(const char* kind, int num, const char* msg, va_list ap) {
	char text[512];
	vsnprintf(text, sizeof text, msg, ap);
	std::fprintf(stderr, "%s: ode: %s%s\n", program_invocation_short_name, kind, text);
}
// ODE reports a contact problem its solver could not solve exactly as
// "LCP internal error" and carries on with an approximate solution; each one
// is counted for the thread (ode_lcp_messages) so a replay can tell.
static thread_local long lcp_messages = 0;
long ode_lcp_messages() { return lcp_messages; }
static void ode_message(int num, const char* msg, va_list ap) {
	if (num == d_ERR_LCP) lcp_messages++;
	log_ode("", num, msg, ap);
}
// ODE aborts the process after an internal error, which a degenerate world
// (constraint force mixing of 0, a vanishing step) can provoke mid-step with
// no way back into a consistent world: stop here instead, with status 1
// rather than a core dump, and say what to look at.
static void ode_debug(int num, const char* msg, va_list ap) {
	log_ode("internal error: ", num, msg, ap);
	std::fprintf(stderr, "%s: the simulation broke down inside ODE; check the world settings "
	             "(worldCFM, worldERP, stepSize) and the character's masses\n", program_invocation_short_name);
	std::fflush(stderr);
	std::_Exit(1);
}
static void ode_error(int num, const char* msg, va_list ap) { log_ode("error: ", num, msg, ap); }

void init_ode_for_thread() {
	static std::once_flag once;
	std::call_once(once, [] {
		dSetMessageHandler(ode_message);
		dSetDebugHandler(ode_debug);
		dSetErrorHandler(ode_error);
		dInitODE2(0);
	});
	dAllocateODEDataForThread(dAllocateMaskAll);
}

World::World(const CharacterSpec& character, const WorldSettings& settings) : spec_(character), settings_(settings) {
	init_ode_for_thread();
	if (!gp::deterministic_maths) std::abort();  // links ODE's atan2, sincos ... to ours (gp/libm.hpp)
	world_ = dWorldCreate();
	// ODE's default stepping machinery is one object shared by every world;
	// a world stepped in its own thread needs its own.
	threading_ = dThreadingAllocateSelfThreadedImplementation();
	dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_), threading_);
	dWorldSetGravity(world_, 0, settings.gravity, 0);
	dWorldSetCFM(world_, settings.cfm);
	dWorldSetERP(world_, settings.erp);
	dWorldSetContactSurfaceLayer(world_, settings.surface_layer);
	dWorldSetContactMaxCorrectingVel(world_, std::isfinite(settings.max_correcting_vel) ? settings.max_correcting_vel : dInfinity);
	dWorldSetQuickStepNumIterations(world_, settings.quick_iterations);
	space_ = dSimpleSpaceCreate(nullptr);
	contacts_ = dJointGroupCreate(0);
	ground_ = dCreatePlane(space_, 0, 1, 0, 0);
	dGeomSetData(ground_, nullptr);

	for (size_t i = 0; i < spec_.bodies.size(); i++) {
		const BodySpec& b = spec_.bodies[i];
		dBodyID body = dBodyCreate(world_);
		dMass m;
		dGeomID g;
		if (b.sphere) {
			if (b.mass > 0) dMassSetSphereTotal(&m, b.mass, b.size[0]);
			else dMassSetSphere(&m, b.density, b.size[0]);
			g = dCreateSphere(space_, b.size[0]);
		} else {
			if (b.mass > 0) dMassSetBoxTotal(&m, b.mass, b.size[0], b.size[1], b.size[2]);
			else dMassSetBox(&m, b.density, b.size[0], b.size[1], b.size[2]);
			g = dCreateBox(space_, b.size[0], b.size[1], b.size[2]);
		}
		dBodySetMass(body, &m);
		dGeomSetBody(g, body);
		// Geom data is the body index plus one, so the ground (null) differs.
		dGeomSetData(g, reinterpret_cast<void*>(intptr_t(i + 1)));
		bodies_.push_back(body);
		positions_.push_back(dBodyGetPosition(body));
		geoms_.push_back(g);
		states_.push_back(BodyState{dBodyGetPosition(body), dBodyGetAngularVel(body)});
	}
	touching_.assign(bodies_.size(), 0);
	// Joints take their zero angles from the poses at attachment.
	reset();

	for (const JointSpec& j : spec_.joints) {
		dBodyID b1 = j.body1 < 0 ? nullptr : bodies_[size_t(j.body1)];
		dBodyID b2 = j.body2 < 0 ? nullptr : bodies_[size_t(j.body2)];
		const AngleSpec& a = spec_.angles[size_t(j.first_angle)];
		dJointID joint;
		dJointID motor = nullptr;
		if (j.ball) {
			const AngleSpec* a = &spec_.angles[size_t(j.first_angle)];
			joint = dJointCreateBall(world_, nullptr);
			dJointAttach(joint, b1, b2);
			dJointSetBallAnchor(joint, j.anchor[0], j.anchor[1], j.anchor[2]);
			// The angles: an angular motor in Euler mode, axis 0 fixed in the
			// first body, axis 2 in the second, axis 1 their cross product.
			motor = dJointCreateAMotor(world_, nullptr);
			dJointAttach(motor, b1, b2);
			dJointSetAMotorMode(motor, dAMotorEuler);
			dJointSetAMotorNumAxes(motor, 3);
			dJointSetAMotorAxis(motor, 0, 1, a[0].dir[0], a[0].dir[1], a[0].dir[2]);
			dJointSetAMotorAxis(motor, 2, 2, a[2].dir[0], a[2].dir[1], a[2].dir[2]);
			static const int hi[3] = {dParamHiStop, dParamHiStop2, dParamHiStop3};
			static const int lo[3] = {dParamLoStop, dParamLoStop2, dParamLoStop3};
			static const int fudge[3] = {dParamFudgeFactor, dParamFudgeFactor2, dParamFudgeFactor3};
			for (int k = 0; k < 3; k++) {
				if (std::isfinite(a[k].hi)) dJointSetAMotorParam(motor, hi[k], a[k].hi);
				if (std::isfinite(a[k].lo)) dJointSetAMotorParam(motor, lo[k], a[k].lo);
				if (a[k].motor) dJointSetAMotorParam(motor, fudge[k], 0);
			}
		} else if (j.universal) {
			const AngleSpec& a2 = spec_.angles[size_t(j.first_angle + 1)];
			joint = dJointCreateUniversal(world_, nullptr);
			dJointAttach(joint, b1, b2);
			dJointSetUniversalAnchor(joint, j.anchor[0], j.anchor[1], j.anchor[2]);
			// ODE starts a universal joint with axes x and y and checks them as
			// each is set: set first the one that cannot be parallel to the other's start.
			if (std::fabs(a.dir[1]) > 0.5 && std::fabs(a2.dir[0]) > 0.5) {
				// Each meets the other's start (y then x): park the second on z first.
				dJointSetUniversalAxis2(joint, 0, 0, 1);
				dJointSetUniversalAxis1(joint, a.dir[0], a.dir[1], a.dir[2]);
				dJointSetUniversalAxis2(joint, a2.dir[0], a2.dir[1], a2.dir[2]);
			} else if (std::fabs(a.dir[1]) > 0.5) {
				dJointSetUniversalAxis2(joint, a2.dir[0], a2.dir[1], a2.dir[2]);
				dJointSetUniversalAxis1(joint, a.dir[0], a.dir[1], a.dir[2]);
			} else {
				dJointSetUniversalAxis1(joint, a.dir[0], a.dir[1], a.dir[2]);
				dJointSetUniversalAxis2(joint, a2.dir[0], a2.dir[1], a2.dir[2]);
			}
			// Set the high stop first: ODE ignores a low stop above the current high one.
			if (std::isfinite(a.hi)) dJointSetUniversalParam(joint, dParamHiStop, a.hi);
			if (std::isfinite(a.lo)) dJointSetUniversalParam(joint, dParamLoStop, a.lo);
			if (std::isfinite(a2.hi)) dJointSetUniversalParam(joint, dParamHiStop2, a2.hi);
			if (std::isfinite(a2.lo)) dJointSetUniversalParam(joint, dParamLoStop2, a2.lo);
			// A motor at a stop: ODE's fudge factor (1 by default) makes it jump off.
			if (a.motor) dJointSetUniversalParam(joint, dParamFudgeFactor, 0);
			if (a2.motor) dJointSetUniversalParam(joint, dParamFudgeFactor2, 0);
		} else {
			joint = dJointCreateHinge(world_, nullptr);
			dJointAttach(joint, b1, b2);
			dJointSetHingeAnchor(joint, j.anchor[0], j.anchor[1], j.anchor[2]);
			dJointSetHingeAxis(joint, a.dir[0], a.dir[1], a.dir[2]);
			if (std::isfinite(a.hi)) dJointSetHingeParam(joint, dParamHiStop, a.hi);
			if (std::isfinite(a.lo)) dJointSetHingeParam(joint, dParamLoStop, a.lo);
			if (a.motor) dJointSetHingeParam(joint, dParamFudgeFactor, 0);
		}
		joints_.push_back(joint);
		amotors_.push_back(motor);
		if (j.ball) joint_angles_.push_back(JointAngles::ball(b1, b2, a.dir, spec_.angles[size_t(j.first_angle + 2)].dir));
		else joint_angles_.emplace_back(joint, a.dir, j.universal ? spec_.angles[size_t(j.first_angle + 1)].dir : nullptr);
	}
	for (const AngleSpec& a : spec_.angles) rate_of_.push_back(RateOf{amotors_[size_t(a.joint)], a.joint, a.axis});
	int lone = -1;  // a hinge waiting for its pair
	for (size_t k = 0; k < spec_.joints.size(); k++) {
		const JointSpec& j = spec_.joints[k];
		if (j.universal) {
			universals_.push_back(int(k));
			continue;
		}
		if (j.ball || !joint_angles_[k].available()) {
			other_joints_.push_back(int(k));
			continue;
		}
		if (lone < 0) {
			lone = int(k);
			continue;
		}
		const JointSpec& first = spec_.joints[size_t(lone)];
		hinge_pairs_.push_back(Hinges{HingePair(joint_angles_[size_t(lone)], joint_angles_[k]), first.first_angle, j.first_angle});
		lone = -1;
	}
	if (lone >= 0) {
		const JointAngles& h = joint_angles_[size_t(lone)];
		const int a = spec_.joints[size_t(lone)].first_angle;
		hinge_pairs_.push_back(Hinges{HingePair(h, h), a, a});
	}
}

World::~World() {
	dJointGroupDestroy(contacts_);
	dSpaceDestroy(space_);  // destroys its geoms too
	dWorldDestroy(world_);  // and the bodies and joints
	dThreadingFreeImplementation(threading_);
}

// ODE moves a geom to the front of its space whenever the geom's body moves,
// and a simple space collides pairs in list order; the order of the contact
// joints then decides how the stepper orders its rows.  So a world stepped
// before has its geoms in another order than a new one, and scores can
// drift apart.  Putting them back in the order of a new world makes every
// test start from the same state, whatever ran in this world before.
void World::restore_collision_order() {
	for (dGeomID g : geoms_) dSpaceRemove(space_, g);
	dSpaceRemove(space_, ground_);
	dSpaceAdd(space_, ground_);
	for (dGeomID g : geoms_) dSpaceAdd(space_, g);
}

void World::reset(const Start& start) {
	dJointGroupEmpty(contacts_);
	restore_collision_order();
	// Motors off until the first step drives them.
	for (const AngleSpec& a : spec_.angles)
		if (a.motor && size_t(a.joint) < joints_.size()) set_motor(a.joint, a.axis, 0, 0);
	for (size_t i = 0; i < bodies_.size(); i++) {
		const BodySpec& b = spec_.bodies[i];
		dBodyID body = bodies_[i];
		dBodySetPosition(body, b.pos[0], b.pos[1], b.pos[2]);
		dQuaternion q = {b.quat[0], b.quat[1], b.quat[2], b.quat[3]};
		dBodySetQuaternion(body, q);
		dBodySetLinearVel(body, 0, 0, 0);
		dBodySetAngularVel(body, 0, 0, 0);
		dBodySetForce(body, 0, 0, 0);
		dBodySetTorque(body, 0, 0, 0);
		dBodyEnable(body);
		touching_[i] = 0;
	}
	if (start.tilt_angle != 0) tilt(start.tilt_heading, start.tilt_angle);
	for (const Start::Velocity& v : start.velocities) dBodySetLinearVel(bodies_[size_t(v.body)], v.v[0], v.v[1], v.v[2]);
}

// The lowest point of any body: box corners and sphere bottoms.
double World::lowest_point() const {
	double low = kInf;
	for (size_t i = 0; i < bodies_.size(); i++) {
		const BodySpec& b = spec_.bodies[i];
		const dReal* p = dBodyGetPosition(bodies_[i]);
		const dReal* r = dBodyGetRotation(bodies_[i]);
		// Row 1 of the rotation holds the world-y part of each local axis.
		double reach = b.sphere ? b.size[0]
		                        : 0.5 * (std::fabs(r[4]) * b.size[0] + std::fabs(r[5]) * b.size[1] + std::fabs(r[6]) * b.size[2]);
		low = std::min(low, p[1] - reach);
	}
	return low;
}

// Leans the whole character as one rigid piece, so its joints keep their
// angles: the top moves toward the heading (0 = +z, 90 = +x), about the
// ground point below the main body, then the character is lifted or lowered
// so that its lowest point is where it was at rest.
void World::tilt(double heading_degrees, double angle_degrees) {
	const double kPi = 3.14159265358979323846;
	double rest_low = lowest_point();
	double h = heading_degrees * kPi / 180, a = angle_degrees * kPi / 180;
	const dReal* m = dBodyGetPosition(bodies_[size_t(spec_.main_body)]);
	double pivot[3] = {m[0], 0, m[2]};
	dQuaternion q;
	dMatrix3 turn;
	// up x heading: the axis that tips +y toward the heading.
	dQFromAxisAndAngle(q, std::cos(h), 0, -std::sin(h), a);
	dQtoR(q, turn);
	for (dBodyID body : bodies_) {
		const dReal* p = dBodyGetPosition(body);
		dVector3 rel = {p[0] - pivot[0], p[1] - pivot[1], p[2] - pivot[2], 0}, moved;
		dMultiply0_331(moved, turn, rel);
		dBodySetPosition(body, pivot[0] + moved[0], pivot[1] + moved[1], pivot[2] + moved[2]);
		dQuaternion now, turned;
		const dReal* old = dBodyGetQuaternion(body);
		for (int k = 0; k < 4; k++) now[k] = old[k];
		dQMultiply0(turned, q, now);
		dBodySetQuaternion(body, turned);
	}
	double lift = rest_low - lowest_point();
	for (dBodyID body : bodies_) {
		const dReal* p = dBodyGetPosition(body);
		dBodySetPosition(body, p[0], p[1] + lift, p[2]);
	}
}

void World::near_callback(void* data, dGeomID a, dGeomID b) { static_cast<World*>(data)->collide_pair(a, b); }

void World::collide_pair(dGeomID a, dGeomID b) {
	dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
	if (ba && bb && (!spec_.self_collide || dAreConnectedExcluding(ba, bb, dJointTypeContact))) return;
	const int kMaxContacts = 8;
	dContact contact[kMaxContacts];
	int n = dCollide(a, b, kMaxContacts, &contact[0].geom, sizeof(dContact));
	if (n == 0) return;
	// Ground contact of every body, for (touches BODY) in fitness
	// expressions; the contact sensor reads those of its bodies.
	intptr_t ia = intptr_t(dGeomGetData(a)), ib = intptr_t(dGeomGetData(b));
	if (ia == 0) touching_[size_t(ib - 1)] = 1;
	if (ib == 0) touching_[size_t(ia - 1)] = 1;
	for (int i = 0; i < n; i++) {
		dSurfaceParameters& s = contact[i].surface;
		s.mode = dContactSoftERP | dContactSoftCFM | (settings_.bounce > 0 ? dContactBounce : 0);
		s.mu = std::isfinite(settings_.mu) ? settings_.mu : dInfinity;
		s.soft_erp = settings_.soft_erp;
		s.soft_cfm = settings_.soft_cfm;
		s.bounce = settings_.bounce;
		s.bounce_vel = settings_.bounce_vel;
		dJointID c = dJointCreateContact(world_, contacts_, &contact[i]);
		dJointAttach(c, ba, bb);
	}
}

// Buoyancy and drag of the medium (gp-character(5), medium), from the state
// before the step, body by body in file order and face by face in a fixed
// order, so the forces are the same bytes wherever the world is stepped.
void World::apply_medium() {
	const MediumSpec& m = spec_.medium;
	if (!m.declared) return;
	const double g = -settings_.gravity;  // buoyancy acts against gravity
	const double half_rho = 0.5 * m.density;
	for (size_t i = 0; i < bodies_.size(); i++) {
		const BodySpec& b = spec_.bodies[i];
		dBodyID body = bodies_[i];
		const dReal* p = dBodyGetPosition(body);
		const dReal* r = dBodyGetRotation(body);
		double mass = this->mass(int(i));
		// The submerged fraction, from the body's vertical reach: exact for
		// a body wholly in or out of the fluid, linear in between.
		double reach = b.sphere ? b.size[0]
		                        : 0.5 * (std::fabs(r[4]) * b.size[0] + std::fabs(r[5]) * b.size[1] + std::fabs(r[6]) * b.size[2]);
		double wet = 1;
		if (std::isfinite(m.surface)) wet = std::min(1.0, std::max(0.0, (m.surface - (p[1] - reach)) / (2 * reach)));
		if (wet <= 0) continue;
		const double kPi = 3.14159265358979323846;
		double volume = b.sphere ? 4.0 / 3.0 * kPi * b.size[0] * b.size[0] * b.size[0] : b.size[0] * b.size[1] * b.size[2];
		dBodyAddForce(body, 0, m.density * g * volume * wet, 0);
		if (m.linear == 0 && m.quadratic == 0) continue;
		// A drag never does more in a step than stop what it acts on.
		double stop = mass / settings_.step_size;
		if (b.sphere) {
			const dReal* v = dBodyGetLinearVel(body);
			double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
			if (!(speed > 0)) continue;
			double area = kPi * b.size[0] * b.size[0] * wet;
			double f = std::min(area * (m.linear * speed + half_rho * m.quadratic * speed * speed), stop * speed);
			dBodyAddForce(body, -f * v[0] / speed, -f * v[1] / speed, -f * v[2] / speed);
			continue;
		}
		for (int k = 0; k < 3; k++) {
			double area = b.size[(k + 1) % 3] * b.size[(k + 2) % 3];
			double axis[3] = {r[k], r[4 + k], r[8 + k]};  // local axis k in the world
			for (double sign : {1.0, -1.0}) {
				double n[3] = {sign * axis[0], sign * axis[1], sign * axis[2]};
				double c[3] = {p[0] + 0.5 * b.size[k] * n[0], p[1] + 0.5 * b.size[k] * n[1], p[2] + 0.5 * b.size[k] * n[2]};
				if (c[1] >= m.surface) continue;  // a face out of the fluid
				dVector3 v;
				dBodyGetPointVel(body, c[0], c[1], c[2], v);
				double u = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
				if (!(u > 0)) continue;  // moving away from the fluid ahead of it
				double f = std::min(area * (m.linear * u + half_rho * m.quadratic * u * u), stop * u);
				dBodyAddForceAtPos(body, -f * n[0], -f * n[1], -f * n[2], c[0], c[1], c[2]);
			}
		}
	}
}

void World::step() {
	// Checked here too: a call that returns at once costs a cache line of
	// code a step, which ODE's step then fetches again.
	if (spec_.medium.declared) apply_medium();
	std::fill(touching_.begin(), touching_.end(), 0);
	dSpaceCollide(space_, this, &World::near_callback);
	if (settings_.quick) dWorldQuickStep(world_, settings_.step_size);
	else dWorldStep(world_, settings_.step_size);
	dJointGroupEmpty(contacts_);
}

// The angles of joint k whose flags are set in used, into out (both from
// the joint's first angle): a universal joint's two and a ball joint's three
// from one look at the joint.
void World::joint_angles(size_t k, const char* used, double* out) const {
	const JointSpec& js = spec_.joints[k];
	const JointAngles& ja = joint_angles_[k];
	auto asked = [&](int x) { return used[x] ? out + x : nullptr; };
	if (js.ball) ja.euler(asked(0), asked(1), asked(2));
	else if (js.universal) ja.universal(asked(0), asked(1));
	else if (used[0]) out[0] = ja.hinge();
}

double World::angle(int angle_index) const {
	const AngleSpec& a = spec_.angles[size_t(angle_index)];
	const char used[3] = {a.axis == 0, a.axis == 1, a.axis == 2};
	double out[3];
	joint_angles(size_t(a.joint), used, out);
	return out[a.axis];
}

// A pair of hinges costs what one does: it is read if either is used.  Two
// pairs of hinges, and two universal joints, are read at once, so that
// their chains of square roots and divisions overlap.
void World::plan_angles(const char* used, double* to, AnglePlan& plan) const {
	plan.reads.clear();
	using Read = AnglePlan::Read;
	long waiting = -1;  // the read with a place for another (reads move as the vector grows)
	for (size_t k = 0; k < hinge_pairs_.size(); k++) {
		const Hinges& h = hinge_pairs_[k];
		const bool a = used[h.angle_a], b = used[h.angle_b] && h.angle_b != h.angle_a;
		if (!a && !b) continue;
		double* const out[2] = {a ? to + h.angle_a : nullptr, b ? to + h.angle_b : nullptr};
		if (waiting >= 0) {
			Read& w = plan.reads[size_t(waiting)];
			w.kind = AnglePlan::TwoHingePairs, w.b = int(k), w.out[2] = out[0], w.out[3] = out[1];
			waiting = -1;
			continue;
		}
		waiting = long(plan.reads.size());
		plan.reads.push_back(Read{AnglePlan::HingePair, int(k), -1, {out[0], out[1], nullptr, nullptr}, -1, -1});
	}
	waiting = -1;
	for (int k : universals_) {
		const int first = spec_.joints[size_t(k)].first_angle;
		if (!used[first] && !used[first + 1]) continue;
		double* const out[2] = {used[first] ? to + first : nullptr, used[first + 1] ? to + first + 1 : nullptr};
		const bool available = joint_angles_[size_t(k)].available();
		if (waiting >= 0 && available) {
			Read& w = plan.reads[size_t(waiting)];
			w.kind = AnglePlan::TwoUniversals, w.b = k, w.out[2] = out[0], w.out[3] = out[1];
			waiting = -1;
			continue;
		}
		if (available) waiting = long(plan.reads.size());
		plan.reads.push_back(Read{AnglePlan::Universal, k, -1, {out[0], out[1], nullptr, nullptr}, -1, -1});
	}
	for (int k : other_joints_) {
		const int first = spec_.joints[size_t(k)].first_angle, n = spec_.joints[size_t(k)].ball ? 3 : 1;
		Read r{AnglePlan::Joint, k, -1, {nullptr, nullptr, nullptr, nullptr}, -1, -1};
		bool any = false;
		for (int x = 0; x < n; x++) r.out[x] = used[first + x] ? to + first + x : nullptr, any |= used[first + x] != 0;
		if (any) plan.reads.push_back(r);
	}
	// Two universal joints and two pairs of hinges (a biped's legs): all
	// eight at once, the hinges' work beside the universal joints' chains.
	auto find = [&plan](AnglePlan::Kind kind) {
		for (size_t i = 0; i < plan.reads.size(); i++)
			if (plan.reads[i].kind == kind) return long(i);
		return -1L;
	};
	const long u = find(AnglePlan::TwoUniversals), h = find(AnglePlan::TwoHingePairs);
	if (u >= 0 && h >= 0) {
		Read& r = plan.reads[size_t(u)];
		const Read& hinges = plan.reads[size_t(h)];
		r.kind = AnglePlan::TwoUniversalsTwoHingePairs, r.c = hinges.a, r.d = hinges.b;
		for (int x = 0; x < 4; x++) r.out[4 + x] = hinges.out[x];
		plan.reads.erase(plan.reads.begin() + h);
	}
}

void World::angles(const AnglePlan& plan, AngleBatch& batch) const {
	for (const AnglePlan::Read& r : plan.reads) {
		double* const* to = r.out;
		switch (r.kind) {
		case AnglePlan::TwoHingePairs:
			HingePair::angles_two(hinge_pairs_[size_t(r.a)].pair, hinge_pairs_[size_t(r.b)].pair, to);
			break;
		case AnglePlan::HingePair:
			hinge_pairs_[size_t(r.a)].pair.angles(to[0], to[1]);
			break;
		case AnglePlan::TwoUniversals: {
			const JointAngles &j = joint_angles_[size_t(r.a)], &k = joint_angles_[size_t(r.b)];
			if (JointAngles::universal_two(j, k, to)) break;
			// A cross frame vanishes: each on its own, which sees to it.
			j.universal_lanes(to[0], to[1]);
			k.universal_lanes(to[2], to[3]);
			break;
		}
		case AnglePlan::Universal:
			joint_angles_[size_t(r.a)].universal_lanes(to[0], to[1]);
			break;
		case AnglePlan::TwoUniversalsTwoHingePairs: {
			const JointAngles &j = joint_angles_[size_t(r.a)], &k = joint_angles_[size_t(r.b)];
			const HingePair &p = hinge_pairs_[size_t(r.c)].pair, &q = hinge_pairs_[size_t(r.d)].pair;
			if (JointAngles::universals_and_hinges(j, k, p, q, to)) break;
			j.universal_lanes(to[0], to[1]);
			k.universal_lanes(to[2], to[3]);
			HingePair::angles_two(p, q, to + 4);
			break;
		}
		case AnglePlan::Joint: {
			const JointAngles& ja = joint_angles_[size_t(r.a)];
			if (spec_.joints[size_t(r.a)].ball) ja.euler(batch, to[0], to[1], to[2]);
			else *to[0] = ja.hinge();  // a hinge ODE's getter reads
			break;
		}
		}
	}
}

void World::angles(double* out, const char* used, AngleBatch& batch) const {
	AnglePlan plan;
	plan_angles(used, out, plan);
	angles(plan, batch);
}

void World::add_torques(const double* torques) {
	for (size_t k = 0; k < spec_.joints.size(); k++) {
		const JointSpec& j = spec_.joints[k];
		const double* t = torques + j.first_angle;
		const AngleSpec* a = &spec_.angles[size_t(j.first_angle)];
		if (j.ball) {
			for (int x = 0; x < 3; x++)
				if (a[x].motor) set_motor(int(k), x, t[x], a[x].torque);
			dJointAddAMotorTorques(amotors_[k], a[0].motor ? 0 : t[0], a[1].motor ? 0 : t[1], a[2].motor ? 0 : t[2]);
		} else if (j.universal) {
			if (a[0].motor) set_motor(int(k), 0, t[0], a[0].torque);
			if (a[1].motor) set_motor(int(k), 1, t[1], a[1].torque);
			if (!a[0].motor || !a[1].motor)
				dJointAddUniversalTorques(joints_[k], a[0].motor ? 0 : t[0], a[1].motor ? 0 : t[1]);
		} else if (a[0].motor) {
			set_motor(int(k), 0, t[0], a[0].torque);
		} else {
			dJointAddHingeTorque(joints_[k], t[0]);
		}
	}
}

void World::set_motor(int joint, int axis, double speed, double torque) {
	dJointID j = joints_[size_t(joint)];
	const JointSpec& js = spec_.joints[size_t(joint)];
	// ODE swaps the bodies of a joint attached to the world first, and its
	// motor then turns the other way to the angle it reports.
	if (js.body1 < 0) speed = -speed;
	if (js.ball) {
		static const int vel[3] = {dParamVel, dParamVel2, dParamVel3};
		static const int fmax[3] = {dParamFMax, dParamFMax2, dParamFMax3};
		dJointSetAMotorParam(amotors_[size_t(joint)], vel[axis], speed);
		dJointSetAMotorParam(amotors_[size_t(joint)], fmax[axis], torque);
	} else if (!js.universal) {
		dJointSetHingeParam(j, dParamVel, speed);
		dJointSetHingeParam(j, dParamFMax, torque);
	} else if (axis == 0) {
		dJointSetUniversalParam(j, dParamVel, speed);
		dJointSetUniversalParam(j, dParamFMax, torque);
	} else {
		dJointSetUniversalParam(j, dParamVel2, speed);
		dJointSetUniversalParam(j, dParamFMax2, torque);
	}
}

void World::add_force(int body, const double* force) { dBodyAddForce(bodies_[size_t(body)], force[0], force[1], force[2]); }

// Every body's checks, all taken (a step that passes takes them all
// anyway): no early way out to mispredict, and no call into ODE.
bool World::sane() const {
#if defined(__SSE2__)
	// Two checks to a register: |x| and |y| against the reach, then |z|
	// beside |v0 + v1 + v2| against the reach and infinity; a compare with
	// a NaN is false, as above.
	const __m128d sign = _mm_set1_pd(-0.0), reach = _mm_set1_pd(kWorldReach);
	const __m128d reach_inf = _mm_set_pd(kInf, kWorldReach);
	__m128d ok = _mm_castsi128_pd(_mm_set1_epi32(-1));
	for (const BodyState& b : states_) {
		const dReal *p = b.pos, *v = b.avel;
		const __m128d xy = _mm_andnot_pd(sign, _mm_loadu_pd(p));
		const __m128d zv = _mm_andnot_pd(sign, _mm_set_pd(v[0] + v[1] + v[2], p[2]));
		ok = _mm_and_pd(ok, _mm_and_pd(_mm_cmplt_pd(xy, reach), _mm_cmplt_pd(zv, reach_inf)));
	}
	return _mm_movemask_pd(ok) == 3;
#else
	bool ok = true;
	for (const BodyState& b : states_) {
		const dReal *p = b.pos, *v = b.avel;
		// !(|x| < reach) also catches NaN.
		ok &= (std::fabs(p[0]) < kWorldReach) & (std::fabs(p[1]) < kWorldReach) & (std::fabs(p[2]) < kWorldReach) &
		      std::isfinite(v[0] + v[1] + v[2]);
	}
	return ok;
#endif
}

const double* World::rotation(int body) const { return dBodyGetRotation(bodies_[size_t(body)]); }
const double* World::velocity(int body) const { return dBodyGetLinearVel(bodies_[size_t(body)]); }
const double* World::angular_velocity(int body) const { return dBodyGetAngularVel(bodies_[size_t(body)]); }

Pose World::pose(int body) const {
	Pose p;
	const dReal* x = dBodyGetPosition(bodies_[size_t(body)]);
	const dReal* q = dBodyGetQuaternion(bodies_[size_t(body)]);
	for (int k = 0; k < 3; k++) p.pos[k] = x[k];
	for (int k = 0; k < 4; k++) p.quat[k] = q[k];
	return p;
}

std::vector<int> World::collision_order() const {
	std::vector<int> order;
	for (int i = 0; i < dSpaceGetNumGeoms(space_); i++) order.push_back(int(intptr_t(dGeomGetData(dSpaceGetGeom(space_, i)))) - 1);
	return order;
}

double World::mass(int body) const {
	dMass m;
	dBodyGetMass(bodies_[size_t(body)], &m);
	return m.mass;
}

}  // namespace sim
