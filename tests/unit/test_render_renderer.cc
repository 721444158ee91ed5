// The renderer (lib/render/renderer.cc): real pixels of known poses, ghosts,
// fades, ground, grids, frame images and determinism.
#include <gtest/gtest.h>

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
	Image img = r.grid_image({{&cube, "#1 4.31"}, {&slide, "#2 1"}}, 2, 1, v);
	for (int cell = 0; cell < 2; cell++) {
		int body = 0, text = 0;
		for (int y = 0; y < 200; y++)
			for (int x = cell * 200 + 1; x < cell * 200 + 199; x++) {
				Colour c = img.at(x, y);
				body += is_body(c);
				text += near(c, {30, 30, 34}, 0);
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
