// Config files: the thesis's own file, defaults, errors naming the line and
// the nearest key, command-line overrides, and node switches.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gp_fixture.hpp"
#include "gp/cli.hpp"
#include "gp/config.hpp"
#include "gp/problem.hpp"
#include "problems/load.hpp"

using namespace gp;

namespace {

std::string fixture(const std::string& name) {
	std::string here = __FILE__;  // tests/unit/test_gp_config.cc
	size_t slash = here.rfind('/');
	std::string dir = slash == std::string::npos ? "." : here.substr(0, slash);
	return dir + "/../fixtures/" + name;
}

// Writes `text` to a fresh file and returns its path.
std::string write_temp(const std::string& name, const std::string& text) {
	std::string path = scratch_path("gp_config_" + name);
	FILE* f = std::fopen(path.c_str(), "w");
	EXPECT_NE(f, nullptr) << path;
	if (f) {
		std::fputs(text.c_str(), f);
		std::fclose(f);
	}
	return path;
}

Config load_text(const std::string& text) {
	Config c;
	c.load(write_temp("cfg.cfg", text));
	return c;
}

// The error loading `text` throws (and the test fails when there is none).
InputError load_error(const std::string& text) {
	std::string path = write_temp("bad.cfg", text);
	try {
		Config c;
		c.load(path);
	} catch (const InputError& e) {
		EXPECT_EQ(e.source, path);
		return e;
	}
	ADD_FAILURE() << "no error for: " << text;
	return InputError("", 0, 0, "");
}

// Runs run_tool on argv; the body stores the Cli it got.
int run(std::vector<std::string> args, Cli* got, std::string* err = nullptr, const char* usage = nullptr,
        std::string* out = nullptr) {
	std::vector<char*> argv;
	args.insert(args.begin(), "gp-test");
	for (std::string& a : args) argv.push_back(a.data());
	argv.push_back(nullptr);
	testing::internal::CaptureStderr();
	testing::internal::CaptureStdout();
	int rc = run_tool("gp-test", usage ? usage : "usage: gp-test -c CFG [-s SEED] [-g GEN] [-j N] [-v]\n",
	                  {{"--best", true}, {"--flag", false}}, int(args.size()),
	                  argv.data(), [&](Cli& cli) {
		                  *got = cli;
		                  return 0;
	                  });
	std::string o = testing::internal::GetCapturedStdout();
	std::string e = testing::internal::GetCapturedStderr();
	if (err) *err = e;
	if (out) *out = o;
	return rc;
}

}  // namespace

// ---------------------------------------------------------------------------
// The thesis file

TEST(ConfigThesis, AppendixB2IsAcceptedAsItIs) {
	Config c;
	ASSERT_NO_THROW(c.load(fixture("thesis.cfg")));
	EXPECT_EQ(c.str("character"), "BipedStats");
	EXPECT_EQ(c.integer("population"), 4000);
	EXPECT_EQ(c.integer("generations"), 100);
	EXPECT_EQ(c.integer("tournamentSize"), 12);
	EXPECT_EQ(c.integer("nodeLimit"), 150);
	EXPECT_FALSE(c.flag("crowding"));
	EXPECT_EQ(c.integer("crowdGenerations"), 70);
	EXPECT_EQ(c.str("evolutionType"), "singleGroup");
	EXPECT_EQ(c.integer("groupGenerations"), 50);
	EXPECT_EQ(c.integer("numGroups"), 10);
	EXPECT_EQ(c.number("mutationFraction"), 0.1);
	EXPECT_EQ(c.number("recombinationFraction"), 0.8);
	EXPECT_EQ(c.number("initMutationFraction"), 0.2);
	EXPECT_EQ(c.number("initRecombinationFraction"), 0.6);
	EXPECT_EQ(c.integer("perGenerationOutput"), 9);
	EXPECT_EQ(c.integer("finalGenerationOutput"), 20);
	EXPECT_EQ(c.number("heightLimit"), 10.0);
	EXPECT_EQ(c.integer("maxSteps"), 1000);
	EXPECT_EQ(c.number("worldGravity"), -9.81);
	EXPECT_EQ(c.number("worldCFM"), 0.0001);
	EXPECT_EQ(c.number("worldERP"), 0.4);
	EXPECT_EQ(c.number("worldSurfaceLayer"), 0.001);
	EXPECT_EQ(c.number("worldMCVel"), INFINITY);
	EXPECT_EQ(c.number("cSoftCFM"), 0.001);
	EXPECT_EQ(c.number("cSoftERP"), 0.4);
	EXPECT_EQ(c.number("cMu"), INFINITY);
	EXPECT_EQ(c.number("cBounce"), 0.05);
	EXPECT_EQ(c.number("cBounceVel"), 0.5);
	ASSERT_EQ(c.node_switches().size(), 2u);
	EXPECT_EQ(c.node_switches()[0], std::make_pair(std::string("Sin"), false));
	EXPECT_EQ(c.node_switches()[1], std::make_pair(std::string("Cos"), false));
}

TEST(ConfigThesis, BipedStatsIsTheBipedWithFeet) {
	Config c;
	ASSERT_NO_THROW(c.load(fixture("thesis.cfg")));
	EXPECT_EQ(gp::character_alias("BipedStats"), "biped-feet");
	EXPECT_EQ(gp::character_alias("biped"), "biped");
	std::string path = gp::find_character(c.str("character"), c.base_dir());
	ASSERT_FALSE(path.empty());
	EXPECT_EQ(path.substr(path.rfind('/') + 1), "biped-feet.sx");
	EXPECT_NE(("\n" + c.dump()).find("\ncharacter biped-feet\n"), std::string::npos);
}

TEST(ConfigThesis, EveryThesisKeyIsKnown) {
	auto known = Config::known_keys();
	for (const char* k :
	     {"character", "population", "generations", "tournamentSize", "nodeLimit", "crowding", "crowdGenerations",
	      "evolutionType", "groupGenerations", "numGroups", "mutationFraction", "recombinationFraction",
	      "initMutationFraction", "initRecombinationFraction", "perGenerationOutput", "finalGenerationOutput",
	      "heightLimit", "maxSteps", "worldGravity", "worldCFM", "worldERP", "worldSurfaceLayer", "worldMCVel",
	      "cSoftCFM", "cSoftERP", "cMu", "cBounce", "cBounceVel", "Sin", "Cos"})
		EXPECT_NE(std::find(known.begin(), known.end(), k), known.end()) << k;
}

TEST(ConfigThesis, ShippedConfigsLoad) {
	Config c;
	ASSERT_NO_THROW(c.load(fixture("../../share/configs/quartic.cfg")));
	EXPECT_EQ(c.str("character"), "quartic");
}

// ---------------------------------------------------------------------------
// Values

TEST(ConfigValues, DefaultsWhenNotGiven) {
	Config c;
	EXPECT_FALSE(c.has("population"));
	EXPECT_EQ(c.integer("population"), 500);
	EXPECT_EQ(c.integer("nodeLimit"), 100);
	EXPECT_EQ(c.integer("tournamentSize"), 7);
	EXPECT_EQ(c.integer("seed"), 1);
	EXPECT_EQ(c.str("evolutionType"), "singleGroup");
	EXPECT_EQ(c.number("worldMCVel"), INFINITY);
	EXPECT_EQ(c.number("constDeviation"), 1);
	EXPECT_EQ(c.str("nonsense"), "");
	EXPECT_TRUE(c.node_switches().empty());
}

TEST(ConfigValues, CommentsBlanksTabsAndLineEndings) {
	Config c = load_text(
	    "# a comment\n"
	    "\n"
	    "   \t\n"
	    "population\t30   # trailing comment\n"
	    "  generations 7\r\n"
	    "character my character.sx\n"
	    "seed 42");  // no final newline
	EXPECT_TRUE(c.has("population"));
	EXPECT_EQ(c.integer("population"), 30);
	EXPECT_EQ(c.integer("generations"), 7);
	EXPECT_EQ(c.str("character"), "my character.sx");
	EXPECT_EQ(c.integer("seed"), 42);
}

TEST(ConfigValues, InfiniteAndNumbers) {
	Config c = load_text("worldMCVel infinite\ncMu infinity\ncBounce 1e-3\nworldGravity -9.81\nheightLimit -inf\n");
	EXPECT_EQ(c.number("worldMCVel"), INFINITY);
	EXPECT_EQ(c.number("cMu"), INFINITY);
	EXPECT_EQ(c.number("cBounce"), 0.001);
	EXPECT_EQ(c.number("worldGravity"), -9.81);
	EXPECT_EQ(c.number("heightLimit"), -INFINITY);
}

TEST(ConfigValues, LaterLinesWin) {
	Config c = load_text("population 10\npopulation 20\n");
	EXPECT_EQ(c.integer("population"), 20);
}

TEST(ConfigValues, DumpReadsBackTheSame) {
	Config c = load_text("population 30\nworldMCVel infinite\nSin 0\nIflz 1\n");
	std::string d = c.dump();
	EXPECT_TRUE(contains(d, "population 30\n"));
	EXPECT_TRUE(contains(d, "nodeLimit 100\n"));  // defaults are written out too
	EXPECT_TRUE(contains(d, "Sin 0\nIflz 1\n"));
	Config again = load_text(d);
	EXPECT_EQ(again.dump(), d);
}

// ---------------------------------------------------------------------------
// Errors

TEST(ConfigErrors, UnknownKeyNamesTheLineAndTheNearestKey) {
	auto e = load_error("# settings\npopulation 10\n\n  tournamentSise 5\n");
	EXPECT_EQ(e.line, 4);
	EXPECT_EQ(e.col, 3);
	EXPECT_TRUE(contains(e.what(), "unknown key 'tournamentSise'")) << e.what();
	EXPECT_TRUE(contains(e.what(), "did you mean 'tournamentSize'")) << e.what();
}

TEST(ConfigErrors, UnknownKeyWithoutAValue) {
	auto e = load_error("population 10\npopluation\n");
	EXPECT_EQ(e.line, 2);
	EXPECT_TRUE(contains(e.what(), "unknown key 'popluation'")) << e.what();
	EXPECT_TRUE(contains(e.what(), "'population'")) << e.what();
}

TEST(ConfigErrors, NearestKeys) {
	EXPECT_EQ(Config::nearest_key("nodelimit"), "nodeLimit");
	EXPECT_EQ(Config::nearest_key("popluation"), "population");
	EXPECT_EQ(Config::nearest_key("generation"), "generations");
	EXPECT_EQ(Config::nearest_key("mutationFractoin"), "mutationFraction");
	EXPECT_EQ(Config::nearest_key("constMutationFractoin"), "constMutationFraction");
	EXPECT_EQ(Config::nearest_key("constMutationDeviaton"), "constMutationDeviation");
	EXPECT_EQ(Config::nearest_key("climbFractoin"), "climbFraction");
	EXPECT_EQ(Config::nearest_key("initClockFrac"), "initClockFraction");
	EXPECT_EQ(Config::nearest_key("initSeeds"), "initSeed");
	EXPECT_EQ(Config::nearest_key("initSeedFractoin"), "initSeedFraction");
	EXPECT_EQ(Config::nearest_key("migrant"), "migrants");
	EXPECT_EQ(Config::nearest_key("uniqueFitnes"), "uniqueFitness");
	EXPECT_EQ(Config::nearest_key("initMutationFrac"), "initMutationFraction");
	EXPECT_EQ(Config::nearest_key("worldcfm"), "worldCFM");
	EXPECT_EQ(Config::nearest_key("sin"), "Sin");
	EXPECT_EQ(Config::nearest_key("Fmodd"), "Fmod");
}

TEST(ConfigErrors, BadValues) {
	struct Case {
		const char* text;
		const char* message;
	} cases[] = {
	    {"population ten\n", "expected an integer"},
	    {"population 1.5\n", "expected an integer"},
	    {"population -5\n", "an integer from 1 to 100000000"},
	    {"population 1e9\n", "an integer from 1 to 100000000"},
	    {"numGroups 0\n", "an integer from 1 to"},
	    {"maxSteps 0\n", "an integer at least 1"},
	    // Values ODE would abort on, or that mean nothing.
	    {"stepSize 0\n", "a finite number from 0.000001 to 1"},
	    {"stepSize -0.01\n", "from 0.000001 to 1"},
	    {"worldCFM 0\n", "a finite number greater than 0"},
	    {"worldGravity inf\n", "a finite number"},
	    {"worldGravity infinite\n", "a finite number"},
	    {"worldERP 5\n", "a finite number from 0 to 1"},
	    {"cMu -1\n", "'infinite' or a number at least 0"},
	    {"worldMCVel -inf\n", "at least 0"},
	    {"constDeviation -1\n", "a finite number from 0 to 1e+300"},
	    {"constDeviation 1e308\n", "a finite number from 0 to 1e+300"},
	    {"tournamentSize 10000000\n", "an integer from 1 to 1000000"},
	    {"mutationFraction 1.5\n", "from 0 to 1"},
	    {"population inf\n", "expected an integer"},
	    {"seed 1e300\n", "no larger than"},
	    {"population 10 20\n", "takes one value"},
	    {"population\n", "has no value"},
	    {"crowding 2\n", "0 or 1"},
	    {"crowding yes\n", "0 or 1"},
	    {"evolutionType islands\n", "one of: singleGroup multiGroup"},
	    {"worldStepper fast\n", "one of: step quick"},
	    {"mutationFraction lots\n", "a finite number"},
	    {"mutationFraction nan\n", "a finite number"},
	    {"cMu nan\n", "'infinite' or a number"},
	    {"Sin off\n", "node switch 'Sin' takes 0 or 1"},
	    {"Sin 0 1\n", "takes 0 or 1"},
	    {"Sin\n", "has no value"},
	};
	for (const Case& c : cases) {
		auto e = load_error(std::string("# first\n") + c.text);
		EXPECT_EQ(e.line, 2) << c.text;
		EXPECT_EQ(e.col, 1) << c.text;
		EXPECT_TRUE(contains(e.what(), c.message)) << c.text << ": " << e.what();
	}
}

TEST(ConfigErrors, MissingFile) {
	Config c;
	try {
		c.load("/nonexistent/run.cfg");
		FAIL() << "no error";
	} catch (const InputError& e) {
		EXPECT_EQ(e.source, "/nonexistent/run.cfg");
	}
}

// ---------------------------------------------------------------------------
// Overrides

TEST(ConfigOverride, KeyEqualsValue) {
	Config c = load_text("population 10\n");
	c.set_override("population=25");
	EXPECT_EQ(c.integer("population"), 25);
	c.set_override("worldMCVel=infinite");
	EXPECT_EQ(c.number("worldMCVel"), INFINITY);
	c.set_override("Cos=0");
	ASSERT_EQ(c.node_switches().size(), 1u);
	EXPECT_FALSE(c.node_switches()[0].second);
	EXPECT_THROW(c.set_override("population"), InputError);
	EXPECT_THROW(c.set_override("population=x"), InputError);
	try {
		c.set_override("popultion=3");
		FAIL();
	} catch (const InputError& e) {
		EXPECT_EQ(e.where(), "command line");
		EXPECT_TRUE(contains(e.what(), "did you mean 'population'")) << e.what();
	}
}

TEST(ConfigOverride, SharedOptionsAToolDoesNotUseAreRefused) {
	Cli cli;
	std::string err;
	for (const char* opt : {"-g", "-j", "-s"}) {
		EXPECT_EQ(run({opt, "3"}, &cli, &err, "usage: gp-test [-v]\n"), 2) << opt;
		EXPECT_TRUE(contains(err, std::string("unknown option '") + opt + "' (gp-test does not use it)")) << err;
	}
	EXPECT_EQ(run({"-v"}, &cli, &err, "usage: gp-test [-g GEN]\n"), 2);
	EXPECT_EQ(run({"-g", "3", "-v"}, &cli, &err, "usage: gp-test [-g GEN] [-v]\n"), 0) << err;
}

TEST(ConfigOverride, AToolThatReadsNoConfigRefusesAndDoesNotListConfigOptions) {
	Cli cli;
	std::string err, out;
	EXPECT_EQ(run({"-c", "quartic"}, &cli, &err, "usage: gp-test [-v]\n"), 2);
	EXPECT_TRUE(contains(err, "unknown option '-c' (gp-test does not use it)")) << err;
	for (const char* opt : {"--print-config", "--population=3"}) {
		EXPECT_EQ(run({opt}, &cli, &err, "usage: gp-test [-v]\n"), 2) << opt;
		EXPECT_TRUE(contains(err, std::string("unknown option '") + opt + "' (gp-test reads no config)")) << err;
	}
	// An own option's inline value is not a config key.
	EXPECT_EQ(run({"--best=3"}, &cli, &err, "usage: gp-test [-v]\n"), 0) << err;
	ASSERT_EQ(run({"--help"}, &cli, &err, "usage: gp-test [-v]\n", &out), 0);
	EXPECT_TRUE(contains(out, "  -v ")) << out;
	EXPECT_TRUE(contains(out, "--version")) << out;
	for (const char* listed : {"-c CFG", "-s SEED", "-g GEN", "-j N", "--print-config", "--KEY=VALUE"})
		EXPECT_FALSE(contains(out, listed)) << listed << " in " << out;
	ASSERT_EQ(run({"--help"}, &cli, &err, nullptr, &out), 0);
	for (const char* listed : {"-c CFG", "-s SEED", "-g GEN", "-j N", "-v ", "--print-config", "--KEY=VALUE"})
		EXPECT_TRUE(contains(out, listed)) << listed << " not in " << out;
}

TEST(ConfigOverride, CommandLineOverridesTheFile) {
	std::string path = write_temp("cli.cfg", "population 10\nnodeLimit 40\n");
	Cli cli;
	ASSERT_EQ(run({"-c", path, "--population=20", "-s", "9", "-g", "3", "-j", "2", "-v", "--best", "5", "--flag", "in.sx"},
	              &cli),
	          0);
	EXPECT_EQ(cli.cfg.integer("population"), 20);
	EXPECT_EQ(cli.cfg.integer("nodeLimit"), 40);
	EXPECT_EQ(cli.cfg.integer("seed"), 9);
	EXPECT_EQ(cli.generation, 3);
	EXPECT_EQ(cli.jobs, 2);
	EXPECT_TRUE(cli.verbose);
	EXPECT_EQ(cli.get("--best"), "5");
	EXPECT_EQ(cli.get_int("--best"), 5);
	EXPECT_TRUE(cli.has("--flag"));
	EXPECT_EQ(cli.args, std::vector<std::string>{"in.sx"});
	// The override wins wherever it stands on the line.
	ASSERT_EQ(run({"--population=30", "-c", path}, &cli), 0);
	EXPECT_EQ(cli.cfg.integer("population"), 30);
	ASSERT_EQ(run({"--best=7"}, &cli), 0);
	EXPECT_EQ(cli.get("--best"), "7");
}

TEST(ConfigOverride, CommandLineErrors) {
	std::string path = write_temp("cli2.cfg", "population 10\n");
	Cli cli;
	std::string err;
	EXPECT_EQ(run({"-c", path, "--populaton=20"}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "gp-test: command line: unknown key 'populaton'")) << err;
	EXPECT_TRUE(contains(err, "did you mean 'population'")) << err;
	EXPECT_EQ(run({"--bogus"}, &cli, &err), 2);
	EXPECT_TRUE(contains(err, "unknown option '--bogus'")) << err;
	EXPECT_EQ(run({"-g", "0"}, &cli, &err), 2);
	EXPECT_EQ(run({"-j", "x"}, &cli, &err), 2);
	EXPECT_EQ(run({"-c"}, &cli, &err), 2);
	std::string bad = write_temp("cli3.cfg", "population 10\nnodeLimit many\n");
	EXPECT_EQ(run({"-c", bad}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "gp-test: " + bad + ":2:1: bad value 'many' for nodeLimit")) << err;
}

TEST(ConfigCheck, FractionsSummingPastOneAreRefusedAtTheLaterLine) {
	std::string path = write_temp("sum.cfg", "mutationFraction 0.5\npopulation 10\nrecombinationFraction 0.6\n");
	Cli cli;
	std::string err;
	EXPECT_EQ(run({"-c", path}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "gp-test: " + path + ":3:1: recombinationFraction 0.6 and mutationFraction 0.5 sum to 1.1"))
	    << err;
	std::string init = write_temp("sum2.cfg", "initRecombinationFraction 0.9\n");
	EXPECT_EQ(run({"-c", init}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, init + ":1:1: initRecombinationFraction 0.9 and initMutationFraction 0.2 sum to"))
	    << err;
	std::string fine = write_temp("sum3.cfg", "mutationFraction 0.2\nrecombinationFraction 0.8\n");
	EXPECT_EQ(run({"-c", fine}, &cli, &err), 0) << err;
	EXPECT_EQ(run({"-c", fine, "--mutationFraction=0.3"}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "gp-test: command line: recombinationFraction 0.8 and mutationFraction 0.3")) << err;
}

TEST(ConfigCheck, ConstantMutantsCountInTheSum) {
	std::string path = write_temp("sum4.cfg", "recombinationFraction 0.8\nmutationFraction 0.1\nconstMutationFraction 0.2\n");
	Cli cli;
	std::string err;
	EXPECT_EQ(run({"-c", path}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "gp-test: " + path +
	                              ":3:1: recombinationFraction 0.8, mutationFraction 0.1 and constMutationFraction 0.2 "
	                              "sum to 1.1, more than 1"))
	    << err;
	EXPECT_EQ(run({"-c", path, "--constMutationFraction=0.1"}, &cli, &err), 0) << err;
	EXPECT_EQ(run({"-c", path, "--constMutationDeviation=-1"}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "constMutationDeviation")) << err;
}

TEST(ConfigCheck, ClimbingNeedsTheElite) {
	std::string path = write_temp("climb.cfg", "population 10\nclimbFraction 0.2\n");
	Cli cli;
	std::string err;
	EXPECT_EQ(run({"-c", path}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "gp-test: " + path + ":2:1: climbFraction 0.2 needs elitism of at least 1")) << err;
	EXPECT_EQ(run({"-c", path, "--elitism=1"}, &cli, &err), 0) << err;
	EXPECT_EQ(run({"-c", path, "--climbFraction=1.5", "--elitism=1"}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "climbFraction")) << err;
	EXPECT_EQ(run({"-c", path, "--initClockFraction=-0.1"}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "initClockFraction")) << err;
}

TEST(ConfigCheck, ASeedFractionNeedsASeedFile) {
	std::string path = write_temp("seeded.cfg", "population 10\ninitSeedFraction 0.2\n");
	Cli cli;
	std::string err;
	EXPECT_EQ(run({"-c", path}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "gp-test: " + path + ":2:1: initSeedFraction 0.2 needs initSeed")) << err;
	EXPECT_EQ(run({"-c", path, "--initSeed=walker-hand"}, &cli, &err), 0) << err;
	EXPECT_EQ(run({"-c", path, "--initSeedConstants=-1"}, &cli, &err), 1);
	EXPECT_TRUE(contains(err, "initSeedConstants")) << err;
}

TEST(ConfigCheck, ADeviceIsNotAConfig) {
	InputError e("", 0, 0, "");
	try {
		Config c;
		c.load("/dev/zero");
		ADD_FAILURE() << "no error";
	} catch (const InputError& got) {
		e = got;
	}
	EXPECT_EQ(e.source, "/dev/zero");
	EXPECT_TRUE(contains(e.what(), "longer than")) << e.what();
}

// ---------------------------------------------------------------------------
// Node switches

TEST(ConfigNodes, SwitchesAreKeptInFileOrder) {
	Config c = load_text("Sin 0\nCos 0\nSin 1\nJoint 0\n");
	ASSERT_EQ(c.node_switches().size(), 4u);
	EXPECT_EQ(c.node_switches()[2], std::make_pair(std::string("Sin"), true));
	EXPECT_EQ(c.node_switches()[3].first, "Joint");
	for (const char* n : {"Add", "Sub", "Mul", "Div", "Iflz", "Sin", "Cos", "Max", "Min", "Fmod", "Const", "Joint",
	                      "Contact", "Balance", "Time", "Set", "Input", "Osc"})
		EXPECT_TRUE(is_node_config_name(n)) << n;
	EXPECT_FALSE(is_node_config_name("sin"));
	EXPECT_FALSE(is_node_config_name("population"));
}

TEST(ConfigNodes, SwitchesReachTheProblemsNodeSet) {
	Config c = load_text("character quartic\nSin 0\nCos 0\nIflz 0\nCos 1\n");
	auto p = load_problem(c);
	std::vector<std::string> on;
	for (const NodeKind* k : p->nodes().functions()) on.push_back(k->config_name);
	EXPECT_EQ(on, (std::vector<std::string>{"Add", "Sub", "Mul", "Div", "Cos", "Max", "Min", "Fmod"}));
	c.set_override("Const=0");
	p = load_problem(c);
	ASSERT_EQ(p->nodes().terminals().size(), 1u);  // x alone
	EXPECT_EQ(p->nodes().terminals()[0]->symbol, "x");
}

TEST(ConfigNodes, ConstantDistribution) {
	Config c = load_text("character quartic\nconstMean 3\nconstDeviation 0.5\n");
	auto p = load_problem(c);
	EXPECT_EQ(p->nodes().const_mean, 3);
	EXPECT_EQ(p->nodes().const_dev, 0.5);
}
