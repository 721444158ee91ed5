#include "gp/rundir.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "gp/address.hpp"

namespace gp {

namespace fs = std::filesystem;

const std::vector<RunFile>& run_layout() {
	static const std::vector<RunFile> layout = {
	    {"syntax", "syntax/text"},
	    {"statistics", "statistics/text"},
	    {"raw", "raw/text"},
	    {"population", "syntax/text/population.sx"},
	    {"best", "syntax/text/best.sx"},
	    {"final", "syntax/text/final.sx"},
	    {"penalty", "statistics/text/penalty.txt"},
	    {"table", "statistics/text/table.txt"},
	    {"config", "raw/text/config.cfg"},
	    {"seed", "raw/text/seed.txt"},
	    {"character", "raw/text/character.sx"},
	    {"complete", "raw/text/complete.txt"},
	    {"log", "raw/text/log.txt"},
	    {"samples", "raw/text/samples.sx"},
	    {"errors", "raw/text/errors.txt"},
	    {"lock", "raw/text/lock"},
	    {"tmp", "raw/text/tmp"},
	};
	return layout;
}

std::string run_file(const std::string& name) {
	for (const RunFile& f : run_layout())
		if (name == f.name) return f.path;
	throw std::out_of_range("no '" + name + "' in the run layout");
}

std::string generation_file(int generation) {
	char buf[32];
	std::snprintf(buf, sizeof buf, "gen-%03d.sx", generation);
	return run_file("syntax") + "/" + buf;
}

int generation_of(const std::string& name) {
	if (name.size() < 8 || name.compare(0, 4, "gen-") != 0 || name.compare(name.size() - 3, 3, ".sx") != 0) return 0;
	std::string digits = name.substr(4, name.size() - 7);
	if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
		return 0;
	return std::stoi(digits);
}

std::pair<std::string, int> last_generation_file(const std::string& run) {
	fs::path dir = fs::path(run) / run_file("syntax");
	std::string best;
	int best_gen = 0;
	std::error_code ec;
	for (const auto& e : fs::directory_iterator(dir, ec)) {
		int gen = generation_of(e.path().filename().string());
		if (gen > best_gen) best_gen = gen, best = e.path().string();
	}
	if (best_gen < 1) throw std::runtime_error(run + ": no syntax/text/gen-NNN.sx generation file");
	return {best, best_gen};
}

std::vector<std::string> visualisation_address(const std::vector<std::string>& run, const std::string& section,
                                               const std::string& format) {
	std::vector<std::string> v(run.begin(), run.begin() + std::min<size_t>(run.size(), Run + 1));
	if (v.size() > Category) v[Category] = "visualisation";
	v.push_back(section);
	v.push_back(format);
	return v;
}

}  // namespace gp
