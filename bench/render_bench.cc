// Times one ghost image of a 1000-step motion at 1280x720, written as PNG:
// the work ghost-render does after the simulation.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "render/renderer.hpp"

// A biped-sized character of eleven boxes walking 10 units along x.
static sim::Trace walking_trace(int steps) {
	sim::Trace t;
	t.id = "bench";
	t.character = "bench";
	const char* names[] = {"pelvis", "torso", "head", "thigh.l", "thigh.r", "shin.l", "shin.r",
	                       "foot.l", "foot.r", "arm.l", "arm.r"};
	const double sizes[][3] = {{1, 0.4, 0.8}, {1, 1.4, 0.6}, {0.5, 0.5, 0.5}, {0.3, 1, 0.3}, {0.3, 1, 0.3}, {0.25, 1, 0.25},
	                           {0.25, 1, 0.25}, {0.6, 0.15, 0.3}, {0.6, 0.15, 0.3}, {0.2, 1.2, 0.2}, {0.2, 1.2, 0.2}};
	const double heights[] = {2.3, 3.2, 4.2, 1.7, 1.7, 0.7, 0.7, 0.1, 0.1, 3.0, 3.0};
	const double sides[] = {0, 0, 0, 0.25, -0.25, 0.25, -0.25, 0.25, -0.25, 0.5, -0.5};
	for (int b = 0; b < 11; b++) {
		sim::Shape s;
		s.body = names[b];
		for (int k = 0; k < 3; k++) s.size[k] = sizes[b][k];
		t.shapes.push_back(s);
	}
	for (int step = 0; step < steps; step++) {
		sim::TraceFrame f;
		f.step = step;
		double x = 10.0 * step / steps, phase = step * 0.05;
		for (int b = 0; b < 11; b++) {
			sim::Pose p;
			double swing = (b >= 3 ? 0.4 : 0.05) * std::sin(phase + (sides[b] > 0 ? 0 : M_PI));
			p.pos[0] = x + 0.3 * std::sin(swing), p.pos[1] = heights[b], p.pos[2] = sides[b];
			p.quat[0] = std::cos(swing / 2), p.quat[3] = std::sin(swing / 2);
			f.poses.push_back(p);
		}
		t.frames.push_back(f);
	}
	return t;
}

int main() {
	sim::Trace trace = walking_trace(1000);
	std::string path = "/tmp/render-bench-" + std::to_string(getpid()) + ".png";
	auto start = std::chrono::steady_clock::now();
	render::Renderer renderer(1280, 720);
	render::ViewOptions view;
	view.ghosts.every = 100;  // eleven stills
	render::Image img = renderer.ghost_image(trace, view);
	render::write_image(path, img, {{"gp:id", trace.id}});
	double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
	std::remove(path.c_str());
	std::printf("render: %.3f s for a ghost image of a 1000-step motion at 1280x720\n", seconds);
	return 0;
}
