#include "render/obj_export.hpp"

#include <algorithm>
#include <stdexcept>

#include "gp/sexpr.hpp"
#include "gp/file.hpp"
#include "render/geometry.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "render/scene.hpp"

namespace render {

static void append_vertex(std::string& out, Vec3 v) {
	out += "v ";
	gp::append_number(out, v.x);
	out += ' ';
	gp::append_number(out, v.y);
	out += ' ';
	gp::append_number(out, v.z);
	out += '\n';
}

static void append_face(std::string& out, const int* idx, int n, int base) {
	out += 'f';
	for (int k = 0; k < n; k++) out += ' ' + std::to_string(base + idx[k]);
	out += '\n';
}

std::string frame_obj(const sim::Trace& trace, const sim::TraceFrame& frame) {
	std::string out = "# " + (trace.id.empty() ? std::string("trace") : trace.id) + " test " +
	                  std::to_string(frame.test) + " step " + std::to_string(frame.step) + "\n";
	int base = 1;  // OBJ vertex numbers are file-wide, from 1
	for (size_t i = 0; i < trace.shapes.size() && i < frame.poses.size(); i++) {
		const sim::Shape& shape = trace.shapes[i];
		Mat4 m = pose_matrix(frame.poses[i]);
		out += "o " + shape.body + "\n";
		if (shape.kind == sim::Shape::Box) {
			for (const Vec3& c : box_corners(shape.size)) append_vertex(out, transform_point(m, c));
			static const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
			                                {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
			for (const auto& f : faces) append_face(out, f, 4, base);
			base += 8;
			continue;
		}
		const SphereMesh& mesh = sphere_mesh();
		for (const Vec3& v : mesh.vertices) append_vertex(out, transform_point(m, v * shape.size[0]));
		for (const auto& q : mesh.quads) {
			// Quads at the poles repeat a vertex; write them as triangles.
			int f[4], n = 0;
			for (int k = 0; k < 4; k++)
				if (std::find(f, f + n, q[k]) == f + n &&
				    !(n > 0 && length(mesh.vertices[q[k]] - mesh.vertices[f[n - 1]]) < 1e-9))
					f[n++] = q[k];
			if (n >= 3) append_face(out, f, n, base);
		}
		base += int(mesh.vertices.size());
	}
	return out;
}

int write_obj_sequence(const sim::Trace& trace, int test, long stride, const std::string& dir) {
	std::vector<const sim::TraceFrame*> frames = test_frames(trace, test);
	if (frames.empty()) throw std::runtime_error("trace has no frames for test " + std::to_string(test));
	make_directories(dir);
	int written = 0;
	for (size_t i = 0; i < frames.size(); i += size_t(std::max(1L, stride)))
		gp::write_file(dir + "/" + frame_name(++written) + ".obj", frame_obj(trace, *frames[i]));
	return written;
}

}  // namespace render
