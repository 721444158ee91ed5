// Population-level steps: initialise, select, breed, and stats lines.
#pragma once
#include <string>
#include <vector>

#include "gp/config.hpp"
#include "gp/individual.hpp"
#include "gp/problem.hpp"

namespace gp {

// Generation 1: ramped half-and-half by node count, or partly from samples
// (initRecombinationFraction and initMutationFraction of the population).
std::vector<Individual> init_population(const Problem& p, const Config& cfg, const std::vector<Individual>* samples);

// Tournament selection with replacement, within each group, of as many
// parents as the group has members.  Slot k's draws are keyed by the id of
// the child it will become in generation next_gen.
std::vector<Individual> tournament_select(const std::vector<Individual>& scored, const Config& cfg, int next_gen);

// Breeds generation next_gen from selected parents: crossover
// (recombinationFraction), mutation (mutationFraction), copies for the rest.
std::vector<Individual> breed(const std::vector<Individual>& parents, const Problem& p, const Config& cfg, int next_gen);

// Sorted best first (fitter), so order never depends on the input's order.
std::vector<Individual> ranked(std::vector<Individual> pop);

// Stats lines: the header (when header is true), then one Penalty line per
// individual, ranked within its group.
std::string stats_lines(const std::vector<Individual>& pop, const std::vector<std::string>& terms, int cycle,
                        bool header);

// Checks every record is scored and has the problem's terms, in order.
void check_scored(const std::vector<Individual>& pop, const std::vector<std::string>& terms, const std::string& source);

}  // namespace gp
