// Joint angles in the project's own code (lib/sim/joint_angle.cc): the same
// bits as ODE's dJointGetHingeAngle and dJointGetUniversalAngle1/2, and as
// their rates, for hinges and universal joints on many axes, over random
// body states (any relative rotation, so every case of the cross frame's
// quaternion is met) and over the states of a stepped world, where the
// joints hold; and the same read two at a time in the lanes of SSE2
// registers (JointAngles::universal_lanes, HingePair), and two joints or
// pairs, or a biped's eight angles, at once (universal_two, angles_two,
// universals_and_hinges, in SSE2's two lanes and AVX's four), as the step
// loop reads them: in any lane, beside any other hinge.  The edges: hinges
// about half a turn (the fold at +-pi), a universal joint near gimbal lock
// and with its two axes one (the cross frame vanishes), joints at their
// attachment poses (an atan2 of a zero).  Four lanes against two: the
// same, and both false where a cross frame vanishes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <ode/ode.h>

#include "gp/libm.hpp"
#include "gp/rng.hpp"
#include "sim/joint_angle.hpp"
#include "sim/world.hpp"
#include "sim_fixture.hpp"

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The lane widths universals_and_hinges can take here: SSE2's two, and
// AVX's four where the CPU has AVX.
std::vector<sim::JointAngles::Lanes> lane_widths() {
	std::vector<sim::JointAngles::Lanes> v = {sim::JointAngles::Two};
	if (gp::have_avx()) v.push_back(sim::JointAngles::Four);
	return v;
}

// Two boxes joined at the origin, bodies at rest in their starting poses.
struct Pair {
	dWorldID world;
	dBodyID b1, b2;
	dJointID joint;
};

double uniform(gp::Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }

void random_unit(gp::Rng& rng, double* v) {
	double n;
	do {
		for (int k = 0; k < 3; k++) v[k] = uniform(rng, -1, 1);
		n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
	} while (n < 0.1 || n > 1);
	for (int k = 0; k < 3; k++) v[k] /= n;
}

void random_quaternion(gp::Rng& rng, double* q) {
	double n;
	do {
		for (int k = 0; k < 4; k++) q[k] = uniform(rng, -1, 1);
		n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
	} while (n < 0.1 || n > 1);
	for (int k = 0; k < 4; k++) q[k] /= n;
}

void place(gp::Rng& rng, dBodyID b) {
	dQuaternion q;
	random_quaternion(rng, q);
	dBodySetQuaternion(b, q);
	dBodySetPosition(b, uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, -3, 3));
	dBodySetAngularVel(b, uniform(rng, -10, 10), uniform(rng, -10, 10), uniform(rng, -10, 10));
}

Pair make_pair(gp::Rng& rng, bool universal, double* dir, double* dir2) {
	Pair p;
	p.world = dWorldCreate();
	p.b1 = dBodyCreate(p.world), p.b2 = dBodyCreate(p.world);
	// Starting poses anywhere: the joint's constants are relative to them.
	place(rng, p.b1);
	place(rng, p.b2);
	random_unit(rng, dir);
	if (universal) {
		// A second axis well away from the first, as a character's are.
		double c;
		do {
			random_unit(rng, dir2);
			c = dir[0] * dir2[0] + dir[1] * dir2[1] + dir[2] * dir2[2];
		} while (std::fabs(c) > 0.7);
		p.joint = dJointCreateUniversal(p.world, nullptr);
		dJointAttach(p.joint, p.b1, p.b2);
		dJointSetUniversalAnchor(p.joint, 0, 0, 0);
		dJointSetUniversalAxis1(p.joint, dir[0], dir[1], dir[2]);
		dJointSetUniversalAxis2(p.joint, dir2[0], dir2[1], dir2[2]);
	} else {
		p.joint = dJointCreateHinge(p.world, nullptr);
		dJointAttach(p.joint, p.b1, p.b2);
		dJointSetHingeAnchor(p.joint, 0, 0, 0);
		dJointSetHingeAxis(p.joint, dir[0], dir[1], dir[2]);
	}
	return p;
}

// A biped's legs for universals_and_hinges: two random universal joints and
// two pairs of random hinges, each joint in a world of its own, with their
// readers; place() turns every body anywhere, ode() is ODE's eight angles.
struct Legs {
	double dir[6][3], dir2[6][3];
	Pair u[2], h[4];
	std::vector<sim::JointAngles> readers;  // the universals', then the hinges'
	std::vector<sim::HingePair> pairs;

	explicit Legs(gp::Rng& rng)
	    : u{make_pair(rng, true, dir[0], dir2[0]), make_pair(rng, true, dir[1], dir2[1])},
	      h{make_pair(rng, false, dir[2], dir2[2]), make_pair(rng, false, dir[3], dir2[3]),
	        make_pair(rng, false, dir[4], dir2[4]), make_pair(rng, false, dir[5], dir2[5])} {
		readers.reserve(6);  // the pairs point at them
		readers.emplace_back(u[0].joint, dir[0], dir2[0]);
		readers.emplace_back(u[1].joint, dir[1], dir2[1]);
		for (int i = 0; i < 4; i++) readers.emplace_back(h[i].joint, dir[2 + i], nullptr);
		pairs.emplace_back(readers[2], readers[3]);
		pairs.emplace_back(readers[4], readers[5]);
	}
	Legs(const Legs&) = delete;
	Legs& operator=(const Legs&) = delete;
	~Legs() {
		for (Pair& x : u) dWorldDestroy(x.world);
		for (Pair& x : h) dWorldDestroy(x.world);
	}
	const sim::JointAngles& j() const { return readers[0]; }
	const sim::JointAngles& k() const { return readers[1]; }
	void place(gp::Rng& rng) {
		for (Pair& x : u) ::place(rng, x.b1), ::place(rng, x.b2);
		for (Pair& x : h) ::place(rng, x.b1), ::place(rng, x.b2);
	}
	bool read(double* const out[8], sim::JointAngles::Lanes lanes) const {
		return sim::JointAngles::universals_and_hinges(j(), k(), pairs[0], pairs[1], out, lanes);
	}
	void ode(double want[8]) const {
		for (int i = 0; i < 2; i++)
			want[2 * i] = dJointGetUniversalAngle1(u[i].joint), want[2 * i + 1] = dJointGetUniversalAngle2(u[i].joint);
		for (int i = 0; i < 4; i++) want[4 + i] = dJointGetHingeAngle(h[i].joint);
	}
};

// Compares every angle of the joint and its rate with ODE's, the angles
// read one by one and two at a time (a hinge in either lane of a pair,
// beside itself and beside another hinge); counts the angles compared.
long compare(const sim::JointAngles& a, dJointID j, bool universal, const sim::JointAngles* other = nullptr) {
	if (!universal) {
		EXPECT_TRUE(same_bits(dJointGetHingeAngleRate(j), a.rate(0))) << "hinge rate";
		const double ode = dJointGetHingeAngle(j), ours = a.hinge();
		EXPECT_TRUE(same_bits(ode, ours)) << "hinge: ODE " << ode << ", ours " << ours;
		double c[2] = {0, 0}, d[2] = {0, 0}, e = 0;
		sim::HingePair(a, a).angles(&c[0], &c[1]);
		sim::HingePair(a, a).angles(nullptr, &e);
		EXPECT_TRUE(same_bits(ode, c[0]) && same_bits(ode, c[1]) && same_bits(ode, e))
		    << "hinge: ODE " << ode << ", paired with itself " << c[0] << " " << c[1] << " " << e;
		// Two pairs at once (HingePair::angles_two): in each of the four lanes.
		const sim::HingePair self(a, a);
		double four[4] = {0, 0, 0, 0};
		double* const to[4] = {&four[0], &four[1], &four[2], &four[3]};
		if (other) {
			const sim::HingePair before(*other, a), after(a, *other);
			sim::HingePair::angles_two(before, after, to);
			EXPECT_TRUE(same_bits(ode, four[1]) && same_bits(ode, four[2]) && same_bits(other->hinge(), four[0]) &&
			            same_bits(other->hinge(), four[3]))
			    << "hinge in two pairs: ODE " << ode << ", " << four[1] << " " << four[2];
		} else {
			double* const some[4] = {nullptr, &four[1], &four[2], nullptr};
			sim::HingePair::angles_two(self, self, some);
			EXPECT_TRUE(same_bits(ode, four[1]) && same_bits(ode, four[2]) && four[0] == 0 && four[3] == 0)
			    << "hinge in two pairs, two asked for: ODE " << ode << ", " << four[1] << " " << four[2];
		}
		if (other) {
			const double o = other->hinge();
			sim::HingePair(*other, a).angles(&d[0], &d[1]);
			EXPECT_TRUE(same_bits(o, d[0]) && same_bits(ode, d[1])) << "hinge in lane 1: ODE " << ode << ", paired " << d[1];
			sim::HingePair(a, *other).angles(&d[0], &d[1]);
			EXPECT_TRUE(same_bits(ode, d[0]) && same_bits(o, d[1])) << "hinge in lane 0: ODE " << ode << ", paired " << d[0];
		}
		return 1;
	}
	double c1 = 0, c2 = 0, d1 = 0, d2 = 0;
	a.universal_lanes(&c1, &c2);
	a.universal_lanes(&d1, nullptr);
	a.universal_lanes(nullptr, &d2);
	EXPECT_TRUE(same_bits(dJointGetUniversalAngle1(j), c1) && same_bits(dJointGetUniversalAngle1(j), d1))
	    << "universal 1 in lanes: ODE " << dJointGetUniversalAngle1(j) << ", ours " << c1 << " " << d1;
	EXPECT_TRUE(same_bits(dJointGetUniversalAngle2(j), c2) && same_bits(dJointGetUniversalAngle2(j), d2))
	    << "universal 2 in lanes: ODE " << dJointGetUniversalAngle2(j) << ", ours " << c2 << " " << d2;
	// Two joints at once (universal_two: the joint beside itself), and with
	// two pairs of hinges (universals_and_hinges), every lane or some.
	const double u1 = dJointGetUniversalAngle1(j), u2 = dJointGetUniversalAngle2(j);
	double e[8] = {0, 0, 0, 0, 0, 0, 0, 0};
	double* const all[8] = {&e[0], &e[1], &e[2], &e[3], &e[4], &e[5], &e[6], &e[7]};
	if (sim::JointAngles::universal_two(a, a, all)) {
		EXPECT_TRUE(same_bits(u1, e[0]) && same_bits(u2, e[1]) && same_bits(u1, e[2]) && same_bits(u2, e[3]))
		    << "universal beside itself: ODE " << u1 << " " << u2 << ", ours " << e[0] << " " << e[1] << " " << e[2] << " " << e[3];
	} else {
		ADD_FAILURE() << "universal_two: a cross frame vanished";
	}
	if (other) {
		const sim::HingePair h(*other, *other);
		double* const some[8] = {nullptr, &e[1], &e[2], nullptr, &e[4], nullptr, nullptr, &e[7]};
		for (sim::JointAngles::Lanes lanes : lane_widths()) {
			std::fill(e, e + 8, 0.0);
			EXPECT_TRUE(sim::JointAngles::universals_and_hinges(a, a, h, h, some, lanes)) << "universals_and_hinges: no cross frame";
			const double o = other->hinge();
			EXPECT_TRUE(same_bits(u2, e[1]) && same_bits(u1, e[2]) && same_bits(o, e[4]) && same_bits(o, e[7]) && e[0] == 0 &&
			            e[3] == 0 && e[5] == 0 && e[6] == 0)
			    << "universal beside hinges in " << 2 * lanes << " lanes: ODE " << u1 << " " << u2 << ", ours " << e[1] << " " << e[2];
		}
	}
	EXPECT_TRUE(same_bits(dJointGetUniversalAngle1Rate(j), a.rate(0))) << "universal rate 1";
	EXPECT_TRUE(same_bits(dJointGetUniversalAngle2Rate(j), a.rate(1))) << "universal rate 2";
	double a1, a2, b1, b2;
	a.universal(&a1, &a2);
	a.universal(&b1, nullptr);
	a.universal(nullptr, &b2);
	double o1 = dJointGetUniversalAngle1(j), o2 = dJointGetUniversalAngle2(j);
	EXPECT_TRUE(same_bits(o1, a1) && same_bits(o1, b1)) << "universal 1: ODE " << o1 << ", ours " << a1 << " " << b1;
	EXPECT_TRUE(same_bits(o2, a2) && same_bits(o2, b2)) << "universal 2: ODE " << o2 << ", ours " << a2 << " " << b2;
	return 2;
}

TEST(SimJointAngle, SameBitsAsOdeOverRandomBodyStates) {
	ASSERT_TRUE(gp::deterministic_maths);  // ODE's atan2 is ours, as in the tools
	sim::init_ode_for_thread();
	gp::Rng rng(11, 0, "joint-angle", "random");
	long compared = 0;
	// A hinge of its own to pair the others with.
	double hdir[3], hdir2[3];
	Pair h = make_pair(rng, false, hdir, hdir2);
	sim::JointAngles other(h.joint, hdir, nullptr);
	for (int joint = 0; joint < 40; joint++) {
		bool universal = joint % 2 == 1;
		double dir[3], dir2[3];
		Pair p = make_pair(rng, universal, dir, dir2);
		sim::JointAngles a(p.joint, dir, universal ? dir2 : nullptr);
		ASSERT_TRUE(a.available());
		for (int state = 0; state < 500; state++) {
			place(rng, p.b1);
			place(rng, p.b2);
			compared += compare(a, p.joint, universal, state % 2 ? &other : nullptr);
		}
		dWorldDestroy(p.world);
	}
	dWorldDestroy(h.world);
	EXPECT_EQ(compared, 20 * 500 * 3);
}

// Two different universal joints at once (universal_two, and beside two
// different pairs of hinges in universals_and_hinges), over random body
// states: each register's cross frame, worked out stage by stage beside the
// other's, its own joint's, the bits of ODE's getters.
TEST(SimJointAngle, TwoDifferentUniversalJointsAtOnceAreOdes) {
	ASSERT_TRUE(gp::deterministic_maths);
	sim::init_ode_for_thread();
	gp::Rng rng(11, 0, "joint-angle", "two universals");
	long compared = 0;
	for (int round = 0; round < 20; round++) {
		Legs legs(rng);
		const sim::JointAngles &j = legs.j(), &k = legs.k();
		ASSERT_TRUE(j.available() && k.available());
		for (int state = 0; state < 500; state++) {
			legs.place(rng);
			double want[8];
			legs.ode(want);
			double e[8], f[8];
			double* const all_e[8] = {&e[0], &e[1], &e[2], &e[3], &e[4], &e[5], &e[6], &e[7]};
			double* const all_f[8] = {&f[0], &f[1], &f[2], &f[3], &f[4], &f[5], &f[6], &f[7]};
			ASSERT_TRUE(sim::JointAngles::universal_two(j, k, all_e));
			for (int l = 0; l < 4; l++)
				EXPECT_TRUE(same_bits(want[l], e[l])) << "universal_two lane " << l << ": ODE " << want[l] << ", ours " << e[l];
			for (sim::JointAngles::Lanes lanes : lane_widths()) {
				ASSERT_TRUE(legs.read(all_f, lanes));
				for (int l = 0; l < 8; l++)
					EXPECT_TRUE(same_bits(want[l], f[l]))
					    << "universals_and_hinges in " << 2 * lanes << " lanes, lane " << l << ": ODE " << want[l] << ", ours " << f[l];
			}
			compared += 8;
		}
	}
	EXPECT_EQ(compared, 20 * 500 * 8);
}

TEST(SimJointAngle, SameBitsAsOdeOverASteppedWorld) {
	sim::init_ode_for_thread();
	gp::Rng rng(11, 0, "joint-angle", "stepped");
	for (int joint = 0; joint < 20; joint++) {
		bool universal = joint % 2 == 1;
		double dir[3], dir2[3];
		Pair p = make_pair(rng, universal, dir, dir2);
		dMass m;
		dMassSetBox(&m, 1, 1, 2, 0.5);
		dBodySetMass(p.b1, &m);
		dBodySetMass(p.b2, &m);
		sim::JointAngles a(p.joint, dir, universal ? dir2 : nullptr);
		ASSERT_TRUE(a.available());
		// Spun and twisted: the joint turns through whole circles both ways.
		dBodySetAngularVel(p.b2, uniform(rng, -20, 20), uniform(rng, -20, 20), uniform(rng, -20, 20));
		for (int step = 0; step < 400; step++) {
			if (universal) dJointAddUniversalTorques(p.joint, uniform(rng, -5, 5), uniform(rng, -5, 5));
			else dJointAddHingeTorque(p.joint, uniform(rng, -5, 5));
			dWorldStep(p.world, 0.01);
			compare(a, p.joint, universal);
		}
		dWorldDestroy(p.world);
	}
}

// Body b turned from its pose q0 by `angle` about the unit world axis w.
void turn(dBodyID b, const dQuaternion q0, const double* w, double angle) {
	dQuaternion r, q;
	dQFromAxisAndAngle(r, w[0], w[1], w[2], angle);
	dQMultiply0(q, r, q0);
	dBodySetQuaternion(b, q);
}

// Angles about `base`: the base itself, a few units in the last place
// either side, and steps of every size up to a tenth of a radian.
std::vector<double> angles_about(double base) {
	std::vector<double> v;
	for (int k = -4; k <= 4; k++) v.push_back(base + k * 0x1p-51);
	for (int e = 1; e <= 52; e++)
		for (double s : {-1.0, 1.0}) v.push_back(base + s * 0.1 * std::ldexp(1, -e));
	return v;
}

// Hinges at their attachment poses (the relative rotation nearly or
// exactly none, an atan2 of a zero) and turned about half a turn either
// way, where the angle folds from pi to -pi.
TEST(SimJointAngle, HingesAtAttachmentAndAboutHalfATurn) {
	sim::init_ode_for_thread();
	gp::Rng rng(11, 0, "joint-angle", "half-turn");
	double odir[3], odir2[3];
	Pair h = make_pair(rng, false, odir, odir2);
	sim::JointAngles other(h.joint, odir, nullptr);
	long compared = 0, near_pi = 0, near_minus_pi = 0;
	for (int joint = 0; joint < 20; joint++) {
		double dir[3], dir2[3];
		Pair p = make_pair(rng, false, dir, dir2);
		sim::JointAngles a(p.joint, dir, nullptr);
		ASSERT_TRUE(a.available());
		compared += compare(a, p.joint, false, &other);
		dQuaternion q0;
		std::memcpy(q0, dBodyGetQuaternion(p.b2), sizeof q0);
		for (double base : {M_PI, -M_PI, 0.0, 2 * M_PI})
			for (double angle : angles_about(base)) {
				turn(p.b2, q0, dir, angle);
				compared += compare(a, p.joint, false, joint % 2 ? &other : nullptr);
				const double v = a.hinge();
				near_pi += v > 3.14, near_minus_pi += v < -3.14;
			}
		dWorldDestroy(p.world);
	}
	dWorldDestroy(h.world);
	EXPECT_GT(compared, 20 * 4 * 100);
	EXPECT_GT(near_pi, 100);  // both sides of the fold were met
	EXPECT_GT(near_minus_pi, 100);
}

// Universal joints at their attachment poses and turned until their
// axes (nearly) line up, either way round: the cross frame from two
// nearly parallel axes, one of them almost all lost to the other.
TEST(SimJointAngle, UniversalJointsNearGimbalLock) {
	sim::init_ode_for_thread();
	gp::Rng rng(11, 0, "joint-angle", "gimbal");
	double hdir[3], hdir2[3];
	Pair h = make_pair(rng, false, hdir, hdir2);
	const sim::JointAngles other(h.joint, hdir, nullptr);  // beside the universal joint in universals_and_hinges
	long compared = 0;
	for (int joint = 0; joint < 20; joint++) {
		double dir[3], dir2[3];
		Pair p = make_pair(rng, true, dir, dir2);
		sim::JointAngles a(p.joint, dir, dir2);
		ASSERT_TRUE(a.available());
		compared += compare(a, p.joint, true, &other);
		dQuaternion q0;
		std::memcpy(q0, dBodyGetQuaternion(p.b2), sizeof q0);
		// Axis 2 turned onto axis 1 (and onto its opposite) about their
		// common normal.
		double w[3] = {dir2[1] * dir[2] - dir2[2] * dir[1], dir2[2] * dir[0] - dir2[0] * dir[2], dir2[0] * dir[1] - dir2[1] * dir[0]};
		const double n = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
		for (double& v : w) v /= n;
		const double onto = std::acos(dir[0] * dir2[0] + dir[1] * dir2[1] + dir[2] * dir2[2]);
		for (double base : {onto, onto - M_PI})
			for (double angle : angles_about(base)) {
				turn(p.b2, q0, w, angle);
				compared += compare(a, p.joint, true, &other);
			}
		dWorldDestroy(p.world);
	}
	dWorldDestroy(h.world);
	EXPECT_EQ(compared, 20 * 2 * (1 + 2 * (9 + 104)));
}

// universals_and_hinges in AVX's four lanes against SSE2's two and ODE:
// random body states with random angles asked for (the others left as
// they were), the joints at their attachment poses (an atan2 of a zero in
// the hinges' lanes, which sends them to atan2 itself), and a universal
// joint whose axes are exactly one (its cross frame vanishes: both say so
// and store nothing).
TEST(SimJointAngle, FourLanesAreTwoLanes) {
	if (!gp::have_avx()) GTEST_SKIP() << "no AVX on this CPU";
	sim::init_ode_for_thread();
	gp::Rng rng(11, 0, "joint-angle", "four lanes");
	const auto Two = sim::JointAngles::Two, Four = sim::JointAngles::Four;
	long compared = 0;
	for (int round = 0; round < 20; round++) {
		Legs legs(rng);
		for (int state = 0; state < 500; state++) {
			if (state > 0) legs.place(rng);  // state 0: as attached
			double want[8];
			legs.ode(want);
			double two[8], four[8];
			double *to_two[8], *to_four[8];
			for (int l = 0; l < 8; l++) {
				const bool asked = state % 4 == 0 || rng.uniform() < 0.6;
				two[l] = four[l] = -99, to_two[l] = asked ? &two[l] : nullptr, to_four[l] = asked ? &four[l] : nullptr;
			}
			ASSERT_TRUE(legs.read(to_two, Two));
			ASSERT_TRUE(legs.read(to_four, Four));
			for (int l = 0; l < 8; l++) {
				if (!to_four[l]) {
					EXPECT_EQ(four[l], -99.0) << "lane " << l << " not asked for";
					continue;
				}
				EXPECT_TRUE(same_bits(want[l], four[l]) && same_bits(two[l], four[l]))
				    << "round " << round << " state " << state << " lane " << l << ": ODE " << want[l] << ", two lanes "
				    << two[l] << ", four " << four[l];
				compared++;
			}
		}
	}
	EXPECT_GT(compared, 20 * 500 * 4);

	// Axis 1 (1 0 0) in body 1, axis 2 (0 0 1) in body 2, both bodies
	// unturned at attachment; body 2 then turned by the quaternion (1/2
	// 1/2 1/2 1/2), whose rotation takes z exactly onto x.
	dWorldID w = dWorldCreate();
	dBodyID b1 = dBodyCreate(w), b2 = dBodyCreate(w), b3 = dBodyCreate(w);
	dJointID uj = dJointCreateUniversal(w, nullptr), hj = dJointCreateHinge(w, nullptr);
	dJointAttach(uj, b1, b2);
	dJointAttach(hj, b2, b3);
	const double x[3] = {1, 0, 0}, z[3] = {0, 0, 1};
	dJointSetUniversalAxis1(uj, x[0], x[1], x[2]);
	dJointSetUniversalAxis2(uj, z[0], z[1], z[2]);
	dJointSetHingeAxis(hj, x[0], x[1], x[2]);
	const sim::JointAngles a(uj, x, z), hinge(hj, x, nullptr);
	ASSERT_TRUE(a.available() && hinge.available());
	const sim::HingePair hp(hinge, hinge);
	const dQuaternion onto = {0.5, 0.5, 0.5, 0.5};
	dBodySetQuaternion(b2, onto);
	double e[8];
	std::fill(e, e + 8, -99.0);
	double* const all[8] = {&e[0], &e[1], &e[2], &e[3], &e[4], &e[5], &e[6], &e[7]};
	EXPECT_FALSE(sim::JointAngles::universals_and_hinges(a, a, hp, hp, all, Two));
	EXPECT_FALSE(sim::JointAngles::universals_and_hinges(a, a, hp, hp, all, Four));
	EXPECT_TRUE(std::all_of(e, e + 8, [](double v) { return v == -99.0; })) << "nothing stored where a cross frame vanishes";
	dWorldDestroy(w);
}

// A character's angles through World::angles and a batch (every angle, and
// random subsets, with the body sensors' kind of lanes among them) are
// World::angle's, one by one, over a stepped world: hinges (paired, and one
// alone), universal joints and ball joints.
TEST(SimJointAngle, BatchedWorldAnglesAreTheOneByOneAngles) {
	sim::init_ode_for_thread();
	gp::Rng rng(11, 0, "joint-angle", "world");
	std::vector<std::pair<std::string, std::unique_ptr<sim::CharacterProblem>>> problems;
	for (const char* name : {"biped-feet", "biped-walk-staged", "humanoid-walk", "creature", "creature-ball"})
		problems.emplace_back(name, load_shipped(name));
	// Three hinges: the last one is paired with itself.
	std::string text = shipped_text("biped-feet");
	const size_t at = text.find("  (hinge ankle.r");
	ASSERT_NE(at, std::string::npos);
	text.erase(at, text.find('\n', at) + 1 - at);
	problems.emplace_back("biped-feet without ankle.r", load_text(text));
	ASSERT_EQ(problems.back().second->character().angles.size(), 7u);
	for (auto& [name, p] : problems) {
		const sim::CharacterSpec& spec = p->character();
		sim::World w(spec, p->world_settings());
		w.reset();
		const size_t n = spec.angles.size();
		std::vector<double> torques(n), out(n), plain(3);
		std::vector<char> used(n);
		sim::AngleBatch batch;
		long compared = 0;
		for (int step = 0; step < 300; step++) {
			for (double& t : torques) t = uniform(rng, -40, 40);
			w.add_torques(torques.data());
			w.step();
			if (!w.sane()) break;
			for (size_t k = 0; k < n; k++) used[k] = step % 3 == 0 || rng.uniform() < 0.5;
			std::fill(out.begin(), out.end(), -99.0);
			batch.add(0.5, -2.0, &plain[0], sim::AngleBatch::Plain);
			w.angles(out.data(), used.data(), batch);
			batch.add(-3.0, 0.25, &plain[1], sim::AngleBatch::Negated);
			batch.run();
			EXPECT_TRUE(same_bits(plain[0], std::atan2(0.5, -2.0)) && same_bits(plain[1], -std::atan2(-3.0, 0.25)));
			for (size_t k = 0; k < n; k++) {
				if (!used[k]) {
					EXPECT_EQ(out[k], -99.0) << name << ": angle " << k << " not asked for";
					continue;
				}
				const double one = w.angle(int(k));
				EXPECT_TRUE(same_bits(out[k], one)) << name << " step " << step << " angle " << k << ": batched " << out[k] << ", one by one " << one;
				compared++;
			}
		}
		EXPECT_GT(compared, 100 * long(n)) << name;
	}
}

TEST(SimJointAngle, AJointOnTheWorldIsLeftToOde) {
	sim::init_ode_for_thread();
	dWorldID w = dWorldCreate();
	dBodyID b = dBodyCreate(w);
	dJointID j = dJointCreateHinge(w, nullptr);
	dJointAttach(j, nullptr, b);
	const double dir[3] = {0, 0, 1};
	dJointSetHingeAxis(j, dir[0], dir[1], dir[2]);
	sim::JointAngles a(j, dir, nullptr);
	EXPECT_FALSE(a.available());
	dQuaternion q = {std::cos(0.3), 0, 0, std::sin(0.3)};
	dBodySetQuaternion(b, q);
	EXPECT_TRUE(same_bits(a.hinge(), dJointGetHingeAngle(j)));
	dBodySetAngularVel(b, 0.5, -1, 2);
	EXPECT_TRUE(same_bits(a.rate(0), dJointGetHingeAngleRate(j)));
	EXPECT_NEAR(std::fabs(a.hinge()), 0.6, 1e-12);
	dWorldDestroy(w);
}

}  // namespace
