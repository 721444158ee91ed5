// The range of values a compiled expression can take, by interval
// arithmetic: how a fitness finds the lowest score an individual that passes
// can get, so that a failed individual scores below every one that passes.
#pragma once
#include "sim/expression.hpp"

namespace sim {

struct Interval {
	double lo, hi;
};

// a * b, with 0 times an infinite bound taken as 0.
double interval_times(double a, double b);

// The values `p` can take at phase factor `phi` in a test of at most
// `max_steps` steps; `tables` holds the reductions it reads.
Interval range_of(const Expr& p, const ExprTables& tables, long max_steps, double phi);

}  // namespace sim
