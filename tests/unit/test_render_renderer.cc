// The renderer (lib/render/renderer.cc): real pixels of known poses, ghosts,
// fades, ground, grids, frame images and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gp/sexpr.hpp"
#include "render/font.hpp"
#include "render/ghost.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "sim/trace.hpp"
#include "render_fixture.hpp"

using namespace render;
namespace fs = std::filesystem;

namespace {

int distance(Colour a, Colour b) { return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b); }

bool near(Colour a, Colour b, int tolerance = 6) { return distance(a, b) <= tolerance; }

// Orange body: red well above blue, whatever the lighting.
bool is_body(Colour c) { return c.r > c.g && c.g > c.b && c.r - c.b > 60; }

bool is_ground(Colour c) { return near(c, ground_colour, 8) || near(c, ground_alt_colour, 8) || near(c, {158, 162, 150}, 8); }

// Where a world point lands in an image of this size seen by `cam`.
std::pair<int, int> project(const Camera& cam, Vec3 p, int w, int h) {
	Mat4 m = multiply(perspective(cam.fov, double(w) / h, 0.1, 100), look_at(cam.eye, cam.target, {0, 1, 0}));
	double x = m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], y = m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13];
	double ww = m[3] * p.x + m[7] * p.y + m[11] * p.z + m[15];
	return {int((x / ww + 1) / 2 * w), int((1 - y / ww) / 2 * h)};
}

// Runs of non-background pixels along one image row.
std::vector<std::pair<int, int>> blobs_on_row(const Image& img, int y) {
	std::vector<std::pair<int, int>> runs;
	bool inside = false;
	for (int x = 0; x < img.width; x++) {
		bool hit = !near(img.at(x, y), sky_colour, 6);
		if (hit && !inside) runs.push_back({x, x});
		if (hit) runs.back().second = x;
		inside = hit;
	}
	return runs;
}

// A side view of the sliding cube, which travels along x from 0 to 10.
ViewOptions side_view() {
	ViewOptions v;
	v.eye = Vec3{5, 0.5, 24};
	v.look = Vec3{5, 0.5, 0};
	v.scene.ground = false;
	return v;
}

}  // namespace

TEST(RenderPixels, GroundBelowSkyAboveBodyWhereItProjects) {
	sim::Trace t = fixture("cube.trace");
	Renderer r(320, 240);
	ViewOptions v;
	Image img = r.ghost_image(t, v);
	ASSERT_EQ(img.width, 320);
	ASSERT_EQ(img.height, 240);
	EXPECT_TRUE(near(img.at(160, 0), sky_colour, 0)) << "top row is sky";
	for (int x : {2, 160, 317}) EXPECT_TRUE(is_ground(img.at(x, 237))) << "bottom row is ground at x=" << x;
	Camera cam = frame_motion(t, test_frames(t, 0), 320.0 / 240);
	auto [px, py] = project(cam, {0, 0.5, 0}, 320, 240);
	EXPECT_TRUE(is_body(img.at(px, py))) << "cube centre projects to (" << px << "," << py << ")";
}

TEST(RenderPixels, NoGroundLeavesTheBackground) {
	sim::Trace t = fixture("cube.trace");
	Renderer r(320, 240);
	ViewOptions v;
	v.scene.ground = false;
	Image img = r.ghost_image(t, v);
	for (int x : {2, 160, 317}) EXPECT_TRUE(near(img.at(x, 237), sky_colour, 0));
	Camera cam = frame_motion(t, test_frames(t, 0), 320.0 / 240);
	auto [px, py] = project(cam, {0, 0.5, 0}, 320, 240);
	EXPECT_TRUE(is_body(img.at(px, py)));
}

TEST(RenderPixels, OneBlobPerGhost) {
	sim::Trace t = fixture("slide.trace");
	Renderer r(640, 200);
	ViewOptions v = side_view();
	v.ghosts.count = 4;
	EXPECT_EQ(blobs_on_row(r.ghost_image(t, v), 100).size(), 4u);
	v.ghosts.count = 0;
	v.ghosts.every = 5;
	EXPECT_EQ(blobs_on_row(r.ghost_image(t, v), 100).size(), 3u);
	v.ghosts.every = 0;
	v.ghosts.spacing = 1.5;  // 10, 8, 6, 4, 2, 0
	EXPECT_EQ(blobs_on_row(r.ghost_image(t, v), 100).size(), 6u);
}

TEST(RenderPixels, OlderGhostsAreLighter) {
	sim::Trace t = fixture("slide.trace");
	Renderer r(640, 200);
	ViewOptions v = side_view();
	v.ghosts.count = 4;
	Image img = r.ghost_image(t, v);
	auto blobs = blobs_on_row(img, 100);
	ASSERT_EQ(blobs.size(), 4u);
	std::vector<int> contrast;  // how far each blob's middle is from the background
	for (auto [a, b] : blobs) contrast.push_back(distance(img.at((a + b) / 2, 100), sky_colour));
	for (size_t k = 0; k + 1 < contrast.size(); k++) EXPECT_LT(contrast[k], contrast[k + 1]) << "ghost " << k;
	// The last is drawn in the full body colour.
	Colour last = img.at((blobs[3].first + blobs[3].second) / 2, 100);
	EXPECT_TRUE(is_body(last));
}

TEST(RenderPixels, GivenCameraIsUsed) {
	sim::Trace t = fixture("cube.trace");
	Renderer r(200, 200);
	ViewOptions v;
	v.scene.ground = false;
	v.eye = Vec3{0, 0.5, 10};
	v.look = Vec3{0, 0.5, 0};
	Image img = r.ghost_image(t, v);
	EXPECT_TRUE(is_body(img.at(100, 100)));
	v.look = Vec3{20, 0.5, 0};  // looking away to the side
	EXPECT_TRUE(near(r.ghost_image(t, v).at(100, 100), sky_colour, 0));
}

TEST(RenderPixels, SameInputSameBytes) {
	sim::Trace t = fixture("creature.trace");
	Renderer r(320, 180);
	ViewOptions v;
	Image a = r.ghost_image(t, v);
	Renderer other(320, 180);
	Image b = other.ghost_image(t, v);
	EXPECT_EQ(a.pixels, b.pixels);
	fs::path dir = fs::temp_directory_path() / ("render-test-" + std::to_string(getpid()));
	fs::create_directories(dir);
	for (const char* ext : {"png", "tif", "exr"}) {
		std::string p1 = (dir / (std::string("a.") + ext)).string(), p2 = (dir / (std::string("b.") + ext)).string();
		write_image(p1, a, {{"gp:id", "g7.i3"}});
		write_image(p2, b, {{"gp:id", "g7.i3"}});
		std::ifstream f1(p1, std::ios::binary), f2(p2, std::ios::binary);
		std::stringstream s1, s2;
		s1 << f1.rdbuf(), s2 << f2.rdbuf();
		EXPECT_FALSE(s1.str().empty());
		EXPECT_EQ(s1.str(), s2.str()) << ext;
	}
	fs::remove_all(dir);
}

TEST(RenderPixels, SecondTestAndBlendDriverColour) {
	sim::Trace t = fixture("creature.trace");
	Renderer r(320, 180);
	ViewOptions v;
	v.test = 1;
	Image img = r.ghost_image(t, v);
	// Frames from 45 on were driven by the second controller set: blue.
	bool blue = false;
	for (size_t i = 0; i < img.pixels.size(); i += 3)
		if (img.pixels[i + 2] > img.pixels[i] + 80) blue = true;
	EXPECT_TRUE(blue);
	v.test = 7;
	EXPECT_THROW(r.ghost_image(t, v), std::runtime_error);
}

TEST(RenderGrid, CellsHoldTheirMotionAndLabel) {
	sim::Trace cube = fixture("cube.trace"), slide = fixture("slide.trace");
	Renderer r(400, 200);
	ViewOptions v;
	v.scene.ground = false;
	Image img = r.grid_image({{&cube, 1}, {&slide, 2}}, 2, 1, v);
	for (int cell = 0; cell < 2; cell++) {
		int body = 0, text = 0;
		for (int y = 0; y < 200; y++)
			for (int x = cell * 200 + 1; x < cell * 200 + 199; x++) {
				Colour c = img.at(x, y);
				body += is_body(c);
				text += near(c, label_text_colour, 0);
			}
		EXPECT_GT(body, 50) << "cell " << cell;
		EXPECT_GT(text, 10) << "cell " << cell;
	}
	// The line between the cells.
	EXPECT_TRUE(near(img.at(200, 100), {90, 90, 96}, 0));
}

TEST(RenderFrames, OneImagePerFrame) {
	sim::Trace t = fixture("slide.trace");
	std::string dir = temp_dir("frames");
	Renderer r(64, 48);
	EXPECT_EQ(write_frame_images(r, t, ViewOptions{}, 1, dir, "png", {{"gp:id", "g2.i5"}}), 11);
	Image first = read_image(dir + "/frame-0001.png"), last = read_image(dir + "/frame-0011.png");
	EXPECT_EQ(first.width, 64);
	EXPECT_NE(first.pixels, last.pixels) << "the cube moved";
	fs::remove_all(dir);
}

TEST(RenderGrid, CellsPastTheLastMotionSayEmpty) {
	sim::Trace cube = fixture("cube.trace");
	Renderer r(400, 200);
	ViewOptions v;
	Image img = r.grid_image({{&cube, 1}}, 2, 1, v);
	int grey = 0, body = 0;
	for (int y = 0; y < 200; y++)
		for (int x = 201; x < 400; x++) grey += near(img.at(x, y), {120, 120, 128}, 0), body += is_body(img.at(x, y));
	EXPECT_GT(grey, 20) << "the empty cell says so";
	EXPECT_EQ(body, 0);
}

namespace {

// Pixels of one colour in a region, and their columns.
std::vector<int> columns_of(const Image& img, Colour c, int x0, int y0, int x1, int y1) {
	std::vector<int> xs;
	for (int y = y0; y < y1; y++)
		for (int x = x0; x < x1; x++)
			if (near(img.at(x, y), c, 0)) xs.push_back(x);
	return xs;
}

// More of the arrow's pixels in its right third than its left: the head
// points right.
int arrow_points(const std::vector<int>& xs) {
	if (xs.empty()) return 0;
	int lo = *std::min_element(xs.begin(), xs.end()), hi = *std::max_element(xs.begin(), xs.end());
	int left = 0, right = 0;
	for (int x : xs) left += x < lo + (hi - lo) / 3, right += x > hi - (hi - lo) / 3;
	return right > left ? 1 : left > right ? -1 : 0;
}

// The box around pixels that are not the sky.
struct Box {
	int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
Box content_box(const Image& img) {
	Box b;
	for (int y = 0; y < img.height; y++)
		for (int x = 0; x < img.width; x++)
			if (!near(img.at(x, y), sky_colour, 6))
				b.x0 = std::min(b.x0, x), b.y0 = std::min(b.y0, y), b.x1 = std::max(b.x1, x), b.y1 = std::max(b.y1, y);
	return b;
}

}  // namespace

TEST(RenderLabels, LinesNameIdFitnessAndGeneration) {
	sim::Trace t = fixture("creature.trace");
	EXPECT_EQ(label_lines(t, 0), (std::vector<std::string>{"g7.i3", "FITNESS 3.25"}));
	t.generation = 15;
	EXPECT_EQ(label_lines(t, 2), (std::vector<std::string>{"#2 g7.i3", "FITNESS 3.25  GEN 15"}));
}

TEST(RenderLabels, GhostImageCarriesTextAndAnArrowAlongTheTravel) {
	sim::Trace t = fixture("slide.trace");
	Renderer r(640, 360);
	ViewOptions v;
	Image img = r.ghost_image(t, v);
	int h = label_height(label_scale(360));
	EXPECT_GT(columns_of(img, label_text_colour, 0, 0, 320, h).size(), 100u) << "label text at the top left";
	std::vector<int> arrow = columns_of(img, label_arrow_colour, 0, 0, 320, h);
	EXPECT_GT(arrow.size(), 10u) << "an arrow in the label";
	EXPECT_EQ(arrow_points(arrow), 1) << "the framed side view has the travel going right";
	for (int y = 0; y < h; y++)
		for (int x = 0; x < 320; x++) ASSERT_FALSE(is_body(img.at(x, y))) << "a body under the label at " << x << "," << y;
	// Seen from the other side, the travel goes left, and so does the arrow.
	v.eye = Vec3{5, 0.5, -24};
	v.look = Vec3{5, 0.5, 0};
	EXPECT_EQ(arrow_points(columns_of(r.ghost_image(t, v), label_arrow_colour, 0, 0, 320, h)), -1);
	v.labels = false;
	EXPECT_TRUE(columns_of(r.ghost_image(t, v), label_text_colour, 0, 0, 640, 360).empty());
}

TEST(RenderLabels, AMotionInPlaceHasNoArrow) {
	sim::Trace t = fixture("cube.trace");
	Renderer r(320, 180);
	Image img = r.ghost_image(t, ViewOptions{});
	EXPECT_TRUE(columns_of(img, label_arrow_colour, 0, 0, 320, 180).empty());
	EXPECT_GT(columns_of(img, label_text_colour, 0, 0, 160, 60).size(), 50u);
}

TEST(RenderFraming, TheWholeMotionFillsTheImageInsideItsMargins) {
	for (const char* name : {"slide.trace", "creature.trace"}) {
		sim::Trace t = fixture(name);
		for (auto [w, h] : {std::pair{640, 360}, std::pair{300, 400}}) {
			Renderer r(w, h);
			ViewOptions v;
			v.scene.ground = false;
			v.labels = false;
			v.ghosts.count = int(test_frames(t, 0).size());  // every frame: the whole motion
			Box b = content_box(r.ghost_image(t, v));
			SCOPED_TRACE(std::string(name) + " " + std::to_string(w) + "x" + std::to_string(h));
			EXPECT_GE(b.x0, w * 3 / 100);
			EXPECT_GE(b.y0, h * 3 / 100);
			EXPECT_LE(b.x1, w - w * 3 / 100);
			EXPECT_LE(b.y1, h - h * 3 / 100);
			// Tight: one side or the other nearly fills the image.
			EXPECT_TRUE(b.x1 - b.x0 > w * 80 / 100 || b.y1 - b.y0 > h * 80 / 100)
			    << b.x0 << "," << b.y0 << " " << b.x1 << "," << b.y1;
		}
	}
}

TEST(RenderFraming, TheCameraLooksAcrossTheTravel) {
	sim::Trace t = fixture("slide.trace");  // travels along +x
	Camera cam = frame_motion(t, test_frames(t, 0), 16.0 / 9);
	Vec3 view = normalized(cam.target - cam.eye);
	EXPECT_LT(std::abs(view.x), std::sin(15 * M_PI / 180)) << "from the side, not from behind";
	EXPECT_LT(view.z, 0) << "the travel runs left to right";
	EXPECT_LT(view.y, 0) << "from a little above";
	EXPECT_GT(view.y, -std::sin(20 * M_PI / 180));
}
