// Joint angles read from the bodies' orientations in the project's own
// code.  A ball joint's are the Euler angles of its angular motor (ODE's
// computeEulerAngles), from its bodies as they are now.  A hinge's and a
// universal joint's are the operations of ODE 0.16's dJointGetHingeAngle
// and dJointGetUniversalAngle1/2, one for one and in the same order, so that
// they give the same bits (tests/unit/test_sim_joint_angle.cc compares them
// with ODE's over random body states).  ODE's getters each cost a few calls
// (quaternion products, the cross frame of a universal joint, its axes in
// the world twice for the two angles); inlined here, a step's sensing costs
// less.  The joint's constants (its axes in the bodies' frames, the
// relative rotations at attachment) are taken once, the way ODE sets them.
//
// The step loop reads its angles two at a time, in the two lanes of SSE2
// registers: a universal joint's two angles (universal_lanes), two hinges
// (HingePair), each lane the same operations as the one-by-one getters and
// gp::atan2_2 for their atan2s, so the same bits.  A step's sensing was
// mostly the latency of these chains of square roots and divisions, one
// angle after another; two to a register, two chains cost about one.  And
// two registers' chains, written stage by stage side by side, overlap in the
// processor: two universal joints (universal_two), two pairs of hinges
// (HingePair::angles_two), or a biped's hips, knees and ankles, all eight
// angles with their atan2s together (universals_and_hinges, gp::atan2_8).
// Where the CPU has AVX, those eight go four to a register, in two
// registers (universals_and_hinges_four, gp::atan2_8_avx): the same
// operations in each lane, half the instructions and about a fifth of
// sensing's cycles fewer (what is left is mostly the chain of a universal
// joint's square roots and divisions).
// A ball joint's angles and the body sensors' go through an AngleBatch,
// which takes their atan2s together.
#pragma once
#include <ode/ode.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <vector>

namespace sim {

// The atan2s of a step's angles, gathered, taken together, and each made
// into its angle and stored where its getter was told.
class AngleBatch {
public:
	// What the angle is of the atan2 a: a itself, or -a.
	enum Finish : unsigned char { Plain, Negated };
	void add(double y, double x, double* out, Finish finish) {
		y_.push_back(y), x_.push_back(x), out_.push_back(out), finish_.push_back(finish);
	}
	// Stores every angle added since the last run, and empties the batch
	// (most steps: empty, no ball joint and no body sensor).
	void run() {
		if (!out_.empty()) run_all();
	}
	size_t size() const { return out_.size(); }

private:
	void run_all();
	void clear() { y_.clear(), x_.clear(), out_.clear(), finish_.clear(); }
	std::vector<double> y_, x_, a_;
	std::vector<double*> out_;
	std::vector<Finish> finish_;
};

class HingePair;

class JointAngles {
public:
	// Takes a hinge's or a universal joint's constants from its bodies as
	// they are now (as the joint's axes were last set): `dir` the hinge's
	// axis, or the universal joint's first; `dir2` its second (null for a
	// hinge).  A joint attached to the world (ODE reverses those) is left
	// to ODE's getters: available() is false.
	JointAngles(dJointID joint, const double* dir, const double* dir2);
	JointAngles() = default;
	// A ball joint's: its angular motor's axis 0 `dir0`, fixed in body b1,
	// and axis 2 `dir2`, fixed in b2 (either body null for the world).
	static JointAngles ball(dBodyID b1, dBodyID b2, const double* dir0, const double* dir2);
	bool available() const { return fast_; }
	// A hinge's angle, as dJointGetHingeAngle gives it.
	double hinge() const;
	// A universal joint's angles, as dJointGetUniversalAngle1 and 2 give
	// them; only those asked for (a non-null out) are worked out.
	void universal(double* angle1, double* angle2) const;
	// A ball joint's Euler angles about its axes 0, 1 and 2; only those
	// asked for (a non-null out) are worked out.
	void euler(double* angle0, double* angle1, double* angle2) const;
	// universal(), both angles at once in two lanes (the same bits).
	void universal_lanes(double* angle1, double* angle2) const;
	// universal_lanes of two available() joints at once: j's angles 1 and 2
	// into out[0] and out[1], k's into out[2] and out[3] (null: not wanted);
	// false, nothing stored, where a cross frame vanishes.
	static bool universal_two(const JointAngles& j, const JointAngles& k, double* const out[4]);
	// universal_two of j and k and HingePair::angles_two of p and q at once
	// (a biped's hips, knees and ankles): out[0 .. 3] as universal_two's,
	// out[4 .. 7] as angles_two's; false, nothing stored, where a cross frame
	// vanishes.
	// With AVX (gp::have_avx()), in its four-lane registers: j's and k's
	// lanes in one, the hinges' in another (the same bits, half the
	// instructions); `lanes` Two keeps to SSE2's two.
	enum Lanes { Best, Two, Four };
	static bool universals_and_hinges(const JointAngles& j, const JointAngles& k, const HingePair& p, const HingePair& q,
	                                  double* const out[8], Lanes lanes = Best);
	// euler() as angles of the batch: each is in its out once batch.run()
	// has run.
	void euler(AngleBatch& batch, double* angle0, double* angle1, double* angle2) const;
	// How fast axis 0 or 1 turns, as dJointGetHingeAngleRate or
	// dJointGetUniversalAngle1Rate / 2Rate give it: the axis in the world
	// (body 1's for a hinge and a universal joint's first, body 2's for its
	// second; dMultiply0_331), dotted with each body's angular velocity
	// (dCalcVectorDot3).  Inline: a servo's control reads it every step.
	double rate(int axis) const {
		if (!fast_) return ode_rate(axis);
		const double* r = axis == 0 ? r1_ : r2_;
		const double* v = axis == 0 ? axis1_ : axis2_;
		const double ax[3] = {r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[4] * v[0] + r[5] * v[1] + r[6] * v[2],
		                      r[8] * v[0] + r[9] * v[1] + r[10] * v[2]};
		double x = ax[0] * w1_[0] + ax[1] * w1_[1] + ax[2] * w1_[2];
		x -= ax[0] * w2_[0] + ax[1] * w2_[1] + ax[2] * w2_[2];
		return x;
	}
	// rate()'s operands for an axis: the rotation it is turned by, the axis
	// in that body's frame and the two bodies' angular velocities; false
	// where rate() asks ODE (not available()).  For World::rates, which
	// works two rates at once.
	bool rate_operands(int axis, const double*& r, const double*& v, const double*& w1, const double*& w2) const {
		r = axis == 0 ? r1_ : r2_, v = axis == 0 ? axis1_ : axis2_, w1 = w1_, w2 = w2_;
		return fast_;
	}

private:
	double universal_angle(int axis, const double* ax1, const double* ax2) const;
	double ode_rate(int axis) const;  // ODE's getter's
	bool universal_pair(const double* ax1, const double* ax2, double* angle1, double* angle2) const;
#if defined(__SSE2__)
	void universal_axes(__m128d* a) const;
	void universal_atan2_operands(const __m128d* cross, __m128d* y, __m128d* x) const;
	static bool cross_frames_two(const JointAngles& j, const JointAngles& k, __m128d cross[2][4]);
#endif
	static bool universals_and_hinges_two(const JointAngles& j, const JointAngles& k, const HingePair& p, const HingePair& q,
	                                      double* const out[8]);
	static bool universals_and_hinges_four(const JointAngles& j, const JointAngles& k, const HingePair& p, const HingePair& q,
	                                       double* const out[8]);
	void euler_operands(const bool* ask, double* y, double* x) const;

	dJointID joint_ = nullptr;
	bool universal_ = false, fast_ = false;
	const double *q1_ = nullptr, *q2_ = nullptr;  // the bodies' quaternions (ODE keeps them in place)
	const double *r1_ = nullptr, *r2_ = nullptr;  // and rotations, 3 rows of 4
	const double *w1_ = nullptr, *w2_ = nullptr;  // and angular velocities
	double axis1_[3] = {0, 0, 0}, axis2_[3] = {0, 0, 0};  // in body 1's and body 2's frames
	// A ball joint's reference vectors: axis 2 at the start in body 1's
	// frame, axis 0 at the start in body 2's (axis1_ and axis2_ its axes 0 and 2).
	double ref1_[3] = {0, 0, 0}, ref2_[3] = {0, 0, 0};
	double qrel1_[4] = {1, 0, 0, 0}, qrel2_[4] = {1, 0, 0, 0};
	// A universal joint's constants as lanes (axis 1's lane 0, axis 2's
	// lane 1): axis1_ and axis2_, qrel1_ and qrel2_.
	double lane_axis_[3][2] = {}, lane_qrel_[4][2] = {};
	friend class HingePair;
};

// Two hinges' angles at once, each in a lane of SSE2 registers: hinge()'s
// operations in each, so the same bits.  Both hinges available(); a lone
// hinge can be paired with itself.
class HingePair {
public:
	HingePair(const JointAngles& a, const JointAngles& b);
	// Each hinge's angle into its out (null: not wanted).
	void angles(double* angle_a, double* angle_b) const;
	// angles() of two pairs at once: p's into out[0] and out[1], q's into
	// out[2] and out[3].
	static void angles_two(const HingePair& p, const HingePair& q, double* const out[4]);

private:
#if defined(__SSE2__)
	void operands(__m128d* body1, __m128d* body2, __m128d* attach, __m128d* axis) const;
	void atan2_operands(__m128d* y, __m128d* x) const;
#endif
	friend class JointAngles;
	const double *q1_[2], *q2_[2];  // each hinge's bodies' quaternions
	double qrel_[4][2], axis_[3][2];  // their constants, as lanes
};

}  // namespace sim
