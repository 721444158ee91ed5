// Motion capture (lib/sim/bvh.cc): the BVH reader and writer (round trip of the shipped clip,
// malformed files refused at line:col), sampling and forward kinematics.
// Run from the top of the source tree (tests/run does).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "gp/sexpr.hpp"
#include "sim/bvh.hpp"

using namespace sim;

namespace {

const char* const kClip = "share/mocap/walk.bvh";

// The numbers of the MOTION lines of a BVH text, as the file prints them.
std::vector<double> printed_values(const std::string& text) {
	std::vector<double> out;
	std::istringstream in(text);
	std::string line;
	bool motion = false;
	while (std::getline(in, line)) {
		if (line.rfind("Frame Time:", 0) == 0) {
			motion = true;
			continue;
		}
		if (!motion) continue;
		std::istringstream words(line);
		std::string w;
		while (words >> w) out.push_back(std::strtod(w.c_str(), nullptr));
	}
	return out;
}

TEST(Bvh, ReadsTheShippedClip) {
	BvhClip c = read_bvh_file(kClip);
	ASSERT_EQ(c.joints.size(), 9u);  // Hips, 3 joints and an End Site per leg
	EXPECT_EQ(c.joints[0].name, "Hips");
	EXPECT_EQ(c.joints[0].parent, -1);
	EXPECT_EQ(c.joints[0].channels.size(), 6u);
	EXPECT_TRUE(c.joints[4].end_site);
	EXPECT_EQ(c.joints[4].parent, 3);
	EXPECT_EQ(c.find("RightLeg"), 6);
	EXPECT_EQ(c.find("End"), -1);
	EXPECT_EQ(c.channel_count, 24u);
	EXPECT_EQ(c.frames(), 151u);
	EXPECT_EQ(c.frame_time, 0.04);
	EXPECT_EQ(c.joints[2].offset[1], -30);
	EXPECT_EQ(c.channel(1, BvhChannel::Xrotation), 6);
	EXPECT_EQ(c.channel(1, BvhChannel::Zrotation), 7);
	EXPECT_EQ(c.channel(2, BvhChannel::Xposition), -1);
}

// Every channel of every frame reads as the file prints it, and writing
// the clip and reading it again gives the same numbers and the same text.
TEST(Bvh, RoundTripsTheChannelsToPrintPrecision) {
	std::string text = gp::read_file(kClip);
	BvhClip c = read_bvh(text, kClip);
	std::vector<double> printed = printed_values(text);
	ASSERT_EQ(printed.size(), c.values.size());
	for (size_t i = 0; i < printed.size(); i++) ASSERT_EQ(printed[i], c.values[i]) << "value " << i;

	std::string written = write_bvh(c);
	BvhClip again = read_bvh(written, "written.bvh");
	ASSERT_EQ(again.joints.size(), c.joints.size());
	for (size_t j = 0; j < c.joints.size(); j++) {
		EXPECT_EQ(again.joints[j].name, c.joints[j].name);
		EXPECT_EQ(again.joints[j].parent, c.joints[j].parent);
		EXPECT_EQ(again.joints[j].end_site, c.joints[j].end_site);
		EXPECT_EQ(again.joints[j].channels, c.joints[j].channels);
		for (int k = 0; k < 3; k++) EXPECT_EQ(again.joints[j].offset[k], c.joints[j].offset[k]);
	}
	EXPECT_EQ(again.frame_time, c.frame_time);
	ASSERT_EQ(again.values.size(), c.values.size());
	for (size_t i = 0; i < c.values.size(); i++) {
		ASSERT_EQ(again.values[i], c.values[i]) << "value " << i;
		// Within the file's printing precision of 4 decimals.
		ASSERT_LE(std::fabs(again.values[i] - printed[i]), 0.5e-4);
	}
	EXPECT_EQ(write_bvh(again), written);
}

TEST(Bvh, SamplesBetweenFramesAndHoldsTheEnds) {
	BvhClip c = read_bvh("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 3\n"
	                     "Frame Time: 0.5\n0\n10\n30\n",
	                     "t.bvh");
	EXPECT_EQ(c.value_at(0, -1), 0);
	EXPECT_EQ(c.value_at(0, 0.25), 5);
	EXPECT_EQ(c.value_at(0, 0.5), 10);
	EXPECT_EQ(c.value_at(0, 0.75), 20);
	EXPECT_EQ(c.value_at(0, 7), 30);
	EXPECT_EQ(c.duration(), 1);
}

// A child's place is its parent's turned by the parent's rotations, in the
// order the channels list them.
TEST(Bvh, PosesByForwardKinematics) {
	BvhClip c = read_bvh("HIERARCHY\nROOT r\n{\nOFFSET 1 2 3\nCHANNELS 4 Xposition Yposition Zposition Xrotation\n"
	                     "JOINT k\n{\nOFFSET 0 -10 0\nCHANNELS 1 Zrotation\nEnd Site\n{\nOFFSET 0 -5 0\n}\n}\n}\n"
	                     "MOTION\nFrames: 1\nFrame Time: 0.1\n10 0 0 90 90\n",
	                     "k.bvh");
	std::vector<BvhPlace> p = bvh_pose(c, c.values, 0.1);
	ASSERT_EQ(p.size(), 3u);
	EXPECT_NEAR(p[0].pos[0], 1.1, 1e-12);
	EXPECT_NEAR(p[0].pos[1], 0.2, 1e-12);
	EXPECT_NEAR(p[0].pos[2], 0.3, 1e-12);
	// Turned 90 degrees about x, the knee's -y offset points to -z.
	EXPECT_NEAR(p[1].pos[1], 0.2, 1e-12);
	EXPECT_NEAR(p[1].pos[2], 0.3 - 1, 1e-12);
	// Then 90 about the knee's own z (world -y ... now along z): the end
	// site's -y offset points to world +x.
	EXPECT_NEAR(p[2].pos[0], 1.1 + 0.5, 1e-12);
	EXPECT_NEAR(p[2].pos[2], 0.3 - 1, 1e-12);
}

struct Bad {
	std::string text;
	int line, col;
	const char* message;
};

// Malformed files are refused at the line and column of the fault.
TEST(Bvh, RefusesMalformedFilesAtLineAndColumn) {
	const std::string head = "HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tCHANNELS 2 Xposition Zrotation\n";
	const std::string body = head + "\tEnd Site\n\t{\n\t\tOFFSET 0 1 0\n\t}\n}\nMOTION\n";
	const Bad cases[] = {
	    {"ROOT a\n", 1, 1, "a BVH file begins with HIERARCHY"},
	    {"HIERARCHY\nJOINT a\n", 2, 1, "expected ROOT after HIERARCHY"},
	    {"HIERARCHY\nROOT a\n{\n\tOFFSET 0 zero 0\n", 4, 11, "expected the offset's Y, not 'zero'"},
	    {"HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tCHANNELS 1 Wrotation\n", 5, 13, "unknown channel 'Wrotation'"},
	    {"HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tCHANNELS 7 Xrotation\n", 5, 11, "a whole number from 0 to 6"},
	    {"HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tCHANNELS 2 Xrotation Xrotation\n", 5, 23, "given twice"},
	    {"HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tJOINT a\n\t{\n", 5, 8, "duplicate joint name 'a'"},
	    {"HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tBONE b\n", 5, 2, "expected JOINT, End Site or }"},
	    {"HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tEnd Site\n\t{\n\t\tOFFSET 0 1 0\n\t\tJOINT b\n", 8, 3,
	     "an End Site holds only its OFFSET"},
	    {"HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n", 5, 1, "the file ends early: expected } to close joint a"},
	    {(body + "Frames: 2\nFrame Time: 0.1\n1 2\n"), 12, 9, "Frames: says 2, the file has 1"},
	    {(body + "Frames: 1\nFrame Time: 0.1\n1 2\n3 4\n"), 15, 1, "more frames than Frames: 1 says"},
	    {(body + "Frames: 1\nFrame Time: 0.1\n1 2 3\n"), 14, 5, "has more than the 2 values"},
	    {(body + "Frames: 1\nFrame Time: 0.1\n1\n"), 14, 2, "frame 1 has 1 values, the hierarchy 2 channels"},
	    {(body + "Frames: 1\nFrame Time: 0.1\n1 nan\n"), 14, 3, "expected a channel value, not 'nan'"},
	    {(body + "Frames: 1\nFrame Time: 0\n1 2\n"), 13, 13, "the frame time must be greater than 0"},
	    {(body + "Frames: 0\nFrame Time: 0.1\n"), 12, 9, "a clip needs at least one frame"},
	    {(body + "Frames: 1\nFrameTime: 0.1\n1 2\n"), 13, 1, "expected Frame Time: SECONDS"},
	    {(body + "Frames: 1\nFrame Time: 0.1 1 2\n"), 13, 17, "a frame begins on a line of its own"},
	    {(head + "}\nROOT b\n"), 7, 1, "a second ROOT"},
	    {"HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n}\nMOTION\nFrames: 1\n", 6, 1, "declares no channels"},
	};
	for (size_t i = 0; i < std::size(cases); i++) {
		const Bad& b = cases[i];
		try {
			read_bvh(b.text, "bad.bvh");
			ADD_FAILURE() << "case " << i << " (" << b.message << ") was read";
		} catch (const gp::InputError& e) {
			EXPECT_EQ(e.source, "bad.bvh");
			EXPECT_EQ(e.line, b.line) << "case " << i << ": " << e.what();
			EXPECT_EQ(e.col, b.col) << "case " << i << ": " << e.what();
			EXPECT_NE(std::string(e.what()).find(b.message), std::string::npos) << "case " << i << ": " << e.what();
		}
	}
}

TEST(Bvh, AMissingFileIsNamed) {
	try {
		read_bvh_file("share/mocap/no-such.bvh");
		ADD_FAILURE() << "read";
	} catch (const gp::InputError& e) {
		EXPECT_EQ(e.source, "share/mocap/no-such.bvh");
	}
}

}  // namespace
