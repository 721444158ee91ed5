// An off-screen OpenGL context.  The drawing code sees only this interface,
// so the back end can change without touching it.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

namespace render {

class GLContext {
public:
	virtual ~GLContext() = default;
	// Allocates a width x height RGBA colour buffer with depth; false when
	// the driver refuses.
	virtual bool create(int width, int height) = 0;
	virtual bool make_current() = 0;
	// The colour buffer as RGB bytes, top row first.
	virtual std::vector<uint8_t> read_pixels() const = 0;
	virtual int width() const = 0;
	virtual int height() const = 0;
};

// The software rasteriser through OSMesa.  OSMesa is removed from newer Mesa
// releases; an EGL surfaceless context (EGL_MESA_platform_surfaceless) with a
// framebuffer object would be its successor behind this same interface.
std::unique_ptr<GLContext> make_offscreen_context();

}  // namespace render
