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
#include "gp/address.hpp"
#include "gp/rundir.hpp"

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

namespace {

// syntax/text/gen-NNN.sx of a run.
std::string generation_file(const std::string& run, int gen) { return (fs::path(run) / gp::generation_file(gen)).string(); }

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
	if (gp::looks_like_address(input)) {
		std::vector<std::string> levels = gp::parse_address(input);
		if (levels.size() != gp::Run + 1)
			throw std::runtime_error("address \"" + input + "\" names a " + gp::level_name(levels.size() - 1) +
			                         ", not a run (Job:Sequence:Category:Character.Batch:Run)");
		path = gp::confine(gp::data_root(), gp::address_path(levels));
		if (!fs::is_directory(path)) throw std::runtime_error("address \"" + input + "\": no such run " + path);
		s.run_address = levels;
	} else if (input != "-" && fs::is_directory(gp::confine_path(input))) {
		path = gp::confine_path(input);
	}
	if (input != "-" && fs::is_directory(path)) {
		s.run_dir = path;
		if (!s.run_address) {
			auto levels = gp::address_of_path(path);
			if (levels && levels->size() == gp::Run + 1) s.run_address = levels;
		}
		std::string best = (fs::path(path) / gp::run_file("best")).string();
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
				std::tie(s.records, s.generation) = gp::last_generation_file(path);
			} else {
				s.records = best;
			}
		} else {
			std::tie(s.records, s.generation) = gp::last_generation_file(path);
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
		run_cfg.load((fs::path(*src.run_dir) / gp::run_file("config")).string());
		for (const std::string& o : cli.overrides) run_cfg.set_override(o);
		cfg = run_cfg;
	}
	if (src.run_dir && !cli.seed_given) {
		std::string seed_file = (fs::path(*src.run_dir) / gp::run_file("seed")).string();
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
		// As gp-sim scores a record: in its own generation (0 for one written by
		// hand or by gp-blend) unless -g names another.
		ctx.generation = cli.generation > 0 ? cli.generation : src.generation > 0 ? src.generation : ind.gen;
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
