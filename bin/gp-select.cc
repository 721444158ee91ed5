// gp-select: tournament selection of parents, the N best, and stats lines.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sys/stat.h>

#include "gp/cli.hpp"
#include "gp/records.hpp"
#include "gp/evolve.hpp"
#include "gp/generations.hpp"
#include "gp/runbook.hpp"
#include "problems/load.hpp"

static const char usage[] =
    "usage: gp-select -c CFG [-s SEED] [-g GEN] [--best N | --crowd PARENTS] [--stats FILE] [--KEY=VALUE ...] [FILE|-]\n"
    "       gp-select -c CFG --serve RUN_DIR [--until GEN] [-v] [--KEY=VALUE ...]\n"
    "       gp-select -c CFG -g GEN --keep RUN_DIR [--times T] [--until GEN] [-v] [--KEY=VALUE ...] [FILE|-]\n"
    "       gp-select -c CFG --recover RUN_DIR [--KEY=VALUE ...]\n"
    "Writes the parents of the next generation chosen by tournament (within\n"
    "island groups, merged and dealt out again every groupGenerations), or\n"
    "with --best N the N fittest, best first.  With --crowd PARENTS the input\n"
    "is scored crowding children: each meets its nearer parent and the fitter\n"
    "survives.  --stats appends a Penalty line (terms and fitness) and a Stats\n"
    "line (steps simulated, failed or not) for every individual of the\n"
    "population (after the crowding replacement, with --crowd).  With the\n"
    "elitism key the first N parents of each group are its N best.\n"
    "  --best N        the N fittest, best first\n"
    "  --crowd PARENTS deterministic crowding: children (the input) against PARENTS\n"
    "  --stats FILE    append Penalty and Stats lines to FILE\n"
    "  --serve RUN_DIR keep the run RUN_DIR as gp-evolve(1) does, a generation at a\n"
    "                  time: read each scored generation from a stream of\n"
    "                  generations (gp-stream(5)) on standard input, write its\n"
    "                  files and checkpoint, and answer with the parents of the\n"
    "                  next (the population itself where the config crowds it)\n"
    "  --until GEN     with --serve or --keep: the run stops after generation GEN\n"
    "  --keep RUN_DIR  keep scored generation GEN (the input) in RUN_DIR as --serve\n"
    "                  keeps each generation, and exit\n"
    "  --times T       with --keep: RUN,FIRST,BEGAN,SCORING,SCORED, the seconds since\n"
    "                  the epoch (date +%s.%N) at which the run began with generation\n"
    "                  FIRST, generation GEN began, its scoring began and ended, for\n"
    "                  the log and progress lines\n"
    "  --recover RUN_DIR\n"
    "                  best.sx of RUN_DIR again from its generation files up to its\n"
    "                  checkpoint (a killed generation may have gone further)\n";

static void append_stats(const std::string& path, const std::vector<gp::Individual>& pop,
                         const std::vector<std::string>& terms, int cycle) {
	struct stat st;
	bool header = stat(path.c_str(), &st) != 0 || st.st_size == 0;
	std::string text = gp::penalty_and_stats_lines(pop, terms, cycle, header);
	FILE* f = std::fopen(path.c_str(), "a");
	if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fclose(f) != 0)
		throw std::runtime_error("cannot append stats to " + path);
}

// The stream to breed generation next from: the parents chosen from the
// population of next - 1, or that population where next is crowded.
static void answer(const gp::RunBook& book, const gp::Config& cfg, const gp::Problem& problem, int next) {
	int gen = next - 1;
	std::string end = gp::generation_end(gen);
	if (gp::crowding_generation(cfg, next)) {
		gp::write_stdout(book.population_text());
		gp::write_stdout(end);
		return;
	}
	// Winners are pointers: the population is large to copy (and is only
	// copied, with its new groups, where the groups merge).
	std::string text;
	if (gp::regroups(cfg, gen)) {
		std::vector<gp::Individual> dealt = gp::regroup(book.population(), cfg, gen);
		text = book.records_of(gp::tournament_winners(dealt, cfg, next));
	} else {
		text = book.records_of(gp::tournament_winners(book.population(), book.order(), cfg, next));
	}
	text += end;
	gp::write_stdout(text);
}

// --serve RUN_DIR: the bookkeeping of every generation of a run.
static int serve(const gp::Cli& cli) {
	for (const char* o : {"--best", "--stats", "--crowd", "--keep", "--times", "--recover"})
		if (cli.has(o)) throw gp::UsageError(std::string(o) + " does not go with --serve");
	if (cli.generation) throw gp::UsageError("--serve takes each generation from the stream, not -g");
	if (!cli.args.empty()) throw gp::UsageError("--serve reads standard input");
	long until = cli.has("--until") ? cli.get_int("--until") : 0;
	if (until < 0) throw gp::UsageError("--until needs a generation number");
	auto problem = gp::load_problem(cli.cfg);
	auto terms = problem->term_names();
	gp::RunBook book(cli.get("--serve"), cli.cfg, *problem, int(until), cli.show_progress());
	int g = book.done() + 1;
	if (book.done() > 0) answer(book, cli.cfg, *problem, g);
	gp::serving();
	gp::GenerationReader in(0);
	gp::GenerationText chunk;
	// The generation before the last, handed back by the book: its room
	// takes the next generation's records.
	std::vector<gp::Individual> scored;
	for (;; g++) {
		if (!in.next(chunk))
			throw std::runtime_error("the stream ended before generation " + std::to_string(g) + " was scored");
		if (chunk.generation != g)
			throw gp::InputError(in.source(), int(chunk.first_line), 1,
			                     "generation " + std::to_string(chunk.generation) + " where generation " +
			                         std::to_string(g) + " was due");
		// Selection changes no tree and reads none: each record's (ctl ...)
		// text is checked and written as read, no tree built.
		gp::read_generation_into(scored, chunk, in.source(), *problem, cli.cfg, true, gp::kCtlTextOnly);
		gp::check_scored(scored, terms, in.source());
		if (gp::crowding_generation(cli.cfg, g)) scored = gp::crowd_replace(book.population(), scored, g);
		double arrived = std::chrono::duration<double>(chunk.arrived.time_since_epoch()).count();
		if (!book.keep(g, std::move(scored), arrived, book.now())) return 0;
		answer(book, cli.cfg, *problem, g + 1);
	}
}

// --times RUN,FIRST,BEGAN,SCORING,SCORED.
static void set_times(gp::RunBook& book, const std::string& text, int g, double* scoring, double* scored) {
	double t[5];
	const char* p = text.c_str();
	for (int i = 0; i < 5; i++) {
		char* end;
		t[i] = std::strtod(p, &end);
		if (end == p || (i < 4 ? *end != ',' : *end != 0) || !std::isfinite(t[i]))
			throw gp::UsageError("--times needs RUN,FIRST,BEGAN,SCORING,SCORED: five numbers");
		p = end + (i < 4);
	}
	if (t[1] < 1 || t[1] > g || t[1] != int(t[1])) throw gp::UsageError("--times: FIRST must be a generation up to -g");
	book.wall_clock(t[0], int(t[1]), t[2]);
	*scoring = t[3];
	*scored = t[4];
}

// --keep RUN_DIR: the bookkeeping of one generation (gp-evolve's
// per-generation path), as --serve keeps each.
static int keep(const gp::Cli& cli) {
	for (const char* o : {"--best", "--stats", "--crowd", "--serve", "--recover"})
		if (cli.has(o)) throw gp::UsageError(std::string(o) + " does not go with --keep");
	if (!cli.generation) throw gp::UsageError("--keep needs the generation's number, -g GEN");
	if (cli.args.size() > 1) throw gp::UsageError("one input at most");
	long until = cli.has("--until") ? cli.get_int("--until") : 0;
	if (until < 0) throw gp::UsageError("--until needs a generation number");
	std::string input = cli.args.empty() ? "-" : cli.args[0];
	auto problem = gp::load_problem(cli.cfg);
	gp::RunBook book(cli.get("--keep"), cli.cfg, *problem, int(until), cli.show_progress());
	int g = cli.generation;
	if (book.done() != g - 1)
		throw std::runtime_error("generation " + std::to_string(g) + " does not follow the checkpoint's, " +
		                         std::to_string(book.done()));
	double scoring = book.now(), scored = scoring;
	if (cli.has("--times")) set_times(book, cli.get("--times"), g, &scoring, &scored);
	auto pop = gp::read_records(input, *problem, cli.cfg, true, gp::kCtlTextOnly);
	gp::check_scored(pop, problem->term_names(), input == "-" ? "<stdin>" : input);
	if (gp::crowding_generation(cli.cfg, g)) pop = gp::crowd_replace(book.population(), pop, g);
	book.keep(g, std::move(pop), scoring, scored);
	return 0;
}

int main(int argc, char** argv) {
	return gp::run_tool("gp-select", usage, {{"--best", true}, {"--stats", true}, {"--crowd", true}, {"--serve", true}, {"--until", true}, {"--keep", true}, {"--times", true}, {"--recover", true}}, argc, argv, [](gp::Cli& cli) {
		if (cli.has("--serve")) return serve(cli);
		if (cli.has("--keep")) return keep(cli);
		if (cli.has("--times")) throw gp::UsageError("--times goes with --keep");
		if (cli.has("--until")) throw gp::UsageError("--until goes with --serve or --keep");
		if (cli.has("--recover")) {
			if (!cli.args.empty() || cli.generation) throw gp::UsageError("--recover takes a run directory only");
			auto problem = gp::load_problem(cli.cfg);
			gp::RunBook(cli.get("--recover"), cli.cfg, *problem, 0, false).recover();
			return 0;
		}
		if (cli.args.size() > 1) throw gp::UsageError("one input at most");
		std::string input = cli.args.empty() ? "-" : cli.args[0];
		auto problem = gp::load_problem(cli.cfg);
		auto pop = gp::read_records(input, *problem, cli.cfg, true, gp::kCtlTextOnly);
		auto terms = problem->term_names();
		gp::check_scored(pop, terms, input == "-" ? "<stdin>" : input);
		int gen = cli.generation ? cli.generation : pop[0].gen;
		if (cli.has("--crowd")) {
			if (cli.has("--best")) throw gp::UsageError("--crowd and --best do not mix");
			auto parents = gp::read_records(cli.get("--crowd"), *problem, cli.cfg, true);
			gp::check_scored(parents, terms, cli.get("--crowd"));
			pop = gp::crowd_replace(parents, pop, gen);
		}
		if (cli.has("--stats")) append_stats(cli.get("--stats"), pop, terms, gp::cycle_of(cli.cfg, gen));
		std::vector<gp::Individual> out;
		if (cli.has("--crowd")) {
			out = std::move(pop);
		} else if (cli.has("--best")) {
			long n = cli.get_int("--best");
			if (n < 0) throw gp::UsageError("--best needs a count of 0 or more");
			out = gp::ranked(std::move(pop));
			if (long(out.size()) > n) out.resize(n);
		} else {
			// The parents as pointers into the population (a copy with its
			// new groups only where the groups merge): each written without a copy.
			if (gp::regroups(cli.cfg, gen)) pop = gp::regroup(pop, cli.cfg, gen);
			gp::write_records(gp::tournament_winners(pop, cli.cfg, gen + 1), *problem);
			return 0;
		}
		gp::write_records(out, *problem);
		return 0;
	});
}
