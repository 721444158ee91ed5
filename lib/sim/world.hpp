// One ODE world holding one character, built once and reset for every test.
// Not shared between threads: each evaluator owns one.
#pragma once
#include <ode/ode.h>

#include <vector>

#include "gp/config.hpp"
#include "sim/character.hpp"
#include "sim/joint_angle.hpp"
#include "sim/trace.hpp"

namespace sim {

// The world and contact settings of the config (thesis appendix B.2).
struct WorldSettings {
	double step_size = 0.01;
	double gravity = -9.81;
	double cfm = 1e-5, erp = 0.2;
	double surface_layer = 0.001;
	double max_correcting_vel;  // infinite by default
	double soft_cfm = 0.001, soft_erp = 0.4;
	double mu;  // infinite by default
	double bounce = 0.05, bounce_vel = 0.5;
	bool quick = false;  // dWorldQuickStep instead of dWorldStep
	int quick_iterations = 20;

	WorldSettings();
	// Throws gp::InputError for an unknown worldStepper.
	static WorldSettings from_config(const gp::Config& cfg);
};

// Sets up ODE once per process (its message handlers too) and this thread's
// ODE data; safe to call from any thread, any number of times.
void init_ode_for_thread();
// How many "LCP internal error" messages ODE has sent from this thread.
long ode_lcp_messages();

class World {
public:
	World(const CharacterSpec& character, const WorldSettings& settings);
	~World();
	World(const World&) = delete;
	World& operator=(const World&) = delete;

	// Every body back to its starting pose, at rest, with no contacts; then
	// the test's start applied (a tilt of the whole character, velocities).
	void reset(const Start& start = Start());
	// Applies the medium's buoyancy and drag (when the character declares
	// one), collides, steps once and notes which bodies touch the ground.
	void step();
	// Adds the medium's forces on every body for the current state; step()
	// calls it first.
	void apply_medium();

	// The current angle of a degree of freedom, in radians.
	double angle(int angle_index) const;
	// The angles whose `used` flag is set, into out (in CharacterSpec::angles
	// order); the same values as angle(), two at a time (a universal joint's
	// two, two hinges).  A ball joint's are in out once batch.run() has run:
	// their atan2s are taken there, with any others the caller adds.  (A
	// plan, below, made for the one call: the step loop plans once.)
	void angles(double* out, const char* used, AngleBatch& batch) const;
	// Which reads angles() makes for one set of flags and one out (two
	// universal joints at once, two pairs of hinges, ...), worked out once
	// by plan_angles and then made by angles(plan, batch): the step loop's
	// flags and inputs are the same for a whole individual.
	struct AnglePlan {
		enum Kind : unsigned char { TwoHingePairs, HingePair, TwoUniversals, Universal, Joint, TwoUniversalsTwoHingePairs };
		struct Read {
			Kind kind;
			int a, b;        // hinge_pairs_ or joint indices
			double* out[8];  // where the angles go (null: not read)
			int c = -1, d = -1;  // and the hinge pairs of TwoUniversalsTwoHingePairs
		};
		std::vector<Read> reads;
	};
	void plan_angles(const char* used, double* out, AnglePlan& plan) const;
	void angles(const AnglePlan& plan, AngleBatch& batch) const;
	// How fast it turns, in radians per second: a ball joint's from its
	// angular motor, the others' JointAngles::rate.  Inline, as a servo's
	// control reads it every step.
	double angle_rate(int angle_index) const {
		const RateOf& r = rate_of_[size_t(angle_index)];
		return r.amotor ? dJointGetAMotorAngleRate(r.amotor, r.axis) : joint_angles_[size_t(r.joint)].rate(r.axis);
	}
	// Adds one torque per degree of freedom (in CharacterSpec::angles order);
	// for an angle with a (motor ...), its value is the motor's speed.
	void add_torques(const double* torques);
	// Drives one axis of a joint with its motor at `speed` (radians per
	// second), with at most `torque`; a torque of 0 leaves the joint free.
	void set_motor(int joint, int axis, double speed, double torque);
	void add_force(int body, const double* force);
	// Whether the body touched the ground in the last step.
	// Every body's ground contact is noted; the contact sensor offers only
	// those of (contact ...).
	bool touching(int body) const { return touching_[size_t(body)] != 0; }
	const char* touching_flags() const { return touching_.data(); }
	// False once the simulation has blown up: a non-finite or far-off body.
	bool sane() const;

	const double* position(int body) const { return positions_[size_t(body)]; }
	const double* rotation(int body) const;  // 3 rows of 4, as ODE
	const double* velocity(int body) const;          // of its centre, world frame
	const double* angular_velocity(int body) const;  // world frame, radians per second
	Pose pose(int body) const;
	double mass(int body) const;
	size_t body_count() const { return bodies_.size(); }
	const CharacterSpec& character() const { return spec_; }
	// Body index of each geom in the collision space's order (-1 the ground).
	std::vector<int> collision_order() const;

private:
	void restore_collision_order();
	void tilt(double heading_degrees, double angle_degrees);
	double lowest_point() const;
	static void near_callback(void* data, dGeomID a, dGeomID b);
	void collide_pair(dGeomID a, dGeomID b);

	const CharacterSpec& spec_;
	WorldSettings settings_;
	dWorldID world_ = nullptr;
	dThreadingImplementationID threading_ = nullptr;
	dSpaceID space_ = nullptr;
	dJointGroupID contacts_ = nullptr;
	dGeomID ground_ = nullptr;
	std::vector<dBodyID> bodies_;
	std::vector<dGeomID> geoms_;
	// Each body's position where ODE keeps it (in place for the body's
	// life): sensing reads the feet's every step, without a call each.
	std::vector<const double*> positions_;
	std::vector<dJointID> joints_;
	std::vector<dJointID> amotors_;  // a ball joint's angular motor, per joint (null for the others)
	std::vector<JointAngles> joint_angles_;  // per joint
	// The hinges read by ODE's getters' operations, two by two in joint
	// order (a lone last one with itself), and their angles' indices.
	struct Hinges {
		HingePair pair;
		int angle_a, angle_b;
	};
	std::vector<Hinges> hinge_pairs_;
	std::vector<int> universals_;  // the universal joints
	std::vector<int> other_joints_;  // the joints in neither
	// Per angle: its joint and axis, and the joint's angular motor (a ball
	// joint's; null for the others).
	struct RateOf {
		dJointID amotor;
		int joint, axis;
	};
	std::vector<RateOf> rate_of_;
	void joint_angles(size_t k, const char* used, double* out) const;
	std::vector<char> touching_;
	// Where ODE keeps each body's position and angular velocity (in place
	// for the life of the body): what sane() reads every step.
	struct BodyState {
		const dReal* pos;
		const dReal* avel;
	};
	std::vector<BodyState> states_;
};

}  // namespace sim
