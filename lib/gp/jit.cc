// Programs as x86-64 machine code: the emitter and the executable memory.
//
// A pure Program's instructions (program_codes.hpp) run on a value stack
// whose depth before each instruction is known when compiling, so stack slot
// s has a fixed place: xmm(s) for the first 14, memory above them.  xmm14
// and xmm15 are scratch.  Locals and each slot's home (where a register slot
// waits out a call: sin, cos and fmod clobber every xmm register) are in the
// function's frame; the inputs' pointer in rbx; constants in a pool after
// the code, read rip-relative, so the code runs wherever it is copied.
//
// Each operation is the interpreter's exactly:
//   a / b       the guard |b| < 1e-6 on the bits: |b| < 1e-6 exactly when
//               2 * bits(b) (the sign shifted out) is below 2 * bits(1e-6),
//               unsigned, and NaN's bits are above; then divsd.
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

enum Base : uint8_t { kRbx = 3, kRsp = 4, kRip = 5 };

// An operand: a register (xmm, or a general register where an instruction
// takes one), or memory at base + disp; for kRip, disp is the constant's
// number in the pool.
struct Loc {
	bool reg;
	int x;
	Base base;
	int32_t disp;
	bool operator==(const Loc& o) const {
		return reg == o.reg && (reg ? x == o.x : base == o.base && disp == o.disp);
	}
};

Loc xmm(int r) { return Loc{true, r, kRbx, 0}; }
Loc memory(Base b, int32_t disp) { return Loc{false, 0, b, disp}; }

using Unary = double (*)(double);
using Binary = double (*)(double, double);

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
	std::vector<size_t> at;
	std::vector<std::pair<size_t, uint32_t>> jumps;  // rel32 position, target instruction
	std::vector<double> pool;
	std::vector<std::pair<size_t, size_t>> pool_uses;  // rel32 position, constant number
};

namespace {

class Emitter : CodeWriter {
public:
	// Appends p's code at s.code[s.size]; s.size moved past it when emit() succeeds.
	Emitter(const Program& p, JitScratch& s)
	    : CodeWriter(s.code, s.size), p_(p), s_(s), locals_(p.locals), pool_(s.pool), pool_uses_(s.pool_uses) {
		pool_.clear(), pool_uses_.clear();
	}

	bool emit() {
		const std::vector<Instruction>& code = p_.code;
		const size_t n = code.size();
		if (n == 0 || !p_.pure) return false;
		std::vector<int>& depth_at = s_.depth_at;
		std::vector<size_t>& at = s_.at;
		std::vector<std::pair<size_t, uint32_t>>& jumps = s_.jumps;
		depth_at.assign(n + 1, -1);
		at.resize(n + 1);
		jumps.clear();
		// Room for the most any instruction takes, made once: a test of the
		// buffer's size at every instruction cost more than the rest of
		// its bookkeeping (the buffer is kept, so it grows only once).
		room(64 + n * kMostBytes);
		// Prologue: rbx saved (rsp 16-aligned from here on), the frame, rbx = inputs.
		byte(0x53);
		bytes({0x48, 0x81, 0xEC});
		const size_t frame_at = pos_;
		u32(0);
		bytes({0x48, 0x89, 0xFB});
		int d = 0, deepest = 0;
		bool reachable = true;
		auto to = [&](uint32_t target, int depth) {
			if (target > n || (depth_at[target] >= 0 && depth_at[target] != depth)) return false;
			depth_at[target] = depth;
			return true;
		};
		for (size_t i = 0; i < n; i++) {
			if (!reachable) d = depth_at[i], reachable = true;
			if (d < 0 || (depth_at[i] >= 0 && depth_at[i] != d)) return false;
			at[i] = pos_;
			const Instruction& ins = code[i];
			const uint8_t c = ins.code;
			if (c >= code_count) return false;
			const int pops = kStack[c].pops, after = d - pops + kStack[c].pushes;
			if (d < pops) return false;
			if (after > deepest) {
				deepest = after;
				if (size_t(locals_) + size_t(deepest) > kMaxFrameSlots) return false;
			}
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
				jumps.push_back({jcc(0x6), ins.target});  // jbe: not below 0, or NaN
				if (!to(ins.target, d)) return false;
				break;
			case op_branch_i:
				zero_compare(input(ins.index));
				jumps.push_back({jcc(0x6), ins.target});
				if (!to(ins.target, d)) return false;
				break;
			case op_jump:
				byte(0xE9);
				jumps.push_back({pos_, ins.target});
				u32(0);
				if (!to(ins.target, d)) return false;
				reachable = false;
				break;
			default: {
				if (c < op_add || c >= code_count) return false;  // op_native: a plug-in's call
				const int fn = kFnForm[c].fn, form = kFnForm[c].form;
				const double k = ins.value;
				// The operands of the form, then one place that emits any
				// function of them (which the compiler can then inline).
				Loc a, b;
				int s = d - 1;
				const double* bk = nullptr;
				switch (form) {
				case 0: a = slot(d - 1), b = slot(d - 2), s = d - 2; break;
				case 1: a = constant(k), b = slot(d - 1); break;
				case 2: a = input(ins.index), b = slot(d - 1); break;
				case 3: a = slot(d - 1), b = constant(k), bk = &k; break;
				case 4: a = slot(d - 1), b = input(ins.index); break;
				case 5: a = local(ins.index), b = slot(d - 1); break;
				case 6: a = slot(d - 1), b = local(ins.index); break;
				case 7: a = input(ins.index), b = input(uint16_t(ins.target)), s = d; break;
				case 8: a = input(ins.index), b = constant(k), bk = &k, s = d; break;
				default: a = constant(k), b = input(ins.index), s = d; break;
				}
				binary(fn, a, b, s, bk, form == 0);
				d = s + 1;
			}
			}
		}
		if (!reachable) d = depth_at[n];
		if (d != 1 || (depth_at[n] >= 0 && depth_at[n] != 1)) return false;
		// Epilogue: the value is slot 0's, in xmm0.
		at[n] = pos_;
		size_t frame = 8 * (size_t(locals_) + size_t(deepest));
		frame = (frame + 15) & ~size_t(15);
		bytes({0x48, 0x81, 0xC4});
		u32(uint32_t(frame));
		byte(0x5B);
		byte(0xC3);
		std::memcpy(&buf_[frame_at], &frame, 4);
		for (const auto& [pos, target] : jumps) patch(pos, at[target]);
		room(8 * pool_.size() + 16);
		while (pos_ % 8) byte(0xCC);
		const size_t pool = pos_;
		for (double v : pool_) {
			uint64_t bits;
			std::memcpy(&bits, &v, 8);
			u64(bits);
		}
		for (const auto& [pos, k] : pool_uses_) patch(pos, pool + 8 * k);
		s_.size = pos_;
		return true;
	}

private:
	const Program& p_;
	JitScratch& s_;
	const uint16_t locals_;
	std::vector<double>& pool_;
	std::vector<std::pair<size_t, size_t>>& pool_uses_;


	Loc slot(int s) const {
		return s < kRegisterSlots ? xmm(s) : memory(kRsp, int32_t(8 * (locals_ + s)));
	}
	Loc home(int s) const { return memory(kRsp, int32_t(8 * (locals_ + s))); }
	Loc input(uint16_t i) const { return memory(kRbx, int32_t(8 * i)); }
	Loc local(uint16_t i) const { return memory(kRsp, int32_t(8 * i)); }
	Loc constant(double v) {
		pool_.push_back(v);
		return memory(kRip, int32_t(pool_.size() - 1));
	}

	// The ModRM byte (and SIB, displacement) of register field r and operand
	// rm, written at p[k]; returns k moved past them.  The writers of whole
	// instructions (modrm, sse) keep their place in locals, written back
	// once: a store of a byte may alias any member, which would otherwise
	// be read again after every byte.
	__attribute__((always_inline)) size_t modrm_at(uint8_t* const p, size_t k, int r, const Loc rm) {
		r &= 7;
		if (rm.reg) {
			p[k++] = uint8_t(0xC0 | r << 3 | (rm.x & 7));
		} else if (rm.base == kRip) {
			p[k++] = uint8_t(r << 3 | 5);
			pool_uses_.push_back({pos_ + k, size_t(rm.disp)});
			std::memset(p + k, 0, 4);
			k += 4;
		} else {
			const int32_t disp = rm.disp;
			const int mod = disp == 0 ? 0 : disp >= -128 && disp <= 127 ? 1 : 2;
			p[k++] = uint8_t(mod << 6 | r << 3 | rm.base);
			if (rm.base == kRsp) p[k++] = 0x24;
			if (mod == 1) p[k++] = uint8_t(int8_t(disp));
			if (mod == 2) std::memcpy(p + k, &disp, 4), k += 4;
		}
		return k;
	}
	void modrm(int r, const Loc& rm) { pos_ += modrm_at(buf_ + pos_, 0, r, rm); }
	// An SSE instruction: prefix, REX if needed, 0F opcode, operands.
	__attribute__((always_inline)) void sse(uint8_t prefix, uint8_t opcode, int reg, const Loc& operand, bool wide = false) {
		const Loc rm = operand;
		uint8_t* const p = buf_ + pos_;
		size_t k = 0;
		p[k++] = prefix;
		const uint8_t rex = uint8_t(0x40 | (wide ? 8 : 0) | ((reg >> 3) & 1) << 2 | (rm.reg ? (rm.x >> 3) & 1 : 0));
		if (rex != 0x40) p[k++] = rex;
		p[k++] = 0x0F;
		p[k++] = opcode;
		pos_ += modrm_at(p, k, reg, rm);
	}
	void movapd(int dst, int src) {
		if (dst != src) sse(0x66, 0x28, dst, xmm(src));
	}
	__attribute__((always_inline)) void move(const Loc& dst, const Loc& src) {
		if (dst == src) return;
		if (dst.reg) {
			if (src.reg) movapd(dst.x, src.x);
			else sse(0xF2, 0x10, dst.x, src);  // movsd xmm, m64
		} else if (src.reg) {
			sse(0xF2, 0x11, src.x, dst);  // movsd m64, xmm
		} else {
			sse(0xF2, 0x10, kScratch, src);
			sse(0xF2, 0x11, kScratch, dst);
		}
	}
	// Flags of 0 against v: "above" exactly when v < 0.
	__attribute__((always_inline)) void zero_compare(const Loc& v) {
		sse(0x66, 0x57, kScratch2, xmm(kScratch2));  // xorpd
		sse(0x66, 0x2E, kScratch2, v);               // ucomisd
	}
	// Jumps (returns the rel32's position) when |v| < 1e-6; v no constant.
	size_t jump_if_tiny(const Loc& v) {
		if (v.reg) sse(0x66, 0x7E, v.x, xmm(0), true);  // movq rax, xmm
		else bytes({0x48, 0x8B}), modrm(0, v);           // mov rax, m64
		bytes({0x48, 0x01, 0xC0});                       // add rax, rax
		const double tiny = 1e-6;
		uint64_t bits;
		std::memcpy(&bits, &tiny, 8);
		bytes({0x48, 0xB9});  // mov rcx, imm64
		u64(bits << 1);
		bytes({0x48, 0x39, 0xC8});  // cmp rax, rcx
		return jcc(0x2);            // jb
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
		move(slot(s), xmm(0));
		reload(s);
	}
	// out = x OP y, x the destination operand of the SSE instruction; x_dead:
	// x is a register free to overwrite (a slot above the result).
	__attribute__((always_inline)) void arith(uint8_t opcode, const Loc& x, const Loc& y, const Loc& out, bool commutes, bool x_dead = false) {
		const int w = out.reg ? out.x : kScratch;
		if (x_dead && x.reg && !(y.reg && y.x == x.x)) {
			sse(0xF2, opcode, x.x, y);
			move(out, x);
		} else if (x.reg && x.x == w) {
			sse(0xF2, opcode, w, y);
		} else if (y.reg && y.x == w) {
			if (commutes) {
				sse(0xF2, opcode, w, x);
			} else {
				move(xmm(kScratch2), x);
				sse(0xF2, opcode, kScratch2, y);
				movapd(w, kScratch2);
			}
		} else {
			move(xmm(w), x);
			sse(0xF2, opcode, w, y);
		}
		if (!out.reg) move(out, xmm(w));
	}
	// Slot s = fn(a, b) (fn: add, sub, mul, div, max, min, fmod); bk: b's
	// value when it is a constant, so that a guard on it is decided here.
	// a_dead: a is a register slot above s, free to overwrite.
	__attribute__((always_inline)) void binary(int fn, const Loc& a, const Loc& b, int s, const double* bk, bool a_dead = false) {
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
				const size_t tiny = jump_if_tiny(b);
				arith(0x5E, a, b, out, false, a_dead);
				const size_t done = jump();
				patch(tiny, pos_);
				move(out, constant(1.0));
				patch(done, pos_);
			}
			break;
		case 4: arith(0x5F, b, a, out, false); break;  // maxsd b, a: b > a ? b : a
		case 5: arith(0x5D, b, a, out, false); break;  // minsd b, a: b < a ? b : a
		default:                                       // fmod behind GP_FMOD's guard
			if (bk && std::fabs(*bk) < 1e-6) {
				move(out, a);
				break;
			}
			move(xmm(kScratch), a);
			move(xmm(kScratch2), b);
			{
				const size_t tiny = bk ? 0 : jump_if_tiny(xmm(kScratch2));
				spill(s);
				movapd(0, kScratch);
				movapd(1, kScratch2);
				call(reinterpret_cast<const void*>(Binary(std::fmod)));
				movapd(kScratch, 0);
				reload(s);
				if (!bk) patch(tiny, pos_);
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
