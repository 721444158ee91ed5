#include "sim/blend.hpp"

#include <cctype>
#include <stdexcept>

#include "gp/sexpr.hpp"

namespace sim {

std::string set_controller_name(const std::string& set, const std::string& controller) { return set + ":" + controller; }

std::vector<std::string> set_controller_names(const std::string& set, const std::vector<std::string>& controllers) {
	std::vector<std::string> out;
	for (const std::string& c : controllers) out.push_back(set_controller_name(set, c));
	return out;
}

bool is_set_name(const std::string& name) {
	if (name.empty()) return false;
	for (char ch : name)
		if (!std::isalnum((unsigned char)ch) && ch != '-' && ch != '_') return false;
	return true;
}

bool blend_field(const gp::Individual& ind, std::string sets[2]) {
	for (const gp::Sexp& e : ind.extra) {
		if (e.head() != "blend") continue;
		bool ok = e.items.size() == 3;
		for (size_t k = 1; ok && k < 3; k++) ok = e.items[k].is_atom() && is_set_name(e.items[k].atom);
		if (!ok || e.items[1].atom == e.items[2].atom)
			throw std::runtime_error("record " + ind.id + ": expected (blend STABLE UNSTABLE) naming two different sets");
		sets[0] = e.items[1].atom, sets[1] = e.items[2].atom;
		return true;
	}
	return false;
}

bool has_set_controllers(const gp::Individual& ind, const std::string& set) {
	for (const gp::Controller& c : ind.controllers) {
		size_t colon = c.name.find(':');
		if (colon != std::string::npos && (set.empty() || (colon == set.size() && c.name.compare(0, colon, set) == 0)))
			return true;
	}
	return false;
}

void check_blendable(const gp::Individual& ind, const std::vector<std::string>& controllers) {
	std::string sets[2];
	if (has_set_controllers(ind) || blend_field(ind, sets)) throw std::runtime_error("record " + ind.id + " is a blend already");
	for (const std::string& name : controllers)
		if (!ind.controller(name)) throw std::runtime_error("record " + ind.id + " has no controller '" + name + "'");
}

static void add_set(gp::Individual& blend, const gp::Individual& from, const std::string& set,
                    const std::vector<std::string>& controllers) {
	if (!is_set_name(set)) throw std::runtime_error("'" + set + "' is not a set name: use letters, digits, - and _");
	check_blendable(from, controllers);
	for (const gp::Controller& c : from.controllers) blend.controllers.push_back({set_controller_name(set, c.name), c.tree});
}

gp::Individual make_blend(const gp::Individual& stable, const gp::Individual& unstable, const std::string& stable_set,
                          const std::string& unstable_set, const std::vector<std::string>& controllers) {
	if (stable_set == unstable_set) throw std::runtime_error("the stable and unstable sets need different names");
	gp::Individual b;
	b.id = gp::make_id(0, 0);
	b.gen = 0;
	b.op = "blend";
	b.parents = {stable.id, unstable.id};
	add_set(b, stable, stable_set, controllers);
	add_set(b, unstable, unstable_set, controllers);
	b.extra.push_back(gp::Sexp::make_list(
	    {gp::Sexp::make_atom("blend"), gp::Sexp::make_atom(stable_set), gp::Sexp::make_atom(unstable_set)}));
	return b;
}

}  // namespace sim
