// Recording a character's motion as a clip (lib/sim/clip_record.cc): the
// rotation angles of every BVH channel order, a recorded clip's frames
// against the motion itself, and the shipped clip played back through the
// biped's motors with its balance taken away (pelvis held in the air).
// Run from the top of the source tree (tests/run does).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "gp/file.hpp"
#include "gp/individual.hpp"
#include "gp/sexpr.hpp"
#include "sim/bvh.hpp"
#include "sim/clip_record.hpp"
#include "sim_fixture.hpp"

using namespace sim;

namespace {

void axis_rotation(int axis, double deg, double* m) {
	double a = deg * M_PI / 180, c = std::cos(a), s = std::sin(a);
	for (int k = 0; k < 9; k++) m[k] = 0;
	int i = (axis + 1) % 3, j = (axis + 2) % 3;
	m[axis * 3 + axis] = 1;
	m[i * 3 + i] = c, m[i * 3 + j] = -s;
	m[j * 3 + i] = s, m[j * 3 + j] = c;
}

void mul(const double* a, const double* b, double* out) {
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 3; c++) out[r * 3 + c] = a[r * 3] * b[c] + a[r * 3 + 1] * b[3 + c] + a[r * 3 + 2] * b[6 + c];
}

// The matrix of three rotations in channel order, the first outermost:
// m = R(axes[0]) R(axes[1]) R(axes[2]), as a BVH file composes them.
void compose(const int* axes, const double* deg, double* m) {
	double r[9], t[9];
	axis_rotation(axes[0], deg[0], m);
	for (int k = 1; k < 3; k++) {
		axis_rotation(axes[k], deg[k], r);
		mul(m, r, t);
		std::copy(t, t + 9, m);
	}
}

const BvhChannel kRot[3] = {BvhChannel::Xrotation, BvhChannel::Yrotation, BvhChannel::Zrotation};

gp::Individual record(const CharacterProblem& p, const std::string& text) {
	std::vector<gp::Sexp> all = gp::parse_all(text, "record");
	return gp::read_individual(all.at(0), p.nodes(), "record", 1000);
}

const char* kPlayback =
    "(ind (id g1.i1) (gen 1) (ctl (hip.l.x (clip hip.l.x)) (hip.l.z (clip hip.l.z)) (knee.l (clip knee.l)) "
    "(ankle.l (clip ankle.l))))";

// The shipped biped-mocap character following the made clip walk.bvh (its
// own is a recording of the same hierarchy), named by its full path.
std::string shipped_mocap() {
	std::string t = gp::read_file(shipped("biped-mocap"));
	const std::string clip = "(clip ../mocap/walker-hand.bvh)";
	t.replace(t.find(clip), clip.size(), "(clip " + gp::share_dir() + "/mocap/walk.bvh)");
	return t;
}

}  // namespace

TEST(ClipRecord, RotationAnglesOfEveryChannelOrder) {
	int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
	double cases[4][3] = {{10, 20, 30}, {-35, 60, 120}, {170, -80, -45}, {0.5, -0.25, 3}};
	for (auto& o : orders)
		for (auto& d : cases) {
			double m[9], got[3];
			compose(o, d, m);
			BvhChannel ch[3] = {kRot[o[0]], kRot[o[1]], kRot[o[2]]};
			bvh_rotation_angles(m, ch, got);
			for (int k = 0; k < 3; k++) EXPECT_NEAR(got[k], d[k], 1e-9) << o[0] << o[1] << o[2] << " angle " << k;
		}
	// At the middle angle's +-90 degrees only the sum (or difference) of
	// the outer two is known: the angles found make the same matrix.
	for (auto& o : orders) {
		double d[3] = {25, 90, 40}, m[9], got[3], back[9];
		compose(o, d, m);
		BvhChannel ch[3] = {kRot[o[0]], kRot[o[1]], kRot[o[2]]};
		bvh_rotation_angles(m, ch, got);
		compose(o, got, back);
		for (int k = 0; k < 9; k++) EXPECT_NEAR(back[k], m[k], 1e-9) << o[0] << o[1] << o[2];
	}
	BvhChannel bad[3] = {BvhChannel::Xrotation, BvhChannel::Xrotation, BvhChannel::Zrotation};
	double m[9], out[3];
	compose(orders[0], cases[0], m);
	EXPECT_THROW(bvh_rotation_angles(m, bad, out), std::invalid_argument);
}

TEST(ClipRecord, FramesAreTheMotionItself) {
	auto p = load_text(shipped_mocap(), max_steps(60));
	const MocapSpec& mocap = p->character().mocap;
	gp::Individual ind = record(*p, kPlayback);
	gp::EvalContext ctx;
	ctx.seed = 1, ctx.generation = 20, ctx.generations = 20;
	BvhClip clip = record_clip(*p, ind, ctx);
	EXPECT_EQ(clip.frames(), 61u);
	EXPECT_EQ(clip.frame_time, 0.01);
	// The hierarchy is the character's clip's.
	std::string mine = write_bvh(clip), theirs = write_bvh(*mocap.clip);
	EXPECT_EQ(mine.substr(0, mine.find("MOTION")), theirs.substr(0, theirs.find("MOTION")));
	// Frame k + 1 is the state after step k: the tracked angles, the root
	// body's place and orientation.
	std::vector<std::vector<double>> angles;
	std::vector<std::vector<double>> pelvis;
	StepObserver watch = [&](const StepView& v) {
		std::vector<double> a;
		for (const MocapTrack& t : mocap.tracks) a.push_back(v.world.angle(t.angle));
		angles.push_back(a);
		const double* pos = v.world.position(mocap.root_body);
		const double* r = v.world.rotation(mocap.root_body);
		std::vector<double> q(pos, pos + 3);
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++) q.push_back(r[i * 4 + j]);
		pelvis.push_back(q);
	};
	CharacterEvaluator e(*p);
	e.run(ind, ctx, nullptr, &watch);
	ASSERT_EQ(angles.size(), 60u);
	std::vector<double> frame;
	for (size_t k = 0; k < 60; k++) {
		frame.assign(clip.values.begin() + long((k + 1) * clip.channel_count),
		             clip.values.begin() + long((k + 2) * clip.channel_count));
		for (size_t t = 0; t < mocap.tracks.size(); t++) {
			const MocapTrack& tr = mocap.tracks[t];
			EXPECT_DOUBLE_EQ(frame[tr.channel], (angles[k][t] * 57.29577951308232 - tr.offset) / tr.sign) << k;
		}
		std::vector<BvhPlace> places = bvh_pose(clip, frame, mocap.scale);
		const BvhPlace& root = places[size_t(mocap.root_joint)];
		for (int i = 0; i < 3; i++) EXPECT_NEAR(root.pos[i], pelvis[k][size_t(i)], 1e-12) << k;
		for (int i = 0; i < 9; i++) EXPECT_NEAR(root.rot[i], pelvis[k][size_t(3 + i)], 1e-9) << k;
	}
	// Frame 0 is the starting pose: every angle 0, the pelvis where the character puts it.
	EXPECT_EQ(clip.values[1], 65);
}

TEST(ClipRecord, NeedsACharacterWithAClip) {
	auto p = load_shipped("biped-walk-servo", max_steps(10));
	gp::EvalContext ctx;
	EXPECT_THROW(record_clip(*p, gp::Individual(), ctx), std::runtime_error);
}

// The clip's own angles through the biped's motors, its pelvis held in the
// air by the world (3 above its start, so no foot reaches the ground): with
// balance out of the way the joints follow the clip within a few
// hundredths of a degree, so what keeps playback on the ground from 0 is
// the body's balance, not the motors.  The clip's frames are 0.04 s apart
// and read between them along straight lines, so at each frame a leg's
// speed changes at once: the hips take up to about 560 for that within one
// step, so hips and knees get 600 here (with the shipped 300 the error is
// 1.7 degrees).
TEST(ClipRecord, HeldInTheAirTheMotorsFollowTheClip) {
	std::string t = shipped_mocap();
	auto lift = [&](const char* field) {
		std::regex re(std::string("\\(") + field + " (\\S+) (\\S+) (\\S+)\\)");
		std::string out;
		auto begin = std::sregex_iterator(t.begin(), t.end(), re);
		size_t last = 0;
		for (auto it = begin; it != std::sregex_iterator(); ++it) {
			const std::smatch& m = *it;
			out += t.substr(last, size_t(m.position(0)) - last);
			out += std::string("(") + field + " " + m[1].str() + " " + gp::format_number(std::stod(m[2].str()) + 3) + " " +
			       m[3].str() + ")";
			last = size_t(m.position(0) + m.length(0));
		}
		t = out + t.substr(last);
	};
	lift("position");
	lift("anchor");
	for (size_t at; (at = t.find("(torque 300) (motor")) != std::string::npos;) t.replace(at, 12, "(torque 600)");
	t.replace(t.find("  (contact foot.l foot.r)"), 0,
	          "  (universal hold (bodies pelvis world) (anchor 0 9.5 0)\n"
	          "    (angle x (axis 1 0 0) (limit 0 0)) (angle z (axis 0 0 1) (limit 0 0)))\n");
	t.replace(t.find("(exit (< (y pelvis) 4.5))"), 25, "(exit (< (y pelvis) 1))");
	auto p = load_text(t, max_steps(300));
	std::string play = kPlayback;
	play.replace(play.find("))))"), 4, ")) (hold.x 0) (hold.z 0)))");
	gp::Individual ind = record(*p, play);
	gp::EvalContext ctx;
	ctx.seed = 1, ctx.generation = 20, ctx.generations = 20;
	CharacterEvaluator e(*p);
	gp::Score s = e.evaluate(ind, ctx);
	ASSERT_EQ(p->term_names()[0], "angles");
	EXPECT_GT(s.terms[0], -0.05);  // minus the mean joint-angle error, degrees
	EXPECT_LT(s.terms[0], 0);
}
