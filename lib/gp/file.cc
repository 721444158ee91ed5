#include "gp/file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace gp {

// DIR/.STEM.tmpPID.EXT for DIR/STEM.EXT.
static std::string temporary_name(const std::string& path) {
	std::filesystem::path p(path);
	std::string name = "." + p.stem().string() + ".tmp" + std::to_string(getpid()) + p.extension().string();
	return (p.parent_path() / name).string();
}

void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& fill) {
	std::string tmp = temporary_name(path);
	try {
		fill(tmp);
	} catch (...) {
		std::remove(tmp.c_str());
		throw;
	}
	if (std::rename(tmp.c_str(), path.c_str()) != 0) {
		int err = errno;
		std::remove(tmp.c_str());
		throw std::runtime_error(path + ": " + std::strerror(err));
	}
}

void write_file(const std::string& path, const std::string& text) {
	write_atomically(path, [&](const std::string& tmp) {
		FILE* f = std::fopen(tmp.c_str(), "wb");
		if (!f) throw std::runtime_error(path + ": " + std::strerror(errno));
		bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
		if (std::fclose(f) != 0 || !ok) throw std::runtime_error(path + ": write failed");
	});
}

}  // namespace gp
