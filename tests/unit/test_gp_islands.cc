// Island groups and deterministic crowding.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "gp/evolve.hpp"
#include "gp/score.hpp"
#include "problems/load.hpp"

namespace {

gp::Config config(const std::vector<std::string>& overrides) {
	gp::Config cfg;
	cfg.set_override("character=" + gp::share_dir() + "/characters/quartic.sx");
	for (const auto& o : overrides) cfg.set_override(o);
	return cfg;
}

std::vector<gp::Individual> scored_population(const gp::Config& cfg, const gp::Problem& p) {
	auto pop = gp::init_population(p, cfg, nullptr);
	gp::score_population(pop, p, gp::EvalContext{}, true, 1, {});
	return pop;
}

TEST(Islands, InitialPopulationIsSpreadOverTheGroups) {
	auto cfg = config({"population=40", "evolutionType=multiGroup", "numGroups=4"});
	auto p = gp::load_problem(cfg);
	std::map<int, int> count;
	for (const auto& ind : gp::init_population(*p, cfg, nullptr)) count[ind.group]++;
	EXPECT_EQ(count, (std::map<int, int>{{0, 10}, {1, 10}, {2, 10}, {3, 10}}));
}

TEST(Islands, RegroupOnlyEveryGroupGenerations) {
	auto cfg = config({"population=40", "evolutionType=multiGroup", "numGroups=4", "groupGenerations=5"});
	auto p = gp::load_problem(cfg);
	auto pop = scored_population(cfg, *p);
	auto same = gp::regroup(pop, cfg, 4);
	for (size_t i = 0; i < pop.size(); i++) EXPECT_EQ(same[i].group, pop[i].group);
	auto merged = gp::regroup(pop, cfg, 5);
	// Dealt out by rank: the k-th best goes to group k mod 4.
	auto ranked = gp::ranked(merged);
	for (size_t r = 0; r < ranked.size(); r++) EXPECT_EQ(ranked[r].group, int(r % 4)) << r;
}

TEST(Islands, SelectionAndBreedingStayInsideGroups) {
	auto cfg = config({"population=40", "evolutionType=multiGroup", "numGroups=4", "groupGenerations=5"});
	auto p = gp::load_problem(cfg);
	auto pop = scored_population(cfg, *p);
	std::map<std::string, int> group_of;
	for (const auto& ind : pop) group_of[ind.id] = ind.group;
	auto parents = gp::tournament_select(pop, cfg, 2);
	for (const auto& par : parents) EXPECT_EQ(par.group, group_of[par.id]);
	for (const auto& child : gp::breed(parents, *p, cfg, 2))
		for (const auto& id : child.parents) EXPECT_EQ(child.group, group_of[id]) << child.id;
}

TEST(Islands, CycleCountsGroupGenerations) {
	auto cfg = config({"evolutionType=multiGroup", "numGroups=2", "groupGenerations=10"});
	EXPECT_EQ(gp::cycle_of(cfg, 1), 1);
	EXPECT_EQ(gp::cycle_of(cfg, 10), 1);
	EXPECT_EQ(gp::cycle_of(cfg, 11), 2);
	EXPECT_EQ(gp::cycle_of(config({}), 50), 1);
}

TEST(Crowding, ChildrenComeInPairsOfTheSameTwoParents) {
	auto cfg = config({"population=30"});
	auto p = gp::load_problem(cfg);
	auto pop = scored_population(cfg, *p);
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
	auto cfg = config({"population=30"});
	auto p = gp::load_problem(cfg);
	auto pop = scored_population(cfg, *p);
	auto a = gp::crowd_children(pop, *p, cfg, 2);
	std::reverse(pop.begin(), pop.end());
	auto b = gp::crowd_children(pop, *p, cfg, 2);
	ASSERT_EQ(a.size(), b.size());
	for (size_t i = 0; i < a.size(); i++) EXPECT_EQ(a[i].parents, b[i].parents);
}

gp::Individual scored(const std::string& id, double fitness, std::vector<double> terms,
                      std::vector<std::string> parents = {}) {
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
	EXPECT_EQ(next[1].parents, std::vector<std::string>{"A"});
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

}  // namespace
