// Shared by the physics-character tests: characters loaded from a text or
// from share/characters, shipped configs, records made of given trees.
#pragma once
#include <map>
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

// The text of a shipped character, to be changed by a test before loading.
inline std::string shipped_text(const std::string& name) { return gp::read_file(shipped(name)); }

// A shipped config (share/configs/NAME.cfg).
inline gp::Config shipped_config(const std::string& name) {
	gp::Config cfg;
	cfg.load(gp::share_dir() + "/configs/" + name + ".cfg");
	return cfg;
}

// A record whose controllers are the given trees, by controller name, and
// `rest` for every controller not given.
inline gp::Individual with_trees(const sim::CharacterProblem& p, const std::map<std::string, std::string>& trees,
                                 const std::string& rest = "0") {
	gp::Individual ind;
	ind.id = "t1";
	for (const std::string& name : p.controller_names()) {
		auto it = trees.find(name);
		std::string text = it == trees.end() ? rest : it->second;
		ind.controllers.push_back({name, p.nodes().parse(gp::parse_all(text, "tree")[0], "tree")});
	}
	return ind;
}

// One arm hanging from the world on a hinge (limits -60 to 60, torque 40),
// with JOINT_EXTRA (e.g. "(servo 200 20)") added to the hinge.
inline std::string pendulum(const std::string& joint_extra) {
	return "(character (name pendulum)\n"
	       "  (box arm (size 0.2 2 0.2) (position 0 5 0))\n"
	       "  (hinge swing (bodies world arm) (anchor 0 6 0) (axis 0 0 1) (limit -60 60) (torque 40) " +
	       joint_extra +
	       ")\n"
	       "  (controllers per-joint)\n"
	       "  (fitness (goal end (y arm)) (failure -100)))\n";
}

// One free box (no joints, so a single controller) in a medium.
inline std::string box_in(double density, const std::string& medium, double y = 5, const std::string& size = "1 1 1") {
	return "(character (name box) (box b (size " + size + ") (density " + gp::format_number(density) + ") (position 0 " +
	       gp::format_number(y) + " 0)) (controllers single) " + medium + ")";
}
