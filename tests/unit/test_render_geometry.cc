// Vectors, quaternions and matrices (lib/render/geometry.cc).
#include <gtest/gtest.h>

#include <cmath>

#include "render/geometry.hpp"

using namespace render;

TEST(RenderGeometry, QuaternionTurnsLikeODE) {
	// 90 degrees about y takes +x to -z.
	sim::Pose p;
	double s = std::sqrt(0.5);
	p.quat[0] = s, p.quat[2] = s;
	Vec3 v = rotate(p, {1, 0, 0});
	EXPECT_NEAR(v.x, 0, 1e-12);
	EXPECT_NEAR(v.z, -1, 1e-12);
	p.pos[1] = 2;
	Vec3 q = transform_point(pose_matrix(p), {0, 0, 1});
	EXPECT_NEAR(q.x, 1, 1e-12);
	EXPECT_NEAR(q.y, 2, 1e-12);
}
