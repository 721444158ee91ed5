// Scores a population with N worker threads.  Each worker owns its own
// Evaluator; results land by index, so the output never depends on N.
#pragma once
#include <functional>
#include <vector>

#include "gp/problem.hpp"

namespace gp {

// Scores every individual in place.  `progress` (may be empty) is called
// from one thread with the number done so far.
void score_population(std::vector<Individual>& pop, const Problem& p, const EvalContext& base, bool use_record_gen,
                      int jobs, const std::function<void(size_t)>& progress);

// Stores a score into the record's fitness and terms.
void apply_score(Individual& ind, const Score& s, const std::vector<std::string>& term_names);

}  // namespace gp
