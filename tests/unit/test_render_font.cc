// The bitmap font (lib/render/font.cc).
#include <gtest/gtest.h>

#include "render/font.hpp"
#include "render/image.hpp"

using namespace render;

TEST(RenderFont, GlyphPixelsLandWhereDrawn) {
	Image img(20, 10, {255, 255, 255});
	draw_text(img, 1, 1, "1", {0, 0, 0});
	// "1": the stem is the middle column, the foot the full bottom row 1..3.
	for (int row = 0; row < 7; row++) EXPECT_EQ(img.at(1 + 2, 1 + row).r, 0) << row;
	EXPECT_EQ(img.at(1 + 0, 1 + 0).r, 255);
	EXPECT_EQ(img.at(1 + 1, 1 + 6).r, 0);
	EXPECT_EQ(img.at(1 + 4, 1 + 6).r, 255);
	EXPECT_EQ(text_width("12", 2), 24);
}
