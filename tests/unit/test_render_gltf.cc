// glTF export (lib/render/gltf.cc): a motion in water carries its surface
// as a node of its own, translucent and at the surface's height; one on land
// has none.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "render/gltf.hpp"
#include "sim/trace.hpp"

namespace {

sim::Trace two_boxes(bool water, double surface) {
	sim::Trace t;
	t.id = "g1.i0";
	t.character = "test";
	t.water = water;
	t.surface = surface;
	for (const char* name : {"a", "b"}) {
		sim::Shape s;
		s.body = name;
		t.shapes.push_back(s);
	}
	for (long k = 0; k < 3; k++) {
		sim::TraceFrame f;
		f.step = k;
		f.poses.resize(2);
		f.poses[0].pos[0] = double(k), f.poses[0].pos[1] = 2;
		f.poses[1].pos[2] = -2.0 * double(k), f.poses[1].pos[1] = 3;
		t.frames.push_back(f);
	}
	return t;
}

// The JSON chunk of a .glb.
std::string json_of(const std::string& glb) {
	uint32_t length;
	std::memcpy(&length, glb.data() + 12, 4);
	EXPECT_EQ(glb.substr(16, 4), "JSON");
	return glb.substr(20, length);
}

}  // namespace

TEST(Gltf, WaterSurfaceIsANodeOfItsOwn) {
	std::string j = json_of(render::gltf_binary(two_boxes(true, 10), 0, 1));
	size_t node = j.find("{\"name\":\"water\",\"mesh\":");
	ASSERT_NE(node, std::string::npos) << j;
	// Over the bodies' span (x 0 to 2, z -4 to 0) and 20 beyond, at the surface.
	EXPECT_NE(j.find("\"scale\":[42,1,44],\"translation\":[1,10,-2]", node), std::string::npos) << j;
	// Translucent in the water's colour, seen from above and below.
	size_t mat = j.find("{\"name\":\"water\",\"pbrMetallicRoughness\"");
	ASSERT_NE(mat, std::string::npos);
	std::string m = j.substr(mat, j.find("}}", j.find("\"doubleSided\"", mat)) - mat);
	EXPECT_NE(m.find("\"baseColorFactor\":[0.156862745,0.431372549,0.666666667,0.35]"), std::string::npos) << m;
	EXPECT_NE(m.find("\"alphaMode\":\"BLEND\""), std::string::npos);
	EXPECT_NE(m.find("\"doubleSided\":true"), std::string::npos);
	// The scene lists it after the bodies; it is not animated.
	EXPECT_NE(j.find("\"nodes\":[0,1,2]"), std::string::npos);
	EXPECT_EQ(j.find("\"node\":2"), std::string::npos);
}

TEST(Gltf, NoWaterNoSurface) {
	EXPECT_EQ(json_of(render::gltf_binary(two_boxes(false, 0), 0, 1)).find("\"water\""), std::string::npos);
	// Water that fills the world has no surface to draw.
	EXPECT_EQ(json_of(render::gltf_binary(two_boxes(true, HUGE_VAL), 0, 1)).find("\"water\""), std::string::npos);
}
