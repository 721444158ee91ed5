#include "render/scene.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>

namespace render {

namespace {

// Light directions (toward the light), in world coordinates, y up.
const Vec3 key_light{0.35, 1.0, 0.55};
const Vec3 fill_light{-0.6, 0.35, -0.5};

struct Rgb {
	double r, g, b;
};

Rgb to_rgb(Colour c) { return {c.r / 255.0, c.g / 255.0, c.b / 255.0}; }

Rgb mix(Rgb a, Rgb b, double t) { return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t}; }

double bounding_radius(const sim::Shape& s) {
	if (s.kind == sim::Shape::Sphere) return s.size[0];
	return 0.5 * std::sqrt(s.size[0] * s.size[0] + s.size[1] * s.size[1] + s.size[2] * s.size[2]);
}

// A round tile size near a tenth of the scene: 1, 2 or 5 times a power of ten.
double tile_size(double scene_size) {
	double target = std::max(scene_size, 1e-6) / 10;
	double p = std::pow(10.0, std::floor(std::log10(target)));
	for (double m : {1.0, 2.0, 5.0, 10.0})
		if (m * p >= target) return m * p;
	return 10 * p;
}

void set_colour(Rgb c) { glColor3d(c.r, c.g, c.b); }

// The world-space vertices of one body in one pose, as quads with a normal
// per vertex.
struct Quad {
	Vec3 v[4], n[4];
};

void body_quads(const sim::Shape& shape, const sim::Pose& pose, std::vector<Quad>& out) {
	Mat4 m = pose_matrix(pose);
	if (shape.kind == sim::Shape::Box) {
		std::array<Vec3, 8> c = box_corners(shape.size);
		// Faces by corner bits (x=1, y=2, z=4), counter-clockwise from outside.
		static const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
		                                {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
		static const Vec3 normals[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
		for (int f = 0; f < 6; f++) {
			Quad q;
			Vec3 n = rotate(pose, normals[f]);
			for (int k = 0; k < 4; k++) q.v[k] = transform_point(m, c[faces[f][k]]), q.n[k] = n;
			out.push_back(q);
		}
		return;
	}
	const SphereMesh& mesh = sphere_mesh();
	double r = shape.size[0];
	for (const auto& idx : mesh.quads) {
		Quad q;
		for (int k = 0; k < 4; k++) {
			Vec3 u = mesh.vertices[idx[k]];
			q.v[k] = transform_point(m, u * r);
			q.n[k] = rotate(pose, u);
		}
		out.push_back(q);
	}
}

// The colour of the driving controller set; a weighted blend of two sets
// mixes their colours by the weight.
Rgb background(const sim::Trace& trace) { return to_rgb(trace.water ? water_background_colour : sky_colour); }

Rgb still_colour(const sim::Shape& shape, const sim::TraceFrame& frame, double fade, Rgb behind) {
	Rgb base = to_rgb(ball_colour);
	if (is_clip_body(shape.body)) {
		base = to_rgb(clip_colour);
	} else if (shape.kind != sim::Shape::Sphere) {
		base = to_rgb(body_colours[frame.driver == 0 ? 0 : 1]);
		if (frame.blend > 0) base = mix(to_rgb(body_colours[0]), to_rgb(body_colours[1]), std::min(frame.blend, 1.0));
	}
	return mix(base, behind, fade);
}

void set_lights() {
	glEnable(GL_LIGHTING);
	glEnable(GL_COLOR_MATERIAL);
	glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
	glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
	GLfloat ambient[] = {0.38f, 0.38f, 0.40f, 1};
	glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
	GLfloat none[] = {0, 0, 0, 1};
	GLfloat key_diffuse[] = {0.62f, 0.62f, 0.60f, 1};
	GLfloat fill_diffuse[] = {0.22f, 0.23f, 0.26f, 1};
	Vec3 k = normalized(key_light), f = normalized(fill_light);
	GLfloat key_pos[] = {float(k.x), float(k.y), float(k.z), 0};
	GLfloat fill_pos[] = {float(f.x), float(f.y), float(f.z), 0};
	glEnable(GL_LIGHT0);
	glLightfv(GL_LIGHT0, GL_AMBIENT, none);
	glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
	glLightfv(GL_LIGHT0, GL_SPECULAR, none);
	glLightfv(GL_LIGHT0, GL_POSITION, key_pos);
	glEnable(GL_LIGHT1);
	glLightfv(GL_LIGHT1, GL_AMBIENT, none);
	glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
	glLightfv(GL_LIGHT1, GL_SPECULAR, none);
	glLightfv(GL_LIGHT1, GL_POSITION, fill_pos);
	glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, none);
}

void ground_rect(double x0, double z0, double x1, double z1) {
	glVertex3d(x0, 0, z0), glVertex3d(x0, 0, z1), glVertex3d(x1, 0, z1), glVertex3d(x1, 0, z0);
}

// A checked plane under the motion, its contrast fading with distance so
// far tiles do not shimmer, and plain ground out to the far distance.
void draw_ground(const Bounds& b, double far_extent) {
	Vec3 size = b.max - b.min;
	double tile = tile_size(std::max({size.x, size.y, size.z}));
	double margin = 30 * tile;
	double x0 = std::floor((b.min.x - margin) / tile) * tile, x1 = std::ceil((b.max.x + margin) / tile) * tile;
	double z0 = std::floor((b.min.z - margin) / tile) * tile, z1 = std::ceil((b.max.z + margin) / tile) * tile;
	Rgb light = to_rgb(ground_colour), dark = to_rgb(ground_alt_colour), plain = mix(light, dark, 0.5);
	double cx = (b.min.x + b.max.x) / 2, cz = (b.min.z + b.max.z) / 2;
	double reach = std::max(x1 - x0, z1 - z0) / 2;
	auto contrast = [&](double x, double z) {
		double d = std::max(std::abs(x - cx) - size.x / 2, std::abs(z - cz) - size.z / 2);
		return std::clamp(1.0 - std::max(d, 0.0) / (reach - std::max(size.x, size.z) / 2 + 1e-9), 0.0, 1.0);
	};
	glDisable(GL_LIGHTING);
	glShadeModel(GL_SMOOTH);
	// Plain ground out to the far distance, the checks drawn over it: a
	// separate ring around the checks would leave pixel cracks where their
	// edges meet.  The plain quad writes no depth: its interpolated depth,
	// over a quad this large, is too coarse to lose reliably to the checks.
	glDepthMask(GL_FALSE);
	glBegin(GL_QUADS);
	set_colour(plain);
	ground_rect(cx - far_extent, cz - far_extent, cx + far_extent, cz + far_extent);
	glEnd();
	glDepthMask(GL_TRUE);
	glEnable(GL_POLYGON_OFFSET_FILL);
	glPolygonOffset(-1, -2);
	glBegin(GL_QUADS);
	long nx = std::lround((x1 - x0) / tile), nz = std::lround((z1 - z0) / tile);
	for (long i = 0; i < nx; i++)
		for (long j = 0; j < nz; j++) {
			double ax = x0 + i * tile, az = z0 + j * tile;
			long gi = std::lround(std::floor(ax / tile + 0.5)), gj = std::lround(std::floor(az / tile + 0.5));
			Rgb c = ((gi + gj) & 1) ? dark : light;
			double xs[4] = {ax, ax, ax + tile, ax + tile}, zs[4] = {az, az + tile, az + tile, az};
			for (int k = 0; k < 4; k++) {
				set_colour(mix(plain, c, contrast(xs[k], zs[k])));
				glVertex3d(xs[k], 0, zs[k]);
			}
		}
	glEnd();
	glDisable(GL_POLYGON_OFFSET_FILL);
}

// The water's surface, a translucent plane over the whole view, drawn last
// and writing no depth, so bodies above and below it both show through.
void draw_water(double surface, const Bounds& b, double far_extent) {
	double cx = (b.min.x + b.max.x) / 2, cz = (b.min.z + b.max.z) / 2;
	Rgb w = to_rgb(water_colour);
	glDisable(GL_LIGHTING);
	glEnable(GL_BLEND);
	glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
	glDepthMask(GL_FALSE);
	glColor4d(w.r, w.g, w.b, water_opacity);
	glBegin(GL_QUADS);
	glVertex3d(cx - far_extent, surface, cz - far_extent), glVertex3d(cx - far_extent, surface, cz + far_extent);
	glVertex3d(cx + far_extent, surface, cz + far_extent), glVertex3d(cx + far_extent, surface, cz - far_extent);
	glEnd();
	glDepthMask(GL_TRUE);
	glDisable(GL_BLEND);
}

// Flattens world points onto y = 0 along the key light.
Vec3 shadow_point(Vec3 p) {
	Vec3 l = normalized(key_light);
	return {p.x - l.x * p.y / l.y, 0, p.z - l.z * p.y / l.y};
}

// Stills overlap, often with coplanar faces (a torso sliding along); each
// newer still is pulled a little toward the camera so it wins those ties
// cleanly instead of striping.
void still_offset(int still, float slope, float base) {
	glEnable(GL_POLYGON_OFFSET_FILL);
	glPolygonOffset(slope, base - 4.0f * float(still));
}

void draw_shadows(const std::vector<Quad>& quads, const std::vector<int>& still, const std::vector<double>& fades) {
	glDisable(GL_LIGHTING);
	Rgb shadow = to_rgb(shadow_colour), plain = mix(to_rgb(ground_colour), to_rgb(ground_alt_colour), 0.5);
	for (size_t i = 0; i < quads.size(); i++) {
		if (i == 0 || still[i] != still[i - 1]) {
			if (i > 0) glEnd();
			still_offset(still[i], -2, -4);
			set_colour(mix(shadow, plain, fades[i]));
			glBegin(GL_QUADS);
		}
		for (const Vec3& v : quads[i].v) {
			Vec3 s = shadow_point(v);
			glVertex3d(s.x, s.y, s.z);
		}
	}
	if (!quads.empty()) glEnd();
	glDisable(GL_POLYGON_OFFSET_FILL);
}

void draw_bodies(const std::vector<Quad>& quads, const std::vector<int>& still, const std::vector<Rgb>& colours) {
	set_lights();
	glShadeModel(GL_SMOOTH);
	for (size_t i = 0; i < quads.size(); i++) {
		if (i == 0 || still[i] != still[i - 1]) {
			if (i > 0) glEnd();
			still_offset(still[i], 0, 0);
			glBegin(GL_QUADS);
		}
		set_colour(colours[i]);
		for (int k = 0; k < 4; k++) {
			glNormal3d(quads[i].n[k].x, quads[i].n[k].y, quads[i].n[k].z);
			glVertex3d(quads[i].v[k].x, quads[i].v[k].y, quads[i].v[k].z);
		}
	}
	if (!quads.empty()) glEnd();
	glDisable(GL_POLYGON_OFFSET_FILL);
	glDisable(GL_LIGHTING);
}

}  // namespace

std::vector<const sim::TraceFrame*> test_frames(const sim::Trace& trace, int test) {
	std::vector<const sim::TraceFrame*> out;
	for (const sim::TraceFrame& f : trace.frames)
		if (f.test == test) out.push_back(&f);
	return out;
}

Bounds motion_bounds(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames) {
	Bounds b{{HUGE_VAL, HUGE_VAL, HUGE_VAL}, {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}};
	for (const sim::TraceFrame* f : frames)
		for (size_t i = 0; i < trace.shapes.size() && i < f->poses.size(); i++) {
			double r = bounding_radius(trace.shapes[i]);
			Vec3 p = position(f->poses[i]);
			b.min = {std::min(b.min.x, p.x - r), std::min(b.min.y, p.y - r), std::min(b.min.z, p.z - r)};
			b.max = {std::max(b.max.x, p.x + r), std::max(b.max.y, p.y + r), std::max(b.max.z, p.z + r)};
		}
	if (b.min.x > b.max.x) b = {{-1, 0, -1}, {1, 2, 1}};  // nothing to frame
	return b;
}

Vec3 travel_direction(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames) {
	size_t main = trace.main_index();
	if (frames.empty() || frames.front()->poses.size() <= main || frames.back()->poses.size() <= main) return {1, 0, 0};
	Bounds b = motion_bounds(trace, frames);
	Vec3 d = position(frames.back()->poses[main]) - position(frames.front()->poses[main]);
	d.y = 0;
	if (length(d) > 1e-3 * length(b.max - b.min)) return normalized(d);
	return {1, 0, 0};
}

namespace {

// Corners of every body's box (a sphere's cube) in up to `most` frames
// spread over the motion, the first and last among them.
std::vector<Vec3> motion_points(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames,
                                size_t most = 240) {
	std::vector<Vec3> out;
	if (frames.empty()) return out;
	size_t n = frames.size(), take = std::min(n, most);
	for (size_t k = 0; k < take; k++) {
		const sim::TraceFrame& f = *frames[take == 1 ? n - 1 : k * (n - 1) / (take - 1)];
		for (size_t i = 0; i < trace.shapes.size() && i < f.poses.size(); i++) {
			const sim::Shape& s = trace.shapes[i];
			double size[3] = {s.size[0], s.size[1], s.size[2]};
			if (s.kind == sim::Shape::Sphere) size[0] = size[1] = size[2] = 2 * s.size[0];
			Mat4 m = pose_matrix(f.poses[i]);
			for (const Vec3& c : box_corners(size)) out.push_back(transform_point(m, c));
		}
	}
	return out;
}

}  // namespace

Camera frame_motion(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames, double aspect,
                    double fov, const Margins& margins) {
	Bounds b = motion_bounds(trace, frames);
	Vec3 centre = (b.min + b.max) * 0.5;
	std::vector<Vec3> points = motion_points(trace, frames);
	if (points.empty())
		for (int i = 0; i < 8; i++) points.push_back({i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z});

	// From the side: the travel runs left to right across the image, seen
	// a little from in front and above so both legs and the ground show.
	Vec3 travel = travel_direction(trace, frames);
	Vec3 side{-travel.z, 0, travel.x};
	const double azimuth = 12 * M_PI / 180, elevation = 12 * M_PI / 180;
	Vec3 horizontal = side * std::cos(azimuth) + travel * std::sin(azimuth);
	Vec3 back = horizontal * std::cos(elevation) + Vec3{0, 1, 0} * std::sin(elevation);
	Vec3 forward = back * -1;
	Vec3 right = normalized(cross(forward, {0, 1, 0}));
	Vec3 up = cross(right, forward);

	// The eye at centre + right a + up c - forward D sees a point at
	// (x, y, z) from the centre (in the camera's axes) at x - a across,
	// z + D deep.  It lies inside the image less the margins when
	// -TL <= (x - a) / (z + D) <= TR; the least D for which some a
	// satisfies every point is exact, and the same holds up and down.
	double tan_v = std::tan(fov * M_PI / 360), tan_h = tan_v * aspect;
	double tl = tan_h * (1 - 2 * margins.left), tr = tan_h * (1 - 2 * margins.right);
	double tb = tan_v * (1 - 2 * margins.bottom), tt = tan_v * (1 - 2 * margins.top);
	double hi_x = -HUGE_VAL, lo_x = HUGE_VAL, hi_y = -HUGE_VAL, lo_y = HUGE_VAL, nearest = HUGE_VAL;
	for (const Vec3& p : points) {
		Vec3 d = p - centre;
		double x = dot(d, right), y = dot(d, up), z = dot(d, forward);
		hi_x = std::max(hi_x, x - tr * z), lo_x = std::min(lo_x, x + tl * z);
		hi_y = std::max(hi_y, y - tt * z), lo_y = std::min(lo_y, y + tb * z);
		nearest = std::min(nearest, z);
	}
	double distance = std::max({(hi_x - lo_x) / (tl + tr), (hi_y - lo_y) / (tt + tb), 1e-3 - nearest});
	double scene = length(b.max - b.min);
	distance = std::max(distance, -nearest + 0.02 * scene + 1e-6);
	// The shift across and up: the middle of what fits at that distance.
	double a = 0.5 * ((hi_x - tr * distance) + (lo_x + tl * distance));
	double c = 0.5 * ((hi_y - tt * distance) + (lo_y + tb * distance));
	Vec3 target = centre + right * a + up * c;
	return {target + back * distance, target, fov};
}

void draw_scene(const sim::Trace& trace, const std::vector<Still>& stills, const Bounds& motion, const Camera& camera,
                const SceneOptions& options, int x, int y, int width, int height) {
	glViewport(x, y, width, height);
	glScissor(x, y, width, height);
	glEnable(GL_SCISSOR_TEST);
	Rgb sky = background(trace);
	glClearColor(float(sky.r), float(sky.g), float(sky.b), 1);
	glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
	glDisable(GL_DITHER);  // keeps flat colours exact
	glDisable(GL_BLEND);
	glDisable(GL_CULL_FACE);
	glEnable(GL_DEPTH_TEST);
	glDepthFunc(GL_LEQUAL);

	const Bounds& b = motion;
	double reach = std::max(length(camera.eye - camera.target), length(b.max - b.min)) + length(camera.eye - b.min);
	double far_extent = 1000 * reach;
	double near = std::max(1e-4, 0.01 * length(camera.eye - camera.target));

	glMatrixMode(GL_PROJECTION);
	Mat4 proj = perspective(camera.fov, double(width) / height, near, 2 * far_extent);
	glLoadMatrixd(proj.data());
	glMatrixMode(GL_MODELVIEW);
	Mat4 view = look_at(camera.eye, camera.target, {0, 1, 0});
	glLoadMatrixd(view.data());

	// Under water, everything fades into the water's tint with distance,
	// a third of the way at the point the camera looks at.
	if (trace.water) {
		float tint[4] = {float(sky.r), float(sky.g), float(sky.b), 1};
		glFogi(GL_FOG_MODE, GL_EXP);
		glFogfv(GL_FOG_COLOR, tint);
		glFogf(GL_FOG_DENSITY, float(0.4 / std::max(1e-6, length(camera.eye - camera.target))));
		glHint(GL_FOG_HINT, GL_NICEST);
		glEnable(GL_FOG);
	}

	std::vector<Quad> quads;
	std::vector<Rgb> colours;
	std::vector<double> fades;
	std::vector<int> still;
	for (size_t k = 0; k < stills.size(); k++) {
		const Still& s = stills[k];
		for (size_t i = 0; i < trace.shapes.size() && i < s.frame->poses.size(); i++) {
			body_quads(trace.shapes[i], s.frame->poses[i], quads);
			colours.resize(quads.size(), still_colour(trace.shapes[i], *s.frame, s.fade, sky));
			fades.resize(quads.size(), s.fade);
			still.resize(quads.size(), int(k));
		}
	}

	if (options.ground) {
		draw_ground(b, far_extent);
		if (options.shadows) draw_shadows(quads, still, fades);
	}
	draw_bodies(quads, still, colours);
	if (trace.water && std::isfinite(trace.surface)) draw_water(trace.surface, b, far_extent);
	glDisable(GL_FOG);
	glDisable(GL_SCISSOR_TEST);
}

}  // namespace render
