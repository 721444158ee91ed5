#include "render/gl_context.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cstring>

namespace render {

namespace {

class OSMesaGLContext : public GLContext {
public:
	~OSMesaGLContext() override {
		if (context_) OSMesaDestroyContext(context_);
	}

	bool create(int width, int height) override {
		if (width <= 0 || height <= 0) return false;
		if (!context_) context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
		if (!context_) return false;
		width_ = width, height_ = height;
		buffer_.assign(size_t(width) * height * 4, 0);
		return make_current();
	}

	bool make_current() override {
		return context_ && OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_);
	}

	std::vector<uint8_t> read_pixels() const override {
		glFinish();
		// OSMesa's buffer holds rows bottom-up, as GL does; images want top-down.
		std::vector<uint8_t> rgb(size_t(width_) * height_ * 3);
		for (int y = 0; y < height_; y++) {
			const uint8_t* src = buffer_.data() + size_t(height_ - 1 - y) * width_ * 4;
			uint8_t* dst = rgb.data() + size_t(y) * width_ * 3;
			for (int x = 0; x < width_; x++) std::memcpy(dst + 3 * x, src + 4 * x, 3);
		}
		return rgb;
	}

	int width() const override { return width_; }
	int height() const override { return height_; }

private:
	OSMesaContext context_ = nullptr;
	std::vector<uint8_t> buffer_;
	int width_ = 0, height_ = 0;
};

}  // namespace

std::unique_ptr<GLContext> make_offscreen_context() { return std::make_unique<OSMesaGLContext>(); }

}  // namespace render
