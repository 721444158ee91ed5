// gp-breed: makes the next generation from selected parents.
#include "gp/cli.hpp"
#include "gp/records.hpp"
#include "gp/evolve.hpp"
#include "problems/load.hpp"

static const char usage[] =
    "usage: gp-breed -c CFG [-s SEED] [-g GEN] [--crowd] [--KEY=VALUE ...] [FILE|-]\n"
    "Breeds generation GEN+1 (GEN defaults to the parents' generation) by\n"
    "crossover, mutation and copying; each child records its parents and op.\n"
    "With --crowd the input is the whole scored population, paired at random\n"
    "for deterministic crowding (see gp-select --crowd).  With the elitism key\n"
    "the first N parents of each group are copied unchanged (op elite).\n"
    "  --crowd         pair the scored population for deterministic crowding\n";

int main(int argc, char** argv) {
	return gp::run_tool("gp-breed", usage, {{"--crowd", false}}, argc, argv, [](gp::Cli& cli) {
		if (cli.args.size() > 1) throw gp::UsageError("one input at most");
		std::string input = cli.args.empty() ? "-" : cli.args[0];
		auto problem = gp::load_problem(cli.cfg);
		// Selected parents repeat (one record may win many tournaments); a
		// population for crowding does not.
		auto parents = gp::read_records(input, *problem, cli.cfg, cli.has("--crowd"));
		int gen = cli.generation ? cli.generation : parents[0].gen;
		if (cli.has("--crowd")) {
			gp::write_records(gp::crowd_children(parents, *problem, cli.cfg, gen + 1), *problem);
			return 0;
		}
		// Parents are reused in turn when there are fewer than `population`.
		size_t want = size_t(cli.cfg.integer("population")), have = parents.size();
		for (size_t k = have; k < want; k++) parents.push_back(parents[k % have]);
		if (parents.size() > want) parents.resize(want);
		gp::write_records(gp::breed(parents, *problem, cli.cfg, gen + 1), *problem);
		return 0;
	});
}
