// Recording a character's own motion as a motion-capture clip: the joint
// angles its (mocap ...) maps and its root body's place, written as frames
// of the hierarchy of the character's clip, so that a clip can be made from
// what the body itself did (and so can be done by it).  See gp-sim(1) --bvh.
#pragma once
#include <vector>

#include "gp/individual.hpp"
#include "gp/problem.hpp"
#include "sim/bvh.hpp"
#include "sim/character_problem.hpp"
#include "sim/world.hpp"

namespace sim {

// The rotation angles, in degrees and in the order given, of the rotation
// matrix m (row major) as a BVH joint composes them: m = R(order[0], a0)
// R(order[1], a1) R(order[2], a2), for three different rotation channels.
void bvh_rotation_angles(const double* m, const BvhChannel* order, double* degrees);

// The world's state as a frame of the clip of `mocap`: every tracked
// channel (angle - offset) / sign in degrees, the root joint's position
// channels the root body's place divided by the scale, its rotation
// channels the root body's orientation; every other channel 0.
void clip_frame(const MocapSpec& mocap, const World& world, std::vector<double>& frame);

// The record's motion in the first test of the character as a clip of its
// (mocap ...) hierarchy: frame 0 the starting pose, then one frame a step,
// the frame time the step size.  Throws std::runtime_error for a character
// without a clip.
BvhClip record_clip(const CharacterProblem& problem, const gp::Individual& ind, const gp::EvalContext& ctx);

}  // namespace sim
