// Joint angles in the project's own code (lib/sim/joint_angle.cc): the same
// bits as ODE's dJointGetHingeAngle and dJointGetUniversalAngle1/2, and as
// their rates, for hinges and universal joints on many axes, over random
// body states (any relative rotation, so every case of the cross frame's
// quaternion is met) and over the states of a stepped world, where the
// joints hold.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include <ode/ode.h>

#include "gp/libm.hpp"
#include "gp/rng.hpp"
#include "sim/joint_angle.hpp"
#include "sim/world.hpp"

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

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

// Compares every angle of the joint and its rate with ODE's; counts the
// angles compared.
long compare(const sim::JointAngles& a, dJointID j, bool universal) {
	if (!universal) {
		EXPECT_TRUE(same_bits(dJointGetHingeAngleRate(j), a.rate(0))) << "hinge rate";
		double ode = dJointGetHingeAngle(j), ours = a.hinge();
		EXPECT_TRUE(same_bits(ode, ours)) << "hinge: ODE " << ode << ", ours " << ours;
		return 1;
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
	for (int joint = 0; joint < 40; joint++) {
		bool universal = joint % 2 == 1;
		double dir[3], dir2[3];
		Pair p = make_pair(rng, universal, dir, dir2);
		sim::JointAngles a(p.joint, dir, universal ? dir2 : nullptr);
		ASSERT_TRUE(a.available());
		for (int state = 0; state < 500; state++) {
			place(rng, p.b1);
			place(rng, p.b2);
			compared += compare(a, p.joint, universal);
		}
		dWorldDestroy(p.world);
	}
	EXPECT_EQ(compared, 20 * 500 * 3);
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
