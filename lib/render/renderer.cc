#include "render/renderer.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "render/font.hpp"

namespace render {

Camera choose_camera(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames,
                     const ViewOptions& view, double aspect) {
	if (!view.eye) return frame_motion(trace, frames, aspect, view.fov);
	Camera c;
	c.eye = *view.eye;
	if (view.look) {
		c.target = *view.look;
	} else {
		Bounds b = motion_bounds(trace, frames);
		c.target = (b.min + b.max) * 0.5;
	}
	c.fov = view.fov;
	return c;
}

Renderer::Renderer(int width, int height) : context_(make_offscreen_context()), width_(width), height_(height) {
	if (!context_->create(width, height))
		throw std::runtime_error("cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
		                         " off-screen GL context");
}

Image Renderer::read() {
	Image img;
	img.width = width_, img.height = height_;
	img.pixels = context_->read_pixels();
	return img;
}

static std::vector<const sim::TraceFrame*> frames_of(const sim::Trace& trace, int test) {
	std::vector<const sim::TraceFrame*> frames = test_frames(trace, test);
	if (frames.empty()) throw std::runtime_error("trace has no frames for test " + std::to_string(test));
	return frames;
}

Image Renderer::ghost_image(const sim::Trace& trace, const ViewOptions& view) {
	context_->make_current();
	std::vector<const sim::TraceFrame*> frames = frames_of(trace, view.test);
	Camera cam = choose_camera(trace, frames, view, double(width_) / height_);
	draw_scene(trace, ghost_stills(frames, view.ghosts, trace.main_index()), motion_bounds(trace, frames), cam, view.scene,
	           0, 0, width_, height_);
	return read();
}

Image Renderer::frame_image(const sim::Trace& trace, const sim::TraceFrame& frame, const Bounds& motion,
                            const Camera& camera, const ViewOptions& view) {
	context_->make_current();
	draw_scene(trace, {{&frame, 0}}, motion, camera, view.scene, 0, 0, width_, height_);
	return read();
}

Image Renderer::grid_image(const std::vector<GridCell>& cells, int cols, int rows, const ViewOptions& view) {
	context_->make_current();
	int cw = width_ / cols, ch = height_ / rows;
	if (cw < 1 || ch < 1) throw std::runtime_error("image too small for the grid");
	// Clears the margins that the cells do not cover.
	draw_scene(sim::Trace{}, {}, Bounds{}, Camera{}, SceneOptions{false, false}, 0, 0, width_, height_);
	for (size_t i = 0; i < cells.size() && i < size_t(cols * rows); i++) {
		int col = int(i) % cols, row = int(i) / cols;
		std::vector<const sim::TraceFrame*> frames = frames_of(*cells[i].trace, view.test);
		Camera cam = choose_camera(*cells[i].trace, frames, view, double(cw) / ch);
		// GL rows count from the bottom; the first cell is top-left.
		const sim::Trace& trace = *cells[i].trace;
		draw_scene(trace, ghost_stills(frames, view.ghosts, trace.main_index()), motion_bounds(trace, frames), cam,
		           view.scene, col * cw, height_ - (row + 1) * ch, cw, ch);
	}
	Image img = read();
	const Colour line{90, 90, 96}, text{30, 30, 34};
	for (int c = 1; c < cols; c++)
		for (int y = 0; y < height_; y++) img.set(c * cw, y, line);
	for (int r = 1; r < rows; r++)
		for (int x = 0; x < width_; x++) img.set(x, r * ch, line);
	int scale = std::max(1, ch / 100);
	for (size_t i = 0; i < cells.size() && i < size_t(cols * rows); i++) {
		int col = int(i) % cols, row = int(i) / cols;
		draw_text(img, col * cw + 4 * scale, row * ch + 4 * scale, cells[i].label, text, scale);
	}
	return img;
}

std::string frame_name(int index) {
	char buf[32];
	std::snprintf(buf, sizeof buf, "frame-%04d", index);
	return buf;
}

int write_frame_images(Renderer& renderer, const sim::Trace& trace, const ViewOptions& view, long stride,
                       const std::string& dir, const std::string& extension, const ImageMetadata& meta) {
	std::vector<const sim::TraceFrame*> frames = frames_of(trace, view.test);
	Camera cam = choose_camera(trace, frames, view, double(renderer.width()) / renderer.height());
	Bounds motion = motion_bounds(trace, frames);
	make_directories(dir);
	int written = 0;
	for (size_t i = 0; i < frames.size(); i += size_t(std::max(1L, stride))) {
		Image img = renderer.frame_image(trace, *frames[i], motion, cam, view);
		write_image(dir + "/" + frame_name(++written) + "." + extension, img, meta);
	}
	return written;
}

}  // namespace render
