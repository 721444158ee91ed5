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
