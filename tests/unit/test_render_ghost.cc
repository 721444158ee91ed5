// Choosing the ghosts of a motion (lib/render/ghost.cc).
#include <gtest/gtest.h>

#include "render/ghost.hpp"
#include "sim/trace.hpp"
#include "render_fixture.hpp"

using namespace render;

namespace {

// A cube that stands still for 80 steps, then slides 10 along x in 20.
sim::Trace slow_start() {
	sim::Trace t;
	t.id = "g2.i5";
	t.fitness = 10;
	t.shapes.push_back({"cube", sim::Shape::Box, {1, 1, 1}});
	for (int s = 0; s < 100; s++) {
		sim::TraceFrame f;
		f.step = s;
		sim::Pose p;
		p.pos[0] = s < 80 ? 0 : 10.0 * (s - 79) / 20;
		p.pos[1] = 0.5;
		f.poses.push_back(p);
		t.frames.push_back(f);
	}
	return t;
}

}  // namespace

TEST(RenderGhosts, EvenlySpacedEndsOnTheLastFrame) {
	sim::Trace t = fixture("slide.trace");
	auto frames = test_frames(t, 0);
	GhostOptions o;
	o.count = 4;
	EXPECT_EQ(choose_stills(frames, o), (std::vector<size_t>{0, 3, 7, 10}));
	o.count = 0;
	EXPECT_EQ(choose_stills(frames, o).size(), size_t(default_ghost_count));
	o.count = 50;  // more than there are frames
	EXPECT_EQ(choose_stills(frames, o).size(), frames.size());
}

TEST(RenderGhosts, EveryCountsStepsBackFromTheEnd) {
	sim::Trace t = fixture("slide.trace");
	auto frames = test_frames(t, 0);
	GhostOptions o;
	o.every = 4;
	EXPECT_EQ(choose_stills(frames, o), (std::vector<size_t>{2, 6, 10}));
	o.count = 2;
	EXPECT_EQ(choose_stills(frames, o), (std::vector<size_t>{6, 10}));
}

TEST(RenderGhosts, SpacingFollowsTheDistanceTravelled) {
	sim::Trace t = fixture("slide.trace");
	auto frames = test_frames(t, 0);
	GhostOptions o;
	o.spacing = 3.5;
	EXPECT_EQ(choose_stills(frames, o), (std::vector<size_t>{2, 6, 10}));
}

TEST(RenderGhosts, OlderStillsFadeMoreAndTheLastIsOpaque) {
	EXPECT_EQ(ghost_fade(4, 5), 0);
	for (size_t k = 0; k + 1 < 5; k++) EXPECT_GT(ghost_fade(k, 5), ghost_fade(k + 1, 5));
	EXPECT_EQ(ghost_fade(0, 1), 0);
}

TEST(RenderGhosts, AMotionThatStartsSlowlyIsSpacedByDistance) {
	sim::Trace t = slow_start();
	auto frames = test_frames(t, 0);
	std::vector<Still> stills = ghost_stills(t, frames, GhostOptions{});
	ASSERT_GE(stills.size(), 3u);
	EXPECT_EQ(stills.back().frame, frames.back());
	for (size_t k = 1; k < stills.size(); k++)
		EXPECT_GE(stills[k].frame->poses[0].pos[0] - stills[k - 1].frame->poses[0].pos[0], 1.0)
		    << "stills " << k - 1 << " and " << k << " pile up";
	// A count asked for is kept, still spaced by distance.
	GhostOptions o;
	o.count = 3;
	EXPECT_EQ(choose_stills(frames, o, 0), (std::vector<size_t>{0, 89, 99}));
}

TEST(RenderGhosts, AMotionInPlaceIsSpacedByTime) {
	sim::Trace t = fixture("cube.trace");
	auto frames = test_frames(t, 0);
	std::vector<Still> stills = ghost_stills(t, frames, GhostOptions{});
	EXPECT_EQ(stills.size(), std::min(frames.size(), size_t(default_ghost_count)));
}
