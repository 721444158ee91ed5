// The instruction codes of a compiled Program (lib/gp/program.cc) and the
// value of each binary function: shared by the interpreter and by the
// native-code emitter (lib/gp/jit.cc), which must compute exactly the same.
// Private to those two files (and their tests).
#pragma once
#include <cmath>
#include <cstdint>

#include <algorithm>

namespace gp {
namespace codes {

// Binary functions: name, and the value from first input a and second b.
// Those that call no library function first (run2 keeps its two lanes in
// registers only where no call is made), then fmod.
#define GP_BINARY_INLINE(X)                                      \
	X(add, a + b)                                                \
	X(sub, a - b)                                                \
	X(mul, a * b)                                                \
	X(div, std::fabs(b) < 1e-6 ? 1.0 : a / b)                    \
	X(max, std::max(a, b))                                       \
	X(min, std::min(a, b))
#define GP_FMOD(a, b) (std::fabs(b) < 1e-6 ? (a) : std::fmod((a), (b)))
#define GP_BINARY(X) GP_BINARY_INLINE(X) X(fmod, GP_FMOD(a, b))

// Every binary function comes in ten forms: both inputs on the stack, or
// one of them a constant (k), an input (i) or a local (l: a defined node's
// argument), first (f) or second (s), or both of them leaves: two inputs
// (ii: index and target), an input and a constant (ik), a constant and an
// input (ki); a node of two leaves is then one instruction, no push of its own.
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
	// Where the commonest pairs and triples of evolved controllers were
	// (counted on the shipped walkers): an Iflz on an input, with no push
	// and pop of it, and an oscillator's last three instructions,
	// (sin (* K (+ X INPUT))), as one.
	op_branch_i,  // jumps to target unless input index is below 0
	op_wave,      // sin(value * (top + input index))
#define GP_CODES(name, expr) \
	op_##name, op_##name##_fk, op_##name##_fi, op_##name##_sk, op_##name##_si, op_##name##_fl, op_##name##_sl, \
	    op_##name##_ii, op_##name##_ik, op_##name##_ki,
	GP_BINARY(GP_CODES)
#undef GP_CODES
	code_count
};

}  // namespace codes
}  // namespace gp
