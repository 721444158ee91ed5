// glTF 2.0 export of a traced motion as one binary .glb file: one node per
// body (a unit box or sphere mesh scaled to the body), animated by one
// translation and one rotation channel per body, so Blender, Houdini and
// three.js play the motion as the simulation ran it.  A motion in water
// also has a node named "water": its surface, a translucent two-sided
// square 20 beyond the motion on every side.
#pragma once
#include <string>

#include "sim/trace.hpp"

namespace render {

// The .glb bytes of one test of the trace, every `stride` frames (times in
// seconds from the first frame).
std::string gltf_binary(const sim::Trace& trace, int test, long stride);

// Writes gltf_binary to `path` through a temporary file and a rename;
// returns the number of frames.  Throws std::runtime_error.
int write_gltf(const sim::Trace& trace, int test, long stride, const std::string& path);

}  // namespace render
