// The tests a fitness runs: each a scenario of pushes, a tilted start and
// bodies set moving, with numbers fixed or drawn at random per individual
// from the evaluation seed.  Read from the (test NAME ...) forms of a
// character's (fitness ...).  See gp-character(5).
#pragma once
#include <string>
#include <vector>

#include "gp/rng.hpp"
#include "gp/sexpr.hpp"

namespace sim {

// A number in a test, fixed or drawn uniformly from [lo, hi).
struct Draw {
	double lo = 0, hi = 0;
	bool random = false;
	double take(gp::Rng& rng) const { return random ? lo + (hi - lo) * rng.uniform() : lo; }
};

struct PushSpec {
	int body = 0;
	Draw at, force, duration, every;
	Draw dir[3];
	bool by_heading = false;  // direction from `heading` (degrees about y, 0 = +z, 90 = +x)
	Draw heading;
};

// A resolved push of one test: a force on a body for steps [at, at + duration),
// again every `every` steps when every > 0.
struct Push {
	int body;
	long at, duration, every;
	double force[3];
	bool active(long step) const {
		if (step < at) return false;
		return every > 0 ? (step - at) % every < duration : step < at + duration;
	}
};

// How a test starts away from the character's rest pose: the whole character
// tilted by `angle` degrees toward `heading` (about the ground point below its
// main body, lifted clear of the ground), and bodies set moving.
struct StartSpec {
	bool tilted = false;
	Draw heading, angle;
	struct Velocity {
		int body;
		Draw v[3];
	};
	std::vector<Velocity> velocities;
};

// A resolved start of one test.
struct Start {
	double tilt_heading = 0, tilt_angle = 0;  // degrees
	struct Velocity {
		int body;
		double v[3];
	};
	std::vector<Velocity> velocities;
	bool perturbed() const { return tilt_angle != 0 || !velocities.empty(); }
};

struct TestSpec {
	std::string name;
	std::vector<PushSpec> pushes;
	StartSpec start;
	// Draws this test's pushes; the same rng state gives the same pushes.
	std::vector<Push> draw(gp::Rng& rng) const;
	// Draws its start (after the pushes, from the same rng).
	Start draw_start(gp::Rng& rng) const;
};

// Reads (test NAME EVENT ...).  `bodies` are the character's body names, in index order.
TestSpec read_test(const gp::Sexp& s, const std::string& source, const std::vector<std::string>& bodies);

}  // namespace sim
