// Chooses the problem kind from the head of the character file.
#include "gp/nodes.hpp"
#include "problems/load.hpp"
#include "problems/regression.hpp"
#include "sim/character_problem.hpp"

namespace gp {

std::unique_ptr<Problem> load_problem(const Config& cfg) {
	std::string name = cfg.str("character");
	std::string path = find_character(name, cfg.base_dir());
	if (path.empty())
		throw cfg.error_at("character", "no character '" + name + "': not a regular file, nor a name in " + share_dir() +
		                                    "/characters");
	// Characters are small: a file beyond this is not one.
	return load_problem_text(read_file(path, 64 << 20), path, cfg);
}

std::unique_ptr<Problem> load_problem_text(const std::string& text, const std::string& path, const Config& cfg) {
	Reader r(text, path);
	Sexp root;
	if (!r.next(root)) throw InputError(path, 1, 1, "empty character file");
	// The character's own node kinds, (nodes (node NAME (args ...) BODY) ...),
	// join the node set once the problem has made it.
	std::vector<Sexp> defined;
	if (root.is_list)
		for (size_t i = 1; i < root.items.size();) {
			if (root.items[i].head() != "nodes") { i++; continue; }
			for (size_t k = 1; k < root.items[i].items.size(); k++) defined.push_back(root.items[i].items[k]);
			root.items.erase(root.items.begin() + long(i));
		}
	std::unique_ptr<Problem> p;
	if (root.head() == "regression") p = load_regression(root, path, cfg);
	else if (root.head() == "character") p = sim::load_character(root, path, cfg);
	else throw InputError(path, root.line, root.col, "expected (character ...) or (regression ...)");
	Sexp more;
	if (r.next(more)) throw InputError(path, more.line, more.col, "unexpected expression after the character");
	// Every problem owns its node set; only loading completes it.
	complete_node_set(const_cast<NodeSet&>(p->nodes()), cfg, defined, path);
	return p;
}

}  // namespace gp
