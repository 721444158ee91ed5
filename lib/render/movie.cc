#include "render/movie.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <signal.h>
#include <stdexcept>

#include "gp/file.hpp"
#include "render/font.hpp"
#include "render/scene.hpp"

extern char** environ;

namespace render {

namespace fs = std::filesystem;

std::string movie_format(const std::string& path) {
	std::string ext = fs::path(path).extension().string();
	if (!ext.empty()) ext = ext.substr(1);
	std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
	if (ext == "mp4" || ext == "webm" || ext == "gif") return ext;
	throw std::runtime_error(path + ": a movie is .mp4, .webm or .gif, not '" + ext + "'");
}

std::vector<std::string> movie_codec_arguments(const std::string& format) {
	// Sides rounded up to even numbers, as 4:2:0 video needs.
	if (format == "mp4")
		return {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "veryfast", "-crf", "20",
		        "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"};
	if (format == "webm")
		return {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libvpx-vp9", "-deadline", "realtime", "-cpu-used",
		        "8", "-b:v", "0", "-crf", "36", "-pix_fmt", "yuv420p", "-f", "webm"};
	if (format == "gif")
		return {"-vf", "split[a][b];[a]palettegen=max_colors=128[p];[b][p]paletteuse=dither=bayer", "-f", "gif"};
	throw std::runtime_error("no movie format '" + format + "'");
}

long movie_stride(double dt, double fps) {
	if (!(dt > 0) || !(fps > 0)) return 1;
	return std::max(1L, std::lround(1.0 / (dt * fps)));
}

std::string frame_label(const sim::Trace& trace, double time) {
	char buf[160];
	std::snprintf(buf, sizeof buf, "%s  fitness %.6g  t %.2f s", trace.id.empty() ? "-" : trace.id.c_str(), trace.fitness,
	              time);
	return buf;
}

namespace {

// ffmpeg reading raw frames on a pipe.
class Encoder {
public:
	Encoder(const std::vector<std::string>& args) {
		int fds[2];
		if (pipe(fds) != 0) throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
		posix_spawn_file_actions_t actions;
		posix_spawn_file_actions_init(&actions);
		posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
		posix_spawn_file_actions_addclose(&actions, fds[1]);
		posix_spawn_file_actions_addclose(&actions, fds[0]);
		std::vector<char*> argv;
		for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
		argv.push_back(nullptr);
		int rc = posix_spawnp(&pid_, "ffmpeg", &actions, nullptr, argv.data(), environ);
		posix_spawn_file_actions_destroy(&actions);
		close(fds[0]);
		if (rc != 0) {
			close(fds[1]);
			throw std::runtime_error("ffmpeg is needed for movies but cannot be run (Debian package ffmpeg): " +
			                         std::string(std::strerror(rc)));
		}
		fd_ = fds[1];
	}
	~Encoder() {
		if (fd_ >= 0) close(fd_);
		if (pid_ > 0) waitpid(pid_, nullptr, 0);
	}
	bool write(const std::vector<uint8_t>& bytes) {
		size_t done = 0;
		while (done < bytes.size()) {
			ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
			if (n < 0 && errno == EINTR) continue;
			if (n <= 0) return false;
			done += size_t(n);
		}
		return true;
	}
	// The exit status of ffmpeg (-1 when it did not exit normally).
	int finish() {
		close(fd_);
		fd_ = -1;
		int status = 0;
		waitpid(pid_, &status, 0);
		pid_ = -1;
		return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
	}

private:
	pid_t pid_ = -1;
	int fd_ = -1;
};

}  // namespace

int write_movie(Renderer& renderer, const sim::Trace& trace, const ViewOptions& view, long stride, double fps,
                const std::string& path) {
	std::string format = movie_format(path);
	std::vector<const sim::TraceFrame*> frames = test_frames(trace, view.test);
	if (frames.empty()) throw std::runtime_error("trace has no frames for test " + std::to_string(view.test));
	Camera cam = choose_camera(trace, frames, view, double(renderer.width()) / renderer.height());
	Bounds motion = motion_bounds(trace, frames);
	char rate[32];
	std::snprintf(rate, sizeof rate, "%g", fps);
	int written = 0;
	gp::write_atomically(path, [&](const std::string& tmp) {
		std::vector<std::string> args = {"ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo",
		                                 "-pix_fmt", "rgb24", "-s",
		                                 std::to_string(renderer.width()) + "x" + std::to_string(renderer.height()),
		                                 "-r", rate, "-i", "-"};
		for (const std::string& a : movie_codec_arguments(format)) args.push_back(a);
		args.push_back("-threads");
		args.push_back("1");
		args.push_back(tmp);
		// A reader that went away must not kill the whole tool.
		struct sigaction ignore = {}, old = {};
		ignore.sa_handler = SIG_IGN;
		sigaction(SIGPIPE, &ignore, &old);
		bool ok = true;
		{
			Encoder enc(args);
			int scale = std::max(1, renderer.height() / 240);
			for (size_t i = 0; i < frames.size() && ok; i += size_t(std::max(1L, stride))) {
				Image img = renderer.frame_image(trace, *frames[i], motion, cam, view);
				std::string label = frame_label(trace, double(frames[i]->step) * trace.dt);
				draw_text(img, 4 * scale + scale, 4 * scale + scale, label, Colour{255, 255, 255}, scale);
				draw_text(img, 4 * scale, 4 * scale, label, Colour{20, 20, 24}, scale);
				ok = enc.write(img.pixels);
				written++;
			}
			int status = enc.finish();
			ok = ok && status == 0;
		}
		sigaction(SIGPIPE, &old, nullptr);
		if (!ok) throw std::runtime_error(path + ": ffmpeg could not write the movie");
	});
	return written;
}

}  // namespace render
