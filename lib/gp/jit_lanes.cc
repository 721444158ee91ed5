// Two-lane programs as x86-64 machine code (packed SSE2, baseline x86-64):
// a paired tree's two sides, for gp::run2, as one program whose every value
// is a pair, lane 0 the first side's, lane 1 the second's.
//
// As the one-lane code of lib/gp/jit.cc, stack slot s has a fixed place:
// xmm(s) for the first 12, each register both lanes, then 16 bytes of the
// frame.  The inputs come as pairs side by side (input i's two lanes at
// rbx + 16 i, 16-byte aligned), so that an input is one operand of a packed
// instruction, not two loads; xmm12 and xmm13 are not used, xmm14 is the
// work register, xmm15 holds masks.  Locals and homes are in the frame,
// 16-byte aligned, so packed instructions take them as operands;
// constants, both lanes alike, in a pool after the code, read rip-relative
// (the guards' constants once each).  The function takes the pairs'
// pointer and returns the pair in xmm0.
//
// Each packed operation gives each lane exactly the bits of the scalar one:
//   + - * /     addpd subpd mulpd divpd with the operands in the same order.
//   a / b       the guard |b| < 1e-6 per lane as the interpreter tests it
//               (the sign cleared, cmpltpd: false for NaN), and 1.0 blended
//               in where it holds: its complement (cmpnltpd: true for NaN)
//               keeps the quotient (and), 1.0 where it is clear (andn, or).
//   max, min    maxpd b, a is b > a ? b : a per lane, as maxsd: std::max's
//               NaN and -0; minpd likewise.
//   iflz        the lanes' conditions cond < 0 as a mask (cmpltpd against
//               0, false for NaN) and its two bits (movmskpd).  Lanes that
//               agree run only the branch they take.  Lanes that part run
//               the then branch, keep its value, run the else branch, and
//               the mask picks each lane's value; inside those branches
//               only the lane that takes it counts (r12d: the live lanes),
//               so an Iflz there runs one branch only: lanes part at one
//               Iflz at a time, whose level ebp holds (0: none), its mask
//               and then-value in the frame's two last units; an Iflz
//               whose lanes agree keeps nothing.  A program here is pure,
//               and each local is stored by one let and read only in its
//               body (NodeSet::expand gives every let its own slot), so a
//               branch a lane does not take leaves nothing that lane reads;
//               its sin and cos of values thrown away cost time only.
//   sin, cos    gp::sin2 and gp::cos2 (lib/gp/libm.cc): each lane the scalar
//               function's bits.  fmod one lane after the other, behind
//               GP_FMOD's guard.
#include <sys/types.h>

#include <cmath>
#include <cstring>

#include "gp/jit.hpp"
#include "gp/jit_code.hpp"
#include "gp/libm.hpp"
#include "gp/program_codes.hpp"

namespace gp {

namespace {

using namespace codes;

constexpr int kRegisterSlots = 12;  // slots 0 .. 11 in xmm0 .. xmm11
constexpr int kWork = 14, kMask = 15;
constexpr size_t kMaxFrameUnits = 2048;  // 16 bytes each: 32 KiB of stack at most
// The most bytes one instruction's code takes (a call with every register
// slot spilled and reloaded: 2 * 12 moves of at most 10 bytes, the call,
// the operands), with room to spare; an Iflz's end takes less.
constexpr size_t kMostBytes = 512;

// fmod of each lane as the interpreter computes it.
Pair fmod_pair(Pair a, Pair b) { return Pair{GP_FMOD(a[0], b[0]), GP_FMOD(a[1], b[1])}; }

enum Kind : uint8_t { kReg, kMem, kPool };
enum Base : uint8_t { kRbx = 3, kRsp = 4, kRbp = 5 };

// An operand: an xmm register, 16 bytes of memory at base + disp (an input
// pair's too) or a pool constant (disp its number).
struct Loc {
	Kind kind;
	int x;  // the register, or the base of memory
	int32_t disp;
	bool operator==(const Loc& o) const { return kind == o.kind && x == o.x && disp == o.disp; }
};

Loc xmm(int r) { return Loc{kReg, r, 0}; }
Loc frame(int32_t disp) { return Loc{kMem, kRsp, disp}; }

// A pool constant's use: the rel32's position, the constant's number, and
// the bytes after the rel32 (an immediate).
struct PoolUse {
	size_t pos, k, tail;
};

// An Iflz whose end is still to come: where its else branch and its end are
// (instruction numbers), its stack depth, its level (1 outermost: the
// value ebp holds while its lanes part), and the jumps to patch at its
// else and its end.
struct Open {
	uint32_t else_at, end_at;
	int depth, level;
	size_t to_else = 0, to_end = 0;
	bool in_else = false;
};

class Emitter2 : CodeWriter {
public:
	// Writes p's code at out[at] on, out made bigger as needed (never
	// smaller); end() is where it ends.
	Emitter2(const Program& p, std::vector<uint8_t>& out, size_t at) : CodeWriter(out, at), p_(p) {}
	size_t end() const { return pos_; }

	bool emit() {
		const std::vector<Instruction>& code = p_.code;
		const size_t n = code.size();
		if (n == 0 || !p_.pure || !p_.lanes) return false;
		locals_ = int32_t(p_.locals);
		depth_ = int32_t(p_.depth);
		if (size_t(locals_) + size_t(depth_) > kMaxFrameUnits) return false;
		room(64);
		// Prologue: rbx, rbp and r12 saved, the frame (rsp 16-aligned from
		// here on), rbx = the input pairs, ebp = 0: no Iflz's lanes part,
		// r12d = 3: both lanes live.
		bytes({0x53, 0x55, 0x41, 0x54});
		bytes({0x48, 0x81, 0xEC});
		const size_t frame_at = pos_;
		u32(0);
		bytes({0x48, 0x89, 0xFB, 0x31, 0xED});
		bytes({0x41, 0xBC}), u32(3);
		int d = 0;
		bool any_iflz = false;
		for (size_t i = 0; i <= n; i++) {
			// The Iflz that end here, innermost first.
			while (!open_.empty() && open_.back().end_at == i) {
				Open& o = open_.back();
				if (!o.in_else || d != o.depth + 1) return false;
				room(kMostBytes);
				end_else(o);
				open_.pop_back();
			}
			if (i == n) break;
			room(kMostBytes);
			const Instruction& ins = code[i];
			const uint8_t c = ins.code;
			int pops = 0, pushes = 0;
			if (c == push_const || c == push_input || c == push_local) pushes = 1;
			else if (c == op_branch || c == op_store) pops = 1;
			else if (c == op_sin || c == op_cos || c == op_wave) pops = pushes = 1;
			else if (c >= op_add && c < code_count) {
				const int form = (c - op_add) % 10;
				if (form == 0) pops = 2, pushes = 1;
				else if (form < 7) pops = pushes = 1;
				else pushes = 1;
			}
			if (d < pops || d - pops + pushes > depth_) return false;
			switch (c) {
			case push_const: move(slot(d), constant(ins.value)); d++; break;
			case push_input: move(slot(d), input(ins.index)); d++; break;
			case push_local: move(slot(d), local(ins.index)); d++; break;
			case op_store: move(local(ins.index), slot(d - 1)); d--; break;
			case op_sin: call1(reinterpret_cast<const void*>(&sin2), slot(d - 1), d - 1); break;
			case op_cos: call1(reinterpret_cast<const void*>(&cos2), slot(d - 1), d - 1); break;
			case op_wave:  // sin(value * (top + input)), made in xmm0 once the slots below are spilled
				spill(d - 1);
				move(xmm(0), slot(d - 1));
				sse(0x66, 0x58, 0, input(ins.index));     // addpd
				sse(0x66, 0x59, 0, constant(ins.value));  // mulpd
				call(reinterpret_cast<const void*>(&sin2));
				move(slot(d - 1), xmm(0));
				reload(d - 1);
				break;
			case op_branch:
			case op_branch_i: {
				if (c == op_branch) d--;
				const uint32_t t = ins.target;
				if (t <= i + 1 || t > n || code[t - 1].code != op_jump || code[t - 1].target < t ||
				    code[t - 1].target > n)
					return false;
				if (!open_.empty() && (code[t - 1].target > open_.back().end_at)) return false;
				if (!any_iflz && size_t(locals_) + size_t(depth_) + 2 > kMaxFrameUnits) return false;
				any_iflz = true;
				Open o{t, code[t - 1].target, d, int(open_.size()) + 1};
				begin(o, c == op_branch ? slot(d) : input(ins.index));
				open_.push_back(o);
				break;
			}
			case op_jump: {
				if (open_.empty()) return false;
				Open& o = open_.back();
				if (o.in_else || o.else_at != i + 1 || o.end_at != ins.target || d != o.depth + 1) return false;
				end_then(o);
				d = o.depth;
				break;
			}
			default: {
				if (c < op_add || c >= code_count) return false;  // op_native: a plug-in's call
				const int fn = (c - op_add) / 10, form = (c - op_add) % 10;
				const double k = ins.value;
				switch (form) {
				case 0: binary(fn, slot(d - 1), slot(d - 2), d - 2, nullptr, true); d--; break;
				case 1: binary(fn, constant(k), slot(d - 1), d - 1, nullptr); break;
				case 2: binary(fn, input(ins.index), slot(d - 1), d - 1, nullptr); break;
				case 3: binary(fn, slot(d - 1), constant(k), d - 1, &k); break;
				case 4: binary(fn, slot(d - 1), input(ins.index), d - 1, nullptr); break;
				case 5: binary(fn, local(ins.index), slot(d - 1), d - 1, nullptr); break;
				case 6: binary(fn, slot(d - 1), local(ins.index), d - 1, nullptr); break;
				case 7: binary(fn, input(ins.index), input(uint16_t(ins.target)), d, nullptr); d++; break;
				case 8: binary(fn, input(ins.index), constant(k), d, &k); d++; break;
				default: binary(fn, constant(k), input(ins.index), d, nullptr); d++; break;
				}
			}
			}
		}
		if (d != 1 || !open_.empty()) return false;
		// Epilogue: the pair is slot 0's, in xmm0.  Three pushes after the
		// return address: rsp stays 16-aligned with a frame of 16-byte units.
		const size_t frame = 16 * (size_t(locals_) + size_t(depth_) + (any_iflz ? 2 : 0));
		room(64);
		bytes({0x48, 0x81, 0xC4});
		u32(uint32_t(frame));
		bytes({0x41, 0x5C, 0x5D, 0x5B, 0xC3});
		std::memcpy(&buf_[frame_at], &frame, 4);
		room(16 * pool_.size() + 32);
		while (pos_ % 16) byte(0xCC);
		const size_t pool = pos_;
		for (double v : pool_) {
			u64(bits(v));
			u64(bits(v));
		}
		for (const PoolUse& u : pool_uses_) patch_pool(u, pool + 16 * u.k);
		return true;
	}

private:
	const Program& p_;
	int32_t locals_ = 0, depth_ = 0;
	// The tables, kept from program to program in this thread (emitting is
	// part of every individual's cost: no allocation once they are big
	// enough).
	struct Tables {
		std::vector<double> pool;  // each both lanes of a 16-byte constant
		std::vector<PoolUse> pool_uses;
		std::vector<Open> open;
	};
	static Tables& tables() {
		static thread_local Tables t;
		t.pool.clear(), t.pool_uses.clear(), t.open.clear();
		return t;
	}
	Tables& tables_ = tables();
	std::vector<double>& pool_ = tables_.pool;
	std::vector<PoolUse>& pool_uses_ = tables_.pool_uses;
	std::vector<Open>& open_ = tables_.open;
	size_t tail_ = 0;  // the immediate byte after the operand of the instruction being written

	static uint64_t bits(double v) {
		uint64_t b;
		std::memcpy(&b, &v, 8);
		return b;
	}
	// A pool operand's rel32 is followed by the immediate of its
	// instruction, if any (tail bytes).
	void patch_pool(const PoolUse& u, size_t to) {
		int32_t rel = int32_t(int64_t(to) - int64_t(u.pos + 4 + u.tail));
		std::memcpy(&buf_[u.pos], &rel, 4);
	}

	Loc slot(int s) const { return s < kRegisterSlots ? xmm(s) : frame(16 * (locals_ + s)); }
	Loc home(int s) const { return frame(16 * (locals_ + s)); }
	Loc local(uint16_t i) const { return frame(16 * int32_t(i)); }
	static Loc input(uint16_t i) { return Loc{kMem, kRbx, 16 * int32_t(i)}; }
	Loc constant(double v) {
		pool_.push_back(v);
		return Loc{kPool, 0, int32_t(pool_.size() - 1)};
	}
	// The guards' constants, one pool entry each however often used.
	int32_t abs_k_ = -1, tiny_k_ = -1, one_k_ = -1, zero_k_ = -1;
	Loc shared(int32_t& k, uint64_t b) {
		if (k < 0) {
			double v;
			std::memcpy(&v, &b, 8);
			k = constant(v).disp;
		}
		return Loc{kPool, 0, k};
	}
	Loc abs_mask() { return shared(abs_k_, ~(uint64_t(1) << 63)); }
	Loc tiny() { return shared(tiny_k_, bits(1e-6)); }
	Loc one() { return shared(one_k_, bits(1.0)); }
	Loc zero() { return shared(zero_k_, 0); }

	// The ModRM byte (and SIB, displacement) of register field r and operand
	// rm, written at p[k]; returns k moved past them.  As in lib/gp/jit.cc,
	// the writers of whole instructions (modrm, sse) keep their place in
	// locals, written back once: a store of a byte may alias any member,
	// which would otherwise be read again after every byte (emitting is part
	// of every individual's cost).
	__attribute__((always_inline)) size_t modrm_at(uint8_t* const p, size_t k, int r, const Loc& rm) {
		r &= 7;
		if (rm.kind == kReg) {
			p[k++] = uint8_t(0xC0 | r << 3 | (rm.x & 7));
		} else if (rm.kind == kPool) {
			p[k++] = uint8_t(r << 3 | 5);
			pool_uses_.push_back({pos_ + k, size_t(rm.disp), tail_});
			std::memset(p + k, 0, 4);
			k += 4;
		} else {
			const int32_t disp = rm.disp;
			// [rbp] has no form without a displacement (that encoding is rip's).
			const int mod = disp == 0 && rm.x != kRbp ? 0 : disp >= -128 && disp <= 127 ? 1 : 2;
			p[k++] = uint8_t(mod << 6 | r << 3 | rm.x);
			if (rm.x == kRsp) p[k++] = 0x24;
			if (mod == 1) p[k++] = uint8_t(int8_t(disp));
			if (mod == 2) std::memcpy(p + k, &disp, 4), k += 4;
		}
		return k;
	}
	void modrm(int r, const Loc& rm) { pos_ += modrm_at(buf_ + pos_, 0, r, rm); }
	// An SSE instruction: prefix, REX if needed, 0F opcode, operands.
	__attribute__((always_inline)) void sse(uint8_t prefix, uint8_t opcode, int reg, const Loc& operand) {
		const Loc rm = operand;
		uint8_t* const p = buf_ + pos_;
		size_t k = 0;
		p[k++] = prefix;
		const uint8_t rex = uint8_t(0x40 | ((reg >> 3) & 1) << 2 | (rm.kind == kReg ? (rm.x >> 3) & 1 : 0));
		if (rex != 0x40) p[k++] = rex;
		p[k++] = 0x0F;
		p[k++] = opcode;
		pos_ += modrm_at(p, k, reg, rm);
	}
	// cmppd with predicate imm (1: lt), whose byte follows the operand.
	void cmppd(int reg, const Loc& rm, uint8_t imm) {
		tail_ = 1;
		sse(0x66, 0xC2, reg, rm);
		tail_ = 0;
		byte(imm);
	}
	void movapd(int dst, int src) {
		if (dst != src) sse(0x66, 0x28, dst, xmm(src));
	}
	// Register x = src.
	__attribute__((always_inline)) void load(int x, const Loc& src) { sse(0x66, 0x28, x, src); }  // movapd
	__attribute__((always_inline)) void move(const Loc& dst, const Loc& src) {
		if (dst == src) return;
		if (dst.kind == kReg) {
			load(dst.x, src);
		} else if (src.kind == kReg) {
			sse(0x66, 0x29, src.x, dst);  // movapd m128, xmm
		} else {
			load(kWork, src);
			sse(0x66, 0x29, kWork, dst);
		}
	}
	void spill(int live) {
		for (int s = 0; s < std::min(live, kRegisterSlots); s++) move(home(s), xmm(s));
	}
	void reload(int live) {
		for (int s = 0; s < std::min(live, kRegisterSlots); s++) move(xmm(s), home(s));
	}
	// Slot s = fn(x) (a function of one pair in xmm0), slots below s live.
	void call1(const void* fn, const Loc& x, int s) {
		spill(s);
		move(xmm(0), x);
		call(fn);
		move(slot(s), xmm(0));
		reload(s);
	}

	// The lanes' state at an Iflz.  r12d holds the live lanes: those whose
	// values count.  In a branch that only one lane takes (the lanes parted
	// at an Iflz around it), the other lane's values will be thrown away, so
	// an Iflz there goes by the live lane alone and runs one branch, not
	// both.  Lanes part only where both are live, so at one Iflz at a time:
	// ebp holds its level, and the frame's two last units its mask and its
	// then branch's value.  An Iflz whose live lanes agree keeps no state:
	// r12d is as before it at its end, and ebp is not its level.
	Loc parted_mask() const { return frame(16 * (locals_ + depth_)); }
	Loc parted_then() const { return frame(16 * (locals_ + depth_ + 1)); }
	void cmp_level(const Open& o) {  // cmp ebp, level
		if (o.level < 128) bytes({0x83, 0xFD, uint8_t(o.level)});
		else bytes({0x81, 0xFD}), u32(uint32_t(o.level));
	}
	// A short jump on condition cc forward to a place patched later (short_to).
	size_t jcc8(uint8_t cc) {
		bytes({uint8_t(0x70 | cc), 0});
		return pos_ - 1;
	}
	void short_to(size_t at) { buf_[at] = uint8_t(pos_ - (at + 1)); }

	// Which live lanes take the then branch: to the else branch if none
	// does, on into it if all do; else the lanes part here (the mask kept,
	// ebp this level) and the then branch runs with its lanes live.
	void begin(Open& o, const Loc& condition) {
		int x = kMask;
		if (condition.kind == kReg) x = condition.x;  // popped: free to overwrite
		else move(xmm(kMask), condition);
		cmppd(x, zero(), 1);           // lt: condition < 0, false for NaN
		sse(0x66, 0x50, 0, xmm(x));    // movmskpd eax
		bytes({0x44, 0x21, 0xE0});     // and eax, r12d
		o.to_else = jcc(0x4);          // jz
		bytes({0x44, 0x39, 0xE0});     // cmp eax, r12d
		const size_t agree = jcc8(0x4);  // je
		move(parted_mask(), xmm(x));
		bytes({0xBD}), u32(uint32_t(o.level));  // mov ebp, level
		bytes({0x41, 0x89, 0xC4});              // mov r12d, eax
		short_to(agree);
	}
	// The then branch's end: done unless the lanes part here; else its value
	// kept, and the else branch runs with the other lane live.
	void end_then(Open& o) {
		cmp_level(o);
		o.to_end = jcc(0x5);                 // jne
		move(parted_then(), slot(o.depth));
		bytes({0x41, 0x83, 0xF4, 0x03});     // xor r12d, 3
		patch(o.to_else, pos_);
		o.in_else = true;
	}
	// The else branch's end: if the lanes parted here, each its own
	// branch's value, both lanes live again and no lanes parted.
	void end_else(Open& o) {
		cmp_level(o);
		const size_t done = jcc8(0x5);  // jne
		const Loc value = slot(o.depth);
		move(xmm(kMask), parted_mask());
		move(xmm(kWork), parted_then());
		sse(0x66, 0x54, kWork, xmm(kMask));  // andpd: then where the mask is set
		sse(0x66, 0x55, kMask, value);       // andnpd: else where it is not
		sse(0x66, 0x56, kMask, xmm(kWork));  // orpd
		move(value, xmm(kMask));
		bytes({0x41, 0xBC}), u32(3);  // mov r12d, 3
		bytes({0x31, 0xED});          // xor ebp, ebp
		short_to(done);
		patch(o.to_end, pos_);
	}

	// out = x OP y packed, x the destination operand; x_dead: x is a
	// register free to overwrite.  Returns the register left holding the
	// result; store false: out is not written (the caller does).  Uses no
	// register but out's, x's and xmm14 (not xmm15, which holds the divide
	// guard's mask).
	// Inlined where used, as move and sse: emitting is part of every individual's cost.
	__attribute__((always_inline)) int arith(uint8_t opcode, const Loc& x, const Loc& y, const Loc& out, bool commutes,
	                                         bool x_dead = false, bool store = true) {
		const int w = out.kind == kReg ? out.x : kWork;
		if (x_dead && x.kind == kReg && !(y.kind == kReg && y.x == x.x)) {
			sse(0x66, opcode, x.x, y);
			if (store) move(out, x);
			return x.x;
		}
		if (x.kind == kReg && x.x == w) {
			sse(0x66, opcode, w, y);
		} else if (y.kind == kReg && y.x == w) {
			if (commutes) {
				sse(0x66, opcode, w, x);
			} else {  // w is out's register here, so not xmm14
				move(xmm(kWork), x);
				sse(0x66, opcode, kWork, y);
				movapd(w, kWork);
			}
		} else {
			move(xmm(w), x);
			sse(0x66, opcode, w, y);
		}
		if (store && out.kind != kReg) move(out, xmm(w));
		return w;
	}
	// Slot s = fn(a, b) (fn: add, sub, mul, div, max, min, fmod); bk: b's
	// value when it is a constant, so that a guard on it is decided here.
	// a_dead: a is a register slot above s, free to overwrite.
	__attribute__((always_inline)) void binary(int fn, Loc a, Loc b, int s, const double* bk, bool a_dead = false) {
		const Loc out = slot(s);
		switch (fn) {
		case 0: arith(0x58, a, b, out, true); break;
		case 1: arith(0x5C, a, b, out, false, a_dead); break;
		case 2: arith(0x59, a, b, out, true); break;
		case 3:
			if (bk) {
				if (std::fabs(*bk) < 1e-6) move(out, constant(1.0));
				else arith(0x5E, a, b, out, false, a_dead);
			} else {
				// The mask of the lanes with |b| >= 1e-6 or NaN (not tiny),
				// before b's register can be the quotient's.
				move(xmm(kMask), b);
				sse(0x66, 0x54, kMask, abs_mask());  // andpd: |b|
				cmppd(kMask, tiny(), 5);             // nlt
				const int q = arith(0x5E, a, b, out, false, a_dead, false);
				sse(0x66, 0x54, q, xmm(kMask));      // andpd: the quotient where not tiny
				sse(0x66, 0x55, kMask, one());       // andnpd: 1 where tiny
				sse(0x66, 0x56, q, xmm(kMask));      // orpd
				move(out, xmm(q));
			}
			break;
		case 4: arith(0x5F, b, a, out, false); break;  // maxpd b, a: b > a ? b : a
		case 5: arith(0x5D, b, a, out, false); break;  // minpd b, a: b < a ? b : a
		default:                                       // fmod behind GP_FMOD's guard, lane by lane
			if (bk && std::fabs(*bk) < 1e-6) {
				move(out, a);
				break;
			}
			move(xmm(kWork), a);
			move(xmm(kMask), b);
			spill(s);
			movapd(0, kWork);
			movapd(1, kMask);
			call(reinterpret_cast<const void*>(&fmod_pair));
			movapd(kWork, 0);
			reload(s);
			move(out, xmm(kWork));
		}
	}
};

}  // namespace

bool emit_lanes_at(const Program& p, std::vector<uint8_t>& code, size_t& size) {
#if defined(__x86_64__)
	Emitter2 e(p, code, size);
	if (!e.emit()) return false;
	size = e.end();
	return true;
#else
	return false;
#endif
}

size_t lane_inputs(const Program& p) {
	size_t n = 0;
	for (const Instruction& ins : p.code) {
		const uint8_t c = ins.code;
		bool reads = c == push_input || c == op_wave || c == op_branch_i;
		if (c >= op_add && c < code_count) {
			const int form = (c - op_add) % 10;
			reads = form == 2 || form == 4 || form >= 7;
			if (form == 7) n = std::max(n, size_t(uint16_t(ins.target)) + 1);
		}
		if (reads) n = std::max(n, size_t(ins.index) + 1);
	}
	return n;
}

bool jit_emit_lanes(const Program& p, std::vector<uint8_t>& out) {
	size_t size = out.size();
	const bool made = emit_lanes_at(p, out, size);
	out.resize(size);
	return made;
}

}  // namespace gp
