#include "render/image.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "gp/file.hpp"

namespace render {

Image::Image(int w, int h, Colour fill) : width(w), height(h), pixels(size_t(w) * h * 3) {
	for (size_t i = 0; i < pixels.size(); i += 3) pixels[i] = fill.r, pixels[i + 1] = fill.g, pixels[i + 2] = fill.b;
}

Colour Image::at(int x, int y) const {
	const uint8_t* p = &pixels[(size_t(y) * width + x) * 3];
	return {p[0], p[1], p[2]};
}

void Image::set(int x, int y, Colour c) {
	if (x < 0 || y < 0 || x >= width || y >= height) return;
	uint8_t* p = &pixels[(size_t(y) * width + x) * 3];
	p[0] = c.r, p[1] = c.g, p[2] = c.b;
}

void Image::paste(const Image& src, int x0, int y0) {
	for (int y = 0; y < src.height; y++)
		for (int x = 0; x < src.width; x++) set(x0 + x, y0 + y, src.at(x, y));
}

void write_image(const std::string& path, const Image& img, const ImageMetadata& meta) {
	gp::write_atomically(path, [&](const std::string& tmp) {
		auto out = OIIO::ImageOutput::create(tmp);
		if (!out) throw std::runtime_error(path + ": no image format for this file name (" + OIIO::geterror() + ")");
		OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
		// TIFF and EXR writers stamp the current time unless told an empty one;
		// the same input must give the same bytes.
		spec.attribute("DateTime", "");
		for (const auto& [key, value] : meta) spec.attribute(key, value);
		bool ok = out->open(tmp, spec) && out->write_image(OIIO::TypeDesc::UINT8, img.pixels.data());
		ok = out->close() && ok;
		if (!ok) {
			std::string why = out->geterror();
			throw std::runtime_error(path + ": " + (why.empty() ? "cannot write image" : why));
		}
	});
}

Image read_image(const std::string& path, ImageMetadata* meta) {
	auto in = OIIO::ImageInput::open(path);
	if (!in) throw std::runtime_error(path + ": " + OIIO::geterror());
	const OIIO::ImageSpec& spec = in->spec();
	std::vector<uint8_t> all(size_t(spec.width) * spec.height * spec.nchannels);
	if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, all.data()))
		throw std::runtime_error(path + ": " + in->geterror());
	Image img(spec.width, spec.height);
	for (size_t i = 0, n = size_t(spec.width) * spec.height; i < n; i++)
		for (int c = 0; c < 3; c++) img.pixels[i * 3 + c] = all[i * spec.nchannels + std::min(c, spec.nchannels - 1)];
	if (meta) {
		meta->clear();
		for (const auto& p : spec.extra_attribs) meta->emplace_back(p.name().string(), p.get_string());
	}
	in->close();
	return img;
}

void make_directories(const std::string& dir) {
	std::error_code ec;
	std::filesystem::create_directories(dir, ec);
	if (ec) throw std::runtime_error(dir + ": " + ec.message());
}

}  // namespace render
