// Recording a character's motion as frames of its clip's hierarchy.
#include "sim/clip_record.hpp"

#include <cmath>
#include <stdexcept>

namespace sim {

static const double kDegrees = 57.29577951308232;

static int rotation_axis(BvhChannel c) {
	return c == BvhChannel::Xrotation ? 0 : c == BvhChannel::Yrotation ? 1 : c == BvhChannel::Zrotation ? 2 : -1;
}

// m = R_i(a) R_j(b) R_k(c) with (i, j, k) a permutation of the axes: the
// middle angle from m[i][k], the outer two from the rest of row i and
// column k, the signs by the permutation's parity.
void bvh_rotation_angles(const double* m, const BvhChannel* order, double* degrees) {
	int i = rotation_axis(order[0]), j = rotation_axis(order[1]), k = rotation_axis(order[2]);
	if (i < 0 || j < 0 || k < 0 || i == j || j == k || i == k)
		throw std::invalid_argument("bvh_rotation_angles needs three different rotation channels");
	double s = (j == (i + 1) % 3) ? 1 : -1;  // even permutations xyz, yzx, zxy
	auto at = [&](int r, int c) { return m[r * 3 + c]; };
	double sb = std::max(-1.0, std::min(1.0, s * at(i, k)));
	double b = std::asin(sb), a, c;
	if (std::fabs(sb) < 1 - 1e-12) {
		a = std::atan2(-s * at(j, k), at(k, k));
		c = std::atan2(-s * at(i, j), at(i, i));
	} else {
		// Gimbal lock: only a + c (or a - c) is known; put it all in a.
		a = std::atan2(s * at(k, j), at(j, j));
		c = 0;
	}
	degrees[0] = a * kDegrees, degrees[1] = b * kDegrees, degrees[2] = c * kDegrees;
}

void clip_frame(const MocapSpec& mocap, const World& world, std::vector<double>& frame) {
	const BvhClip& clip = *mocap.clip;
	frame.assign(clip.channel_count, 0);
	for (const MocapTrack& t : mocap.tracks) frame[t.channel] = (world.angle(t.angle) * kDegrees - t.offset) / t.sign;
	if (mocap.root_body < 0) return;
	const BvhJoint& root = clip.joints[size_t(mocap.root_joint)];
	const double* p = world.position(mocap.root_body);
	const double* r = world.rotation(mocap.root_body);
	double m[9];
	for (int a = 0; a < 3; a++)
		for (int b = 0; b < 3; b++) m[a * 3 + b] = r[a * 4 + b];
	BvhChannel order[3];
	size_t slot[3], rotations = 0;
	for (size_t c = 0; c < root.channels.size(); c++) {
		BvhChannel ch = root.channels[c];
		size_t at = root.first_channel + c;
		if (ch == BvhChannel::Xposition) frame[at] = p[0] / mocap.scale;
		else if (ch == BvhChannel::Yposition) frame[at] = p[1] / mocap.scale;
		else if (ch == BvhChannel::Zposition) frame[at] = p[2] / mocap.scale;
		else if (rotations < 3) order[rotations] = ch, slot[rotations++] = at;
	}
	if (rotations != 3 || rotation_axis(order[0]) == rotation_axis(order[1]) ||
	    rotation_axis(order[1]) == rotation_axis(order[2]) || rotation_axis(order[0]) == rotation_axis(order[2]))
		return;
	double deg[3];
	bvh_rotation_angles(m, order, deg);
	for (int k = 0; k < 3; k++) frame[slot[k]] = deg[k];
}

BvhClip record_clip(const CharacterProblem& problem, const gp::Individual& ind, const gp::EvalContext& ctx) {
	const MocapSpec& mocap = problem.character().mocap;
	if (!mocap.declared) throw std::runtime_error("the character has no (mocap ...) clip to record into");
	BvhClip out = *mocap.clip;
	out.frame_time = problem.world_settings().step_size;
	out.values.clear();
	CharacterEvaluator e(problem);
	std::vector<double> frame;
	clip_frame(mocap, e.world(), frame);
	out.values = frame;
	StepObserver watch = [&](const StepView& v) {
		if (v.test != 0) return;
		clip_frame(mocap, v.world, frame);
		out.values.insert(out.values.end(), frame.begin(), frame.end());
	};
	e.run(ind, ctx, nullptr, &watch);
	return out;
}

}  // namespace sim
