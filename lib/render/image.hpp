// RGB images in memory and their files, written through OpenImageIO.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace render {

struct Colour {
	uint8_t r = 0, g = 0, b = 0;
};

// 8-bit RGB, top row first.
struct Image {
	int width = 0, height = 0;
	std::vector<uint8_t> pixels;

	Image() = default;
	Image(int w, int h, Colour fill = {});
	Colour at(int x, int y) const;
	void set(int x, int y, Colour c);  // ignores points outside
	// Copies `src` with its top-left corner at (x, y).
	void paste(const Image& src, int x, int y);
};

// Metadata written with an image: string attributes such as
// "ImageDescription", "Software", "gp:id", "gp:fitness", "gp:seed".
using ImageMetadata = std::vector<std::pair<std::string, std::string>>;

// Writes the image in the format its extension names (png, tif, exr, jpg ...)
// whole or not at all (gp::write_atomically).  Throws std::runtime_error naming the file.
void write_image(const std::string& path, const Image& img, const ImageMetadata& meta);

// Reads an image back (for tests and checks); converts to 8-bit RGB.
Image read_image(const std::string& path, ImageMetadata* meta = nullptr);

// Creates a directory and its parents; throws std::runtime_error.
void make_directories(const std::string& dir);

}  // namespace render
