// gp-init: writes generation 1, at random or from samples.
#include <cstdio>

#include "gp/cli.hpp"
#include "gp/records.hpp"
#include "gp/evolve.hpp"
#include "problems/load.hpp"

static const char usage[] =
    "usage: gp-init -c CFG [-s SEED] [--samples FILE] [--KEY=VALUE ...]\n"
    "Writes `population` individuals of generation 1, one record per line: initSeedFraction\n"
    "of them copies of the records of initSeed (gp-config(5)), the rest grown at random.\n"
    "  --samples FILE  make initRecombinationFraction and initMutationFraction of them from these records\n";

int main(int argc, char** argv) {
	return gp::run_tool("gp-init", usage, {{"--samples", true}}, argc, argv, [](gp::Cli& cli) {
		if (!cli.args.empty()) throw gp::UsageError("unexpected argument '" + cli.args[0] + "'");
		// Without -c every key has its default: said, so a forgotten -c
		// does not pass unnoticed.
		if (!cli.config_given)
			std::fprintf(stderr, "gp-init: no -c CFG: every key has its default value (gp-config(5)), character %s\n",
			             cli.cfg.str("character").c_str());
		auto problem = gp::load_problem(cli.cfg);
		std::vector<gp::Individual> samples;
		if (cli.has("--samples"))
			samples = gp::read_records(cli.get("--samples"), *problem, cli.cfg, true);
		// The records initSeed names (none unless initSeedFraction is set).
		auto seeds = gp::seed_records(*problem, cli.cfg);
		auto pop = gp::init_population(*problem, cli.cfg, cli.has("--samples") ? &samples : nullptr, &seeds);
		gp::write_records(pop, *problem);
		return 0;
	});
}
