#include "problems/regression.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace gp {

namespace {

class Regression : public Problem, public Evaluator {
public:
	NodeSet set;
	std::vector<std::string> inputs;
	std::string controller = "f";
	double hit = 0.01;
	std::vector<std::vector<double>> columns;  // one per input, a value per point
	std::vector<double> target;
	std::vector<const double*> column_ptrs;
	std::vector<double> outputs;  // scratch

	void set_rows(const std::vector<std::vector<double>>& rows) {
		columns.assign(inputs.size(), {});
		target.clear();
		for (const auto& row : rows) {
			for (size_t i = 0; i < inputs.size(); i++) columns[i].push_back(row[i]);
			target.push_back(row[inputs.size()]);
		}
		point_columns();
	}
	void point_columns() {
		column_ptrs.clear();
		for (const auto& c : columns) column_ptrs.push_back(c.data());
	}
	Regression() = default;
	Regression(const Regression& o)
	    : set(o.set), inputs(o.inputs), controller(o.controller), hit(o.hit), columns(o.columns), target(o.target) {
		point_columns();
	}

	const NodeSet& nodes() const override { return set; }
	std::vector<std::string> controller_names() const override { return {controller}; }
	std::vector<std::string> term_names() const override { return {"error", "hits"}; }
	std::unique_ptr<Evaluator> make_evaluator() const override { return std::make_unique<Regression>(*this); }
	bool scores_by_generation() const override { return false; }

	Score evaluate(const Individual& ind, const EvalContext&) override {
		Score s;
		const Controller* c = ind.controller(controller);
		if (!c) {
			s.failed = true;
		} else {
			double error = 0, hits = 0;
			outputs.resize(target.size());
			// Defined nodes (and ADFs) replaced by their bodies first (only a tree that has some is copied).
			Tree expanded;
			const Tree& t = set.has_definitions() ? (expanded = set.expand(c->tree, ind.adf_trees())) : c->tree;
			evaluate_points(t, column_ptrs.data(), column_ptrs.size(), target.size(), outputs.data());
			for (size_t j = 0; j < target.size(); j++) {
				double e = std::fabs(outputs[j] - target[j]);
				if (!std::isfinite(e)) { s.failed = true; break; }
				error += e;
				hits += e <= hit;
			}
			s.steps = long(target.size());
			s.terms = {error, hits};
			s.fitness = -std::min(error, -kLowestPassingFitness);
		}
		if (s.failed) s.fitness = kFailedFitness, s.terms = {INFINITY, 0};
		return s;
	}
};

std::vector<std::vector<double>> read_table(const std::string& path, size_t columns) {
	std::ifstream in(path);
	if (!in) throw InputError(path, 0, 0, "cannot open data table");
	std::vector<std::vector<double>> rows;
	std::string line;
	int lineno = 0;
	bool header = true;
	while (std::getline(in, line)) {
		lineno++;
		size_t hash = line.find('#');
		if (hash != std::string::npos) line.erase(hash);
		std::istringstream words(line);
		std::vector<std::string> w;
		for (std::string s; words >> s;) w.push_back(s);
		if (w.empty()) continue;
		if (header) {  // the first line names the columns
			header = false;
			if (w.size() != columns)
				throw InputError(path, lineno, 1, "header has " + std::to_string(w.size()) + " columns, expected " +
				                                      std::to_string(columns));
			continue;
		}
		if (w.size() != columns) throw InputError(path, lineno, 1, "expected " + std::to_string(columns) + " columns");
		std::vector<double> row;
		for (const std::string& s : w) {
			double v;
			if (!parse_number(s, v) || !std::isfinite(v)) throw InputError(path, lineno, 1, "bad number '" + s + "'");
			row.push_back(v);
		}
		rows.push_back(std::move(row));
	}
	if (rows.empty()) throw InputError(path, 0, 0, "data table has no rows");
	return rows;
}

}  // namespace

std::unique_ptr<Problem> load_regression(const Sexp& root, const std::string& path, const Config& cfg) {
	auto p = std::make_unique<Regression>();
	p->set.add_standard();
	std::string table;
	for (size_t i = 1; i < root.items.size(); i++) {
		const Sexp& f = root.items[i];
		const std::string& h = f.head();
		auto one_atom = [&]() -> const std::string& {
			if (f.items.size() != 2 || !f.items[1].is_atom())
				throw InputError(path, f.line, f.col, "(" + h + " ...) takes one value");
			return f.items[1].atom;
		};
		if (h == "name") {
			one_atom();
		} else if (h == "inputs") {
			for (size_t k = 1; k < f.items.size(); k++) {
				if (!f.items[k].is_atom()) throw InputError(path, f.items[k].line, f.items[k].col, "an input is a name");
				p->set.add_input("Input", f.items[k].atom, "", int(p->inputs.size()));
				p->inputs.push_back(f.items[k].atom);
			}
		} else if (h == "controller") {
			p->controller = one_atom();
		} else if (h == "hit") {
			if (!parse_number(one_atom(), p->hit)) throw InputError(path, f.line, f.col, "(hit ...) takes a number");
		} else if (h == "table") {
			table = one_atom();
		} else {
			throw InputError(path, f.line, f.col, "unknown field '" + (h.empty() ? to_string(f) : h) + "' in (regression ...)");
		}
	}
	if (p->inputs.empty()) throw InputError(path, root.line, root.col, "(regression ...) has no (inputs ...)");
	if (table.empty()) throw InputError(path, root.line, root.col, "(regression ...) has no (table FILE)");
	if (table[0] != '/') {
		size_t slash = path.rfind('/');
		table = (slash == std::string::npos ? std::string(".") : path.substr(0, slash)) + "/" + table;
	}
	p->set_rows(read_table(table, p->inputs.size() + 1));
	for (const auto& sw : cfg.node_switches()) p->set.enable(sw.first, sw.second);
	if (cfg.has("constMean")) p->set.const_mean = cfg.number("constMean");
	if (cfg.has("constDeviation")) p->set.const_dev = cfg.number("constDeviation");
	return p;
}

}  // namespace gp
