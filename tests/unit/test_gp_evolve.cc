// Population steps (lib/gp/evolve.cc): initialisation, tournament selection,
// breeding, stats lines, island groups and deterministic crowding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "gp/evolve.hpp"
#include "gp/generations.hpp"
#include "gp/ops.hpp"
#include "gp/records.hpp"
#include "gp/runbook.hpp"
#include "problems/regression.hpp"
#include "gp/rng.hpp"
#include "gp/score.hpp"
#include "problems/load.hpp"
#include "gp_fixture.hpp"

using namespace gp;

namespace {

// A scored generation `gen` of n individuals in `groups` groups; fitness
// values repeat every `distinct` individuals so there are ties.
std::vector<Individual> scored_population(const TestProblem& p, int gen, int n, int groups = 1, int distinct = 1000000) {
	std::vector<Individual> pop;
	for (int k = 0; k < n; k++) {
		Rng rng(77, gen, make_id(gen, k), "test");
		Individual ind = random_individual(p.set, p.names, rng, 3 + int(rng.below(20)), rng.chance(0.5));
		ind.id = make_id(gen, k);
		ind.gen = gen;
		ind.group = k % groups;
		ind.scored = true;
		ind.fitness = -double((k * 7919) % n % distinct);
		ind.terms = {{"error", -ind.fitness}, {"hits", double(k % 5)}};
		pop.push_back(ind);
	}
	return pop;
}

std::vector<Individual> shuffled(std::vector<Individual> pop, uint64_t key) {
	Rng rng(key);
	for (size_t i = pop.size(); i > 1; i--) std::swap(pop[i - 1], pop[rng.below(i)]);
	return pop;
}

// Rank (0 = best) of every individual by id.
std::map<std::string, size_t> ranks(const std::vector<Individual>& pop) {
	std::map<std::string, size_t> r;
	auto sorted = ranked(pop);
	for (size_t i = 0; i < sorted.size(); i++) r[sorted[i].id] = i;
	return r;
}

bool is_mutation(const std::string& op) { return op == "grow" || op == "shrink" || op == "switch" || op == "cycle"; }

// The quartic regression problem, for the island and crowding tests.
gp::Config quartic_config(const std::vector<std::string>& overrides) {
	gp::Config cfg;
	cfg.set_override("character=" + gp::share_dir() + "/characters/quartic.sx");
	for (const auto& o : overrides) cfg.set_override(o);
	return cfg;
}

std::vector<gp::Individual> scored_quartic(const gp::Config& cfg, const gp::Problem& p) {
	auto pop = gp::init_population(p, cfg, nullptr);
	gp::score_population(pop, p, gp::EvalContext{}, true, 1, {});
	return pop;
}

}  // namespace

// ---------------------------------------------------------------------------
// Initialisation

TEST(Init, IdsGenerationAndDeterminism) {
	TestProblem p({"a", "b"});
	Config cfg = overrides({"population=40", "nodeLimit=30", "seed=11"});
	auto pop = init_population(p, cfg, nullptr);
	ASSERT_EQ(pop.size(), 40u);
	for (size_t k = 0; k < pop.size(); k++) {
		EXPECT_EQ(pop[k].id, "g1.i" + std::to_string(k));
		EXPECT_EQ(pop[k].gen, 1);
		EXPECT_EQ(pop[k].group, 0);
		EXPECT_FALSE(pop[k].scored);
		ASSERT_EQ(pop[k].controllers.size(), 2u);
		EXPECT_EQ(pop[k].controllers[0].name, "a");
		EXPECT_LE(pop[k].controllers[1].tree.size(), 30u);
	}
	EXPECT_EQ(records_text(init_population(p, cfg, nullptr), p.set), records_text(pop, p.set));
	Config other = overrides({"population=40", "nodeLimit=30", "seed=12"});
	EXPECT_NE(records_text(init_population(p, other, nullptr), p.set), records_text(pop, p.set));
}

TEST(Init, GroupsAreDealtInTurn) {
	TestProblem p;
	Config cfg = overrides({"population=12", "evolutionType=multiGroup", "numGroups=3"});
	auto pop = init_population(p, cfg, nullptr);
	for (size_t k = 0; k < pop.size(); k++) EXPECT_EQ(pop[k].group, int(k % 3));
	// numGroups counts only with multiGroup.
	for (const Individual& ind : init_population(p, overrides({"population=12", "numGroups=3"}), nullptr))
		EXPECT_EQ(ind.group, 0);
}

TEST(Init, FromSamples) {
	TestProblem p;
	auto samples = scored_population(p, 9, 5);
	samples[0].extra.push_back(parse_all("(note sample)", "t")[0]);
	Config cfg = overrides({"population=50", "initRecombinationFraction=0.6", "initMutationFraction=0.2", "nodeLimit=40"});
	auto pop = init_population(p, cfg, &samples);
	ASSERT_EQ(pop.size(), 50u);
	std::set<std::string> sample_ids;
	for (const Individual& s : samples) sample_ids.insert(s.id);
	for (size_t k = 0; k < pop.size(); k++) {
		const Individual& ind = pop[k];
		EXPECT_EQ(ind.id, make_id(1, long(k)));
		EXPECT_EQ(ind.gen, 1);
		EXPECT_FALSE(ind.scored);
		EXPECT_TRUE(ind.terms.empty());
		EXPECT_TRUE(ind.extra.empty());
		if (k < 30) {
			EXPECT_EQ(ind.op, "crossover");
			ASSERT_EQ(ind.parents.size(), 2u);
		} else if (k < 40) {
			EXPECT_TRUE(is_mutation(ind.op) || ind.op == "copy") << ind.op;
			ASSERT_EQ(ind.parents.size(), 1u);
		} else {
			EXPECT_TRUE(ind.op == "init-grow" || ind.op == "init-full") << ind.op;
			EXPECT_TRUE(ind.parents.empty());
		}
		for (const std::string& par : ind.parents) EXPECT_TRUE(sample_ids.count(par)) << par;
	}
}

// ---------------------------------------------------------------------------
// Selection

TEST(Tournament, OneWinnerPerMemberAndDeterministic) {
	TestProblem p;
	auto pop = scored_population(p, 4, 60);
	Config cfg = overrides({"tournamentSize=5", "seed=3"});
	auto sel = tournament_select(pop, cfg, 5);
	ASSERT_EQ(sel.size(), 60u);
	std::set<std::string> ids;
	for (const Individual& ind : pop) ids.insert(ind.id);
	for (const Individual& s : sel) EXPECT_TRUE(ids.count(s.id));
	EXPECT_EQ(records_text(tournament_select(pop, cfg, 5), p.set), records_text(sel, p.set));
	EXPECT_NE(records_text(tournament_select(pop, cfg, 6), p.set), records_text(sel, p.set));
	EXPECT_NE(records_text(tournament_select(pop, overrides({"tournamentSize=5", "seed=4"}), 5), p.set), records_text(sel, p.set));
}

TEST(Tournament, InputOrderDoesNotMatter) {
	TestProblem p;
	auto pop = scored_population(p, 4, 80, 2, 13);  // ties on fitness too
	Config cfg = overrides({"tournamentSize=4", "seed=3", "population=80"});
	std::string want = records_text(tournament_select(pop, cfg, 5), p.set);
	std::string bred = records_text(breed(tournament_select(pop, cfg, 5), p, cfg, 5), p.set);
	for (uint64_t key = 1; key <= 5; key++) {
		auto mixed = shuffled(pop, key);
		ASSERT_NE(records_text(mixed, p.set), records_text(pop, p.set));
		EXPECT_EQ(records_text(tournament_select(mixed, cfg, 5), p.set), want);
		EXPECT_EQ(records_text(breed(tournament_select(mixed, cfg, 5), p, cfg, 5), p.set), bred);
	}
}

TEST(Tournament, SizeSetsThePressure) {
	TestProblem p;
	auto pop = scored_population(p, 2, 200);
	auto r = ranks(pop);
	auto mean_rank = [&](long size) {
		Config cfg = overrides({"seed=9"});
		cfg.set_override("tournamentSize=" + std::to_string(size));
		double sum = 0;
		auto sel = tournament_select(pop, cfg, 3);
		for (const Individual& s : sel) sum += double(r[s.id]);
		return sum / double(sel.size());
	};
	// Size 1 is a uniform draw: mean rank near the middle (99.5).
	EXPECT_NEAR(mean_rank(1), 99.5, 12);
	// Size 7: the best of 7 draws, expected rank about 200/8.
	EXPECT_NEAR(mean_rank(7), 200.0 / 8 - 1, 6);
	// Much larger than the population: nearly always the very best.
	EXPECT_LT(mean_rank(2000), 0.5);
	EXPECT_LT(mean_rank(7), mean_rank(2));
	EXPECT_LT(mean_rank(2), mean_rank(1));
}

TEST(Tournament, WithinGroups) {
	TestProblem p;
	auto pop = scored_population(p, 3, 90, 3);
	pop.resize(80);  // groups of 27, 27 and 26
	Config cfg = overrides({"tournamentSize=3"});
	auto sel = tournament_select(shuffled(pop, 4), cfg, 4);
	ASSERT_EQ(sel.size(), 80u);
	std::map<std::string, int> group_of;
	for (const Individual& ind : pop) group_of[ind.id] = ind.group;
	std::map<int, int> count;
	int last = -1;
	for (const Individual& s : sel) {
		EXPECT_EQ(s.group, group_of[s.id]);
		EXPECT_GE(s.group, last);  // groups in order
		last = s.group;
		count[s.group]++;
	}
	EXPECT_EQ(count[0], 27);
	EXPECT_EQ(count[1], 27);
	EXPECT_EQ(count[2], 26);
}

TEST(Tournament, BadSize) {
	TestProblem p;
	auto pop = scored_population(p, 1, 5);
	EXPECT_THROW(tournament_select(pop, overrides({"tournamentSize=0"}), 2), std::runtime_error);
}

TEST(Ranked, BestFirstTiesById) {
	TestProblem p;
	auto pop = scored_population(p, 1, 30, 1, 4);
	pop[3].fitness = NAN;
	auto r = ranked(shuffled(pop, 2));
	EXPECT_EQ(r.back().id, pop[3].id);
	for (size_t i = 1; i + 1 < r.size(); i++) {
		ASSERT_GE(r[i - 1].fitness, r[i].fitness);
		if (r[i - 1].fitness == r[i].fitness) {
			ASSERT_LT(r[i - 1].id, r[i].id);
		}
	}
	EXPECT_EQ(records_text(ranked(shuffled(pop, 3)), p.set), records_text(r, p.set));
}

// ---------------------------------------------------------------------------
// Breeding

TEST(Breed, OperatorCountsFollowTheFractions) {
	TestProblem p;
	auto parents = scored_population(p, 7, 100);
	Config cfg = overrides({"recombinationFraction=0.8", "mutationFraction=0.1", "nodeLimit=40", "seed=5"});
	auto kids = breed(parents, p, cfg, 8);
	ASSERT_EQ(kids.size(), 100u);
	int cross = 0, mut = 0, copy = 0;
	for (size_t i = 0; i < kids.size(); i++) {
		const std::string& op = kids[i].op;
		if (i < 80) {
			EXPECT_EQ(op, "crossover") << i;
		} else if (i < 90) {
			EXPECT_TRUE(is_mutation(op) || op == "copy") << i << " " << op;
		} else {
			EXPECT_EQ(op, "copy") << i;
		}
		cross += op == "crossover", mut += is_mutation(op), copy += op == "copy";
	}
	EXPECT_EQ(cross, 80);
	EXPECT_GE(mut, 8);
	EXPECT_EQ(cross + mut + copy, 100);
}

TEST(Breed, ConstantMutantsFollowTheMutants) {
	TestProblem p;
	auto parents = scored_population(p, 7, 100);
	Config cfg = overrides({"recombinationFraction=0.6", "mutationFraction=0.1", "constMutationFraction=0.2",
	                        "constMutationDeviation=0.05", "nodeLimit=40", "seed=5"});
	auto kids = breed(parents, p, cfg, 8);
	ASSERT_EQ(kids.size(), 100u);
	int constant = 0;
	for (size_t i = 0; i < kids.size(); i++) {
		const std::string& op = kids[i].op;
		if (i < 60) EXPECT_EQ(op, "crossover") << i;
		else if (i < 70) EXPECT_TRUE(is_mutation(op) || op == "copy") << i << " " << op;
		else if (i < 90) EXPECT_TRUE(op == "constant" || op == "copy") << i << " " << op;
		else EXPECT_EQ(op, "copy") << i;
		if (op != "constant") continue;
		constant++;
		// The parent's tree with other constants: same shape, same nodes.
		const Tree &t = kids[i].controllers[0].tree, &t0 = parents[i].controllers[0].tree;
		ASSERT_EQ(kids[i].parents, gp::Parents{parents[i].id});
		ASSERT_EQ(t.size(), t0.size());
		bool differs = false;
		for (size_t j = 0; j < t.size(); j++) {
			EXPECT_EQ(t.nodes[j].op, t0.nodes[j].op);
			if (t.nodes[j].op == Op::Const) differs |= t.nodes[j].value != t0.nodes[j].value;
			else EXPECT_EQ(t.nodes[j].index, t0.nodes[j].index);
		}
		EXPECT_TRUE(differs) << i;
	}
	EXPECT_GE(constant, 10);
	// Deterministic from seed, generation and id, whatever the input order.
	EXPECT_EQ(records_text(breed(parents, p, cfg, 8), p.set), records_text(kids, p.set));
	Config other = overrides({"recombinationFraction=0.6", "mutationFraction=0.1", "constMutationFraction=0.2",
	                          "constMutationDeviation=0.05", "nodeLimit=40", "seed=6"});
	EXPECT_NE(records_text(breed(parents, p, other, 8), p.set), records_text(kids, p.set));
	// Off (the default), those children are copies, as before the key.
	auto plain = breed(parents, p, overrides({"recombinationFraction=0.6", "mutationFraction=0.1", "nodeLimit=40",
	                                          "seed=5"}), 8);
	for (size_t i = 70; i < 100; i++) EXPECT_EQ(plain[i].op, "copy") << i;
}

TEST(Breed, CrossoverCountIsEven) {
	TestProblem p;
	auto parents = scored_population(p, 2, 11);
	auto kids = breed(parents, p, overrides({"recombinationFraction=0.5", "mutationFraction=0.3"}), 3);
	int cross = 0, mut = 0;
	for (const Individual& k : kids) cross += k.op == "crossover", mut += is_mutation(k.op) || k.op == "copy";
	EXPECT_EQ(cross, 4);  // floor(5.5) rounded down to even
	EXPECT_EQ(kids[4].parents.size(), 1u);
	for (size_t i = 4; i < 7; i++) EXPECT_NE(kids[i].op, "crossover");
	EXPECT_THROW(breed(parents, p, overrides({"recombinationFraction=0.8", "mutationFraction=0.3"}), 3), std::runtime_error);
	auto copies = breed(parents, p, overrides({"recombinationFraction=0", "mutationFraction=0"}), 3);
	for (size_t i = 0; i < copies.size(); i++) {
		EXPECT_EQ(copies[i].op, "copy");
		EXPECT_EQ(copies[i].controllers[0].tree, parents[i].controllers[0].tree);
	}
}

TEST(Breed, RecordsIdsParentsAndOperators) {
	TestProblem p({"a", "b"});
	auto parents = scored_population(p, 7, 20);
	parents[0].extra.push_back(parse_all("(note parent)", "t")[0]);
	Config cfg = overrides({"recombinationFraction=0.6", "mutationFraction=0.2", "nodeLimit=40"});
	auto kids = breed(parents, p, cfg, 8);
	ASSERT_EQ(kids.size(), 20u);
	for (size_t i = 0; i < kids.size(); i++) {
		const Individual& k = kids[i];
		EXPECT_EQ(k.id, "g8.i" + std::to_string(i));
		EXPECT_EQ(k.gen, 8);
		EXPECT_FALSE(k.scored);
		EXPECT_TRUE(k.terms.empty());
		EXPECT_TRUE(k.extra.empty());
		ASSERT_EQ(k.controllers.size(), 2u);
		for (const Controller& c : k.controllers) EXPECT_LE(c.tree.size(), 40u);
		if (i < 12) {
			size_t first = i & ~size_t(1), second = first + 1;
			gp::Parents want = {parents[first].id, parents[second].id};
			if (i % 2) std::swap(want[0], want[1]);
			EXPECT_EQ(k.parents, want) << i;
			// A pair of children holds the nodes of its pair of parents.
			if (i % 2) {
				EXPECT_EQ(kids[i - 1].node_count() + k.node_count(),
				          parents[first].node_count() + parents[second].node_count());
			}
		} else {
			EXPECT_EQ(k.parents, gp::Parents{parents[i].id});
		}
		if (k.op == "copy") {
			EXPECT_EQ(k.controllers[0].tree, parents[i].controllers[0].tree);
			EXPECT_EQ(k.controllers[1].tree, parents[i].controllers[1].tree);
		}
	}
	std::string written = records_text(kids, p.set);
	EXPECT_EQ(records_text(breed(parents, p, cfg, 8), p.set), written);
	EXPECT_NE(records_text(breed(parents, p, overrides({"recombinationFraction=0.6", "mutationFraction=0.2", "nodeLimit=40",
	                                            "seed=2"}),
	                     8),
	               p.set),
	          written);
}

TEST(Breed, GroupsArePreservedAndIdsRunOn) {
	TestProblem p;
	auto parents = tournament_select(scored_population(p, 5, 30, 3), overrides({"tournamentSize=2"}), 6);
	auto kids = breed(parents, p, overrides({"recombinationFraction=0.8", "mutationFraction=0.1"}), 6);
	ASSERT_EQ(kids.size(), 30u);
	std::map<std::string, int> group_of;
	for (const Individual& ind : parents) group_of[ind.id] = ind.group;
	for (size_t i = 0; i < kids.size(); i++) {
		EXPECT_EQ(kids[i].id, make_id(6, long(i)));
		EXPECT_EQ(kids[i].group, int(i / 10));
		for (const std::string& par : kids[i].parents) EXPECT_EQ(group_of[par], kids[i].group) << kids[i].id;
	}
}

// ---------------------------------------------------------------------------
// Stats lines and scoring

TEST(Stats, HeaderAndRanksWithinGroups) {
	TestProblem p;
	std::vector<Individual> pop = scored_population(p, 3, 4, 2);
	pop[0].fitness = -1, pop[1].fitness = -2, pop[2].fitness = -0.5, pop[3].fitness = -0.25;
	pop[0].terms = {{"error", 1}, {"hits", 2}};
	pop[1].terms = {{"error", 2}, {"hits", 0}};
	pop[2].terms = {{"error", 0.5}, {"hits", 4}};
	pop[3].terms = {{"error", 0.25}, {"hits", 3}};
	std::string s = stats_lines(pop, p.term_names(), 2, true);
	EXPECT_EQ(s,
	          "Penalty cycle group generation rank error hits fitness\n"
	          "Penalty 2 1 3 1 0.25 3 -0.25\n"
	          "Penalty 2 0 3 1 0.5 4 -0.5\n"
	          "Penalty 2 0 3 2 1 2 -1\n"
	          "Penalty 2 1 3 2 2 0 -2\n");
	std::string no_header = stats_lines(pop, p.term_names(), 2, false);
	EXPECT_EQ(no_header, s.substr(s.find('\n') + 1));
	EXPECT_EQ(stats_lines(shuffled(pop, 1), p.term_names(), 2, false), no_header);
}

TEST(Stats, StatsLinesGiveStepsAndFailuresInPenaltyOrder) {
	TestProblem p;
	std::vector<Individual> pop = scored_population(p, 3, 3);
	pop[0].fitness = -1, pop[1].fitness = -5, pop[2].fitness = -0.5;
	pop[0].steps = 120, pop[1].steps = 7, pop[2].steps = 1000;
	pop[1].failed = true;
	EXPECT_EQ(measure_lines(pop, 1, true),
	          "Stats cycle group generation rank steps failed fitness\n"
	          "Stats 1 0 3 1 1000 0 -0.5\n"
	          "Stats 1 0 3 2 120 0 -1\n"
	          "Stats 1 0 3 3 7 1 -5\n");
}

TEST(Stats, PenaltyAndStatsLinesTogetherAsEachAlone) {
	TestProblem p;
	Rng rng(7, 1, "stats", "test");
	for (int round = 0; round < 20; round++) {
		std::vector<Individual> pop = scored_population(p, 3, 1 + int(rng.below(40)), 1 + int(rng.below(3)));
		for (Individual& ind : pop) {
			// Ties, failures, NaN, long and negative numbers, many terms.
			ind.fitness = rng.below(4) == 0 ? -1.0 : rng.below(9) == 0 ? NAN : rng.normal(0, 1e3);
			ind.terms = {{"error", -ind.fitness}, {"hits", double(rng.below(20))}};
			if (round % 5 == 0)
				for (int k = 0; k < 30; k++) ind.terms.push_back({"t" + std::to_string(k), rng.normal(0, 1) / 3});
			ind.steps = rng.below(3) ? long(rng.below(100000)) : -1, ind.failed = rng.below(4) == 0;
		}
		for (bool header : {true, false}) {
			std::vector<std::string> terms = p.term_names();
			ASSERT_EQ(penalty_and_stats_lines(pop, terms, round, header),
			          stats_lines(pop, terms, round, header) + measure_lines(pop, round, header));
		}
	}
}

TEST(Stats, NumbersCopiedFromTheRecordsLinesAsWrittenAgain) {
	TestProblem p;
	Rng rng(11, 1, "stats", "test");
	const std::vector<std::string> terms = p.term_names();
	for (int round = 0; round < 20; round++) {
		std::vector<Individual> pop = scored_population(p, 3, 1 + int(rng.below(40)), 1 + int(rng.below(3)));
		for (Individual& ind : pop) {
			ind.fitness = rng.below(4) == 0 ? -1.0 : rng.below(9) == 0 ? NAN : rng.normal(0, 1e3);
			if (rng.below(7) == 0) ind.fitness = rng.below(2) ? INFINITY : -INFINITY;
			ind.terms = {{"error", rng.normal(0, 1) / 3}, {"hits", double(rng.below(20))}};
			ind.op = rng.below(2) ? "fcopy" : "crossover";  // an op that starts as the field does
			ind.steps = rng.below(3) ? long(rng.below(100000)) : -1, ind.failed = rng.below(4) == 0;
		}
		std::string text;
		std::vector<size_t> at;
		for (const Individual& ind : pop) at.push_back(text.size()), write_individual(text, ind, p.set);
		at.push_back(text.size());
		NumberTexts numbers;
		numbers_as_written(numbers, text, at, pop, terms);
		ASSERT_EQ(numbers.at.size(), pop.size() * 3);
		for (size_t k = 0; k < pop.size(); k++)
			for (size_t i = 0; i < 3; i++) ASSERT_GT(numbers.at[k * 3 + i].second, 0u) << k << " " << i;
		for (bool header : {true, false})
			ASSERT_EQ(penalty_and_stats_lines(pop, best_first(pop), terms, round, header, &numbers),
			          penalty_and_stats_lines(pop, terms, round, header));
	}
	// A line laid out otherwise has none: its lines are written anew.
	std::vector<Individual> pop = scored_population(p, 3, 2);
	std::string text = "(ind (id g3.i0) (terms (error 1) (hits 2)) (fitness -1))\n(ind (id g3.i1) (fitness -2) (terms (hits 2) (error 1)))\n";
	NumberTexts numbers;
	numbers_as_written(numbers, text, {0, text.find('\n') + 1, text.size()}, pop, terms);
	for (const auto& a : numbers.at) EXPECT_EQ(a.second, 0u);
}

TEST(Tournament, WinnersAsEachGroupSortedAndEachSlotsIdHashed) {
	// The winners as a tournament over each group sorted by fitter, slot
	// k's generator keyed by make_id(next_gen, k), draws by Rng::below.
	auto reference = [](const std::vector<Individual>& pop, long size, long elite, bool unique, uint64_t seed, int next) {
		std::map<int, std::vector<const Individual*>> groups;
		for (const Individual& ind : pop) groups[ind.group].push_back(&ind);
		std::vector<const Individual*> out;
		long slot = 0;
		for (auto& [g, m] : groups) {
			std::sort(m.begin(), m.end(), [](const Individual* a, const Individual* b) { return fitter(*a, *b); });
			if (unique) {
				std::vector<const Individual*> firsts, repeats;
				for (size_t i = 0; i < m.size(); i++) {
					bool same = i > 0 && (m[i]->fitness == m[i - 1]->fitness ||
					                      (std::isnan(m[i]->fitness) && std::isnan(m[i - 1]->fitness)));
					(same ? repeats : firsts).push_back(m[i]);
				}
				firsts.insert(firsts.end(), repeats.begin(), repeats.end());
				m.swap(firsts);
			}
			for (size_t i = 0; i < m.size(); i++, slot++) {
				if (long(i) < elite) {
					out.push_back(m[i]);
					continue;
				}
				Rng rng(seed, next, make_id(next, slot), "tournament");
				size_t best = m.size();
				for (long t = 0; t < size; t++) best = std::min(best, size_t(rng.below(m.size())));
				out.push_back(m[best]);
			}
		}
		return out;
	};
	TestProblem p;
	Rng rng(5, 1, "tournament", "test");
	for (int round = 0; round < 40; round++) {
		int n = 1 + int(rng.below(120)), groups = 1 + int(rng.below(4));
		std::vector<Individual> pop = scored_population(p, 7, n, groups, 1 + int(rng.below(30)));
		for (Individual& ind : pop)
			if (rng.below(15) == 0) ind.fitness = NAN;
		// Long ids and ids one the start of another.
		if (round % 4 == 0)
			for (size_t k = 0; k < pop.size(); k++) pop[k].id = "a-rather-long-record-name." + std::to_string(k);
		std::shuffle(pop.begin(), pop.end(), std::mt19937(unsigned(round)));
		long size = 1 + long(rng.below(8)), elite = long(rng.below(3));
		bool unique = rng.below(2);
		int next = 1 + int(rng.below(2000));
		std::string keys[] = {"seed=" + std::to_string(round), "tournamentSize=" + std::to_string(size),
		                      "elitism=" + std::to_string(elite), std::string("uniqueFitness=") + (unique ? "1" : "0")};
		Config cfg = overrides({keys[0].c_str(), keys[1].c_str(), keys[2].c_str(), keys[3].c_str()});
		ASSERT_EQ(tournament_winners(pop, cfg, next), reference(pop, size, elite, unique, uint64_t(round), next))
		    << "round " << round;
	}
}

TEST(Stats, StepsAndFailedRoundTripInRecords) {
	TestProblem p;
	Individual ind = scored_population(p, 2, 1)[0];
	ind.steps = 345, ind.failed = true;
	std::string text;
	write_individual(text, ind, p.set);
	EXPECT_NE(text.find(" (steps 345) (failed 1) (ctl"), std::string::npos) << text;
	Reader r(text, "test");
	Individual back = read_individual(r, r.next_token(), p.set, 0);
	EXPECT_EQ(back.steps, 345);
	EXPECT_TRUE(back.failed);
	EXPECT_TRUE(back.extra.empty());
	Score s;
	s.fitness = -2, s.steps = 9, s.terms = {2, 1};
	apply_score(back, s, p.term_names());
	EXPECT_EQ(back.steps, 9);
	EXPECT_FALSE(back.failed);
}

TEST(Elitism, BestCopiedUnchangedIntoTheNextGeneration) {
	TestProblem p;
	auto pop = scored_population(p, 4, 40, 2);
	Config cfg = overrides({"population=40", "elitism=3", "seed=5"});
	auto parents = tournament_select(pop, cfg, 5);
	auto kids = breed(parents, p, cfg, 5);
	ASSERT_EQ(kids.size(), 40u);
	for (int group = 0; group < 2; group++) {
		std::vector<const Individual*> members;
		for (const Individual& ind : pop)
			if (ind.group == group) members.push_back(&ind);
		std::sort(members.begin(), members.end(), [](const Individual* a, const Individual* b) { return fitter(*a, *b); });
		std::vector<const Individual*> elite;
		for (const Individual& k : kids)
			if (k.group == group && k.op == "elite") elite.push_back(&k);
		ASSERT_EQ(elite.size(), 3u) << "group " << group;
		for (size_t i = 0; i < 3; i++) {
			EXPECT_EQ(elite[i]->parents, gp::Parents{members[i]->id});
			EXPECT_EQ(elite[i]->gen, 5);
			EXPECT_FALSE(elite[i]->scored);
			std::string a, b;
			p.set.write(a, elite[i]->controllers[0].tree);
			p.set.write(b, members[i]->controllers[0].tree);
			EXPECT_EQ(a, b);
		}
	}
	Config none = overrides({"population=40", "seed=5"});
	auto plain = breed(tournament_select(pop, none, 5), p, none, 5);
	EXPECT_EQ(std::count_if(plain.begin(), plain.end(), [](const Individual& k) { return k.op == "elite"; }), 0);
}

TEST(Stats, CheckScored) {
	TestProblem p;
	auto pop = scored_population(p, 1, 3);
	EXPECT_NO_THROW(check_scored(pop, p.term_names(), "s"));
	pop[1].terms[1].first = "misses";
	EXPECT_THROW(check_scored(pop, p.term_names(), "s"), InputError);
	pop[1].terms.pop_back();
	EXPECT_THROW(check_scored(pop, p.term_names(), "s"), InputError);
	pop[1].scored = false;
	try {
		check_scored(pop, p.term_names(), "s");
		FAIL();
	} catch (const InputError& e) {
		EXPECT_NE(std::string(e.what()).find("g1.i1"), std::string::npos) << e.what();
	}
}

// ---------------------------------------------------------------------------
// Island groups and deterministic crowding

TEST(Islands, InitialPopulationIsSpreadOverTheGroups) {
	auto cfg = quartic_config({"population=40", "evolutionType=multiGroup", "numGroups=4"});
	auto p = gp::load_problem(cfg);
	std::map<int, int> count;
	for (const auto& ind : gp::init_population(*p, cfg, nullptr)) count[ind.group]++;
	EXPECT_EQ(count, (std::map<int, int>{{0, 10}, {1, 10}, {2, 10}, {3, 10}}));
}

TEST(Islands, RegroupOnlyEveryGroupGenerations) {
	auto cfg = quartic_config({"population=40", "evolutionType=multiGroup", "numGroups=4", "groupGenerations=5"});
	auto p = gp::load_problem(cfg);
	auto pop = scored_quartic(cfg, *p);
	auto same = gp::regroup(pop, cfg, 4);
	for (size_t i = 0; i < pop.size(); i++) EXPECT_EQ(same[i].group, pop[i].group);
	auto merged = gp::regroup(pop, cfg, 5);
	// Dealt out by rank: the k-th best goes to group k mod 4.
	auto ranked = gp::ranked(merged);
	for (size_t r = 0; r < ranked.size(); r++) EXPECT_EQ(ranked[r].group, int(r % 4)) << r;
}

TEST(Islands, SelectionAndBreedingStayInsideGroups) {
	auto cfg = quartic_config({"population=40", "evolutionType=multiGroup", "numGroups=4", "groupGenerations=5"});
	auto p = gp::load_problem(cfg);
	auto pop = scored_quartic(cfg, *p);
	std::map<std::string, int> group_of;
	for (const auto& ind : pop) group_of[ind.id] = ind.group;
	auto parents = gp::tournament_select(pop, cfg, 2);
	for (const auto& par : parents) EXPECT_EQ(par.group, group_of[par.id]);
	for (const auto& child : gp::breed(parents, *p, cfg, 2))
		for (const auto& id : child.parents) EXPECT_EQ(child.group, group_of[id]) << child.id;
}

TEST(Islands, CycleCountsGroupGenerations) {
	auto cfg = quartic_config({"evolutionType=multiGroup", "numGroups=2", "groupGenerations=10"});
	EXPECT_EQ(gp::cycle_of(cfg, 1), 1);
	EXPECT_EQ(gp::cycle_of(cfg, 10), 1);
	EXPECT_EQ(gp::cycle_of(cfg, 11), 2);
	EXPECT_EQ(gp::cycle_of(quartic_config({}), 50), 1);
}

TEST(Crowding, ChildrenComeInPairsOfTheSameTwoParents) {
	auto cfg = quartic_config({"population=30"});
	auto p = gp::load_problem(cfg);
	auto pop = scored_quartic(cfg, *p);
	auto children = gp::crowd_children(pop, *p, cfg, 2);
	ASSERT_EQ(children.size(), pop.size());
	std::set<std::string> used;
	for (size_t i = 0; i < children.size(); i += 2) {
		ASSERT_EQ(children[i].parents.size(), 2u);
		EXPECT_EQ(children[i].parents[0], children[i + 1].parents[1]);
		EXPECT_EQ(children[i].parents[1], children[i + 1].parents[0]);
		used.insert(children[i].parents[0]);
		used.insert(children[i].parents[1]);
	}
	EXPECT_EQ(used.size(), pop.size());  // every individual is a parent once
}

TEST(Crowding, PairingIgnoresInputOrder) {
	auto cfg = quartic_config({"population=30"});
	auto p = gp::load_problem(cfg);
	auto pop = scored_quartic(cfg, *p);
	auto a = gp::crowd_children(pop, *p, cfg, 2);
	std::reverse(pop.begin(), pop.end());
	auto b = gp::crowd_children(pop, *p, cfg, 2);
	ASSERT_EQ(a.size(), b.size());
	for (size_t i = 0; i < a.size(); i++) EXPECT_EQ(a[i].parents, b[i].parents);
}

gp::Individual scored(const std::string& id, double fitness, std::vector<double> terms,
                      gp::Parents parents = {}) {
	gp::Individual ind;
	ind.id = id;
	ind.scored = true;
	ind.fitness = fitness;
	for (size_t i = 0; i < terms.size(); i++) ind.terms.emplace_back("t" + std::to_string(i), terms[i]);
	ind.parents = std::move(parents);
	ind.controllers.push_back(gp::Controller{"f", {}});
	return ind;
}

TEST(Crowding, EachChildMeetsTheNearerParentAndTheFitterSurvives) {
	// Parent A sits at (0, 0), B at (10, 10).  Child 1 is near B, child 2 near A,
	// so the crossed matching (1-B, 2-A) has the smaller total distance.
	std::vector<gp::Individual> parents = {scored("A", 5, {0, 0}), scored("B", 1, {10, 10})};
	std::vector<gp::Individual> children = {scored("c1", 3, {9, 9}, {"A", "B"}), scored("c2", 4, {1, 1}, {"B", "A"})};
	auto next = gp::crowd_replace(parents, children, 2);
	ASSERT_EQ(next.size(), 2u);
	// c1 (3) beats B (1); c2 (4) loses to A (5), which survives in c2's place.
	EXPECT_EQ(next[0].id, "c1");
	EXPECT_EQ(next[0].op, "");
	EXPECT_EQ(next[1].id, "c2");
	EXPECT_EQ(next[1].op, "survivor");
	EXPECT_EQ(next[1].fitness, 5);
	EXPECT_EQ(next[1].parents, gp::Parents{"A"});
}

TEST(Crowding, TermDistanceIsEuclideanAndFiniteForFailures) {
	EXPECT_DOUBLE_EQ(gp::term_distance(scored("a", 0, {0, 0}), scored("b", 0, {3, 4})), 5);
	double d = gp::term_distance(scored("a", 0, {INFINITY, 0}), scored("b", 0, {1, 0}));
	EXPECT_TRUE(std::isfinite(d));
	EXPECT_GT(d, 1e14);
}

TEST(Crowding, MissingParentIsAnError) {
	std::vector<gp::Individual> parents = {scored("A", 5, {0})};
	std::vector<gp::Individual> children = {scored("c1", 3, {1}, {"A", "Z"}), scored("c2", 4, {1}, {"Z", "A"})};
	EXPECT_THROW(gp::crowd_replace(parents, children, 2), std::runtime_error);
}

TEST(Climb, TheEliteAgainWithConstantsMovedAfterTheCopies) {
	TestProblem p;
	auto pop = scored_population(p, 4, 40, 2);
	Config cfg = overrides({"population=40", "elitism=2", "climbFraction=0.25", "constMutationDeviation=0.05",
	                        "recombinationFraction=0.6", "seed=5"});
	auto parents = tournament_select(pop, cfg, 5);
	auto kids = breed(parents, p, cfg, 5);
	ASSERT_EQ(kids.size(), 40u);
	// Each group of 20: 2 copies, then round(18 * 0.25) = 5 climbers, the
	// two elite in turn, then the other 13 bred: 6 by crossover, 1 mutant.
	int climbed = 0;
	for (int group = 0; group < 2; group++) {
		std::vector<const Individual*> g, elite;
		for (const Individual& k : kids)
			if (k.group == group) g.push_back(&k);
		for (const Individual& ind : parents)
			if (ind.group == group && elite.size() < 2) elite.push_back(&ind);
		ASSERT_EQ(g.size(), 20u);
		for (size_t i = 0; i < 2; i++) EXPECT_EQ(g[i]->op, "elite") << i;
		for (size_t i = 2; i < 7; i++) {
			const Individual& from = *elite[(i - 2) % 2];
			EXPECT_TRUE(g[i]->op == "climb" || g[i]->op == "copy") << i << " " << g[i]->op;
			ASSERT_EQ(g[i]->parents, gp::Parents{from.id}) << i;
			const Tree &t = g[i]->controllers[0].tree, &t0 = from.controllers[0].tree;
			ASSERT_EQ(t.size(), t0.size());
			bool differs = false;
			for (size_t j = 0; j < t.size(); j++) {
				EXPECT_EQ(t.nodes[j].op, t0.nodes[j].op);
				if (t.nodes[j].op == Op::Const) differs |= t.nodes[j].value != t0.nodes[j].value;
			}
			EXPECT_EQ(differs, g[i]->op == "climb") << i;
			climbed += g[i]->op == "climb";
		}
		for (size_t i = 7; i < 13; i++) EXPECT_TRUE(g[i]->op == "crossover" || g[i]->op == "copy") << i << " " << g[i]->op;
		EXPECT_TRUE(is_mutation(g[13]->op) || g[13]->op == "copy") << g[13]->op;
		for (size_t i = 14; i < 20; i++) EXPECT_EQ(g[i]->op, "copy") << i;
	}
	EXPECT_GE(climbed, 1);
	// Ids run on in order across the group.
	for (size_t i = 0; i < kids.size(); i++) EXPECT_EQ(kids[i].id, make_id(5, long(i)));
	// Deterministic; and off (the default) the bytes are elitism's alone.
	EXPECT_EQ(records_text(breed(parents, p, cfg, 5), p.set), records_text(kids, p.set));
	Config off = overrides({"population=40", "elitism=2", "recombinationFraction=0.6", "seed=5"});
	Config zero = overrides({"population=40", "elitism=2", "climbFraction=0", "recombinationFraction=0.6", "seed=5"});
	auto plain = breed(parents, p, off, 5);
	EXPECT_EQ(records_text(breed(parents, p, zero, 5), p.set), records_text(plain, p.set));
	EXPECT_EQ(std::count_if(plain.begin(), plain.end(), [](const Individual& k) { return k.op == "climb"; }), 0);
}

TEST(Init, ClockFractionRootsControllersAtAClockSwitch) {
	TestProblem p({"a", "b"});
	p.set.add_oscillator("Osc", "osc", 1);
	p.set.enable("Osc", true);
	Config cfg = overrides({"population=60", "nodeLimit=30", "seed=3", "initClockFraction=0.5"});
	auto pop = init_population(p, cfg, nullptr);
	int clocked = 0, total = 0;
	for (const Individual& ind : pop)
		for (const Controller& c : ind.controllers) {
			total++;
			ASSERT_LE(c.tree.size(), 30u);
			const auto& n = c.tree.nodes;
			if (n.size() >= 6 && n[0].op == Op::Iflz && n[1].op == Op::Osc && n[2].op == Op::Const &&
			    n[3].op == Op::Const)
				clocked++;
		}
	// About half (and the smallest limits leave no room for one).
	EXPECT_GT(clocked, total / 4);
	EXPECT_LT(clocked, total * 3 / 4);
	EXPECT_EQ(records_text(init_population(p, cfg, nullptr), p.set), records_text(pop, p.set));
	// At 0 (the default) generation 1 is what it was without the key.
	Config zero = overrides({"population=60", "nodeLimit=30", "seed=3", "initClockFraction=0"});
	Config none = overrides({"population=60", "nodeLimit=30", "seed=3"});
	EXPECT_EQ(records_text(init_population(p, zero, nullptr), p.set),
	          records_text(init_population(p, none, nullptr), p.set));
	Config all = overrides({"population=60", "nodeLimit=30", "seed=3", "initClockFraction=1"});
	int rooted = 0;
	for (const Individual& ind : init_population(p, all, nullptr))
		for (const Controller& c : ind.controllers) rooted += c.tree.nodes[0].op == Op::Iflz;
	EXPECT_GT(rooted, total * 3 / 4);
}

TEST(Islands, MigrantsMoveTheBestAlongARingInsteadOfMerging) {
	auto cfg = quartic_config({"population=40", "evolutionType=multiGroup", "numGroups=4", "groupGenerations=5",
	                           "migrants=2"});
	auto p = gp::load_problem(cfg);
	auto pop = scored_quartic(cfg, *p);
	// Not a regrouping generation: unchanged.
	auto same = gp::regroup(pop, cfg, 4);
	for (size_t i = 0; i < pop.size(); i++) EXPECT_EQ(same[i].group, pop[i].group);
	auto moved = gp::regroup(pop, cfg, 5);
	ASSERT_EQ(moved.size(), pop.size());
	auto in_group = [](const std::vector<gp::Individual>& v, int g) {
		std::vector<gp::Individual> m;
		for (const auto& ind : v)
			if (ind.group == g) m.push_back(ind);
		return gp::ranked(m);
	};
	for (int g = 0; g < 4; g++) {
		auto before = in_group(pop, g), after = in_group(moved, g), from = in_group(pop, (g + 3) % 4);
		ASSERT_EQ(after.size(), 10u) << g;
		std::multiset<std::string> want, got;
		// Its own best 8 stay, its worst 2 give way to the previous group's best 2.
		for (size_t k = 0; k < 8; k++) want.insert(before[k].id);
		for (size_t k = 0; k < 2; k++) want.insert(from[k].id);
		for (const auto& ind : after) got.insert(ind.id);
		EXPECT_EQ(got, want) << "group " << g;
	}
	// Without migrants the groups merge and are dealt out, as before.
	auto dealt = gp::regroup(pop, quartic_config({"population=40", "evolutionType=multiGroup", "numGroups=4",
	                                              "groupGenerations=5"}), 5);
	auto r = gp::ranked(dealt);
	for (size_t k = 0; k < r.size(); k++) EXPECT_EQ(r[k].group, int(k % 4)) << k;
}

// Breeding from parents given as pointers, each child handed on as it is
// made, gives the children of the same parents as records, in order; a
// parent chosen many times (one record pointed to again) breeds as its
// copies do.  Over groups and elitism, so every path of breed_group runs.
TEST(Breed, FromPointersOneChildAtATimeAsFromRecords) {
	TestProblem p;
	for (int groups : {1, 3}) {
		auto pop = scored_population(p, 4, 60, groups);
		Config cfg = overrides({"recombinationFraction=0.7", "mutationFraction=0.2", "nodeLimit=40", "seed=9", "elitism=2"});
		if (groups > 1) cfg.set_override("evolutionType=multiGroup"), cfg.set_override("numGroups=" + std::to_string(groups));
		std::vector<const Individual*> chosen;
		std::vector<Individual> copies;
		Rng rng(5, 4, "chosen", "test");
		for (int k = 0; k < 90; k++) chosen.push_back(&pop[rng.below(pop.size())]);
		for (const Individual* ind : chosen) copies.push_back(*ind);
		std::string want = records_text(breed(copies, p, cfg, 5), p.set);
		std::string got;
		size_t n = 0;
		breed(chosen, p, cfg, 5, [&](Individual&& child) { write_individual(got, child, p.set), n++; });
		EXPECT_EQ(n, chosen.size());
		EXPECT_EQ(got, want) << groups << " groups";
	}
}

TEST(Tournament, UniqueFitnessRanksRepeatsBelowEveryDistinctFitness) {
	TestProblem p;
	// 60 individuals with 6 fitness values: 10 of each.
	auto pop = scored_population(p, 3, 60, 1, 6);
	auto best = ranked(pop);
	std::set<double> seen;
	std::vector<std::string> firsts;
	for (const Individual& ind : best)
		if (seen.insert(ind.fitness).second) firsts.push_back(ind.id);
	ASSERT_EQ(firsts.size(), 6u);
	Config elite = overrides({"population=60", "seed=2", "uniqueFitness=1", "elitism=6"});
	// The elite slots take the group's first six: one of each fitness.
	auto w = tournament_winners(pop, elite, 4);
	for (size_t k = 0; k < 6; k++) EXPECT_EQ(w[k]->id, firsts[k]) << k;
	// A tournament's winner is the best distinct fitness drawn: no
	// winner outside the elite is a repeat unless only repeats were drawn,
	// so the six firsts win far more often than without the key.
	Config elite_plain = overrides({"population=60", "seed=2", "elitism=6"});
	auto v = tournament_winners(pop, elite_plain, 4);
	for (size_t k = 0; k < 6; k++) EXPECT_EQ(v[k]->id, best[k].id) << k;
	EXPECT_EQ(v[1]->fitness, v[0]->fitness);  // without it, clones of the best
	auto wins = [&](const Config& cfg) {
		int n = 0;
		for (const Individual* x : tournament_winners(pop, cfg, 4))
			n += std::find(firsts.begin(), firsts.end(), x->id) != firsts.end();
		return n;
	};
	EXPECT_GT(wins(overrides({"population=60", "seed=2", "uniqueFitness=1"})),
	          2 * wins(overrides({"population=60", "seed=2"})));
}

TEST(Init, SeedFractionStartsFromCopiesOfTheSeedsWithConstantsMoved) {
	TestProblem p({"a", "b"});
	// Two seed records, each with constants to move.
	std::vector<Individual> seeds;
	for (int s = 0; s < 2; s++) {
		Individual ind;
		ind.id = "hand." + std::to_string(s);
		ind.scored = true;
		ind.fitness = 3;
		ind.steps = 12;
		for (const char* name : {"a", "b"}) {
			Tree t;
			t.nodes = {Node{Op::Add, 2, 0, 0, 0}, Node{Op::Const, 0, 0, 0, 0.5 + s}, Node{Op::Const, 0, 0, 0, -1.25}};
			fix_sizes(t);
			ind.controllers.push_back(Controller{name, t});
		}
		seeds.push_back(ind);
	}
	Config cfg = overrides({"population=20", "nodeLimit=30", "seed=4", "initSeedFraction=0.5",
	                        "initSeed=unused.sx", "constMutationDeviation=0.3"});
	auto pop = init_population(p, cfg, nullptr, &seeds);
	ASSERT_EQ(pop.size(), 20u);
	for (size_t k = 0; k < pop.size(); k++) {
		const Individual& ind = pop[k];
		EXPECT_EQ(ind.id, make_id(1, long(k)));
		EXPECT_EQ(ind.gen, 1);
		EXPECT_FALSE(ind.scored);
		EXPECT_EQ(ind.steps, -1);
		if (k >= 10) {
			EXPECT_TRUE(ind.op == "init-grow" || ind.op == "init-full") << ind.op;
			continue;
		}
		// Taken in turn; the first copy of each as it is, the others moved.
		const Individual& from = seeds[k % 2];
		ASSERT_EQ(ind.parents, gp::Parents{from.id});
		std::vector<double> a, b;
		for (size_t c = 0; c < 2; c++) {
			ASSERT_EQ(ind.controllers[c].tree.size(), 3u);
			EXPECT_EQ(ind.controllers[c].tree.nodes[0].op, Op::Add);
			for (size_t i = 1; i < 3; i++) {
				a.push_back(ind.controllers[c].tree.nodes[i].value);
				b.push_back(from.controllers[c].tree.nodes[i].value);
			}
		}
		size_t moved = 0;
		for (size_t i = 0; i < a.size(); i++) moved += a[i] != b[i];
		if (k < 2) {
			EXPECT_EQ(ind.op, "seed");
			EXPECT_EQ(moved, 0u);
		} else {
			EXPECT_EQ(ind.op, "climb");
			EXPECT_GE(moved, 1u);
			EXPECT_LE(moved, 4u);
		}
	}
	EXPECT_EQ(records_text(init_population(p, cfg, nullptr, &seeds), p.set), records_text(pop, p.set));
	// initSeedConstants 0 moves every constant of every moved copy.
	Config all = overrides({"population=20", "nodeLimit=30", "seed=4", "initSeedFraction=0.5",
	                        "initSeed=unused.sx", "initSeedConstants=0"});
	auto every = init_population(p, all, nullptr, &seeds);
	for (size_t k = 2; k < 10; k++)
		for (size_t c = 0; c < 2; c++)
			for (size_t i = 1; i < 3; i++)
				EXPECT_NE(every[k].controllers[c].tree.nodes[i].value, seeds[k % 2].controllers[c].tree.nodes[i].value);
	// At 0 (the default) the seeds are not used and generation 1 is as
	// without them; the random part is the same trees under later ids.
	Config zero = overrides({"population=20", "nodeLimit=30", "seed=4", "initSeedFraction=0"});
	Config none = overrides({"population=20", "nodeLimit=30", "seed=4"});
	EXPECT_EQ(records_text(init_population(p, zero, nullptr, &seeds), p.set),
	          records_text(init_population(p, none, nullptr), p.set));
}

TEST(Init, SeedRecordsAreResolvedAndCheckedAgainstTheCharacter) {
	Config cfg;
	cfg.set_override("character=biped-stride");
	cfg.set_override("initSeed=walker-hand");
	// Off by default: nothing is read.
	auto problem = load_problem(cfg);
	EXPECT_TRUE(seed_records(*problem, cfg).empty());
	cfg.set_override("initSeedFraction=0.5");
	auto seeds = seed_records(*problem, cfg);
	ASSERT_EQ(seeds.size(), 1u);
	EXPECT_EQ(seeds[0].id, "hand.walker");
	EXPECT_EQ(find_seed_file("walker-hand", "."), share_dir() + "/blends/walker-hand.sx");
	// A name that is no file, nor a shipped record file.
	cfg.set_override("initSeed=no-such-walker");
	try {
		seed_records(*problem, cfg);
		FAIL() << "no error";
	} catch (const InputError& e) {
		EXPECT_NE(std::string(e.what()).find("no seed records 'no-such-walker'"), std::string::npos) << e.what();
	}
	// A record for another character: refused at its line and column.
	Config quartic;
	quartic.set_override("character=quartic");
	quartic.set_override("initSeed=walker-hand");
	quartic.set_override("initSeedFraction=1");
	auto q = load_problem(quartic);
	try {
		seed_records(*q, quartic);
		FAIL() << "no error";
	} catch (const InputError& e) {
		EXPECT_NE(e.where().find("walker-hand.sx:1:"), std::string::npos) << e.where();
		EXPECT_NE(std::string(e.what()).find("unknown node"), std::string::npos) << e.what();
	}
	// A fraction without a file is refused by the config's check.
	Config lone;
	lone.set_override("initSeedFraction=0.2");
	EXPECT_THROW(lone.check(), InputError);
}

namespace {

// check_records's message, "<in>:LINE:COL: what", or "" when it accepts the records.
std::string check_message(const std::vector<Individual>& pop, const Problem& p, const Config& cfg) {
	try {
		check_records(pop, p, cfg, "<in>", true);
	} catch (const InputError& e) {
		return e.where() + ": " + e.what();
	}
	return "";
}

// A problem whose records' controllers depend on the record: a record of
// group 1 carries "g" where the others carry "f".
class ByGroupProblem : public TestProblem {
public:
	ByGroupProblem() : TestProblem({"f", "h"}) {}
	std::vector<std::string> record_controllers(const Individual& ind) const override {
		return {ind.group == 1 ? "g" : "f", "h"};
	}
	bool controllers_by_record() const override { return true; }
};

}  // namespace

TEST(Records, ControllersCheckedRecordByRecordAgainstThePlainRule) {
	// check_records against the plain rule, asked of every record: the
	// first record (in reading order) with a controller it must not have,
	// or else missing one it must, in any order of its controllers.
	TestProblem fixed({"f", "h"});
	ByGroupProblem by_group;
	Config cfg = overrides({"evolutionType=multiGroup", "numGroups=2"});
	Rng rng(62, 1, "controllers", "test");
	long refused = 0, reordered = 0;
	for (int round = 0; round < 400; round++) {
		const TestProblem& p = round % 2 ? static_cast<const TestProblem&>(by_group) : fixed;
		int n = 1 + int(rng.below(40));
		std::vector<Individual> pop = scored_population(fixed, 2, n);
		for (int k = 0; k < n; k++) {
			Individual& ind = pop[size_t(k)];
			ind.line = k + 1, ind.col = 1;
			ind.group = int(rng.below(2));
			auto want = p.record_controllers(ind);
			ind.controllers[0].name = want[0], ind.controllers[1].name = want[1];
			if (rng.below(4) == 0) std::swap(ind.controllers[0], ind.controllers[1]), reordered++;
			if (rng.below(40) == 0) ind.controllers.pop_back();
			if (rng.below(40) == 0) ind.controllers[0].name = rng.below(2) ? "g" : "f";
		}
		std::string expect;
		for (const Individual& ind : pop) {
			auto want = p.record_controllers(ind);
			auto has = [&](const std::string& name) { return ind.controller(name) != nullptr; };
			for (const Controller& c : ind.controllers)
				if (std::find(want.begin(), want.end(), c.name) == want.end()) {
					expect = "record " + ind.id + " has controller '" + c.name + "'";
					break;
				}
			for (size_t k = 0; expect.empty() && k < want.size(); k++)
				if (!has(want[k])) expect = "record " + ind.id + " has no controller '" + want[k] + "'";
			if (!expect.empty()) {
				expect = "<in>:" + std::to_string(ind.line) + ":1: " + expect;
				break;
			}
		}
		std::string got = check_message(pop, p, cfg);
		got = got.substr(0, got.find('\'', got.find("controller '") + 12) + 1);
		ASSERT_EQ(got, expect) << round;
		refused += !expect.empty();
	}
	EXPECT_GT(refused, 50);
	EXPECT_GT(reordered, 500);
}

TEST(Records, DuplicateIdsRefusedAtTheFirstRepeatNamingTheFirstPlace) {
	// check_records against the plain rule: the first record (in reading
	// order) whose id an earlier record has, placed at its own line:col,
	// naming the earliest record with that id.
	TestProblem p;
	Config cfg;
	Rng rng(61, 1, "ids", "test");
	long refused = 0;
	for (int round = 0; round < 300; round++) {
		int n = 1 + int(rng.below(60));
		std::vector<Individual> pop = scored_population(p, 2, n);
		for (int k = 0; k < n; k++) {
			pop[size_t(k)].line = k + 1, pop[size_t(k)].col = 1 + k % 3;
			if (rng.below(30) == 0) pop[size_t(k)].id = pop[rng.below(size_t(k) + 1)].id;  // a repeat, or itself
			if (rng.below(50) == 0) pop[size_t(k)].id = "g" + std::to_string(rng.below(3));
		}
		std::string want;
		for (size_t k = 0; k < pop.size() && want.empty(); k++)
			for (size_t j = 0; j < k; j++)
				if (pop[j].id == pop[k].id) {
					want = "<in>:" + std::to_string(pop[k].line) + ":" + std::to_string(pop[k].col) + ": duplicate id '" +
					       pop[k].id + "' (also at " + std::to_string(pop[j].line) + ":" + std::to_string(pop[j].col) + ")";
					break;
				}
		ASSERT_EQ(check_message(pop, p, cfg), want) << round;
		refused += !want.empty();
		check_records(pop, p, cfg, "<in>", false);  // ids not checked: nothing else is wrong
	}
	EXPECT_GT(refused, 100);
}

// A stream of generations read through a pipe written in pieces of every
// size: each generation's text, number and first line as a plain reading
// of the whole text finds them, with ';' in comments and records, end
// lines split between reads, and "; end generation" that starts no line.
TEST(Generations, ReadInPiecesAsTheWholeTextSplits) {
	std::string text;
	std::vector<std::pair<std::string, int>> want;
	std::vector<long> first_lines;
	long line = 1;
	for (int g = 1; g <= 6; g++) {
		std::string body;
		for (int k = 0; k < g; k++) body += "(ind (id g" + std::to_string(g) + ".i" + std::to_string(k) + ") (ctl (f x)))\n";
		if (g % 2) body += "; a comment; with ';' ; end generation 99\n";
		if (g == 3) body += "(ind (id q) (note \"a;b\") (ctl (f x))) ; end generation 7\n";
		want.emplace_back(body, g);
		first_lines.push_back(line);
		text += body + "; end generation " + std::to_string(g) + "\n";
		line += long(std::count(body.begin(), body.end(), '\n')) + 1;
	}
	for (size_t piece : {size_t(1), size_t(2), size_t(7), size_t(17), size_t(18), size_t(100), text.size()}) {
		int fds[2];
		ASSERT_EQ(pipe(fds), 0);
		std::thread writer([&] {
			for (size_t at = 0; at < text.size(); at += piece) {
				size_t n = std::min(piece, text.size() - at);
				ASSERT_EQ(write(fds[1], text.data() + at, n), ssize_t(n));
			}
			close(fds[1]);
		});
		GenerationReader in(fds[0], "<pipe>");
		GenerationText g;
		for (size_t k = 0; k < want.size(); k++) {
			ASSERT_TRUE(in.next(g)) << piece;
			EXPECT_EQ(g.text, want[k].first) << piece << " " << k;
			EXPECT_EQ(g.generation, want[k].second) << piece;
			EXPECT_EQ(g.first_line, first_lines[k]) << piece;
		}
		EXPECT_FALSE(in.next(g)) << piece;
		writer.join();
		close(fds[0]);
	}
}
