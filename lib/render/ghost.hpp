// Choosing the stills of a ghosted image: which frames, and how faded.
#pragma once
#include <vector>

#include "render/scene.hpp"

namespace render {

constexpr int default_ghost_count = 6;
// The oldest still is blended this far toward the background.
constexpr double oldest_fade = 0.8;

struct GhostOptions {
	int count = 0;         // stills including the last; 0: default_ghost_count, or all with every/spacing
	long every = 0;        // steps between stills
	double spacing = 0;    // distance the main body travels between stills
};

// Indexes into `frames` of the stills, oldest first.  The last frame is
// always the last still; --every and --spacing count back from it, as the
// motion's present is what the image shows.  `main` is the index of the body
// whose travel --spacing measures (sim::Trace::main_index).
std::vector<size_t> choose_stills(const std::vector<const sim::TraceFrame*>& frames, const GhostOptions& options,
                                  size_t main = 0);

// The fade of still k of n (k = 0 oldest): the last is opaque, older ones
// fade more the older they are.
double ghost_fade(size_t k, size_t n);

// The stills of one test of a trace, faded.
std::vector<Still> ghost_stills(const std::vector<const sim::TraceFrame*>& frames, const GhostOptions& options,
                                size_t main = 0);

}  // namespace render
