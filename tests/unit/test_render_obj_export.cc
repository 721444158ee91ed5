// OBJ sequences (lib/render/obj_export.cc).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gp/sexpr.hpp"
#include "render/obj_export.hpp"
#include "render/renderer.hpp"
#include "sim/trace.hpp"
#include "render_fixture.hpp"

using namespace render;
namespace fs = std::filesystem;

namespace {

struct ObjCounts {
	int objects = 0, vertices = 0, faces = 0;
	bool indices_valid = true;
	std::vector<std::string> names;
};

// A small OBJ reader: counts, and checks every face index names a vertex.
ObjCounts parse_obj(const std::string& text) {
	ObjCounts c;
	std::istringstream in(text);
	std::string line;
	while (std::getline(in, line)) {
		std::istringstream l(line);
		std::string tag;
		l >> tag;
		if (tag == "o") {
			c.objects++;
			std::string name;
			l >> name;
			c.names.push_back(name);
		} else if (tag == "v") {
			double x, y, z;
			if (!(l >> x >> y >> z)) c.indices_valid = false;
			c.vertices++;
		} else if (tag == "f") {
			c.faces++;
			int idx, n = 0;
			while (l >> idx) {
				n++;
				if (idx < 1 || idx > c.vertices) c.indices_valid = false;
			}
			if (n < 3) c.indices_valid = false;
		}
	}
	return c;
}

}  // namespace

TEST(RenderObj, BoxesAreEightVerticesAndSixQuads) {
	sim::Trace t = fixture("slide.trace");
	ObjCounts c = parse_obj(frame_obj(t, t.frames[3]));
	EXPECT_EQ(c.objects, 1);
	EXPECT_EQ(c.vertices, 8);
	EXPECT_EQ(c.faces, 6);
	EXPECT_TRUE(c.indices_valid);
	EXPECT_EQ(c.names, std::vector<std::string>{"body"});
	// Frame 3 puts the unit cube at x = 3: its corners span 2.5 .. 3.5.
	std::string text = frame_obj(t, t.frames[3]);
	EXPECT_NE(text.find("v 2.5 0 -0.5"), std::string::npos) << text;
	EXPECT_NE(text.find("v 3.5 1 0.5"), std::string::npos) << text;
}

TEST(RenderObj, CreatureHasFiveBoxesAndABall) {
	sim::Trace t = fixture("creature.trace");
	ObjCounts c = parse_obj(frame_obj(t, t.frames[10]));
	EXPECT_EQ(c.objects, 6);
	EXPECT_EQ(c.names.back(), "ball");
	EXPECT_TRUE(c.indices_valid);
	EXPECT_GT(c.vertices, 5 * 8 + 20);
	EXPECT_GT(c.faces, 5 * 6 + 20);
}

TEST(RenderObj, SequenceWritesOneFilePerFrame) {
	sim::Trace t = fixture("creature.trace");
	std::string dir = temp_dir("obj");
	EXPECT_EQ(write_obj_sequence(t, 0, 1, dir), 60);
	EXPECT_TRUE(fs::exists(dir + "/frame-0001.obj"));
	EXPECT_TRUE(fs::exists(dir + "/frame-0060.obj"));
	EXPECT_FALSE(fs::exists(dir + "/frame-0061.obj"));
	EXPECT_EQ(parse_obj(gp::read_file(dir + "/frame-0060.obj")).objects, 6);
	fs::remove_all(dir);
	EXPECT_EQ(write_obj_sequence(t, 1, 10, dir), 6);
	int files = 0;
	for (auto& e : fs::directory_iterator(dir)) files += e.path().extension() == ".obj";
	EXPECT_EQ(files, 6);
	fs::remove_all(dir);
}
