// Common subexpression elimination for compiled trees (gp::compile): a
// subtree that occurs more than once is computed once into a local slot,
// bound by a let, and read back where it occurred.  Crossover copies
// subtrees, so evolved controllers repeat many (an oscillator's sin among
// them); each copy would otherwise cost its full evaluation every step.
#pragma once
#include "gp/tree.hpp"

namespace gp {

// Rewrites t, a pure folded tree (no Set node; fold_constants' output), so
// that each repeated subtree with a call in it (sin, cos, fmod: a repeated
// subtree of arithmetic alone saves too little to be worth looking for) is
// evaluated once: returns false, t untouched, when there is none.  Every
// value is the same to the bit (only pure, total subtrees with no Local,
// Store, Let or plug-in call are shared, and each op is a function of its
// inputs alone); what changes is how many nodes run.  A subtree is bound
// where the tree would evaluate it anyway: at the start of the tree, or of
// the Iflz branch, in which it occurs outside any further branch, and its
// copies in that branch's nested branches read it too; copies that only
// occur in branches of which at most one runs stay as they are (hoisting
// them would run them on paths that do not need them).  Each binding has its
// own slot, above t.locals, read only in its let's body (as
// NodeSet::expand's), which the two-lane code needs.
bool share_subtrees(Tree& t);

}  // namespace gp
