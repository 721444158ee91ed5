// Population-level steps: initialise, select, breed, and stats lines.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "gp/config.hpp"
#include "gp/individual.hpp"
#include "gp/problem.hpp"

namespace gp {

// Generation 1: ramped half-and-half by node count, or partly from samples
// (initRecombinationFraction and initMutationFraction of the population).
// With seeds (the records of initSeed) the first initSeedFraction of the
// population are copies of them in turn: the first copy of each as it is
// (op seed), the others with initSeedConstants of their constants moved by
// constMutationDeviation (op climb); the rest as above.
std::vector<Individual> init_population(const Problem& p, const Config& cfg, const std::vector<Individual>* samples,
                                        const std::vector<Individual>* seeds = nullptr);
// The records initSeed names, checked against the problem (read_records),
// or none when initSeedFraction is 0.  Throws at the key for a file that
// is not found, at the file for one without records.
std::vector<Individual> seed_records(const Problem& p, const Config& cfg);

// Tournament selection with replacement, within each group, of as many
// parents as the group has members.  Slot k's draws are keyed by the id of
// the child it will become in generation next_gen.
std::vector<Individual> tournament_select(const std::vector<Individual>& scored, const Config& cfg, int next_gen);
// The same winners, in the same order, as pointers into scored.
std::vector<const Individual*> tournament_winners(const std::vector<Individual>& scored, const Config& cfg, int next_gen);
// The same, given best_first(scored): one ranking for a generation's
// stats lines, table and tournaments.
std::vector<const Individual*> tournament_winners(const std::vector<Individual>& scored, const std::vector<size_t>& order,
                                                  const Config& cfg, int next_gen);
// The indices of pop best first (fitter), ids the same ordered by index.
std::vector<size_t> best_first(const std::vector<Individual>& pop);

// Breeds generation next_gen from selected parents: crossover
// (recombinationFraction), mutation (mutationFraction), copies for the rest.
std::vector<Individual> breed(const std::vector<Individual>& parents, const Problem& p, const Config& cfg, int next_gen);
// The same children, in the same order, from parents given as pointers (a
// parent chosen many times held once), each handed to `each` as it is made
// and not kept: a large generation is never held whole.
void breed(const std::vector<const Individual*>& parents, const Problem& p, const Config& cfg, int next_gen,
           const std::function<void(Individual&&)>& each);

// Island groups: every groupGenerations generations the groups are merged,
// and the ranked population is dealt out again so each group gets its share
// of the best.  Returns the population with its new groups (unchanged when
// this is not a merging generation or there is one group).  With
// migrants N above 0 the groups are not merged: the N best of each group,
// copied, replace the N worst of the next group (the last group's go to
// the first).
std::vector<Individual> regroup(const std::vector<Individual>& scored, const Config& cfg, int gen);
// Whether generation gen is one that merges and deals out the groups again.
bool regroups(const Config& cfg, int gen);
// The cycle a generation belongs to (1 for a single group).
int cycle_of(const Config& cfg, int gen);

// Deterministic crowding, first half: random pairs of the population (within
// groups) each make two children by crossover, then mutation with
// probability mutationFraction.  Children of pair m are ids 2m and 2m+1.
std::vector<Individual> crowd_children(const std::vector<Individual>& pop, const Problem& p, const Config& cfg,
                                       int next_gen);
// Second half: each scored child is matched to one of its two parents so the
// total distance between term vectors is smallest; the fitter of each match
// survives into generation `gen`, in the child's place.
std::vector<Individual> crowd_replace(const std::vector<Individual>& parents, const std::vector<Individual>& children,
                                      int gen);
// Euclidean distance between two term vectors.
double term_distance(const Individual& a, const Individual& b);

// Sorted best first (fitter), so order never depends on the input's order.
std::vector<Individual> ranked(std::vector<Individual> pop);

// Stats lines: the header (when header is true), then one Penalty line per
// individual, ranked within its group.
std::string stats_lines(const std::vector<Individual>& pop, const std::vector<std::string>& terms, int cycle,
                        bool header);

// Stats lines, the thesis's other heading: the header "Stats cycle group
// generation rank steps failed fitness" (when header is true), then one line
// per individual in the order of its Penalty line, giving the steps it was
// simulated for and 1 when it failed.
std::string measure_lines(const std::vector<Individual>& pop, int cycle, bool header);
// stats_lines(pop, ...) + measure_lines(pop, ...), the population ranked once.
std::string penalty_and_stats_lines(const std::vector<Individual>& pop, const std::vector<std::string>& terms,
                                    int cycle, bool header);
// The same, given best_first(pop).
std::string penalty_and_stats_lines(const std::vector<Individual>& pop, const std::vector<size_t>& order,
                                    const std::vector<std::string>& terms, int cycle, bool header);

// Checks every record is scored and has the problem's terms, in order.
void check_scored(const std::vector<Individual>& pop, const std::vector<std::string>& terms, const std::string& source);

}  // namespace gp
