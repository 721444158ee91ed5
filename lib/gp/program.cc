#include "gp/program.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "gp/jit.hpp"
#include "gp/program_codes.hpp"
#include "gp/share.hpp"

namespace gp {

namespace {

using namespace codes;

// A binary function's base code, code_count for any other op: a table, one
// load where the switch took a chain of tests (both emitters ask it every
// node that reaches it).
constexpr std::array<uint8_t, kOpCount> kBinaryBase = [] {
	std::array<uint8_t, kOpCount> t{};
	for (uint8_t& c : t) c = code_count;
	t[size_t(Op::Add)] = op_add, t[size_t(Op::Sub)] = op_sub, t[size_t(Op::Mul)] = op_mul;
	t[size_t(Op::Div)] = op_div, t[size_t(Op::Max)] = op_max, t[size_t(Op::Min)] = op_min;
	t[size_t(Op::Fmod)] = op_fmod;
	return t;
}();
Code binary_base(Op op) { return Code(kBinaryBase[size_t(op)]); }

bool is_leaf(const Node& n) { return n.op == Op::Const || n.op == Op::Input || n.op == Op::Local; }

// The offset of a fused form from its function's base code.
uint8_t fused(const Node& leaf, bool first) {
	int form = leaf.op == Op::Const ? 1 : leaf.op == Op::Input ? 2 : 5;
	if (!first) form += form == 5 ? 1 : 2;
	return uint8_t(form);
}

Instruction leaf_instruction(uint8_t code, const Node& n) { return Instruction{code, n.index, 0, n.value}; }

// A function of two leaves as one instruction (its base code + 7, 8 or 9);
// false for the pairs with no such form (a local, or two constants, which
// fold_constants has folded anyway).
bool two_leaves(uint8_t base, const Node& a, const Node& b, Instruction& out) {
	if (a.op == Op::Input && b.op == Op::Input) out = Instruction{uint8_t(base + 7), a.index, b.index, 0};
	else if (a.op == Op::Input && b.op == Op::Const) out = Instruction{uint8_t(base + 8), a.index, 0, b.value};
	else if (a.op == Op::Const && b.op == Op::Input) out = Instruction{uint8_t(base + 9), b.index, 0, a.value};
	else return false;
	return true;
}

// Emits the tree in evaluation order (last input first, as the stack
// evaluator of tree.cc does); returns the stack slots it needs.  An explicit
// stack of frames stands in for recursion, so no depth of tree can overflow
// the call stack.  Each visit of a frame is one switch on its node's op and
// the stage it is at.  The instructions go to out, which has room for
// emit_room(t) of them; *count is how many were written, *native whether
// one of them is a plug-in's call.
size_t emit_room(const Tree& t) { return 2 * t.size() + 1; }  // two at most a node (an Iflz, a bare Store)
size_t emit(const Tree& t, Instruction* const out, size_t* count, bool* native) {
	// Depths and places fit 32 bits as node counts do (Node::size): a frame
	// of 24 bytes, written at every node with inputs that are not all leaves.
	struct Frame {
		uint32_t i;
		uint32_t stage;
		uint32_t d[3];  // depths of the inputs emitted so far
		uint32_t mark;  // Iflz: the branch, then the jump instruction; Native: the deepest so far
	};
	// The frames are kept from tree to tree (a controller is compiled for
	// every individual scored); a tree of n nodes is at most n deep.
	static thread_local std::vector<Frame> frames;
	if (frames.size() < t.size() + 1) frames.resize(std::max(t.size() + 1, 2 * frames.size()));
	Frame* const stack = frames.data();
	const Node* const nodes = t.nodes.data();
	// Written through a pointer, not pushed back: emitting is part of
	// every individual's cost.
	Instruction* w = out;
	*native = false;
	size_t top = 0;
	stack[0] = Frame{0, 0, {0, 0, 0}, 0};
	size_t ret = 0;  // the depth of the frame just finished
	// A child that is a leaf, or a function of two leaves (one instruction,
	// as its own frame's first visit would find), is emitted at once, with
	// no frame of its own: the next visit of this frame sees its depth, 1,
	// as any other child's.
	auto call = [&](size_t child) __attribute__((always_inline)) {
		const Node& c = nodes[child];
		if (c.op == Op::Const) {
			*w++ = Instruction{push_const, 0, 0, c.value}, ret = 1;
		} else if (c.op == Op::Input) {
			*w++ = Instruction{push_input, c.index}, ret = 1;
		} else if (c.op == Op::Local) {
			*w++ = Instruction{push_local, c.index}, ret = 1;
		} else {
			stack[++top] = Frame{uint32_t(child), 0, {0, 0, 0}, 0};
		}
	};
#define CALL(child) call(child)
#define FINISH(depth)                       \
	do {                                    \
		ret = (depth);                      \
		if (top-- == 0) {                   \
			*count = size_t(w - out);       \
			return ret;                     \
		}                                   \
	} while (0)
	for (;;) {
		Frame& f = stack[top];
		const size_t i = f.i;
		const uint32_t stage = f.stage++;
		const Node& n = nodes[i];
		if (stage > 0 && stage <= 3) f.d[stage - 1] = uint32_t(ret);
		switch (n.op) {
		case Op::Const: *w++ = Instruction{push_const, 0, 0, n.value}; FINISH(1); continue;
		case Op::Input: *w++ = Instruction{push_input, n.index}; FINISH(1); continue;
		case Op::Local: *w++ = Instruction{push_local, n.index}; FINISH(1); continue;
		case Op::Call:
		case Op::Arg:  // not expanded: no value
			*w++ = Instruction{push_const, 0, 0, NAN};
			FINISH(1);
			continue;
		case Op::Let: {
			// (let BODY (store VALUE)): the value into its slot, then the body.
			const size_t store = i + 1 + nodes[i + 1].size;
			if (stage == 0) {
				CALL(store + 1);
			} else if (stage == 1) {
				*w++ = Instruction{op_store, nodes[store].index};
				CALL(i + 1);
			} else {
				FINISH(std::max(f.d[0], f.d[1]));
			}
			continue;
		}
		case Op::Store:  // not under a let: keep the value too
			if (stage == 0) {
				CALL(i + 1);
			} else {
				*w++ = Instruction{op_store, n.index};
				*w++ = Instruction{push_local, n.index};
				FINISH(f.d[0]);
			}
			continue;
		case Op::Native: {
			// Inputs last to first, so the first is on top; mark keeps the
			// deepest stack so far.
			const uint32_t k = n.arity;
			if (stage > 0) f.mark = std::max(f.mark, uint32_t(ret + size_t(stage - 1)));
			if (stage < k) {
				size_t child = i + 1;
				for (uint32_t j = 0; j < k - 1 - stage; j++) child += nodes[child].size;
				CALL(child);
			} else {
				*w++ = Instruction{op_native, n.index, n.arity, n.value};
				*native = true;
				FINISH(std::max<uint32_t>(f.mark, 1));
			}
			continue;
		}
		case Op::Sin:
			if (stage == 0) {
				// (sin (* K (+ X INPUT))), X no leaf: X, then one instruction.
				const Node& mul = nodes[i + 1];
				if (mul.op == Op::Mul && nodes[i + 2].op == Op::Const) {
					const size_t add = i + 3;
					const size_t x = add + 1, in = x + nodes[x].size;
					if (nodes[add].op == Op::Add && !is_leaf(nodes[x]) && nodes[in].op == Op::Input) {
						f.stage = 2;  // the next visit finishes the wave
						CALL(x);
						continue;
					}
				}
			} else if (stage == 2) {
				*w++ = Instruction{op_wave, nodes[i + 4 + nodes[i + 4].size].index, 0, nodes[i + 2].value};
				FINISH(ret);
				continue;
			}
			[[fallthrough]];
		case Op::Cos:
			if (stage == 0) {
				CALL(i + 1);
			} else {
				*w++ = Instruction{uint8_t(n.op == Op::Sin ? op_sin : op_cos), 0};
				FINISH(f.d[0]);
			}
			continue;
		case Op::Iflz: {
			// condition; branch to else; then; jump to end; else: else; end:
			const size_t first = i + 1, second = first + nodes[first].size;
			switch (stage) {
			case 0:
				if (nodes[first].op == Op::Input) {  // no push of the condition
					f.mark = uint32_t(w - out);
					*w++ = Instruction{op_branch_i, nodes[first].index};
					f.d[0] = 0, f.stage = 2;
					CALL(second);
				} else {
					CALL(first);
				}
				break;
			case 1:
				f.mark = uint32_t(w - out);
				*w++ = Instruction{op_branch, 0};
				CALL(second);
				break;
			case 2: {
				const size_t branch = f.mark;
				f.mark = uint32_t(w - out);
				*w++ = Instruction{op_jump, 0};
				out[branch].target = uint32_t(size_t(w - out));
				CALL(second + nodes[second].size);
				break;
			}
			default:
				out[f.mark].target = uint32_t(size_t(w - out));
				FINISH(std::max({f.d[0], f.d[1], f.d[2]}));
			}
			continue;
		}
		default: break;
		}
		// A binary function: which of its forms is decided at the first
		// visit; stage 4 is a fused leaf's second visit.
		const size_t first = i + 1, second = first + nodes[first].size;
		const uint8_t base = binary_base(n.op);
		const Node &a = nodes[first], &b = nodes[second];
		if (stage == 0) {
			Instruction both;
			if (two_leaves(base, a, b, both)) {
				*w++ = both;
				FINISH(1);
			} else if (is_leaf(a)) {  // a leaf input folded into the instruction; the other emitted
				f.stage = 4;
				CALL(second);
			} else if (is_leaf(b)) {
				f.stage = 4;
				CALL(first);
			} else {
				CALL(second);
			}
		} else if (stage == 4) {
			const bool a_leaf = is_leaf(a);
			const Node& leaf = a_leaf ? a : b;
			*w++ = leaf_instruction(uint8_t(base + fused(leaf, a_leaf)), leaf);
			FINISH(ret);
		} else if (stage == 1) {
			CALL(first);
		} else {
			*w++ = Instruction{base, 0};
			FINISH(std::max(f.d[0], f.d[1] + 1));
		}
	}
#undef CALL
#undef FINISH
}

// The same instructions and depth as emit, by recursion: a call a node
// and each node's work in one place, instead of a frame pushed and visited
// once a child (on random biped-feet trees, 40% fewer instructions).
// It goes kMaxLevels deep at most, so no tree can overflow the call stack:
// below that it stops, and the tree is emitted again by emit.
class Recursive {
public:
	static constexpr unsigned kMaxLevels = 200;
	Recursive(const Tree& t, Instruction* out) : nodes_(t.nodes.data()), out_(out), w_(out) {}
	// False if the tree is too deep (out then holds nothing of use).
	bool emit(size_t* depth, size_t* count, bool* native) {
		*depth = node(0, 0);
		*count = size_t(w_ - out_);
		*native = native_;
		return !deep_;
	}

private:
	const Node* const nodes_;
	Instruction* const out_;
	Instruction* w_;
	bool deep_ = false, native_ = false;

	uint32_t here() const { return uint32_t(w_ - out_); }
	// A leaf's one instruction, as emit's call writes it.
	// Its level (how many calls deep), an argument: kept in a member it was
	// read and written again around every instruction stored.
	uint32_t node(size_t i, unsigned level) {
		const Node& n = nodes_[i];
		switch (n.op) {
		case Op::Const: *w_++ = Instruction{push_const, 0, 0, n.value}; return 1;
		case Op::Input: *w_++ = Instruction{push_input, n.index}; return 1;
		case Op::Local: *w_++ = Instruction{push_local, n.index}; return 1;
		case Op::Call:
		case Op::Arg: *w_++ = Instruction{push_const, 0, 0, NAN}; return 1;
		default: break;
		}
		if (level >= kMaxLevels) {
			deep_ = true;
			return 1;
		}
		return inner(i, n, level + 1);
	}
	// A plug-in's call: its inputs last to first, so the first is on top.
	// Out of line, so that its table of children is no part of every
	// level's frame.
	__attribute__((noinline)) uint32_t native(size_t i, const Node& n, unsigned level) {
		const uint32_t k = n.arity;
		size_t child[256];
		size_t c = i + 1;
		for (uint32_t j = 0; j < k; j++) child[j] = c, c += nodes_[c].size;
		uint32_t deepest = 0;
		for (uint32_t s = 0; s < k; s++) deepest = std::max(deepest, node(child[k - 1 - s], level) + s);
		*w_++ = Instruction{op_native, n.index, n.arity, n.value};
		native_ = true;
		return std::max<uint32_t>(deepest, 1);
	}
	uint32_t inner(size_t i, const Node& n, unsigned level) {
		switch (n.op) {
		case Op::Let: {
			const size_t store = i + 1 + nodes_[i + 1].size;
			const uint32_t value = node(store + 1, level);
			*w_++ = Instruction{op_store, nodes_[store].index};
			return std::max(value, node(i + 1, level));
		}
		case Op::Store: {
			const uint32_t d = node(i + 1, level);
			*w_++ = Instruction{op_store, n.index};
			*w_++ = Instruction{push_local, n.index};
			return d;
		}
		case Op::Native: return native(i, n, level);
		case Op::Sin: {
			// (sin (* K (+ X INPUT))), X no leaf: X, then one instruction.
			const Node& mul = nodes_[i + 1];
			if (mul.op == Op::Mul && nodes_[i + 2].op == Op::Const) {
				const size_t add = i + 3;
				const size_t x = add + 1, in = x + nodes_[x].size;
				if (nodes_[add].op == Op::Add && !is_leaf(nodes_[x]) && nodes_[in].op == Op::Input) {
					const uint32_t d = node(x, level);
					*w_++ = Instruction{op_wave, nodes_[in].index, 0, nodes_[i + 2].value};
					return d;
				}
			}
		}
			[[fallthrough]];
		case Op::Cos: {
			const uint32_t d = node(i + 1, level);
			*w_++ = Instruction{uint8_t(n.op == Op::Sin ? op_sin : op_cos), 0};
			return d;
		}
		case Op::Iflz: {
			// condition; branch to else; then; jump to end; else: else; end:
			const size_t first = i + 1, second = first + nodes_[first].size, third = second + nodes_[second].size;
			uint32_t cond = 0, branch;
			if (nodes_[first].op == Op::Input) {  // no push of the condition
				branch = here();
				*w_++ = Instruction{op_branch_i, nodes_[first].index};
			} else {
				cond = node(first, level);
				branch = here();
				*w_++ = Instruction{op_branch, 0};
			}
			const uint32_t then = node(second, level);
			const uint32_t jump = here();
			*w_++ = Instruction{op_jump, 0};
			out_[branch].target = here();
			const uint32_t other = node(third, level);
			out_[jump].target = here();
			return std::max({cond, then, other});
		}
		default: break;
		}
		// A binary function.
		const size_t first = i + 1, second = first + nodes_[first].size;
		const uint8_t base = binary_base(n.op);
		const Node &a = nodes_[first], &b = nodes_[second];
		Instruction both;
		if (two_leaves(base, a, b, both)) {
			*w_++ = both;
			return 1;
		}
		if (is_leaf(a)) {
			const uint32_t d = node(second, level);
			*w_++ = leaf_instruction(uint8_t(base + fused(a, true)), a);
			return d;
		}
		if (is_leaf(b)) {
			const uint32_t d = node(first, level);
			*w_++ = leaf_instruction(uint8_t(base + fused(b, false)), b);
			return d;
		}
		const uint32_t db = node(second, level);
		const uint32_t da = node(first, level);
		*w_++ = Instruction{base, 0};
		return std::max(db, da + 1);
	}
};

// fold_constants (tree.cc) for compile, out the folded tree exactly as
// fold_constants makes it, in less work: one pass from the last node to the
// first counts the variables of every subtree (a subtree with none is
// constant) and the places where something folds (a constant subtree that
// is no constant node yet, an Iflz on a constant), so that a subtree with
// none is copied whole, its sizes as they are, and only the nodes above
// the folds are visited and given new sizes: no push of every node and no
// fix_sizes.  About half of random trees fold nothing and are one copy.
// False, out unusable, where fold_constants is left to do it: a tree with
// oscillators (spelled out in nodes) or nodes after its root's subtree, and
// folds deeper than Folder::kMaxLevels (no tree overflows the call stack).
class Folder {
public:
	static constexpr unsigned kMaxLevels = 200;
	Folder(const Tree& t, Tree& out) : t_(t), nodes_(t.nodes.data()), out_(out.nodes) {}

	bool fold(Tree& out) {
		constexpr auto bit = [](Op op) { return uint32_t(1) << unsigned(op); };
		// As tree.cc's: sensors, side effects and defined nodes' locals are not constants.
		constexpr uint32_t kVariable =
		    bit(Op::Input) | bit(Op::Set) | bit(Op::Osc) | bit(Op::Store) | bit(Op::Local) | bit(Op::Call) | bit(Op::Arg);
		static_assert(kOpCount <= 32, "an op's bit fits");
		const size_t n = t_.size();
		if (nodes_[0].size != n) return false;
		// var[k], folds[k]: variables and places that fold in nodes [k, n).
		static thread_local std::vector<uint32_t> counts;
		if (counts.size() < 2 * (n + 1)) counts.resize(std::max(2 * (n + 1), 2 * counts.size()));
		var_ = counts.data(), folds_ = var_ + n + 1;
		var_[n] = folds_[n] = 0;
		uint32_t seen = 0;
		Op next = Op::Input;  // node i + 1's op: an Iflz's condition
		for (size_t i = n; i-- > 0;) {
			const Node& nd = nodes_[i];
			seen |= bit(nd.op);
			const uint32_t v = var_[i + 1] + ((kVariable >> unsigned(nd.op)) & 1);
			var_[i] = v;
			// (not a Const and no variable in it) or an Iflz on a Const,
			// one test first (fewer instructions).
			const bool folds = v == var_[i + nd.size] ? nd.op != Op::Const : nd.op == Op::Iflz && next == Op::Const;
			folds_[i] = folds_[i + 1] + folds;
			next = nd.op;
		}
		if (seen & bit(Op::Osc)) return false;
		out_.clear();
		if (folds_[0] == 0) {
			out_.assign(t_.nodes.begin(), t_.nodes.end());
		} else {
			out_.reserve(n);
			node(0);
			if (deep_) return false;
		}
		// What fix_sizes says besides the sizes: whether a Set is left, and
		// the local slots its Stores use.
		out.side_effects = false, out.locals = 0;
		if (seen & (bit(Op::Set) | bit(Op::Store)))
			for (const Node& nd : out_) {
				out.side_effects |= nd.op == Op::Set;
				if (nd.op == Op::Store && nd.index >= out.locals) out.locals = uint16_t(nd.index + 1);
			}
		return true;
	}

private:
	const Tree& t_;
	const Node* const nodes_;
	std::vector<Node>& out_;
	uint32_t* var_ = nullptr;
	uint32_t* folds_ = nullptr;
	unsigned level_ = 0;
	bool deep_ = false;

	bool constant(size_t i) const { return var_[i] == var_[i + nodes_[i].size]; }
	// The value of the constant subtree at i, as fold_constants finds it:
	// evaluated as a tree of its own.
	double value(size_t i) const {
		static thread_local Tree sub;
		sub.nodes.assign(t_.nodes.begin() + long(i), t_.nodes.begin() + long(i + nodes_[i].size));
		sub.side_effects = false, sub.locals = 0;
		return evaluate(sub, nullptr, nullptr);
	}
	void node(size_t i) {
		const Node& nd = nodes_[i];
		if (folds_[i] == folds_[i + nd.size]) {  // nothing folds in it
			out_.insert(out_.end(), nodes_ + i, nodes_ + i + nd.size);
			return;
		}
		if (nd.op != Op::Const && constant(i)) {
			out_.push_back(Node{Op::Const, 0, 0, 1, value(i)});
			return;
		}
		if (++level_ > kMaxLevels) {
			deep_ = true;
			level_--;
			return;
		}
		if (nd.op == Op::Iflz && constant(i + 1)) {  // only the branch taken
			const size_t c = i + 1, a = c + nodes_[c].size, b = a + nodes_[a].size;
			node(value(c) < 0 ? a : b);
		} else {
			const size_t at = out_.size();
			out_.push_back(nd);
			size_t child = i + 1;
			for (int k = 0; k < nd.arity; k++) node(child), child += nodes_[child].size;
			out_[at].size = uint32_t(out_.size() - at);
		}
		level_--;
	}
};

}  // namespace

Program compile(const Tree& t, bool share) {
	Program p;
	compile(t, p, share);
	return p;
}

void compile(const Tree& t, Program& p, bool share) {
	if (t.nodes.empty() || !Folder(t, p.tree).fold(p.tree)) fold_constants(t, p.tree);
	p.pure = !p.tree.side_effects;
	if (share && p.pure) share_subtrees(p.tree);
	p.locals = p.tree.locals;
	p.depth = 0;
	p.lanes = false;
	p.native = nullptr, p.native2 = nullptr, p.paired = false;
	p.code.clear();
	if (p.pure && !p.tree.nodes.empty()) {
		// Emitted into a buffer kept from tree to tree, then copied at its
		// size: reserving room for a node each in the program itself would
		// leave a third of it unused in every program kept.
		static thread_local std::vector<Instruction> code;
		if (code.size() < emit_room(p.tree)) code.resize(std::max(emit_room(p.tree), 2 * code.size()));
		size_t count = 0;
		bool native = false;
#ifndef GP_PROGRAM_STEPWISE
		if (!Recursive(p.tree, code.data()).emit(&p.depth, &count, &native))
#endif
			p.depth = emit(p.tree, code.data(), &count, &native);
		p.code.assign(code.begin(), code.begin() + long(count));
		p.lanes = !native;  // pure, and no plug-in call
	}
}

Program compile(const Tree& t, const NodeSet& set) { return compile(set.expand(t)); }

namespace {

// The label of each code, in Code's order, for the two dispatch loops (one
// lane, program_lane.inc; two, run2), which name their handlers alike.
#define GP_PROGRAM_JUMP_TABLE(jump)                                                                               \
	static void* const jump[] = {                                                                                 \
	    &&l_push_const, &&l_push_input, &&l_push_local, &&l_sin,      &&l_cos, &&l_branch,                        \
	    &&l_jump,       &&l_store,      &&l_native,     &&l_branch_i, &&l_wave,                                   \
	    GP_BINARY(GP_PROGRAM_LABELS)};                                                                            \
	static_assert(sizeof jump / sizeof jump[0] == code_count, "a label per code")
#define GP_PROGRAM_LABELS(name, expr)                                                                             \
	&&l_##name, &&l_##name##_fk, &&l_##name##_fi, &&l_##name##_sk, &&l_##name##_si, &&l_##name##_fl, &&l_##name##_sl, \
	    &&l_##name##_ii, &&l_##name##_ik, &&l_##name##_ki,

// Runs the instructions from ip up to end (a whole program, or one branch of
// an Iflz) on the stack below *spp with top on top of it; returns the new
// top, *spp moved past what was pushed.
double exec(const Instruction* start, const Instruction* ip, const Instruction* end, double** spp, double top,
            const double* in, double* loc) {
	double* sp = *spp;  // the stack below the top, which lives in a register
#include "gp/program_lane.inc"
done:
	*spp = sp;
	return top;
}

}  // namespace

// native2 on two arrays of inputs, interleaved into pairs first.
static Pair run_pairs(const Program& p, const double* in0, const double* in1) {
	const size_t n = lane_inputs(p);
	constexpr size_t small = 64;
	Pair local[small];
	std::vector<Pair> big;
	Pair* pairs = local;
	if (n > small) big.resize(n), pairs = big.data();
	for (size_t i = 0; i < n; i++) pairs[i] = Pair{in0[i], in1[i]};
	return p.native2(pairs);
}

double run(const Program& p, const double* in, double* actuators) {
	if (p.native) return p.native(in);
	if (p.native2) return run_pairs(p, in, in)[0];
	if (!p.pure || p.code.empty()) return evaluate(p.tree, in, actuators);
	constexpr size_t small = 64;
	double local[small];
	std::vector<double> big;
	double* sp = local;
	if (p.depth > small) big.resize(p.depth), sp = big.data();
	double slots_small[16];
	std::vector<double> slots_big;
	double* loc = slots_small;
	if (p.locals > 16) slots_big.resize(p.locals), loc = slots_big.data();
	double top = 0;
	const Instruction* const start = p.code.data();
	const Instruction* ip = start;
	const Instruction* const end = ip + p.code.size();
#include "gp/program_lane.inc"
done:
	return top;
}

namespace {

// run2's calls, out of line so that no lane's value is live across a call
// (which would keep both lanes in memory instead of registers): v holds the
// lanes' values, the functions' results go to v[0] and v[1].
__attribute__((noinline)) void sin_lanes(double v[2]) { v[0] = std::sin(v[0]), v[1] = std::sin(v[1]); }
__attribute__((noinline)) void cos_lanes(double v[2]) { v[0] = std::cos(v[0]), v[1] = std::cos(v[1]); }
// v: a and b of lane 0, then of lane 1.
__attribute__((noinline)) void fmod_lanes(double v[4]) {
	const double a0 = v[0], b0 = v[1], a1 = v[2], b1 = v[3];
	v[0] = GP_FMOD(a0, b0), v[1] = GP_FMOD(a1, b1);
}
// The lanes part at an Iflz (v: their tops below the condition): each runs
// the branch it takes, [from, to), alone; returns the stack pointer, one
// deeper, as after any subtree.
__attribute__((noinline)) double* part_lanes(const Instruction* start, const Instruction* const from[2],
                                             const Instruction* const to[2], double* sp, size_t D,
                                             const double* in0, const double* in1, double* loc0, double* loc1,
                                             double v[2]) {
	double* s0 = sp;
	double* s1 = sp + D;
	v[0] = exec(start, from[0], to[0], &s0, v[0], in0, loc0);
	v[1] = exec(start, from[1], to[1], &s1, v[1], in1, loc1);
	return s0;
}

}  // namespace

// Two lanes, each with its own stack (lane 1's slot sp[D] beside lane 0's
// sp[0]), locals and inputs, under one dispatch: every instruction does for
// each lane exactly what exec does for one, so each lane's bits are those of
// its own run.  Where an Iflz's lanes disagree, each runs its own branch
// alone (exec) and they go on together after it.
void run2(const Program& p, const double* in0, const double* in1, double* actuators, double out[2]) {
	if (p.native2) {  // both lanes in one call
		const Pair v = run_pairs(p, in0, in1);
		out[0] = v[0], out[1] = v[1];
		return;
	}
	if (p.native) {  // one call a lane: cheaper than the two-lane interpreter
		out[0] = p.native(in0), out[1] = p.native(in1);
		return;
	}
	if (!p.lanes) {
		out[0] = run(p, in0, actuators);
		out[1] = run(p, in1, actuators);
		return;
	}
	constexpr size_t small = 64;
	double local[2 * small];
	std::vector<double> big;
	double* sp = local;
	size_t D = small;
	if (p.depth > small) big.resize(2 * p.depth), sp = big.data(), D = p.depth;
	double slots_small[32];
	std::vector<double> slots_big;
	double* loc0 = slots_small;
	size_t L = 16;
	if (p.locals > 16) slots_big.resize(2 * size_t(p.locals)), loc0 = slots_big.data(), L = p.locals;
	double* const loc1 = loc0 + L;
	double t0 = 0, t1 = 0;  // the tops
	bool then0, then1;      // an Iflz's lanes: whether each takes the then branch
	const Instruction* const start = p.code.data();
	const Instruction* ip = start;
	const Instruction* const end = ip + p.code.size();
	GP_PROGRAM_JUMP_TABLE(jump);
#define NEXT                            \
	do {                                \
		if (++ip == end) goto done;     \
		goto* jump[ip->code];           \
	} while (0)
#define PUSH(v0, v1) sp[0] = t0, sp[D] = t1, sp++, t0 = (v0), t1 = (v1)
#define POP() --sp, t0 = sp[0], t1 = sp[D]
	goto* jump[ip->code];
l_push_const: PUSH(ip->value, ip->value); NEXT;
l_push_input: PUSH(in0[ip->index], in1[ip->index]); NEXT;
l_push_local: PUSH(loc0[ip->index], loc1[ip->index]); NEXT;
l_store: loc0[ip->index] = t0, loc1[ip->index] = t1; POP(); NEXT;
l_native: std::abort();  // compile() leaves lanes off for programs that call plug-ins
#define CALL(fn, ...)                     \
	do {                                  \
		double v[] = {__VA_ARGS__};       \
		fn(v);                            \
		t0 = v[0], t1 = v[1];             \
	} while (0)
l_sin: CALL(sin_lanes, t0, t1); NEXT;
l_cos: CALL(cos_lanes, t0, t1); NEXT;
#define JUMP                          \
	do {                              \
		ip = start + ip->target;      \
		if (ip == end) goto done;     \
		goto* jump[ip->code];         \
	} while (0)
l_branch_i:
	then0 = in0[ip->index] < 0, then1 = in1[ip->index] < 0;
	goto branch;
l_branch:
	then0 = t0 < 0, then1 = t1 < 0;
	POP();
branch: {
	if (then0 == then1) {
		if (then0) NEXT;
		JUMP;
	}
	// then: [ip + 1, else - 1), the jump at else - 1; else: [else, its target).
	const Instruction* const other = start + ip->target;
	const Instruction* const after = start + other[-1].target;
	const Instruction* const from[2] = {then0 ? ip + 1 : other, then1 ? ip + 1 : other};
	const Instruction* const to[2] = {then0 ? other - 1 : after, then1 ? other - 1 : after};
	double v[2] = {t0, t1};
	sp = part_lanes(start, from, to, sp, D, in0, in1, loc0, loc1, v);
	t0 = v[0], t1 = v[1];
	ip = after;
	if (ip == end) goto done;
	goto* jump[ip->code];
}
l_jump: JUMP;
l_wave: CALL(sin_lanes, ip->value * (t0 + in0[ip->index]), ip->value * (t1 + in1[ip->index])); NEXT;
#define LANES(a0, b0, a1, b1, expr)                \
	do {                                           \
		{ double a = (a0), b = (b0); t0 = expr; }  \
		{ double a = (a1), b = (b1); t1 = expr; }  \
	} while (0)
#define GP_HANDLERS(name, expr)                                                              \
	l_##name : { --sp; LANES(t0, sp[0], t1, sp[D], expr); NEXT; }                            \
	l_##name##_fk : { LANES(ip->value, t0, ip->value, t1, expr); NEXT; }                     \
	l_##name##_fi : { LANES(in0[ip->index], t0, in1[ip->index], t1, expr); NEXT; }           \
	l_##name##_sk : { LANES(t0, ip->value, t1, ip->value, expr); NEXT; }                     \
	l_##name##_si : { LANES(t0, in0[ip->index], t1, in1[ip->index], expr); NEXT; }           \
	l_##name##_fl : { LANES(loc0[ip->index], t0, loc1[ip->index], t1, expr); NEXT; }         \
	l_##name##_sl : { LANES(t0, loc0[ip->index], t1, loc1[ip->index], expr); NEXT; }         \
	l_##name##_ii : { PUSH(t0, t1); LANES(in0[ip->index], in0[ip->target], in1[ip->index], in1[ip->target], expr); NEXT; } \
	l_##name##_ik : { PUSH(t0, t1); LANES(in0[ip->index], ip->value, in1[ip->index], ip->value, expr); NEXT; } \
	l_##name##_ki : { PUSH(t0, t1); LANES(ip->value, in0[ip->index], ip->value, in1[ip->index], expr); NEXT; }
	GP_BINARY_INLINE(GP_HANDLERS)
#undef GP_HANDLERS
l_fmod: --sp; CALL(fmod_lanes, t0, sp[0], t1, sp[D]); NEXT;
l_fmod_fk: CALL(fmod_lanes, ip->value, t0, ip->value, t1); NEXT;
l_fmod_fi: CALL(fmod_lanes, in0[ip->index], t0, in1[ip->index], t1); NEXT;
l_fmod_sk: CALL(fmod_lanes, t0, ip->value, t1, ip->value); NEXT;
l_fmod_si: CALL(fmod_lanes, t0, in0[ip->index], t1, in1[ip->index]); NEXT;
l_fmod_fl: CALL(fmod_lanes, loc0[ip->index], t0, loc1[ip->index], t1); NEXT;
l_fmod_sl: CALL(fmod_lanes, t0, loc0[ip->index], t1, loc1[ip->index]); NEXT;
l_fmod_ii: PUSH(t0, t1); CALL(fmod_lanes, in0[ip->index], in0[ip->target], in1[ip->index], in1[ip->target]); NEXT;
l_fmod_ik: PUSH(t0, t1); CALL(fmod_lanes, in0[ip->index], ip->value, in1[ip->index], ip->value); NEXT;
l_fmod_ki: PUSH(t0, t1); CALL(fmod_lanes, ip->value, in0[ip->index], ip->value, in1[ip->index]); NEXT;
#undef CALL
#undef LANES
#undef JUMP
#undef POP
#undef PUSH
#undef NEXT
done:
	out[0] = t0, out[1] = t1;
}

}  // namespace gp
