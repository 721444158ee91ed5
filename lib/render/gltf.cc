#include "render/gltf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "gp/file.hpp"
#include "render/geometry.hpp"
#include "render/scene.hpp"

namespace render {

namespace {

// The binary chunk, built as little-endian floats and shorts (the machines
// this builds on are little-endian; glTF wants exactly that).
struct Bin {
	std::string bytes;
	size_t add_floats(const std::vector<float>& v) {
		align();
		size_t at = bytes.size();
		bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
		return at;
	}
	size_t add_shorts(const std::vector<uint16_t>& v) {
		align();
		size_t at = bytes.size();
		bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(uint16_t));
		return at;
	}
	void align() {
		while (bytes.size() % 4) bytes.push_back('\0');
	}
};

std::string num(double v) {
	if (!std::isfinite(v)) v = 0;
	char buf[32];
	std::snprintf(buf, sizeof buf, "%.9g", v);
	return buf;
}

std::string quoted(const std::string& s) {
	std::string out = "\"";
	for (char c : s) {
		if (c == '"' || c == '\\') out += '\\';
		if (static_cast<unsigned char>(c) < 0x20) continue;
		out += c;
	}
	return out + "\"";
}

struct Json {
	std::vector<std::string> buffer_views, accessors, meshes, materials, nodes, samplers, channels;

	// A buffer view and an accessor over it; returns the accessor index.
	size_t accessor(size_t offset, size_t length, int component, size_t count, const char* type,
	                const std::string& minmax = "", int target = 0) {
		std::string view = "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
		                   ",\"byteLength\":" + std::to_string(length);
		if (target) view += ",\"target\":" + std::to_string(target);
		buffer_views.push_back(view + "}");
		accessors.push_back("{\"bufferView\":" + std::to_string(buffer_views.size() - 1) +
		                    ",\"componentType\":" + std::to_string(component) + ",\"count\":" + std::to_string(count) +
		                    ",\"type\":\"" + type + "\"" + minmax + "}");
		return accessors.size() - 1;
	}
};

std::string join(const std::vector<std::string>& items) {
	std::string out = "[";
	for (size_t i = 0; i < items.size(); i++) out += (i ? "," : "") + items[i];
	return out + "]";
}

std::string vec_minmax(const std::vector<float>& v, int width) {
	std::vector<float> lo(width, INFINITY), hi(width, -INFINITY);
	for (size_t i = 0; i < v.size(); i++) {
		lo[i % width] = std::min(lo[i % width], v[i]);
		hi[i % width] = std::max(hi[i % width], v[i]);
	}
	std::string a = ",\"min\":[", b = "],\"max\":[";
	for (int k = 0; k < width; k++) a += (k ? "," : "") + num(lo[k]), b += (k ? "," : "") + num(hi[k]);
	return a + b + "]";
}

// A mesh from positions, normals and triangles; returns the mesh's primitive
// attribute text (without the material).
std::string mesh_primitive(Json& json, Bin& bin, const std::vector<float>& pos, const std::vector<float>& nor,
                           const std::vector<uint16_t>& idx) {
	size_t p = json.accessor(bin.add_floats(pos), pos.size() * 4, 5126, pos.size() / 3, "VEC3", vec_minmax(pos, 3), 34962);
	size_t n = json.accessor(bin.add_floats(nor), nor.size() * 4, 5126, nor.size() / 3, "VEC3", "", 34962);
	size_t i = json.accessor(bin.add_shorts(idx), idx.size() * 2, 5123, idx.size(), "SCALAR", "", 34963);
	return "\"attributes\":{\"POSITION\":" + std::to_string(p) + ",\"NORMAL\":" + std::to_string(n) +
	       "},\"indices\":" + std::to_string(i);
}

void unit_box(std::vector<float>& pos, std::vector<float>& nor, std::vector<uint16_t>& idx) {
	// Six faces, four corners each, so every face has its own normal.
	static const float faces[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
	for (int f = 0; f < 6; f++) {
		float n[3] = {faces[f][0], faces[f][1], faces[f][2]};
		int axis = n[0] != 0 ? 0 : n[1] != 0 ? 1 : 2;
		int u = (axis + 1) % 3, v = (axis + 2) % 3;
		float s = n[axis];
		const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
		uint16_t base = uint16_t(pos.size() / 3);
		for (const auto& c : corners) {
			float p[3];
			p[axis] = 0.5f * s;
			p[u] = 0.5f * c[0];
			p[v] = 0.5f * c[1];
			pos.insert(pos.end(), p, p + 3);
			nor.insert(nor.end(), n, n + 3);
		}
		// Counter-clockwise seen from outside.
		if (s > 0)
			idx.insert(idx.end(), {base, uint16_t(base + 1), uint16_t(base + 2), base, uint16_t(base + 2), uint16_t(base + 3)});
		else
			idx.insert(idx.end(), {base, uint16_t(base + 2), uint16_t(base + 1), base, uint16_t(base + 3), uint16_t(base + 2)});
	}
}

void unit_sphere(std::vector<float>& pos, std::vector<float>& nor, std::vector<uint16_t>& idx) {
	const SphereMesh& m = sphere_mesh();
	for (const Vec3& v : m.vertices) {
		float p[3] = {float(v.x), float(v.y), float(v.z)};
		pos.insert(pos.end(), p, p + 3);
		nor.insert(nor.end(), p, p + 3);
	}
	for (const auto& q : m.quads) {
		idx.insert(idx.end(), {uint16_t(q[0]), uint16_t(q[1]), uint16_t(q[2])});
		idx.insert(idx.end(), {uint16_t(q[0]), uint16_t(q[2]), uint16_t(q[3])});
	}
}

void put_u32(std::string& out, uint32_t v) {
	for (int k = 0; k < 4; k++) out.push_back(char((v >> (8 * k)) & 0xff));
}

}  // namespace

std::string gltf_binary(const sim::Trace& trace, int test, long stride) {
	std::vector<const sim::TraceFrame*> all = test_frames(trace, test);
	if (all.empty()) throw std::runtime_error("trace has no frames for test " + std::to_string(test));
	std::vector<const sim::TraceFrame*> frames;
	for (size_t i = 0; i < all.size(); i += size_t(std::max(1L, stride))) frames.push_back(all[i]);
	if (frames.back() != all.back()) frames.push_back(all.back());

	Json json;
	Bin bin;
	std::vector<float> pos, nor;
	std::vector<uint16_t> idx;
	unit_box(pos, nor, idx);
	std::string box = mesh_primitive(json, bin, pos, nor, idx);
	pos.clear(), nor.clear(), idx.clear();
	unit_sphere(pos, nor, idx);
	std::string sphere = mesh_primitive(json, bin, pos, nor, idx);

	std::vector<float> times;
	long first = frames[0]->step;
	for (const sim::TraceFrame* f : frames) times.push_back(float(double(f->step - first) * trace.dt));
	size_t time_acc = json.accessor(bin.add_floats(times), times.size() * 4, 5126, times.size(), "SCALAR",
	                                vec_minmax(times, 1));

	std::vector<std::string> scene_nodes;
	for (size_t b = 0; b < trace.shapes.size(); b++) {
		const sim::Shape& s = trace.shapes[b];
		bool is_ball = s.kind == sim::Shape::Sphere;
		Colour c = is_clip_body(s.body) ? clip_colour : is_ball ? ball_colour : body_colours[0];
		json.materials.push_back("{\"name\":" + quoted(s.body) + ",\"pbrMetallicRoughness\":{\"baseColorFactor\":[" +
		                         num(c.r / 255.0) + "," + num(c.g / 255.0) + "," + num(c.b / 255.0) +
		                         ",1],\"metallicFactor\":0,\"roughnessFactor\":0.8}}");
		json.meshes.push_back("{\"name\":" + quoted(s.body) + ",\"primitives\":[{" + (is_ball ? sphere : box) +
		                      ",\"material\":" + std::to_string(json.materials.size() - 1) + "}]}");
		std::vector<float> t, r;
		for (const sim::TraceFrame* f : frames) {
			const sim::Pose& p = b < f->poses.size() ? f->poses[b] : sim::Pose{};
			t.insert(t.end(), {float(p.pos[0]), float(p.pos[1]), float(p.pos[2])});
			// ODE's w x y z as glTF's x y z w.
			double w = p.quat[0], x = p.quat[1], y = p.quat[2], z = p.quat[3];
			double len = std::sqrt(w * w + x * x + y * y + z * z);
			if (!(len > 0)) w = 1, x = y = z = 0, len = 1;
			r.insert(r.end(), {float(x / len), float(y / len), float(z / len), float(w / len)});
		}
		size_t ta = json.accessor(bin.add_floats(t), t.size() * 4, 5126, frames.size(), "VEC3", vec_minmax(t, 3));
		size_t ra = json.accessor(bin.add_floats(r), r.size() * 4, 5126, frames.size(), "VEC4");
		double sx = is_ball ? s.size[0] : s.size[0], sy = is_ball ? s.size[0] : s.size[1],
		       sz = is_ball ? s.size[0] : s.size[2];
		size_t node = json.nodes.size();
		json.nodes.push_back("{\"name\":" + quoted(s.body) + ",\"mesh\":" + std::to_string(json.meshes.size() - 1) +
		                     ",\"scale\":[" + num(sx) + "," + num(sy) + "," + num(sz) + "],\"translation\":[" +
		                     num(t[0]) + "," + num(t[1]) + "," + num(t[2]) + "],\"rotation\":[" + num(r[0]) + "," +
		                     num(r[1]) + "," + num(r[2]) + "," + num(r[3]) + "]}");
		scene_nodes.push_back(std::to_string(node));
		for (auto [acc, path] : {std::pair<size_t, const char*>{ta, "translation"}, {ra, "rotation"}}) {
			json.samplers.push_back("{\"input\":" + std::to_string(time_acc) + ",\"output\":" + std::to_string(acc) +
			                        ",\"interpolation\":\"LINEAR\"}");
			json.channels.push_back("{\"sampler\":" + std::to_string(json.samplers.size() - 1) +
			                        ",\"target\":{\"node\":" + std::to_string(node) + ",\"path\":\"" + path + "\"}}");
		}
	}
	// Water: its surface as one translucent, two-sided square over the whole
	// motion and 20 beyond, as ghost images draw it.
	if (trace.water && std::isfinite(trace.surface)) {
		double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
		for (const sim::TraceFrame* f : frames)
			for (const sim::Pose& p : f->poses)
				for (int k = 0; k < 2; k++) {
					lo[k] = std::min(lo[k], p.pos[k * 2]);
					hi[k] = std::max(hi[k], p.pos[k * 2]);
				}
		if (!(lo[0] <= hi[0])) lo[0] = hi[0] = lo[1] = hi[1] = 0;
		const std::vector<float> quad = {-0.5f, 0, -0.5f, 0.5f, 0, -0.5f, 0.5f, 0, 0.5f, -0.5f, 0, 0.5f};
		const std::vector<float> up = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
		const std::vector<uint16_t> tris = {0, 2, 1, 0, 3, 2};
		std::string square = mesh_primitive(json, bin, quad, up, tris);
		json.materials.push_back("{\"name\":\"water\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[" +
		                         num(water_colour.r / 255.0) + "," + num(water_colour.g / 255.0) + "," +
		                         num(water_colour.b / 255.0) + "," + num(water_opacity) +
		                         "],\"metallicFactor\":0,\"roughnessFactor\":0.2},\"alphaMode\":\"BLEND\",\"doubleSided\":true}");
		json.meshes.push_back("{\"name\":\"water\",\"primitives\":[{" + square +
		                      ",\"material\":" + std::to_string(json.materials.size() - 1) + "}]}");
		scene_nodes.push_back(std::to_string(json.nodes.size()));
		json.nodes.push_back("{\"name\":\"water\",\"mesh\":" + std::to_string(json.meshes.size() - 1) + ",\"scale\":[" +
		                     num(hi[0] - lo[0] + 40) + ",1," + num(hi[1] - lo[1] + 40) + "],\"translation\":[" +
		                     num(0.5 * (lo[0] + hi[0])) + "," + num(trace.surface) + "," + num(0.5 * (lo[1] + hi[1])) +
		                     "]}");
	}
	bin.align();
	std::string name = trace.id.empty() ? "motion" : trace.id;
	char extras[256];
	std::snprintf(extras, sizeof extras, "{\"id\":%s,\"character\":%s,\"fitness\":%s,\"test\":%d,\"frames\":%zu}",
	              quoted(trace.id).c_str(), quoted(trace.character).c_str(), num(trace.fitness).c_str(), test,
	              frames.size());
	std::string text = "{\"asset\":{\"version\":\"2.0\",\"generator\":\"ghost-render (gp toolkit) " +
	                   std::string(GP_VERSION) + "\"},\"scene\":0,\"scenes\":[{\"name\":" + quoted(name) +
	                   ",\"nodes\":" + join(scene_nodes) + ",\"extras\":" + extras + "}],\"nodes\":" + join(json.nodes) +
	                   ",\"meshes\":" + join(json.meshes) + ",\"materials\":" + join(json.materials) +
	                   ",\"animations\":[{\"name\":" + quoted(name) + ",\"samplers\":" + join(json.samplers) +
	                   ",\"channels\":" + join(json.channels) + "}],\"accessors\":" + join(json.accessors) +
	                   ",\"bufferViews\":" + join(json.buffer_views) +
	                   ",\"buffers\":[{\"byteLength\":" + std::to_string(bin.bytes.size()) + "}]}";
	while (text.size() % 4) text.push_back(' ');
	std::string out = "glTF";
	put_u32(out, 2);
	put_u32(out, uint32_t(12 + 8 + text.size() + 8 + bin.bytes.size()));
	put_u32(out, uint32_t(text.size()));
	out += "JSON";
	out += text;
	put_u32(out, uint32_t(bin.bytes.size()));
	out += std::string("BIN\0", 4);
	out += bin.bytes;
	return out;
}

int write_gltf(const sim::Trace& trace, int test, long stride, const std::string& path) {
	std::string bytes = gltf_binary(trace, test, stride);
	gp::write_file(path, bytes);
	uint32_t frames = 0;
	std::vector<const sim::TraceFrame*> all = test_frames(trace, test);
	for (size_t i = 0; i < all.size(); i += size_t(std::max(1L, stride))) frames++;
	if ((all.size() - 1) % size_t(std::max(1L, stride))) frames++;
	return int(frames);
}

}  // namespace render
