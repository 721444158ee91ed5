// Symbolic regression against a data table: the problem kind of the quartic.
#pragma once
#include <memory>

#include "gp/problem.hpp"

namespace gp {

// Fitness given to an individual that fails (a non-finite output): below
// every individual that passes.
constexpr double kFailedFitness = -1e30;

std::unique_ptr<Problem> load_regression(const Sexp& root, const std::string& path, const Config& cfg);

}  // namespace gp
