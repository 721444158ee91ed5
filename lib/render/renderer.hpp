// Whole images of traced motions: ghosted stills, single frames, and a grid
// of several motions side by side.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/ghost.hpp"
#include "render/gl_context.hpp"
#include "render/image.hpp"
#include "render/scene.hpp"

namespace render {

struct ViewOptions {
	int test = 0;                // which test of the trace to show
	std::optional<Vec3> eye;     // given camera position, else framed
	std::optional<Vec3> look;    // given target, else the motion's centre
	double fov = 40;             // vertical, degrees
	SceneOptions scene;
	GhostOptions ghosts;
};

// The camera for one test of a trace: framed, or as given.
Camera choose_camera(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames,
                     const ViewOptions& view, double aspect);

// One cell of a grid: a motion and the label written over it.
struct GridCell {
	const sim::Trace* trace = nullptr;
	std::string label;
};

class Renderer {
public:
	// Throws std::runtime_error when no GL context can be made.
	Renderer(int width, int height);

	// The ghosted stills of one test of the trace.
	Image ghost_image(const sim::Trace& trace, const ViewOptions& view);
	// One frame alone, seen by `camera`, over the ground of the whole motion.
	Image frame_image(const sim::Trace& trace, const sim::TraceFrame& frame, const Bounds& motion,
	                  const Camera& camera, const ViewOptions& view);
	// Cells laid out row by row, cols x rows, each ghosted and labelled.
	Image grid_image(const std::vector<GridCell>& cells, int cols, int rows, const ViewOptions& view);

	int width() const { return width_; }
	int height() const { return height_; }

private:
	Image read();
	std::unique_ptr<GLContext> context_;
	int width_, height_;
};

// Writes one image per frame of the test (every `stride` frames) as
// dir/frame-0001.EXT ...; returns the number written.
int write_frame_images(Renderer& renderer, const sim::Trace& trace, const ViewOptions& view, long stride,
                       const std::string& dir, const std::string& extension, const ImageMetadata& meta);

// "frame-0001" for index 1.
std::string frame_name(int index);

}  // namespace render
