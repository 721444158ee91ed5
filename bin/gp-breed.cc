// gp-breed: makes the next generation from selected parents.
#include "gp/cli.hpp"
#include "gp/evolve.hpp"
#include "gp/generations.hpp"
#include "gp/records.hpp"
#include "problems/load.hpp"

static const char usage[] =
    "usage: gp-breed -c CFG [-s SEED] [-g GEN] [--crowd] [--serve] [--KEY=VALUE ...] [FILE|-]\n"
    "Breeds generation GEN+1 (GEN defaults to the parents' generation) by\n"
    "crossover, mutation and copying; each child records its parents and op.\n"
    "With --crowd the input is the whole scored population, paired at random\n"
    "for deterministic crowding (see gp-select --crowd).  With the elitism key\n"
    "the first N parents of each group are copied unchanged (op elite).\n"
    "  --crowd         pair the scored population for deterministic crowding\n"
    "  --serve         breed every generation of a stream of generations on standard\n"
    "                  input (gp-stream(5)): the parents of GEN, ended by\n"
    "                  '; end generation GEN', answered by generation GEN+1 and its\n"
    "                  end line (by crowding where the config crowds GEN+1)\n";

// Children written as they are made, a megabyte at a time: a large
// generation is never held whole, as records or as text.
struct ChildWriter {
	const gp::NodeSet& nodes;
	std::string& text;
	void operator()(gp::Individual&& child) {
		gp::write_individual(text, child, nodes);
		if (text.size() >= (1 << 20)) gp::write_stdout(text), text.clear();
	}
};

// Generation gen+1 from parents (repeats allowed; `order` lists the records
// read, each once, in their order on the input) or, crowding, from the
// whole population; written after what `text` holds.
static void children(const std::vector<gp::Individual>& read, const std::vector<size_t>& order,
                     const gp::Problem& problem, const gp::Config& cfg, int gen, bool crowd, std::string& text) {
	ChildWriter out{problem.nodes(), text};
	if (crowd) {
		for (gp::Individual& child : gp::crowd_children(read, problem, cfg, gen + 1)) out(std::move(child));
		return;
	}
	// Parents are reused in turn when there are fewer than `population`.
	size_t want = size_t(cfg.integer("population")), have = order.size();
	std::vector<const gp::Individual*> parents;
	parents.reserve(std::max(want, have));
	for (size_t k : order) parents.push_back(&read[k]);
	for (size_t k = have; k < want; k++) parents.push_back(parents[k % have]);
	if (parents.size() > want) parents.resize(want);
	gp::breed(parents, problem, cfg, gen + 1, out);
}

static int serve(const gp::Cli& cli, const gp::Problem& problem) {
	if (cli.has("--crowd") || cli.generation) throw gp::UsageError("--serve takes the generation and crowding from the stream and the config");
	gp::serving();
	gp::GenerationReader in(0);
	gp::GenerationText g;
	std::string text;  // room kept from generation to generation
	std::vector<size_t> order;
	std::vector<gp::Individual> parents;  // their room reused by the next generation's
	while (in.next(g)) {
		bool crowd = gp::crowding_generation(cli.cfg, g.generation + 1);
		// Selected parents repeat (one record may win many tournaments); a
		// population for crowding does not.
		// A parent chosen k times is on the stream k times: read once.
		gp::read_generation_into(parents, g, in.source(), problem, cli.cfg, crowd, false, !crowd, &order);
		if (parents.empty()) throw gp::InputError(in.source(), int(g.first_line), 1, "generation " + std::to_string(g.generation) + " has no parents");
		text.clear();
		children(parents, order, problem, cli.cfg, g.generation, crowd, text);
		text += gp::generation_end(g.generation + 1);
		gp::write_stdout(text);
	}
	return 0;
}

int main(int argc, char** argv) {
	return gp::run_tool("gp-breed", usage, {{"--crowd", false}, {"--serve", false}}, argc, argv, [](gp::Cli& cli) {
		if (cli.args.size() > 1) throw gp::UsageError("one input at most");
		std::string input = cli.args.empty() ? "-" : cli.args[0];
		auto problem = gp::load_problem(cli.cfg);
		if (cli.has("--serve")) {
			if (input != "-") throw gp::UsageError("--serve reads standard input");
			return serve(cli, *problem);
		}
		// A parent chosen k times (selection's repeats) is read once and
		// held once; a population for crowding has no repeats.
		bool crowd = cli.has("--crowd");
		std::string source = input == "-" ? "<stdin>" : input;
		std::vector<size_t> order;
		auto parents = gp::parse_population(gp::read_file(input), source, problem->nodes(),
		                                    int(cli.cfg.integer("nodeLimit")), false, !crowd, 1, &order);
		gp::check_records(parents, *problem, cli.cfg, source, crowd);
		int gen = cli.generation ? cli.generation : parents[order[0]].gen;
		std::string text;
		children(parents, order, *problem, cli.cfg, gen, crowd, text);
		gp::write_stdout(text);
		return 0;
	});
}
