// Reading a character's (mocap ...) form, sampling its clip per step, and
// posing the clip's skeleton for traces.
#include "sim/mocap.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace sim {

using gp::InputError;
using gp::Sexp;

static const double kPi = 3.14159265358979323846;

int MocapSpec::track_of(int angle) const {
	for (size_t k = 0; k < tracks.size(); k++)
		if (tracks[k].angle == angle) return int(k);
	return -1;
}

std::vector<std::string> MocapSpec::track_names(const std::vector<std::string>& angle_names) const {
	std::vector<std::string> out;
	for (const MocapTrack& t : tracks) out.push_back(angle_names[size_t(t.angle)]);
	return out;
}

void MocapSpec::prepare(double step_size, long max_steps, const double* start) {
	steps = std::max(0L, max_steps);
	dt = step_size;
	std::copy(start, start + 3, root_start);
	angle_targets.assign(size_t(steps + 1) * tracks.size(), 0);
	root_targets.assign(size_t(steps + 1) * 3, 0);
	std::vector<double> frame;
	clip->frame_at(0, frame);
	BvhPlace c0 = bvh_pose(*clip, frame, scale)[size_t(root_joint)];
	std::copy(c0.pos, c0.pos + 3, clip_start);
	for (long s = 0; s <= steps; s++) {
		double t = double(s) * step_size;
		for (size_t k = 0; k < tracks.size(); k++) {
			const MocapTrack& tr = tracks[k];
			angle_targets[size_t(s) * tracks.size() + k] = (tr.sign * clip->value_at(tr.channel, t) + tr.offset) * kPi / 180;
		}
		if (root_body >= 0) {
			clip->frame_at(t, frame);
			BvhPlace p = bvh_pose(*clip, frame, scale)[size_t(root_joint)];
			for (int i = 0; i < 3; i++) root_targets[size_t(s) * 3 + size_t(i)] = root_start[i] + p.pos[i] - clip_start[i];
		}
	}
}

// ---------------------------------------------------------------------------
// The clip's figure

namespace {

// The bones drawn: every joint but the root, from its parent's place to its
// own, when that is not of zero length.
std::vector<size_t> bones(const BvhClip& clip, double scale) {
	std::vector<size_t> out;
	for (size_t i = 0; i < clip.joints.size(); i++) {
		const double* o = clip.joints[i].offset;
		if (clip.joints[i].parent >= 0 && scale * std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) > 1e-9) out.push_back(i);
	}
	return out;
}

double bone_length(const BvhJoint& j, double scale) {
	return scale * std::sqrt(j.offset[0] * j.offset[0] + j.offset[1] * j.offset[1] + j.offset[2] * j.offset[2]);
}

// A name a trace can carry: letters, digits and . _ - kept, others '_'.
std::string trace_name(const BvhClip& clip, size_t i) {
	const BvhJoint& j = clip.joints[i];
	std::string n = j.end_site ? clip.joints[size_t(j.parent)].name + ".end" : j.name;
	for (char& c : n)
		if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
	return "clip:" + n;
}

void mat_mul(const double* a, const double* b, double* out) {
	double r[9];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) r[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
	std::copy(r, r + 9, out);
}

// The rotation taking +y onto the unit vector u (Rodrigues).
void y_onto(const double* u, double* m) {
	double c = u[1];
	if (c < -1 + 1e-12) {  // straight down: half a turn about x
		static const double flip[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1};
		std::copy(flip, flip + 9, m);
		return;
	}
	double k[3] = {u[2], 0, -u[0]};  // y × u
	double f = 1 / (1 + c);
	double K[9] = {0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0}, K2[9];
	mat_mul(K, K, K2);
	for (int i = 0; i < 9; i++) m[i] = (i % 4 == 0 ? 1 : 0) + K[i] + f * K2[i];
}

void matrix_quat(const double* m, double* q) {
	double tr = m[0] + m[4] + m[8];
	if (tr > 0) {
		double s = 0.5 / std::sqrt(tr + 1);
		q[0] = 0.25 / s, q[1] = (m[7] - m[5]) * s, q[2] = (m[2] - m[6]) * s, q[3] = (m[3] - m[1]) * s;
	} else if (m[0] > m[4] && m[0] > m[8]) {
		double s = 2 * std::sqrt(1 + m[0] - m[4] - m[8]);
		q[0] = (m[7] - m[5]) / s, q[1] = 0.25 * s, q[2] = (m[1] + m[3]) / s, q[3] = (m[2] + m[6]) / s;
	} else if (m[4] > m[8]) {
		double s = 2 * std::sqrt(1 + m[4] - m[0] - m[8]);
		q[0] = (m[2] - m[6]) / s, q[1] = (m[1] + m[3]) / s, q[2] = 0.25 * s, q[3] = (m[5] + m[7]) / s;
	} else {
		double s = 2 * std::sqrt(1 + m[8] - m[0] - m[4]);
		q[0] = (m[3] - m[1]) / s, q[1] = (m[2] + m[6]) / s, q[2] = (m[5] + m[7]) / s, q[3] = 0.25 * s;
	}
}

}  // namespace

std::vector<Shape> MocapSpec::figure_shapes() const {
	std::vector<Shape> out;
	std::vector<size_t> b = bones(*clip, scale);
	double longest = 0;
	for (size_t i : b) longest = std::max(longest, bone_length(clip->joints[i], scale));
	double w = 0.1 * longest;
	for (size_t i : b) {
		Shape s;
		s.body = trace_name(*clip, i);
		s.kind = Shape::Box;
		s.size[0] = s.size[2] = w;
		s.size[1] = bone_length(clip->joints[i], scale);
		out.push_back(s);
	}
	return out;
}

void MocapSpec::figure_poses(double t, std::vector<Pose>& out) const {
	std::vector<double> frame;
	clip->frame_at(t, frame);
	std::vector<BvhPlace> places = bvh_pose(*clip, frame, scale);
	for (size_t i : bones(*clip, scale)) {
		const BvhJoint& j = clip->joints[i];
		const BvhPlace &p = places[size_t(j.parent)], &c = places[i];
		double len = std::sqrt(j.offset[0] * j.offset[0] + j.offset[1] * j.offset[1] + j.offset[2] * j.offset[2]);
		double u[3] = {j.offset[0] / len, j.offset[1] / len, j.offset[2] / len}, a[9], r[9];
		y_onto(u, a);
		mat_mul(p.rot, a, r);
		Pose pose;
		for (int k = 0; k < 3; k++) pose.pos[k] = 0.5 * (p.pos[k] + c.pos[k]) - clip_start[k] + root_start[k] + show[k];
		matrix_quat(r, pose.quat);
		out.push_back(pose);
	}
}

// ---------------------------------------------------------------------------
// Reading (mocap ...)

namespace {

InputError error_at(const std::string& source, const Sexp& s, const std::string& msg) {
	return InputError(source, s.line, s.col, msg);
}

double finite_number(const std::string& source, const Sexp& s) {
	double v;
	if (!s.is_atom() || !gp::parse_number(s.atom, v) || !std::isfinite(v)) throw error_at(source, s, "expected a finite number");
	return v;
}

std::string atom(const std::string& source, const Sexp& f, size_t i, const char* what) {
	if (i >= f.items.size() || !f.items[i].is_atom()) throw error_at(source, f, std::string("expected ") + what + " in (" + f.head() + " ...)");
	return f.items[i].atom;
}

int clip_joint(const std::string& source, const BvhClip& clip, const Sexp& f, size_t i) {
	std::string name = atom(source, f, i, "a joint of the clip");
	int j = clip.find(name);
	if (j < 0) throw error_at(source, f.items[i], "the clip " + clip.source + " has no joint '" + name + "'");
	return j;
}

}  // namespace

MocapSpec parse_mocap(const Sexp& form, const std::string& source, const std::vector<std::string>& angle_names,
                      const std::vector<std::string>& body_names) {
	MocapSpec m;
	m.declared = true;
	const Sexp* clip_field = nullptr;
	std::vector<std::string> seen;
	for (size_t i = 1; i < form.items.size(); i++) {
		const Sexp& f = form.items[i];
		if (!f.is_list || f.items.empty() || !f.items[0].is_atom()) throw error_at(source, f, "expected a (field ...) list");
		const std::string& h = f.head();
		if (h != "angle") {
			if (std::find(seen.begin(), seen.end(), h) != seen.end()) throw error_at(source, f, "duplicate field '" + h + "'");
			seen.push_back(h);
		}
		if (h == "clip") {
			if (f.items.size() != 2) throw error_at(source, f, "(clip FILE) names one BVH file");
			clip_field = &f;
		} else if (h != "scale" && h != "root" && h != "angle" && h != "show") {
			throw error_at(source, f, "unknown field '" + h + "' in (mocap ...): expected clip, scale, root, angle or show");
		}
	}
	if (!clip_field) throw error_at(source, form, "(mocap ...) needs (clip FILE), a BVH file");
	std::string file = atom(source, *clip_field, 1, "a file name");
	// Runs keep a copy of the clip beside their character, found by its suffix.
	if (file.size() < 5 || file.compare(file.size() - 4, 4, ".bvh") != 0)
		throw error_at(source, clip_field->items[1], "a clip's file name ends in .bvh");
	if (file[0] == '/') {
		m.clip_path = file;
	} else {
		size_t slash = source.find_last_of('/');
		m.clip_path = (slash == std::string::npos ? std::string("") : source.substr(0, slash + 1)) + file;
	}
	m.clip = std::make_shared<BvhClip>(read_bvh_file(m.clip_path));
	const BvhClip& clip = *m.clip;

	for (size_t i = 1; i < form.items.size(); i++) {
		const Sexp& f = form.items[i];
		const std::string& h = f.head();
		if (h == "scale") {
			if (f.items.size() != 2) throw error_at(source, f, "(scale S) takes 1 number");
			m.scale = finite_number(source, f.items[1]);
			if (!(m.scale > 0)) throw error_at(source, f.items[1], "the scale must be greater than 0");
		} else if (h == "show") {
			if (f.items.size() != 4) throw error_at(source, f, "(show X Y Z) takes 3 numbers");
			for (int k = 0; k < 3; k++) m.show[k] = finite_number(source, f.items[size_t(k + 1)]);
		} else if (h == "root") {
			if (f.items.size() != 3) throw error_at(source, f, "(root BODY JOINT) names a body and a joint of the clip");
			std::string body = atom(source, f, 1, "a body");
			auto it = std::find(body_names.begin(), body_names.end(), body);
			if (it == body_names.end()) throw error_at(source, f.items[1], "unknown body '" + body + "'");
			m.root_body = int(it - body_names.begin());
			m.root_joint = clip_joint(source, clip, f, 2);
		} else if (h == "angle") {
			if (f.items.size() < 4 || f.items.size() > 6)
				throw error_at(source, f, "(angle ANGLE JOINT CHANNEL [SIGN [OFFSET]]) maps a joint angle to a channel of the clip");
			MocapTrack t;
			std::string name = atom(source, f, 1, "a joint angle");
			auto it = std::find(angle_names.begin(), angle_names.end(), name);
			if (it == angle_names.end()) throw error_at(source, f.items[1], "unknown joint angle '" + name + "'");
			t.angle = int(it - angle_names.begin());
			if (m.track_of(t.angle) >= 0) throw error_at(source, f.items[1], "joint angle '" + name + "' is mapped twice");
			t.joint = clip_joint(source, clip, f, 2);
			std::string ch = atom(source, f, 3, "a channel");
			int c = -1;
			for (BvhChannel k : {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition, BvhChannel::Xrotation,
			                     BvhChannel::Yrotation, BvhChannel::Zrotation})
				if (ch == bvh_channel_name(k)) c = clip.channel(t.joint, k);
			if (c < 0) throw error_at(source, f.items[3], "joint " + clip.joints[size_t(t.joint)].name + " of the clip has no channel '" + ch + "'");
			t.channel = size_t(c);
			if (f.items.size() > 4) t.sign = finite_number(source, f.items[4]);
			if (f.items.size() > 5) t.offset = finite_number(source, f.items[5]);
			m.tracks.push_back(t);
		}
	}
	if (m.tracks.empty() && m.root_body < 0)
		throw error_at(source, form, "(mocap ...) maps nothing: give (angle ANGLE JOINT CHANNEL) or (root BODY JOINT)");
	return m;
}

}  // namespace sim
