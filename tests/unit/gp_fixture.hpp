// Shared by the genetic-library tests: the standard node set with inputs x
// (slot 0) and y (slot 1).
#pragma once
#include "gp/tree.hpp"

inline gp::NodeSet standard_xy() {
	gp::NodeSet s;
	s.add_standard();
	s.add_input("Input", "x", "", 0);
	s.add_input("Input", "y", "", 1);
	return s;
}

#include <stdlib.h>

#include <filesystem>
#include <gtest/gtest.h>
#include <string>

// A path for a scratch file in this process's own new directory (removed at
// exit), so runs by other users or at the same time never meet a file left
// by another.
inline std::string scratch_path(const std::string& name) {
	struct Dir {
		std::string path = testing::TempDir() + "/gp-unit-XXXXXX";
		Dir() {
			if (!mkdtemp(&path[0])) ADD_FAILURE() << "cannot create " << path;
		}
		~Dir() {
			std::error_code ignored;
			std::filesystem::remove_all(path, ignored);
		}
	};
	static const Dir dir;
	return dir.path + "/" + name;
}
