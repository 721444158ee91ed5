#include "render/renderer.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <stdexcept>

#include "render/font.hpp"

namespace render {

std::vector<std::string> label_lines(const sim::Trace& trace, int rank) {
	std::string first = rank > 0 ? "#" + std::to_string(rank) + " " : "";
	first += trace.id.empty() ? "-" : trace.id;
	char buf[96];
	std::snprintf(buf, sizeof buf, "FITNESS %.6g", trace.fitness);
	std::string second = buf;
	if (trace.generation > 0) second += "  GEN " + std::to_string(trace.generation);
	return {first, second};
}

int label_scale(int height) { return std::max(1, height / 300); }

static int label_row(int scale) { return (glyph_height + 3) * scale; }
static int label_pad(int scale) { return 3 * scale; }

int label_height(int scale) { return 3 * label_row(scale) + 2 * label_pad(scale); }

// Where a world point lands in an image w x h seen by `cam` (top-left origin).
static std::pair<double, double> screen_point(const Camera& cam, Vec3 p, int w, int h) {
	Mat4 m = multiply(perspective(cam.fov, double(w) / h, 0.1, 100), look_at(cam.eye, cam.target, {0, 1, 0}));
	double x = m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], y = m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13];
	double ww = m[3] * p.x + m[7] * p.y + m[11] * p.z + m[15];
	if (!(std::abs(ww) > 1e-12)) ww = 1e-12;
	return {(x / ww + 1) / 2 * w, (1 - y / ww) / 2 * h};
}

// A line `thickness` pixels wide from (x0, y0) to (x1, y1).
static void draw_line(Image& img, double x0, double y0, double x1, double y1, int thickness, Colour c) {
	int n = int(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))) + 1;
	for (int i = 0; i <= n; i++) {
		double t = double(i) / n;
		int x = int(std::lround(x0 + (x1 - x0) * t)) - thickness / 2, y = int(std::lround(y0 + (y1 - y0) * t)) - thickness / 2;
		for (int dy = 0; dy < thickness; dy++)
			for (int dx = 0; dx < thickness; dx++) img.set(x + dx, y + dy, c);
	}
}

std::pair<int, int> draw_label(Image& img, int x, int y, int w, int h, const sim::Trace& trace,
                               const std::vector<const sim::TraceFrame*>& frames, const Camera& camera, int rank) {
	int scale = label_scale(h), row = label_row(scale), pad = label_pad(scale);
	std::vector<std::string> lines = label_lines(trace, rank);
	size_t main = trace.main_index();
	// The travel: from the main body's first position to its last.
	std::string travel_text = "IN PLACE";
	bool arrow = false;
	double ax = 1, ay = 0;
	if (!frames.empty() && frames.front()->poses.size() > main && frames.back()->poses.size() > main) {
		Vec3 a = position(frames.front()->poses[main]), b = position(frames.back()->poses[main]);
		Vec3 d = b - a;
		d.y = 0;
		double dist = length(d);
		const sim::TraceFrame& last = *frames.back();
		double extent = extent_along(trace, last, d.x, d.z);
		if (dist > 0.05 * std::max(extent, 1e-9)) {
			Vec3 ground_a{a.x, 0, a.z}, ground_b = ground_a + d;
			auto [sx0, sy0] = screen_point(camera, ground_a, w, h);
			auto [sx1, sy1] = screen_point(camera, ground_b, w, h);
			double len = std::hypot(sx1 - sx0, sy1 - sy0);
			if (len > 1e-6 && std::isfinite(len)) ax = (sx1 - sx0) / len, ay = (sy1 - sy0) / len;
			arrow = true;
			char buf[64];
			std::snprintf(buf, sizeof buf, " TRAVEL %.3g", dist);
			travel_text = buf;
		}
	}
	int arrow_w = arrow ? 4 * glyph_width * scale : 0;
	int width = std::max({text_width(lines[0], scale), text_width(lines[1], scale),
	                      arrow_w + text_width(travel_text, scale)}) + 2 * pad;
	int height = label_height(scale);
	width = std::min(width, w), height = std::min(height, h);
	// A pale backdrop, so the label reads over sky, ground and bodies alike.
	for (int yy = y; yy < y + height; yy++)
		for (int xx = x; xx < x + width; xx++) {
			Colour c = img.at(xx, yy);
			img.set(xx, yy, {uint8_t((c.r + 3 * label_backdrop.r) / 4), uint8_t((c.g + 3 * label_backdrop.g) / 4),
			                 uint8_t((c.b + 3 * label_backdrop.b) / 4)});
		}
	int tx = x + pad, ty = y + pad + scale;
	draw_text(img, tx, ty, lines[0], label_text_colour, scale);
	draw_text(img, tx, ty + row, lines[1], label_text_colour, scale);
	int third = ty + 2 * row;
	if (arrow) {
		// The arrow in a square cell, its middle at the cell's middle.
		double half = 0.5 * (arrow_w - 2 * scale), cx = tx + 0.5 * arrow_w, cy = third + 0.5 * glyph_height * scale;
		double r = std::min(half, 0.5 * (row + 2 * scale));
		double x0 = cx - ax * half, y0 = cy - ay * r, x1 = cx + ax * half, y1 = cy + ay * r;
		int thick = std::max(1, scale);
		draw_line(img, x0, y0, x1, y1, thick, label_arrow_colour);
		double hx = x1 - x0, hy = y1 - y0, hl = std::hypot(hx, hy);
		if (hl > 0) {
			hx /= hl, hy /= hl;
			double head = 0.45 * std::min(half, 3.5 * scale);
			for (double s : {1.0, -1.0}) {
				double c = std::cos(2.6), sn = s * std::sin(2.6);
				double bx = hx * c - hy * sn, by = hx * sn + hy * c;
				draw_line(img, x1, y1, x1 + bx * head * 2, y1 + by * head * 2, thick, label_arrow_colour);
			}
		}
	}
	draw_text(img, tx + arrow_w, third, travel_text, label_text_colour, scale);
	return {x + width, y + height};
}

// The margins that keep the motion clear of the label at the top.
static Margins margins_for(const ViewOptions& view, int height) {
	Margins m;
	if (view.labels) m.top = double(label_height(label_scale(height)) + 2) / height + 0.03;
	return m;
}

Camera choose_camera(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames,
                     const ViewOptions& view, double aspect) {
	return choose_camera(trace, frames, view, aspect, Margins{});
}

Camera choose_camera(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames,
                     const ViewOptions& view, double aspect, const Margins& margins) {
	if (!view.eye) return frame_motion(trace, frames, aspect, view.fov, margins);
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
	Camera cam = choose_camera(trace, frames, view, double(width_) / height_, margins_for(view, height_));
	draw_scene(trace, ghost_stills(trace, frames, view.ghosts), motion_bounds(trace, frames), cam, view.scene, 0, 0,
	           width_, height_);
	Image img = read();
	if (view.labels) draw_label(img, 0, 0, width_, height_, trace, frames, cam);
	return img;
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
	std::vector<Camera> cams;
	for (size_t i = 0; i < cells.size() && i < size_t(cols * rows); i++) {
		int col = int(i) % cols, row = int(i) / cols;
		const sim::Trace& trace = *cells[i].trace;
		std::vector<const sim::TraceFrame*> frames = frames_of(trace, view.test);
		cams.push_back(choose_camera(trace, frames, view, double(cw) / ch, margins_for(view, ch)));
		// GL rows count from the bottom; the first cell is top-left.
		draw_scene(trace, ghost_stills(trace, frames, view.ghosts), motion_bounds(trace, frames), cams.back(), view.scene,
		           col * cw, height_ - (row + 1) * ch, cw, ch);
	}
	Image img = read();
	const Colour line{90, 90, 96};
	for (int c = 1; c < cols; c++)
		for (int y = 0; y < height_; y++) img.set(c * cw, y, line);
	for (int r = 1; r < rows; r++)
		for (int x = 0; x < width_; x++) img.set(x, r * ch, line);
	for (size_t i = 0; i < size_t(cols * rows); i++) {
		int col = int(i) % cols, row = int(i) / cols;
		if (i < cells.size()) {
			if (view.labels)
				draw_label(img, col * cw + 1, row * ch + 1, cw - 1, ch - 1, *cells[i].trace, frames_of(*cells[i].trace, view.test),
				           cams[i], cells[i].rank);
		} else {
			int scale = label_scale(ch);
			std::string text = "EMPTY";
			draw_text(img, col * cw + (cw - text_width(text, scale)) / 2, row * ch + (ch - glyph_height * scale) / 2, text,
			          Colour{120, 120, 128}, scale);
		}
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
