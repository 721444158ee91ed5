// A run's bookkeeping after each scored generation, as gp-evolve(1) keeps
// it: the generation file, best.sx, the stats lines, the table, the log
// line, the stop test and, last, the checkpoint.  gp-select --serve keeps it
// in one process for a whole run, gp-select --keep for one generation (the
// per-generation path), and gp-select --recover mends best.sx when a run
// resumes.  share/awk/table.awk makes the same table from the stats lines.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "gp/config.hpp"
#include "gp/individual.hpp"
#include "gp/problem.hpp"

namespace gp {

// A number as gawk reads a field ($i + 0): strtod, but "inf" and "nan"
// without a sign are 0 and "+inf", "-inf", "+nan", "-nan" are special.
double awk_number(const std::string& text);
// A number as gawk's printf "%.6g" prints it (infinities "+inf", "-inf").
std::string awk_g6(double v);

// The table.awk header from a Penalty header line, and the row of
// generation g as table.awk makes it from the generation's stats lines:
// for every column after the rank (the terms, then fitness), Max Min Mean
// Median Std over the individuals that did not fail and whose values are
// finite, then Count and Failed.  The individuals are taken in the order
// of their Penalty lines (`order`, best first), as the sums are.
std::string table_header(const std::string& penalty_header);
std::string table_row(const std::vector<Individual>& pop, const std::vector<size_t>& order, int g);

// The rule best.sx follows: fitness text f replaces
// best.sx, whose record scored again in this generation has fitness text
// was (have false: no best.sx yet).
bool beats(const std::string& f, const std::string& was, bool have);

class RunBook {
public:
	// The run directory (absolute), its config and problem; last: the
	// generation to stop after; tell: a progress line a generation on stderr.
	// Times are seconds on the steady clock, from the book's making.
	RunBook(std::string run, const Config& cfg, const Problem& p, int last, bool tell);
	~RunBook();
	RunBook(const RunBook&) = delete;
	RunBook& operator=(const RunBook&) = delete;
	// Times are seconds since the epoch instead, as date +%s.%N gives them:
	// the run (this resumption of it) began at run_began with generation
	// first, and the generation to be kept began at gen_began.
	void wall_clock(double run_began, int first, double gen_began);
	// The checkpoint's generation (0 for a new run) and population.
	int done() const { return done_; }
	const std::vector<Individual>& population() const { return pop_; }
	// Keeps scored generation g (after any crowding replacement): its
	// files, then the checkpoint.  Its scoring ran from scoring_started to
	// scoring_ended (on the book's clock); now() is the time on that clock.
	// Returns false when the run is to end after it (its last generation,
	// or stopFitness reached; final.sx and complete.txt are then written).
	// scored becomes the population and is left holding the one before
	// (the checkpoint's, or none), whose room a serving reader reuses.
	bool keep(int g, std::vector<Individual>&& scored, double scoring_started, double scoring_ended);
	double now() const;
	// best.sx again from the generation files up to the checkpoint's, in
	// order: each generation's best replaces the best so far when it beats
	// it scored again in that generation.  A killed generation may have
	// written best.sx past the checkpoint; this takes it back.
	void recover();
	// The records of these, written as their copies in the checkpoint were
	// (a record differing only in its group is written anew): the parents
	// chosen from it.
	std::string records_of(const std::vector<const Individual*>& chosen) const;
	// The checkpoint's records as population.sx has them.
	const std::string& population_text() const { return pop_text_; }
	// The checkpoint's records best first (best_first): their ranking for
	// the stats lines, the table and the tournaments.
	const std::vector<size_t>& order() const { return best_first_; }

private:
	std::string path(const char* name) const;
	void replace(const std::string& file, const std::string& text) const;
	void append(const std::string& file, const std::string& text) const;
	void index_population();  // pop_text_, pop_at_ and best_first_ from pop_
	std::string slices(const std::vector<size_t>& which, size_t n) const;
	std::string best_fitness_at(int g) const;  // best.sx's fitness scored in generation g

	std::string run_;
	const Config& cfg_;
	const Problem& p_;
	std::vector<std::string> terms_;
	int last_, gens_, first_;
	long per_gen_, final_;
	std::string stop_;
	bool tell_;
	int done_ = 0;
	std::vector<Individual> pop_;
	std::string pop_text_;                              // pop_ written
	std::vector<size_t> pop_at_;                        // where record k's line starts in it, then its end
	std::vector<size_t> best_first_;                    // pop_'s indices best first
	// Record k by id, made when first asked for (a copy of a record, where
	// the groups are dealt out again).
	mutable std::unordered_map<std::string_view, size_t> pop_index_;
	std::unique_ptr<Individual> best_;  // best.sx's record, when there is one
	std::string table_;                 // table.txt as it is
	bool have_penalty_ = false;
	mutable std::map<std::string, int> appending_;  // penalty.txt, log.txt: descriptor + 1
	bool wall_ = false;
	double t_run_, t_start_;
};

}  // namespace gp
