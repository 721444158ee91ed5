// A character as data: the bodies, joints, sensors and controller layout
// read from a `(character ...)` file.  Nothing here touches ODE; the world
// (world.hpp) is built from this description.
#pragma once
#include <string>
#include <vector>

#include "gp/sexpr.hpp"
#include "sim/fitness.hpp"
#include "sim/mocap.hpp"

namespace sim {

// How far from the origin the world reaches: a body beyond it has flown off
// (its individual fails), and no body, size or anchor may start beyond it.
constexpr double kWorldReach = 1e4;

struct BodySpec {
	std::string name;
	bool sphere = false;
	double size[3] = {1, 1, 1};  // box sides, or the radius in size[0]
	double density = 1;          // used when mass <= 0
	double mass = 0;
	double pos[3] = {0, 0, 0};
	double quat[4] = {1, 0, 0, 0};  // w x y z
};

// One degree of freedom: a hinge, one of the two axes of a universal joint
// or one of the three of a ball joint.
struct AngleSpec {
	std::string name;  // "knee.l", "hip.l.x"
	int joint = 0;     // index into CharacterSpec::joints
	int axis = 0;      // 0 or 1 within its joint
	double dir[3] = {1, 0, 0};
	double lo, hi;     // radians; +-inf when unlimited
	double torque;     // clamp magnitude; inf when unclamped
	// A servo: the controller gives a target angle (radians) and a PD
	// controller turns it into the torque kp (target - angle) - kd rate,
	// clamped to `torque` like any other.
	bool servo = false;
	double kp = 0, kd = 0;
	// A motor: the controller gives a target angle and ODE's joint motor,
	// solved with the other constraints of the step, turns the joint toward
	// it at the speed that would reach it in motor_time seconds, with no
	// more than `torque` (which must be finite).
	bool motor = false;
	double motor_time = 0;
};

struct JointSpec {
	std::string name;
	bool universal = false;
	// A ball joint: three angles (ODE's ball joint with an angular motor in
	// Euler mode): the first axis fixed in the first body, the third in the
	// second, the middle one perpendicular to both.
	bool ball = false;
	int angle_count() const { return ball ? 3 : universal ? 2 : 1; }
	int body1 = -1, body2 = -1;  // -1 is the world
	double anchor[3] = {0, 0, 0};
	int first_angle = 0;  // its angles are [first_angle, first_angle + angle_count())
};

enum class Layout { PerJoint, Single };

// How a blend (thesis 6.8) chooses between its two controller sets: a
// measure of the state at each step; at or below `stable` (on the stable
// side) the first set drives, past `unstable` the second, and in between the
// torques are interpolated linearly.
struct StabilitySpec {
	bool declared = false;
	std::string sets[2] = {"walk", "balance"};  // stable set first
	Expr measure;
	double stable = 0, unstable = 1;  // stable != unstable; either may be the larger

	// The weight of the second set for a measured value, in [0, 1]; a
	// non-finite measure counts as unstable.
	double weight(double measured) const;
};

// Left/right symmetry: the second angle of each pair has no controller of
// its own; it is driven by the first angle's controller evaluated on the
// mirrored state (paired joint angles and contacts swapped, balance x
// negated) with every oscillator shifted by `shift` of its period.  `sign`
// -1 mirrors an angle whose axis flips under the mirror (a hip's sideways axis).
struct SymmetrySpec {
	bool declared = false;
	double shift = 0.5;
	struct AnglePair {
		int first, second;
		double sign;
	};
	std::vector<AnglePair> angles;
	std::vector<std::pair<int, int>> bodies;  // contact bodies swapped by the mirror
	// True when angle a is the second of a pair (driven by its mirror).
	bool mirrored(int a) const;
	// The pair whose first angle is a (a tree of it runs both sides), or -1.
	int pair_of(int a) const;
};

// A fluid the character moves in (water): it fills the world below the
// height `surface` (all of it when infinite).  Each step every body feels
// buoyancy, density x |gravity| x its submerged volume, upward at its
// centre, and every face of a box moving into the fluid a drag against its
// normal of area x (linear u + 1/2 density quadratic u^2), u the face
// centre's speed along its outward normal; a sphere the same on its cross
// section, against its velocity.
struct MediumSpec {
	bool declared = false;
	double density = 1;
	double linear = 0, quadratic = 0;
	double surface;  // +inf when the fluid fills the world
	MediumSpec();
};

struct CharacterSpec {
	std::string name, source;
	std::vector<BodySpec> bodies;  // boxes and spheres in file order
	std::vector<JointSpec> joints;
	std::vector<AngleSpec> angles;
	std::vector<int> contact_bodies;  // bodies whose ground contact is sensed
	std::vector<int> feet;            // bodies averaged by the balance sensor
	int main_body = 0;
	bool self_collide = true;
	Layout layout = Layout::PerJoint;
	std::string single_name = "body";  // the controller's name in single mode
	bool sense_joint = true, sense_contact = true, sense_balance = false, sense_time = true;
	// (body pitch) ... of the main body: off unless (sensors ... body).
	bool sense_body = false;
	// (cycle sin) and (cycle cos), a clock of period cycle_period seconds
	// shared by every controller: off unless (sensors ... cycle).
	bool sense_cycle = false;
	double cycle_period = 1;
	FitnessSpec fitness;
	StabilitySpec stability;
	SymmetrySpec symmetry;
	MediumSpec medium;
	MocapSpec mocap;  // a clip to follow, when declared

	int body_index(const std::string& name) const;  // -1 when unknown
};

// Reads a `(character ...)` expression; throws gp::InputError at the
// offending place.  `lookup_config` resolves (config KEY) in the fitness.
CharacterSpec parse_character(const gp::Sexp& root, const std::string& source, const ConfigLookup& lookup_config);

}  // namespace sim
