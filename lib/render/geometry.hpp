// Small vector maths for placing bodies and cameras.  Plain doubles; GL gets
// column-major 4x4 matrices.
#pragma once
#include <array>
#include <cmath>

#include "sim/trace.hpp"

namespace render {

struct Vec3 {
	double x = 0, y = 0, z = 0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double length(Vec3 a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(Vec3 a) {
	double l = length(a);
	return l > 0 ? a * (1 / l) : Vec3{0, 0, 0};
}

// Column-major, as glLoadMatrixd wants.
using Mat4 = std::array<double, 16>;

Mat4 identity();
Mat4 multiply(const Mat4& a, const Mat4& b);  // a * b
// The body-to-world transform of a pose (ODE quaternion w x y z).
Mat4 pose_matrix(const sim::Pose& p);
// The same rotation applied to a vector (no translation).
Vec3 rotate(const sim::Pose& p, Vec3 v);
Vec3 transform_point(const Mat4& m, Vec3 p);
Mat4 look_at(Vec3 eye, Vec3 target, Vec3 up);
// A perspective projection; fov is vertical, in degrees.
Mat4 perspective(double fov_degrees, double aspect, double near, double far);

inline Vec3 position(const sim::Pose& p) { return {p.pos[0], p.pos[1], p.pos[2]}; }

// The 8 corners of a box of full side lengths `size`, in body coordinates,
// ordered by bits: x from bit 0, y from bit 1, z from bit 2.
std::array<Vec3, 8> box_corners(const double size[3]);

// A low-poly sphere: rings of vertices from pole to pole.
struct SphereMesh {
	std::vector<Vec3> vertices;            // unit sphere
	std::vector<std::array<int, 4>> quads;  // indices; pole quads repeat a vertex
};
const SphereMesh& sphere_mesh();

}  // namespace render
