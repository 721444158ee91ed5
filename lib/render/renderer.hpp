// Whole images of traced motions: ghosted stills, single frames, and a grid
// of several motions side by side.
#pragma once
#include <memory>
#include <utility>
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
	bool labels = true;          // write the label (id, fitness, generation, travel) over the image
};

// The label's colours.  Tests look for them.
constexpr Colour label_text_colour{24, 24, 28};
constexpr Colour label_arrow_colour{0, 128, 96};
constexpr Colour label_backdrop{250, 250, 246};

// The lines of a motion's label: "#RANK ID" (the rank when > 0), then
// "FITNESS F  GEN G" (the generation when known); the arrow row follows.
std::vector<std::string> label_lines(const sim::Trace& trace, int rank = 0);
// The label's height in pixels at `scale` (three rows and their padding).
int label_height(int scale);
// The label's scale for an image or cell `height` pixels high.
int label_scale(int height);

// Writes the label of `trace` over the top-left of the region (x, y, w, h)
// of `img` (top-left origin): the lines, and an arrow in the direction the
// main body travels as `camera` sees it with how far it went, or
// "IN PLACE".  Returns the label's bottom-right corner.
std::pair<int, int> draw_label(Image& img, int x, int y, int w, int h, const sim::Trace& trace,
                               const std::vector<const sim::TraceFrame*>& frames, const Camera& camera, int rank = 0);

// The camera for one test of a trace: framed, or as given.
Camera choose_camera(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames,
                     const ViewOptions& view, double aspect);
Camera choose_camera(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames,
                     const ViewOptions& view, double aspect, const Margins& margins);

// One cell of a grid: a motion and its rank (from 1) in the label.
struct GridCell {
	const sim::Trace* trace = nullptr;
	int rank = 0;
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
	// Cells laid out row by row, cols x rows, each ghosted and labelled;
	// cells past the last motion say "EMPTY".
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
