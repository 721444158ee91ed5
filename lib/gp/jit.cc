// Programs as x86-64 machine code: the emitter and the executable memory.
//
// A pure Program's instructions (program_codes.hpp) run on a value stack
// whose depth before each instruction is known when compiling, so stack slot
// s has a fixed place: xmm(s) for the first 14, memory above them.  xmm14
// is scratch; xmm15 holds the 0 Iflz compares against from one compare to
// the next, zeroed again only where a call or fmod's operands clobbered it.
// Locals and each slot's home (where a register slot waits out a call: sin,
// cos and fmod clobber every xmm register) are in the function's frame; the
// inputs' pointer in rbx; the division guard's bound in rbp (when some
// divisor is no constant); constants in a pool after the code, read
// rip-relative, so the code runs wherever it is copied.
//
// The code runs every step and is fetched again each time (the physics step
// evicts it), so it is kept small: what rarely runs (a tiny divisor's 1.0)
// in stubs after the epilogue, and jumps short (rel8) wherever they reach.
//
// Each operation is the interpreter's exactly:
//   a / b       the guard |b| < 1e-6 on the bits: |b| < 1e-6 exactly when
//               2 * bits(b) (the sign shifted out) is below 2 * bits(1e-6),
//               unsigned, and NaN's bits are above; then divsd, and
//               the 1.0 of a tiny divisor in a stub.
//   max(a, b)   std::max is a < b ? b : a; maxsd x, y gives x > y ? x : y,
//               so maxsd with b as destination, a as source (NaN and -0 as
//               std::max); min likewise with minsd: b < a ? b : a.
//   iflz        cond < 0 is `0 > cond` and false for NaN: ucomisd 0, cond
//               then jbe to the else branch (taken on below, equal and
//               unordered).
//   sin, cos    calls of the very functions the interpreter calls (the
//               project's own, lib/gp/libm.cc); fmod the C library's, behind
//               GP_FMOD's guard.
// Where two NaNs meet, which payload comes out may differ from the
// interpreter's; no output depends on it (a NaN output fails).
#include "gp/jit.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "gp/jit_code.hpp"
#include "gp/program_codes.hpp"

// Under valgrind, which translates code once and sees no change made
// through another view, the code copied in is announced (a few no-op
// instructions otherwise).
#if defined(__has_include)
#if __has_include(<valgrind/valgrind.h>)
#include <valgrind/valgrind.h>
#endif
#endif
#ifndef VALGRIND_DISCARD_TRANSLATIONS
#define VALGRIND_DISCARD_TRANSLATIONS(at, size) ((void)(at), (void)(size))
#endif

#ifndef MFD_EXEC
#define MFD_EXEC 0x0010U  // Linux 6.3: a memory file that may be mapped executable
#endif

namespace gp {

bool jit_enabled() {
#if defined(__x86_64__)
	const char* e = std::getenv("GP_JIT");
	return !(e && std::strcmp(e, "0") == 0);
#else
	return false;
#endif
}

namespace {

using namespace codes;

constexpr int kRegisterSlots = 14;          // slots 0 .. 13 in xmm0 .. xmm13
constexpr int kScratch = 14, kScratch2 = 15;
constexpr size_t kMaxFrameSlots = 4096;     // locals and homes: 32 KiB of stack at most
// The most bytes one instruction's code takes (a call with every register
// slot spilled and reloaded: 2 * 14 moves of at most 9 bytes, the call, the
// guard, the operands), with room to spare.
constexpr size_t kMostBytes = 512;

// The inputs each instruction pops and pushes, by code.
struct StackUse {
	int8_t pops, pushes;
};
constexpr std::array<StackUse, code_count> stack_uses() {
	std::array<StackUse, code_count> t{};
	t[push_const] = t[push_input] = t[push_local] = {0, 1};
	t[op_branch] = t[op_store] = {1, 0};
	t[op_sin] = t[op_cos] = t[op_wave] = {1, 1};
	for (int c = op_add; c < code_count; c++) {
		const int form = (c - op_add) % 10;
		t[size_t(c)] = form == 0 ? StackUse{2, 1} : form < 7 ? StackUse{1, 1} : StackUse{0, 1};
	}
	return t;
}
constexpr std::array<StackUse, code_count> kStack = stack_uses();

// A binary function's number (add, sub, mul, div, max, min, fmod) and form
// (program_codes.hpp), by code: looked up, not divided out, for every
// instruction emitted.
struct FnForm {
	uint8_t fn, form;
};
constexpr std::array<FnForm, code_count> fn_forms() {
	std::array<FnForm, code_count> t{};
	for (int c = op_add; c < code_count; c++) t[size_t(c)] = {uint8_t((c - op_add) / 10), uint8_t((c - op_add) % 10)};
	return t;
}
constexpr std::array<FnForm, code_count> kFnForm = fn_forms();

// Each form's operands a and b, as numbers of the operands an instruction
// may name (slot d - 1, slot d - 2, its constant, input index, input
// target, local index), and its result's slot from d.
struct FormUse {
	uint8_t a, b;
	int8_t s;
	uint8_t konst;  // whether a or b is the constant (2)
};
constexpr FormUse kFormUse[10] = {{0, 1, -2, 0}, {2, 0, -1, 1}, {3, 0, -1, 0}, {0, 2, -1, 1}, {0, 3, -1, 0},
                                  {5, 0, -1, 0}, {0, 5, -1, 0}, {3, 4, 0, 0},  {3, 2, 0, 1},  {2, 3, 0, 1}};

// The functions one SSE instruction computes (all but a guarded division
// and fmod), by number: its opcode, whether its operands go in swapped
// (maxsd and minsd take b as destination: std::max is a < b ? b : a),
// whether it commutes, and whether a dead first operand may be overwritten.
struct FnUse {
	uint8_t opcode;
	bool swap, commutes, dead;
};
constexpr FnUse kFnUse[7] = {{0x58, false, true, false},  {0x5C, false, false, true}, {0x59, false, true, false},
                             {0x5E, false, false, true},  {0x5F, true, false, false}, {0x5D, true, false, false},
                             {0, false, false, false}};

enum Base : uint8_t { kRbx = 3, kRsp = 4, kRip = 5 };

// An operand: a register (xmm, or a general register where an instruction
// takes one), or memory at base + disp, or a constant of the pool
// (rip-relative).  Each is kept as the bytes it adds to an instruction,
// made once (for memory, from a table): the ModRM byte with its register
// field 0, then SIB and displacement, which an instruction writes as one
// 8-byte store with its register or'ed in, not a test and a store a byte.
// A constant's rel32 holds its number in the pool until it is patched.
// All in one word (a struct of fields was built field by field at every
// use): the bytes in bits 0-47, then how many, REX.B (xmm8-15), whether a
// register or a constant, and the register number in the top byte.  The
// top two bytes are written too, past the operand, where the next bytes
// overwrite them.
struct Loc {
	uint64_t v;
	uint64_t enc() const { return v; }
	unsigned len() const { return unsigned(v >> 48) & 7; }
	unsigned b() const { return unsigned(v >> 51) & 1; }
	bool reg() const { return (v >> 52) & 1; }
	bool rip() const { return (v >> 53) & 1; }
	int x() const { return int(v >> 56); }
	uint32_t k() const { return uint32_t(v >> 8); }  // a constant's number
	bool operator==(const Loc& o) const { return v == o.v; }
};
constexpr uint64_t kLen = 48, kB = 51, kReg = 52, kRipBit = 53, kX = 56;

constexpr Loc make_xmm(int r) {
	return Loc{uint64_t(0xC0 | (r & 7)) | uint64_t(1) << kLen | uint64_t((r >> 3) & 1) << kB | uint64_t(1) << kReg |
	           uint64_t(r) << kX};
}
// The registers from a table too: a register slot's number is known only
// when emitting, and building its word took more than a load.
constexpr std::array<Loc, 16> kXmm = [] {
	std::array<Loc, 16> t{};
	for (int r = 0; r < 16; r++) t[size_t(r)] = make_xmm(r);
	return t;
}();
constexpr Loc xmm(int r) { return kXmm[size_t(r)]; }
constexpr Loc memory(Base base, int32_t disp) {
	const int mod = disp == 0 ? 0 : disp >= -128 && disp <= 127 ? 1 : 2;
	uint64_t enc = uint64_t(mod << 6 | base);
	unsigned k = 1;
	if (base == kRsp) enc |= uint64_t(0x24) << 8, k++;
	if (mod == 1) enc |= uint64_t(uint8_t(int8_t(disp))) << 8 * k, k++;
	if (mod == 2) enc |= uint64_t(uint32_t(disp)) << 8 * k, k += 4;
	return Loc{enc | uint64_t(k) << kLen};
}
constexpr Loc pooled(uint32_t k) { return Loc{0x05 | uint64_t(k) << 8 | uint64_t(5) << kLen | uint64_t(1) << kRipBit}; }

// The operands at base + 8 * i for small i (inputs; locals and slots),
// looked up: working out mod and displacement took more than the
// instruction's other bytes.
constexpr size_t kTabled = 256;
constexpr std::array<Loc, kTabled> memory_table(Base base) {
	std::array<Loc, kTabled> t{};
	for (size_t i = 0; i < kTabled; i++) t[i] = memory(base, int32_t(8 * i));
	return t;
}
constexpr std::array<Loc, kTabled> kInputs = memory_table(kRbx), kFrame = memory_table(kRsp);
__attribute__((always_inline)) inline Loc input_at(size_t i) { return i < kTabled ? kInputs[i] : memory(kRbx, int32_t(8 * i)); }
__attribute__((always_inline)) inline Loc frame_at(size_t i) { return i < kTabled ? kFrame[i] : memory(kRsp, int32_t(8 * i)); }

using Unary = double (*)(double);
using Binary = double (*)(double, double);

// A jump as emitted: its instruction at `at` (room for the rel32 form
// left), to a place in the code or, until the body is done, an instruction's
// number.  Once all is emitted each jump gets the short (rel8) form where
// its distance fits, and the code is closed up (Emitter::relax).
struct Jump {
	uint32_t at;
	uint32_t target;
	uint32_t after;  // the number of jumps before target (relax's table)
	uint8_t cc;      // condition, or kJmp
	bool insn;       // target is an instruction's number
	bool near;       // rel8
};
constexpr uint8_t kJmp = 0xFF;

// A guarded division's other result, out of line after the epilogue: out =
// 1.0, then back to resume.  Its two jumps stay rel32, out of relax's
// table: the guard's reaches past the end of the code (on the random
// biped-feet trees none was within 127 bytes), and the one back is cold.
struct Stub {
	uint32_t guard, guard_after;  // the rel32 of the guard's jb, and the jumps before it
	uint32_t resume, after;       // where it returns, and the jumps before that
	uint32_t start, back;         // where it is, and its jump back's rel32
	Loc out;
};

// A constant's use: its rel32's position, the constant's number, and the
// number of jumps before it.
struct PoolUse {
	uint32_t pos, k, after;
};

} // namespace

// What an Emitter works in, kept from program to program (and, in a Jit,
// from individual to individual): the code, written at code[0, size) into a
// vector never shrunk, so no byte is cleared before it is written, and the
// emitter's tables, so emitting a program allocates nothing once they are
// big enough.
struct JitScratch {
	std::vector<uint8_t> code;
	size_t size = 0;
	std::vector<int> depth_at;
	std::vector<uint8_t> zero_at;  // whether xmm15 holds 0 on every way into each instruction
	std::vector<size_t> at;              // where each instruction that jumps lead to is
	std::vector<uint32_t> jumps_before;  // and the number of jumps before it
	std::vector<Jump> jumps;             // jumps[0, count), the table never shrunk
	std::vector<uint32_t> shrunk;        // bytes saved by the jumps before each jump (relax)
	std::vector<Stub> stubs;
	std::vector<double> pool;
	std::vector<PoolUse> pool_uses;
	std::vector<Loc> slots;  // each stack slot's operand, as deep as a program goes
};

namespace {

// The most bytes the prologue takes: push rbx, push rbp, sub rsp imm32, mov
// rbx rdi, mov rbp imm64.  Room for it is left first and the prologue
// written at its end once the frame is known; relax drops the room unused.
constexpr size_t kPrologue = 22;
constexpr int kRelaxPasses = 2;

class Emitter : CodeWriter {
public:
	// Appends p's code at s.code[s.size]; s.size moved past it when emit() succeeds.
	Emitter(const Program& p, JitScratch& s)
	    : CodeWriter(s.code, s.size), p_(p), s_(s), locals_(p.locals), base_(s.size), jumps_(s.jumps) {}

	bool emit() {
		const std::vector<Instruction>& code = p_.code;
		const size_t n = code.size();
		if (n == 0 || !p_.pure) return false;
		std::vector<int>& depth_at = s_.depth_at;
		std::vector<uint8_t>& zero_at = s_.zero_at;
		std::vector<size_t>& at = s_.at;
		std::vector<uint32_t>& jumps_before = s_.jumps_before;
		depth_at.assign(n + 1, -1);
		zero_at.assign(n + 1, 1);
		at.resize(n + 1);
		jumps_before.resize(n + 1);
		// At most one jump of the table an instruction, made room for at
		// once as the code is.
		if (jumps_.size() < n + 1) jumps_.resize(n + 1), s_.shrunk.resize(n + 2);
		shrunk_ = s_.shrunk.data();
		// Likewise the constants (one an instruction, and the 1.0), their
		// uses (one an instruction, one a stub) and the stubs.
		if (s_.pool.size() < n + 1) s_.pool.resize(n + 1), s_.pool_uses.resize(2 * n), s_.stubs.resize(n);
		pool_ = s_.pool.data(), uses_ = s_.pool_uses.data(), stubs_ = s_.stubs.data();
		// Room for the most any instruction takes, made once: a test of the
		// buffer's size at every instruction cost more than the rest of
		// its bookkeeping (the buffer is kept, so it grows only once).
		room(64 + n * kMostBytes);
		// The slots' operands, looked up where each instruction names two or
		// three: made at once as deep as the program says it goes, so that
		// the test of each instruction's depth against them is never taken
		// on a compiled program (against the deepest so far, it went either
		// way at a jump of the depth).
		if (s_.slots.size() < kMaxFrameSlots + 1) s_.slots.resize(kMaxFrameSlots + 1);
		slots_ = s_.slots.data();
		const size_t frame_room = size_t(locals_) < kMaxFrameSlots ? kMaxFrameSlots - size_t(locals_) : 0;
		int made = int(std::min(p_.depth, frame_room));
		for (int k = 0; k <= made; k++) slots_[k] = place(k);
		pos_ += kPrologue;
		int d = 0, deepest = 0;
		bool reachable = true;
		auto to = [&](uint32_t target, int depth) {
			if (target > n || (depth_at[target] >= 0 && depth_at[target] != depth)) return false;
			depth_at[target] = depth;
			return true;
		};
		// A jump to instruction target (to() has checked it), which must be
		// ahead (programs jump only forward: program.cc), so that every way
		// into an instruction is known when it is reached: the zero of xmm15
		// is known there only if known on every way in.
		auto jump_to = [&](uint8_t cc, uint32_t target, size_t i) {
			if (target <= i) return false;
			zero_at[target] &= uint8_t(zero_);
			jump(cc, target, true);
			return true;
		};
		for (size_t i = 0; i < n; i++) {
			const int label = depth_at[i];  // >= 0 where jumps lead
			// Where no jump leads and the last instruction falls through,
			// nothing to check (d >= 0: no instruction pops more than it has).
			if (label >= 0 || !reachable) {
				if (!reachable) d = label, reachable = true, zero_ = zero_at[i];
				else zero_ = zero_ && zero_at[i];
				if (d < 0 || label != d) return false;
				at[i] = pos_, jumps_before[i] = count_;  // where jumps lead
			}
			const Instruction& ins = code[i];
			const uint8_t c = ins.code;
			if (c >= code_count) return false;
			const int pops = kStack[c].pops, after = d - pops + kStack[c].pushes;
			if (d < pops) return false;
			if (after > made) {
				if (size_t(locals_) + size_t(after) > kMaxFrameSlots) return false;
				for (int k = made + 1; k <= after; k++) slots_[k] = place(k);
				made = after;
			}
			deepest = std::max(deepest, after);
			switch (c) {
			case push_const: move(slot(d), constant(ins.value)); d++; break;
			case push_input: move(slot(d), input(ins.index)); d++; break;
			case push_local: move(slot(d), local(ins.index)); d++; break;
			case op_store: move(local(ins.index), slot(d - 1)); d--; break;
			case op_sin: call1(Unary(std::sin), slot(d - 1), d - 1); break;
			case op_cos: call1(Unary(std::cos), slot(d - 1), d - 1); break;
			case op_wave:  // sin(value * (top + input))
				move(xmm(kScratch), slot(d - 1));
				sse(0xF2, 0x58, kScratch, input(ins.index));
				sse(0xF2, 0x59, kScratch, constant(ins.value));
				call1(Unary(std::sin), xmm(kScratch), d - 1);
				break;
			case op_branch:
				d--;
				zero_compare(slot(d));
				if (!to(ins.target, d)) return false;
				if (!jump_to(0x6, ins.target, i)) return false;  // jbe: not below 0, or NaN
				break;
			case op_branch_i:
				zero_compare(input(ins.index));
				if (!to(ins.target, d)) return false;
				if (!jump_to(0x6, ins.target, i)) return false;
				break;
			case op_jump:
				if (!to(ins.target, d)) return false;
				if (!jump_to(kJmp, ins.target, i)) return false;
				reachable = false;
				break;
			default: {
				if (c < op_add || c >= code_count) return false;  // op_native: a plug-in's call
				const int fn = kFnForm[c].fn, form = kFnForm[c].form;
				const double k = ins.value;
				// The operands of the form, from a table of every operand
				// the forms use, then one place that emits any function of
				// them: a branch on the form (as on the code) goes the way
				// of random trees' codes, mispredicted most of the time.
				const FormUse u = kFormUse[form];
				Loc cand[6];
				cand[0] = slot(std::max(d - 1, 0)), cand[1] = slot(std::max(d - 2, 0));
				const uint32_t kn = npool_;
				pool_[kn] = k;
				cand[2] = pooled(kn);
				npool_ = kn + u.konst;
				cand[3] = input(ins.index), cand[4] = input(uint16_t(ins.target)), cand[5] = local(ins.index);
				const Loc a = cand[u.a], b = cand[u.b];
				const int s = d + u.s;
				const double* bk = u.b == 2 ? &k : nullptr;
				binary(fn, a, b, s, bk, form == 0);
				d = s + 1;
			}
			}
		}
		if (!reachable) d = depth_at[n];
		if (d != 1 || (depth_at[n] >= 0 && depth_at[n] != 1)) return false;
		at[n] = pos_;
		jumps_before[n] = count_;
		// The frame: locals and homes, rsp 16-aligned after it (rbx, and
		// rbp where it holds the guard's bound, pushed before).
		const size_t need = 8 * (size_t(locals_) + size_t(deepest));
		const size_t frame = bound_ ? ((need + 8 + 15) & ~size_t(15)) - 8 : (need + 15) & ~size_t(15);
		// Epilogue: the value is slot 0's, in xmm0.
		room(16);
		if (frame < 128) bytes({0x48, 0x83, 0xC4, uint8_t(frame)});
		else bytes({0x48, 0x81, 0xC4}), u32(uint32_t(frame));
		if (bound_) byte(0x5D);
		byte(0x5B);
		byte(0xC3);
		// The stubs, out of the way of the code that runs.
		room(32 * size_t(nstubs_));
		for (Stub& st : stubs()) {
			st.start = uint32_t(pos_);
			move(st.out, one());
			byte(0xE9);
			st.back = uint32_t(pos_);
			pos_ += 4;
		}
		prologue(frame);
		room(16);  // relax may read 16 bytes at a time up to 15 past the end
		relax();
		// The stubs moved as one, after every jump of the table.
		const size_t moved = gap_ + shrunk_[count_];
		for (const Stub& st : stubs()) {
			patch(st.guard - gap_ - shrunk_[st.guard_after], st.start - moved);
			patch(st.back - moved, st.resume - gap_ - shrunk_[st.after]);
		}
		room(8 * size_t(npool_) + 16);
		while (pos_ % 8) byte(0xCC);
		const size_t pool = pos_;
		for (double v : Span<double>{pool_, npool_}) {
			uint64_t bits;
			std::memcpy(&bits, &v, 8);
			u64(bits);
		}
		// The constants' rel32s, at their places once closed up (relax).
		for (const PoolUse& u : uses()) patch(u.pos - gap_ - shrunk_[u.after], pool + 8 * size_t(u.k));
		s_.size = pos_;
		return true;
	}

private:
	const Program& p_;
	JitScratch& s_;
	const uint16_t locals_;
	const size_t base_;  // where the function starts
	size_t gap_ = 0;     // the room of the prologue left unused, at base_
	std::vector<Jump>& jumps_;
	// s_'s tables, filled from 0 by count: no push_back (a call each, out of line).
	double* pool_ = nullptr;
	PoolUse* uses_ = nullptr;
	Stub* stubs_ = nullptr;
	uint32_t npool_ = 0, nuses_ = 0, nstubs_ = 0;
	template <class T>
	struct Span {
		T* p;
		uint32_t n;
		T* begin() const { return p; }
		T* end() const { return p + n; }
	};
	Span<PoolUse> uses() const { return {uses_, nuses_}; }
	Span<Stub> stubs() const { return {stubs_, nstubs_}; }
	uint32_t* shrunk_ = nullptr;  // s_.shrunk's
	Loc* slots_ = nullptr;        // s_.slots's
	uint32_t count_ = 0;          // jumps made
	int one_ = -1;        // the pool's 1.0, once asked for
	bool zero_ = false;   // xmm15 holds +0 here
	bool bound_ = false;  // rbp holds the guard's bound (a division by a value)

	// Slot s's operand (s no deeper than the stack has been).
	Loc slot(int s) const { return slots_[s]; }
	Loc place(int s) const { return s < kRegisterSlots ? xmm(s) : frame_at(size_t(locals_) + size_t(s)); }
	Loc home(int s) const { return frame_at(size_t(locals_) + size_t(s)); }
	Loc input(uint16_t i) const { return input_at(i); }
	Loc local(uint16_t i) const { return frame_at(i); }
	Loc constant(double v) {
		pool_[npool_] = v;
		return pooled(npool_++);
	}
	Loc one() {
		if (one_ < 0) pool_[npool_] = 1.0, one_ = int(npool_++);
		return pooled(uint32_t(one_));
	}

	// A jump's place, its bytes written by relax.
	__attribute__((always_inline)) uint32_t jump(uint8_t cc, size_t target, bool insn) {
		jumps_[count_] = Jump{uint32_t(pos_), uint32_t(target), 0, cc, insn, false};
		pos_ += cc == kJmp ? 5 : 6;
		return count_++;
	}

	// The prologue at the end of its room: rbx saved, rbp too where it
	// holds the guard's bound, the frame, rbx = inputs, rbp = the bound.
	void prologue(size_t frame) {
		const size_t len = 1 + bound_ + (frame < 128 ? 4 : 7) + 3 + 10 * bound_;
		gap_ = kPrologue - len;
		const size_t end = pos_;
		pos_ = base_ + gap_;
		byte(0x53);
		if (bound_) byte(0x55);
		if (frame < 128) bytes({0x48, 0x83, 0xEC, uint8_t(frame)});
		else bytes({0x48, 0x81, 0xEC}), u32(uint32_t(frame));
		bytes({0x48, 0x89, 0xFB});
		if (bound_) {
			const double tiny = 1e-6;
			uint64_t bits;
			std::memcpy(&bits, &tiny, 8);
			bytes({0x48, 0xBD});  // mov rbp, imm64: 2 * bits(1e-6)
			u64(bits << 1);
		}
		pos_ = end;
	}

	// Each jump short (rel8) where its distance fits, long (rel32) where
	// not, and the code closed up behind the bytes so saved and the
	// prologue's unused room (shrunk_ says by how much before each jump, for
	// the constants' rel32s and the stubs).
	// The jumps start long; a pass makes short each that fits where the
	// jumps before it are as this pass left them and those after it as the
	// last did.  Shortening one only shortens the others' distances, so
	// whatever fits stays fitting; a second pass finds most that fit only
	// once others are short (passes until none changes would give the
	// smallest code: on the random biped-feet trees a third pass saves 0.2
	// bytes a tree, one pass alone costs 4.4 more than two).
	// The first pass also turns instructions' numbers into places.  Every
	// jump is forward (j.after > k), so the first pass sees none of the
	// jumps after it shortened and reads no shrunk_ of them; the second is
	// skipped where it could change nothing: none left long, or none made
	// short (the first pass's distances again).
	void relax() {
		static_assert(kRelaxPasses == 2, "relax makes two passes");
		uint32_t* const shrunk = shrunk_;
		Jump* const jumps = jumps_.data();
		const uint32_t count = count_;
		const size_t* const at = s_.at.data();
		const uint32_t* const jumps_before = s_.jumps_before.data();
		uint32_t sum = 0;
		bool left_long = false;
		for (uint32_t k = 0; k < count; k++) {
			Jump& j = jumps[k];
			if (j.insn) j.after = jumps_before[j.target], j.target = uint32_t(at[j.target]), j.insn = false;
			shrunk[k] = sum;
			const int64_t rel = int64_t(j.target) - int64_t(j.at - sum + 2);
			if (rel < -128 || rel > 127) {
				left_long = true;
				continue;
			}
			j.near = true;
			sum += j.cc == kJmp ? 3 : 4;
		}
		shrunk[count] = sum;
		if (left_long && sum) {
			sum = 0;
			for (uint32_t k = 0; k < count; k++) {
				Jump& j = jumps[k];
				shrunk[k] = sum;
				if (!j.near) {
					const int64_t rel = int64_t(j.target - shrunk[j.after]) - int64_t(j.at - sum + 2);
					if (rel < -128 || rel > 127) continue;
					j.near = true;
				}
				sum += j.cc == kJmp ? 3 : 4;
			}
			shrunk[count] = sum;
		}
		// Closing up: bytes [from, at) before each jump moved down to `to`,
		// 16 (or 8) at a time where they are far enough apart that the last
		// 16 (8), which may run past the end, land on nothing still to be
		// read.
		uint8_t* const b = buf_;
		size_t from = base_ + gap_, to = base_;
		for (uint32_t k = 0; k < count; k++) {
			const Jump& j = jumps[k];
			const size_t len = j.at - from;
			if (from - to >= 16) move_down<16>(b, from, to, len);
			else if (from - to >= 8) move_down<8>(b, from, to, len);
			else std::memmove(b + to, b + from, len);
			to += len;
			const size_t target = j.target - gap_ - shrunk[j.after];
			if (j.near) {
				b[to] = j.cc == kJmp ? 0xEB : uint8_t(0x70 | j.cc);
				b[to + 1] = uint8_t(int8_t(int64_t(target) - int64_t(to + 2)));
				to += 2;
			} else {
				if (j.cc == kJmp) b[to++] = 0xE9;
				else b[to++] = 0x0F, b[to++] = uint8_t(0x80 | j.cc);
				const int32_t rel = int32_t(int64_t(target) - int64_t(to + 4));
				std::memcpy(b + to, &rel, 4);
				to += 4;
			}
			from = j.at + (j.cc == kJmp ? 5 : 6);
		}
		std::memmove(b + to, b + from, pos_ - from);
		pos_ = to + (pos_ - from);
	}

	// len bytes at b + from moved down to b + to, W at a time: W or more
	// apart, so that each W read lands where nothing is still to be read.
	template <size_t W>
	static void move_down(uint8_t* b, size_t from, size_t to, size_t len) {
		for (size_t c = 0; c < len; c += W) {
			uint8_t w[W];
			std::memcpy(w, b + from + c, W);
			std::memcpy(b + to + c, w, W);
		}
	}

	// The ModRM byte (and SIB, displacement) of register field r and operand
	// rm, written at pos_ + k (up to 8 bytes, room made for them), after
	// the head bytes [0, k) (up to 4); pos_ moved past them.  A constant's
	// use is noted for patching (noting every operand and counting only
	// constants, without the branch, took a million more instructions on
	// the random biped-feet trees and no less time).  Everything is read
	// before the stores of bytes, which may alias any member and would
	// have it read again.
	__attribute__((always_inline)) void write(uint32_t head, size_t k, int r, const Loc& rm) {
		uint8_t* const p = buf_ + pos_;
		const size_t at = pos_;
		const uint64_t e = rm.enc() | uint64_t((r & 7) << 3);
		if (rm.rip()) uses_[nuses_++] = PoolUse{uint32_t(at + k + 1), rm.k(), count_};
		std::memcpy(p, &head, 4);
		std::memcpy(p + k, &e, 8);
		pos_ = at + k + rm.len();
	}
	// An SSE instruction: prefix, REX if needed, 0F opcode, operands.
	__attribute__((always_inline)) void sse(uint8_t prefix, uint8_t opcode, int reg, const Loc& rm, bool wide = false) {
		const uint32_t rex = (wide ? 8u : 0u) | uint32_t((reg >> 3) & 1) << 2 | rm.b();
		// Without branches: whether a REX is needed goes the way of the
		// registers of random trees.
		const uint32_t with = prefix | (0x40 | rex) << 8 | 0x0F << 16 | uint32_t(opcode) << 24;
		const uint32_t without = prefix | 0x0F << 8 | uint32_t(opcode) << 16;
		write(rex ? with : without, 3 + (rex != 0), reg, rm);
	}
	void movapd(int dst, int src) {
		if (dst != src) sse(0x66, 0x28, dst, xmm(src));
	}
	__attribute__((always_inline)) void move(const Loc& dst, const Loc& src) {
		if (dst == src) return;
		if (dst.reg()) {
			if (src.reg()) movapd(dst.x(), src.x());
			else sse(0xF2, 0x10, dst.x(), src);  // movsd xmm, m64
		} else if (src.reg()) {
			sse(0xF2, 0x11, src.x(), dst);  // movsd m64, xmm
		} else {
			sse(0xF2, 0x10, kScratch, src);
			sse(0xF2, 0x11, kScratch, dst);
		}
	}
	// xmm15 = +0 (xorpd), kept until a call or fmod's operands clobber it.
	void zero() {
		sse(0x66, 0x57, kScratch2, xmm(kScratch2));
		zero_ = true;
	}
	// Flags of 0 against v: "above" exactly when v < 0.
	__attribute__((always_inline)) void zero_compare(const Loc& v) {
		if (!zero_) zero();
		sse(0x66, 0x2E, kScratch2, v);  // ucomisd
	}
	// Flags "below" when |v| < 1e-6 (jb then jumps); v no constant.
	void compare_tiny(const Loc& v) {
		if (v.reg()) sse(0x66, 0x7E, v.x(), xmm(0), true);  // movq rax, xmm
		else write(0x8B48, 2, 0, v);                     // mov rax, m64
		bytes({0x48, 0x01, 0xC0});                       // add rax, rax
		bytes({0x48, 0x39, 0xE8});                       // cmp rax, rbp
		bound_ = true;
	}
	// The register slots below `live` to their homes, and back.
	void spill(int live) {
		for (int s = 0; s < std::min(live, kRegisterSlots); s++) move(home(s), xmm(s));
	}
	void reload(int live) {
		for (int s = 0; s < std::min(live, kRegisterSlots); s++) move(xmm(s), home(s));
	}
	// Slot s = fn(x), slots below s live.
	void call1(Unary fn, const Loc& x, int s) {
		spill(s);
		move(xmm(0), x);
		call(reinterpret_cast<const void*>(fn));
		zero_ = false;
		move(slot(s), xmm(0));
		reload(s);
	}
	// out = x OP y, x the destination operand of the SSE instruction; x_dead:
	// x is a register free to overwrite (a slot above the result).
	__attribute__((always_inline)) void arith(uint8_t opcode, const Loc& x, const Loc& y, const Loc& out, bool commutes, bool x_dead = false) {
		const int w = out.reg() ? out.x() : kScratch;
		if (x_dead && x.reg() && !(y.reg() && y.x() == x.x())) {
			sse(0xF2, opcode, x.x(), y);
			move(out, x);
		} else if (x.reg() && x.x() == w) {
			sse(0xF2, opcode, w, y);
		} else if (y.reg() && y.x() == w) {
			if (commutes) {
				sse(0xF2, opcode, w, x);
			} else {
				// w is a register slot here, so xmm14 is free (xmm15 may hold the zero).
				move(xmm(kScratch), x);
				sse(0xF2, opcode, kScratch, y);
				movapd(w, kScratch);
			}
		} else {
			move(xmm(w), x);
			sse(0xF2, opcode, w, y);
		}
		if (!out.reg()) move(out, xmm(w));
	}
	// Slot s = fn(a, b) (fn: add, sub, mul, div, max, min, fmod); bk: b's
	// value when it is a constant, so that a guard on it is decided here.
	// a_dead: a is a register slot above s, free to overwrite.
	__attribute__((always_inline)) void binary(int fn, const Loc& a, const Loc& b, int s, const double* bk, bool a_dead = false) {
		const Loc out = slot(s);
		// One instruction: tested, not switched on (see emit).
		if (((0x37 >> fn) & 1) || (fn == 3 && bk && !(std::fabs(*bk) < 1e-6))) {
			const FnUse u = kFnUse[fn];
			arith(u.opcode, u.swap ? b : a, u.swap ? a : b, out, u.commutes, a_dead && u.dead);
			return;
		}
		switch (fn) {
		case 3:
			if (bk) {  // a tiny constant divisor
				move(out, one());
			} else {
				// The guard, then divsd; 1.0 in a stub (emit).
				compare_tiny(b);
				bytes({0x0F, 0x82});  // jb rel32
				const uint32_t guard = uint32_t(pos_), guard_after = count_;
				pos_ += 4;
				arith(0x5E, a, b, out, false, a_dead);
				stubs_[nstubs_++] = Stub{guard, guard_after, uint32_t(pos_), count_, 0, 0, out};
			}
			break;
		default:  // fmod behind GP_FMOD's guard
			if (bk && std::fabs(*bk) < 1e-6) {
				move(out, a);
				break;
			}
			move(xmm(kScratch), a);
			move(xmm(kScratch2), b);
			zero_ = false;
			{
				uint32_t tiny = 0;
				if (!bk) compare_tiny(xmm(kScratch2)), tiny = jump(0x2, 0, false);  // jb, to a place set below
				spill(s);
				movapd(0, kScratch);
				movapd(1, kScratch2);
				call(reinterpret_cast<const void*>(Binary(std::fmod)));
				movapd(kScratch, 0);
				reload(s);
				if (!bk) jumps_[tiny].target = uint32_t(pos_), jumps_[tiny].after = count_;
			}
			move(out, xmm(kScratch));
		}
	}
};

}  // namespace

bool jit_emit(const Program& p, std::vector<uint8_t>& out) {
#if defined(__x86_64__)
	// Emitted at the same place modulo 8 as at the end of out, so that the
	// constant pool is aligned as it would be written there.
	static thread_local JitScratch s;
	const size_t skew = out.size() % 8;
	s.size = skew;
	if (!Emitter(p, s).emit()) return false;
	out.insert(out.end(), s.code.data() + skew, s.code.data() + s.size);
	return true;
#else
	return false;
#endif
}

// Two-lane code (lib/gp/jit_lanes.cc) written at code[size], code never
// shrunk; size moved past it when made.
bool emit_lanes_at(const Program& p, std::vector<uint8_t>& code, size_t& size);

Jit::Jit(Memory memory) : views_(memory == Memory::two_views), scratch_(new JitScratch) {}

Jit::~Jit() { unmap(); }

const uint8_t* Jit::writable(const void* p) const {
	const uint8_t* at = static_cast<const uint8_t*>(p);
	if (!writable_ || at < memory_ || at >= memory_ + size_) return nullptr;
	return writable_ + (at - memory_);
}

void Jit::unmap() {
	if (!memory_) return;
	if (writable_) {
		munmap(writable_, size_), munmap(memory_, size_);
	} else {
		const size_t page = size_t(sysconf(_SC_PAGESIZE));
		munmap(memory_ - page, size_ + 2 * page);
	}
	memory_ = writable_ = nullptr, size_ = 0;
}

// Maps size bytes (whole pages): two views of a memory file if they are to
// be tried and given, else one view of no access yet, with a page of no
// access on each side, which keeps the kernel from merging it with a
// neighbour at every change of protection and splitting it again at the
// next (a cost measured at every individual).  False if neither is given.
bool Jit::map(size_t size) {
	unmap();
	if (views_) {
		// MFD_EXEC where the kernel knows it (a system may make memory files
		// not executable by default), else without.
		int fd = memfd_create("gp-jit", MFD_CLOEXEC | MFD_EXEC);
		if (fd < 0 && errno == EINVAL) fd = memfd_create("gp-jit", MFD_CLOEXEC);
		void* w = MAP_FAILED;
		void* x = MAP_FAILED;
		if (fd >= 0 && ftruncate(fd, off_t(size)) == 0) {
			w = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
			if (w != MAP_FAILED) x = mmap(nullptr, size, PROT_READ | PROT_EXEC, MAP_SHARED, fd, 0);
		}
		if (fd >= 0) close(fd);  // the views keep the file
		if (x != MAP_FAILED) {
			writable_ = static_cast<uint8_t*>(w), memory_ = static_cast<uint8_t*>(x), size_ = size;
			pid_ = long(getpid());
			return true;
		}
		if (w != MAP_FAILED) munmap(w, size);
		views_ = false;  // refused here: one view from now on
	}
	const size_t page = size_t(sysconf(_SC_PAGESIZE));
	void* m = mmap(nullptr, size + 2 * page, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
	if (m == MAP_FAILED) return false;
	memory_ = static_cast<uint8_t*>(m) + page, size_ = size;
	return true;
}

void Jit::compile(std::initializer_list<std::vector<Program>*> lists) {
	for (std::vector<Program>* list : lists)
		for (Program& p : *list) p.native = nullptr, p.native2 = nullptr;
	if (refused_ || !jit_enabled()) return;
	JitScratch& s = *scratch_;
	s.size = 0;
	std::vector<std::pair<Program*, size_t>>& made = made_;
	made.clear();
	for (std::vector<Program>* list : lists)
		for (Program& p : *list) {
			if (s.size % 16) {
				const size_t aligned = (s.size + 15) & ~size_t(15);
				if (s.code.size() < aligned) s.code.resize(aligned);
				std::memset(s.code.data() + s.size, 0xCC, aligned - s.size);
				s.size = aligned;
			}
			const size_t at = s.size;
			if (p.paired ? emit_lanes_at(p, s.code, s.size) : Emitter(p, s).emit()) made.push_back({&p, at});
		}
	if (made.empty()) return;
	const size_t used_bytes = s.size;
	const size_t page = size_t(sysconf(_SC_PAGESIZE));
	const size_t used = (used_bytes + page - 1) / page * page;
	// A child forked after the views were mapped shares their pages with its
	// parent: it maps its own before writing any code.
	const bool forked = writable_ && long(getpid()) != pid_;
	if ((used > size_ || forked) && !map(std::max(used, forked ? size_ : 2 * size_))) {
		refused_ = true;
		return;
	}
	if (writable_) {
		// The code copied in through one view runs through the other at
		// once: x86 keeps instruction fetch coherent with stores to the same
		// physical memory, and the return from here orders the two.
		std::memcpy(writable_, s.code.data(), used_bytes);
		VALGRIND_DISCARD_TRANSLATIONS(memory_, used_bytes);
	} else {
		// W^X with one view: writable only while the code is copied in.  The
		// whole mapping changes protection at once.
		if (mprotect(memory_, size_, PROT_READ | PROT_WRITE) != 0) {
			refused_ = true;
			return;
		}
		std::memcpy(memory_, s.code.data(), used_bytes);
		if (mprotect(memory_, size_, PROT_READ | PROT_EXEC) != 0) {
			refused_ = true;
			return;
		}
	}
	for (const auto& [p, at] : made) {
		if (p->paired) p->native2 = reinterpret_cast<decltype(p->native2)>(memory_ + at);
		else p->native = reinterpret_cast<double (*)(const double*)>(memory_ + at);
	}
}

}  // namespace gp
