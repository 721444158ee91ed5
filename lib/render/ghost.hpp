// Choosing the stills of a ghosted image: which frames, and how faded.
#pragma once
#include <vector>

#include "render/scene.hpp"

namespace render {

constexpr int default_ghost_count = 6;
// The oldest still is blended this far toward the background.
constexpr double oldest_fade = 0.8;

struct GhostOptions {
	int count = 0;         // stills including the last; 0: up to default_ghost_count, or all with every/spacing
	long every = 0;        // steps between stills
	double spacing = 0;    // distance the main body travels between stills
};

// Indexes into `frames` of the stills, oldest first.  The last frame is
// always the last still; --every and --spacing count back from it, as the
// motion's present is what the image shows.  `main` is the index of the body
// whose travel --spacing measures (sim::Trace::main_index).
//
// With neither, a motion that travels at least half the character's own
// length (`extent`, measured along the travel in its first pose) gets its
// stills at equal distances along the way, so a slow start or a pause does
// not pile them up; unless a count is given, there are only as many as keep
// them 3/4 `extent` apart (at least two, at most default_ghost_count).  A motion that stays in
// place gets its stills at equal times.
std::vector<size_t> choose_stills(const std::vector<const sim::TraceFrame*>& frames, const GhostOptions& options,
                                  size_t main = 0, double extent = 0);

// How far the main body got along its overall direction of travel (the
// horizontal line from its first to its last position), frame by frame,
// never going back: progress[i] is the furthest it had come by frame i.
std::vector<double> travel_progress(const std::vector<const sim::TraceFrame*>& frames, size_t main);

// The character's length along the horizontal direction (dx, dz) in one
// frame, from the bounding spheres of its bodies.
double extent_along(const sim::Trace& trace, const sim::TraceFrame& frame, double dx, double dz);

// The fade of still k of n (k = 0 oldest): the last is opaque, older ones
// fade more the older they are.
double ghost_fade(size_t k, size_t n);

// The stills of one test of a trace, faded.
std::vector<Still> ghost_stills(const sim::Trace& trace, const std::vector<const sim::TraceFrame*>& frames,
                                const GhostOptions& options);

}  // namespace render
