// One option convention for every tool:
//   -c FILE   config file          -s SEED  run seed (the `seed` key)
//   -g GEN    generation           -j N     worker threads
//   -v        progress on stderr   --KEY=VALUE  overrides a config key
//   -h, --help    --version        --print-config (the resolved config)
// plus the tool's own options, declared in a table.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "gp/config.hpp"

namespace gp {

struct ToolOption {
	const char* name;  // "--best" or "-o"
	bool takes_value;
};

struct Cli {
	std::string tool;
	Config cfg;
	int generation = 0;  // 0: not given
	bool config_given = false;           // -c FILE was given
	bool seed_given = false;             // -s SEED was given
	std::vector<std::string> overrides;  // "key=value" in command-line order, -s as "seed=N"
	int jobs = 1;
	bool verbose = false;
	std::map<std::string, std::string> options;  // the tool's own, by name
	std::vector<std::string> args;               // positional

	bool has(const std::string& opt) const { return options.count(opt) > 0; }
	const std::string& get(const std::string& opt) const { return options.at(opt); }
	long get_int(const std::string& opt) const;  // throws UsageError when not an integer
	// Progress goes to stderr only on a terminal or with -v.
	bool show_progress() const;
};

struct UsageError : std::runtime_error {
	using std::runtime_error::runtime_error;
};

// Parses argv, loads the config, runs body; turns errors into
// "tool: where: message" and the exit codes 1 (failure) and 2 (usage).
int run_tool(const char* tool, const char* usage, const std::vector<ToolOption>& own, int argc, char** argv,
             const std::function<int(Cli&)>& body);

// Writes all of s to stdout; throws on a write error (a closed pipe, a full disk).
void write_stdout(const std::string& s);

// For a tool that serves a stream of generations (--serve): memory freed
// after one generation is kept for the next rather than handed back to the
// system and faulted in again, and where standard input or output is a
// pipe it holds a megabyte, so a generation passes in a few writes.
void serving();

}  // namespace gp
