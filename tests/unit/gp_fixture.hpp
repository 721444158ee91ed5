// Shared by the genetic-library tests: node sets (with ADFs), a problem
// without a simulation, configs, records as text, data roots and scratch
// files.
#pragma once
#include <cstdint>
#include <cstring>

#include "gp/config.hpp"
#include "gp/individual.hpp"
#include "gp/problem.hpp"
#include "gp/sexpr.hpp"
#include "gp/tree.hpp"

// The bit pattern of a double, for byte-exact number checks.
inline uint64_t bits(double v) {
	uint64_t b;
	std::memcpy(&b, &v, sizeof b);
	return b;
}

// The standard node set with inputs x (slot 0) and y (slot 1).
inline gp::NodeSet standard_xy() {
	gp::NodeSet s;
	s.add_standard();
	s.add_input("Input", "x", "", 0);
	s.add_input("Input", "y", "", 1);
	return s;
}

// standard_xy with `count` ADFs of `arity` arguments, bodies of at most
// `limit` nodes (gp-nodes(7)).
inline gp::NodeSet adf_xy(int count = 2, int arity = 2, int limit = 12) {
	gp::NodeSet s = standard_xy();
	s.add_adfs(count, arity, limit);
	return s;
}

// One record as the stream writes it, and read back from text.
inline std::string adf_text(const gp::NodeSet& s, const gp::Individual& ind) {
	std::string out;
	gp::write_individual(out, ind, s);
	return out;
}
inline gp::Individual adf_record(const gp::NodeSet& s, const std::string& text, int limit = 40) {
	gp::Reader r(text, "test.sx");
	return gp::read_individual(r, r.next_token(), s, limit);
}

inline bool has_op(const gp::Tree& t, gp::Op op) {
	for (const gp::Node& n : t.nodes)
		if (n.op == op) return true;
	return false;
}

#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <gtest/gtest.h>
#include <string>

// A path for a scratch file in this process's own new directory (removed at
// exit), so runs by other users or at the same time never meet a file left
// by another.
inline std::string scratch_path(const std::string& name) {
	struct Dir {
		std::string path = testing::TempDir() + "/gp-unit-XXXXXX";
		Dir() {
			if (!mkdtemp(&path[0])) ADD_FAILURE() << "cannot create " << path;
		}
		~Dir() {
			std::error_code ignored;
			std::filesystem::remove_all(path, ignored);
		}
	};
	static const Dir dir;
	return dir.path + "/" + name;
}

// A problem with the standard nodes and input x, controllers as named, terms
// error and hits, and no evaluator.
class TestProblem : public gp::Problem {
public:
	gp::NodeSet set;
	std::vector<std::string> names;
	explicit TestProblem(std::vector<std::string> controllers = {"f"}) : names(std::move(controllers)) {
		set.add_standard();
		set.add_input("Input", "x", "", 0);
	}
	const gp::NodeSet& nodes() const override { return set; }
	std::vector<std::string> controller_names() const override { return names; }
	std::vector<std::string> term_names() const override { return {"error", "hits"}; }
	std::unique_ptr<gp::Evaluator> make_evaluator() const override { return nullptr; }
};

// A config of these KEY=VALUE overrides over the defaults.
inline gp::Config overrides(std::initializer_list<const char*> list) {
	gp::Config c;
	for (const char* o : list) c.set_override(o);
	return c;
}

// The records as a stream writes them.
inline std::string records_text(const std::vector<gp::Individual>& pop, const gp::NodeSet& set) {
	std::string out;
	for (const gp::Individual& ind : pop) gp::write_individual(out, ind, set);
	return out;
}

// GP_DATA_ROOT set to a fresh directory for one test.
struct DataRoot {
	std::string dir;
	explicit DataRoot(const std::string& tag) {
		namespace fs = std::filesystem;
		dir = (fs::temp_directory_path() / ("gp-address-" + tag + "-" + std::to_string(getpid()))).string();
		fs::remove_all(dir);
		fs::create_directories(dir);
		dir = fs::canonical(dir).string();
		setenv("GP_DATA_ROOT", dir.c_str(), 1);
	}
	~DataRoot() {
		unsetenv("GP_DATA_ROOT");
		std::filesystem::remove_all(dir);
	}
};

// The InputError that f throws; fails the test if it throws none.
template <class F>
gp::InputError error_of(F f) {
	try {
		f();
	} catch (const gp::InputError& e) {
		return e;
	}
	ADD_FAILURE() << "no InputError thrown";
	return gp::InputError("", 0, 0, "");
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
