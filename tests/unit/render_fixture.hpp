// Shared by the render tests: the recorded traces in tests/fixtures/render.
#pragma once
#include <string>

#include "gp/sexpr.hpp"
#include "sim/trace.hpp"

inline sim::Trace fixture(const std::string& name) {
	std::string path = "tests/fixtures/render/" + name;
	return sim::read_trace(gp::read_file(path), path);
}
