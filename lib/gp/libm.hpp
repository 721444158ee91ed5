// sin, cos, sincos, atan, atan2, asin, acos and log with the same bits on
// every machine (lib/gp/libm.cc): they replace the C library's in every
// program linked with libgp; and atan2 over many pairs at once.
#pragma once

#include <cstddef>

namespace gp {
// atan2(y[i], x[i]) into out[i] for i < n, the same bits as atan2 itself.
void atan2_batch(const double* y, const double* x, double* out, size_t n);
// Referenced by code that simulates, so the replacements are always linked.
extern int deterministic_maths;
}  // namespace gp
