// Shared by the render tests: the recorded traces in tests/fixtures/render
// and fresh temporary directories.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <string>

#include "gp/sexpr.hpp"
#include "sim/trace.hpp"

inline sim::Trace fixture(const std::string& name) {
	std::string path = "tests/fixtures/render/" + name;
	return sim::read_trace(gp::read_file(path), path);
}

// A fresh, empty directory name under the system's temporary directory.
inline std::string temp_dir(const std::string& tag) {
	std::filesystem::path d = std::filesystem::temp_directory_path() / ("render-" + tag + "-" + std::to_string(getpid()));
	std::filesystem::remove_all(d);
	return d.string();
}
