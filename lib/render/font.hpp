// A built-in 5x7 bitmap font for labels, so images need no font file and
// come out the same on every machine.
#pragma once
#include <string>

#include "render/image.hpp"

namespace render {

// Glyph cell: 5x7 pixels plus one column of spacing, times `scale`.
constexpr int glyph_width = 6, glyph_height = 7;

// Draws `text` with its top-left corner at (x, y).  Lower-case letters are
// drawn as capitals; characters without a glyph are drawn as a box.
void draw_text(Image& img, int x, int y, const std::string& text, Colour colour, int scale = 1);
int text_width(const std::string& text, int scale = 1);

}  // namespace render
