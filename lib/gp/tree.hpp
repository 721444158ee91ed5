// GP trees: a contiguous prefix-order array of plain nodes, and the node set
// (the node factory) that names them.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "gp/rng.hpp"
#include "gp/sexpr.hpp"

namespace gp {

enum class Op : uint8_t {
	Const, Input, Add, Sub, Mul, Div, Iflz, Sin, Cos, Max, Min, Fmod, Set, Osc,
	// A node kind defined as data or by a plug-in (gp-nodes(7)): `index`
	// names the definition in its NodeSet.  Stored and bred as one node;
	// NodeSet::expand() replaces it before evaluation.
	Call,
	// Only inside a definition's body: its argument number `index`.
	Arg,
	// Only in expanded trees.  (let BODY (store VALUE)) evaluates VALUE,
	// keeps it in local slot `index` of the store, then evaluates BODY,
	// which reads it back with Local nodes: an argument used more than once
	// is computed once.  Native calls a plug-in's function (its pointer in
	// `value`) on its children: `index` arguments, then the sensors it reads.
	Let, Store, Local, Native,
};
constexpr int kOpCount = int(Op::Native) + 1;

// One node.  `size` is the number of nodes in the subtree rooted here, so a
// subtree is the range [i, i + size) and skipping it is one addition.
struct Node {
	Op op;
	uint8_t arity;
	uint16_t index;  // Input: sensor slot; Set: actuator slot; Osc: its clock's slot
	uint32_t size;
	double value;  // Const
};

struct Tree {
	std::vector<Node> nodes;
	// False when no node has a side effect (no Set node), so evaluation
	// order cannot matter; fix_sizes() works it out.
	bool side_effects = true;
	uint16_t locals = 0;  // local slots its Store nodes use (expanded trees)
	size_t size() const { return nodes.size(); }
	bool operator==(const Tree& o) const;
};

// Recomputes every node's subtree size from the arities, side_effects and locals.
void fix_sizes(Tree& t);

// A kind of node the factory can make.  Functions are the arithmetic set;
// terminals and Set nodes belong to the problem.  `symbol` is how it is
// written: "+", "iflz", "x", "joint"; `param` the argument of a problem node
// ("knee.l" in "(joint knee.l)"), written after the symbol.
struct NodeKind {
	std::string config_name;  // "Add", "Sin", "Joint": the config key that switches it
	std::string symbol;
	std::string param;
	Op op;
	int arity;
	int index;  // sensor or actuator slot
	bool enabled = true;
};

// The function a plug-in node computes: its arguments, then the values of
// the sensors it declared (share/include/gp/node-plugin.h).
using NativeFn = double (*)(const double* args, const double* sensors);

// A node kind of the user's (gp-nodes(7)): a body in the node set over its
// arguments, or a plug-in's function.
struct Definition {
	std::string name;
	int arity = 0;
	Tree body;                // data: node set kinds, Arg nodes and earlier definitions
	NativeFn fn = nullptr;    // plug-in
	std::vector<int> sensors; // plug-in: sensor slots passed after the arguments
	std::string origin;       // where it was defined, for messages
	// An automatically defined function (gp-nodes(7)): the body is each
	// individual's own, its ADF number `evolved`; `body` stays empty.
	int evolved = -1;
};

// The node factory: every kind a problem can use, and which are switched on.
class NodeSet {
public:
	// Adds the standard arithmetic set: Add Sub Mul Div Iflz Sin Cos Max Min Fmod Const.
	void add_standard();
	// A sensor terminal reading inputs[index]; written "symbol" alone when
	// param is empty, else "(symbol param)".
	void add_input(const std::string& config_name, const std::string& symbol, const std::string& param, int index);
	// A side-effecting one-input node adding its input to actuators[index].
	void add_set(const std::string& config_name, const std::string& symbol, const std::string& param, int index);
	// A defined node kind, switched by its own name; its index is the
	// definition's.  The caller has checked the name is free.
	void add_definition(Definition d);
	const std::vector<Definition>& definitions() const { return defs_; }
	// The same tree with every defined node replaced by its body (or its
	// plug-in call), arguments used more than once computed once: what
	// evaluation and compilation run.  A tree with no defined node comes back as it is.
	Tree expand(const Tree& t) const;
	// The same, with the bodies of the automatically defined functions
	// taken from `adfs` (adfs[k] for ADF k; a missing one gives NaN).
	Tree expand(const Tree& t, const std::vector<const Tree*>& adfs) const;
	bool has_definitions() const { return !defs_.empty(); }
	// Whether expand would change t: some node of it is a defined one.
	bool needs_expanding(const Tree& t) const;
	// Automatically defined functions (gp-nodes(7)): `count` kinds adf0 ...
	// of `arity` inputs each, whose bodies every individual evolves, of at
	// most `limit` nodes, over a copy of the set as it is now (Set nodes
	// off) with the arguments a0 ... as terminals.  Called once, last.
	void add_adfs(int count, int arity, int limit);
	int adf_count() const { return adf_count_; }
	int adf_limit() const { return adf_limit_; }
	// The node set of an ADF's body (only when adf_count() > 0).
	const NodeSet& adf_scope() const { return *adf_scope_; }
	static std::string adf_name(int k) { return "adf" + std::to_string(k); }
	// The kind written "symbol" or "(symbol param ...)", or nullptr.
	const NodeKind* find(std::string_view symbol, std::string_view param = {}) const {
		return lookup(symbol, param, !param.empty());
	}
	// True when some kind of this symbol takes a parameter ("joint").
	bool takes_param(std::string_view symbol) const;
	// A scope for a definition's body: its arguments as Arg terminals, found
	// before any other kind of the same symbol.
	void add_argument(const std::string& name, int index);
	// An oscillator (osc PERIOD PHASE): sin(2 pi (clock / PERIOD + PHASE +
	// offset)), where clock is inputs[index] (seconds) and offset
	// inputs[index + 1] (a fraction of the period); protected like Div
	// (clock / PERIOD is 1 when |PERIOD| < 1e-6).  Off until switched on.
	void add_oscillator(const std::string& config_name, const std::string& symbol, int index);
	// Switches every kind with this config name on or off; false when no kind has it.
	bool enable(const std::string& config_name, bool on);
	bool has_config_name(const std::string& config_name) const;
	std::vector<std::string> config_names() const;

	double const_mean = 0, const_dev = 1;

	const std::vector<NodeKind>& kinds() const { return kinds_; }
	// Enabled kinds, split for the generators.
	std::vector<const NodeKind*> functions() const;
	std::vector<const NodeKind*> terminals() const;
	int min_function_arity() const;

	// Reads a tree whose first token is `first`; throws InputError at the
	// offending token.
	Tree parse(Reader& r, const Token& first) const;
	// Reads a tree from an already parsed expression.
	Tree parse(const Sexp& s, const std::string& source) const;
	// Reads a tree written as write() writes it (one space between items,
	// nothing else), straight from the characters at p: the tree parse()
	// would read, and p moved past it; false, with t and p left unspecified,
	// for anything else (another layout, an error), which parse() then reads.
	// With as_written, *as_written is made false when a number of the tree
	// is not written as write() writes it ("1.50", "1e0").
	bool parse_written(const char*& p, const char* end, Tree& t, bool* as_written = nullptr) const;
	// The same check without the tree, for readers that keep a tree's text
	// and never use the tree: true, with p moved past the tree and `nodes`
	// its node count, exactly when parse_written reads it with every number
	// as written; false (p unspecified) for anything else, which
	// parse_written then reads or refuses.
	bool check_written(const char*& p, const char* end, size_t& nodes) const;
	Sexp to_sexp(const Tree& t) const;
	void write(std::string& out, const Tree& t) const;
	// The same at p, which has room for written_room(t) characters (no
	// more than that are written); returns the end.  For writers that put
	// a whole record in one buffer (write_individual).
	char* put(char* p, const Tree& t) const;
	size_t written_room(const Tree& t) const {
		return t.nodes.size() * (std::max(longest_written_, kMaxNumberText) + 2);
	}

	// A fresh node of this kind (constants draw their value).
	Node make(const NodeKind& k, Rng& rng) const;
	const NodeKind* kind_of(const Node& n) const;
	// The place of kind_of(n) in kinds(), or -1.
	int kind_index(const Node& n) const;

private:
	// The kinds written with one symbol, indexes into kinds_ in the order
	// lookups try them, and whether any of them takes a parameter.
	struct Symbol {
		std::string name;
		std::vector<size_t> kinds;
		bool takes_param = false;
		int plain = -1;  // the first of kinds without a parameter, or -1
	};
	// Most symbols are one character ("+", "x"): found in a table.
	const Symbol* symbol(std::string_view name) const {
		if (name.size() == 1 && symbols_.size() < 255) {
			uint8_t i = one_char_[static_cast<unsigned char>(name[0])];
			return i ? &symbols_[i - 1] : nullptr;
		}
		return find_symbol(name);
	}
	const Symbol* find_symbol(std::string_view name) const;
	const NodeKind* lookup(const Symbol* s, std::string_view param, bool has_param) const {
		if (!s) return nullptr;
		if (!has_param) return s->plain < 0 ? nullptr : &kinds_[size_t(s->plain)];
		return lookup_param(s, param);
	}
	const NodeKind* lookup_param(const Symbol* s, std::string_view param) const;
	const NodeKind* lookup(std::string_view symbol, std::string_view param, bool has_param) const {
		return lookup(this->symbol(symbol), param, has_param);
	}
	void add(NodeKind k);
	std::vector<NodeKind> kinds_;
	// Indexes into kinds_, so reading and writing large streams does not
	// scan the kinds for every node.  Symbols are few (tens): a flat list
	// compared by length first finds one without hashing or allocating.
	std::vector<Symbol> symbols_;
	// symbols_[one_char_[c] - 1] is the symbol spelt with the one character
	// c, 0 when there is none: most nodes ("+", "x") are found in one read.
	std::array<uint8_t, 256> one_char_{};
	// For parse_written: the node a one-character symbol with no
	// parameterised kind reads as (its plain kind), arity 255 when there is
	// none, so "+" and "x" are read from one table entry.
	std::array<Node, 256> one_char_node_{};
	// The entries of one_char_node_ its inner loop reads without a further
	// test: the arity of a function with no side effect ("(+ "), 0 for any
	// other character; and a terminal that is no digit ("x").
	std::array<uint8_t, 256> open_arity_{};
	std::array<bool, 256> plain_leaf_{};
	// How each kind is written (written_[k]): "x", "(+ ", "(joint knee.l)";
	// a function with the space before its first input.
	std::vector<std::string> written_;
	size_t longest_written_ = 0;
	// The same in blocks of one size by kind_at_'s slots (below), each
	// written_[kind_at_[slot]] that fits: copied whole (one fixed-size
	// move), the pointer then moved by its length; size 0 for a slot of no
	// kind or a longer text, which put() copies from written_.
	struct Written {
		char text[16];
		size_t size;
	};
	std::vector<Written> short_written_;
	// The kind of a node in two reads, without a branch on its op (put()):
	// kind_at_[base + (index & mask)] when that is below base + size, else
	// none; each op's slots (sensors, actuators, definitions, arguments)
	// by index, every other op's one entry of by_op_ (mask 0).  Made with
	// the other tables, not for every tree written.
	struct KindSlots {
		uint32_t base, size;
		uint16_t mask;
	};
	std::array<KindSlots, kOpCount> kind_slots_{};
	std::vector<int> kind_at_;
	void index_symbols();
	// parse_written (kBuild) and check_written: one scanner, so both accept
	// the same trees.
	template <bool kBuild>
	bool scan_written(const char*& p, const char* end, Tree* t, bool* as_written, size_t* nodes) const;
	// The nodes scan_written reads from no table, out of its loop: see tree.cc.
	struct WrittenNode {
		Node node;
		const char* end;  // nullptr: not a node as written
	};
	WrittenNode other_written(const char* p, const char* end, bool build, bool* as_written) const;
	std::vector<int> by_op_ = std::vector<int>(kOpCount, -1); // functions and Const
	std::vector<int> by_call_;                                // by definition
	std::vector<Definition> defs_;
	std::vector<int> by_input_, by_set_;                      // by sensor / actuator slot
	std::vector<int> by_arg_;                                 // by argument number
	int adf_count_ = 0, adf_limit_ = 0;
	std::shared_ptr<const NodeSet> adf_scope_;
};

// Evaluates a tree (an expanded one, when it has defined nodes: see
// NodeSet::expand; a Call left in gives NaN).  Iflz evaluates only the branch it returns; Set nodes
// add their input to actuators[index].  Protected Div returns 1 when the
// denominator is within 1e-6 of zero; protected Fmod returns its first input.
//
// A tree without side effects is evaluated by one loop over the array from
// its end (children before parents, on a value stack); Iflz then computes
// both branches and keeps one, which no pure tree can tell apart.
double evaluate(const Tree& t, const double* inputs, double* actuators);

// The same tree with every input-free subtree replaced by its value, and
// every Iflz whose condition is such a subtree replaced by the branch it
// takes.  Evaluating the result gives exactly the values (and side effects)
// of evaluating the original, with fewer nodes: compile once per
// individual, evaluate every step.
Tree fold_constants(const Tree& t);
// The same into out, whose storage is reused (no allocation once it is big
// enough: a controller is folded for every individual scored).
void fold_constants(const Tree& t, Tree& out);

// Evaluates a tree at n points at once: columns[i] (i < ncolumns) holds
// input i at every point; out receives n values.  Trees with side effects
// are evaluated point by point.
void evaluate_points(const Tree& t, const double* const* columns, size_t ncolumns, size_t n, double* out);

}  // namespace gp
