// Simulation throughput: scoring against a bare ODE loop stepping the same
// character with fixed torques (those the scored runs applied, so both loops
// make the same motions and contacts), on two workloads: biped-feet with
// eight random controllers of about 150 nodes (sim.*) and the shipped
// evolved walkers of biped-walk-staged (sim.evolved.*); and how many steps
// early exit leaves per individual; and the cost of the controllers' machine
// code (gp::Jit) against scoring.  Prints "key value" lines.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "gp/jit.hpp"
#include "gp/ops.hpp"
#include "gp/problem.hpp"
#include "gp/records.hpp"
#include "problems/load.hpp"
#include "sim/character_problem.hpp"

using Clock = std::chrono::steady_clock;

static double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
// CPU time of this thread: what the scored and bare loops are compared by,
// so a loaded machine's other work does not count.
static double cpu_seconds() {
	timespec t;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
	return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The character with its shipped config's node set and world settings.
static std::unique_ptr<sim::CharacterProblem> load(const std::string& name) {
	gp::Config cfg;
	cfg.load(gp::share_dir() + "/configs/" + name + ".cfg");
	std::unique_ptr<gp::Problem> p = gp::load_problem(cfg);
	return std::unique_ptr<sim::CharacterProblem>(dynamic_cast<sim::CharacterProblem*>(p.release()));
}

static gp::Individual random_individual(const sim::CharacterProblem& p, long i, int limit) {
	gp::Rng rng(3, 0, gp::make_id(0, i), "bench");
	gp::Individual ind = gp::random_individual(p.nodes(), p.controller_names(), rng, limit, true);
	ind.id = gp::make_id(0, i);
	return ind;
}

// The world alone replaying torques recorded from a scored run: the same
// bodies, joints, contacts and trajectories, with no sensing, controllers
// or fitness.  Returns the steps taken.
static long replay(sim::World& world, const std::vector<double>& torques, size_t n) {
	world.reset();
	long steps = 0;
	for (size_t at = 0; at + n <= torques.size(); at += n) {
		world.add_torques(&torques[at]);
		world.step();
		steps++;
	}
	return steps;
}

// Controllers with their torques recorded in an untimed first pass: the
// scored runs and the replays of them.
struct Workload {
	std::vector<gp::Individual> inds;
	std::vector<std::vector<double>> runs;
	long steps = 0, nodes = 0;
};

static void record(sim::CharacterEvaluator& e, const sim::CharacterProblem& p, const gp::EvalContext& ctx,
                   gp::Individual ind, Workload& w) {
	const size_t n = p.character().angles.size();
	w.nodes += long(ind.node_count());
	w.runs.emplace_back();
	std::vector<double>& rec = w.runs.back();
	sim::StepObserver keep = [&](const sim::StepView& v) { rec.insert(rec.end(), v.torques, v.torques + n); };
	w.steps += e.run(ind, ctx, nullptr, &keep).steps;
	w.inds.push_back(std::move(ind));
}

static double median(std::vector<double> v) {
	std::sort(v.begin(), v.end());
	return v[v.size() / 2];
}

// Scored and bare in turns, individual by individual, so that both see the
// machine as it is at that moment (on a shared VM the speed of a core
// changes from second to second); five rounds, and the median of the five
// ratios of the rounds' sums.  Prints the lines of one workload.
static bool compare(sim::CharacterEvaluator& e, const sim::CharacterProblem& p, const gp::EvalContext& ctx,
                    const Workload& w, const char* key, const char* what) {
	const int rounds = 5;
	const size_t n = p.character().angles.size();
	std::vector<double> scored(rounds), bare(rounds), ratio(rounds);
	sim::World world(p.character(), p.world_settings());
	for (int k = 0; k < rounds; k++) {
		double t_scored = 0, t_bare = 0;
		long bare_steps = 0;
		for (size_t i = 0; i < w.inds.size(); i++) {
			double t0 = cpu_seconds();
			e.evaluate(w.inds[i], ctx);
			double t1 = cpu_seconds();
			bare_steps += replay(world, w.runs[i], n);
			double t2 = cpu_seconds();
			t_scored += t1 - t0, t_bare += t2 - t1;
		}
		if (bare_steps != w.steps) {
			std::fprintf(stderr, "sim_bench: the replay took %ld steps, the scored runs %ld\n", bare_steps, w.steps);
			return false;
		}
		scored[k] = double(w.steps) / t_scored;
		bare[k] = double(w.steps) / t_bare;
		ratio[k] = scored[k] / bare[k];
	}
	std::printf("%s.steps_per_second.scored %.0f\n", key, median(scored));
	std::printf("%s.steps_per_second.bare %.0f\n", key, median(bare));
	std::printf("%s.nodes_per_individual %.0f\n", key, double(w.nodes) / double(w.inds.size()));
	std::printf("%s.scored_over_bare %.3f (%s; CPU time, individual by individual, median of %d rounds, %.3f to %.3f; "
	            "aim >= 0.95)\n",
	            key, median(ratio), what, rounds, *std::min_element(ratio.begin(), ratio.end()),
	            *std::max_element(ratio.begin(), ratio.end()));
	return true;
}

// What making the controllers' machine code costs (gp::Jit, remade for
// every individual) against scoring the individual, in CPU time.
static void jit_share(sim::CharacterEvaluator& e, const sim::CharacterProblem& p, const gp::EvalContext& ctx,
                      const std::vector<gp::Individual>& inds, const char* key, const char* what) {
	gp::Jit jit;
	double t_jit = 0, t_scored = 0;
	// A tree of a symmetric pair is made into two-lane code, as scoring makes it.
	const sim::CharacterSpec& spec = p.character();
	auto paired = [&spec](const std::string& name) {
		if (!spec.symmetry.declared || spec.layout == sim::Layout::Single) return false;
		for (size_t a = 0; a < spec.angles.size(); a++)
			if (spec.angles[a].name == name) return spec.symmetry.pair_of(int(a)) >= 0;
		return false;
	};
	for (const gp::Individual& ind : inds) {
		std::vector<gp::Program> programs;
		std::vector<const gp::Tree*> adfs = ind.adf_trees();
		for (const std::string& n : p.base_controller_names())
			if (const gp::Controller* c = ind.controller(n)) {
				programs.push_back(gp::compile(p.nodes().expand(c->tree, adfs)));
				programs.back().paired = paired(n);
			}
		double t0 = cpu_seconds();
		jit.compile({&programs});
		double t1 = cpu_seconds();
		e.evaluate(ind, ctx);
		t_jit += t1 - t0, t_scored += cpu_seconds() - t1;
	}
	std::printf("%s.jit_compile_share %.4f (CPU time of making the controllers' machine code over scoring, %s; "
	            "%.1f us an individual)\n",
	            key, t_jit / t_scored, what, 1e6 * t_jit / double(inds.size()));
}

int main(int argc, char** argv) {
	long budget = argc > 1 ? std::atol(argv[1]) : 100000;  // steps to time each way, each round
	gp::EvalContext ctx;
	ctx.generation = 1, ctx.generations = 50;

	// The heaviest controllers a run can have: random trees at the node
	// limit, eight of about 150 nodes.
	auto p = load("biped-feet");
	sim::CharacterEvaluator e(*p);
	Workload random;
	while (random.steps < budget) record(e, *p, ctx, random_individual(*p, long(random.inds.size()), 150), random);
	if (!compare(e, *p, ctx, random, "sim", "random trees at the node limit")) return 1;

	// Evolved controllers as runs make them: the shipped walkers of
	// biped-walk-staged (share/blends/README), scored over and over.
	{
		gp::Config cfg;
		cfg.load(gp::share_dir() + "/configs/biped-walk-staged.cfg");
		auto q = load("biped-walk-staged");
		sim::CharacterEvaluator f(*q);
		Workload evolved;
		std::vector<gp::Individual> walkers;
		for (const char* name : {"walker-full.sx", "walker-staged.sx"})
			for (gp::Individual& ind : gp::read_records(gp::share_dir() + "/blends/" + name, *q, cfg, false))
				walkers.push_back(std::move(ind));
		while (evolved.steps < budget)
			for (const gp::Individual& ind : walkers) record(f, *q, ctx, ind, evolved);
		if (!compare(f, *q, ctx, evolved, "sim.evolved", "the shipped walkers of biped-walk-staged")) return 1;
	}

	// A random generation 0: how far its individuals get before early exit.
	const int population = 200;
	long total = 0;
	auto t0 = Clock::now();
	for (int i = 0; i < population; i++) total += e.evaluate(random_individual(*p, 100000 + i, 150), ctx).steps;
	double spent = seconds_since(t0);
	std::printf("sim.mean_steps_per_individual %.1f\n", double(total) / population);
	std::printf("sim.max_steps %ld\n", p->max_steps());
	std::printf("sim.early_exit_saving %.3f\n", 1 - double(total) / (double(population) * double(p->max_steps())));
	std::printf("sim.individuals_per_second %.1f\n", population / spent);

	std::vector<gp::Individual> generation0;
	for (int i = 0; i < population; i++) generation0.push_back(random_individual(*p, 100000 + i, 150));
	jit_share(e, *p, ctx, generation0, "sim", "random generation 0");
	{
		gp::Config cfg;
		cfg.load(gp::share_dir() + "/configs/biped-walk-staged.cfg");
		auto q = load("biped-walk-staged");
		sim::CharacterEvaluator f(*q);
		std::vector<gp::Individual> walkers;
		for (int round = 0; round < 10; round++)
			for (const char* name : {"walker-full.sx", "walker-staged.sx"})
				for (gp::Individual& ind : gp::read_records(gp::share_dir() + "/blends/" + name, *q, cfg, false))
					walkers.push_back(std::move(ind));
		jit_share(f, *q, ctx, walkers, "sim.evolved", "the shipped walkers of biped-walk-staged");
	}
	return 0;
}
