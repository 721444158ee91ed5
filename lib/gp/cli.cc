#include "gp/cli.hpp"
#include "problems/load.hpp"  // --print-config checks switches of defined nodes

#include "gp/address.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <malloc.h>
#include <unistd.h>

#include "gp/problem.hpp"

namespace gp {

static long to_long(const std::string& opt, const std::string& v) {
	char* end = nullptr;
	errno = 0;
	long n = std::strtol(v.c_str(), &end, 10);
	if (v.empty() || *end || errno) throw UsageError("option " + opt + " needs an integer, not '" + v + "'");
	return n;
}

long Cli::get_int(const std::string& opt) const { return to_long(opt, get(opt)); }

// A message may quote input bytes (a bad node name): control characters
// are shown as \xNN, so an error cannot move the cursor or end early at a NUL.
static std::string printable(const std::string& text) {
	std::string out;
	for (unsigned char c : text) {
		if (c >= 0x20 && c != 0x7f) {
			out += char(c);
		} else {
			char hex[5];
			std::snprintf(hex, sizeof hex, "\\x%02x", c);
			out += hex;
		}
	}
	return out;
}

// The options every tool reads, listed after its own in --help: each line
// with the option it is about (a tool lists only those its usage names).
struct CommonOption {
	const char* option;
	const char* help;
};
static const CommonOption common_help[] = {
    {"-c", "  -c CFG          config file, or a shipped config's name (quartic, creature ...)\n"},
    {"-s", "  -s SEED         the run seed (the config's seed key)\n"},
    {"-g", "  -g GEN          the generation (phi's g, and the ids of new records)\n"},
    {"-j", "  -j N            threads for scoring\n"},
    {"-v", "  -v              progress on stderr\n"},
    {"-c", "  --print-config  print the resolved config, every key, and exit\n"},
    {"-c", "  --KEY=VALUE     set a config key (see gp-config(5))\n"},
    {nullptr, "  -h, --help      this help\n"},
    {nullptr, "  --version       the toolkit's version\n"},
};

bool Cli::show_progress() const { return verbose || isatty(2); }

void write_stdout(const std::string& s) {
	if (std::fwrite(s.data(), 1, s.size(), stdout) != s.size() || std::fflush(stdout) != 0)
		throw std::runtime_error(std::string("write error: ") + std::strerror(errno));
}

void serving() {
	// A generation's text and records are made and freed again every
	// generation: below these sizes malloc keeps them in its heap.
	mallopt(M_MMAP_THRESHOLD, 32 << 20);
	mallopt(M_TRIM_THRESHOLD, 256 << 20);
#ifdef F_SETPIPE_SZ
	// Where a descriptor is no pipe, or the system refuses, it stays as it is.
	for (int fd : {0, 1}) (void)fcntl(fd, F_SETPIPE_SZ, 1 << 20);
#endif
}

// Whether a tool's usage line names a shared option ("[-g GEN]", "[-v]",
// "-c CFG"): an option a tool does not use is refused, not silently ignored,
// and not listed in its --help.
static bool uses(const char* usage, const std::string& opt) {
	std::string u(usage);
	return u.find("[" + opt + " ") != std::string::npos || u.find("[" + opt + "]") != std::string::npos ||
	       u.find(" " + opt + " ") != std::string::npos;
}

static void print_help(const char* usage) {
	std::printf("%s", usage);
	for (const CommonOption& o : common_help)
		if (!o.option || uses(usage, o.option)) std::printf("%s", o.help);
}

int run_tool(const char* tool, const char* usage, const std::vector<ToolOption>& own, int argc, char** argv,
             const std::function<int(Cli&)>& body) {
	Cli cli;
	cli.tool = tool;
	try {
		std::string config_path;
		std::vector<std::string>& overrides = cli.overrides;
		bool print_config = false;
		for (int i = 1; i < argc; i++) {
			std::string a = argv[i];
			auto value = [&](const std::string& name) -> std::string {
				if (i + 1 >= argc) throw UsageError("option " + name + " needs a value");
				return argv[++i];
			};
			if (a == "-h" || a == "--help") {
				print_help(usage);
				return 0;
			}
			if (a == "--version") {
				std::printf("%s (gp toolkit) %s\n", tool, GP_VERSION);
				return 0;
			}
			if (a == "--") {
				for (i++; i < argc; i++) cli.args.push_back(argv[i]);
				break;
			}
			const ToolOption* match = nullptr;
			std::string inline_value;
			bool has_inline = false;
			for (const ToolOption& o : own) {
				std::string n = o.name;
				if (a == n) match = &o;
				else if (o.takes_value && a.compare(0, n.size() + 1, n + "=") == 0 && n[1] == '-')
					match = &o, inline_value = a.substr(n.size() + 1), has_inline = true;
				if (match) break;
			}
			if ((a == "-c" || a == "-s" || a == "-g" || a == "-j" || a == "-v") && !uses(usage, a))
				throw UsageError("unknown option '" + a + "' (" + tool + " does not use it)");
			if (!match && !uses(usage, "-c") && a.compare(0, 2, "--") == 0 &&
			    (a == "--print-config" || a.find('=') != std::string::npos))
				throw UsageError("unknown option '" + a + "' (" + tool + " reads no config)");
			if (match) {
				cli.options[match->name] = match->takes_value ? (has_inline ? inline_value : value(a)) : "1";
			} else if (a == "-c") {
				config_path = value(a);
				cli.config_given = true;
			} else if (a == "-s") {
				cli.seed_given = true;
				overrides.push_back("seed=" + value(a));
			} else if (a == "-g") {
				cli.generation = int(to_long(a, value(a)));
				if (cli.generation < 1) throw UsageError("generations are numbered from 1");
			} else if (a == "-j") {
				cli.jobs = int(to_long(a, value(a)));
				if (cli.jobs < 1) throw UsageError("-j needs at least 1");
			} else if (a == "--print-config") {
				print_config = true;
			} else if (a == "-v") {
				cli.verbose = true;
			} else if (a.size() > 2 && a.compare(0, 2, "--") == 0 && a.find('=') != std::string::npos) {
				overrides.push_back(a.substr(2));
			} else if (a.size() > 1 && a[0] == '-') {
				throw UsageError("unknown option '" + a + "'");
			} else {
				cli.args.push_back(a);
			}
		}
		if (!config_path.empty()) cli.cfg.load(find_config(config_path));
		for (const std::string& o : overrides) cli.cfg.set_override(o);
		cli.cfg.check();
		if (print_config) {
			// A switch that may name a defined node is checked against the
			// problem's node set before the config is passed on.
			for (const auto& place : cli.cfg.switch_places())
				if (!place.builtin) {
					load_problem(cli.cfg);
					break;
				}
			write_stdout(cli.cfg.dump());
			return 0;
		}
		return body(cli);
	} catch (const UsageError& e) {
		std::fprintf(stderr, "%s: %s\n%s", tool, printable(e.what()).c_str(), usage);
		return 2;
	} catch (const OutsideRootError& e) {
		std::fprintf(stderr, "%s: %s\n", tool, printable(e.what()).c_str());
		return 1;
	} catch (const AddressError& e) {
		// A malformed address is a bad argument, as in the Python tools.
		std::fprintf(stderr, "%s: %s\n%s", tool, printable(e.what()).c_str(), usage);
		return 2;
	} catch (const InputError& e) {
		std::fprintf(stderr, "%s: %s: %s\n", tool, printable(e.where()).c_str(), printable(e.what()).c_str());
		return 1;
	} catch (const std::exception& e) {
		std::fprintf(stderr, "%s: %s\n", tool, printable(e.what()).c_str());
		return 1;
	}
}

}  // namespace gp
