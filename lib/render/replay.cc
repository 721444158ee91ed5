#include "render/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "gp/problem.hpp"
#include "problems/load.hpp"
#include "render/address.hpp"

namespace render {

namespace fs = std::filesystem;

namespace {

// The first word of a file such as seed.txt.
std::string read_first_word(const std::string& path) {
	std::string text = gp::read_file(path);
	size_t start = text.find_first_not_of(" \t\r\n");
	if (start == std::string::npos) throw gp::InputError(path, 1, 1, "empty file");
	return text.substr(start, text.find_first_of(" \t\r\n", start) - start);
}

bool same_fitness(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace

std::pair<std::string, int> last_generation_file(const std::string& run) {
	fs::path dir = fs::path(run) / "syntax" / "text";
	std::string best;
	int best_gen = -1;
	std::error_code ec;
	for (const auto& e : fs::directory_iterator(dir, ec)) {
		std::string name = e.path().filename().string();
		int gen = 0;
		char tail[8] = {0};
		if (name.size() < 8 || name.compare(0, 4, "gen-") != 0 || std::sscanf(name.c_str(), "gen-%d.s%7s", &gen, tail) != 2 ||
		    std::strcmp(tail, "x") != 0)
			continue;
		if (gen > best_gen) best_gen = gen, best = e.path().string();
	}
	if (best_gen < 0) throw std::runtime_error(run + ": no syntax/text/gen-NNN.sx generation file");
	return {best, best_gen};
}

namespace {

// syntax/text/gen-NNN.sx of a run.
std::string generation_file(const std::string& run, int gen) {
	char name[32];
	std::snprintf(name, sizeof name, "gen-%03d.sx", gen);
	return (fs::path(run) / "syntax" / "text" / name).string();
}

// The (gen N) of the first record of a file, 0 when there is none.
int first_record_generation(const std::string& path) {
	std::string text = gp::read_file(path);
	size_t at = text.find("(gen ");
	size_t end = text.find('\n');
	if (at == std::string::npos || (end != std::string::npos && at > end)) return 0;
	return std::atoi(text.c_str() + at + 5);
}

}  // namespace

Source find_source(const std::string& input, int generation, bool grid) {
	Source s;
	std::string path = input;
	if (looks_like_address(input)) {
		std::vector<std::string> levels = parse_address(input);
		if (levels.size() != Run + 1)
			throw std::runtime_error("address \"" + input + "\" names a " + level_name(levels.size() - 1) +
			                         ", not a run (Job:Sequence:Category:Character.Batch:Run)");
		path = address_path(levels);
		if (!fs::is_directory(path)) throw std::runtime_error("address \"" + input + "\": no such run " + path);
		s.run_address = levels;
	}
	if (input != "-" && fs::is_directory(path)) {
		s.run_dir = path;
		if (!s.run_address) {
			auto levels = address_of_path(path);
			if (levels && levels->size() == Run + 1) s.run_address = levels;
		}
		std::string best = (fs::path(path) / "syntax" / "text" / "best.sx").string();
		if (generation > 0) {
			s.records = generation_file(path, generation);
			s.generation = generation;
			if (!fs::exists(s.records))
				throw std::runtime_error(path + ": no syntax/text/" + fs::path(s.records).filename().string() +
				                         " (generation " + std::to_string(generation) + " not run, or not kept)");
		} else if (fs::exists(best) && fs::file_size(best) > 0) {
			int gen = first_record_generation(best);
			if (grid && gen > 0 && fs::exists(generation_file(path, gen))) {
				s.records = generation_file(path, gen);
				s.generation = gen;
			} else if (grid) {
				std::tie(s.records, s.generation) = last_generation_file(path);
			} else {
				s.records = best;
			}
		} else {
			std::tie(s.records, s.generation) = last_generation_file(path);
		}
	} else {
		s.records = path;
	}
	return s;
}

Replay replay(const gp::Cli& cli, const Source& src, size_t count, bool force) {
	gp::Config cfg = cli.cfg;
	if (src.run_dir && !cli.config_given) {
		gp::Config run_cfg;
		run_cfg.load((fs::path(*src.run_dir) / "raw" / "text" / "config.cfg").string());
		for (const std::string& o : cli.overrides) run_cfg.set_override(o);
		cfg = run_cfg;
	}
	if (src.run_dir && !cli.seed_given) {
		std::string seed_file = (fs::path(*src.run_dir) / "raw" / "text" / "seed.txt").string();
		if (fs::exists(seed_file)) cfg.set_override("seed=" + read_first_word(seed_file));
	}
	auto problem = gp::load_problem(cfg);
	auto* tracer = dynamic_cast<const sim::TracingProblem*>(problem.get());
	if (!tracer)
		throw std::runtime_error("character '" + cfg.str("character") + "' has no bodies to draw (not a physics character)");
	std::vector<gp::Individual> pop = gp::read_population(src.records, problem->nodes(), int(cfg.integer("nodeLimit")));
	if (pop.empty()) throw std::runtime_error((src.records == "-" ? "standard input" : src.records) + ": no records");
	// A run's generation file is ranked already, but sorting makes sure; a
	// plain file gives its first record, or its best ones for a grid.
	if (src.run_dir || count > 1) std::stable_sort(pop.begin(), pop.end(), gp::fitter);
	pop.resize(std::min(pop.size(), count));

	Replay r;
	r.seed = uint64_t(cfg.integer("seed"));
	r.character = cfg.str("character");
	for (gp::Individual& ind : pop) {
		gp::EvalContext ctx;
		ctx.seed = r.seed;
		ctx.generations = int(cfg.integer("generations"));
		ctx.generation = cli.generation > 0 ? cli.generation : src.generation > 0 ? src.generation : std::max(1, ind.gen);
		if (cli.show_progress()) std::fprintf(stderr, "ghost-render: replaying %s\n", ind.id.c_str());
		sim::Trace trace;
		gp::Score score = tracer->trace(ind, ctx, &trace);
		if (ind.scored && !same_fitness(score.fitness, ind.fitness)) {
			std::string what = ind.id + ": replayed fitness " + gp::format_number(score.fitness) +
			                   " differs from recorded fitness " + gp::format_number(ind.fitness) + " (seed " +
			                   std::to_string(ctx.seed) + ", generation " + std::to_string(ctx.generation) + ")";
			if (!force) throw std::runtime_error(what + "; --force draws it anyway");
			std::fprintf(stderr, "ghost-render: warning: %s\n", what.c_str());
		}
		if (trace.id.empty()) trace.id = ind.id;
		trace.fitness = score.fitness;
		r.traces.push_back(std::move(trace));
	}
	r.individuals = std::move(pop);
	return r;
}

}  // namespace render
