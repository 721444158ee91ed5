#include "gp/address.hpp"

#include <cstdlib>
#include <filesystem>

#include <pwd.h>
#include <unistd.h>

namespace gp {

namespace fs = std::filesystem;

static const char* level_names[] = {"job", "sequence", "category", "character", "batch", "run", "section", "format"};

const char* level_name(size_t level) { return level < level_count ? level_names[level] : "level"; }

std::string level_label(size_t level) {
	return "level " + std::to_string(level + 1) + " (" + level_name(level) + ")";
}

AddressError::AddressError(const std::string& text, const std::string& problem)
    : std::runtime_error("address \"" + text + "\": " + problem) {}

// $HOME, or the account's home directory when HOME is unset (cron, bare CI
// runners), as the Python tools and the shell scripts do.
static std::string home_dir() {
	const char* home = std::getenv("HOME");
	if (home && *home) return home;
	const passwd* entry = getpwuid(getuid());
	return entry && entry->pw_dir ? entry->pw_dir : ".";
}

std::string data_root() {
	const char* root = std::getenv("GP_DATA_ROOT");
	if (root && *root) return fs::absolute(root).lexically_normal().string();
	return (fs::path(home_dir()) / "gp-data").lexically_normal().string();
}

bool looks_like_address(const std::string& text) {
	return text.find(':') != std::string::npos && text.find('/') == std::string::npos;
}

static bool name_char(char c) {
	return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
}

// The checks, and the words, of gppipe._check_level without wildcards.
static void check_level(const std::string& text, size_t index, const std::string& name) {
	std::string where = level_label(index);
	if (name.empty()) throw AddressError(text, where + " is empty");
	if (name.find("..") != std::string::npos)
		throw AddressError(text, where + " is \"..\": an address cannot leave the data root");
	if (name.find('/') != std::string::npos) throw AddressError(text, where + " contains \"/\": levels are names, not paths");
	if (name.find('.') != std::string::npos)
		throw AddressError(text, where + " contains \".\": only the character and the batch are joined by \".\"");
	if (name.find('+') != std::string::npos)
		throw AddressError(text, where + " has the wildcard \"+\", but one directory is needed here");
	for (size_t i = 0; i < name.size(); i++) {
		if (name_char(name[i])) continue;
		// The whole character, as Python names it: a UTF-8 sequence is one.
		size_t n = 1;
		if ((unsigned char)name[i] >= 0xC0)
			while (i + n < name.size() && ((unsigned char)name[i + n] & 0xC0) == 0x80) n++;
		throw AddressError(text, where + " has a bad character \"" + name.substr(i, n) +
		                             "\": names use letters, digits, \"-\" and \"_\"");
	}
}

std::vector<std::string> parse_address(const std::string& text) {
	if (text.empty()) throw AddressError(text, "it is empty");
	std::vector<std::string> fields;
	for (size_t start = 0;;) {
		size_t colon = text.find(':', start);
		fields.push_back(text.substr(start, colon - start));
		if (colon == std::string::npos) break;
		start = colon + 1;
	}
	bool joined = fields.size() > Character && fields[Character].find('.') != std::string::npos;
	size_t count = fields.size() + (joined ? 1 : 0);
	if (count > level_count)
		throw AddressError(text, "it has " + std::to_string(count) +
		                             " levels; an address has at most 8 "
		                             "(Job:Sequence:Category:Character.Batch:Run:Section:Format)");
	std::vector<std::string> levels;
	for (size_t n = 0; n < fields.size(); n++) {
		const std::string& f = fields[n];
		if (n == Character && f.find("..") == std::string::npos && f.find('/') == std::string::npos &&
		    f.find('.') != std::string::npos) {
			size_t dot = f.find('.');
			check_level(text, Character, f.substr(0, dot));
			check_level(text, Batch, f.substr(dot + 1));
			levels.push_back(f.substr(0, dot));
			levels.push_back(f.substr(dot + 1));
			continue;
		}
		if (n == Character + 1 && !joined)
			throw AddressError(text, level_label(Batch) +
			                             " is missing: join it to the character with \".\" (as in biped.batch-001), not \":\"");
		check_level(text, levels.size(), f);
		levels.push_back(f);
	}
	return levels;
}

std::string format_address(const std::vector<std::string>& levels) {
	std::string out;
	for (size_t i = 0; i < levels.size(); i++) {
		if (i > 0) out += i == Batch ? '.' : ':';
		out += levels[i];
	}
	return out;
}

std::string address_path(const std::vector<std::string>& levels) {
	fs::path p = data_root();
	for (const std::string& l : levels) p /= l;
	return p.string();
}

std::optional<std::vector<std::string>> address_of_path(const std::string& path) {
	std::error_code ec;
	fs::path root = fs::weakly_canonical(data_root(), ec);
	if (ec) return std::nullopt;
	fs::path p = fs::weakly_canonical(path, ec);
	if (ec) return std::nullopt;
	fs::path rel = p.lexically_relative(root);
	if (rel.empty() || *rel.begin() == "..") return std::nullopt;
	std::vector<std::string> levels;
	for (const fs::path& part : rel) {
		std::string s = part.string();
		if (s.empty() || s == ".") continue;
		levels.push_back(s);
	}
	if (levels.empty() || levels.size() > level_count) return std::nullopt;
	try {
		parse_address(format_address(levels));
	} catch (const AddressError&) {
		return std::nullopt;
	}
	return levels;
}

static bool inside(const fs::path& real_root, const fs::path& real) {
	std::string r = real_root.string(), p = real.string();
	if (p == r) return true;
	if (!r.empty() && r.back() != '/') r += '/';
	return p.compare(0, r.size(), r) == 0;
}

// Resolves symbolic links in every part that exists, as Python's
// os.path.realpath does; the parts that do not exist yet are kept.
static fs::path real_path(const fs::path& p) {
	std::error_code ec;
	fs::path out = fs::weakly_canonical(fs::absolute(p), ec);
	return ec ? fs::absolute(p).lexically_normal() : out;
}

std::string confine(const std::string& root, const std::string& path) {
	fs::path real_root = real_path(root);
	fs::path full = fs::path(root) / path;
	fs::path real = real_path(full);
	if (inside(real_root, real)) return real.string();
	fs::path abs_root = fs::absolute(root).lexically_normal();
	fs::path rel = fs::absolute(full).lexically_normal().lexically_relative(abs_root);
	std::vector<std::string> parts;
	bool names = !rel.empty();
	for (const fs::path& part : rel) {
		std::string s = part.string();
		if (s.empty() || s == ".") continue;
		parts.push_back(s);
		for (char c : s)
			if (!name_char(c)) names = false;
	}
	std::string address = names && !parts.empty() && parts.size() <= level_count ? format_address(parts) : full.string();
	fs::path step = abs_root;
	for (const std::string& part : parts) {
		step /= part;
		std::error_code ec;
		if (fs::is_symlink(fs::symlink_status(step, ec)) && !inside(real_root, real_path(step)))
			throw OutsideRootError(address, "symbolic link " + step.string() + " leads outside the data root (to " +
			                                real_path(step).string() + ")");
	}
	throw OutsideRootError(address, full.string() + " lies outside the data root " + root);
}

std::string confine_path(const std::string& path) {
	fs::path root = fs::absolute(data_root()).lexically_normal();
	fs::path p = fs::absolute(path).lexically_normal();
	fs::path rel = p.lexically_relative(root);
	if (!rel.empty() && *rel.begin() != "..") return confine(root.string(), p.string());
	return p.string();
}

}  // namespace gp
