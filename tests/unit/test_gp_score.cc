// Scoring a population (lib/gp/score.cc): failures and threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gp/evolve.hpp"
#include "gp/ops.hpp"
#include "problems/regression.hpp"
#include "gp/rng.hpp"
#include "gp/score.hpp"
#include "problems/load.hpp"
#include "gp_fixture.hpp"

using namespace gp;

TEST(Score, NonFiniteFitnessBecomesAFailure) {
	Individual ind;
	Score s;
	s.fitness = NAN;
	s.terms = {1};
	apply_score(ind, s, {"error", "hits"});
	EXPECT_TRUE(ind.scored);
	EXPECT_EQ(ind.fitness, kFailedFitness);
	ASSERT_EQ(ind.terms.size(), 2u);
	EXPECT_EQ(ind.terms[0], std::make_pair(std::string("error"), 1.0));
	EXPECT_EQ(ind.terms[1].second, 0);
	s.fitness = -INFINITY;
	apply_score(ind, s, {"error"});
	EXPECT_EQ(ind.fitness, kFailedFitness);
}

TEST(Score, QuarticScoresTheSameWithAnyNumberOfThreads) {
	Config cfg = overrides({"character=quartic", "population=64", "nodeLimit=40"});
	auto p = load_problem(cfg);
	auto pop = init_population(*p, cfg, nullptr);
	// The exact answer scores zero error and every hit.
	Individual exact = pop[0];
	Reader r("(+ x (* x (+ x (* x (+ x (* x x))))))", "t");
	exact.controllers[0].tree = p->nodes().parse(r, r.next_token());
	pop.push_back(exact);
	auto one = pop, four = pop;
	EvalContext ctx;
	score_population(one, *p, ctx, true, 1, nullptr);
	score_population(four, *p, ctx, true, 4, nullptr);
	EXPECT_EQ(records_text(one, p->nodes()), records_text(four, p->nodes()));
	EXPECT_NEAR(one.back().fitness, 0, 1e-12);
	EXPECT_EQ(one.back().terms[1].second, 20);
	for (const Individual& ind : one) {
		EXPECT_TRUE(ind.scored);
		EXPECT_TRUE(std::isfinite(ind.fitness));
	}
}
