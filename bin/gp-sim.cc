// gp-sim: scores each record of a stream and writes it back with its fitness.
#include <cmath>
#include <cstdio>

#include "gp/cli.hpp"
#include "gp/file.hpp"
#include "gp/generations.hpp"
#include "gp/records.hpp"
#include "gp/score.hpp"
#include "gp/sexpr.hpp"
#include "problems/load.hpp"
#include "sim/bvh.hpp"
#include "sim/clip_record.hpp"
#include "sim/gait.hpp"
#include "sim/trace.hpp"

static const char usage[] =
    "usage: gp-sim -c CFG [-s SEED] [-g GEN] [-j N] [-v] [--trace FILE] [--bvh FILE] [--gait [--tests] [--gait-height H]] [--serve] [--KEY=VALUE ...] [FILE|-]\n"
    "Scores every record and writes it back with (fitness X), (terms ...) and\n"
    "(steps N), with (failed 1) when it broke a hard constraint.\n"
    "  --trace FILE    write the first record's motion, a frame a step, to FILE\n"
    "  --bvh FILE      write the first record's motion in its first test as a BVH\n"
    "                  clip of the character's (mocap ...) hierarchy, a frame a step\n"
    "  --gait          replay each record instead and write a table of its measured\n"
    "                  gait: upright, rear-foot travel, drift, steps of each foot\n"
    "  --tests         with --gait: a line for every test of the fitness, not only the first\n"
    "  --gait-height H the main body's lowest upright height (default 3/4 of its start)\n"
    "  --serve         score every generation of a stream of generations on standard\n"
    "                  input (gp-stream(5)), each at the generation its\n"
    "                  '; end generation G' line names, answered by\n"
    "                  '; scoring generation G', its scored records and its end line\n";

// --gait: one line per record of what its replay shows (sim/gait.hpp).
static int gait_table(const gp::Cli& cli, const gp::Problem& problem, const std::vector<gp::Individual>& pop,
                      gp::EvalContext ctx) {
	auto* character = dynamic_cast<const sim::CharacterProblem*>(&problem);
	if (!character) throw std::runtime_error("--gait needs a physics character");
	sim::GaitRules rules;
	if (cli.has("--gait-height")) {
		double h;
		if (!gp::parse_number(cli.get("--gait-height"), h) || !(h >= 0) || !std::isfinite(h))
			throw gp::UsageError("--gait-height needs a height of 0 or more");
		rules.min_height = h;
	}
	bool each = cli.has("--tests");
	std::string out = (each ? sim::gait_tests_header() : sim::gait_header()) + "\n";
	for (const gp::Individual& ind : pop) {
		if (cli.generation == 0) ctx.generation = ind.gen;
		if (!each) {
			out += sim::gait_line(ind.id, sim::measure_gait(*character, ind, ctx, rules)) + "\n";
			continue;
		}
		for (const sim::GaitFacts& g : sim::measure_gait_tests(*character, ind, ctx, rules))
			out += sim::gait_line(ind.id, g, true) + "\n";
	}
	gp::write_stdout(out);
	return 0;
}

// --serve: a generation at a time, each answered before the next is read.
static int serve(const gp::Cli& cli, const gp::Problem& problem, gp::EvalContext ctx) {
	for (const char* o : {"--trace", "--bvh", "--gait", "--gait-height", "--tests"})
		if (cli.has(o)) throw gp::UsageError(std::string(o) + " does not go with --serve");
	if (cli.generation) throw gp::UsageError("--serve takes each generation from the stream, not -g");
	gp::serving();
	gp::GenerationReader in(0);
	gp::GenerationText g;
	std::string text;                // room kept from generation to generation,
	std::vector<gp::Individual> pop;  // and the records' own
	while (in.next(g)) {
		// Scoring changes no tree: each record's (ctl ...) text is written as read.
		gp::read_generation_into(pop, g, in.source(), problem, cli.cfg, true, true);
		// Said before the work, so the reader can time it.
		gp::write_stdout("; scoring generation " + std::to_string(g.generation) + "\n");
		ctx.generation = g.generation;
		std::function<void(size_t)> progress;
		if (cli.show_progress())
			progress = [&](size_t done) {
				std::fprintf(stderr, "\rgp-sim: generation %d: %zu/%zu scored", g.generation, done, pop.size());
			};
		gp::score_population(pop, problem, ctx, false, cli.jobs, progress);
		if (progress) std::fprintf(stderr, "\n");
		text.clear();
		for (const gp::Individual& ind : pop) gp::write_individual(text, ind, problem.nodes());
		text += gp::generation_end(g.generation);
		gp::write_stdout(text);
	}
	return 0;
}

int main(int argc, char** argv) {
	return gp::run_tool("gp-sim", usage, {{"--serve", false}, {"--trace", true}, {"--bvh", true}, {"--gait", false}, {"--gait-height", true}, {"--tests", false}}, argc, argv, [](gp::Cli& cli) {
		if (cli.args.size() > 1) throw gp::UsageError("one input at most");
		std::string input = cli.args.empty() ? "-" : cli.args[0];
		auto problem = gp::load_problem(cli.cfg);
		gp::EvalContext ctx;
		ctx.seed = uint64_t(cli.cfg.integer("seed"));
		ctx.generations = int(cli.cfg.integer("generations"));
		ctx.generation = cli.generation;
		if (cli.has("--serve")) {
			if (input != "-") throw gp::UsageError("--serve reads standard input");
			return serve(cli, *problem, ctx);
		}
		auto pop = gp::read_records(input, *problem, cli.cfg, true, true);
		if (cli.has("--gait")) return gait_table(cli, *problem, pop, ctx);
		if (cli.has("--gait-height")) throw gp::UsageError("--gait-height goes with --gait");
		if (cli.has("--tests")) throw gp::UsageError("--tests goes with --gait");
		std::function<void(size_t)> progress;
		if (cli.show_progress())
			progress = [&](size_t done) { std::fprintf(stderr, "\rgp-sim: %zu/%zu scored", done, pop.size()); };
		gp::score_population(pop, *problem, ctx, cli.generation == 0, cli.jobs, progress);
		if (progress) std::fprintf(stderr, "\n");
		if (cli.has("--trace") && !pop.empty()) {
			auto* tracer = dynamic_cast<const sim::TracingProblem*>(problem.get());
			if (!tracer) throw std::runtime_error("--trace needs a physics character");
			if (cli.generation == 0) ctx.generation = pop[0].gen;
			sim::Trace trace;
			tracer->trace(pop[0], ctx, &trace);
			std::string text;
			sim::write_trace(text, trace);
			std::string path = cli.get("--trace");
			try {
				gp::write_file(path, text);
			} catch (const std::runtime_error&) {
				throw std::runtime_error("cannot write trace " + path);
			}
		}
		if (cli.has("--bvh") && !pop.empty()) {
			auto* character = dynamic_cast<const sim::CharacterProblem*>(problem.get());
			if (!character || !character->character().mocap.declared)
				throw std::runtime_error("--bvh needs a character with a (mocap ...) clip");
			if (cli.generation == 0) ctx.generation = pop[0].gen;
			std::string text = sim::write_bvh(sim::record_clip(*character, pop[0], ctx));
			std::string path = cli.get("--bvh");
			try {
				gp::write_file(path, text);
			} catch (const std::runtime_error&) {
				throw std::runtime_error("cannot write clip " + path);
			}
		}
		gp::write_records(pop, *problem);
		return 0;
	});
}
