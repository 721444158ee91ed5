// sin, cos, sincos, atan, atan2, asin, acos and log with the same bits on
// every machine (lib/gp/libm.cc): they replace the C library's in every
// program linked with libgp.
#pragma once

namespace gp {
// Referenced by code that simulates, so the replacements are always linked.
extern int deterministic_maths;
}  // namespace gp
