// gp-select: tournament selection of parents, the N best, and stats lines.
#include <cstdio>
#include <sys/stat.h>

#include "gp/cli.hpp"
#include "gp/records.hpp"
#include "gp/evolve.hpp"
#include "problems/load.hpp"

static const char usage[] =
    "usage: gp-select -c CFG [-s SEED] [-g GEN] [--best N | --crowd PARENTS] [--stats FILE] [--KEY=VALUE ...] [FILE|-]\n"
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
    "  --stats FILE    append Penalty and Stats lines to FILE\n";

static void append_stats(const std::string& path, const std::vector<gp::Individual>& pop,
                         const std::vector<std::string>& terms, int cycle) {
	struct stat st;
	bool header = stat(path.c_str(), &st) != 0 || st.st_size == 0;
	std::string text = gp::stats_lines(pop, terms, cycle, header) + gp::measure_lines(pop, cycle, header);
	FILE* f = std::fopen(path.c_str(), "a");
	if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fclose(f) != 0)
		throw std::runtime_error("cannot append stats to " + path);
}

int main(int argc, char** argv) {
	return gp::run_tool("gp-select", usage, {{"--best", true}, {"--stats", true}, {"--crowd", true}}, argc, argv, [](gp::Cli& cli) {
		if (cli.args.size() > 1) throw gp::UsageError("one input at most");
		std::string input = cli.args.empty() ? "-" : cli.args[0];
		auto problem = gp::load_problem(cli.cfg);
		auto pop = gp::read_records(input, *problem, cli.cfg, true);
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
			out = gp::tournament_select(gp::regroup(pop, cli.cfg, gen), cli.cfg, gen + 1);
		}
		gp::write_records(out, *problem);
		return 0;
	});
}
