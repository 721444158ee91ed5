// gp-address: data-root addresses and run layout for the shell drivers and
// awk, as the C++ tools read them (lib/gp/address, lib/gp/rundir), so that
// no script parses an address or spells a run's file names itself.
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "gp/address.hpp"
#include "gp/cli.hpp"
#include "gp/problem.hpp"
#include "gp/rundir.hpp"
#include "gp/sexpr.hpp"

static const char usage[] =
    "usage: gp-address ADDRESS...                    the directory each address names\n"
    "       gp-address -p PATH...                    each path resolved, kept in the data root\n"
    "       gp-address -a PATH...                    the address of each directory in the data root\n"
    "       gp-address --visualisation SECTION:FORMAT RUN_ADDRESS\n"
    "                                                a run's visualisation address\n"
    "       gp-address --layout [RUN]                the run layout, NAME PATH per line\n"
    "       gp-address --run RUN|RUN_ADDRESS         a driver's start: the run's directories made,\n"
    "                                                then share, run and the layout, NAME PATH per line\n"
    "       gp-address --last-generation RUN         a run's last gen-NNN.sx and NNN\n"
    "       gp-address --generation NAME...          NNN of each gen-NNN.sx name\n"
    "       gp-address --root | --share | --failed-fitness | --passing-floor\n"
    "Paths are refused (exit 1) when a symbolic link leads them out of the data root;\n"
    "a malformed address is a usage error (exit 2).\n";

static void print(const std::string& line) { gp::write_stdout(line + "\n"); }

static int body(gp::Cli& cli) {
	int modes = 0;
	for (const char* m : {"-a", "-p", "--root", "--share", "--failed-fitness", "--passing-floor", "--layout",
	                      "--generation", "--visualisation", "--last-generation", "--run"})
		modes += cli.has(m);
	if (modes > 1) throw gp::UsageError("one mode at a time");
	auto no_args = [&] {
		if (!cli.args.empty()) throw gp::UsageError("unexpected argument '" + cli.args[0] + "'");
	};
	auto one_arg = [&](const char* what) {
		if (cli.args.size() != 1) throw gp::UsageError(std::string("give one ") + what);
		return cli.args[0];
	};
	if (cli.has("--root")) return no_args(), print(gp::data_root()), 0;
	if (cli.has("--share")) return no_args(), print(gp::share_dir()), 0;
	if (cli.has("--failed-fitness")) return no_args(), print(gp::format_number(gp::kFailedFitness)), 0;
	if (cli.has("--passing-floor")) return no_args(), print(gp::format_number(gp::kLowestPassingFitness)), 0;
	if (cli.has("--layout")) {
		if (cli.args.size() > 1) throw gp::UsageError("one run at most");
		std::string run = cli.args.empty() ? "" : gp::confine_path(cli.args[0]) + "/";
		for (const gp::RunFile& f : gp::run_layout()) print(std::string(f.name) + " " + run + f.path);
		return 0;
	}
	// Everything gp-evolve needs to begin, in one process: the run (a path
	// or an address), resolved and confined; its directories of records,
	// statistics and raw files and the work directory, made; the share
	// directory, the run and every layout name, absolute.
	if (cli.has("--run")) {
		const std::string& given = one_arg("run");
		std::string run = gp::looks_like_address(given)
		                      ? gp::confine(gp::data_root(), gp::address_path(gp::parse_address(given)))
		                      : gp::confine_path(given);
		for (const char* dir : {"syntax", "statistics", "raw", "tmp"}) {
			std::error_code ec;
			std::filesystem::create_directories(run + "/" + gp::run_file(dir), ec);
			if (ec) throw std::runtime_error("cannot create " + run);
		}
		print("share " + gp::share_dir());
		print("run " + run);
		for (const gp::RunFile& f : gp::run_layout()) print(std::string(f.name) + " " + run + "/" + f.path);
		return 0;
	}
	if (cli.has("--last-generation")) {
		auto last = gp::last_generation_file(gp::confine_path(one_arg("run")));
		print(last.first + " " + std::to_string(last.second));
		return 0;
	}
	if (cli.args.empty()) throw gp::UsageError("nothing to resolve");
	if (cli.has("--visualisation")) {
		std::string sf = cli.get("--visualisation");
		size_t colon = sf.find(':');
		if (colon == std::string::npos) throw gp::UsageError("--visualisation needs SECTION:FORMAT");
		auto run = gp::parse_address(one_arg("run address"));
		if (run.size() != gp::Run + 1) throw gp::UsageError("\"" + cli.args[0] + "\" is not a run address");
		print(gp::format_address(gp::visualisation_address(run, sf.substr(0, colon), sf.substr(colon + 1))));
		return 0;
	}
	int status = 0;
	for (const std::string& a : cli.args) {
		if (cli.has("--generation")) {
			int g = gp::generation_of(a);
			if (g > 0) {
				print(std::to_string(g));
			} else {
				std::fprintf(stderr, "gp-address: %s: not a generation file name (gen-NNN.sx)\n", a.c_str());
				status = 1;
			}
		} else if (cli.has("-a")) {
			auto levels = gp::address_of_path(gp::confine_path(a));
			if (!levels) throw std::runtime_error(a + ": not a directory an address can name in the data root " + gp::data_root());
			print(gp::format_address(*levels));
		} else if (cli.has("-p")) {
			print(gp::confine_path(a));
		} else {
			print(gp::confine(gp::data_root(), gp::address_path(gp::parse_address(a))));
		}
	}
	return status;
}

int main(int argc, char** argv) {
	return gp::run_tool("gp-address", usage,
	                    {{"-a", false}, {"-p", false}, {"--root", false}, {"--share", false}, {"--failed-fitness", false},
	                     {"--passing-floor", false}, {"--layout", false}, {"--generation", false},
	                     {"--visualisation", true}, {"--last-generation", false}, {"--run", false}},
	                    argc, argv, body);
}
