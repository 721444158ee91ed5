// The BVH reader and writer, and forward kinematics of a frame.
#include "sim/bvh.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "gp/sexpr.hpp"

namespace sim {

using gp::InputError;

static const char* const kChannelNames[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};

const char* bvh_channel_name(BvhChannel c) { return kChannelNames[int(c)]; }

int BvhClip::find(const std::string& name) const {
	for (size_t i = 0; i < joints.size(); i++)
		if (!joints[i].end_site && joints[i].name == name) return int(i);
	return -1;
}

int BvhClip::channel(int joint, BvhChannel c) const {
	const BvhJoint& j = joints[size_t(joint)];
	for (size_t k = 0; k < j.channels.size(); k++)
		if (j.channels[k] == c) return int(j.first_channel + k);
	return -1;
}

double BvhClip::duration() const { return frames() > 1 ? double(frames() - 1) * frame_time : 0; }

double BvhClip::value_at(size_t ch, double t) const {
	size_t n = frames();
	double f = t / frame_time;
	if (!(f > 0)) return values[ch];
	if (f >= double(n - 1)) return values[(n - 1) * channel_count + ch];
	size_t i = size_t(f);
	double w = f - double(i);
	double a = values[i * channel_count + ch], b = values[(i + 1) * channel_count + ch];
	return w == 0 ? a : a + (b - a) * w;
}

void BvhClip::frame_at(double t, std::vector<double>& out) const {
	out.resize(channel_count);
	for (size_t c = 0; c < channel_count; c++) out[c] = value_at(c, t);
}

// ---------------------------------------------------------------------------
// Forward kinematics

static void mat_mul(const double* a, const double* b, double* out) {
	double r[9];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) r[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
	std::copy(r, r + 9, out);
}

// The rotation by `degrees` about world axis 0, 1 or 2.
static void axis_rotation(int axis, double degrees, double* m) {
	double a = degrees * 3.14159265358979323846 / 180, c = std::cos(a), s = std::sin(a);
	static const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
	std::copy(id, id + 9, m);
	int u = (axis + 1) % 3, v = (axis + 2) % 3;
	m[u * 3 + u] = c, m[u * 3 + v] = -s;
	m[v * 3 + u] = s, m[v * 3 + v] = c;
}

std::vector<BvhPlace> bvh_pose(const BvhClip& clip, const std::vector<double>& frame, double scale) {
	std::vector<BvhPlace> out(clip.joints.size());
	for (size_t i = 0; i < clip.joints.size(); i++) {
		const BvhJoint& j = clip.joints[i];
		double local[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, move[3] = {j.offset[0], j.offset[1], j.offset[2]};
		for (size_t k = 0; k < j.channels.size(); k++) {
			double v = frame[j.first_channel + k];
			int c = int(j.channels[k]);
			if (c < 3) {
				move[c] += v;
			} else {
				double r[9];
				axis_rotation(c - 3, v, r);
				mat_mul(local, r, local);  // in the order listed: R = R1 R2 R3
			}
		}
		BvhPlace& p = out[i];
		if (j.parent < 0) {
			for (int k = 0; k < 3; k++) p.pos[k] = move[k] * scale;
			std::copy(local, local + 9, p.rot);
		} else {
			const BvhPlace& q = out[size_t(j.parent)];
			for (int r = 0; r < 3; r++)
				p.pos[r] = q.pos[r] + scale * (q.rot[r * 3] * move[0] + q.rot[r * 3 + 1] * move[1] + q.rot[r * 3 + 2] * move[2]);
			mat_mul(q.rot, local, p.rot);
		}
	}
	return out;
}

// ---------------------------------------------------------------------------
// Reading

namespace {

struct Word {
	std::string_view text;
	int line, col;
};

class BvhReader {
public:
	BvhReader(const std::string& text, const std::string& source) : text_(text), source_(source) { split(); }

	BvhClip read() {
		BvhClip clip;
		clip.source = source_;
		expect("HIERARCHY", "a BVH file begins with HIERARCHY");
		const Word& root = next("expected ROOT after HIERARCHY");
		if (root.text != "ROOT") throw error(root, "expected ROOT after HIERARCHY, not '" + std::string(root.text) + "'");
		read_joint(clip, -1, root);
		const Word& m = next("expected MOTION after the hierarchy");
		if (m.text == "ROOT") throw error(m, "a second ROOT: one hierarchy per file is read");
		if (m.text != "MOTION") throw error(m, "expected MOTION after the hierarchy, not '" + std::string(m.text) + "'");
		if (clip.channel_count == 0) throw error(m, "the hierarchy declares no channels: there is no motion to read");
		read_motion(clip, m);
		return clip;
	}

private:
	InputError error(const Word& w, const std::string& msg) const { return InputError(source_, w.line, w.col, msg); }
	InputError error_at_end(const std::string& msg) const { return InputError(source_, end_line_, end_col_, msg); }

	// Whitespace separates words; braces are words of their own.
	void split() {
		int line = 1, col = 1;
		size_t i = 0, n = text_.size();
		while (i < n) {
			char c = text_[i];
			if (c == '\n') { line++, col = 1, i++; continue; }
			if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') { col++, i++; continue; }
			size_t start = i;
			int start_col = col;
			if (c == '{' || c == '}') {
				i++, col++;
			} else {
				while (i < n && !std::isspace(static_cast<unsigned char>(text_[i])) && text_[i] != '{' && text_[i] != '}') i++, col++;
			}
			words_.push_back({std::string_view(text_).substr(start, i - start), line, start_col});
		}
		end_line_ = line, end_col_ = col;
	}

	bool at_end() const { return pos_ >= words_.size(); }

	const Word& next(const std::string& what) {
		if (at_end()) throw error_at_end("the file ends early: " + what);
		return words_[pos_++];
	}

	const Word& peek() const { return words_[pos_]; }

	void expect(std::string_view word, const std::string& what) {
		const Word& w = next(what);
		if (w.text != word) throw error(w, what + ", not '" + std::string(w.text) + "'");
	}

	double number(const std::string& what) {
		const Word& w = next("expected " + what);
		double v = 0;
		const char *b = w.text.data(), *e = b + w.text.size();
		if (b != e && *b == '+') b++;
		auto r = std::from_chars(b, e, v);
		if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
			throw error(w, "expected " + what + ", not '" + std::string(w.text) + "'");
		return v;
	}

	long count(const std::string& what, long max) {
		const Word& w = next("expected " + what);
		long v = -1;
		auto r = std::from_chars(w.text.data(), w.text.data() + w.text.size(), v);
		if (r.ec != std::errc() || r.ptr != w.text.data() + w.text.size() || v < 0 || v > max)
			throw error(w, "expected " + what + " (a whole number from 0 to " + std::to_string(max) + "), not '" +
			                   std::string(w.text) + "'");
		return v;
	}

	void read_offset(BvhJoint& j) {
		expect("OFFSET", "expected OFFSET X Y Z first in a joint");
		for (int k = 0; k < 3; k++) j.offset[k] = number(std::string("the offset's ") + "XYZ"[k]);
	}

	// ROOT or JOINT `kind` was just read: its name, then { OFFSET CHANNELS children }.
	void read_joint(BvhClip& clip, int parent, const Word& kind) {
		BvhJoint j;
		j.parent = parent;
		const Word& name = next("expected a name after " + std::string(kind.text));
		if (name.text == "{" || name.text == "}") throw error(name, std::string(kind.text) + " needs a name");
		j.name = std::string(name.text);
		if (clip.find(j.name) >= 0) throw error(name, "duplicate joint name '" + j.name + "'");
		expect("{", "expected { after " + std::string(kind.text) + " " + j.name);
		read_offset(j);
		j.first_channel = clip.channel_count;
		if (!at_end() && peek().text == "CHANNELS") {
			pos_++;
			long n = count("the number of channels", 6);
			for (long k = 0; k < n; k++) {
				const Word& c = next("expected a channel name");
				const char* const* hit = std::find(std::begin(kChannelNames), std::end(kChannelNames), c.text);
				if (hit == std::end(kChannelNames))
					throw error(c, "unknown channel '" + std::string(c.text) +
					                   "': expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation");
				BvhChannel ch = BvhChannel(hit - std::begin(kChannelNames));
				if (std::find(j.channels.begin(), j.channels.end(), ch) != j.channels.end())
					throw error(c, "channel " + std::string(c.text) + " given twice for joint " + j.name);
				j.channels.push_back(ch);
			}
			clip.channel_count += j.channels.size();
		}
		int self = int(clip.joints.size());
		clip.joints.push_back(j);
		for (;;) {
			const Word& w = next("expected } to close joint " + j.name);
			if (w.text == "}") return;
			if (w.text == "JOINT") {
				read_joint(clip, self, w);
			} else if (w.text == "End") {
				expect("Site", "expected End Site");
				BvhJoint e;
				e.end_site = true;
				e.parent = self;
				e.first_channel = clip.channel_count;
				expect("{", "expected { after End Site");
				read_offset(e);
				const Word& close = next("expected } to close the End Site of " + j.name);
				if (close.text != "}") throw error(close, "an End Site holds only its OFFSET: expected }, not '" + std::string(close.text) + "'");
				clip.joints.push_back(e);
			} else if (w.text == "CHANNELS" || w.text == "OFFSET") {
				throw error(w, std::string(w.text) + " comes before the children of joint " + j.name + ", and once");
			} else {
				throw error(w, "expected JOINT, End Site or } in joint " + j.name + ", not '" + std::string(w.text) + "'");
			}
		}
	}

	void read_motion(BvhClip& clip, const Word& motion) {
		expect("Frames:", "expected Frames: N after MOTION");
		const Word& frames_word = words_[pos_ < words_.size() ? pos_ : words_.size() - 1];
		long frames = count("the number of frames", 100000000);
		if (frames == 0) throw error(frames_word, "a clip needs at least one frame");
		expect("Frame", "expected Frame Time: SECONDS after Frames:");
		expect("Time:", "expected Frame Time: SECONDS after Frames:");
		const Word& time_word = words_[pos_ < words_.size() ? pos_ : words_.size() - 1];
		clip.frame_time = number("the frame time in seconds");
		if (!(clip.frame_time > 0)) throw error(time_word, "the frame time must be greater than 0");
		int last_line = time_word.line;
		long lines = 0;
		while (!at_end()) {
			const Word& first = peek();
			if (first.line == last_line)
				throw error(first, "a frame begins on a line of its own, after Frame Time:");
			if (lines == frames)
				throw error(first, "more frames than Frames: " + std::to_string(frames) + " says");
			size_t got = 0;
			int line = first.line;
			while (!at_end() && peek().line == line) {
				if (got == clip.channel_count) {
					throw error(peek(), "frame " + std::to_string(lines + 1) + " has more than the " +
					                        std::to_string(clip.channel_count) + " values of the hierarchy's channels");
				}
				clip.values.push_back(number("a channel value"));
				got++;
			}
			if (got != clip.channel_count)
				throw InputError(source_, line, words_[pos_ - 1].col + int(words_[pos_ - 1].text.size()),
				                 "frame " + std::to_string(lines + 1) + " has " + std::to_string(got) + " values, the hierarchy " +
				                     std::to_string(clip.channel_count) + " channels");
			last_line = line;
			lines++;
		}
		if (lines != frames)
			throw error(frames_word, "Frames: says " + std::to_string(frames) + ", the file has " + std::to_string(lines));
		(void)motion;
	}

	const std::string& text_;
	const std::string& source_;
	std::vector<Word> words_;
	size_t pos_ = 0;
	int end_line_ = 1, end_col_ = 1;
};

}  // namespace

BvhClip read_bvh(const std::string& text, const std::string& source) { return BvhReader(text, source).read(); }

BvhClip read_bvh_file(const std::string& path) {
	// A clip of a million frames of a hundred channels is far below this.
	std::string text = gp::read_file(path, size_t(1) << 30);
	return read_bvh(text, path);
}

// ---------------------------------------------------------------------------
// Writing

static void write_joint(std::string& out, const BvhClip& clip, size_t i, int depth) {
	const BvhJoint& j = clip.joints[i];
	std::string pad(size_t(depth), '\t');
	out += pad;
	out += j.end_site ? "End Site" : (j.parent < 0 ? "ROOT " : "JOINT ") + j.name;
	out += "\n" + pad + "{\n" + pad + "\tOFFSET";
	for (double v : j.offset) out += ' ', gp::append_number(out, v);
	out += '\n';
	if (!j.end_site) {
		out += pad + "\tCHANNELS " + std::to_string(j.channels.size());
		for (BvhChannel c : j.channels) out += ' ', out += bvh_channel_name(c);
		out += '\n';
	}
	for (size_t k = i + 1; k < clip.joints.size(); k++)
		if (clip.joints[k].parent == int(i)) write_joint(out, clip, k, depth + 1);
	out += pad + "}\n";
}

std::string write_bvh(const BvhClip& clip) {
	std::string out = "HIERARCHY\n";
	if (!clip.joints.empty()) write_joint(out, clip, 0, 0);
	out += "MOTION\nFrames: " + std::to_string(clip.frames()) + "\nFrame Time: ";
	gp::append_number(out, clip.frame_time);
	out += '\n';
	for (size_t f = 0; f < clip.frames(); f++) {
		for (size_t c = 0; c < clip.channel_count; c++) {
			if (c) out += ' ';
			gp::append_number(out, clip.values[f * clip.channel_count + c]);
		}
		out += '\n';
	}
	return out;
}

}  // namespace sim
