#include "gp/program.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace gp {

namespace {

// Binary functions: name, and the value from first input a and second b.
#define GP_BINARY(X)                                             \
	X(add, a + b)                                                \
	X(sub, a - b)                                                \
	X(mul, a * b)                                                \
	X(div, std::fabs(b) < 1e-6 ? 1.0 : a / b)                    \
	X(max, std::max(a, b))                                       \
	X(min, std::min(a, b))                                       \
	X(fmod, std::fabs(b) < 1e-6 ? a : std::fmod(a, b))

// Every binary function comes in seven forms: both inputs on the stack, or
// one of them a constant (k), an input (i) or a local (l: a defined node's
// argument), first (f) or second (s).
enum Code : uint8_t {
	push_const,
	push_input,
	push_local,
	op_sin,
	op_cos,
	op_branch,  // pops a condition; jumps to target unless it is below 0
	op_jump,
	op_store,   // pops the top into local slot index
	op_native,  // a plug-in's function of `target` stacked inputs
#define GP_CODES(name, expr) \
	op_##name, op_##name##_fk, op_##name##_fi, op_##name##_sk, op_##name##_si, op_##name##_fl, op_##name##_sl,
	GP_BINARY(GP_CODES)
#undef GP_CODES
	code_count
};

Code binary_base(Op op) {
	switch (op) {
	case Op::Add: return op_add;
	case Op::Sub: return op_sub;
	case Op::Mul: return op_mul;
	case Op::Div: return op_div;
	case Op::Max: return op_max;
	case Op::Min: return op_min;
	case Op::Fmod: return op_fmod;
	default: return code_count;
	}
}

bool is_leaf(const Node& n) { return n.op == Op::Const || n.op == Op::Input || n.op == Op::Local; }

// The offset of a fused form from its function's base code.
uint8_t fused(const Node& leaf, bool first) {
	int form = leaf.op == Op::Const ? 1 : leaf.op == Op::Input ? 2 : 5;
	if (!first) form += form == 5 ? 1 : 2;
	return uint8_t(form);
}

Instruction leaf_instruction(uint8_t code, const Node& n) { return Instruction{code, n.index, 0, n.value}; }

// Emits the tree in evaluation order (last input first, as the stack
// evaluator of tree.cc does); returns the stack slots it needs.  An explicit
// stack of frames stands in for recursion, so no depth of tree can overflow
// the call stack.
size_t emit(const Tree& t, std::vector<Instruction>& out) {
	struct Frame {
		size_t i;
		int stage = 0;
		size_t d[3] = {0, 0, 0};  // depths of the inputs emitted so far
		size_t mark = 0;          // Iflz: the branch, then the jump instruction
	};
	std::vector<Frame> stack{Frame{0}};
	size_t ret = 0;  // the depth of the frame just finished
	while (!stack.empty()) {
		const size_t top = stack.size() - 1;
		const size_t i = stack[top].i;
		const int stage = stack[top].stage++;
		const Node& n = t.nodes[i];
		auto call = [&](size_t child) { stack.push_back(Frame{child}); };
		auto finish = [&](size_t depth) { ret = depth, stack.pop_back(); };
		if (stage > 0 && stage <= 3) stack[top].d[stage - 1] = ret;
		if (n.op == Op::Const || n.op == Op::Input || n.op == Op::Local) {
			out.push_back(n.op == Op::Const   ? Instruction{push_const, 0, 0, n.value}
			              : n.op == Op::Input ? Instruction{push_input, n.index}
			                                  : Instruction{push_local, n.index});
			finish(1);
			continue;
		}
		if (n.op == Op::Call || n.op == Op::Arg) {  // not expanded: no value
			out.push_back(Instruction{push_const, 0, 0, NAN});
			finish(1);
			continue;
		}
		if (n.op == Op::Let) {
			// (let BODY (store VALUE)): the value into its slot, then the body.
			size_t store = i + 1 + t.nodes[i + 1].size;
			switch (stage) {
			case 0: call(store + 1); break;
			case 1:
				out.push_back(Instruction{op_store, t.nodes[store].index});
				call(i + 1);
				break;
			default: finish(std::max(stack[top].d[0], stack[top].d[1]));
			}
			continue;
		}
		if (n.op == Op::Store) {  // not under a let: keep the value too
			if (stage == 0) {
				call(i + 1);
			} else {
				out.push_back(Instruction{op_store, n.index});
				out.push_back(Instruction{push_local, n.index});
				finish(stack[top].d[0]);
			}
			continue;
		}
		if (n.op == Op::Native) {
			// Inputs last to first, so the first is on top; mark keeps the
			// deepest stack so far.
			const int k = n.arity;
			if (stage > 0) stack[top].mark = std::max(stack[top].mark, ret + size_t(stage - 1));
			if (stage < k) {
				size_t child = i + 1;
				for (int j = 0; j < k - 1 - stage; j++) child += t.nodes[child].size;
				call(child);
			} else {
				out.push_back(Instruction{op_native, n.index, n.arity, n.value});
				finish(std::max<size_t>(stack[top].mark, 1));
			}
			continue;
		}
		if (n.op == Op::Sin || n.op == Op::Cos) {
			if (stage == 0) {
				call(i + 1);
			} else {
				out.push_back(Instruction{uint8_t(n.op == Op::Sin ? op_sin : op_cos), 0});
				finish(stack[top].d[0]);
			}
			continue;
		}
		size_t first = i + 1, second = first + t.nodes[first].size;
		if (n.op == Op::Iflz) {
			// condition; branch to else; then; jump to end; else: else; end:
			size_t third = second + t.nodes[second].size;
			Frame& f = stack[top];
			switch (stage) {
			case 0: call(first); break;
			case 1:
				f.mark = out.size();
				out.push_back(Instruction{op_branch, 0});
				call(second);
				break;
			case 2: {
				size_t branch = f.mark;
				f.mark = out.size();
				out.push_back(Instruction{op_jump, 0});
				out[branch].target = uint32_t(out.size());
				call(third);
				break;
			}
			default:
				out[f.mark].target = uint32_t(out.size());
				finish(std::max({f.d[0], f.d[1], f.d[2]}));
			}
			continue;
		}
		uint8_t base = binary_base(n.op);
		const Node &a = t.nodes[first], &b = t.nodes[second];
		if (is_leaf(a) || is_leaf(b)) {
			// One input a leaf folded into the instruction; the other emitted.
			bool a_leaf = is_leaf(a);
			if (stage == 0) {
				call(a_leaf ? second : first);
			} else {
				const Node& leaf = a_leaf ? a : b;
				out.push_back(leaf_instruction(uint8_t(base + fused(leaf, a_leaf)), leaf));
				finish(stack[top].d[0]);
			}
			continue;
		}
		switch (stage) {
		case 0: call(second); break;
		case 1: call(first); break;
		default:
			out.push_back(Instruction{base, 0});
			finish(std::max(stack[top].d[0], stack[top].d[1] + 1));
		}
	}
	return ret;
}

}  // namespace

Program compile(const Tree& t) {
	Program p;
	p.tree = fold_constants(t);
	p.pure = !p.tree.side_effects;
	p.locals = p.tree.locals;
	if (p.pure && !p.tree.nodes.empty()) p.depth = emit(p.tree, p.code);
	return p;
}

Program compile(const Tree& t, const NodeSet& set) { return compile(set.expand(t)); }

double run(const Program& p, const double* in, double* actuators) {
	if (!p.pure || p.code.empty()) return evaluate(p.tree, in, actuators);
	constexpr size_t small = 64;
	double local[small];
	std::vector<double> big;
	double* sp = local;  // the stack below the top, which lives in a register
	if (p.depth > small) big.resize(p.depth), sp = big.data();
	double slots_small[16];
	std::vector<double> slots_big;
	double* loc = slots_small;
	if (p.locals > 16) slots_big.resize(p.locals), loc = slots_big.data();
	double top = 0;
	const Instruction* const start = p.code.data();
	const Instruction* ip = start;
	const Instruction* const end = ip + p.code.size();
	// Threaded dispatch (GCC's labels as values): one indirect jump each.
	static void* const jump[code_count] = {
	    &&l_push_const, &&l_push_input, &&l_push_local, &&l_sin, &&l_cos, &&l_branch, &&l_jump, &&l_store, &&l_native,
#define GP_LABELS(name, expr) \
	&&l_##name, &&l_##name##_fk, &&l_##name##_fi, &&l_##name##_sk, &&l_##name##_si, &&l_##name##_fl, &&l_##name##_sl,
	    GP_BINARY(GP_LABELS)
#undef GP_LABELS
	};
#define NEXT                         \
	do {                             \
		if (++ip == end) return top; \
		goto* jump[ip->code];        \
	} while (0)
	goto* jump[ip->code];
l_push_const: *sp++ = top, top = ip->value; NEXT;
l_push_input: *sp++ = top, top = in[ip->index]; NEXT;
l_push_local: *sp++ = top, top = loc[ip->index]; NEXT;
l_store: loc[ip->index] = top, top = *--sp; NEXT;
l_native: {
	uint32_t k = ip->target;
	double values[256];
	if (k == 0) {
		*sp++ = top;
	} else {
		values[0] = top;
		for (uint32_t j = 1; j < k; j++) values[j] = sp[-ptrdiff_t(j)];
		sp -= k - 1;
	}
	NativeFn fn;
	std::memcpy(&fn, &ip->value, sizeof fn);
	top = fn(values, values + ip->index);
	NEXT;
}
l_sin: top = std::sin(top); NEXT;
l_cos: top = std::cos(top); NEXT;
#define JUMP                         \
	do {                             \
		ip = start + ip->target;     \
		if (ip == end) return top;   \
		goto* jump[ip->code];        \
	} while (0)
l_branch: {
	double condition = top;
	top = *--sp;
	if (condition < 0) NEXT;  // the then branch follows
	JUMP;
}
l_jump: JUMP;
#define GP_HANDLERS(name, expr)                                          \
	l_##name : { double a = top, b = *--sp; top = expr; NEXT; }          \
	l_##name##_fk : { double a = ip->value, b = top; top = expr; NEXT; } \
	l_##name##_fi : { double a = in[ip->index], b = top; top = expr; NEXT; } \
	l_##name##_sk : { double a = top, b = ip->value; top = expr; NEXT; } \
	l_##name##_si : { double a = top, b = in[ip->index]; top = expr; NEXT; } \
	l_##name##_fl : { double a = loc[ip->index], b = top; top = expr; NEXT; } \
	l_##name##_sl : { double a = top, b = loc[ip->index]; top = expr; NEXT; }
	GP_BINARY(GP_HANDLERS)
#undef GP_HANDLERS
#undef JUMP
#undef NEXT
}

}  // namespace gp
