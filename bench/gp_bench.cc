// Benchmarks of the genetic library, in one process:
//   eval       node evaluations per second of compiled trees
//   breed N    selection + breeding seconds per generation at population N
//   quartic S [E]  one in-process quartic run with seed S (elitism E, default
//              the shipped config's): solved?, CPU seconds, best error ever and
//              in the last generation
//   defined    compiled trees with defined nodes against the same trees
//              with every body written out by hand
//   records    a scored 500-record quartic population (generation 10)
//              parsed, checked and written again: each in ms (CPU time of
//              this thread), together in MB/s, and the same read token by
//              token (any other layout) against it; GP_BENCH_RECORDS=FILE
//              also writes the population to FILE
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <time.h>

#include "gp/evolve.hpp"
#include "gp/nodes.hpp"
#include "gp/ops.hpp"
#include "gp/program.hpp"
#include "gp/records.hpp"
#include "gp/score.hpp"
#include "problems/load.hpp"

using Clock = std::chrono::steady_clock;

static double seconds_since(Clock::time_point t0) {
	return std::chrono::duration<double>(Clock::now() - t0).count();
}

// This process's CPU time in seconds.
static double process_cpu_seconds() {
	timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// This thread's CPU time in seconds.
static double cpu_seconds() {
	timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

static gp::Config quartic_config() {
	gp::Config cfg;
	cfg.load(gp::share_dir() + "/configs/quartic.cfg");
	return cfg;
}

static int bench_eval() {
	gp::Config cfg = quartic_config();
	cfg.set_override("Iflz=0");  // every node of every tree is evaluated: an exact count
	auto problem = gp::load_problem(cfg);
	std::vector<gp::Tree> trees;
	size_t nodes = 0;
	for (int i = 0; i < 200; i++) {
		gp::Rng rng(1, 1, std::to_string(i), "bench");
		trees.push_back(gp::full_tree(problem->nodes(), rng, 100));
		nodes += trees.back().size();
	}
	double x[1] = {0.3}, sink = 0;
	long rounds = 0;
	auto t0 = Clock::now();
	double elapsed;
	do {
		for (int r = 0; r < 100; r++, rounds++)
			for (const auto& t : trees) sink += gp::evaluate(t, x, nullptr), x[0] += 1e-9;
		elapsed = seconds_since(t0);
	} while (elapsed < 1.0);
	std::printf("eval\t%.3g node evaluations/s\tone point at a time (%zu-node trees on average, sink %g)\n",
	            double(nodes) * rounds / elapsed, nodes / trees.size(), sink != 0 ? 1.0 : 0.0);
	// Compiled programs, as the simulation step loop runs them.
	std::vector<gp::Program> programs;
	for (const auto& t : trees) programs.push_back(gp::compile(t));
	rounds = 0;
	t0 = Clock::now();
	do {
		for (int r = 0; r < 100; r++, rounds++)
			for (const auto& p : programs) sink += gp::run(p, x, nullptr), x[0] += 1e-9;
		elapsed = seconds_since(t0);
	} while (elapsed < 1.0);
	std::printf("eval\t%.3g node evaluations/s\tcompiled programs, one point at a time\n",
	            double(nodes) * rounds / elapsed);
	// The regression path: every node over a block of 20 points.
	std::vector<double> xs(20), out(20);
	for (int i = 0; i < 20; i++) xs[i] = -1 + 0.1 * i;
	const double* cols[1] = {xs.data()};
	rounds = 0;
	t0 = Clock::now();
	do {
		for (int r = 0; r < 100; r++, rounds++)
			for (const auto& t : trees) gp::evaluate_points(t, cols, 1, 20, out.data()), sink += out[3];
		elapsed = seconds_since(t0);
	} while (elapsed < 1.0);
	std::printf("eval\t%.3g node evaluations/s\t20 points at a time\n", double(nodes) * 20 * rounds / elapsed);
	return 0;
}

// t with each defined node written out by hand: its body, every use of an
// argument replaced by a copy of that argument's subtree.
static void by_hand(const gp::NodeSet& set, const gp::Tree& t, size_t i, std::vector<gp::Node>& out,
                    const std::vector<std::vector<gp::Node>>* args, size_t& budget) {
	if (budget == 0) return;  // too large by hand: left out
	budget--;
	const gp::Node& n = t.nodes[i];
	if (n.op == gp::Op::Arg) {
		if (out.size() + (*args)[n.index].size() > 2000) {
			budget = 0;
			return;
		}
		out.insert(out.end(), (*args)[n.index].begin(), (*args)[n.index].end());
		return;
	}
	std::vector<std::vector<gp::Node>> given;
	size_t c = i + 1;
	for (int k = 0; k < n.arity; k++) {
		given.emplace_back();
		by_hand(set, t, c, given.back(), args, budget);
		c += t.nodes[c].size;
	}
	if (n.op == gp::Op::Call) return by_hand(set, set.definitions()[n.index].body, 0, out, &given, budget);
	out.push_back(n);
	for (const auto& g : given) out.insert(out.end(), g.begin(), g.end());
}

static int bench_defined() {
	gp::Config cfg = quartic_config();
	cfg.set_override("Iflz=0");
	cfg.set_override("nodes=" + gp::share_dir() + "/nodes/shaping.sx");
	auto problem = gp::load_problem(cfg);
	const gp::NodeSet& set = problem->nodes();
	// Two kinds of tree: defined nodes whose arguments are leaves (the
	// program is the hand-written one), put in place of terminals of trees
	// of the built-in nodes; and trees grown with every kind, any arguments.
	gp::NodeSet builtin = set;
	for (const gp::Definition& d : set.definitions()) builtin.enable(d.name, false);
	for (int leaves_only = 1; leaves_only >= 0; leaves_only--) {
		std::vector<gp::Program> defined, hand;
		size_t hand_nodes = 0, calls = 0;
		for (int i = 0, tried = 0; i < 200; i++) {
			gp::Rng rng(2, 1, std::to_string(tried++), "bench");
			gp::Tree t;
			if (leaves_only) {
				gp::Tree base = gp::full_tree(builtin, rng, 60);
				for (const gp::Node& n : base.nodes) {
					if (n.arity > 0 || !rng.chance(0.3)) {
						t.nodes.push_back(n);
						continue;
					}
					size_t d = rng.below(set.definitions().size());
					int arity = set.definitions()[d].arity;
					t.nodes.push_back(gp::Node{gp::Op::Call, uint8_t(arity), uint16_t(d), 1, 0});
					for (int a = 0; a < arity; a++)
						t.nodes.push_back(a == 0 ? n : gp::Node{gp::Op::Const, 0, 0, 1, rng.normal(0, 1)});
				}
				gp::fix_sizes(t);
			} else {
				t = gp::grow_tree(set, rng, 40);
			}
			gp::Tree h;
			size_t budget = 20000;
			by_hand(set, t, 0, h.nodes, nullptr, budget);
			// Nested defined nodes written out by hand can grow without
			// bound (a cube of a cube ...): such trees are left out.
			if ((budget == 0 || h.size() > 1000) && tried < 100000) {
				i--;
				continue;
			}
			for (const gp::Node& n : t.nodes) calls += n.op == gp::Op::Call;
			gp::fix_sizes(h);
			hand_nodes += h.size();
			defined.push_back(gp::compile(t, set));
			hand.push_back(gp::compile(h));
		}
		// Alternating rounds, so both see the same machine load.
		double x[1] = {0.3}, sink = 0, t_defined = 0, t_hand = 0;
		for (int round = 0; round < 40; round++)
			for (int which = 0; which < 2; which++) {
				const auto& ps = which ? hand : defined;
				auto t0 = Clock::now();
				for (int r = 0; r < 25; r++)
					for (const auto& p : ps) sink += gp::run(p, x, nullptr), x[0] += 1e-9;
				(which ? t_hand : t_defined) += seconds_since(t0);
			}
		std::printf("defined\t%s: defined/hand-written time %.2f (aim <= 1.00; %zu defined nodes, %.1f-node "
		            "trees by hand, sink %g)\n",
		            leaves_only ? "leaf arguments" : "any arguments", t_defined / t_hand, calls,
		            double(hand_nodes) / double(hand.size()), sink != 0 ? 1.0 : 0.0);
		std::fflush(stdout);
	}
	return 0;
}

static int bench_breed(long n) {
	gp::Config cfg = quartic_config();
	cfg.set_override("population=" + std::to_string(n));
	auto problem = gp::load_problem(cfg);
	auto pop = gp::init_population(*problem, cfg, nullptr);
	gp::score_population(pop, *problem, gp::EvalContext{}, true, 1, {});
	int gens = 0;
	auto t0 = Clock::now();
	double elapsed;
	do {
		auto parents = gp::tournament_select(pop, cfg, 2);
		auto children = gp::breed(parents, *problem, cfg, 2);
		gens++;
		elapsed = seconds_since(t0);
	} while (elapsed < 0.5 || gens < 3);
	std::printf("breed\t%ld\t%.6f s/generation\t%.3g us/individual\n", n, elapsed / gens, 1e6 * elapsed / gens / n);
	return 0;
}

static int bench_records() {
	gp::Config cfg = quartic_config();
	cfg.set_override("seed=1");
	auto problem = gp::load_problem(cfg);
	gp::EvalContext ctx;
	ctx.seed = 1, ctx.generations = int(cfg.integer("generations"));
	auto pop = gp::init_population(*problem, cfg, nullptr);
	// Ten generations: trees as large as a run's middle has them.
	for (int g = 1;; g++) {
		gp::score_population(pop, *problem, ctx, true, 1, {});
		if (g == 10) break;
		pop = gp::breed(gp::tournament_select(pop, cfg, g + 1), *problem, cfg, g + 1);
	}
	std::string text;
	for (const auto& ind : pop) gp::write_individual(text, ind, problem->nodes());
	if (const char* dump = std::getenv("GP_BENCH_RECORDS")) {
		FILE* f = std::fopen(dump, "w");
		if (f) std::fwrite(text.data(), 1, text.size(), f), std::fclose(f);
	}
	// Alternating: read the text, then write what was read; both timed in
	// the CPU time of this thread, so a loaded machine does not count.
	double t_read = 0, t_check = 0, t_write = 0, t_tokens = 0, t_kept_read = 0, t_kept_write = 0, t_served_read = 0,
	       t_served_write = 0, t_text_read = 0, t_text_write = 0;
	// As the serving tools read: each generation into the room of the one before.
	std::vector<gp::Individual> served, text_only;
	long rounds = 0;
	size_t sink = 0;
	int limit = int(cfg.integer("nodeLimit"));
	do {
		std::string copy = text;  // parse_population takes its text
		double t0 = cpu_seconds();
		auto back = gp::parse_population(std::move(copy), "bench", problem->nodes(), limit);
		double t1 = cpu_seconds();
		gp::check_records(back, *problem, cfg, "bench", true);
		t_check += cpu_seconds() - t1;
		t_read += t1 - t0;
		// Written into room made first, as write_records writes (its buffer
		// reserved once), not into a string grown as it fills.
		t0 = cpu_seconds();
		std::string out;
		out.reserve(text.size());
		for (const auto& ind : back) gp::write_individual(out, ind, problem->nodes());
		t_write += cpu_seconds() - t0;
		if (out != text) throw std::runtime_error("records bench: written records differ from those read");
		// The same text token by token (the reader of any other layout, and
		// the one every record went through before the written layout had its own).
		t0 = cpu_seconds();
		gp::Reader tokens(text, "bench");
		std::vector<gp::Individual> slow;
		slow.reserve(back.size());
		for (gp::Token t; (t = tokens.next_token()).kind != gp::Token::End;)
			slow.push_back(gp::read_tokens(tokens, t, problem->nodes(), limit));
		t_tokens += cpu_seconds() - t0;
		if (slow.size() != back.size()) throw std::runtime_error("records bench: the token reader read another count");
		// As the tools that change no tree read and write them (gp-sim,
		// gp-select): each record's (ctl ...) text kept and copied.
		copy = text;
		t0 = cpu_seconds();
		auto kept = gp::parse_population(std::move(copy), "bench", problem->nodes(), limit, true);
		t1 = cpu_seconds();
		std::string out_kept;
		out_kept.reserve(text.size());
		for (const auto& ind : kept) gp::write_individual(out_kept, ind, problem->nodes());
		t_kept_write += cpu_seconds() - t1;
		t_kept_read += t1 - t0;
		if (out_kept != text) throw std::runtime_error("records bench: records written from their kept text differ");
		// Read into the room of the generation before, in a reading mode, and
		// written: the two times added to read and write.
		auto into = [&](std::vector<gp::Individual>& room, int mode, double& read, double& write, const char* what) {
			std::string in = text;
			double a = cpu_seconds();
			gp::parse_population_into(room, std::move(in), "bench", problem->nodes(), limit, mode);
			double b = cpu_seconds();
			std::string written;
			written.reserve(text.size());
			for (const auto& ind : room) gp::write_individual(written, ind, problem->nodes());
			write += cpu_seconds() - b;
			read += b - a;
			if (written != text) throw std::runtime_error(std::string("records bench: records read ") + what + " differ");
		};
		into(served, 1, t_served_read, t_served_write, "into reused room");
		// As gp-select serving reads them: the text kept, no tree built.
		into(text_only, gp::kCtlTextOnly, t_text_read, t_text_write, "without their trees");
		sink += out.size();
		rounds++;
	} while (t_read + t_check + t_write < 1.0 || rounds < 10);
	double r = t_read / rounds, c = t_check / rounds, w = t_write / rounds, mb = double(text.size()) / 1e6;
	std::printf("records	%zu records, %.0f KB: read %.3f ms, checked %.3f ms, written %.3f ms, together %.3f ms, "
	            "%.0f MB/s (aim <= 1 ms, >= 200 MB/s)\n",
	            pop.size(), 1e3 * mb, 1e3 * r, 1e3 * c, 1e3 * w, 1e3 * (r + c + w), mb / (r + c + w));
	std::printf("records	the same read token by token (any other layout): %.3f ms, %.2f times the written layout's read\n",
	            1e3 * t_tokens / rounds, t_tokens / t_read);
	double kr = t_kept_read / rounds, kw = t_kept_write / rounds;
	std::printf("records	as gp-sim and gp-select read and write them ((ctl ...) text kept): read %.3f ms, checked %.3f ms, "
	            "written %.3f ms, together %.3f ms, %.0f MB/s\n",
	            1e3 * kr, 1e3 * c, 1e3 * kw, 1e3 * (kr + c + kw), mb / (kr + c + kw));
	double sr = t_served_read / rounds, sw = t_served_write / rounds;
	std::printf("records	as the serving tools read and write them (text kept, into the room of the generation before): "
	            "read %.3f ms, checked %.3f ms, written %.3f ms, together %.3f ms, %.0f MB/s\n",
	            1e3 * sr, 1e3 * c, 1e3 * sw, 1e3 * (sr + c + sw), mb / (sr + c + sw));
	double tr = t_text_read / rounds, tw = t_text_write / rounds;
	std::printf("records	as gp-select serving reads and writes them (text kept, no tree built, into reused room): "
	            "read %.3f ms, checked %.3f ms, written %.3f ms, together %.3f ms, %.0f MB/s\n",
	            1e3 * tr, 1e3 * c, 1e3 * tw, 1e3 * (tr + c + tw), mb / (tr + c + tw));
	return sink ? 0 : 1;
}

static int bench_quartic(uint64_t seed, const char* elitism) {
	gp::Config cfg = quartic_config();
	cfg.set_override("seed=" + std::to_string(seed));
	if (elitism) cfg.set_override(std::string("elitism=") + elitism);
	double t0 = process_cpu_seconds();
	auto problem = gp::load_problem(cfg);
	int gens = int(cfg.integer("generations"));
	gp::EvalContext ctx;
	ctx.seed = seed, ctx.generations = gens;
	auto pop = gp::init_population(*problem, cfg, nullptr);
	double best_error = INFINITY, last_error = INFINITY;
	for (int g = 1;; g++) {
		gp::score_population(pop, *problem, ctx, true, 1, {});
		last_error = INFINITY;
		for (const auto& ind : pop) last_error = std::min(last_error, ind.terms[0].second);
		best_error = std::min(best_error, last_error);
		if (g == gens) break;
		pop = gp::breed(gp::tournament_select(pop, cfg, g + 1), *problem, cfg, g + 1);
	}
	std::printf("quartic\t%llu\t%s\t%.4f s\tbest error %.3g\tlast generation %.3g\telitism %ld\n",
	            (unsigned long long)seed, best_error <= 0.2 ? "solved" : "unsolved", process_cpu_seconds() - t0, best_error,
	            last_error, cfg.integer("elitism"));
	return 0;
}

int main(int argc, char** argv) {
	std::string what = argc > 1 ? argv[1] : "";
	try {
		if (what == "eval") return bench_eval();
		if (what == "defined") return bench_defined();
		if (what == "records") return bench_records();
		if (what == "breed" && argc > 2) return bench_breed(std::atol(argv[2]));
		if (what == "quartic" && argc > 2)
			return bench_quartic(std::strtoull(argv[2], nullptr, 10), argc > 3 ? argv[3] : nullptr);
	} catch (const std::exception& e) {
		std::fprintf(stderr, "gp_bench: %s\n", e.what());
		return 1;
	}
	std::fprintf(stderr, "usage: gp_bench eval | defined | records | breed N | quartic SEED [ELITISM]\n");
	return 2;
}
