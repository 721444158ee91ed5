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
	for (const Controller& c : adfs) n += c.tree.size();
	return n;
}

std::vector<const Tree*> Individual::adf_trees() const {
	std::vector<const Tree*> v;
	for (const Controller& c : adfs) v.push_back(&c.tree);
	return v;
}

std::string make_id(int gen, long index) { return "g" + std::to_string(gen) + ".i" + std::to_string(index); }

bool fitter(const Individual& a, const Individual& b) {
	// NaN (a record may say "(fitness nan)") ranks below every number, so
	// this stays a strict weak ordering.
	bool a_nan = std::isnan(a.fitness), b_nan = std::isnan(b.fitness);
	if (a_nan != b_nan) return b_nan;
	if (!a_nan && a.fitness != b.fitness) return a.fitness > b.fitness;
	return a.id < b.id;
}

namespace {

// Reading helpers over the token stream of one record.
struct RecordReader {
	Reader& r;

	Token expect(Token::Kind kind, const char* what) {
		Token t = r.next_token();
		if (t.kind != kind) throw r.error(t, std::string("expected ") + what);
		return t;
	}
	void close(const Token& open, const std::string& field) {
		Token t = r.next_token();
		if (t.kind == Token::End) r.unclosed(open);
		if (t.kind != Token::Close) throw r.error(t, "field (" + field + " ...) takes one value");
	}
	std::string atom(const Token& open, const std::string& field) {
		Token t = r.next_token();
		if (t.kind != Token::Atom) throw r.error(t, "field (" + field + " ...) takes one value");
		close(open, field);
		return std::string(t.text);
	}
	double number(const Token& open, const std::string& field) {
		Token t = r.next_token();
		double v;
		if (t.kind != Token::Atom || !parse_number(t.text, v)) throw r.error(t, "(" + field + " ...) is not a number");
		close(open, field);
		return v;
	}
	int integer(const Token& open, const std::string& field) {
		Token t = r.peek_token();
		double v = number(open, field);
		if (v != std::floor(v) || std::fabs(v) > 1e9) throw r.error(t, "(" + field + " ...) is not an integer");
		return int(v);
	}
	// Calls item(open) for each "(...)" inside a list until its ')'.
	template <class F>
	void each_list(const Token& open, const char* what, F item) {
		for (;;) {
			Token t = r.next_token();
			if (t.kind == Token::Close) return;
			if (t.kind == Token::End) r.unclosed(open);
			if (t.kind != Token::Open) throw r.error(t, what);
			item(t);
		}
	}
};

}  // namespace

Individual read_individual(Reader& r, const Token& first, const NodeSet& nodes, int node_limit) {
	RecordReader rr{r};
	if (first.kind == Token::Close) throw r.error(first, "unexpected ')'");
	if (first.kind != Token::Open) throw r.error(first, "expected a record (ind ...)");
	Token head = r.next_token();
	if (head.kind != Token::Atom || head.text != "ind") throw r.error(head, "expected a record (ind ...)");
	Individual ind;
	ind.line = first.line, ind.col = first.col;
	bool have_id = false;
	// Every field once: the first place of each name read so far.
	struct Seen {
		std::string_view name;
		int line, col;
	};
	std::vector<Seen> seen;
	for (;;) {
		Token f = r.next_token();
		if (f.kind == Token::Close) break;
		if (f.kind == Token::End) r.unclosed(first);
		if (f.kind != Token::Open) throw r.error(f, "expected a field (name value ...)");
		Token name = r.peek_token();
		if (name.kind != Token::Atom) throw r.error(name, "expected a field name");
		for (const Seen& s : seen)
			if (s.name == name.text)
				throw r.error(f, "field (" + std::string(name.text) + " ...) given twice (first at " +
				                     std::to_string(s.line) + ":" + std::to_string(s.col) + ")");
		seen.push_back(Seen{name.text, f.line, f.col});
		std::string h(name.text);
		if (h == "id" || h == "gen" || h == "group" || h == "op" || h == "parents" || h == "fitness" || h == "terms" ||
		    h == "ctl" || h == "steps" || h == "failed" || (h == "adf" && nodes.adf_count() > 0))
			r.next_token();
		if (h == "id") {
			ind.id = rr.atom(f, h), have_id = true;
		} else if (h == "gen") {
			Token v = r.peek_token();
			ind.gen = rr.integer(f, h);
			// 0 stands for "not given" (a blend's generation, say).
			if (ind.gen < 0)
				throw r.error(v, "(gen " + std::to_string(ind.gen) + "): generations count from 1 (0 when not given)");
		} else if (h == "group") {
			ind.group = rr.integer(f, h);
		} else if (h == "op") {
			ind.op = rr.atom(f, h);
		} else if (h == "parents") {
			for (Token t; (t = r.next_token()).kind != Token::Close;) {
				if (t.kind == Token::End) r.unclosed(f);
				if (t.kind != Token::Atom) throw r.error(t, "a parent is an id");
				ind.parents.emplace_back(t.text);
			}
		} else if (h == "fitness") {
			ind.fitness = rr.number(f, h), ind.scored = true;
		} else if (h == "terms") {
			rr.each_list(f, "a term is (name value)", [&](const Token& open) {
				std::string term(rr.expect(Token::Atom, "a term name").text);
				ind.terms.emplace_back(term, rr.number(open, term));
			});
		} else if (h == "steps") {
			double v = rr.number(f, h);
			if (v != std::floor(v) || v < 0) throw r.error(f, "(steps ...) is not a count");
			ind.steps = long(v);
		} else if (h == "failed") {
			ind.failed = rr.integer(f, h) != 0;
		} else if (h == "adf" && nodes.adf_count() > 0) {
			// (adf (adf0 BODY) (adf1 BODY) ...): every ADF of the config, in order.
			rr.each_list(f, "an ADF is (name tree)", [&](const Token& open) {
				Token n = rr.expect(Token::Atom, "an ADF name");
				std::string want = NodeSet::adf_name(int(ind.adfs.size()));
				if (n.text != want) {
					if (int(ind.adfs.size()) >= nodes.adf_count())
						throw r.error(n, "ADF '" + std::string(n.text) + "' is not one of this config's " +
						                     std::to_string(nodes.adf_count()) + " (adfs)");
					throw r.error(n, "expected ADF '" + want + "', got '" + std::string(n.text) + "'");
				}
				if (int(ind.adfs.size()) >= nodes.adf_count())
					throw r.error(n, "ADF '" + want + "' is not one of this config's " +
					                     std::to_string(nodes.adf_count()) + " (adfs)");
				Controller adf{want, nodes.adf_scope().parse(r, r.next_token())};
				Token c = r.next_token();
				if (c.kind == Token::End) r.unclosed(open);
				if (c.kind != Token::Close) throw r.error(c, "an ADF is (name tree): one tree");
				if (adf.tree.size() > size_t(nodes.adf_limit()))
					throw r.error(open, "ADF '" + want + "' has " + std::to_string(adf.tree.size()) +
					                        " nodes, over adfNodeLimit " + std::to_string(nodes.adf_limit()));
				ind.adfs.push_back(std::move(adf));
			});
			if (int(ind.adfs.size()) != nodes.adf_count())
				throw r.error(f, "(adf ...) has " + std::to_string(ind.adfs.size()) + " of this config's " +
				                     std::to_string(nodes.adf_count()) + " ADFs");
		} else if (h == "ctl") {
			rr.each_list(f, "a controller is (name tree)", [&](const Token& open) {
				Token n = rr.expect(Token::Atom, "a controller name");
				for (const Controller& c : ind.controllers)
					if (c.name == n.text) throw r.error(open, "controller '" + c.name + "' given twice");
				Controller ctl{std::string(n.text), nodes.parse(r, r.next_token())};
				Token c = r.next_token();
				if (c.kind == Token::End) r.unclosed(open);
				if (c.kind != Token::Close) throw r.error(c, "a controller is (name tree): one tree");
				if (node_limit > 0 && ctl.tree.size() > size_t(node_limit))
					throw r.error(open, "controller '" + ctl.name + "' has " + std::to_string(ctl.tree.size()) +
					                        " nodes, over nodeLimit " + std::to_string(node_limit));
				ind.controllers.push_back(std::move(ctl));
			});
		} else {
			ind.extra.push_back(r.parse_list(f));
		}
	}
	if (!have_id) throw r.error(first, "record has no (id ...)");
	if (ind.controllers.empty()) throw r.error(first, "record " + ind.id + " has no (ctl ...)");
	if (nodes.adf_count() > 0 && ind.adfs.empty())
		throw r.error(first, "record " + ind.id + " has no (adf ...): the config asks for " +
		                         std::to_string(nodes.adf_count()) + " ADFs (adfs)");
	return ind;
}

Individual read_individual(const Sexp& s, const NodeSet& nodes, const std::string& source, int node_limit) {
	Reader r(to_string(s), source);
	return read_individual(r, r.next_token(), nodes, node_limit);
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
		if (ind.steps >= 0) out += " (steps " + std::to_string(ind.steps) + ')';
		if (ind.failed) out += " (failed 1)";
	}
	for (const Sexp& e : ind.extra) out += ' ', write(out, e);
	if (!ind.adfs.empty() && nodes.adf_count() > 0) {
		out += " (adf";
		for (const Controller& c : ind.adfs) {
			out += " (" + c.name + ' ';
			nodes.adf_scope().write(out, c.tree);
			out += ')';
		}
		out += ')';
	}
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
	for (Token t; (t = r.next_token()).kind != Token::End;) pop.push_back(read_individual(r, t, nodes, node_limit));
	if (pop.empty()) throw InputError(source, 0, 0, "no records");
	return pop;
}

}  // namespace gp
