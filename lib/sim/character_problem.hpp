// Physically simulated characters as a GP problem: sensors and joint-set
// nodes in the node set, controllers driving an ODE world, and the fitness of
// the character file scoring the motion.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gp/jit.hpp"
#include "gp/problem.hpp"
#include "gp/program.hpp"
#include "sim/character.hpp"
#include "sim/trace.hpp"
#include "sim/world.hpp"

namespace sim {

// Reads a `(character ...)` file already parsed into `root`: the problem it
// describes, with the config's node switches and world settings applied.
// Throws gp::InputError on a bad file.
std::unique_ptr<gp::Problem> load_character(const gp::Sexp& root, const std::string& path, const gp::Config& cfg);

// One step as the controllers saw it, for tests and tools that watch a run.
struct StepView {
	int test;
	long step;
	const double* inputs;   // sensor slots (see CharacterProblem::input_names)
	const double* torques;  // applied, one per joint angle
	const World& world;     // the state after the step
	// A blend's stability measure before the step and the weight of its
	// second set (both 0 for a plain record).
	double measure, blend;
};
using StepObserver = std::function<void(const StepView&)>;

// The main body's motion as (body NAME) terminals (gp-nodes(7)): its lean
// forward and to the left and its turn to the left (radians), how fast it
// pitches forward and rolls to the left (radians per second), its velocity
// forward and to the left, and its height.
constexpr int body_sensor_count = 8;
extern const char* const body_sensor_names[body_sensor_count];
// Which of them the left/right mirror negates.
extern const bool body_sensor_mirrored[body_sensor_count];

class CharacterProblem : public gp::Problem, public TracingProblem {
public:
	CharacterProblem(CharacterSpec spec, WorldSettings world, long max_steps);

	const gp::NodeSet& nodes() const override { return nodes_; }
	gp::NodeSet& nodes() { return nodes_; }
	// The character's controllers; for a character that declares
	// (stability ...), both sets of them (walk:knee.l ... balance:knee.l ...),
	// so new individuals are blends.
	std::vector<std::string> controller_names() const override;
	// The controllers one set carries (knee.l ...).
	std::vector<std::string> base_controller_names() const;
	// A plain record's base controllers, or a blend's two sets of them.
	std::vector<std::string> record_controllers(const gp::Individual& ind) const override;
	bool controllers_by_record() const override { return true; }
	std::vector<std::string> term_names() const override { return spec_.fitness.term_names; }
	std::unique_ptr<gp::Evaluator> make_evaluator() const override;
	gp::Score trace(const gp::Individual& ind, const gp::EvalContext& ctx, Trace* trace) const override;

	const CharacterSpec& character() const { return spec_; }
	const WorldSettings& world_settings() const { return world_; }
	long max_steps() const { return max_steps_; }
	// Sensor slots, in order: joint angles, contacts, balance x and z, time.
	const std::vector<std::string>& input_names() const { return input_names_; }
	int contact_slot() const { return contact_slot_; }
	int balance_slot() const { return balance_slot_; }
	int time_slot() const { return time_slot_; }
	// The oscillators' clock in seconds; the next slot is their phase offset.
	int clock_slot() const { return clock_slot_; }
	// The clip's target of each tracked angle for the coming step, one slot
	// per track from here ((clip ANGLE)); -1 without a (mocap ...).
	int clip_slot() const { return clip_slot_; }
	// The main body's motion sensors ((body pitch) ...), body_sensor_count
	// slots from here in body_sensor_names order.
	int body_slot() const { return body_slot_; }
	// (cycle sin) and (cycle cos): two slots from here.
	int cycle_slot() const { return cycle_slot_; }

private:
	CharacterSpec spec_;
	WorldSettings world_;
	long max_steps_;
	gp::NodeSet nodes_;
	std::vector<std::string> input_names_;
	int contact_slot_ = -1, balance_slot_ = -1, time_slot_ = -1, clock_slot_ = -1, clip_slot_ = -1, body_slot_ = -1, cycle_slot_ = -1;
};

// Scores individuals in a world of its own; construct it in the thread that
// uses it (ODE keeps per-thread data).
class CharacterEvaluator : public gp::Evaluator {
public:
	explicit CharacterEvaluator(const CharacterProblem& problem);
	gp::Score evaluate(const gp::Individual& ind, const gp::EvalContext& ctx) override;
	// Scores and, when asked, records every step into *trace and shows it to *observer.
	gp::Score run(const gp::Individual& ind, const gp::EvalContext& ctx, Trace* trace, const StepObserver* observer);

	World& world() { return world_; }

private:
	enum class Outcome { Done, Exit, Fail };
	Outcome run_test(int test, const std::vector<Push>& pushes, const Start& start, double phi, long& steps,
	                 Trace* trace, const StepObserver* observer);
	void sense(long step);
	bool control();
	bool run_set(const std::vector<gp::Program>& trees, double* torques);
	bool finish_torques(double* torques);
	template <class Put>
	void mirror_each(Put put) const;
	void mirror_inputs();
	void pair_inputs();
	void make_mirror_moves();
	bool choose_trees(const gp::Individual& ind);

	const CharacterProblem& problem_;
	const CharacterSpec& spec_;
	World world_;
	FitnessTracker tracker_;
	// The controllers compiled for the step loop; the second set only for a blend.
	std::vector<gp::Program> trees_, unstable_trees_;
	gp::Jit jit_;  // their machine code, remade for each individual
	std::vector<const gp::Tree*> adfs_;  // find_trees' scratch: the individual's ADF bodies
	gp::Tree expanded_;                  // and a tree with its defined nodes expanded
	std::vector<std::string> base_names_;  // problem_.base_controller_names(), made once
	bool blending_ = false;
	double measure_ = 0, weight_ = 0;  // of the current step
	std::vector<double> inputs_, torques_, unstable_torques_, scratch_, terms_, term_sum_;
	std::vector<char> used_;  // sensor slots the trees read
	bool any_body_used_ = false;  // any of the body sensors' slots among them
	bool balance_used_ = false;   // either balance slot, with feet to balance on
	World::AnglePlan angle_plan_;  // the joint angles among them, as World::angles reads them
	struct ContactRead {
		int slot, body;
	};
	std::vector<ContactRead> contact_reads_;  // the contact slots among them
	AngleBatch angle_batch_;  // sense()'s atan2s, taken together
	std::vector<char> tree_read_, moved_;  // the slots the trees read themselves, those moved (scratch for run())
	std::vector<char> marks_;              // run()'s scratch: slots its scans of the nodes mark, and one more
	std::vector<double> mirrored_, mirror_out_;  // a symmetric character's mirrored inputs and outputs
	// Both sides' inputs side by side, as two-lane code reads them: pairs_[s]
	// holds inputs_[s], then mirrored_[s] (pair_inputs makes the slots the
	// trees read).
	std::vector<gp::Pair> pairs_;
	struct SignedMove {
		int to, from;
		double sign;
	};
	// mirrored_[to] = sign * inputs_[from]: paired slots swapped (contacts
	// with sign 1), negated ones moved onto themselves with sign -1.
	std::vector<SignedMove> mirror_moves_;
	// Of these, what mirror_inputs makes of the slots the individual's trees
	// read (run() decides once): the moves to them, the others copied.
	std::vector<SignedMove> mirror_reads_;
	std::vector<int> mirror_copies_;
	std::vector<int> tree_angle_;                 // the joint angle each per-joint tree drives
	std::vector<int> tree_pair_;                  // its pair in spec_.symmetry.angles, or -1
	bool clamp_only_ = false;                     // no servo, no motor: run_set only clamps
	struct TreeCall {
		double (*native)(const double* inputs);
		int angle;
	};
	// A paired tree's two-lane code: the angle it drives, then its mirror's.
	struct PairCall {
		gp::Pair (*native2)(const gp::Pair* in);
		int angle, mirror;
		double sign;
	};
	bool direct_ = false;          // control() calls the trees' machine code itself
	std::vector<TreeCall> calls_;  // then these
	std::vector<PairCall> pair_calls_;
	// finish_torques' angles by kind (from the character, once): the servos
	// two at a time, each lane an angle's constants, a lone last one in both.
	struct ServoLanes {
		int angle[2], rate[2];  // rate: in rates_
		double kp[2], kd[2], lo[2], hi[2];
	};
	std::vector<ServoLanes> servo_lanes_;
	World::RatePlan rate_plan_;  // the servos' rates, two lanes' angles at a time
	std::vector<double> rates_;
	std::vector<int> motor_angles_, torque_angles_;
	std::vector<double> clamp_lo_, clamp_hi_;     // each angle's torque range
	std::vector<double> clip_angles_;             // the tracked angles now, for (clip-error)
	void read_clip_angles();
};

}  // namespace sim
