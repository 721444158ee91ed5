#include "gp/individual.hpp"

#include <cmath>

namespace gp {

Controller* Individual::controller(const std::string& name) {
	for (Controller& c : controllers)
		if (c.name == name) return &c;
	return nullptr;
}

const Controller* Individual::controller(const std::string& name) const {
	return const_cast<Individual*>(this)->controller(name);
}

size_t Individual::node_count() const {
	size_t n = 0;
	for (const Controller& c : controllers) n += c.tree.size();
	return n;
}

std::string make_id(int gen, long index) { return "g" + std::to_string(gen) + ".i" + std::to_string(index); }

bool fitter(const Individual& a, const Individual& b) {
	if (a.fitness != b.fitness) return a.fitness > b.fitness;
	return a.id < b.id;
}

static const std::string& atom_field(const Sexp& f, const std::string& source) {
	if (f.items.size() != 2 || !f.items[1].is_atom())
		throw InputError(source, f.line, f.col, "field (" + f.head() + " ...) takes one value");
	return f.items[1].atom;
}

static double number_field(const Sexp& f, const std::string& source) {
	double v;
	if (!parse_number(atom_field(f, source), v))
		throw InputError(source, f.items[1].line, f.items[1].col, "(" + f.head() + " ...) is not a number");
	return v;
}

static int int_field(const Sexp& f, const std::string& source) {
	double v = number_field(f, source);
	if (v != std::floor(v) || std::fabs(v) > 1e9)
		throw InputError(source, f.items[1].line, f.items[1].col, "(" + f.head() + " ...) is not an integer");
	return int(v);
}

Individual read_individual(const Sexp& s, const NodeSet& nodes, const std::string& source, int node_limit) {
	if (s.head() != "ind") throw InputError(source, s.line, s.col, "expected a record (ind ...)");
	Individual ind;
	bool have_id = false;
	for (size_t i = 1; i < s.items.size(); i++) {
		const Sexp& f = s.items[i];
		const std::string& h = f.head();
		if (h.empty()) throw InputError(source, f.line, f.col, "expected a field (name value ...)");
		if (h == "id") {
			ind.id = atom_field(f, source), have_id = true;
		} else if (h == "gen") {
			ind.gen = int_field(f, source);
		} else if (h == "group") {
			ind.group = int_field(f, source);
		} else if (h == "op") {
			ind.op = atom_field(f, source);
		} else if (h == "parents") {
			for (size_t k = 1; k < f.items.size(); k++) {
				if (!f.items[k].is_atom()) throw InputError(source, f.items[k].line, f.items[k].col, "a parent is an id");
				ind.parents.push_back(f.items[k].atom);
			}
		} else if (h == "fitness") {
			ind.fitness = number_field(f, source), ind.scored = true;
		} else if (h == "terms") {
			for (size_t k = 1; k < f.items.size(); k++) {
				const Sexp& t = f.items[k];
				if (t.head().empty() || t.items.size() != 2)
					throw InputError(source, t.line, t.col, "a term is (name value)");
				ind.terms.emplace_back(t.head(), number_field(t, source));
			}
		} else if (h == "ctl") {
			for (size_t k = 1; k < f.items.size(); k++) {
				const Sexp& c = f.items[k];
				if (c.head().empty() || c.items.size() != 2)
					throw InputError(source, c.line, c.col, "a controller is (name tree)");
				Controller ctl{c.head(), nodes.parse(c.items[1], source)};
				if (node_limit > 0 && ctl.tree.size() > size_t(node_limit))
					throw InputError(source, c.line, c.col,
					                 "controller '" + ctl.name + "' has " + std::to_string(ctl.tree.size()) +
					                     " nodes, over nodeLimit " + std::to_string(node_limit));
				ind.controllers.push_back(std::move(ctl));
			}
		} else {
			ind.extra.push_back(f);
		}
	}
	if (!have_id) throw InputError(source, s.line, s.col, "record has no (id ...)");
	if (ind.controllers.empty()) throw InputError(source, s.line, s.col, "record " + ind.id + " has no (ctl ...)");
	return ind;
}

void write_individual(std::string& out, const Individual& ind, const NodeSet& nodes) {
	out += "(ind (id ";
	out += ind.id;
	out += ") (gen " + std::to_string(ind.gen) + ") (group " + std::to_string(ind.group) + ")";
	if (!ind.op.empty()) out += " (op " + ind.op + ")";
	if (!ind.parents.empty()) {
		out += " (parents";
		for (const std::string& p : ind.parents) out += ' ', out += p;
		out += ')';
	}
	if (ind.scored) {
		out += " (fitness ";
		append_number(out, ind.fitness);
		out += ") (terms";
		for (const auto& t : ind.terms) {
			out += " (" + t.first + ' ';
			append_number(out, t.second);
			out += ')';
		}
		out += ')';
	}
	for (const Sexp& e : ind.extra) out += ' ', write(out, e);
	out += " (ctl";
	for (const Controller& c : ind.controllers) {
		out += " (" + c.name + ' ';
		nodes.write(out, c.tree);
		out += ')';
	}
	out += "))\n";
}

std::vector<Individual> read_population(const std::string& path, const NodeSet& nodes, int node_limit) {
	std::string source = path == "-" ? "<stdin>" : path;
	Reader r(read_file(path), source);
	std::vector<Individual> pop;
	Sexp s;
	while (r.next(s)) pop.push_back(read_individual(s, nodes, source, node_limit));
	if (pop.empty()) throw InputError(source, 0, 0, "no records");
	return pop;
}

}  // namespace gp
