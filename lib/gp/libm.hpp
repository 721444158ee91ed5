// sin, cos, sincos, atan, atan2, asin, acos and log with the same bits on
// every machine (lib/gp/libm.cc): they replace the C library's in every
// program linked with libgp.  sin2 and cos2 take two arguments at once
// (packed SSE2 on x86-64), each lane the bits of sin or cos of its own,
// and atan2_2 two atan2s (atan2_4 four, atan2_8 eight, atan2_8_avx eight in
// AVX registers); atan2_batch atan2 over many pairs.
#pragma once

#include <cstddef>

namespace gp {
// atan2(y[i], x[i]) into out[i] for i < n, the same bits as atan2 itself.
void atan2_batch(const double* y, const double* x, double* out, size_t n);
// Referenced by code that simulates, so the replacements are always linked.
extern int deterministic_maths;

// Two doubles in one register (lane 0 the low half), as two-lane native
// code (lib/gp/jit_lanes.cc) passes them: in xmm0, returned in xmm0.
typedef double Pair __attribute__((vector_size(16)));
Pair sin2(Pair x);
Pair cos2(Pair x);
// atan2(y[l], x[l]) in each lane l.
Pair atan2_2(Pair y, Pair x);
// atan2_2 of two pairs, out[r] = atan2_2(y[r], x[r]), their chains overlapped.
void atan2_4(const Pair* y, const Pair* x, Pair* out);
// And of four pairs.
void atan2_8(const Pair* y, const Pair* x, Pair* out);

// Whether the CPU (and the system, which must save its registers) has AVX:
// then the *_avx functions may run.
bool have_avx();
// Four doubles in one AVX register, lane 0 the lowest.
typedef double Quad __attribute__((vector_size(32)));
// atan2_8 in two AVX registers: out[r] lane l atan2(y[r][l], x[r][l]), the
// same bits; only where have_avx().
void atan2_8_avx(const Quad* y, const Quad* x, Quad* out);
}  // namespace gp
