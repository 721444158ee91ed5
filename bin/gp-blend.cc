// gp-blend: makes one blend record from the best of two evolved files (a
// walker and a balancer, say).  The work is in lib/sim/blend.cc.
#include "gp/cli.hpp"
#include "gp/problem.hpp"
#include "gp/records.hpp"
#include "problems/load.hpp"
#include "sim/blend.hpp"
#include "sim/character_problem.hpp"

static const char usage[] =
    "usage: gp-blend -c CFG [--stable-name NAME] [--unstable-name NAME] STABLE_FILE UNSTABLE_FILE\n"
    "Writes the blend of the first record of each file: the first drives while the character is\n"
    "stable, the second when it is not (sets named walk and balance unless given).\n"
    "  --stable-name NAME    the stable set's name (default walk)\n"
    "  --unstable-name NAME  the unstable set's name (default balance)\n";

// The first record of a file (the files of runs are ranked best first),
// checked to carry every controller of one set.
static gp::Individual first_record(const std::string& path, const gp::Problem& problem, const gp::Cli& cli,
                                   const std::vector<std::string>& controllers) {
	std::string source = path == "-" ? "standard input" : path;
	auto pop = gp::read_population(path, problem.nodes(), int(cli.cfg.integer("nodeLimit")));
	if (pop.empty()) throw gp::InputError(source, 1, 1, "no records");
	try {
		sim::check_blendable(pop[0], controllers);
	} catch (const std::runtime_error& e) {
		throw gp::InputError(source, 1, 1, e.what());
	}
	return pop[0];
}

int main(int argc, char** argv) {
	return gp::run_tool("gp-blend", usage, {{"--stable-name", true}, {"--unstable-name", true}}, argc, argv, [](gp::Cli& cli) {
		if (cli.args.size() != 2) throw gp::UsageError("give two files: STABLE_FILE UNSTABLE_FILE");
		std::string stable_set = cli.has("--stable-name") ? cli.get("--stable-name") : "walk";
		std::string unstable_set = cli.has("--unstable-name") ? cli.get("--unstable-name") : "balance";
		for (const std::string& s : {stable_set, unstable_set})
			if (!sim::is_set_name(s)) throw gp::UsageError("'" + s + "' is not a set name: use letters, digits, - and _");
		if (stable_set == unstable_set) throw gp::UsageError("the stable and unstable sets need different names");
		auto problem = gp::load_problem(cli.cfg);
		// A physics character says which controllers each set must carry.
		std::vector<std::string> controllers;
		if (auto* c = dynamic_cast<const sim::CharacterProblem*>(problem.get())) controllers = c->base_controller_names();
		gp::Individual stable = first_record(cli.args[0], *problem, cli, controllers);
		gp::Individual unstable = first_record(cli.args[1], *problem, cli, controllers);
		gp::write_records({sim::make_blend(stable, unstable, stable_set, unstable_set, controllers)}, *problem);
		return 0;
	});
}
