// A problem scores individuals.  Regression and physics plug in side by side.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gp/config.hpp"
#include "gp/individual.hpp"
#include "gp/tree.hpp"

namespace gp {

struct EvalContext {
	uint64_t seed = 1;
	int generation = 1;   // g, from 1
	int generations = 1;  // G
	double phi() const;   // sqrt(g / G)
};

// The fitness of an individual that failed outright (a non-finite score,
// a non-finite regression output): below every individual that passes.
// Printed in records and Stats lines as -1e+30.
constexpr double kFailedFitness = -1e30;
// Every individual that passes scores above this (a regression's error is
// capped to stay above it); the awk scripts count a fitness at or below it
// as failed.  gp-address --failed-fitness and --passing-floor print both.
constexpr double kLowestPassingFitness = -1e29;

struct Score {
	double fitness = 0;
	std::vector<double> terms;  // in term_names() order
	bool failed = false;        // broke a hard constraint, or a non-finite value
	long steps = 0;             // simulation steps (or points) used
};

// Per-worker scoring state (an ODE world, say).  One per thread.
class Evaluator {
public:
	virtual ~Evaluator() = default;
	virtual Score evaluate(const Individual& ind, const EvalContext& ctx) = 0;
};

class Problem {
public:
	virtual ~Problem() = default;
	virtual const NodeSet& nodes() const = 0;
	// Names of the controllers every individual carries, in order.
	virtual std::vector<std::string> controller_names() const = 0;
	// The controllers this record must carry, each once, to be scored: by
	// default controller_names().  Throws std::runtime_error for a record no
	// set of controllers fits.
	virtual std::vector<std::string> record_controllers(const Individual& ind) const { return controller_names(); }
	// Whether record_controllers depends on the record (a problem that
	// overrides it says so), or is controller_names() for every record,
	// which a check of many records then asks for once.
	virtual bool controllers_by_record() const { return false; }
	// Terms written in (terms ...) and stats lines, goal first.
	virtual std::vector<std::string> term_names() const = 0;
	virtual std::unique_ptr<Evaluator> make_evaluator() const = 0;
	// Whether a record may score differently in another generation (a
	// physics fitness weighs by phi and draws its tests per generation); a
	// regression's does not, so its best need not be scored again.
	virtual bool scores_by_generation() const { return true; }
};

// The directory holding characters/, configs/, awk/, sh/: $GP_SHARE, else
// the first of ../share/gp (installed), ../share (the source tree) and
// ../../share (tests/unit, bench) beside the running binary that has a
// characters/ directory.  The shell drivers ask gp-address --share.
std::string share_dir();
// The shipped character a thesis name stands for ("BipedStats" is
// "biped-feet"); any other name unchanged.
std::string character_alias(const std::string& name);
// Resolves a character name ("quartic", "biped-feet", a thesis alias) or a
// path to a file.
std::string find_character(const std::string& name, const std::string& config_dir);
// Resolves initSeed the same way: a path (one with a '/' or ending .sx)
// from the config's directory, else from the working directory; a bare
// name is a shipped record file, share/blends/NAME.sx.  "" when none is.
std::string find_seed_file(const std::string& name, const std::string& config_dir);

// Resolves -c NAME: a file as given, else a shipped config by name
// ("quartic" or "quartic.cfg" in share/configs); otherwise NAME unchanged.
std::string find_config(const std::string& name);

}  // namespace gp
