#include "gp/individual.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <unordered_map>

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

namespace {

// Reading helpers over the token stream of one record.  Field names are
// views into the text; a string is made only for a message.
struct RecordReader {
	Reader& r;

	Token expect(Token::Kind kind, const char* what) {
		Token t = r.next_token();
		if (t.kind != kind) throw r.error(t, std::string("expected ") + what);
		return t;
	}
	void close(const Token& open, std::string_view field) {
		Token t = r.next_token();
		if (t.kind == Token::Close) return;
		if (t.kind == Token::End) r.unclosed(open);
		throw r.error(t, "field (" + std::string(field) + " ...) takes one value");
	}
	std::string_view atom(const Token& open, std::string_view field) {
		Token t = r.next_token();
		if (t.kind != Token::Atom) throw r.error(t, "field (" + std::string(field) + " ...) takes one value");
		close(open, field);
		return t.text;
	}
	double number(const Token& open, std::string_view field) {
		Token t = r.next_token();
		double v;
		if (t.kind != Token::Atom || !parse_number(t.text, v))
			throw r.error(t, "(" + std::string(field) + " ...) is not a number");
		close(open, field);
		return v;
	}
	int integer(const Token& open, std::string_view field) {
		Token t = r.peek_token();
		double v = number(open, field);
		if (v != std::floor(v) || std::fabs(v) > 1e9)
			throw r.error(t, "(" + std::string(field) + " ...) is not an integer");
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

// The fields this toolkit knows, by name.
enum class Field { Id, Gen, Group, Op, Parents, Fitness, Terms, Ctl, Steps, Failed, Adf, Other };

Field field_of(std::string_view h) {
	switch (h.size()) {
	case 2: return h == "id" ? Field::Id : h == "op" ? Field::Op : Field::Other;
	case 3: return h == "gen" ? Field::Gen : h == "ctl" ? Field::Ctl : h == "adf" ? Field::Adf : Field::Other;
	case 5: return h == "group" ? Field::Group : h == "terms" ? Field::Terms : h == "steps" ? Field::Steps : Field::Other;
	case 6: return h == "failed" ? Field::Failed : Field::Other;
	case 7: return h == "parents" ? Field::Parents : h == "fitness" ? Field::Fitness : Field::Other;
	default: return Field::Other;
	}
}

// s made v.  An append to the emptied string: libstdc++'s assign takes a
// general replacing path, about twice the instructions for a short text.
inline void set_text(std::string& s, std::string_view v) {
	s.clear();
	s.append(v.data(), v.size());
}

// A text of up to 16 characters as one or two words and the masks of the
// characters they hold (little-endian), made at compile time: a field's
// " (NAME" is compared in a word or two, where a memcmp of a length that
// is no power of two is a call.
struct Literal {
	uint64_t word[2] = {0, 0}, mask[2] = {0, 0};
	char text[16] = {};
	size_t size = 0;
};
template <size_t N>
constexpr Literal literal(const char (&text)[N]) {
	static_assert(N - 1 <= 16, "two words at most");
	Literal l;
	l.size = N - 1;
	for (size_t i = 0; i < N - 1; i++) {
		l.word[i / 8] |= uint64_t(static_cast<unsigned char>(text[i])) << (8 * (i % 8));
		l.mask[i / 8] |= uint64_t(0xFF) << (8 * (i % 8));
		l.text[i] = text[i];
	}
	return l;
}

// Whether the characters at p (16 of them readable) begin with l's text.
GP_INLINE inline bool starts_with(const char* p, const Literal& l) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
	uint64_t w;
	std::memcpy(&w, p, 8);
	if (((w ^ l.word[0]) & l.mask[0]) != 0) return false;
	if (l.size <= 8) return true;
	std::memcpy(&w, p + 8, 8);
	return ((w ^ l.word[1]) & l.mask[1]) == 0;
#else
	return std::memcmp(p, l.text, l.size) == 0;
#endif
}

// The names of the fields as the writer writes them, with the " (" before.
constexpr Literal kIdField = literal(" (id"), kGenField = literal(" (gen"), kGroupField = literal(" (group"),
                  kOpField = literal(" (op"), kParentsField = literal(" (parents"),
                  kFitnessField = literal(" (fitness"), kTermsField = literal(" (terms"),
                  kStepsField = literal(" (steps"), kFailedField = literal(" (failed"), kCtlField = literal(" (ctl");

}  // namespace

size_t read_written(std::string_view text, const NodeSet& nodes, int node_limit, Individual& ind, int keep_ctl_text) {
	// Every check of read_tokens is made here too, but a record that fails
	// one gives 0 without a message: read_tokens reads it again and words
	// the error at its place.
	if (nodes.adf_count() > 0) return 0;
	const char* const b = text.data();
	const char* const e = b + text.size();
	const char* p = b;
	const bool* const delimiter = char_class.delimiter;
	// The atom at p, p moved past it; empty when there is none (or it is
	// quoted: read_tokens's).
	auto atom = [&]() GP_INLINE {
		const char* s = p;
		if (s < e && *s == '"') return std::string_view();
		p = atom_end(p, e);
		return std::string_view(s, size_t(p - s));
	};
	auto is = [&](char c) GP_INLINE { return p < e && *p == c ? (p++, true) : false; };
	// " VALUE)" of a field.
	auto value = [&]() GP_INLINE {
		std::string_view v = is(' ') ? atom() : std::string_view();
		return is(')') ? v : std::string_view();
	};
	auto number = [&](double& v) GP_INLINE { return parse_number(value(), v); };
	auto integer = [&](int& n) GP_INLINE {
		double v;
		if (!number(v) || v != std::floor(v) || std::fabs(v) > 1e9) return false;
		return n = int(v), true;
	};
	// The name of the field at p, p moved past it.  A name the writer
	// writes is known by its first character and compared whole, with the
	// delimiter after it: what field_of(atom()) gives, without the scan.
	auto field_name = [&]() GP_INLINE {
		// (The name's length a constant: the comparison is a word or two, no call.)
		auto known = [&](const auto& name, Field f) GP_INLINE {
			constexpr size_t n = sizeof name - 1;
			if (size_t(e - p) <= n || !delimiter[static_cast<unsigned char>(p[n])]) return Field::Adf;
			// (p[0] is name[0]: the switch below.)  Not this name: field_of's below.
			if (std::memcmp(p + 1, name + 1, n - 1) != 0) return Field::Adf;
			p += n;
			return f;
		};
		Field f = Field::Adf;
		if (p < e) {
			switch (*p) {
			case 'i': f = known("id", Field::Id); break;
			case 'g':
				if ((f = known("gen", Field::Gen)) == Field::Adf) f = known("group", Field::Group);
				break;
			case 'o': f = known("op", Field::Op); break;
			case 'p': f = known("parents", Field::Parents); break;
			case 'f': f = known("fitness", Field::Fitness); break;
			case 't': f = known("terms", Field::Terms); break;
			case 's': f = known("steps", Field::Steps); break;
			case 'c': f = known("ctl", Field::Ctl); break;
			}
		}
		return f == Field::Adf ? field_of(atom()) : f;
	};
	// " DIGITS)" of a field, up to nine digits, as integer() reads it; false
	// with p where it was for anything else, which integer() reads.
	auto digits = [&](int& n) GP_INLINE {
		const char* q = p + 1;
		if (p >= e || *p != ' ' || q >= e || unsigned(*q - '0') >= 10) return false;
		int v = 0;
		for (const char* stop = q + std::min<ptrdiff_t>(9, e - q); q < stop && unsigned(*q - '0') < 10; q++)
			v = v * 10 + (*q - '0');
		if (q >= e || *q != ')') return false;
		n = v, p = q + 1;
		return true;
	};
	// " NUMBER)" of a field whose atom is a finite number starting with a
	// digit (or '-' and a digit), read in one pass by from_chars: the value
	// parse_number gives it (every way it reads one is the nearest double);
	// false with p where it was for anything else, which number() reads.
	auto decimal = [&](double& v) GP_INLINE {
		const char* q = p + 1;
		if (e - p < 3 || *p != ' ') return false;
		if (unsigned(q[*q == '-'] - '0') >= 10) return false;
		auto r = std::from_chars(q, e, v);
		if (r.ec != std::errc() || r.ptr >= e || *r.ptr != ')' || !std::isfinite(v)) return false;
		p = r.ptr + 1;
		return true;
	};
	// The text of the fitness read by decimal(), and " TEXT)" at p where
	// TEXT is it or its negation ("-8.5" and "8.5"): the value read again
	// by its sign, p moved past it.  A record's error term is its fitness
	// negated (regression), so one of its numbers costs a comparison.
	std::string_view fitness_text;
	auto fitness_again = [&](double& v) GP_INLINE {
		if (fitness_text.empty() || p >= e || *p != ' ') return false;
		const bool fitness_negative = fitness_text[0] == '-';
		const std::string_view magnitude = fitness_text.substr(fitness_negative);
		const char* q = p + 1;
		const bool negative = q < e && *q == '-';
		q += negative;
		const size_t n = magnitude.size();
		if (size_t(e - q) <= n || q[n] != ')' || std::memcmp(q, magnitude.data(), n) != 0) return false;
		v = negative == fitness_negative ? ind.fitness : -ind.fitness;
		p = q + n + 1;
		return true;
	};
	// A tree read (or checked) at p by the node set, through a copy of p:
	// p's address never taken, it stays in a register through the lambdas
	// above instead of being stored and loaded again at every character.
	auto tree_at = [&](auto scan, auto&&... args) GP_INLINE {
		const char* q = p;
		bool ok = (nodes.*scan)(q, e, args...);
		p = q;
		return ok;
	};
	if (atom() != "ind") return 0;
	bool have_id = false;
	unsigned seen = 0;
	size_t controllers = 0;  // read into ind.controllers so far
	// One field at p, its name just read (field_at: the " (" before it):
	// false for anything read_tokens reads another way or refuses.
	auto read_field = [&](Field field, const char* field_at) GP_INLINE {
		unsigned bit = 1u << unsigned(field);
		if (seen & bit) return false;
		seen |= bit;
		switch (field) {
		case Field::Id: {
			std::string_view v = value();
			if (v.empty()) return false;
			set_text(ind.id, v), have_id = true;
			break;
		}
		case Field::Op: {
			std::string_view v = value();
			if (v.empty()) return false;
			set_text(ind.op, v);
			break;
		}
		case Field::Gen:
			if (!digits(ind.gen) && (!integer(ind.gen) || ind.gen < 0)) return false;
			break;
		case Field::Group:
			if (!digits(ind.group) && !integer(ind.group)) return false;
			break;
		case Field::Failed: {
			int n;
			if (!integer(n)) return false;
			ind.failed = n != 0;
			break;
		}
		case Field::Fitness:
			if (decimal(ind.fitness)) {
				fitness_text = std::string_view(field_at + 10, size_t(p - 1 - (field_at + 10)));  // " (fitness "
			} else if (!number(ind.fitness)) {
				return false;
			}
			ind.scored = true;
			break;
		case Field::Steps: {
			int n;
			if (digits(n)) {
				ind.steps = n;
				break;
			}
			double v;
			if (!number(v) || v != std::floor(v) || v < 0) return false;
			ind.steps = long(v);
			break;
		}
		case Field::Parents:
			ind.parents.reserve(2);
			while (!is(')')) {
				std::string_view v = is(' ') ? atom() : std::string_view();
				if (v.empty()) return false;
				ind.parents.emplace_back(v);
			}
			break;
		case Field::Terms:
			ind.terms.reserve(4);
			while (!is(')')) {
				if (!is(' ') || !is('(')) return false;
				std::string_view term = atom();
				double v;
				// Counts ("(hits 20)") as gen's are read.
				int count;
				if (term.empty()) return false;
				if (fitness_again(v)) {
				} else if (digits(count)) {
					v = count;
				} else if (!decimal(v) && !number(v)) {
					return false;
				}
				ind.terms.emplace_back(term, v);
			}
			break;
		case Field::Ctl: {
			if (keep_ctl_text == kCtlTextOnly) {
				// The text is all the reader uses: names and trees checked as
				// parse_written checks them (every number as written), no
				// tree built.  Anything else is read again below, trees and all.
				const char* const from = p;
				size_t n = 0;
				bool checked = true;
				while (checked && !is(')')) {
					std::string_view name = is(' ') && is('(') ? atom() : std::string_view();
					size_t nodes_read = 0;
					checked = !name.empty() && is(' ');
					for (size_t k = 0; checked && k < n; k++) checked = ind.controllers[k].name != name;
					checked = checked && tree_at(&NodeSet::check_written, nodes_read) && is(')') &&
					          (node_limit <= 0 || nodes_read <= size_t(node_limit));
					if (!checked) break;
					if (n == ind.controllers.size()) ind.controllers.emplace_back();
					Controller& c = ind.controllers[n++];
					set_text(c.name, name);
					c.tree.nodes.clear();
					c.tree.side_effects = true, c.tree.locals = 0;
				}
				if (checked) {
					controllers = n;
					ind.ctl_text.assign(field_at, size_t(p - field_at));
					break;
				}
				p = from;
			}
			// As written unless a number in a tree is written another way
			// ("1.50" for 1.5): the names and the layout are checked on the way.
			// The controllers already there (a record read before into
			// this Individual) lend their room: names and trees are
			// assigned, not made anew.
			bool as_written = keep_ctl_text;
			while (!is(')')) {
				if (!is(' ') || !is('(')) return false;
				std::string_view name = atom();
				if (name.empty() || !is(' ')) return false;
				for (size_t k = 0; k < controllers; k++)
					if (ind.controllers[k].name == name) return false;
				if (controllers == ind.controllers.size()) ind.controllers.emplace_back();
				Controller& c = ind.controllers[controllers];
				if (!tree_at(&NodeSet::parse_written, c.tree, keep_ctl_text ? &as_written : nullptr) || !is(')')) return false;
				if (node_limit > 0 && c.tree.size() > size_t(node_limit)) return false;
				set_text(c.name, name);
				controllers++;
			}
			if (as_written) ind.ctl_text.assign(field_at, size_t(p - field_at));
			break;
		}
		case Field::Adf:
		case Field::Other:
			return false;
		}
		return true;
	};
	// The fields first in the order the writer writes them, each looked
	// for at its place: its " (NAME" and the delimiter after it compared
	// in a word or two, and the field read with no dispatch on its name
	// (a sixth fewer instructions for a record's fields than finding each
	// by its first character).  A field not at its place is left to the
	// loop below, which reads the fields in any order.
	auto in_place = [&](const Literal& name, Field field) GP_INLINE {
		const size_t n = name.size;
		if (e - p < 16 || !starts_with(p, name) || !delimiter[static_cast<unsigned char>(p[n])]) return true;
		const char* field_at = p;
		p += n;
		return read_field(field, field_at);
	};
	if (!in_place(kIdField, Field::Id) || !in_place(kGenField, Field::Gen) || !in_place(kGroupField, Field::Group) ||
	    !in_place(kOpField, Field::Op) || !in_place(kParentsField, Field::Parents) ||
	    !in_place(kFitnessField, Field::Fitness) || !in_place(kTermsField, Field::Terms) ||
	    !in_place(kStepsField, Field::Steps) || !in_place(kFailedField, Field::Failed) || !in_place(kCtlField, Field::Ctl))
		return 0;
	while (!is(')')) {
		const char* field_at = p;
		if (!is(' ') || !is('(')) return 0;
		Field field = field_name();
		if (field == Field::Other || field == Field::Adf || !read_field(field, field_at)) return 0;
	}
	if (!have_id || controllers == 0) return 0;
	ind.controllers.resize(controllers);
	return size_t(p - b);
}

void clear_record(Individual& ind) {
	ind.id.clear();
	ind.gen = 0;
	ind.group = 0;
	ind.op.clear();
	ind.parents.clear();
	ind.scored = false;
	ind.fitness = 0;
	ind.terms.clear();
	ind.steps = -1;
	ind.failed = false;
	// The controllers stay: read_written assigns them and drops the rest.
	ind.adfs.clear();
	ind.extra.clear();
	ind.ctl_text.clear();
	ind.line = ind.col = 0;
}

Individual read_individual(Reader& r, const Token& first, const NodeSet& nodes, int node_limit, int keep_ctl_text) {
	// Records as the tools write them are read from the characters; any
	// other (and any error) token by token.
	if (first.kind == Token::Open) {
		Individual ind;
		if (size_t n = read_written(r.rest(), nodes, node_limit, ind, keep_ctl_text)) {
			ind.line = first.line, ind.col = first.col;
			r.skip(n);
			return ind;
		}
	}
	return read_tokens(r, first, nodes, node_limit);
}

Individual read_tokens(Reader& r, const Token& first, const NodeSet& nodes, int node_limit) {
	RecordReader rr{r};
	if (first.kind == Token::Close) throw r.error(first, "unexpected ')'");
	if (first.kind != Token::Open) throw r.error(first, "expected a record (ind ...)");
	Token head = r.next_token();
	if (head.kind != Token::Atom || head.text != "ind") throw r.error(head, "expected a record (ind ...)");
	Individual ind;
	ind.line = first.line, ind.col = first.col;
	bool have_id = false;
	// Every field once: the first place of each known field read so far,
	// and of each other name.
	struct Seen {
		std::string_view name;
		int line, col;
	};
	Seen known[int(Field::Other)];
	unsigned known_seen = 0;
	std::vector<Seen> others;
	for (;;) {
		Token f = r.next_token();
		if (f.kind == Token::Close) break;
		if (f.kind == Token::End) r.unclosed(first);
		if (f.kind != Token::Open) throw r.error(f, "expected a field (name value ...)");
		Token name = r.next_token();
		if (name.kind != Token::Atom) throw r.error(name, "expected a field name");
		std::string_view h = name.text;
		Field field = field_of(h);
		// (adf ...) is a field of its own only where the config has ADFs.
		if (field == Field::Adf && nodes.adf_count() == 0) field = Field::Other;
		auto twice = [&](const Seen& s) {
			throw r.error(f, "field (" + std::string(name.text) + " ...) given twice (first at " +
			                     std::to_string(s.line) + ":" + std::to_string(s.col) + ")");
		};
		if (field != Field::Other) {
			unsigned bit = 1u << unsigned(field);
			if (known_seen & bit) twice(known[int(field)]);
			known_seen |= bit, known[int(field)] = Seen{h, f.line, f.col};
		} else {
			for (const Seen& s : others)
				if (s.name == h) twice(s);
			others.push_back(Seen{h, f.line, f.col});
		}
		switch (field) {
		case Field::Id:
			ind.id = rr.atom(f, h), have_id = true;
			break;
		case Field::Gen: {
			Token v = r.peek_token();
			ind.gen = rr.integer(f, h);
			// 0 stands for "not given" (a blend's generation, say).
			if (ind.gen < 0)
				throw r.error(v, "(gen " + std::to_string(ind.gen) + "): generations count from 1 (0 when not given)");
			break;
		}
		case Field::Group:
			ind.group = rr.integer(f, h);
			break;
		case Field::Op:
			ind.op = rr.atom(f, h);
			break;
		case Field::Parents:
			ind.parents.reserve(2);
			for (Token t; (t = r.next_token()).kind != Token::Close;) {
				if (t.kind == Token::End) r.unclosed(f);
				if (t.kind != Token::Atom) throw r.error(t, "a parent is an id");
				ind.parents.emplace_back(t.text);
			}
			break;
		case Field::Fitness:
			ind.fitness = rr.number(f, h), ind.scored = true;
			break;
		case Field::Terms:
			ind.terms.reserve(4);
			rr.each_list(f, "a term is (name value)", [&](const Token& open) {
				std::string_view term = rr.expect(Token::Atom, "a term name").text;
				double v = rr.number(open, term);
				ind.terms.emplace_back(std::string(term), v);
			});
			break;
		case Field::Steps: {
			double v = rr.number(f, h);
			if (v != std::floor(v) || v < 0) throw r.error(f, "(steps ...) is not a count");
			ind.steps = long(v);
			break;
		}
		case Field::Failed:
			ind.failed = rr.integer(f, h) != 0;
			break;
		case Field::Adf:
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
			break;
		case Field::Ctl:
			ind.controllers.reserve(1);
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
			break;
		case Field::Other:
			ind.extra.push_back(r.parse_rest(f, name));
			break;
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

namespace {

template <size_t N>
inline char* put(char* p, const char (&text)[N]) {
	std::memcpy(p, text, N - 1);
	return p + N - 1;
}

// A string at p; one of up to 16 characters (ids, names: most) as one
// fixed-size copy instead of a call, which may write up to 16 characters
// past its end: the room write_individual makes has them to spare.  (Any
// std::string holds at least 16 bytes: its own 16, or more on the heap.)
inline char* put(char* p, const std::string& text) {
	if (text.size() <= 16)
		std::memcpy(p, text.data(), 16);
	else
		std::memcpy(p, text.data(), text.size());
	return p + text.size();
}

inline char* put_integer(char* p, long v) { return std::to_chars(p, p + 24, v).ptr; }

}  // namespace

void write_individual(std::string& out, const Individual& ind, const NodeSet& nodes) {
	// The record gathers in a buffer kept from record to record, room for
	// the longest it can be, and joins out in one append (no fill of room
	// it does not use): the trees are put straight into it.
	const bool plain = ind.extra.empty() && (ind.adfs.empty() || nodes.adf_count() == 0);
	size_t room = 160 + ind.id.size() + ind.op.size() + kMaxNumberText;
	for (const std::string& parent : ind.parents) room += parent.size() + 1;
	for (const auto& t : ind.terms) room += t.first.size() + kMaxNumberText + 4;
	if (!ind.ctl_text.empty())
		room += ind.ctl_text.size();
	else
		for (const Controller& c : ind.controllers) room += c.name.size() + 4 + nodes.written_room(c.tree);
	room += 16;  // put()'s fixed-size copies
	static thread_local std::vector<char> buffer(4096);
	if (buffer.size() < room) buffer.resize(std::max(room, 2 * buffer.size()));
	char* const b = buffer.data();
	char* p = b;
	p = put(p, "(ind (id ");
	p = put(p, ind.id);
	p = put(p, ") (gen ");
	p = put_integer(p, ind.gen);
	p = put(p, ") (group ");
	p = put_integer(p, ind.group);
	*p++ = ')';
	if (!ind.op.empty()) p = put(p, " (op "), p = put(p, ind.op), *p++ = ')';
	if (!ind.parents.empty()) {
		p = put(p, " (parents");
		for (const std::string& parent : ind.parents) *p++ = ' ', p = put(p, parent);
		*p++ = ')';
	}
	if (ind.scored) {
		p = put(p, " (fitness ");
		p = put_number(p, ind.fitness);
		p = put(p, ") (terms");
		for (const auto& t : ind.terms) {
			p = put(p, " (");
			p = put(p, t.first);
			*p++ = ' ';
			p = put_number(p, t.second);
			*p++ = ')';
		}
		*p++ = ')';
		if (ind.steps >= 0) p = put(p, " (steps "), p = put_integer(p, ind.steps), *p++ = ')';
		if (ind.failed) p = put(p, " (failed 1)");
	}
	if (!plain) {
		// Fields this toolkit does not know, and ADFs: appended as they
		// come, the buffer emptied first.
		out.append(b, size_t(p - b));
		p = b;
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
	}
	if (!ind.ctl_text.empty()) {
		p = put(p, ind.ctl_text);  // " (ctl ...)", its ')' and all
		p = put(p, ")\n");
	} else {
		p = put(p, " (ctl");
		for (const Controller& c : ind.controllers) {
			p = put(p, " (");
			p = put(p, c.name);
			*p++ = ' ';
			p = nodes.put(p, c.tree);
			*p++ = ')';
		}
		p = put(p, "))\n");
	}
	out.append(b, size_t(p - b));
}

std::vector<Individual> read_population(const std::string& path, const NodeSet& nodes, int node_limit,
                                        int keep_ctl_text) {
	return parse_population(read_file(path), path == "-" ? "<stdin>" : path, nodes, node_limit, keep_ctl_text);
}

std::vector<Individual> parse_population(std::string text, const std::string& source, const NodeSet& nodes,
                                         int node_limit, int keep_ctl_text, bool share_repeats, int first_line,
                                         std::vector<size_t>* order) {
	std::vector<Individual> pop;
	parse_population_into(pop, std::move(text), source, nodes, node_limit, keep_ctl_text, share_repeats, first_line,
	                      order);
	return pop;
}

void parse_population_into(std::vector<Individual>& pop, std::string text, const std::string& source,
                           const NodeSet& nodes, int node_limit, int keep_ctl_text, bool share_repeats,
                           int first_line, std::vector<size_t>* order) {
	// One record a line, as the tools write them: the lines give the room.
	size_t lines = 1;
	for (const char *p = text.data(), *e = p + text.size(); (p = static_cast<const char*>(std::memchr(p, '\n', size_t(e - p))));)
		p++, lines++;
	Reader r(std::move(text), source, first_line);
	pop.reserve(std::min(lines, r.size() / 24 + 1));  // no record is shorter than "(ind (id a) (ctl (f x)))"
	// The records read so far are pop[0, count); those after are earlier
	// ones, whose room (strings, vectors, trees) the next records take.
	size_t count = 0;
	auto next = [&]() -> Individual& {
		if (count == pop.size()) {
			pop.emplace_back();
		} else {
			clear_record(pop[count]);
		}
		return pop[count++];
	};
	// Lines already read as whole records, and where in pop they are.
	// Hashed by their length and first characters, which hold the id (the
	// lines are compared whole when the hashes meet): a line's hash costs
	// the same whatever the size of its trees.
	struct LineHash {
		size_t operator()(std::string_view line) const {
			return std::hash<std::string_view>()(line.substr(0, 40)) ^ (line.size() * 0x9E3779B97F4A7C15ull);
		}
	};
	std::unordered_map<std::string_view, size_t, LineHash> lines_read;
	if (order) order->clear(), order->reserve(pop.capacity());
	for (Token t; (t = r.next_token()).kind != Token::End;) {
		if (order) order->push_back(count);
		if (t.kind != Token::Open) {
			next() = read_tokens(r, t, nodes, node_limit);
			continue;
		}
		// The line after the record's '(' (views into r's text, kept to the end).
		std::string_view rest = r.rest();
		std::string_view line;
		if (share_repeats && t.col == 1) {
			line = rest.substr(0, std::min(rest.find('\n'), rest.size()));
			auto at = lines_read.find(line);
			if (at != lines_read.end()) {
				r.skip(line.size());
				if (order) {
					order->back() = at->second;
					continue;
				}
				Individual& copy = next();
				copy = pop[at->second];
				copy.line = t.line, copy.col = t.col;
				continue;
			}
		}
		Individual& ind = next();
		if (size_t n = read_written(rest, nodes, node_limit, ind, keep_ctl_text)) {
			ind.line = t.line, ind.col = t.col;
			r.skip(n);
			if (share_repeats && t.col == 1 && n == line.size()) lines_read.emplace(line, count - 1);
		} else {
			ind = read_tokens(r, t, nodes, node_limit);
		}
	}
	pop.resize(count);
	if (pop.empty()) throw InputError(source, 0, 0, "no records");
}

}  // namespace gp
