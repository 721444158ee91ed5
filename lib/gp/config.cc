#include "gp/config.hpp"
#include "gp/problem.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace gp {

namespace {

enum class Type { Int, Number, String, Flag, Choice };

constexpr double max_int = 9007199254740992.0;  // 2^53: larger would not stay exact

struct KeyInfo {
	const char* name;
	Type type;
	const char* fallback;          // default value
	const char* choices = nullptr; // Choice: space-separated words
	// Int and Number: the values allowed, so a nonsensical setting is
	// refused when the config is read rather than crashing ODE later.
	double lo = -INFINITY, hi = INFINITY;
	bool lo_open = false;          // lo itself excluded
	bool infinite_ok = false;      // "infinite" allowed (Number)
};

constexpr KeyInfo integer(const char* name, const char* fallback, double lo, double hi = max_int) {
	return {name, Type::Int, fallback, nullptr, lo, hi};
}
constexpr KeyInfo number(const char* name, const char* fallback, double lo = -INFINITY, double hi = INFINITY,
                         bool lo_open = false, bool infinite_ok = false) {
	return {name, Type::Number, fallback, nullptr, lo, hi, lo_open, infinite_ok};
}
constexpr KeyInfo fraction(const char* name, const char* fallback) { return number(name, fallback, 0, 1); }
constexpr KeyInfo unbounded(const char* name, const char* fallback) {
	return number(name, fallback, 0, INFINITY, false, true);
}

// Every key the toolkit knows, with its default.  The thesis's keys (its
// appendix B.2) come first.
const KeyInfo keys[] = {
    {"character", Type::String, "quartic"},
    integer("population", "500", 1, 1e8),
    integer("generations", "50", 1),
    integer("tournamentSize", "7", 1, 1e6),  // larger only slows selection
    // 1: of the individuals with one fitness only the first (by id) is ranked by it in tournaments.
    {"uniqueFitness", Type::Flag, "0"},
    integer("nodeLimit", "100", 3),
    integer("adfs", "0", 0, 16),
    integer("adfArgs", "2", 0, 16),
    integer("adfNodeLimit", "30", 1),
    {"crowding", Type::Flag, "0"},
    integer("crowdGenerations", "0", 0),
    {"evolutionType", Type::Choice, "singleGroup", "singleGroup multiGroup"},
    integer("groupGenerations", "10", 1),
    integer("numGroups", "1", 1, 1e6),
    // With multiGroup: the best of each group that replace the next group's worst, instead of a merge.
    integer("migrants", "0", 0, 1e8),
    fraction("mutationFraction", "0.1"),
    fraction("recombinationFraction", "0.8"),
    // Constant mutation: the part of the children that only perturb constants.
    fraction("constMutationFraction", "0"),
    number("constMutationDeviation", "0.1", 0, 1e300),
    // Climbing: the part of the children that are the elite with constants moved.
    fraction("climbFraction", "0"),
    fraction("initMutationFraction", "0.2"),
    fraction("initRecombinationFraction", "0.6"),
    // The part of generation 1's random controllers rooted at (iflz CLOCK ...).
    fraction("initClockFraction", "0"),
    // Generation 1 partly from records of a file (hand-written controllers,
    // say): the file, the part of the population, and how many constants
    // each copy has moved (1 to N; 0 moves every one).
    {"initSeed", Type::String, ""},
    fraction("initSeedFraction", "0"),
    integer("initSeedConstants", "4", 0, 1e6),
    integer("perGenerationOutput", "9", 0),
    integer("finalGenerationOutput", "20", 0),
    number("heightLimit", "10", -INFINITY, INFINITY, false, true),
    integer("maxSteps", "1000", 1),
    number("worldGravity", "-9.81"),
    number("worldCFM", "1e-5", 0, INFINITY, true),  // 0 leaves ODE's constraints singular
    fraction("worldERP", "0.2"),
    number("worldSurfaceLayer", "0.001", 0),
    unbounded("worldMCVel", "infinite"),
    number("cSoftCFM", "0.001", 0),
    fraction("cSoftERP", "0.4"),
    unbounded("cMu", "infinite"),
    fraction("cBounce", "0.05"),
    number("cBounceVel", "0.5", 0),
    // Beyond the thesis.
    integer("seed", "1", 0),
    number("stepSize", "0.01", 1e-6, 1),
    {"worldStepper", Type::Choice, "step", "step quick"},
    // Bounded so that every constant drawn (mean + deviation * normal) is finite.
    number("constMean", "0", -1e300, 1e300),
    number("constDeviation", "1", 0, 1e300),
    {"sshloginfile", Type::String, ""},
    // Node kinds of the user's (gp-nodes(7)): definition files and plug-ins,
    // each a space-separated list of paths relative to the config.
    {"nodes", Type::String, ""},
    {"plugins", Type::String, ""},
    integer("parallelJobs", "0", 0, 1e6),
    // The N best of each group copied unchanged into the next generation.
    integer("elitism", "0", 0, 1e8),
    // A run whose best fitness reaches this value ends there; unset, it never stops early.
    number("stopFitness", ""),
};

const char* node_names[] = {"Add", "Sub",   "Mul",     "Div",     "Iflz", "Sin", "Cos", "Max", "Min",
                            "Fmod", "Const", "Joint",   "Contact", "Balance", "Time", "Set", "Input", "Osc", "Clip"};

const KeyInfo* find_key(const std::string& name) {
	for (const KeyInfo& k : keys)
		if (name == k.name) return &k;
	return nullptr;
}

size_t edit_distance(const std::string& a, const std::string& b) {
	std::vector<size_t> row(b.size() + 1);
	for (size_t j = 0; j <= b.size(); j++) row[j] = j;
	for (size_t i = 1; i <= a.size(); i++) {
		size_t diag = row[0];
		row[0] = i;
		for (size_t j = 1; j <= b.size(); j++) {
			size_t up = row[j];
			bool same = std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
			row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
			diag = up;
		}
	}
	return row[b.size()];
}

// "from 0 to 1", "at least 1", "greater than 0" ...
std::string range_text(const KeyInfo& k) {
	// Plain decimals ("100000000", "0.000001") read better here than 1e+08.
	auto num = [](double v) {
		if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string((long long)v);
		if (std::fabs(v) >= 1e15) return format_number(v);
		char text[32];
		std::snprintf(text, sizeof text, "%.12f", v);
		std::string t = text;
		t.erase(t.find_last_not_of('0') + 1);
		return t;
	};
	bool has_lo = std::isfinite(k.lo), has_hi = std::isfinite(k.hi) && !(k.type == Type::Int && k.hi == max_int);
	if (has_lo && has_hi && !k.lo_open) return "from " + num(k.lo) + " to " + num(k.hi);
	if (has_lo && has_hi) return "greater than " + num(k.lo) + " and at most " + num(k.hi);
	if (has_lo) return (k.lo_open ? "greater than " : "at least ") + num(k.lo);
	if (has_hi) return "at most " + num(k.hi);
	return "";
}

bool in_range(const KeyInfo& k, double d) {
	return (k.lo_open ? d > k.lo : d >= k.lo) && d <= k.hi;
}

bool parse_value(const KeyInfo& k, const std::string& v, std::string& why) {
	double d;
	switch (k.type) {
	case Type::Int:
		if (!parse_number(v, d) || d != std::floor(d) || !std::isfinite(d)) return why = "an integer", false;
		if (d > max_int) return why = "an integer no larger than 2^53", false;
		if (!in_range(k, d)) return why = "an integer " + range_text(k), false;
		return true;
	case Type::Number: {
		std::string what = k.infinite_ok ? "'infinite' or a number" : "a finite number";
		std::string range = range_text(k);
		d = INFINITY;  // the word "infinite"
		bool word = v == "infinite" || v == "infinity";
		if (!word && (!parse_number(v, d) || std::isnan(d))) return why = what, false;
		if ((std::isinf(d) && !k.infinite_ok) || !in_range(k, d))
			return why = what + (range.empty() ? "" : " " + range), false;
		return true;
	}
	case Type::Flag:
		if (v != "0" && v != "1") return why = "0 or 1", false;
		return true;
	case Type::Choice: {
		std::istringstream in(k.choices);
		std::string c;
		while (in >> c)
			if (c == v) return true;
		return why = std::string("one of: ") + k.choices, false;
	}
	case Type::String:
		if (v.empty()) return why = "a value", false;
		return true;
	}
	return false;
}

}  // namespace

bool could_name_node(const std::string& name) {
	if (name.empty() || find_key(name)) return false;
	for (char c : name)
		if (!(std::isalnum((unsigned char)c) || c == '_' || c == '-' || c == '.')) return false;
	return std::isalpha((unsigned char)name[0]);
}

bool is_node_config_name(const std::string& name) {
	for (const char* n : node_names)
		if (name == n) return true;
	return false;
}

std::vector<std::string> Config::known_keys() {
	std::vector<std::string> v;
	for (const KeyInfo& k : keys) v.push_back(k.name);
	for (const char* n : node_names) v.push_back(n);
	return v;
}

std::string Config::nearest_key(const std::string& key) {
	std::string best;
	size_t best_d = size_t(-1);
	for (const std::string& k : known_keys()) {
		size_t d = edit_distance(key, k);
		if (d < best_d) best_d = d, best = k;
	}
	return best;
}

void Config::set(const std::string& key, const std::string& value, const std::string& source, int line, int col) {
	if (is_node_config_name(key)) {
		if (value != "0" && value != "1")
			throw InputError(source, line, col, "node switch '" + key + "' takes 0 or 1, not '" + value + "'");
		node_switches_.emplace_back(key, value == "1");
		switch_places_.push_back(SwitchPlace{source, line, col, true});
		return;
	}
	const KeyInfo* k = find_key(key);
	if (!k && (value == "0" || value == "1") && could_name_node(key)) {
		// Perhaps a defined node's switch ("clamp 0"): the problem's node
		// set says when it is loaded (complete_node_set).
		node_switches_.emplace_back(key, value == "1");
		switch_places_.push_back(SwitchPlace{source, line, col, false});
		return;
	}
	if (!k) throw InputError(source, line, col, "unknown key '" + key + "' (did you mean '" + nearest_key(key) + "'?)");
	std::string why;
	if (!parse_value(*k, value, why))
		throw InputError(source, line, col, "bad value '" + value + "' for " + key + ": expected " + why);
	values_[key] = value;
	places_[key] = Place{source, line, col};
}

Config::Place Config::place(const std::string& key) const {
	auto it = places_.find(key);
	return it == places_.end() ? Place{"config", 0, 0} : it->second;
}

InputError Config::error_at(const std::string& key, const std::string& msg) const {
	Place p = place(key);
	return InputError(p.source, p.line, p.col, msg);
}

void Config::check() const {
	// Fractions of one generation's children: together at most all of them.
	for (auto [a, b] : {std::pair<const char*, const char*>{"recombinationFraction", "mutationFraction"},
	                    {"initRecombinationFraction", "initMutationFraction"}}) {
		double sum = number(a) + number(b);
		if (sum > 1 + 1e-12) {
			// Named at the one given last (an override, else the later line).
			Place pa = place(a), pb = place(b);
			bool at_b = !has(a) || (has(b) && (pb.line == 0 || (pa.line != 0 && pb.line > pa.line)));
			const char* key = at_b ? b : a;
			throw error_at(key, std::string(a) + " " + str(a) + " and " + b + " " + str(b) + " sum to " +
			                        format_number(sum) + ", more than 1 (every child is made one way)");
		}
	}
	if (number("constMutationFraction") > 0) {
		double sum = number("recombinationFraction") + number("mutationFraction") + number("constMutationFraction");
		if (sum > 1 + 1e-12)
			throw error_at("constMutationFraction",
			               "recombinationFraction " + str("recombinationFraction") + ", mutationFraction " +
			                   str("mutationFraction") + " and constMutationFraction " + str("constMutationFraction") +
			                   " sum to " + format_number(sum) + ", more than 1 (every child is made one way)");
	}
	if (number("initSeedFraction") > 0 && str("initSeed").empty())
		throw error_at("initSeedFraction", "initSeedFraction " + str("initSeedFraction") +
		                                       " needs initSeed (the file of records to start from)");
	if (number("climbFraction") > 0 && integer("elitism") < 1)
		throw error_at("climbFraction", "climbFraction " + str("climbFraction") +
		                                    " needs elitism of at least 1 (climbing starts from the elite)");
}

void Config::load(const std::string& path) {
	// A config is a few lines: a device or a huge file is not one.
	load_text(read_file(path, max_config_bytes), path);
}

void Config::load_text(const std::string& text, const std::string& path) {
	size_t slash = path.rfind('/');
	base_dir_ = slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
	std::istringstream in(text);
	std::string line;
	int lineno = 0;
	while (std::getline(in, line)) {
		lineno++;
		size_t hash = line.find('#');
		if (hash != std::string::npos) line.erase(hash);
		size_t b = line.find_first_not_of(" \t\r");
		if (b == std::string::npos) continue;
		size_t e = line.find_first_of(" \t\r", b);
		std::string key = line.substr(b, e - b);
		std::string value;
		if (e != std::string::npos) {
			size_t vb = line.find_first_not_of(" \t\r", e);
			if (vb != std::string::npos) {
				size_t ve = line.find_last_not_of(" \t\r");
				value = line.substr(vb, ve - vb + 1);
			}
		}
		// An unknown key is named as such (with the nearest key) even without a value.
		if (value.empty() && (find_key(key) || is_node_config_name(key)))
			throw InputError(path, lineno, int(b + 1), "key '" + key + "' has no value");
		if (value.find_first_of(" \t") != std::string::npos && find_key(key) && find_key(key)->type != Type::String)
			throw InputError(path, lineno, int(b + 1), "key '" + key + "' takes one value, got '" + value + "'");
		set(key, value, path, lineno, int(b + 1));
	}
}

void Config::set_override(const std::string& kv) {
	size_t eq = kv.find('=');
	if (eq == std::string::npos) throw InputError("command line", 0, 0, "override '--" + kv + "' needs =VALUE");
	set(kv.substr(0, eq), kv.substr(eq + 1), "command line", 0, 0);
}

bool Config::has(const std::string& key) const { return values_.count(key) > 0; }

std::string Config::str(const std::string& key) const {
	auto it = values_.find(key);
	if (it != values_.end()) return it->second;
	const KeyInfo* k = find_key(key);
	return k ? k->fallback : "";
}

double Config::number(const std::string& key) const {
	std::string v = str(key);
	if (v == "infinite" || v == "infinity") return INFINITY;
	double d = 0;
	parse_number(v, d);
	return d;
}

long Config::integer(const std::string& key) const { return long(number(key)); }

bool Config::flag(const std::string& key) const { return str(key) == "1"; }

std::vector<std::string> Config::paths(const std::string& key) const {
	std::vector<std::string> out;
	std::istringstream words(str(key));
	for (std::string w; words >> w;) {
		if (w[0] != '/') {
			std::string joined = base_dir_ + "/" + w;
			char* abs = realpath(joined.c_str(), nullptr);
			if (abs) w = abs, free(abs);
			else w = joined;
		}
		out.push_back(w);
	}
	return out;
}

std::string Config::dump() const {
	std::string out;
	for (const KeyInfo& k : keys) {
		std::string v = str(k.name);
		// A thesis name for a character is dumped as the shipped one it is.
		if (std::string(k.name) == "character") v = character_alias(v);
		// A character given as a relative path is made absolute, so the dump
		// reads the same from any directory.
		if (v.size() && std::string(k.name) == "character" && v[0] != '/' &&
		    (v.find('/') != std::string::npos || (v.size() > 3 && v.compare(v.size() - 3, 3, ".sx") == 0))) {
			char* abs = realpath((base_dir_ + "/" + v).c_str(), nullptr);
			if (abs) v = abs, free(abs);
		}
		// A seed file is named by the path it resolves to, so the dump
		// reads the same from any directory (and the run copies it).
		if (v.size() && std::string(k.name) == "initSeed") {
			std::string found = find_seed_file(v, base_dir_);
			char* abs = found.empty() ? nullptr : realpath(found.c_str(), nullptr);
			if (abs) v = abs, free(abs);
		}
		// So are node files and plug-ins.
		if (v.size() && (std::string(k.name) == "nodes" || std::string(k.name) == "plugins")) {
			std::string all;
			for (const std::string& p : paths(k.name)) all += (all.empty() ? "" : " ") + p;
			v = all;
		}
		if (!v.empty()) out += std::string(k.name) + " " + v + "\n";
	}
	for (const auto& s : node_switches_) out += s.first + (s.second ? " 1\n" : " 0\n");
	return out;
}

}  // namespace gp
