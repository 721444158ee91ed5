// Programs as x86-64 machine code (SSE2 scalar, baseline x86-64 only), for
// the step loop of a simulation, where controllers run every step: each
// instruction of a pure Program becomes a few instructions of its own, with
// exactly the interpreter's values (lib/gp/jit.cc says how).  Where native
// code cannot be made (another architecture, executable memory refused, a
// plug-in call in the program, GP_JIT=0 in the environment) the programs
// stay interpreted: the same bits, only slower.
#pragma once
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <utility>
#include <vector>

#include "gp/program.hpp"

namespace gp {

struct JitScratch;

// The executable memory of one user's programs (a CharacterEvaluator's
// controllers): reused from one compile to the next, so that an individual's
// trees cost no mapping of their own and, where the system allows it, no
// system call at all: the same pages mapped twice (a memory file), one view
// read+write that the code is copied into, one read+execute that runs it.
// Where that is refused (or asked against), one view whose protection
// changes twice a compile.  No page is ever writable and executable at once.
class Jit {
public:
	enum class Memory { two_views, protect };
	explicit Jit(Memory memory = Memory::two_views);
	~Jit();
	Jit(const Jit&) = delete;
	Jit& operator=(const Jit&) = delete;
	// Sets the native code of every program in the lists, replacing all that
	// this Jit made before (programs given earlier must not run it again):
	// native, or native2 for a paired program (lib/gp/jit_lanes.cc); a
	// program it cannot compile keeps them null, and runs interpreted.
	void compile(std::initializer_list<std::vector<Program>*> lists);
	// Whether the code is in two views of the same pages (for tests): false
	// before the first compile that made code, and where they were refused.
	bool two_views() const { return writable_ != nullptr; }
	// The writable view of the code at p (for tests), or null.
	const uint8_t* writable(const void* p) const;

private:
	bool map(size_t size);
	void unmap();
	uint8_t* memory_ = nullptr;    // read+execute (with protect: written only between mprotects)
	uint8_t* writable_ = nullptr;  // two views: the same pages, read+write
	size_t size_ = 0;
	bool views_;            // two views still to be tried
	long pid_ = 0;          // the process the views were mapped in (a forked child maps its own)
	bool refused_ = false;  // the system refused executable memory once: interpret from then on
	// The code and the emitter's tables, kept from compile to compile.
	std::unique_ptr<JitScratch> scratch_;
	std::vector<std::pair<Program*, size_t>> made_;  // each program made, and where its code is
};

// Whether native code is made here: x86-64, and GP_JIT not 0.
bool jit_enabled();
// The machine code of one program (position independent, entry at 0), or
// false if it has none (not pure, plug-in calls, too deep).  For tests.
bool jit_emit(const Program& p, std::vector<uint8_t>& out);
// The two-lane machine code of one program (native2's), or false.  For tests.
bool jit_emit_lanes(const Program& p, std::vector<uint8_t>& out);
// How many input slots p reads (one past the highest): the pairs native2
// is given.
size_t lane_inputs(const Program& p);

}  // namespace gp
