// The fuzz targets (see targets.hpp).
#include "targets.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <unistd.h>

#include "gp/config.hpp"
#include "gp/evolve.hpp"
#include "gp/ops.hpp"
#include "gp/problem.hpp"
#include "gp/records.hpp"
#include "gp/rng.hpp"
#include "problems/load.hpp"

namespace fuzz {

namespace {

[[noreturn]] void bug(const std::string& what) {
	std::fprintf(stderr, "fuzz: %s\n", what.c_str());
	std::abort();
}

// Runs one input through `body`: an InputError is a refusal, any other
// exception a bug.
template <class F>
int guarded(const char* target, F body) {
	try {
		body();
	} catch (const gp::InputError&) {
	} catch (const std::exception& e) {
		bug(std::string(target) + ": not an InputError: " + e.what());
	}
	return 0;
}

std::string text_of(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

// Reads every record of `text` as read_population does, then checks them
// against the problem as read_records does.
std::vector<gp::Individual> read_stream(const std::string& text, const gp::Problem& p, const gp::Config& cfg) {
	gp::Reader r(text, "fuzz.sx");
	std::vector<gp::Individual> pop;
	for (gp::Token t; (t = r.next_token()).kind != gp::Token::End;)
		pop.push_back(gp::read_individual(r, t, p.nodes(), int(cfg.integer("nodeLimit"))));
	gp::check_records(pop, p, cfg, "fuzz.sx", true);
	return pop;
}

// Every record written reads back to the same bytes.
void round_trip(const std::vector<gp::Individual>& pop, const gp::Problem& p, const gp::Config& cfg) {
	std::string out;
	for (const gp::Individual& ind : pop) gp::write_individual(out, ind, p.nodes());
	std::vector<gp::Individual> again;
	try {
		again = read_stream(out, p, cfg);
	} catch (const gp::InputError& e) {
		bug("records written do not read back: " + e.where() + ": " + e.what() + "\n" + out);
	}
	std::string out2;
	for (const gp::Individual& ind : again) gp::write_individual(out2, ind, p.nodes());
	if (out2 != out) bug("records read back differ:\n" + out + "---\n" + out2);
}

}  // namespace

// A config file, as if it were one of share/configs: read as -c reads
// it, checked, the problem it names loaded, and its dump read back to the
// same dump.
int config(const uint8_t* data, size_t size) {
	static const std::string path = gp::share_dir() + "/configs/fuzz.cfg";
	return guarded("config", [&] {
		gp::Config cfg;
		cfg.load_text(text_of(data, size), path);
		cfg.check();
		// Only the shipped characters: a fuzzed path could name any file
		// (standard input, say).
		std::string name = cfg.str("character");
		bool shipped = name.find('/') == std::string::npos && name.find('.') == std::string::npos;
		if (shipped) gp::load_problem(cfg);
		// A node file or plug-in that is not there is named by load_problem;
		// unresolved, it would be dumped relative to a directory it is not in.
		for (const char* key : {"nodes", "plugins"})
			for (const std::string& f : cfg.paths(key))
				if (access(f.c_str(), F_OK) != 0) return;
		std::string dump = cfg.dump();
		gp::Config again;
		try {
			again.load_text(dump, path);
			again.check();
		} catch (const gp::InputError& e) {
			bug("a config's dump does not read back: " + e.where() + ": " + e.what() + "\n" + dump);
		}
		if (again.dump() != dump) bug("a config's dump reads back differently:\n" + dump + "---\n" + again.dump());
	});
}

// A character file: loaded as the tools load it, then a random record of
// its controllers written, read back and checked, and scored for a few steps.
int character(const uint8_t* data, size_t size) {
	return guarded("character", [&] {
		gp::Config cfg;
		cfg.set("maxSteps", "5", "fuzz", 0, 0);
		auto p = gp::load_problem_text(text_of(data, size), "fuzz.sx", cfg);
		gp::Rng rng(1);
		std::vector<gp::Individual> pop{gp::random_individual(p->nodes(), p->controller_names(), rng, 12, false)};
		pop[0].id = "g1.i0";
		pop[0].gen = 1;
		round_trip(pop, *p, cfg);
		auto ev = p->make_evaluator();
		gp::EvalContext ctx;
		ev->evaluate(pop[0], ctx);
	});
}

// A stream of records: read and checked against a regression problem and a
// physics character, as gp-sim, gp-select and gp-breed read them, and
// every record that reads written back to the same bytes.
int records(const uint8_t* data, size_t size) {
	struct Setup {
		gp::Config cfg;
		std::unique_ptr<gp::Problem> problems[2];
	};
	static Setup* s = [] {
		auto* s = new Setup;
		s->cfg.set("evolutionType", "multiGroup", "fuzz", 0, 0);
		s->cfg.set("numGroups", "3", "fuzz", 0, 0);
		s->cfg.set("nodeLimit", "60", "fuzz", 0, 0);
		s->cfg.set("character", "quartic", "fuzz", 0, 0);
		s->problems[0] = gp::load_problem(s->cfg);
		s->cfg.set("character", "biped-balance-blend", "fuzz", 0, 0);
		s->problems[1] = gp::load_problem(s->cfg);
		return s;
	}();
	std::string text = text_of(data, size);
	for (auto& p : s->problems)
		guarded("records", [&] { round_trip(read_stream(text, *p, s->cfg), *p, s->cfg); });
	return 0;
}

Entry find(const std::string& name) {
	if (name == "config") return config;
	if (name == "character") return character;
	if (name == "records") return records;
	return nullptr;
}

}  // namespace fuzz
