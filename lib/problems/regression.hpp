// Symbolic regression against a data table: the problem kind of the quartic.
#pragma once
#include <memory>

#include "gp/problem.hpp"

namespace gp {

std::unique_ptr<Problem> load_regression(const Sexp& root, const std::string& path, const Config& cfg);

}  // namespace gp
