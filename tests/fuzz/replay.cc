// replay TARGET FILE...: feeds each file to the fuzz target's entry, as
// the libFuzzer binary would, and says which file it is on, so a kept
// input that crashes or hangs again is named.  Exit 0 when every file
// went through; a bug aborts.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "targets.hpp"

int main(int argc, char** argv) {
	if (argc < 2 || !fuzz::find(argv[1])) {
		std::fprintf(stderr, "usage: replay config|character|records FILE...\n");
		return 2;
	}
	fuzz::Entry entry = fuzz::find(argv[1]);
	for (int i = 2; i < argc; i++) {
		std::ifstream in(argv[i], std::ios::binary);
		if (!in) {
			std::fprintf(stderr, "replay: %s: cannot read\n", argv[i]);
			return 1;
		}
		std::ostringstream text;
		text << in.rdbuf();
		std::string s = text.str();
		std::fprintf(stderr, "replay: %s %s\n", argv[1], argv[i]);
		entry(reinterpret_cast<const uint8_t*>(s.data()), s.size());
	}
	return 0;
}
