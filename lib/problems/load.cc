// Chooses the problem kind from the head of the character file.
#include "problems/load.hpp"
#include "problems/regression.hpp"
#include "sim/character_problem.hpp"

namespace gp {

std::unique_ptr<Problem> load_problem(const Config& cfg) {
	std::string name = cfg.str("character");
	std::string path = find_character(name, cfg.base_dir());
	if (path.empty())
		throw InputError("config", 0, 0, "no character '" + name + "' in " + share_dir() + "/characters");
	Reader r(read_file(path), path);
	Sexp root;
	if (!r.next(root)) throw InputError(path, 1, 1, "empty character file");
	std::unique_ptr<Problem> p;
	if (root.head() == "regression") p = load_regression(root, path, cfg);
	else if (root.head() == "character") p = sim::load_character(root, path, cfg);
	else throw InputError(path, root.line, root.col, "expected (character ...) or (regression ...)");
	Sexp more;
	if (r.next(more)) throw InputError(path, more.line, more.col, "unexpected expression after the character");
	return p;
}

}  // namespace gp
