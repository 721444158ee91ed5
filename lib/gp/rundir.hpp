// The layout of a run directory, defined once: the drivers (through
// gp-address --layout), ghost-render and the Python tools all take the
// names from here (pipeline/gppipe.py RUN_LAYOUT mirrors it, tested equal).
//
//   syntax/text/gen-NNN.sx        the best records of generation NNN
//   syntax/text/population.sx     the checkpoint: the last whole generation
//   syntax/text/best.sx           the best record of the run so far
//   syntax/text/final.sx          the best records once the run is done
//   statistics/text/penalty.txt   one Stats line per generation and term
//   statistics/text/table.txt     those lines as a table
//   raw/text/config.cfg           the resolved config, seed.txt, log.txt, ...
//
// and of the data root around it: a run's pictures go to its visualisation
// address, Job:Sequence:visualisation:Character.Batch:Run:SECTION:FORMAT.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace gp {

struct RunFile {
	const char* name;  // what gp-address --layout calls it
	const char* path;  // relative to the run directory
};

// Every named place of a run, in a fixed order.
const std::vector<RunFile>& run_layout();
// The relative path of a named place; throws std::out_of_range for a name
// not in the layout.
std::string run_file(const std::string& name);

// "syntax/text/gen-012.sx" for generation 12.
std::string generation_file(int generation);
// The generation of a file name "gen-NNN.sx" (digits only, at least one),
// or 0 for any other name.
int generation_of(const std::string& file_name);
// The generation file with the highest number in a run directory, and that
// number; throws std::runtime_error when there is none.
std::pair<std::string, int> last_generation_file(const std::string& run);

// The visualisation address of a run (its first six levels), with a section
// and a format.
std::vector<std::string> visualisation_address(const std::vector<std::string>& run, const std::string& section,
                                               const std::string& format);

}  // namespace gp
