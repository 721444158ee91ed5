// Programs as machine code (lib/gp/jit.cc) give exactly the interpreter's
// values: random trees of every instruction code, inputs at every kind of
// displacement, stacks deeper than the registers, nested Iflz, locals of
// defined nodes, inputs that make NaN, infinities, signed zeros, denormals
// and divisors about 1e-6; and where no native code is made (forced off,
// side effects, plug-in calls) the programs run interpreted.  The forms relax gives random trees' jumps are pinned.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <string>

#include "gp/jit.hpp"
#include "gp/nodes.hpp"
#include "gp/ops.hpp"
#include "gp/program.hpp"
#include "gp/program_codes.hpp"
#include "gp/tree.hpp"
#include "jit_fixture.hpp"

namespace {

// Compiles p alone; returns whether it got native code.
bool jit_one(gp::Jit& jit, std::vector<gp::Program>& one) {
	jit.compile({&one});
	return one[0].native != nullptr;
}

// Runs p natively and interpreted on in, one lane and two; false on a difference.
::testing::AssertionResult agrees(const gp::Program& p, const double* in0, const double* in1) {
	gp::Program interpreted = p;
	interpreted.native = nullptr;
	const double want0 = gp::run(interpreted, in0, nullptr), want1 = gp::run(interpreted, in1, nullptr);
	const double got = gp::run(p, in0, nullptr);
	double v[2];
	gp::run2(p, in0, in1, nullptr, v);
	if (same_double(got, want0) && same_double(v[0], want0) && same_double(v[1], want1))
		return ::testing::AssertionSuccess();
	char buf[200];
	std::snprintf(buf, sizeof buf, "native %a, %a %a; interpreted %a, %a", got, v[0], v[1], want0, want1);
	return ::testing::AssertionFailure() << buf;
}

TEST(Jit, RandomTreesOfEveryCodeMatchTheInterpreterBitForBit) {
	ASSERT_TRUE(gp::jit_enabled()) << "tests run where native code is made (x86-64, GP_JIT unset)";
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	std::set<int> codes;
	long compared = 0;
	int with_locals = 0, deeper_than_registers = 0;
	for (int i = 0; i < 3000; i++) {
		gp::Rng rng(21, 1, std::to_string(i), "jit");
		const int limit = 10 + int(i % 7) * 40;
		gp::Tree t = i % 2 ? gp::full_tree(set, rng, limit) : gp::grow_tree(set, rng, limit);
		if (i % 5 == 4) {
			// A spine of random functions, each on the one below as its first
			// input (evaluated last) and a small random tree: a deep stack.
			std::string text;
			set.write(text, t);
			const char* fs[] = {"+", "-", "*", "/", "max", "min", "fmod", "pick", "ratio"};
			for (int level = int(rng.below(50)); level >= 0; level--) {
				std::string small;
				set.write(small, gp::grow_tree(set, rng, 6));
				const char* f = fs[rng.below(9)];
				text = rng.chance(0.2) ? "(iflz " + small + " " + text + " (sin " + small + "))"
				                       : std::string("(") + f + " " + text + " (cos " + small + "))";
			}
			t = parse(set, text);
		}
		std::vector<gp::Program> one{gp::compile(t, set)};
		const gp::Program& p = one[0];
		if (p.code.empty()) continue;  // a constant: no program to run
		ASSERT_TRUE(jit_one(jit, one)) << "tree " << i;
		for (const gp::Instruction& ins : p.code) codes.insert(ins.code);
		with_locals += p.locals > 0;
		deeper_than_registers += p.depth > 14;
		gp::Rng pick(21, 2, std::to_string(i), "inputs");
		for (int k = 0; k < 12; k++) {
			double in0[4], in1[4];
			for (int j = 0; j < 4; j++) {
				// Mostly plain values, so both sides of each Iflz run, with the odd ones among them.
				in0[j] = pick.uniform() < 0.3 ? kOdd[pick.below(kOddCount)] : 4 * pick.uniform() - 2;
				in1[j] = pick.uniform() < 0.3 ? kOdd[pick.below(kOddCount)] : 4 * pick.uniform() - 2;
			}
			ASSERT_TRUE(agrees(p, in0, in1)) << "tree " << i << " input set " << k;
			compared++;
		}
	}
	EXPECT_GT(compared, 30000);
	EXPECT_GT(with_locals, 100);
	EXPECT_GT(deeper_than_registers, 0);
	expect_every_code(codes);
}

TEST(Jit, EveryFunctionOnEveryPairOfOddValues) {
	// Each binary function in each form (stack, fused constant, input or
	// local, two leaves), constants among them that decide a guard when
	// compiling, on every pair of odd values.
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	int programs = 0;
	for (const std::string& text : binary_forms()) {
		gp::Tree t = parse(set, text);
		std::vector<gp::Program> one{gp::compile(t, set)};
		if (one[0].code.empty()) continue;
		ASSERT_TRUE(jit_one(jit, one)) << text;
		programs++;
		for (double x : kOdd)
			for (double y : kOdd) {
				double in0[4] = {x, y, 0.25, 0}, in1[4] = {y, x, 0.5, 0.125};
				ASSERT_TRUE(agrees(one[0], in0, in1)) << text << " x " << x << " y " << y;
			}
	}
	EXPECT_GE(programs, 7 * 15);
}

TEST(Jit, InputsAtEveryKindOfDisplacement) {
	// An operand's bytes come from tables for the first 256 slots and are
	// worked out past them: random trees whose inputs read slots about
	// each edge (no displacement, 8 bits, 32 bits, the tables' end), each
	// slot a value of its own, so that a wrong displacement shows.
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	const uint16_t slots[] = {0, 1, 15, 16, 17, 31, 32, 127, 128, 255, 256, 257, 511, 512, 1000, 4095};
	std::vector<double> in0(4096), in1(4096);
	for (size_t i = 0; i < in0.size(); i++) in0[i] = 0.5 + double(i) / 1024, in1[i] = kOdd[i % kOddCount];
	std::set<int> codes;
	for (int i = 0; i < 400; i++) {
		gp::Rng rng(21, 5, std::to_string(i), "slots");
		gp::Tree t = set.expand(i % 2 ? gp::full_tree(set, rng, 10 + i % 60) : gp::grow_tree(set, rng, 10 + i % 60));
		for (gp::Node& n : t.nodes)
			if (n.op == gp::Op::Input) n.index = slots[rng.below(sizeof slots / sizeof slots[0])];
		std::vector<gp::Program> one{gp::compile(t)};
		if (one[0].code.empty()) continue;
		ASSERT_TRUE(jit_one(jit, one)) << "tree " << i;
		for (const gp::Instruction& ins : one[0].code) codes.insert(ins.code);
		ASSERT_TRUE(agrees(one[0], in0.data(), in1.data())) << "tree " << i;
		ASSERT_TRUE(agrees(one[0], in1.data(), in0.data())) << "tree " << i;
	}
	for (int c : {gp::codes::push_input, gp::codes::op_branch_i})
		EXPECT_TRUE(codes.count(c)) << "no tree read an input with code " << c;
	// Each form of a binary function that reads an input (program_codes.hpp).
	for (int form : {2, 4, 7, 8, 9}) {
		bool seen = false;
		for (int c : codes) seen |= c >= gp::codes::op_add && (c - gp::codes::op_add) % 10 == form;
		EXPECT_TRUE(seen) << "no tree read an input in form " << form;
	}
}

TEST(Jit, StacksDeeperThanTheRegistersAndCallsAtEveryDepth) {
	// Depths past the 14 register slots into memory (nested_levels).
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	for (int n : {3, 13, 14, 15, 16, 40, 300}) {
		const std::string text = nested_levels(n);
		// Shared, the stack stays shallow: the deep stack is the program
		// compiled without sharing.
		for (bool share : {false, true}) {
			std::vector<gp::Program> one{gp::compile(set.expand(parse(set, text)), share)};
			ASSERT_TRUE(jit_one(jit, one)) << n;
			if (n >= 40 && !share) {
				EXPECT_GT(one[0].depth, 14u) << n;
			}
			for (int j = 0; j < kOddCount; j++)
				for (double y : {-0.75, 0.5, 3.0, kOdd[(j * 7) % kOddCount]}) {
					double in0[4] = {kOdd[j], y, 0.3, 0.1}, in1[4] = {y, -kOdd[j], 0.6, 0.2};
					ASSERT_TRUE(agrees(one[0], in0, in1)) << "depth " << n << " x " << kOdd[j] << " y " << y;
				}
		}
	}
}

TEST(Jit, CodeTheSameWhateverDepthTheProgramClaims) {
	// The emitter makes its slots' operands as deep as Program::depth says
	// at once, and the rest as the stack reaches them: a depth too small (or
	// too big) changes no byte.
	gp::NodeSet set = jit_set();
	for (int n : {3, 15, 40, 300}) {
		gp::Program p = gp::compile(set.expand(parse(set, nested_levels(n))), false);
		std::vector<uint8_t> want, got;
		ASSERT_TRUE(gp::jit_emit(p, want)) << n;
		const size_t depth = p.depth;
		for (size_t claimed : {size_t(0), size_t(1), depth / 2, depth + 7}) {
			p.depth = claimed;
			got.clear();
			ASSERT_TRUE(gp::jit_emit(p, got)) << n << " claimed " << claimed;
			EXPECT_EQ(got, want) << n << " claimed " << claimed;
		}
	}
}

TEST(Jit, NestedIflzTakesEachPath) {
	gp::NodeSet set = jit_set();
	gp::Tree t = parse(set, "(+ (iflz x (iflz y (* x y) (- x y)) (iflz (- y x) (sin x) (iflz y (max x y) 2)))"
	                        " (iflz y 2 (iflz (cos x) (/ x y) (iflz x y (fmod y x)))))");
	gp::Jit jit;
	std::vector<gp::Program> one{gp::compile(t, set)};
	ASSERT_TRUE(jit_one(jit, one));
	for (double x : kOdd)
		for (double y : kOdd) {
			double in0[4] = {x, y, 0, 0}, in1[4] = {-y, x, 0, 0};
			ASSERT_TRUE(agrees(one[0], in0, in1)) << "x " << x << " y " << y;
			EXPECT_TRUE(same_double(gp::run(one[0], in0, nullptr), gp::evaluate(t, in0, nullptr)));
		}
}

TEST(Jit, JumpsOfEveryReachShortAndLong) {
	// A branch over n levels and guarded divisions at every level, for n
	// from none to past the 127 bytes a short jump reaches: the jumps of
	// Iflz, to the divisions' stubs after the epilogue and back, of each
	// length about where short and long forms meet.
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	std::string level = "y";
	size_t smallest = SIZE_MAX, largest = 0;
	for (int n = 0; n < 48; n++) {
		for (const std::string& text : {"(iflz x " + level + " (/ y x))", "(/ (iflz (- x y) " + level + " x) (iflz y x (* x y)))",
		                                "(iflz (/ x y) (max x y) " + level + ")"}) {
			std::vector<gp::Program> one{gp::compile(parse(set, text), set)};
			ASSERT_TRUE(jit_one(jit, one)) << text;
			std::vector<uint8_t> code;
			ASSERT_TRUE(gp::jit_emit(one[0], code));
			smallest = std::min(smallest, code.size()), largest = std::max(largest, code.size());
			for (double x : kOdd)
				for (double y : kOdd) {
					double in0[4] = {x, y, 0.25, 0}, in1[4] = {y, x, 0.5, 0.125};
					ASSERT_TRUE(agrees(one[0], in0, in1)) << text << " x " << x << " y " << y;
				}
		}
		level = "(- (/ " + level + " y) (/ x (+ y " + std::to_string(n) + ")))";
	}
	EXPECT_LT(smallest, size_t(128));
	EXPECT_GT(largest, size_t(1000));
}

TEST(Jit, JumpFormsOfRandomTreesAsPinned) {
	// Which jumps are short is relax's choice (two passes, each jump short
	// where it fits as the passes before left the others): the size of each
	// random tree's code, folded in order into one hash, as main made it
	// before relax's first pass was made to skip the second where it could
	// change nothing.  Sizes, not bytes: the calls hold the addresses of sin,
	// cos and fmod, which move from run to run.
	gp::NodeSet set = jit_set();
	uint64_t hash = 14695981039346656037u;
	size_t bytes = 0;
	for (int i = 0; i < 2000; i++) {
		gp::Rng rng(21, 3, std::to_string(i), "jumps");
		const int limit = 10 + int(i % 9) * 30;
		const gp::Tree t = i % 2 ? gp::full_tree(set, rng, limit) : gp::grow_tree(set, rng, limit);
		std::vector<uint8_t> code;
		if (!gp::jit_emit(gp::compile(t, set), code)) continue;  // a constant, or nothing made
		for (size_t v = code.size(), k = 0; k < 4; k++, v >>= 8) hash = (hash ^ (v & 0xFF)) * 1099511628211u;
		bytes += code.size();
	}
	EXPECT_EQ(bytes, size_t(6572824));
	EXPECT_EQ(hash, uint64_t(2672884499867141933u));
}

TEST(Jit, IflzZeroRemadeWhereAnyWayInClobberedIt) {
	// The zero Iflz compares against is kept in a register from compare to
	// compare, and made again after calls and fmod (whose divisor is put in
	// that register): compares after joins where one way in called fmod or
	// sin and the other did not, and after jumps of either kind.
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	for (const char* text : {"(iflz (iflz x (fmod y x) y) (iflz y 1 2) 3)", "(iflz (iflz x y (fmod y x)) (iflz y 1 2) 3)",
	                         "(iflz (+ (iflz x (fmod y x) y) (iflz y (sin x) 2)) (iflz (fmod x y) x y) (iflz x y (fmod y x)))",
	                         "(* (iflz y (fmod x y) (iflz x y 2)) (iflz (- x y) (iflz y x 3) (fmod y 0.5)))",
	                         "(iflz (fmod x y) (iflz (cos y) x y) (iflz (fmod y x) (sin x) (iflz x 1 y)))"}) {
		std::vector<gp::Program> one{gp::compile(parse(set, text), set)};
		ASSERT_TRUE(jit_one(jit, one)) << text;
		for (double x : kOdd)
			for (double y : kOdd) {
				double in0[4] = {x, y, 0.25, 0}, in1[4] = {-y, x, 0.5, 0.125};
				ASSERT_TRUE(agrees(one[0], in0, in1)) << text << " x " << x << " y " << y;
			}
	}
}

TEST(Jit, DivisionsAndBranchesTakeFewBytes) {
	// The code that runs every step is fetched again every step (the
	// simulation's step evicts it): a guarded division is the guard and
	// divsd, its 1.0 out of line; Iflz's zero and the guard's bound stay in
	// registers; jumps are short where they reach.  Bounds of code, stubs
	// and pool together, which code with the 1.0 and the bound inline at
	// every division and rel32 jumps passed (304 bytes each).
	gp::NodeSet set = jit_set();
	const std::pair<const char*, size_t> cases[] = {
	    {"(/ (/ (/ (/ x (- y x)) (+ x y)) (* x y)) (- x (* y y)))", 256},
	    {"(iflz x (/ y (- x y)) (iflz y (/ x (+ y x)) (iflz (- x y) (* x y) (/ y x))))", 256},
	};
	for (const auto& [text, bound] : cases) {
		std::vector<uint8_t> code;
		ASSERT_TRUE(gp::jit_emit(gp::compile(parse(set, text), set), code)) << text;
		EXPECT_LE(code.size(), bound) << text;
	}
}

TEST(Jit, ReusedAcrossCompilesAndListsOfPrograms) {
	// One Jit through growing and shrinking sets of programs in two lists
	// (as a blend's two sets), its memory grown and rewritten many times
	// over: every program of the last compile runs as interpreted, whatever
	// the memory held before.
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	size_t bytes = 0;
	for (int round = 0; round < 150; round++) {
		std::vector<gp::Program> a, b;
		const int count = 1 + round % 9, limit = 20 + 25 * (round % 5);
		for (int k = 0; k < count; k++) {
			gp::Rng rng(22, round, std::to_string(k), "reuse");
			a.push_back(gp::compile(gp::grow_tree(set, rng, limit), set));
			b.push_back(gp::compile(gp::full_tree(set, rng, limit * 2), set));
		}
		jit.compile({&a, &b});
		std::vector<uint8_t> code;
		for (const auto* list : {&a, &b})
			for (const gp::Program& p : *list) gp::jit_emit(p, code);
		bytes += code.size();
		for (const auto* list : {&a, &b})
			for (const gp::Program& p : *list) {
				if (p.code.empty()) continue;
				ASSERT_NE(p.native, nullptr);
				double in0[4] = {0.3 * round, -0.7, 0.2, 0.05}, in1[4] = {1.1, 0.4 - round, 0.9, 0.5};
				ASSERT_TRUE(agrees(p, in0, in1)) << "round " << round;
			}
	}
	EXPECT_GT(bytes, size_t(1) << 20);
}

TEST(Jit, EachProgramsCodeIsJitEmitsBytesWhateverWasCompiledBefore) {
	// The code is written into the executable memory itself, kept from
	// compile to compile and never cleared: after large sets, smaller ones,
	// each program's machine code is exactly what jit_emit (or, for a
	// paired one, jit_emit_lanes) makes of it alone, padding and pool
	// included.
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	int paired = 0;
	for (int round = 0; round < 40; round++) {
		std::vector<gp::Program> a;
		const int count = 1 + (39 - round) % 7, limit = 10 + 15 * ((round * 7) % 5);
		for (int k = 0; k < count; k++) {
			gp::Rng rng(23, round, std::to_string(k), "bytes");
			a.push_back(gp::compile(gp::full_tree(set, rng, limit), set));
			a.back().paired = (round + k) % 3 == 0;
		}
		jit.compile({&a});
		for (const gp::Program& p : a) {
			std::vector<uint8_t> code;
			if (p.paired) {
				if (!gp::jit_emit_lanes(p, code)) {
					EXPECT_EQ(p.native2, nullptr);
					continue;
				}
				ASSERT_NE(p.native2, nullptr);
				ASSERT_EQ(std::memcmp(reinterpret_cast<const void*>(p.native2), code.data(), code.size()), 0) << "round " << round;
				paired++;
				continue;
			}
			if (!gp::jit_emit(p, code)) {
				EXPECT_EQ(p.native, nullptr);
				continue;
			}
			ASSERT_NE(p.native, nullptr);
			ASSERT_EQ(std::memcmp(reinterpret_cast<const void*>(p.native), code.data(), code.size()), 0) << "round " << round;
			// jit_emit appends: the same bytes after others (its pool
			// aligned where it lands, so after a multiple of 8).
			std::vector<uint8_t> after(40, 0x90);
			ASSERT_TRUE(gp::jit_emit(p, after));
			ASSERT_EQ(after.size(), 40 + code.size());
			ASSERT_EQ(std::memcmp(after.data() + 40, code.data(), code.size()), 0);
		}
	}
	EXPECT_GT(paired, 20);
}

// The permissions of the mapping /proc/self/maps shows at p ("r-x", ...), or "".
std::string permissions(const void* p) {
	const uintptr_t at = reinterpret_cast<uintptr_t>(p);
	std::ifstream maps("/proc/self/maps");
	std::string line;
	while (std::getline(maps, line)) {
		unsigned long lo, hi;
		char perms[5] = {0};
		if (std::sscanf(line.c_str(), "%lx-%lx %4s", &lo, &hi, perms) != 3) continue;
		if (at >= lo && at < hi) return std::string(perms).substr(0, 3);
	}
	return "";
}

TEST(Jit, CodeIsNeverWritableAndExecutableAtOnce) {
	gp::NodeSet set = jit_set();
	for (gp::Jit::Memory memory : {gp::Jit::Memory::two_views, gp::Jit::Memory::protect}) {
		gp::Jit jit(memory);
		std::vector<gp::Program> one{gp::compile(parse(set, "(+ (sin x) (* x y))"), set)};
		ASSERT_TRUE(jit_one(jit, one));
		EXPECT_EQ(permissions(reinterpret_cast<const void*>(one[0].native)), "r-x");
		if (jit.two_views()) {
			EXPECT_EQ(permissions(jit.writable(reinterpret_cast<const void*>(one[0].native))), "rw-");
		}
	}
}

TEST(Jit, TwoViewsOfTheSamePagesWithoutAChangeOfProtection) {
	// The code is copied in through a read+write view and runs through a
	// read+execute view of the same pages, which never changes protection:
	// a byte written through the one is read through the other at once.
	gp::NodeSet set = jit_set();
	gp::Jit jit;
	std::vector<gp::Program> one{gp::compile(parse(set, "(+ (sin x) (* x y))"), set)};
	ASSERT_TRUE(jit_one(jit, one));
	ASSERT_TRUE(jit.two_views()) << "memory files mapped executable are allowed here";
	const uint8_t* code = reinterpret_cast<const uint8_t*>(one[0].native);
	uint8_t* w = const_cast<uint8_t*>(jit.writable(code));
	ASSERT_NE(w, nullptr);
	ASSERT_NE(static_cast<const void*>(w), static_cast<const void*>(code));
	std::vector<uint8_t> want;
	ASSERT_TRUE(gp::jit_emit(one[0], want));
	EXPECT_EQ(std::memcmp(w, code, want.size()), 0);
	EXPECT_EQ(std::memcmp(code, want.data(), want.size()), 0);
	const uint8_t first = w[0];
	w[0] = uint8_t(first ^ 0xFF);
	EXPECT_EQ(code[0], uint8_t(first ^ 0xFF));
	w[0] = first;
	// New code written the same way runs at once, through the same view.
	double in[4] = {0.5, -2, 0, 0};
	for (const char* text : {"(- x (cos y))", "(max (* x x) (fmod y x))", "(iflz x (sin y) (/ y x))"}) {
		std::vector<gp::Program> next{gp::compile(parse(set, text), set)};
		ASSERT_TRUE(jit_one(jit, next));
		EXPECT_EQ(reinterpret_cast<const void*>(next[0].native), static_cast<const void*>(code)) << text;
		EXPECT_TRUE(agrees(next[0], in, in)) << text;
	}
	// A fresh view per growth: a set of programs bigger than the pages mapped.
	std::vector<gp::Program> many;
	for (int k = 0; k < 200; k++) {
		gp::Rng rng(24, k, "many", "views");
		many.push_back(gp::compile(gp::full_tree(set, rng, 150), set));
	}
	jit.compile({&many});
	EXPECT_TRUE(jit.two_views());
	for (const gp::Program& p : many)
		if (p.native) {
			EXPECT_EQ(permissions(reinterpret_cast<const void*>(p.native)), "r-x");
			ASSERT_TRUE(agrees(p, in, in));
		}
}

TEST(Jit, OneViewWhoseProtectionChangesWhereTwoAreNotWanted) {
	// The fallback where two views are refused: the same code, in one view.
	gp::NodeSet set = jit_set();
	gp::Jit jit(gp::Jit::Memory::protect), two;
	double in0[4] = {0.25, 3, 0, 0}, in1[4] = {-1, 0.5, 0, 0};
	for (int round = 0; round < 20; round++) {
		std::vector<gp::Program> a, b;
		for (int k = 0; k < 1 + round % 5; k++) {
			gp::Rng rng(25, round, std::to_string(k), "protect");
			a.push_back(gp::compile(gp::grow_tree(set, rng, 30 + 20 * k), set));
		}
		b = a;
		jit.compile({&a});
		two.compile({&b});
		EXPECT_FALSE(jit.two_views());
		for (size_t k = 0; k < a.size(); k++) {
			if (a[k].code.empty()) continue;
			ASSERT_NE(a[k].native, nullptr);
			EXPECT_EQ(jit.writable(reinterpret_cast<const void*>(a[k].native)), nullptr);
			std::vector<uint8_t> want;
			ASSERT_TRUE(gp::jit_emit(a[k], want));
			EXPECT_EQ(std::memcmp(reinterpret_cast<const void*>(a[k].native), reinterpret_cast<const void*>(b[k].native), want.size()), 0);
			ASSERT_TRUE(agrees(a[k], in0, in1));
		}
	}
}

TEST(Jit, InterpretsWhereNoNativeCodeIsMade) {
	gp::NodeSet set = jit_set();
	set.add_set("Set", "set", "a", 0);
	std::vector<gp::Program> list{gp::compile(parse(set, "(+ (sin x) (* x y))"), set),
	                              gp::compile(parse(set, "(+ (set a x) y)"), set)};
	// A plug-in's call: (native x) of a function of one argument, no sensors.
	gp::Tree native;
	native.nodes.push_back(gp::Node{gp::Op::Native, 1, 0, 0, 0});
	double (*twice)(const double*, const double*) = [](const double* args, const double*) { return 2 * args[0]; };
	std::memcpy(&native.nodes[0].value, &twice, sizeof twice);
	native.nodes.push_back(gp::Node{gp::Op::Input, 0, 0, 0, 0});
	gp::fix_sizes(native);
	list.push_back(gp::compile(native));
	ASSERT_TRUE(list[2].pure);
	ASSERT_FALSE(list[2].code.empty());
	gp::Jit jit;
	jit.compile({&list});
	EXPECT_NE(list[0].native, nullptr);
	EXPECT_EQ(list[1].native, nullptr);  // side effects: run as the tree
	EXPECT_EQ(list[2].native, nullptr);  // a plug-in call
	double in[4] = {1.5, 2, 0, 0}, act[1] = {0};
	EXPECT_EQ(gp::run(list[2], in, act), 3);
	EXPECT_EQ(gp::run(list[1], in, act), 3.5);
	EXPECT_EQ(act[0], 1.5);
	// Forced off: nothing compiled, and what an earlier compile made is dropped.
	ASSERT_EQ(setenv("GP_JIT", "0", 1), 0);
	EXPECT_FALSE(gp::jit_enabled());
	jit.compile({&list});
	EXPECT_EQ(list[0].native, nullptr);
	EXPECT_TRUE(same_double(gp::run(list[0], in, act), std::sin(1.5) + 3.0));
	ASSERT_EQ(unsetenv("GP_JIT"), 0);
	EXPECT_TRUE(gp::jit_enabled());
	jit.compile({&list});
	EXPECT_NE(list[0].native, nullptr);
	EXPECT_TRUE(same_double(gp::run(list[0], in, act), std::sin(1.5) + 3.0));
}

}  // namespace
