// Motion capture clips in the Biovision hierarchy format (BVH): a skeleton
// (HIERARCHY: ROOT, JOINT and End Site, each with an OFFSET from its parent
// and the CHANNELS the motion gives it) and its motion (MOTION: Frames,
// Frame Time, then one line of channel values per frame, in the order the
// joints and their channels are declared).  Read, written back and posed
// by forward kinematics; rotations are in degrees, applied in the order the
// channels list them.  A malformed file is refused at its line and column.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace sim {

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

// The name a file gives a channel ("Xrotation").
const char* bvh_channel_name(BvhChannel c);

struct BvhJoint {
	std::string name;            // an End Site has none
	bool end_site = false;       // an End Site: an offset, no channels
	int parent = -1;             // index of the parent joint; -1 for the root
	double offset[3] = {0, 0, 0};
	std::vector<BvhChannel> channels;
	size_t first_channel = 0;    // index of its first channel in a frame
};

struct BvhClip {
	std::string source;
	std::vector<BvhJoint> joints;  // in file order; joints[0] is the root
	size_t channel_count = 0;      // values per frame
	double frame_time = 0;         // seconds
	std::vector<double> values;    // frames × channel_count

	size_t frames() const { return channel_count ? values.size() / channel_count : 0; }
	// The index of the joint named so (not an End Site), or -1.
	int find(const std::string& name) const;
	// The index within a frame of the joint's channel, or -1 when it has none such.
	int channel(int joint, BvhChannel c) const;
	// A channel's value at time t seconds (frame 0 at t = 0), linearly
	// interpolated between frames; before the first frame the first, after
	// the last frame the last.
	double value_at(size_t channel, double t) const;
	// Every channel at time t, as value_at.
	void frame_at(double t, std::vector<double>& out) const;
	// The clip's length in seconds: (frames - 1) × frame time.
	double duration() const;
};

// A joint's place in the world: its position and orientation (a rotation
// matrix, row major).
struct BvhPlace {
	double pos[3];
	double rot[9];
};

// Forward kinematics of one frame's channel values: every joint's place,
// in joint order.  Positions are scaled by `scale`.
std::vector<BvhPlace> bvh_pose(const BvhClip& clip, const std::vector<double>& frame, double scale);

// Reads a BVH file's text; throws gp::InputError at source:line:col.
BvhClip read_bvh(const std::string& text, const std::string& source);
// Reads the file at path (gp::InputError when it cannot be read or parsed).
BvhClip read_bvh_file(const std::string& path);
// The clip as BVH text: tab-indented hierarchy, every number in the shortest
// form that reads back to the same value.
std::string write_bvh(const BvhClip& clip);

}  // namespace sim
