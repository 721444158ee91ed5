// Tree generation and the genetic operators, all within a node limit.
#pragma once
#include "gp/individual.hpp"
#include "gp/rng.hpp"
#include "gp/tree.hpp"

namespace gp {

// "Grow": pick kinds at random until every branch ends in a terminal,
// never exceeding `limit` nodes.
Tree grow_tree(const NodeSet& set, Rng& rng, int limit);
// "Full" as the thesis defines it: grow, then while below the limit replace a
// random terminal with a function and grow again.
Tree full_tree(const NodeSet& set, Rng& rng, int limit);

// Subtree crossover of a and b in place.  Children never exceed `limit`; when
// no fitting pair of points is found the parents are left unchanged and
// false is returned.
bool crossover(Tree& a, Tree& b, Rng& rng, int limit);

enum class Mutation { Grow, Shrink, Switch, Cycle };
const char* mutation_name(Mutation m);
// Applies one mutation in place; false when it does not apply to this tree.
bool mutate(Tree& t, Mutation m, const NodeSet& set, Rng& rng, int limit);
// Tries the four mutations in random order until one applies; returns the
// one used, or false when none does.
bool mutate_any(Tree& t, const NodeSet& set, Rng& rng, int limit, Mutation* used);

// Crosses one controller name the two individuals share (only controllers of
// the same name recombine), or one ADF body with the same ADF's (within
// the set's adfNodeLimit): an ADF is never split.
bool crossover_individuals(Individual& a, Individual& b, Rng& rng, int limit, const NodeSet& set);
// The children crossover_individuals makes of copies of a and b, with the
// same draws, made without copying the trees that change: ca and cb receive
// a's and b's controllers and ADF bodies (and (ctl ...) text where
// crossover_individuals keeps it), whatever they held before replaced.
bool crossover_children(const Individual& a, const Individual& b, Rng& rng, int limit, const NodeSet& set,
                        Individual& ca, Individual& cb);
// Mutates one controller or ADF body picked at random; the op name is stored in *op.
bool mutate_individual(Individual& ind, const NodeSet& set, Rng& rng, int limit, std::string* op);

// Constant mutation: adds a normal step of deviation `dev` to between one
// and `most` (default four, at most all) of the ephemeral constants of the
// individual's controllers and ADF bodies, picked at random; with `most`
// 0, to every constant, in order.  Nothing else changes.  False when the
// individual has no constant.
bool perturb_constants(Individual& ind, Rng& rng, double dev, size_t most = 4);

// A tree that switches on a clock: (iflz CLOCK A B), CLOCK one of the gait
// clock's terminals ((cycle sin) ...) where the set has them, else
// (osc C1 C2) with two constants; A and B grown (or full) to half of what
// is left of `limit` each.  Without Iflz or a clock, or when the limit
// leaves no room, a plain grown (or full) tree.
Tree clocked_tree(const NodeSet& set, Rng& rng, int limit, bool full);

// A random individual with every named controller grown (or full) to
// `limit`, and the set's ADF bodies to its adfNodeLimit.  Each controller
// is a clocked_tree with probability `clocked` (none when 0, and then no
// draw is made for it).
Individual random_individual(const NodeSet& set, const std::vector<std::string>& controllers, Rng& rng, int limit,
                             bool full, double clocked = 0);

}  // namespace gp
