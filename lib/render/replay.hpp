// Replaying what ghost-render draws: finding the records an input names (a
// file, '-', a run directory or a run address) and re-simulating the best of
// them into traces, with a run's own config and seed unless the command
// line gives its own.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gp/cli.hpp"
#include "gp/individual.hpp"
#include "sim/trace.hpp"

namespace render {

// What to replay: a file of records, or from a run (with the run's own
// config and seed) its best.sx, or one generation's file.
struct Source {
	std::string records;  // file of records, or "-"
	std::optional<std::string> run_dir;
	std::optional<std::vector<std::string>> run_address;  // when the run lies in the data root
	int generation = 0;                                   // of the gen file, 0 when not from a run
	                                                      // (or from best.sx: each record's own)
};

// What INPUT names: a record file, '-', a run directory or a run address.
// For a run: generation N's file when generation > 0; else, when the run
// has one, its best.sx (the best individual of the run, replayed in its own
// generation), or for a grid the generation file best.sx came from; else
// (runs made before best.sx) the last generation file.
Source find_source(const std::string& input, int generation = 0, bool grid = false);

struct Replay {
	std::vector<gp::Individual> individuals;  // best first
	std::vector<sim::Trace> traces;
	uint64_t seed = 0;
	std::string character;
};

// Loads the config, the problem and the records, and re-simulates the best
// `count` individuals (the first record of a plain file when count is 1).
// A run replays with its own config and seed unless -c or -s were given;
// the command line's --KEY=VALUE overrides apply to either.  A replay whose
// fitness differs from the recorded one is an error unless force is set,
// then a warning.
Replay replay(const gp::Cli& cli, const Source& src, size_t count, bool force = false);

}  // namespace render
