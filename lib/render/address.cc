#include "render/address.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <pwd.h>
#include <unistd.h>

namespace render {

namespace fs = std::filesystem;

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

static const char* level_names[] = {"job", "sequence", "category", "character", "batch", "run", "section", "format"};

const char* level_name(size_t level) { return level < level_count ? level_names[level] : "level"; }

static void check_name(const std::string& text, const std::string& name, int level) {
	auto fail = [&](const std::string& why) {
		throw std::runtime_error("address \"" + text + "\": " + level_names[level] + " level " + why);
	};
	if (name.empty()) fail("is empty");
	if (name.find("..") != std::string::npos) fail("contains \"..\"");
	for (char c : name)
		if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
			fail(std::string("\"") + name + "\" has '" + c + "': names are letters, digits, '-' and '_'");
}

std::vector<std::string> parse_address(const std::string& text) {
	std::vector<std::string> fields;
	size_t start = 0;
	for (;;) {
		size_t colon = text.find(':', start);
		fields.push_back(text.substr(start, colon - start));
		if (colon == std::string::npos) break;
		start = colon + 1;
	}
	std::vector<std::string> levels;
	for (size_t i = 0; i < fields.size(); i++) {
		const std::string& f = fields[i];
		if (levels.size() == Character && f.find("..") == std::string::npos && f.find('.') != std::string::npos) {
			size_t dot = f.find('.');
			levels.push_back(f.substr(0, dot));
			levels.push_back(f.substr(dot + 1));
		} else {
			levels.push_back(f);
		}
	}
	if (levels.size() > level_count)
		throw std::runtime_error("address \"" + text + "\" has more than 8 levels "
		                         "(Job:Sequence:Category:Character.Batch:Run:Section:Format)");
	if (levels.size() > Batch && fields.size() > Character && fields[Character].find('.') == std::string::npos)
		throw std::runtime_error("address \"" + text + "\": join the character and the batch with \".\" "
		                         "(as in biped.batch-001), not \":\"");
	for (size_t i = 0; i < levels.size(); i++) check_name(text, levels[i], int(i));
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
	} catch (const std::runtime_error&) {
		return std::nullopt;
	}
	return levels;
}

std::vector<std::string> visualisation_address(const std::vector<std::string>& run, const std::string& section,
                                               const std::string& format) {
	std::vector<std::string> v(run.begin(), run.begin() + std::min<size_t>(run.size(), Run + 1));
	if (v.size() > Category) v[Category] = "visualisation";
	v.push_back(section);
	v.push_back(format);
	return v;
}

}  // namespace render
