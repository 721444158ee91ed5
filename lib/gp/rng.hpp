// Portable random numbers: the same draws on every machine and library.
// Every stream is keyed by (seed, generation, individual id, purpose), so a
// draw never depends on the position of a record in a stream or on threads.
#pragma once
#include <cmath>
#include <cstdint>
#include <string_view>

namespace gp {

inline uint64_t splitmix64(uint64_t& x) {
	uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

// FNV-1a, to fold names into keys.
inline uint64_t hash_string(std::string_view s) {
	uint64_t h = 0xcbf29ce484222325ULL;
	for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
	return h;
}

inline uint64_t mix_key(uint64_t a, uint64_t b) {
	uint64_t x = a ^ (b + 0x9e3779b97f4a7c15ULL + (a << 6) + (a >> 2));
	return splitmix64(x);
}

// xoshiro256** seeded through splitmix64.
class Rng {
public:
	explicit Rng(uint64_t key) {
		for (auto& w : s_) w = splitmix64(key);
	}
	Rng(uint64_t seed, int64_t generation, std::string_view id, std::string_view purpose)
	    : Rng(mix_key(mix_key(mix_key(seed, uint64_t(generation)), hash_string(id)), hash_string(purpose))) {}

	uint64_t next() {
		uint64_t r = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
		s_[2] ^= s_[0], s_[3] ^= s_[1], s_[1] ^= s_[2], s_[0] ^= s_[3];
		s_[2] ^= t, s_[3] = rotl(s_[3], 45);
		return r;
	}
	// Uniform in [0, 1).
	double uniform() { return double(next() >> 11) * 0x1.0p-53; }
	// Uniform integer in [0, n), unbiased (rejection).
	uint64_t below(uint64_t n) {
		if (n <= 1) return 0;
		uint64_t limit = -n % n;  // 2^64 mod n
		for (;;) {
			uint64_t r = next();
			if (r >= limit) return r % n;
		}
	}
	bool chance(double p) { return uniform() < p; }
	// Normal deviate by Box-Muller (one of the pair, for simplicity).
	double normal(double mean, double dev) {
		double u1 = 1.0 - uniform(), u2 = uniform();
		return mean + dev * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
	}

private:
	static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
	uint64_t s_[4];
};

}  // namespace gp
