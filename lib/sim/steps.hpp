// Counting steps: one foot's lift-off, flight and touch-down further
// forward, the two feet in turn.  The census's gait table (gait.hpp) and the
// fitness's (gait-steps A B) (fitness.hpp) count with this one rule, so a
// fitness can pay for exactly the steps the census counts.
#pragma once

namespace sim {

// What counts as a step.
struct StepRule {
	double min_stride = 0.5;  // a step lands at least this far forward (z) of where the foot lifted off
	int min_flight = 3;       // a step keeps the foot off the ground at least this many steps
};

// The steps of two feet: a lift-off, at least min_flight steps in the air
// while the other foot bears weight for at least half of them, and a
// touch-down at least min_stride further forward; a foot's step counts
// only after one of the other foot (or as the first).
class StepCounter {
public:
	// One simulation step: whether each foot touches the ground now and
	// where (z) it is.
	void observe(const bool touching[2], const double z[2], const StepRule& rule) {
		for (int k = 0; k < 2; k++) {
			Foot& f = foot_[k];
			if (!touching[k]) {
				if (f.down) f.down = false, f.air = 0, f.other_down = 0, f.lift_z = z[k];
				f.air++;
				if (touching[1 - k]) f.other_down++;
			} else if (!f.down) {
				f.down = true;
				if (f.air >= rule.min_flight && 2 * f.other_down >= f.air && z[k] - f.lift_z >= rule.min_stride &&
				    last_ != k) {
					steps_[k]++;
					last_ = k;
				}
			}
		}
	}
	int steps(int k) const { return steps_[k]; }
	int total() const { return steps_[0] + steps_[1]; }

private:
	struct Foot {
		bool down = true;  // the character starts standing
		long air = 0, other_down = 0;
		double lift_z = 0;
	};
	Foot foot_[2];
	int last_ = -1;  // the foot of the last step counted
	int steps_[2] = {0, 0};
};

}  // namespace sim
