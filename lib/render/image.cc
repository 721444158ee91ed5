#include "render/image.hpp"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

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

// A temporary name beside `path` that keeps its extension, so OpenImageIO
// picks the same format for it.
static std::string temporary_name(const std::string& path) {
	std::filesystem::path p(path);
	std::string name = "." + p.stem().string() + ".tmp" + std::to_string(getpid()) + p.extension().string();
	return (p.parent_path() / name).string();
}

static void rename_into_place(const std::string& tmp, const std::string& path) {
	if (std::rename(tmp.c_str(), path.c_str()) != 0) {
		int err = errno;
		std::remove(tmp.c_str());
		throw std::runtime_error(path + ": " + std::strerror(err));
	}
}

void write_image(const std::string& path, const Image& img, const ImageMetadata& meta) {
	std::string tmp = temporary_name(path);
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
		std::remove(tmp.c_str());
		throw std::runtime_error(path + ": " + (why.empty() ? "cannot write image" : why));
	}
	rename_into_place(tmp, path);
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

void write_text_file(const std::string& path, const std::string& text) {
	std::string tmp = temporary_name(path);
	FILE* f = std::fopen(tmp.c_str(), "wb");
	if (!f) throw std::runtime_error(path + ": " + std::strerror(errno));
	bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
	ok = std::fclose(f) == 0 && ok;
	if (!ok) {
		std::remove(tmp.c_str());
		throw std::runtime_error(path + ": write failed");
	}
	rename_into_place(tmp, path);
}

void make_directories(const std::string& dir) {
	std::error_code ec;
	std::filesystem::create_directories(dir, ec);
	if (ec) throw std::runtime_error(dir + ": " + ec.message());
}

}  // namespace render
