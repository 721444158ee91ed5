#include "gp/tree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace gp {

bool Tree::operator==(const Tree& o) const {
	if (nodes.size() != o.nodes.size()) return false;
	for (size_t i = 0; i < nodes.size(); i++) {
		const Node &a = nodes[i], &b = o.nodes[i];
		if (a.op != b.op || a.index != b.index || a.arity != b.arity) return false;
		if (a.op == Op::Const && a.value != b.value) return false;
	}
	return true;
}

void fix_sizes(Tree& t) {
	// Walk backwards, keeping a stack of where the subtrees met so far
	// start, nearest on top: a node's children are the top `arity` of them,
	// and its subtree ends where the one below them starts (the bottom
	// entry, n, stands for the end of the tree).  So a node's size is one
	// read, with no loop over its children.  The stack is a buffer kept from
	// tree to tree (a tree of n nodes never holds more than n + 1 on it).
	static thread_local std::vector<uint32_t> stack_buffer;
	const size_t n = t.nodes.size();
	if (stack_buffer.size() < n + 1) stack_buffer.resize(std::max<size_t>(n + 1, 2 * stack_buffer.size()));
	uint32_t* const stack = stack_buffer.data();
	stack[0] = uint32_t(n);
	size_t depth = 1;
	bool side_effects = false;
	uint16_t locals = 0;
	Node* const nodes = t.nodes.data();
	for (size_t i = n; i-- > 0;) {
		Node& node = nodes[i];
		side_effects |= node.op == Op::Set;
		if (node.op == Op::Store && node.index >= locals) locals = uint16_t(node.index + 1);
		if (depth <= node.arity) throw std::logic_error("fix_sizes: a node has fewer children than its arity");
		depth -= node.arity;
		node.size = stack[depth - 1] - uint32_t(i);
		stack[depth++] = uint32_t(i);
	}
	t.side_effects = side_effects;
	t.locals = locals;
}

void NodeSet::add_standard() {
	struct S { const char *cfg, *sym; Op op; int arity; };
	static const S standard[] = {
	    {"Add", "+", Op::Add, 2},       {"Sub", "-", Op::Sub, 2},    {"Mul", "*", Op::Mul, 2},
	    {"Div", "/", Op::Div, 2},       {"Iflz", "iflz", Op::Iflz, 3}, {"Sin", "sin", Op::Sin, 1},
	    {"Cos", "cos", Op::Cos, 1},     {"Max", "max", Op::Max, 2},  {"Min", "min", Op::Min, 2},
	    {"Fmod", "fmod", Op::Fmod, 2},  {"Const", "", Op::Const, 0},
	};
	for (const S& s : standard) add(NodeKind{s.cfg, s.sym, "", s.op, s.arity, 0, true});
}

void NodeSet::add(NodeKind k) {
	size_t at = kinds_.size();
	auto entry = [&]() -> Symbol& {
		for (Symbol& s : symbols_)
			if (s.name == k.symbol) return s;
		symbols_.push_back(Symbol{k.symbol, {}, false});
		return symbols_.back();
	};
	if (k.op == Op::Arg) {
		Symbol& s = entry();
		s.kinds.insert(s.kinds.begin(), at);
		s.takes_param |= !k.param.empty();
		if (by_arg_.size() <= size_t(k.index)) by_arg_.resize(size_t(k.index) + 1, -1);
		if (by_arg_[size_t(k.index)] < 0) by_arg_[size_t(k.index)] = int(at);
		kinds_.push_back(std::move(k));
		index_symbols();
		return;
	}
	if (k.op != Op::Const) {
		Symbol& s = entry();
		s.kinds.push_back(at);
		s.takes_param |= !k.param.empty();
	}
	std::vector<int>* slots = k.op == Op::Input ? &by_input_ : k.op == Op::Set ? &by_set_ : k.op == Op::Call ? &by_call_ : nullptr;
	if (slots) {
		if (slots->size() <= size_t(k.index)) slots->resize(size_t(k.index) + 1, -1);
		if ((*slots)[size_t(k.index)] < 0) (*slots)[size_t(k.index)] = int(at);
	} else if (by_op_[size_t(k.op)] < 0) {
		by_op_[size_t(k.op)] = int(at);
	}
	kinds_.push_back(std::move(k));
	index_symbols();
}

void NodeSet::index_symbols() {
	one_char_.fill(0);
	for (size_t i = 0; i < symbols_.size(); i++) {
		Symbol& s = symbols_[i];
		s.plain = -1;
		for (size_t at : s.kinds)
			if (kinds_[at].param.empty()) {
				s.plain = int(at);
				break;
			}
		if (s.name.size() == 1 && i < 255) one_char_[static_cast<unsigned char>(s.name[0])] = uint8_t(i + 1);
	}
	for (size_t c = 0; c < 256; c++) {
		Node& n = one_char_node_[c];
		n = Node{Op::Const, 255, 0, 1, 0};
		const Symbol* s = symbols_.size() < 255 && one_char_[c] ? &symbols_[one_char_[c] - 1] : nullptr;
		// A character that ends an atom, or starts a quoted one, is no
		// symbol's: parse_written reads the table at any character.
		bool atom_char = !char_class.delimiter[c] && c != '"';
		if (s && atom_char && !s->takes_param && s->plain >= 0 && kinds_[size_t(s->plain)].arity < 255) {
			const NodeKind& k = kinds_[size_t(s->plain)];
			n = Node{k.op, uint8_t(k.arity), uint16_t(k.index), 1, 0};
		}
		open_arity_[c] = n.arity != 255 && n.arity > 0 && n.op != Op::Set ? n.arity : 0;
		plain_leaf_[c] = n.arity == 0 && (c < '0' || c > '9');
	}
	written_.resize(kinds_.size());
	longest_written_ = 0;
	for (size_t at = 0; at < kinds_.size(); at++) {
		const NodeKind& k = kinds_[at];
		std::string& w = written_[at];
		if (k.op == Op::Const) w.clear();
		else if (k.arity == 0 && k.param.empty()) w = k.symbol;
		else w = "(" + k.symbol + (k.param.empty() ? "" : " " + k.param) + (k.arity == 0 ? ")" : " ");
		longest_written_ = std::max(longest_written_, w.size());
	}
	kind_at_.clear();
	for (int op = 0; op < kOpCount; op++) {
		const std::vector<int>* slots = op == int(Op::Input) ? &by_input_ : op == int(Op::Set) ? &by_set_
		                                : op == int(Op::Call) ? &by_call_ : op == int(Op::Arg) ? &by_arg_ : nullptr;
		KindSlots& k = kind_slots_[size_t(op)];
		k.base = uint32_t(kind_at_.size());
		if (slots) {
			k.size = uint32_t(slots->size()), k.mask = 0xFFFF;
			kind_at_.insert(kind_at_.end(), slots->begin(), slots->end());
		} else {
			k.size = 1, k.mask = 0;
			kind_at_.push_back(by_op_[size_t(op)]);
		}
	}
	short_written_.assign(kind_at_.size(), Written{});
	for (size_t slot = 0; slot < kind_at_.size(); slot++) {
		if (kind_at_[slot] < 0) continue;
		const std::string& w = written_[size_t(kind_at_[slot])];
		if (w.size() > sizeof(Written::text)) continue;
		std::memcpy(short_written_[slot].text, w.data(), w.size());
		short_written_[slot].size = w.size();
	}
}

void NodeSet::add_input(const std::string& config_name, const std::string& symbol, const std::string& param, int index) {
	add(NodeKind{config_name, symbol, param, Op::Input, 0, index, true});
}

void NodeSet::add_set(const std::string& config_name, const std::string& symbol, const std::string& param, int index) {
	add(NodeKind{config_name, symbol, param, Op::Set, 1, index, true});
}

void NodeSet::add_definition(Definition d) {
	int index = int(defs_.size());
	add(NodeKind{d.name, d.name, "", Op::Call, d.arity, index, true});
	defs_.push_back(std::move(d));
}

void NodeSet::add_argument(const std::string& name, int index) {
	add(NodeKind{name, name, "", Op::Arg, 0, index, true});
}

bool NodeSet::takes_param(std::string_view symbol) const {
	const Symbol* s = this->symbol(symbol);
	return s && s->takes_param;
}

const NodeSet::Symbol* NodeSet::find_symbol(std::string_view name) const {
	if (name.empty()) {
		for (const Symbol& s : symbols_)
			if (s.name.empty()) return &s;
		return nullptr;
	}
	for (const Symbol& s : symbols_)
		if (s.name.size() == name.size() && s.name[0] == name[0] &&
		    std::memcmp(s.name.data() + 1, name.data() + 1, name.size() - 1) == 0)
			return &s;
	return nullptr;
}

void NodeSet::add_oscillator(const std::string& config_name, const std::string& symbol, int index) {
	add(NodeKind{config_name, symbol, "", Op::Osc, 2, index, false});
}

bool NodeSet::enable(const std::string& config_name, bool on) {
	bool found = false;
	for (NodeKind& k : kinds_)
		if (k.config_name == config_name) k.enabled = on, found = true;
	return found;
}

bool NodeSet::has_config_name(const std::string& config_name) const {
	for (const NodeKind& k : kinds_)
		if (k.config_name == config_name) return true;
	return false;
}

std::vector<std::string> NodeSet::config_names() const {
	std::vector<std::string> names;
	for (const NodeKind& k : kinds_)
		if (std::find(names.begin(), names.end(), k.config_name) == names.end()) names.push_back(k.config_name);
	return names;
}

std::vector<const NodeKind*> NodeSet::functions() const {
	std::vector<const NodeKind*> v;
	for (const NodeKind& k : kinds_)
		if (k.enabled && k.arity > 0) v.push_back(&k);
	return v;
}

std::vector<const NodeKind*> NodeSet::terminals() const {
	std::vector<const NodeKind*> v;
	for (const NodeKind& k : kinds_)
		if (k.enabled && k.arity == 0) v.push_back(&k);
	return v;
}

int NodeSet::min_function_arity() const {
	int m = 0;
	for (const NodeKind* k : functions())
		if (m == 0 || k->arity < m) m = k->arity;
	return m;
}

Node NodeSet::make(const NodeKind& k, Rng& rng) const {
	Node n{k.op, uint8_t(k.arity), uint16_t(k.index), 1, 0.0};
	if (k.op == Op::Const) n.value = rng.normal(const_mean, const_dev);
	return n;
}

const NodeKind* NodeSet::kind_of(const Node& n) const {
	int at = kind_index(n);
	return at < 0 ? nullptr : &kinds_[size_t(at)];
}

int NodeSet::kind_index(const Node& n) const {
	int at = -1;
	if (n.op == Op::Input || n.op == Op::Set || n.op == Op::Call || n.op == Op::Arg) {
		const std::vector<int>& slots = n.op == Op::Input ? by_input_ : n.op == Op::Set ? by_set_ : n.op == Op::Call ? by_call_ : by_arg_;
		if (n.index < slots.size()) at = slots[n.index];
	} else {
		at = by_op_[size_t(n.op)];
	}
	return at;
}

const NodeKind* NodeSet::lookup_param(const Symbol* s, std::string_view param) const {
	for (size_t at : s->kinds) {
		const NodeKind& k = kinds_[at];
		if (std::string_view(k.param) == param) return &k;
	}
	return nullptr;
}

Tree NodeSet::parse(Reader& r, const Token& first) const {
	// Iterative, straight from tokens: records are large and many, so no
	// intermediate Sexp is built.
	struct Open {
		Token at;
		std::string_view symbol;
		int arity, remaining;
		uint32_t start;  // its node's place: its size is known at its ')'
	};
	// The open lists, kept from tree to tree: no allocation per tree.
	static thread_local std::vector<Open> stack;
	stack.clear();
	// Nodes gather in a buffer kept from tree to tree, then go into the
	// tree in one allocation of the exact size.
	static thread_local std::vector<Node> nodes;
	nodes.clear();
	Tree t;
	t.side_effects = false;
	Token tok = first;
	auto inputs_text = [](int n) { return std::to_string(n) + (n == 1 ? " input" : " inputs"); };
	for (;;) {
		if (!stack.empty()) stack.back().remaining--;
		if (tok.kind == Token::Atom) {
			double v;
			if (parse_number(tok.text, v)) {
				if (!std::isfinite(v)) throw r.error(tok, "constant '" + std::string(tok.text) + "' is not finite");
				nodes.push_back(Node{Op::Const, 0, 0, 1, v});
			} else {
				const NodeKind* k = lookup(tok.text, "", false);
				if (!k) throw r.error(tok, "unknown node '" + std::string(tok.text) + "'");
				if (k->arity != 0)
					throw r.error(tok, "node '" + std::string(tok.text) + "' takes " + inputs_text(k->arity) +
					                       "; write it as a list");
				nodes.push_back(Node{k->op, 0, uint16_t(k->index), 1, 0});
			}
		} else if (tok.kind == Token::Open) {
			Token sym = r.next_token();
			if (sym.kind != Token::Atom) throw r.error(sym, "expected a node name after '('");
			const NodeKind* k = nullptr;
			const Symbol* kinds = symbol(sym.text);
			bool takes_param = kinds && kinds->takes_param;
			// Only a kind that takes a parameter needs the next token.
			Token param{Token::End, {}, 0, 0};
			if (takes_param) {
				param = r.peek_token();
				if (param.kind == Token::Atom && (k = lookup(kinds, param.text, true))) r.next_token();
			}
			if (!k && kinds) k = lookup(kinds, "", false);
			if (!k) {
				// Name the parameter only for kinds that take one: "(joint ankle.x)".
				std::string what(sym.text);
				if (takes_param && param.kind == Token::Atom) what += " " + std::string(param.text);
				throw r.error(sym, "unknown node '" + what + "'");
			}
			t.side_effects |= k->op == Op::Set;
			stack.push_back(Open{tok, sym.text, k->arity, k->arity, uint32_t(nodes.size())});
			nodes.push_back(Node{k->op, uint8_t(k->arity), uint16_t(k->index), 1, 0});
		} else if (tok.kind == Token::Close) {
			throw r.error(tok, "unexpected ')': expected a node");
		} else {
			throw r.error(tok, "unexpected end of input: expected a node");
		}
		// Close every list whose inputs are all read.
		while (!stack.empty() && stack.back().remaining == 0) {
			Token c = r.next_token();
			const Open& o = stack.back();
			if (c.kind == Token::End) r.unclosed(o.at);
			if (c.kind != Token::Close) {
				int given = o.arity;
				for (; c.kind != Token::Close; c = r.next_token()) {
					if (c.kind == Token::End) r.unclosed(o.at);
					r.parse_from(c);
					given++;
				}
				throw r.error(o.at, "node '" + std::string(o.symbol) + "' takes " + inputs_text(o.arity) + ", got " +
				                        std::to_string(given));
			}
			nodes[o.start].size = uint32_t(nodes.size() - o.start);
			stack.pop_back();
		}
		if (stack.empty()) break;
		tok = r.next_token();
		if (tok.kind == Token::Close) {
			const Open& o = stack.back();
			throw r.error(o.at, "node '" + std::string(o.symbol) + "' takes " + inputs_text(o.arity) + ", got " +
			                        std::to_string(o.arity - o.remaining));
		}
		if (tok.kind == Token::End) r.unclosed(stack.back().at);
	}
	// Sizes and side_effects were set on the way; parsed trees have no
	// Store nodes, so no locals.
	t.nodes.assign(nodes.begin(), nodes.end());
	return t;
}

bool NodeSet::parse_written(const char*& p, const char* const e, Tree& t, bool* as_written) const {
	return scan_written<true>(p, e, &t, as_written, nullptr);
}

bool NodeSet::check_written(const char*& p, const char* const e, size_t& nodes) const {
	return scan_written<false>(p, e, nullptr, nullptr, &nodes);
}

template <bool kBuild>
bool NodeSet::scan_written(const char*& pp, const char* const e, Tree* t, bool* as_written, size_t* node_count) const {
	// The layout only: any other character, and any input parse() would
	// refuse, gives false before a message is made, so parse() words every
	// error as it always has.  Without kBuild no node is stored: the
	// nodes are counted, and a number not written as write() writes it
	// gives false too.
	const bool* const delimiter = char_class.delimiter;
	struct Open {
		uint32_t start;
		uint32_t remaining;
	};
	// Buffers kept from tree to tree, doubled when full: no allocation a
	// tree.  Both of one size, checked once a node: a list is opened just
	// after its node is pushed (depth <= count), so while the count is
	// below the room, so is the depth.
	static thread_local std::vector<Open> open_buffer(256);
	static thread_local std::vector<Node> node_buffer(256);
	Open* stack = open_buffer.data();
	Node* nodes = node_buffer.data();
	size_t room = std::min(open_buffer.size(), node_buffer.size());
	size_t depth = 0, count = 0;
	auto push_node = [&](const Node& n) {
		if (count == room) {
			open_buffer.resize(2 * count), node_buffer.resize(2 * count);
			stack = open_buffer.data(), nodes = node_buffer.data(), room = 2 * count;
		}
		if constexpr (kBuild) nodes[count] = n;
		count++;
	};
	auto push_open = [&](uint32_t arity) { stack[depth++] = Open{uint32_t(count - 1), arity}; };
	bool side_effects = false;
	const char* p = pp;
	for (;;) {
		// One node at p.  Most are one character: "(+ " opens a function,
		// "x" followed by a delimiter is a terminal, each read from the
		// table in a few operations; anything else below.
		if (e - p >= 3) {
			const unsigned char c = static_cast<unsigned char>(p[0]), next = static_cast<unsigned char>(p[1]);
			if (c == '(') {
				if (uint8_t arity = open_arity_[next]; arity && p[2] == ' ') {
					push_node(one_char_node_[next]);
					push_open(arity);
					p += 3;
					continue;
				}
			} else if (plain_leaf_[c] && delimiter[next]) {
				push_node(one_char_node_[c]);
				p++;
				goto complete;
			}
		}
		{
			const WrittenNode w = other_written(p, e, kBuild, as_written);
			if (!w.end) return false;
			p = w.end;
			if constexpr (kBuild) side_effects |= w.node.op == Op::Set;
			push_node(w.node);
			if (w.node.arity > 0) {
				push_open(w.node.arity);
				continue;
			}
		}
	complete:
		// A node is complete: close each list whose inputs are all read.
		for (;;) {
			if (depth == 0) {
				if constexpr (kBuild) {
					t->nodes.assign(nodes, nodes + count);
					t->side_effects = side_effects;
					t->locals = 0;
				} else {
					*node_count = count;
				}
				pp = p;
				return true;
			}
			Open& o = stack[depth - 1];
			if (--o.remaining > 0) {
				if (p >= e || *p != ' ') return false;
				p++;
				break;
			}
			if (p >= e || *p != ')') return false;
			p++;
			if constexpr (kBuild) nodes[o.start].size = uint32_t(count - o.start);
			depth--;
		}
	}
}

NodeSet::WrittenNode NodeSet::other_written(const char* p, const char* const e, bool build, bool* as_written) const {
	// A node at p that the tables of scan_written's loop do not give: a
	// number, a name of more than one character, a function whose symbol
	// takes a parameter or has a side effect.  Out of the loop, so the
	// loop keeps its state in registers.  The node and the end of its text
	// (after the space after a function's name, after a leaf); no end for
	// anything else.  Without build, a number not written as write() writes
	// it is refused; with it, *as_written (when given) says whether it is.
	const WrittenNode none{Node{}, nullptr};
	auto atom_end = [&](const char* q) { return gp::atom_end(q, e); };
	if (p >= e) return none;
	if (*p == '(') {
		const char* s = ++p;
		p = atom_end(p);
		// "(" followed by a name and a space: "(x)" and the like are parse()'s.
		if (p == s || *s == '"' || p >= e || *p != ' ') return none;
		if (p == s + 1) {
			const Node& n = one_char_node_[static_cast<unsigned char>(*s)];
			if (n.arity != 255) {
				// "(+ ": a function of one character (a terminal here is "(x)": parse()'s).
				if (n.arity == 0) return none;
				return {n, p + 1};
			}
		}
		const Symbol* kinds = symbol(std::string_view(s, size_t(p - s)));
		if (!kinds) return none;
		const NodeKind* k = nullptr;
		if (kinds->takes_param) {
			const char* q = atom_end(p + 1);
			if (q > p + 1 && p[1] != '"' && (k = lookup(kinds, std::string_view(p + 1, size_t(q - p - 1)), true)))
				p = q;
		}
		if (!k && !(k = lookup(kinds, "", false))) return none;
		const Node n{k->op, uint8_t(k->arity), uint16_t(k->index), 1, 0};
		if (k->arity > 0) {
			if (p >= e || *p != ' ') return none;
			return {n, p + 1};
		}
		if (p >= e || *p != ')') return none;
		return {n, p + 1};
	}
	const char* s = p;
	p = atom_end(p);
	if (p == s || *s == '"') return none;
	if (p == s + 1) {
		const Node& n = one_char_node_[static_cast<unsigned char>(*s)];
		// "x": a terminal of one character that is no digit.
		if (n.arity == 0 && unsigned(*s - '0') >= 10) return {n, p};
	}
	std::string_view text(s, size_t(p - s));
	double v;
	if (parse_number(text, v)) {
		if (!std::isfinite(v)) return none;
		if (!build || (as_written && *as_written)) {
			char w[kMaxNumberText];
			size_t n = size_t(put_number(w, v) - w);
			bool same = n == text.size() && std::memcmp(w, text.data(), n) == 0;
			if (!build) {
				if (!same) return none;
			} else {
				*as_written = same;
			}
		}
		return {Node{Op::Const, 0, 0, 1, v}, p};
	}
	const NodeKind* k = lookup(text, "", false);
	if (!k || k->arity != 0) return none;
	return {Node{k->op, 0, uint16_t(k->index), 1, 0}, p};
}

Tree NodeSet::parse(const Sexp& s, const std::string& source) const {
	Reader r(to_string(s), source);
	return parse(r, r.next_token());
}

void NodeSet::write(std::string& out, const Tree& t) const {
	// The text gathers in a buffer kept from tree to tree and joins out in
	// one append.
	static thread_local std::vector<char> buf;
	size_t room = written_room(t);
	if (buf.size() < room) buf.resize(room);
	out.append(buf.data(), size_t(put(buf.data(), t) - buf.data()));
}

char* NodeSet::put(char* p, const Tree& t) const {
	// One pass over the prefix array with a stack of the inputs each open
	// list still expects, so no depth of tree can overflow the call stack.
	// A function's text ends with the space before its first input, a
	// leaf's is followed by its closing parentheses and a space (the last
	// one dropped).  Room: a node's text or a number, a space and its
	// closing parentheses come after the tree's last node at most once per
	// node.
	if (t.nodes.empty()) return p;
	static thread_local std::vector<uint32_t> open_buffer;
	if (open_buffer.size() < t.nodes.size() + 1) open_buffer.resize(t.nodes.size() + 1);
	uint32_t* const open = open_buffer.data();
	size_t depth = 0;
	open[0] = UINT32_MAX;  // a guard: no tree's leaves count it down to 0
	const KindSlots* const slots = kind_slots_.data();
	const int* const kind_at = kind_at_.data();
	const Written* const short_texts = short_written_.data();
	for (const Node& n : t.nodes) {
		if (n.op != Op::Const) {
			const KindSlots& k = slots[size_t(n.op)];
			size_t i = n.index & k.mask;
			int at;
			if (i < k.size && short_texts[k.base + i].size) {
				// The buffer has room: per node more than the block.
				const Written& w = short_texts[k.base + i];
				std::memcpy(p, w.text, sizeof w.text);
				p += w.size;
			} else if ((at = i < k.size ? kind_at[k.base + i] : -1) < 0) {
				// Not a kind of this set: "?" in its place.
				if (n.arity > 0) *p++ = '(';
				*p++ = '?';
				if (n.arity > 0) *p++ = ' ';
			} else {
				const std::string& w = written_[size_t(at)];
				std::memcpy(p, w.data(), w.size());
				p += w.size();
			}
			if (n.arity > 0) {
				open[++depth] = n.arity;
				continue;
			}
		} else {
			p = put_number(p, n.value);
		}
		// A leaf: one input fewer for its list; it closes every list it completes.
		while (--open[depth] == 0) *p++ = ')', depth--;
		*p++ = ' ';
	}
	return p[-1] == ' ' ? p - 1 : p;
}

Sexp NodeSet::to_sexp(const Tree& t) const {
	std::string s;
	write(s, t);
	Reader r(s, "tree");
	Sexp out;
	r.next(out);
	return out;
}

static NativeFn native_of(const Node& n) {
	NativeFn fn;
	static_assert(sizeof fn == sizeof n.value, "a function pointer fits a node's value");
	std::memcpy(&fn, &n.value, sizeof fn);
	return fn;
}

static double call_native(const Node& n, const double* values) {
	return native_of(n)(values, values + n.index);
}

static inline double protected_div(double a, double b) { return std::fabs(b) < 1e-6 ? 1.0 : a / b; }
static inline double protected_fmod(double a, double b) { return std::fabs(b) < 1e-6 ? a : std::fmod(a, b); }
static const double kTwoPi = 6.283185307179586;
// (osc PERIOD PHASE) at clock in[index] with phase offset in[index + 1]; in
// this order of operations, which fold_constants spells out in plain nodes.
static inline double oscillator(const double* in, uint16_t index, double period, double phase) {
	double x = protected_div(in[index], period) + phase;
	x = x + in[index + 1];
	return std::sin(kTwoPi * x);
}

// Trees with side effects: in prefix order, first input first, Iflz running
// only the branch it returns.  An explicit stack of the open functions stands
// in for recursion, so no depth of tree can overflow the call stack.
static double eval_ordered(const Tree& t, const double* in, double* act, double* loc) {
	struct Frame {
		const Node* n;
		int done;      // inputs evaluated so far
		double first;  // the first input's value (Iflz: 1 when the else branch runs)
		const Node* body = nullptr;  // Let: its body, run after the store
		size_t base = 0;             // Native: where its inputs start in `values`
	};
	std::vector<Frame> stack;
	std::vector<double> values;  // inputs of open Native nodes
	const Node* p = t.nodes.data();
	double v = 0;
	for (;;) {
		const Node& n = *p++;
		if (n.arity > 0 && n.op != Op::Call && n.op != Op::Arg) {
			stack.push_back(Frame{&n, 0, 0});
			if (n.op == Op::Let) stack.back().body = p, p += p->size;  // the store (second input) first
			if (n.op == Op::Native) stack.back().base = values.size();
			continue;
		}
		switch (n.op) {
		case Op::Const: v = n.value; break;
		case Op::Input: v = in[n.index]; break;
		case Op::Local: v = loc[n.index]; break;
		case Op::Native: v = call_native(n, nullptr); break;
		default: v = NAN, p = &n + n.size; break;  // not in an expanded tree
		}
		// Hand v up to the functions it completes.
		for (;;) {
			if (stack.empty()) return v;
			Frame& f = stack.back();
			f.done++;
			const Op op = f.n->op;
			if (op == Op::Sin) v = std::sin(v);
			else if (op == Op::Cos) v = std::cos(v);
			else if (op == Op::Set) act[f.n->index] += v;
			else if (op == Op::Store) loc[f.n->index] = v;
			else if (op == Op::Let) {
				if (f.done == 1) {  // stored: now the body
					p = f.body;
					break;
				}
				p = f.n + f.n->size;  // v is the body's value
			} else if (op == Op::Native) {
				values.push_back(v);
				if (f.done < f.n->arity) break;
				v = call_native(*f.n, values.data() + f.base);
				values.resize(f.base);
			} else if (op == Op::Iflz) {
				if (f.done == 1) {
					// v is the condition: skip the then-branch unless it runs.
					if (!(v < 0)) p += p->size, f.first = 1;
					break;
				}
				if (f.first == 0) p += p->size;  // the then-branch ran: skip the else-branch
			} else if (f.done == 1) {
				f.first = v;
				break;
			} else {
				double a = f.first;
				switch (op) {
				case Op::Add: v = a + v; break;
				case Op::Sub: v = a - v; break;
				case Op::Mul: v = a * v; break;
				case Op::Div: v = protected_div(a, v); break;
				case Op::Max: v = std::max(a, v); break;
				case Op::Min: v = std::min(a, v); break;
				case Op::Fmod: v = protected_fmod(a, v); break;
				case Op::Osc: v = oscillator(in, f.n->index, a, v); break;
				default: break;
				}
			}
			stack.pop_back();
		}
	}
}

// Pure trees: one pass from the end of the prefix array.  A function's first
// input is on top of the stack, its second below it.  Dispatch is threaded
// (one indirect jump per node, GCC's labels as values): the step loop of a
// physics run spends much of its time here.
// The labels of an evaluator's handlers by Op, in its order (GCC's labels
// as values), and the check that every op has one.
#define GP_JUMP_TABLE(jump)                                                                                \
	static void* const jump[] = {&&k_const, &&k_input, &&k_add,  &&k_sub,   &&k_mul,   &&k_div,  &&k_iflz, \
	                             &&k_sin,   &&k_cos,   &&k_max,  &&k_min,   &&k_fmod,  &&k_set,  &&k_osc,  \
	                             &&k_call,  &&k_call,  &&k_let,  &&k_store, &&k_local, &&k_native};        \
	static_assert(sizeof jump / sizeof jump[0] == kOpCount, "a label per op")

static double eval_pure(const Tree& t, const double* in) {
	constexpr size_t small = 256;
	double local[small];
	std::vector<double> big;
	double* stack = local;
	if (t.size() > small) big.resize(t.size()), stack = big.data();
	double slots_small[16];
	std::vector<double> slots_big;
	double* loc = slots_small;
	if (t.locals > 16) slots_big.resize(t.locals), loc = slots_big.data();
	// The top of the stack lives in a register; sp points past the rest.
	double top = 0;
	double* sp = stack;
	const Node* const first = t.nodes.data();
	const Node* n = first + t.size();
	GP_JUMP_TABLE(jump);
#define NEXT                                     \
	do {                                         \
		if (n == first) return top;              \
		--n;                                     \
		goto* jump[static_cast<int>(n->op)];     \
	} while (0)
	NEXT;
k_const: *sp++ = top, top = n->value; NEXT;
k_input: *sp++ = top, top = in[n->index]; NEXT;
k_add: top = top + *--sp; NEXT;
k_sub: top = top - *--sp; NEXT;
k_mul: top = top * *--sp; NEXT;
k_div: top = protected_div(top, *--sp); NEXT;
k_iflz: {
	double then = sp[-1], otherwise = sp[-2];
	sp -= 2;
	top = top < 0 ? then : otherwise;
	NEXT;
}
k_sin: top = std::sin(top); NEXT;
k_cos: top = std::cos(top); NEXT;
k_max: top = std::max(top, *--sp); NEXT;
k_min: top = std::min(top, *--sp); NEXT;
k_fmod: top = protected_fmod(top, *--sp); NEXT;
k_set: NEXT;  // never in a pure tree
k_call: {       // never in an expanded tree
	sp -= n->arity;
	if (n->arity == 0) *sp++ = top;
	top = NAN;
	NEXT;
}
k_let: --sp; NEXT;  // the body's value on top; the stored value below it goes
k_store: loc[n->index] = top; NEXT;
k_local: *sp++ = top, top = loc[n->index]; NEXT;
k_native: {
	int k = n->arity;
	double values[256];
	if (k == 0) {
		*sp++ = top;
	} else {
		values[0] = top;
		for (int j = 1; j < k; j++) values[j] = sp[-j];
		sp -= k - 1;
	}
	top = call_native(*n, values);
	NEXT;
}
k_osc: top = oscillator(in, n->index, top, *--sp); NEXT;
#undef NEXT
}

double evaluate(const Tree& t, const double* inputs, double* actuators) {
	if (t.nodes.empty()) return 0;
	if (!t.side_effects) return eval_pure(t, inputs);
	std::vector<double> loc(t.locals);
	return eval_ordered(t, inputs, actuators, loc.data());
}

namespace {

// Two lanes of doubles: the loops of evaluate_points run on these, a
// compile-time number of them, so every node's work is a few whole-register
// operations with no remainder loop.  Each lane computes exactly what the
// scalar code does (IEEE + - * / are the same in every lane; the selects pick
// the same value), so the bits do not depend on the lane width.
typedef double Lanes __attribute__((vector_size(16)));
typedef long long LaneMask __attribute__((vector_size(16)));
constexpr size_t kLanes = 2;

inline Lanes load_lanes(const double* p) {
	Lanes v;
	std::memcpy(&v, p, sizeof v);
	return v;
}
inline void store_lanes(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }

// One node's loop over L points: dest[j] = f(a[j], b[j]).  dest may be b
// itself (a function's result takes its deepest input's place), never a part
// of it: each pair of lanes is read whole before it is written.
template <size_t L, class F>
inline void lanes2(double* dest, const double* a, const double* b, F f) {
	for (size_t j = 0; j < L; j += kLanes) store_lanes(dest + j, f(load_lanes(a + j), load_lanes(b + j)));
}

inline Lanes lanes_abs(Lanes v) {
	LaneMask bits;
	std::memcpy(&bits, &v, sizeof v);
	bits &= LaneMask{0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
	std::memcpy(&v, &bits, sizeof v);
	return v;
}

// Evaluates a pure tree at L points: cols[i] holds input i at the L points;
// the value comes back as a pointer to L values (into scratch, into cols, or
// into a constant's slot).  The stack holds pointers: an input is not
// copied, only pointed at; a computed value lives in the scratch slot of its
// depth (scratch + d * L for depth d), where its function's result replaces
// it, so a pointer on the stack is either its depth's slot or an input's
// column.  Dispatch is threaded, as in eval_pure.
template <size_t L>
const double* eval_block(const Tree& t, const double* const* cols, const double** stack, double* scratch, double* loc) {
	const double** sp = stack;  // past the top
	double* slot = scratch;     // the slot of the next value pushed
	const Node* const first = t.nodes.data();
	const Node* nd = first + t.size();
	GP_JUMP_TABLE(jump);
#define NEXT                                     \
	do {                                         \
		if (nd == first) return stack[0];        \
		--nd;                                    \
		goto* jump[static_cast<int>(nd->op)];    \
	} while (0)
	// A function of two inputs: the first on top, its result in the slot of
	// the second.
#define BINARY(...)                                 \
	do {                                           \
		double* dest = slot - 2 * L;               \
		lanes2<L>(dest, sp[-1], sp[-2], __VA_ARGS__);      \
		slot -= L, sp[-2] = dest, --sp;            \
		NEXT;                                      \
	} while (0)
	// A function of one input, lane by lane.
#define UNARY(F)                                              \
	do {                                                      \
		double* dest = slot - L;                              \
		const double* a = sp[-1];                             \
		for (size_t j = 0; j < L; j++) dest[j] = F(a[j]);     \
		sp[-1] = dest;                                        \
		NEXT;                                                 \
	} while (0)
	NEXT;
k_const:
	for (size_t j = 0; j < L; j++) slot[j] = nd->value;
	*sp++ = slot, slot += L;
	NEXT;
k_input: *sp++ = cols[nd->index], slot += L; NEXT;
k_add: BINARY([](Lanes x, Lanes y) { return x + y; });
k_sub: BINARY([](Lanes x, Lanes y) { return x - y; });
k_mul: BINARY([](Lanes x, Lanes y) { return x * y; });
	// protected_div lane by lane: 1 where |y| < 1e-6, else x / y.
k_div: BINARY([](Lanes x, Lanes y) {
	const Lanes one = {1.0, 1.0}, tiny = {1e-6, 1e-6};
	return lanes_abs(y) < tiny ? one : x / y;
});
	// std::max(x, y) is (x < y ? y : x), std::min(x, y) (y < x ? y : x).
k_max: BINARY([](Lanes x, Lanes y) { return x < y ? y : x; });
k_min: BINARY([](Lanes x, Lanes y) { return y < x ? y : x; });
k_fmod: {
	double* dest = slot - 2 * L;
	const double *a = sp[-1], *b = sp[-2];
	for (size_t j = 0; j < L; j++) dest[j] = protected_fmod(a[j], b[j]);
	slot -= L, sp[-2] = dest, --sp;
	NEXT;
}
k_sin: UNARY(std::sin);
k_cos: UNARY(std::cos);
k_iflz: {
	double* dest = slot - 3 * L;
	const double *a = sp[-1], *b = sp[-2], *c = sp[-3];
	for (size_t j = 0; j < L; j += kLanes) {
		const Lanes zero = {0.0, 0.0};
		Lanes x = load_lanes(a + j), y = load_lanes(b + j), z = load_lanes(c + j);
		store_lanes(dest + j, x < zero ? y : z);
	}
	slot -= 2 * L, sp[-3] = dest, sp -= 2;
	NEXT;
}
k_set: NEXT;  // never in a pure tree
k_let: {
	// The body's value (first input) is the result; the stored value goes.
	double* dest = slot - 2 * L;
	std::memcpy(dest, sp[-1], L * sizeof(double));
	slot -= L, sp[-2] = dest, --sp;
	NEXT;
}
k_store:
	// The value stays on the stack as the store's own (its slot or a column).
	std::memcpy(loc + size_t(nd->index) * L, sp[-1], L * sizeof(double));
	NEXT;
k_local:
	std::memcpy(slot, loc + size_t(nd->index) * L, L * sizeof(double));
	*sp++ = slot, slot += L;
	NEXT;
k_native: {
	const int k = nd->arity;
	double* dest = slot - size_t(k) * L;
	for (size_t j = 0; j < L; j++) {
		double values[256];
		for (int q = 0; q < k; q++) values[q] = sp[-(q + 1)][j];
		dest[j] = call_native(*nd, values);
	}
	sp -= k, *sp++ = dest, slot = dest + L;
	NEXT;
}
k_call: {  // never in an expanded tree
	double* dest = slot - size_t(nd->arity) * L;
	for (size_t j = 0; j < L; j++) dest[j] = NAN;
	sp -= nd->arity, *sp++ = dest, slot = dest + L;
	NEXT;
}
k_osc: {
	double* dest = slot - 2 * L;
	const double *a = sp[-1], *b = sp[-2];
	const double* clock = cols[nd->index];
	const double* offset = cols[nd->index + 1];
	for (size_t j = 0; j < L; j++) {
		double row[2] = {clock[j], offset[j]};
		dest[j] = oscillator(row, 0, a[j], b[j]);
	}
	slot -= L, sp[-2] = dest, --sp;
	NEXT;
}
#undef UNARY
#undef BINARY
#undef NEXT
}

using BlockFn = const double* (*)(const Tree&, const double* const*, const double**, double*, double*);
// Blocks of 4, 8 ... 32 points: eval_block<kBlockStep * (i + 1)>.
constexpr size_t kBlockStep = 4, kBlockMax = 32;
template <size_t... I>
constexpr std::array<BlockFn, sizeof...(I)> block_fns(std::index_sequence<I...>) {
	return {&eval_block<kBlockStep * (I + 1)>...};
}
constexpr auto kBlockFns = block_fns(std::make_index_sequence<kBlockMax / kBlockStep>());

}  // namespace

void evaluate_points(const Tree& t, const double* const* columns, size_t ncolumns, size_t n, double* out) {
	if (t.nodes.empty()) {
		std::fill(out, out + n, 0.0);
		return;
	}
	if (t.side_effects) {
		std::vector<double> row(ncolumns), actuators(65536);
		for (size_t j = 0; j < n; j++) {
			for (size_t i = 0; i < ncolumns; i++) row[i] = columns[i][j];
			out[j] = evaluate(t, row.data(), actuators.data());
		}
		return;
	}
	// Blocks of kBlockMax points read the columns where they are; the last,
	// shorter block reads a copy padded to a multiple of kBlockStep (the
	// padding's values are computed and dropped).  Kept from call to call
	// and never cleared: every slot is written before it is read.
	static thread_local std::vector<const double*> stack_buffer, block_columns;
	static thread_local std::vector<double> scratch_buffer, loc_buffer, tail_buffer;
	if (stack_buffer.size() < t.size() + 1) stack_buffer.resize(t.size() + 1);
	if (scratch_buffer.size() < (t.size() + 1) * kBlockMax) scratch_buffer.resize((t.size() + 1) * kBlockMax);
	if (loc_buffer.size() < size_t(t.locals) * kBlockMax) loc_buffer.resize(size_t(t.locals) * kBlockMax);
	if (block_columns.size() < ncolumns) block_columns.resize(ncolumns);
	const double** const cols = block_columns.data();
	for (size_t base = 0; base < n; base += kBlockMax) {
		size_t m = std::min(kBlockMax, n - base);
		size_t lanes = (m + kBlockStep - 1) / kBlockStep * kBlockStep;
		if (lanes == m) {
			for (size_t i = 0; i < ncolumns; i++) cols[i] = columns[i] + base;
		} else {
			if (tail_buffer.size() < ncolumns * lanes) tail_buffer.resize(ncolumns * lanes);
			for (size_t i = 0; i < ncolumns; i++) {
				double* c = tail_buffer.data() + i * lanes;
				std::copy(columns[i] + base, columns[i] + base + m, c);
				std::fill(c + m, c + lanes, 0.0);
				cols[i] = c;
			}
		}
		const double* v = kBlockFns[lanes / kBlockStep - 1](t, cols, stack_buffer.data(), scratch_buffer.data(),
		                                                    loc_buffer.data());
		std::copy(v, v + m, out + base);
	}
}

}  // namespace gp

namespace gp {

namespace {

// Sensors, side effects, and the locals of defined nodes' arguments
// (written in one place, read in another) are not constants.
// One bit an op, so the test is a shift, not seven comparisons (it is made
// for every node of every tree compiled, in fold_constants).
constexpr uint32_t bit(Op op) { return uint32_t(1) << unsigned(op); }
constexpr uint32_t kVariableOps =
    bit(Op::Input) | bit(Op::Set) | bit(Op::Osc) | bit(Op::Store) | bit(Op::Local) | bit(Op::Call) | bit(Op::Arg);
static_assert(kOpCount <= 32, "an op's bit fits");

// The value of the input-free subtree at i, evaluated as a tree of its own
// (a copy into a tree kept from call to call, so no allocation once it is
// big enough).  Its sizes are relative and stay right; it has no Set or
// Store node (both are variables), so no side effect and no local.
double subtree_value(const Tree& t, size_t i) {
	static thread_local Tree sub;
	sub.nodes.assign(t.nodes.begin() + long(i), t.nodes.begin() + long(i + t.nodes[i].size));
	sub.side_effects = false, sub.locals = 0;
	return evaluate(sub, nullptr, nullptr);
}

// Appends the folded form of the tree to out in one pass over its prefix
// order: most nodes are copied as they are, and the folds only skip ahead
// (a constant subtree, an Iflz's condition and its branch not taken) or add
// nodes (an oscillator spelled out).  The places where the pass must skip
// or add once it gets there (the end of an Iflz's taken then-branch, the
// end of an oscillator) are kept on a stack; they nest, so its top is
// always the nearest.
// Returns whether anything was folded: when nothing was, out is the tree's
// nodes as they were, sizes and all.  ops: a bit for each op of the tree.
bool fold_into(const Tree& t, std::vector<Node>& out, uint32_t& ops) {
	struct Later {
		uint32_t at;      // where the pass is when it is done
		uint32_t to;      // skip: where the pass goes on
		uint16_t input;   // or else: an Input node of this slot added
		bool skip;
	};
	// variable[k]: variables among the first k nodes, so whether a subtree
	// is input-free is one subtraction.  The work buffers are kept from tree
	// to tree (a controller is compiled for every individual scored).
	static thread_local std::vector<uint32_t> variable;
	static thread_local std::vector<Later> later;
	const Node* const nodes = t.nodes.data();
	const size_t n = t.size();
	variable.resize(n + 1);
	uint32_t* const var = variable.data();
	var[0] = 0;
	uint32_t seen = 0;  // a bit for each op in the tree
	for (size_t k = 0; k < n; k++) {
		seen |= bit(nodes[k].op);
		var[k + 1] = var[k] + ((kVariableOps >> unsigned(nodes[k].op)) & 1);
	}
	ops = seen;
	auto constant = [&](size_t i) { return var[i + nodes[i].size] == var[i]; };
	later.clear();
	const size_t end = nodes[0].size;
	size_t i = 0;
	bool folded = false;
	for (;;) {
		while (!later.empty() && later.back().at == i) {
			const Later l = later.back();
			later.pop_back();
			if (l.skip) i = l.to;
			else out.push_back(Node{Op::Input, 0, l.input, 1, 0});
		}
		if (i >= end) break;
		const Node& n = nodes[i];
		if (n.op != Op::Const && constant(i)) {
			folded = true;
			out.push_back(Node{Op::Const, 0, 0, 1, subtree_value(t, i)});
			i += n.size;
			continue;
		}
		if (n.op == Op::Iflz) {
			size_t c = i + 1, a = c + nodes[c].size, b = a + nodes[a].size;
			if (constant(c)) {
				folded = true;
				if (subtree_value(t, c) < 0) {
					later.push_back(Later{uint32_t(b), uint32_t(b + nodes[b].size), 0, true});
					i = a;
				} else {
					i = b;
				}
				continue;
			}
		}
		if (n.op == Op::Osc) {
			// Spelled out in plain nodes, so compiled programs need no
			// oscillator: (sin (* 2pi (+ (+ (/ clock PERIOD) PHASE) offset))).
			folded = true;
			out.push_back(Node{Op::Sin, 1, 0, 1, 0});
			out.push_back(Node{Op::Mul, 2, 0, 1, 0});
			out.push_back(Node{Op::Const, 0, 0, 1, kTwoPi});
			out.push_back(Node{Op::Add, 2, 0, 1, 0});
			out.push_back(Node{Op::Add, 2, 0, 1, 0});
			out.push_back(Node{Op::Div, 2, 0, 1, 0});
			out.push_back(Node{Op::Input, 0, n.index, 1, 0});
			later.push_back(Later{uint32_t(i + n.size), 0, uint16_t(n.index + 1), false});
			i++;  // PERIOD and PHASE follow as they are
			continue;
		}
		out.push_back(n);
		i++;
	}
	return folded;
}

}  // namespace

Tree fold_constants(const Tree& t) {
	Tree out;
	fold_constants(t, out);
	return out;
}

void fold_constants(const Tree& t, Tree& out) {
	out.nodes.clear();
	out.side_effects = true, out.locals = 0;  // as a new Tree's
	if (t.nodes.empty()) return;
	out.nodes.reserve(t.size());
	// A tree with nothing to fold comes back as it was: its sizes stand, and
	// only what fix_sizes would say besides them is worked out.
	uint32_t ops = 0;
	if (fold_into(t, out.nodes, ops) || out.size() != t.size()) {
		fix_sizes(out);
		return;
	}
	out.side_effects = ops & bit(Op::Set);
	if (ops & bit(Op::Store))
		for (const Node& n : out.nodes)
			if (n.op == Op::Store && n.index >= out.locals) out.locals = uint16_t(n.index + 1);
}

}  // namespace gp
