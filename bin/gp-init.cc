// gp-init: writes generation 1, at random or from samples.
#include "gp/cli.hpp"
#include "gp/records.hpp"
#include "gp/evolve.hpp"
#include "problems/load.hpp"

static const char usage[] =
    "usage: gp-init -c CFG [-s SEED] [--samples FILE] [--KEY=VALUE ...]\n"
    "Writes `population` individuals of generation 1, one record per line.\n"
    "  --samples FILE  make initRecombinationFraction and initMutationFraction of them from these records\n";

int main(int argc, char** argv) {
	return gp::run_tool("gp-init", usage, {{"--samples", true}}, argc, argv, [](gp::Cli& cli) {
		if (!cli.args.empty()) throw gp::UsageError("unexpected argument '" + cli.args[0] + "'");
		auto problem = gp::load_problem(cli.cfg);
		std::vector<gp::Individual> samples;
		if (cli.has("--samples"))
			samples = gp::read_records(cli.get("--samples"), *problem, cli.cfg, true);
		auto pop = gp::init_population(*problem, cli.cfg, cli.has("--samples") ? &samples : nullptr);
		std::string out;
		for (const auto& ind : pop) gp::write_individual(out, ind, problem->nodes());
		gp::write_stdout(out);
		return 0;
	});
}
