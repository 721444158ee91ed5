// Drawing a traced character with fixed-function OpenGL: lit boxes and
// spheres, a checked ground plane with flat shadows, a water surface for a
// character in a medium, and a camera that frames the motion.
#pragma once
#include <string>
#include <vector>

#include "render/geometry.hpp"
#include "render/image.hpp"
#include "sim/trace.hpp"

namespace render {

// The palette.  Tests look for these colours in rendered images.
constexpr Colour sky_colour{236, 239, 243};
constexpr Colour ground_colour{166, 170, 158};      // light tiles
constexpr Colour ground_alt_colour{150, 154, 142};  // dark tiles
constexpr Colour shadow_colour{112, 115, 106};
// Bodies are coloured by the controller set that drove the frame, so a
// blend shows where it switched (as the thesis viewer did).
constexpr Colour body_colours[] = {{222, 120, 40}, {50, 110, 210}};
constexpr Colour ball_colour{200, 40, 48};
// A character in water (a trace with (water Y)): the background is tinted
// and the surface drawn as a translucent plane of water_colour.
constexpr Colour water_background_colour{176, 206, 222};
constexpr Colour water_colour{40, 110, 170};
constexpr double water_opacity = 0.35;
// A motion capture clip's skeleton, drawn beside the character (bodies
// named clip:JOINT in a trace).
constexpr Colour clip_colour{46, 158, 106};
inline bool is_clip_body(const std::string& name) { return name.compare(0, 5, "clip:") == 0; }

struct Camera {
	Vec3 eye{0, 5, 20}, target{0, 0, 0};
	double fov = 40;  // vertical, degrees
};

struct SceneOptions {
	bool ground = true;
	bool shadows = true;
};

// One still of the motion, faded toward the background by `fade`
// (0 opaque .. 1 gone).
struct Still {
	const sim::TraceFrame* frame = nullptr;
	double fade = 0;
};

// The frames of one test of a trace, in order.
std::vector<const sim::TraceFrame*> test_frames(const sim::Trace& trace, int test);

// Corners of the box that holds every body in every frame.
struct Bounds {
	Vec3 min, max;
};
Bounds motion_bounds(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames);

// Space kept clear around the framed motion, as fractions of the image's
// width (left, right) and height (top, bottom).
struct Margins {
	double left = 0.05, right = 0.05, top = 0.05, bottom = 0.05;
};

// A view from the side of the main body's travel (so it moves left to
// right), a little in front and above, at the distance and offset that fit
// every body of every frame inside the image less the margins.
Camera frame_motion(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames, double aspect,
                    double fov = 40, const Margins& margins = {});

// The horizontal direction of the main body's travel (first frame to last);
// {1, 0, 0} for a motion that stays in place.
Vec3 travel_direction(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames);

// Draws the stills into the current GL context's viewport (GL pixel
// coordinates: origin bottom-left), clearing it first.  `motion` is the
// bounds of the whole motion, so the ground stays put from frame to frame.
void draw_scene(const sim::Trace& trace, const std::vector<Still>& stills, const Bounds& motion, const Camera& camera,
                const SceneOptions& options, int x, int y, int width, int height);

}  // namespace render
