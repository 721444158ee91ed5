// Choosing the ghosts of a motion (lib/render/ghost.cc).
#include <gtest/gtest.h>

#include "render/ghost.hpp"
#include "sim/trace.hpp"
#include "render_fixture.hpp"

using namespace render;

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
