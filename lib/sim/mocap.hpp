// Motion capture targets: a character's (mocap ...) form, mapping the
// channels of a BVH clip (bvh.hpp) to the character's joint angles and a
// body to the clip's root.  The fitness reads how closely a motion follows
// the clip ((clip-error), (clip-distance)), controllers read the clip's
// angle for the coming step ((clip ANGLE)), and traces carry the clip's
// skeleton as a second figure.  See gp-character(5).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "gp/sexpr.hpp"
#include "sim/bvh.hpp"
#include "sim/trace.hpp"

namespace sim {

// One joint angle following one channel: target = sign × channel + offset.
struct MocapTrack {
	int angle = 0;         // index into the character's angles
	int joint = 0;         // the clip's joint
	size_t channel = 0;    // index within a frame
	double sign = 1;
	double offset = 0;     // degrees
};

struct MocapSpec {
	bool declared = false;
	std::string clip_path;                 // as resolved from the character file
	std::shared_ptr<const BvhClip> clip;
	double scale = 1;                      // clip lengths to character lengths
	int root_body = -1;                    // the body following the root; -1 none
	int root_joint = 0;                    // the clip joint it follows
	double show[3] = {3, 0, 0};            // where the clip's figure is drawn, from the character
	std::vector<MocapTrack> tracks;        // in declaration order

	// Per step from 0 to steps, the tracks' targets (radians) and the
	// root's target position; filled by prepare().
	long steps = -1;
	double dt = 0.01;
	std::vector<double> angle_targets;     // (steps + 1) × tracks
	std::vector<double> root_targets;      // (steps + 1) × 3
	double root_start[3] = {0, 0, 0};      // the root body's starting position
	double clip_start[3] = {0, 0, 0};      // the clip root's place at time 0, scaled

	// Samples the clip at every step of a test (step k at time k × dt);
	// root_start is the root body's starting position.
	void prepare(double step_size, long max_steps, const double* start);
	double angle_target(size_t track, long step) const {
		return angle_targets[size_t(clamp_step(step)) * tracks.size() + track];
	}
	const double* root_target(long step) const { return &root_targets[size_t(clamp_step(step)) * 3]; }
	// The track that drives a character angle, or -1.
	int track_of(int angle) const;
	// The names the expression compiler needs: tracked angles, in order.
	std::vector<std::string> track_names(const std::vector<std::string>& angle_names) const;

	// The clip's skeleton as shapes (a thin box per bone, named clip:JOINT)
	// and its poses at time t, placed beside the character by `show`.
	std::vector<Shape> figure_shapes() const;
	void figure_poses(double t, std::vector<Pose>& out) const;

private:
	long clamp_step(long s) const { return s < 0 ? 0 : s > steps ? steps : s; }
};

// Reads (mocap (clip FILE) (scale S) (root BODY JOINT) (angle ANGLE JOINT
// CHANNEL [SIGN [OFFSET]]) ... (show X Y Z)); FILE is relative to the
// character file's directory.  Throws gp::InputError at the offending place
// (in the BVH file for a malformed clip).
MocapSpec parse_mocap(const gp::Sexp& form, const std::string& source, const std::vector<std::string>& angle_names,
                      const std::vector<std::string>& body_names);

}  // namespace sim
