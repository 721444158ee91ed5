#include "render/ghost.hpp"

#include <algorithm>
#include <cmath>

#include "render/geometry.hpp"

namespace render {

static double horizontal_distance(const sim::TraceFrame& a, const sim::TraceFrame& b, size_t main) {
	if (a.poses.size() <= main || b.poses.size() <= main) return 0;
	double dx = a.poses[main].pos[0] - b.poses[main].pos[0], dz = a.poses[main].pos[2] - b.poses[main].pos[2];
	return std::sqrt(dx * dx + dz * dz);
}

static std::vector<size_t> evenly_spaced(size_t frames, size_t count) {
	std::vector<size_t> out;
	if (count <= 1 || frames == 1) return {frames - 1};
	count = std::min(count, frames);
	for (size_t k = 0; k < count; k++) out.push_back((k * (frames - 1) + (count - 1) / 2) / (count - 1));
	return out;
}

// Walks back from the last frame, taking a frame once `far_enough` says it
// is far enough from the one taken before.
template <class FarEnough>
static std::vector<size_t> back_from_last(const std::vector<const sim::TraceFrame*>& frames, size_t limit,
                                          FarEnough far_enough) {
	std::vector<size_t> out{frames.size() - 1};
	for (size_t i = frames.size() - 1; i-- > 0 && out.size() < limit;)
		if (far_enough(*frames[out.back()], *frames[i])) out.push_back(i);
	std::reverse(out.begin(), out.end());
	return out;
}

std::vector<double> travel_progress(const std::vector<const sim::TraceFrame*>& frames, size_t main) {
	std::vector<double> out(frames.size(), 0);
	if (frames.empty() || frames.front()->poses.size() <= main || frames.back()->poses.size() <= main) return out;
	const double* a = frames.front()->poses[main].pos;
	const double* b = frames.back()->poses[main].pos;
	double dx = b[0] - a[0], dz = b[2] - a[2], len = std::sqrt(dx * dx + dz * dz);
	if (!(len > 0)) return out;
	dx /= len, dz /= len;
	double best = 0;
	for (size_t i = 0; i < frames.size(); i++) {
		if (frames[i]->poses.size() > main) {
			const double* p = frames[i]->poses[main].pos;
			best = std::max(best, (p[0] - a[0]) * dx + (p[2] - a[2]) * dz);
		}
		out[i] = best;
	}
	return out;
}

double extent_along(const sim::Trace& trace, const sim::TraceFrame& frame, double dx, double dz) {
	double len = std::sqrt(dx * dx + dz * dz);
	if (!(len > 0)) dx = 1, dz = 0, len = 1;
	dx /= len, dz /= len;
	double lo = HUGE_VAL, hi = -HUGE_VAL;
	for (size_t i = 0; i < trace.shapes.size() && i < frame.poses.size(); i++) {
		const sim::Shape& s = trace.shapes[i];
		const sim::Pose& p = frame.poses[i];
		double c = p.pos[0] * dx + p.pos[2] * dz;
		if (s.kind == sim::Shape::Sphere) {
			lo = std::min(lo, c - s.size[0]), hi = std::max(hi, c + s.size[0]);
			continue;
		}
		// A box's corners along the direction.
		Vec3 axis{dx, 0, dz};
		for (const Vec3& k : box_corners(s.size)) {
			double v = c + dot(rotate(p, k), axis);
			lo = std::min(lo, v), hi = std::max(hi, v);
		}
	}
	return hi > lo ? hi - lo : 0;
}

// Stills at equal distances along the travel, the last on the last frame.
static std::vector<size_t> by_distance(const std::vector<double>& progress, size_t count) {
	size_t n = progress.size();
	double total = progress.back();
	std::vector<size_t> out;
	size_t f = 0;
	for (size_t k = 0; k + 1 < count; k++) {
		double want = total * double(k) / double(count - 1);
		while (f + 1 < n && progress[f + 1] - want < want - progress[f]) f++;  // the nearest
		if (out.empty() || f > out.back()) out.push_back(f);
	}
	if (out.empty() || out.back() != n - 1) out.push_back(n - 1);
	return out;
}

std::vector<size_t> choose_stills(const std::vector<const sim::TraceFrame*>& frames, const GhostOptions& o, size_t main,
                                  double extent) {
	if (frames.empty()) return {};
	if (o.every > 0) {
		size_t limit = o.count > 0 ? size_t(o.count) : frames.size();
		return back_from_last(frames, limit, [&](const sim::TraceFrame& newer, const sim::TraceFrame& f) {
			return newer.step - f.step >= o.every;
		});
	}
	if (o.spacing > 0) {
		size_t limit = o.count > 0 ? size_t(o.count) : frames.size();
		return back_from_last(frames, limit, [&](const sim::TraceFrame& newer, const sim::TraceFrame& f) {
			return horizontal_distance(newer, f, main) >= o.spacing;
		});
	}
	std::vector<double> progress = travel_progress(frames, main);
	double travel = progress.back();
	if (frames.size() > 1 && travel > 0 && travel >= 0.5 * extent) {
		size_t count = size_t(default_ghost_count);
		if (o.count > 0) count = size_t(o.count);
		else if (extent > 0) count = std::clamp(size_t(1 + std::floor(travel / (0.75 * extent))), size_t(2), count);
		if (count > 1) return by_distance(progress, std::min(count, frames.size()));
	}
	return evenly_spaced(frames.size(), o.count > 0 ? size_t(o.count) : size_t(default_ghost_count));
}

double ghost_fade(size_t k, size_t n) {
	if (n <= 1 || k + 1 >= n) return 0;
	double age = double(n - 1 - k) / double(n - 1);  // 1 for the oldest
	return oldest_fade * (0.3 + 0.7 * age);
}

std::vector<Still> ghost_stills(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames,
                                const GhostOptions& options) {
	size_t main = trace.main_index();
	double extent = 0;
	if (!frames.empty() && frames.front()->poses.size() > main && frames.back()->poses.size() > main) {
		const double* a = frames.front()->poses[main].pos;
		const double* b = frames.back()->poses[main].pos;
		extent = extent_along(trace, *frames.front(), b[0] - a[0], b[2] - a[2]);
	}
	std::vector<size_t> chosen = choose_stills(frames, options, main, extent);
	std::vector<Still> out;
	for (size_t k = 0; k < chosen.size(); k++) out.push_back({frames[chosen[k]], ghost_fade(k, chosen.size())});
	return out;
}

}  // namespace render
