// Wavefront OBJ export of a traced motion: one file per frame, one named
// object per body, for animation packages.
#pragma once
#include <string>

#include "sim/trace.hpp"

namespace render {

// The OBJ text of one frame: boxes as 8 vertices and 6 quads, spheres as a
// low-poly mesh, each under `o BODY`.
std::string frame_obj(const sim::Trace& trace, const sim::TraceFrame& frame);

// Writes dir/frame-0001.obj ... for the frames of one test, every `stride`
// frames; returns the number of files written.
int write_obj_sequence(const sim::Trace& trace, int test, long stride, const std::string& dir);

}  // namespace render
