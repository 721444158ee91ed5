// The fitness form (lib/sim/fitness.cc, expression.cc): terms, its tracker
// over a test, inactivity checks and the errors of its language.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "gp/problem.hpp"
#include "sim/character_problem.hpp"
#include "sim_fixture.hpp"

namespace {

sim::FitnessSpec fitness(const std::string& form) {
	std::vector<gp::Sexp> all = gp::parse_all(form, "f.sx");
	sim::ConfigLookup config = [](const std::string& key, double& v) {
		if (key != "maxSteps") return false;
		v = 1000;
		return true;
	};
	return sim::parse_fitness(all.at(0), "f.sx", {"pelvis", "ball"}, config, 1000);
}

std::string fitness_error(const std::string& form) {
	try {
		fitness(form);
	} catch (const gp::InputError& e) {
		return std::to_string(e.line) + ":" + std::to_string(e.col) + ": " + e.what();
	}
	return "";
}

}  // namespace

TEST(SimFitness, MapIsLinearAndClamped) {
	// The thesis's own example (6.2.1): Map(4.3, 8, 3, 1, 0) = 0.26.
	EXPECT_NEAR(sim::map_range(4.3, 8, 3, 1, 0), 0.26, 1e-12);
	EXPECT_EQ(sim::map_range(9, 8, 3, 1, 0), 1);
	EXPECT_EQ(sim::map_range(1, 8, 3, 1, 0), 0);
	// Reversed output ranges: the low-height penalty grows as the height falls.
	EXPECT_EQ(sim::map_range(5, 5, 3.5, 0, 1), 0);
	EXPECT_EQ(sim::map_range(3, 5, 3.5, 0, 1), 1);
	EXPECT_NEAR(sim::map_range(4.25, 5, 3.5, 0, 1), 0.5, 1e-12);
}

TEST(SimFitness, TermsInDeclaredOrderGoalFirst) {
	sim::FitnessSpec f = fitness(R"((fitness (let half 0.5) (goal g (map (z pelvis) 10 0 4 0))
	  (penalty b (* half (map (y pelvis) 1 0 1 0))) (penalty a (map steps 1000 0 0 1))))");
	EXPECT_EQ(f.term_names, (std::vector<std::string>{"g", "b", "a"}));
	// Lowest passing: goal 0 minus phi times the largest penalties (0.5 + 1).
	EXPECT_DOUBLE_EQ(f.lowest_passing(1), -1.5);
	EXPECT_DOUBLE_EQ(f.lowest_passing(0.25), -0.375);
	EXPECT_LT(f.failure_score(1), -1.5);
}

TEST(SimFitness, TrackerReducesOverTheTestAndChecksEachStep) {
	sim::FitnessSpec f = fitness(R"((fitness
	  (goal top (max-of (y pelvis)))
	  (penalty low (min-of (y pelvis)))
	  (penalty mean (mean-of (y pelvis)))
	  (penalty end (distance pelvis ball))
	  (penalty facing (min-of (dot pelvis z z)))
	  (exit (< (y pelvis) 1))
	  (fail (> (y pelvis) (+ 5 phi)))
	  (failure -100)))");
	double pelvis[3] = {0, 2, 0}, ball[3] = {3, 2, 4};
	double identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
	sim::FitnessTracker t(f, {pelvis, ball}, {identity, identity});
	t.start(0.5);
	pelvis[1] = 3;
	EXPECT_EQ(t.after_step(1), sim::Verdict::Go);
	pelvis[1] = 5.4;  // below 5 + phi
	EXPECT_EQ(t.after_step(2), sim::Verdict::Go);
	pelvis[1] = 0.5;
	EXPECT_EQ(t.after_step(3), sim::Verdict::Exit);
	double terms[5];
	t.finish(3, terms);
	EXPECT_EQ(terms[0], 5.4);
	EXPECT_EQ(terms[1], 0.5);
	EXPECT_DOUBLE_EQ(terms[2], (2 + 3 + 5.4 + 0.5) / 4);
	EXPECT_DOUBLE_EQ(terms[3], std::sqrt(9 + 1.5 * 1.5 + 16));
	EXPECT_EQ(terms[4], 1);
	// A hard constraint: too high fails.
	t.start(0.5);
	pelvis[1] = 5.6;
	EXPECT_EQ(t.after_step(1), sim::Verdict::Fail);
}

// A step reads a program that is one number of the state (or its
// magnitude, or it against a number) without running it: the same values
// as the program run, here written as (min E E) so that it must run, over
// states with NaN, infinities and signed zeros.
TEST(SimFitness, DirectReadsAgreeWithThePrograms) {
	auto both = [](const char* e) { return std::string("(min ") + e + " " + e + ")"; };
	const char* reads[] = {"(y pelvis)", "(abs (x pelvis))", "(dot pelvis z z)", "(dot ball x y)", "(z ball)"};
	std::string direct = "(fitness (goal g0 (max-of (y pelvis)))", ran = "(fitness (goal g0 (max-of " + both("(y pelvis)") + "))";
	int k = 1;
	for (const char* e : reads)
		for (const char* red : {"max-of", "min-of", "mean-of"}) {
			std::string n = "t" + std::to_string(k++);
			direct += std::string(" (penalty ") + n + " (" + red + " " + e + "))";
			ran += std::string(" (penalty ") + n + " (" + red + " " + both(e) + "))";
		}
	// Compared with numbers of phi, and with phi itself.
	const char* compared[] = {"(fail (< (dot pelvis z z) (+ -0.5 phi)))", "(exit (> (y ball) (map phi 1 0 3 -2)))",
	                          "(penalty tp (max-of (< (x ball) (* phi (- 2 phi)))))", "(exit (> (z pelvis) phi))"};
	for (const char* c : compared) direct += c;
	ran += " (fail (< " + both("(dot pelvis z z)") + " (+ -0.5 phi))) (exit (> " + both("(y ball)") +
	       " (map phi 1 0 3 -2))) (penalty tp (max-of (< " + both("(x ball)") + " (* phi (- 2 phi))))) (exit (> " +
	       both("(z pelvis)") + " phi))";
	direct += " (exit (< (y pelvis) 0.5)) (fail (> (dot pelvis y y) 2)) (exit (> (abs (x pelvis)) 9)) (failure -100))";
	ran += " (exit (< " + both("(y pelvis)") + " 0.5)) (fail (> " + both("(dot pelvis y y)") + " 2)) (exit (> " +
	       both("(abs (x pelvis))") + " 9)) (failure -100))";
	sim::FitnessSpec fd = fitness(direct), fr = fitness(ran);
	ASSERT_EQ(fd.terms.size(), fr.terms.size());
	double pelvis[3], ball[3], rp[12], rb[12];
	sim::FitnessTracker td(fd, {pelvis, ball}, {rp, rb}), tr(fr, {pelvis, ball}, {rp, rb});
	const double odd[] = {NAN, INFINITY, -INFINITY, 0.0, -0.0, 0.5, 2.0, 9.0, -9.5, 1e-310};
	unsigned seed = 7;
	auto draw = [&]() {
		seed = seed * 1103515245u + 12345u;
		unsigned r = seed >> 8;
		return r % 4 == 0 ? odd[(r >> 2) % 10] : double(int(r % 4001) - 2000) / 200;
	};
	int verdicts = 0;
	for (int test = 0; test < 400; test++) {
		for (double* a : {pelvis, ball, rp, rb})
			for (int i = 0; i < (a == pelvis || a == ball ? 3 : 12); i++) a[i] = double(i % 5) / 4;
		const double phi = double(test % 5) / 4;
		td.start(phi), tr.start(phi);
		for (long step = 1; step <= 30; step++) {
			for (double* a : {pelvis, ball, rp, rb})
				for (int i = 0; i < (a == pelvis || a == ball ? 3 : 12); i++) a[i] = draw();
			sim::Verdict vd = td.after_step(step), vr = tr.after_step(step);
			ASSERT_EQ(vd, vr) << "test " << test << " step " << step;
			verdicts += vd != sim::Verdict::Go;
			double a[32], b[32];
			td.finish(step, a), tr.finish(step, b);
			for (size_t i = 0; i < fd.terms.size(); i++)
				ASSERT_TRUE(std::memcmp(&a[i], &b[i], sizeof a[i]) == 0 || (std::isnan(a[i]) && std::isnan(b[i])))
				    << "term " << i << ": " << a[i] << " against " << b[i];
			if (vd != sim::Verdict::Go) break;
		}
	}
	EXPECT_GT(verdicts, 100);  // the checks fired, both ways alike
	// Every read above but (min E E) is direct.
	EXPECT_EQ(td.direct_reads(), fd.reductions.size() + fd.checks.size());
	EXPECT_EQ(fd.checks.size(), 6u);
	EXPECT_EQ(tr.direct_reads(), 0u);
}

// The shipped walkers' fitness forms run no program in a step: their
// reductions and checks (one against (+ -0.5 phi)) are all read directly.
TEST(SimFitness, ShippedFitnessStepsRunNoProgram) {
	for (const char* name : {"biped-feet", "biped-walk-staged"}) {
		auto p = load_shipped(name, shipped_config(name));
		const sim::FitnessSpec& f = p->character().fitness;
		std::vector<double> state(12 * p->character().bodies.size(), 0);
		std::vector<const double*> at;
		for (size_t b = 0; b < p->character().bodies.size(); b++) at.push_back(&state[12 * b]);
		sim::FitnessTracker t(f, at, at);
		EXPECT_EQ(t.direct_reads(), f.reductions.size() + f.checks.size()) << name;
		EXPECT_GT(f.checks.size(), 1u) << name;
	}
}

TEST(SimFitness, InactiveCheckFiresAfterStillSteps) {
	sim::FitnessSpec f = fitness("(fitness (goal g (z pelvis)) (exit (inactive pelvis 0.1 3)) (failure -1))");
	double pelvis[3] = {0, 0, 0}, ball[3] = {0, 0, 0}, r[12] = {};
	sim::FitnessTracker t(f, {pelvis, ball}, {r, r});
	t.start(1);
	pelvis[2] = 0.05;
	EXPECT_EQ(t.after_step(1), sim::Verdict::Go);
	EXPECT_EQ(t.after_step(2), sim::Verdict::Go);
	pelvis[2] = 0.5;  // moved: the count starts again
	EXPECT_EQ(t.after_step(3), sim::Verdict::Go);
	EXPECT_EQ(t.after_step(4), sim::Verdict::Go);
	EXPECT_EQ(t.after_step(5), sim::Verdict::Go);
	EXPECT_EQ(t.after_step(6), sim::Verdict::Exit);
}

// (gait-steps A B) counts what the census counts: a lift-off, 3 steps or
// more in the air over the other foot, a touch-down 0.5 or more forward,
// the feet in turn.
TEST(SimFitness, GaitStepsCountStepsInTurn) {
	sim::FitnessSpec f = fitness("(fitness (goal g (gait-steps pelvis ball)) (failure -1))");
	double a[3] = {0, 0, 0}, b[3] = {0, 0, 0}, r[12] = {};
	char touching[2] = {1, 1};
	sim::FitnessTracker t(f, {a, b}, {r, r}, touching);
	long n = 0;
	t.start(1);
	// Foot k in the air for `air` steps, landing `ahead` further forward.
	auto step = [&](int k, int air, double ahead) {
		double* z = k == 0 ? &a[2] : &b[2];
		touching[k] = 0;
		for (int i = 0; i < air; i++) EXPECT_EQ(t.after_step(++n), sim::Verdict::Go);
		*z += ahead;
		touching[k] = 1;
		EXPECT_EQ(t.after_step(++n), sim::Verdict::Go);
	};
	double g = -1;
	auto count = [&] {
		t.finish(n, &g);
		return g;
	};
	step(0, 3, 1);
	EXPECT_EQ(count(), 1);
	step(0, 3, 1);  // the same foot again: a hop forward, not a step
	EXPECT_EQ(count(), 1);
	step(1, 2, 1);  // too short in the air
	EXPECT_EQ(count(), 1);
	step(1, 5, 0.4);  // too short a stride
	EXPECT_EQ(count(), 1);
	step(1, 4, 0.6);
	EXPECT_EQ(count(), 2);
	touching[1] = 0;  // both feet up: no weight on the other foot
	step(0, 4, 1);
	touching[1] = 1;
	EXPECT_EQ(count(), 2);
	step(0, 4, 1);
	step(1, 4, 1);
	EXPECT_EQ(count(), 4);
	// A new test starts the count again.
	t.start(1);
	t.finish(0, &g);
	EXPECT_EQ(g, 0);
}

TEST(SimFitness, LanguageErrors) {
	EXPECT_EQ(fitness_error("(fitness (penalty p 1))").substr(0, 5), "1:10:");
	EXPECT_NE(fitness_error("(fitness (goal g (max (y pelvis))))").find("use (max-of ...)"), std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g (z pelvis)) (exit (< (max-of (y pelvis)) 1)))").find("sums up a whole test"),
	          std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g (map 1 2 3)))").find("takes 5 arguments"), std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g (config nonsense)))").find("unknown config key"), std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g (z pelvis)) (failure steps))").find("cannot be used here"), std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g (z pelvis)))").find("no lower bound"), std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g (map (z pelvis) 1 0 1 0)) (failure 0))").find("is not below the lowest passing"),
	          std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g 1) (penalty g 2))").find("duplicate term name"), std::string::npos);
	EXPECT_NE(fitness_error("(fitness (let a b) (let b a) (goal g a))").find("defined in terms of itself"), std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g 1) (test t (push pelvis (force 1))))").find("needs (force F) and (direction"),
	          std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g 1) (test t (push pelvis (at (random 5 2)) (force 1) (direction 1 0 0))))")
	              .find("LO <= HI"),
	          std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g 1) (exit (> (gait-steps pelvis ball) 2)) (failure -1))").find("sums up a whole test"),
	          std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g (gait-steps pelvis pelvis)) (failure -1))").find("two different feet"),
	          std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g (gait-steps pelvis)) (failure -1))").find("takes 2 arguments"),
	          std::string::npos);
	EXPECT_NE(fitness_error("(fitness (goal g 1) (sparkle))").find("unknown field 'sparkle'"), std::string::npos);
}
