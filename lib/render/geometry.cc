#include "render/geometry.hpp"

#include <vector>

namespace render {

Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 multiply(const Mat4& a, const Mat4& b) {
	Mat4 r{};
	for (int col = 0; col < 4; col++)
		for (int row = 0; row < 4; row++) {
			double s = 0;
			for (int k = 0; k < 4; k++) s += a[k * 4 + row] * b[col * 4 + k];
			r[col * 4 + row] = s;
		}
	return r;
}

// The rotation matrix of a quaternion, as ODE's dRfromQ builds it.
static void rotation_rows(const sim::Pose& p, double r[3][3]) {
	double w = p.quat[0], x = p.quat[1], y = p.quat[2], z = p.quat[3];
	double n = w * w + x * x + y * y + z * z;
	double s = n > 0 ? 2 / n : 0;  // tolerates unnormalised quaternions in hand-written traces
	r[0][0] = 1 - s * (y * y + z * z), r[0][1] = s * (x * y - w * z), r[0][2] = s * (x * z + w * y);
	r[1][0] = s * (x * y + w * z), r[1][1] = 1 - s * (x * x + z * z), r[1][2] = s * (y * z - w * x);
	r[2][0] = s * (x * z - w * y), r[2][1] = s * (y * z + w * x), r[2][2] = 1 - s * (x * x + y * y);
}

Mat4 pose_matrix(const sim::Pose& p) {
	double r[3][3];
	rotation_rows(p, r);
	Mat4 m = identity();
	for (int row = 0; row < 3; row++)
		for (int col = 0; col < 3; col++) m[col * 4 + row] = r[row][col];
	m[12] = p.pos[0], m[13] = p.pos[1], m[14] = p.pos[2];
	return m;
}

Vec3 rotate(const sim::Pose& p, Vec3 v) {
	double r[3][3];
	rotation_rows(p, r);
	return {r[0][0] * v.x + r[0][1] * v.y + r[0][2] * v.z, r[1][0] * v.x + r[1][1] * v.y + r[1][2] * v.z,
	        r[2][0] * v.x + r[2][1] * v.y + r[2][2] * v.z};
}

Vec3 transform_point(const Mat4& m, Vec3 p) {
	return {m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13],
	        m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14]};
}

Mat4 look_at(Vec3 eye, Vec3 target, Vec3 up) {
	Vec3 f = normalized(target - eye);
	Vec3 s = normalized(cross(f, up));
	Vec3 u = cross(s, f);
	Mat4 m = identity();
	m[0] = s.x, m[4] = s.y, m[8] = s.z;
	m[1] = u.x, m[5] = u.y, m[9] = u.z;
	m[2] = -f.x, m[6] = -f.y, m[10] = -f.z;
	m[12] = -dot(s, eye), m[13] = -dot(u, eye), m[14] = dot(f, eye);
	return m;
}

Mat4 perspective(double fov_degrees, double aspect, double near, double far) {
	double f = 1 / std::tan(fov_degrees * M_PI / 360);
	Mat4 m{};
	m[0] = f / aspect;
	m[5] = f;
	m[10] = (far + near) / (near - far);
	m[11] = -1;
	m[14] = 2 * far * near / (near - far);
	return m;
}

std::array<Vec3, 8> box_corners(const double size[3]) {
	std::array<Vec3, 8> c;
	for (int i = 0; i < 8; i++)
		c[i] = {(i & 1 ? 0.5 : -0.5) * size[0], (i & 2 ? 0.5 : -0.5) * size[1], (i & 4 ? 0.5 : -0.5) * size[2]};
	return c;
}

static SphereMesh make_sphere_mesh(int slices, int stacks) {
	SphereMesh m;
	for (int i = 0; i <= stacks; i++) {
		double polar = M_PI * i / stacks;
		for (int j = 0; j < slices; j++) {
			double az = 2 * M_PI * j / slices;
			m.vertices.push_back({std::sin(polar) * std::cos(az), std::cos(polar), std::sin(polar) * std::sin(az)});
		}
	}
	for (int i = 0; i < stacks; i++)
		for (int j = 0; j < slices; j++) {
			int a = i * slices + j, b = i * slices + (j + 1) % slices;
			// Counter-clockwise seen from outside.
			m.quads.push_back({a, b, b + slices, a + slices});
		}
	return m;
}

const SphereMesh& sphere_mesh() {
	static const SphereMesh mesh = make_sphere_mesh(12, 8);
	return mesh;
}

}  // namespace render
