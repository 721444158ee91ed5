#include "gp/problem.hpp"

#include <cmath>
#include <cstdlib>
#include <sys/stat.h>
#include <unistd.h>

namespace gp {

double EvalContext::phi() const {
	if (generations <= 0) return 1;
	double p = std::sqrt(double(generation) / double(generations));
	return p > 1 ? 1 : p;
}

static bool is_dir(const std::string& p) {
	struct stat st;
	return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

static bool is_file(const std::string& p) {
	struct stat st;
	return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string share_dir() {
	if (const char* env = std::getenv("GP_SHARE"); env && *env) return env;
	char buf[4096];
	ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
	if (n > 0) {
		buf[n] = 0;
		std::string dir(buf);
		dir.erase(dir.rfind('/'));
		for (const char* rel : {"/../share/gp", "/../share", "/../../share"})
			if (is_dir(dir + rel + "/characters")) return dir + rel;
	}
	return "/usr/local/share/gp";
}

// The thesis's character names, as its config files spell them, and the
// shipped characters they are (appendix B.2's BipedStats: the biped with
// feet, whose stats lines are written as for any character).
static const struct { const char* thesis; const char* shipped; } aliases[] = {
    {"BipedStats", "biped-feet"},
};

std::string character_alias(const std::string& name) {
	for (const auto& a : aliases)
		if (name == a.thesis) return a.shipped;
	return name;
}

std::string find_character(const std::string& given, const std::string& config_dir) {
	const std::string name = character_alias(given);
	if (name.find('/') != std::string::npos || (name.size() > 3 && name.compare(name.size() - 3, 3, ".sx") == 0)) {
		if (name[0] == '/') return is_file(name) ? name : "";  // not a device such as /dev/zero
		if (is_file(config_dir + "/" + name)) return config_dir + "/" + name;
		return is_file(name) ? name : "";
	}
	std::string path = share_dir() + "/characters/" + name + ".sx";
	if (is_file(path)) return path;
	return "";
}

std::string find_seed_file(const std::string& name, const std::string& config_dir) {
	if (name.empty()) return "";
	if (name.find('/') != std::string::npos || (name.size() > 3 && name.compare(name.size() - 3, 3, ".sx") == 0)) {
		if (name[0] == '/') return is_file(name) ? name : "";
		if (is_file(config_dir + "/" + name)) return config_dir + "/" + name;
		return is_file(name) ? name : "";
	}
	std::string path = share_dir() + "/blends/" + name + ".sx";
	return is_file(path) ? path : "";
}

std::string find_config(const std::string& name) {
	if (is_file(name) || name == "-" || name.find('/') != std::string::npos) return name;
	for (const char* ext : {"", ".cfg"}) {
		std::string path = share_dir() + "/configs/" + name + ext;
		if (is_file(path)) return path;
	}
	return name;
}

}  // namespace gp
