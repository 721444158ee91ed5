// Machine code as the emitters of lib/gp/jit.cc (one lane) and
// lib/gp/jit_lanes.cc (two) write it: bytes at buf_[pos_] in a vector made
// big enough beforehand (room), not a push_back a byte, since emitting is
// part of every individual's cost; the rel32 fields of jumps; calls.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <vector>

namespace gp {

class CodeWriter {
protected:
	// Writes at code[at] on; code is made bigger as needed, never smaller.
	CodeWriter(std::vector<uint8_t>& code, size_t at) : code_(code), pos_(at) {}

	std::vector<uint8_t>& code_;
	uint8_t* buf_ = nullptr;
	size_t pos_;

	// Room for n more bytes at pos_ (every writer below needs it first).
	void room(size_t n) {
		if (pos_ + n > code_.size()) code_.resize(std::max(2 * code_.size(), pos_ + n));
		buf_ = code_.data();
	}
	void byte(uint8_t b) { buf_[pos_++] = b; }
	void bytes(std::initializer_list<uint8_t> bs) {
		uint8_t* const p = buf_ + pos_;
		size_t k = 0;
		for (uint8_t b : bs) p[k++] = b;
		pos_ += k;
	}
	void u32(uint32_t v) { std::memcpy(buf_ + pos_, &v, 4), pos_ += 4; }
	void u64(uint64_t v) { std::memcpy(buf_ + pos_, &v, 8), pos_ += 8; }
	// A rel32 at pos, relative to pos + 4 (the end of its instruction where
	// the rel32 is the last field), to reach offset to.
	void patch(size_t pos, size_t to) {
		int32_t rel = int32_t(int64_t(to) - int64_t(pos + 4));
		std::memcpy(&buf_[pos], &rel, 4);
	}
	// A jump on condition cc, or always, to a place patched later: returns
	// its rel32's position.
	size_t jcc(uint8_t cc) {
		bytes({0x0F, uint8_t(0x80 | cc)});
		size_t pos = pos_;
		u32(0);
		return pos;
	}
	size_t jump() {
		byte(0xE9);
		size_t pos = pos_;
		u32(0);
		return pos;
	}
	void call(const void* fn) {
		uint64_t a = uint64_t(reinterpret_cast<uintptr_t>(fn));
		bytes({0x48, 0xB8});  // mov rax, imm64
		u64(a);
		bytes({0xFF, 0xD0});  // call rax
	}
};

}  // namespace gp
