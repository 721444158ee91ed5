#include "render/ghost.hpp"

#include <algorithm>
#include <cmath>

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

std::vector<size_t> choose_stills(const std::vector<const sim::TraceFrame*>& frames, const GhostOptions& o, size_t main) {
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
	return evenly_spaced(frames.size(), o.count > 0 ? size_t(o.count) : size_t(default_ghost_count));
}

double ghost_fade(size_t k, size_t n) {
	if (n <= 1 || k + 1 >= n) return 0;
	double age = double(n - 1 - k) / double(n - 1);  // 1 for the oldest
	return oldest_fade * (0.3 + 0.7 * age);
}

std::vector<Still> ghost_stills(const std::vector<const sim::TraceFrame*>& frames, const GhostOptions& options,
                                size_t main) {
	std::vector<size_t> chosen = choose_stills(frames, options, main);
	std::vector<Still> out;
	for (size_t k = 0; k < chosen.size(); k++) out.push_back({frames[chosen[k]], ghost_fade(k, chosen.size())});
	return out;
}

}  // namespace render
