// Shared by the physics-character tests: characters loaded from a text or
// from share/characters.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "gp/config.hpp"
#include "gp/problem.hpp"
#include "gp/sexpr.hpp"
#include "sim/character_problem.hpp"

// A character from the text of a character file (read as test.sx).
inline std::unique_ptr<sim::CharacterProblem> load_text(const std::string& text, const gp::Config& cfg = gp::Config()) {
	std::vector<gp::Sexp> all = gp::parse_all(text, "test.sx");
	std::unique_ptr<gp::Problem> p = sim::load_character(all.at(0), "test.sx", cfg);
	return std::unique_ptr<sim::CharacterProblem>(dynamic_cast<sim::CharacterProblem*>(p.release()));
}

// The path of a shipped character.
inline std::string shipped(const std::string& name) { return gp::share_dir() + "/characters/" + name + ".sx"; }

// A shipped character (share/characters/NAME.sx).
inline std::unique_ptr<sim::CharacterProblem> load_shipped(const std::string& name, const gp::Config& cfg = gp::Config()) {
	std::string path = shipped(name);
	std::vector<gp::Sexp> all = gp::parse_all(gp::read_file(path), path);
	std::unique_ptr<gp::Problem> p = sim::load_character(all.at(0), path, cfg);
	return std::unique_ptr<sim::CharacterProblem>(dynamic_cast<sim::CharacterProblem*>(p.release()));
}

// A config whose tests stop after n steps.
inline gp::Config max_steps(long n) {
	gp::Config cfg;
	cfg.set("maxSteps", std::to_string(n), "test", 1, 1);
	return cfg;
}
