// Movies of a traced motion: frames drawn here, labelled with the
// individual's id, fitness and the time, and piped as raw RGB to ffmpeg,
// which writes .mp4 (H.264), .webm (VP9) or .gif.
#pragma once
#include <string>
#include <vector>

#include "render/renderer.hpp"

namespace render {

// The container a movie file's extension names: "mp4", "webm" or "gif";
// throws std::runtime_error for any other.
std::string movie_format(const std::string& path);

// ffmpeg's arguments after the input for one container (codec, pixel
// format, palette for GIF).  Shared with pcp (pipeline/gpconvert.py keeps
// the same list).
std::vector<std::string> movie_codec_arguments(const std::string& format);

// Frames per second of a movie and steps of the trace per frame: real time
// at about 25 frames a second for a trace stepped every `dt` seconds.
long movie_stride(double dt, double fps = 25);

// Writes the movie of one test of the trace to `path` (through a temporary
// file beside it, renamed when ffmpeg succeeds); returns the number of
// frames.  Each frame is labelled "ID  fitness F  t S s".  Throws
// std::runtime_error when ffmpeg is missing or fails.
int write_movie(Renderer& renderer, const sim::Trace& trace, const ViewOptions& view, long stride, double fps,
                const std::string& path);

// The label drawn on frame images and movie frames.
std::string frame_label(const sim::Trace& trace, double time);

}  // namespace render
