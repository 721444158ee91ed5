// The concrete problems a character file can describe, chosen by its head:
// (regression ...) (problems/regression.hpp) or (character ...)
// (sim/character_problem.hpp).  The tools reach every problem through here.
#pragma once
#include <memory>

#include "gp/config.hpp"
#include "gp/problem.hpp"

namespace gp {

// Loads the problem the config's `character` names, with node switches and
// constant settings applied.  Throws InputError on a bad file.
std::unique_ptr<Problem> load_problem(const Config& cfg);
// The same for a character file's text already read from `path`.
std::unique_ptr<Problem> load_problem_text(const std::string& text, const std::string& path, const Config& cfg);

}  // namespace gp
