// A run's bookkeeping after each scored generation, as gp-evolve(1) keeps
// it: the generation file, best.sx, the stats lines, the table, the log
// line, the stop test and, last, the checkpoint.  gp-select --serve keeps it
// in one process for a whole run; the per-generation path keeps the same
// files with gp-select, gawk (share/awk/table.awk, best.awk) and mv, and
// both give the same bytes.
#pragma once
#include <chrono>
#include <memory>
#include <string>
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

// The table.awk header and the row of generation g from stats lines (those
// of one generation, with their Stats lines, after a Penalty header): for every column after the
// rank, Max Min Mean Median Std over the individuals that did not fail and
// whose values are finite, then Count and Failed.
std::string table_header(const std::string& penalty_header);
std::string table_row(const std::string& stats, int g);

// The rule best.sx follows (share/awk/best.awk): fitness text f replaces
// best.sx, whose record scored again in this generation has fitness text
// was (have false: no best.sx yet).
bool beats(const std::string& f, const std::string& was, bool have);

class RunBook {
public:
	// The run directory (absolute), its config and problem; last: the
	// generation to stop after; tell: a progress line a generation on stderr.
	RunBook(std::string run, const Config& cfg, const Problem& p, int last, bool tell);
	// The checkpoint's generation (0 for a new run) and population.
	int done() const { return done_; }
	const std::vector<Individual>& population() const { return pop_; }
	// Keeps scored generation g (after any crowding replacement): its
	// files, then the checkpoint.  scoring_started: when its scoring began.
	// Returns false when the run is to end after it (its last generation,
	// or stopFitness reached; final.sx and complete.txt are then written).
	bool keep(int g, std::vector<Individual> scored, std::chrono::steady_clock::time_point scoring_started);

private:
	std::string path(const char* name) const;
	void replace(const std::string& file, const std::string& text) const;
	void append(const std::string& file, const std::string& text) const;
	std::string records(const std::vector<Individual>& pop, size_t n) const;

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
	std::unique_ptr<Individual> best_;  // best.sx's record, when there is one
	std::string table_;                 // table.txt as it is
	bool have_penalty_ = false;
	std::chrono::steady_clock::time_point t_run_, t_start_;
};

}  // namespace gp
