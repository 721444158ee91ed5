// One config parser for every tool: "key value" lines, '#' comments, and
// --key=value overrides from the command line.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "gp/sexpr.hpp"

namespace gp {

class Config {
public:
	// Reads a file; throws InputError at the line of an unknown key or bad
	// value, suggesting the nearest known key.
	void load(const std::string& path);
	// The same for a file's text already read; `path` names it in errors
	// and gives the directory relative paths start from.
	void load_text(const std::string& text, const std::string& path);
	// Applies one "key=value" override given on the command line.
	void set_override(const std::string& key_value);
	void set(const std::string& key, const std::string& value, const std::string& source, int line, int col);

	bool has(const std::string& key) const;
	std::string str(const std::string& key) const;
	long integer(const std::string& key) const;
	double number(const std::string& key) const;  // "infinite" reads as infinity
	bool flag(const std::string& key) const;

	// Where a key was set ("command line" for overrides; line 0 when never set).
	struct Place {
		std::string source;
		int line = 0, col = 0;
	};
	Place place(const std::string& key) const;
	// An InputError at the place the key was set.
	InputError error_at(const std::string& key, const std::string& msg) const;
	// Checks the values that only fail together (fractions summing past 1);
	// throws at the line of the key given last.  Tools call it once the file
	// and every override are read.
	void check() const;
	static constexpr size_t max_config_bytes = 1 << 20;

	// Node switches given as "Name 0" / "Name 1", in file order.
	const std::vector<std::pair<std::string, bool>>& node_switches() const { return node_switches_; }
	// Where each switch was given; `builtin` false for a name that may be a
	// defined node's, checked when the problem is loaded.
	struct SwitchPlace {
		std::string source;
		int line, col;
		bool builtin;
	};
	const std::vector<SwitchPlace>& switch_places() const { return switch_places_; }
	// The words of a list-of-paths key (nodes, plugins), each made absolute
	// from the config's directory.
	std::vector<std::string> paths(const std::string& key) const;
	// The whole config in "key value" form, keys in a fixed order.
	std::string dump() const;
	// The directory of the loaded file, for paths relative to it.
	const std::string& base_dir() const { return base_dir_; }

	static std::vector<std::string> known_keys();
	static std::string nearest_key(const std::string& key);

private:
	std::map<std::string, std::string> values_;
	std::map<std::string, Place> places_;
	std::vector<std::pair<std::string, bool>> node_switches_;
	std::vector<SwitchPlace> switch_places_;
	std::string base_dir_ = ".";
};

// Node config names every problem may switch (used to accept "Sin 0" before
// the problem is known).
bool is_node_config_name(const std::string& name);
// True for a name a defined node could have that is no config key: its
// "name 0" line is kept as a switch for the problem to check.
bool could_name_node(const std::string& name);

}  // namespace gp
