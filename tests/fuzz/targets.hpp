// The fuzz targets of the readers: each entry takes one input (a config
// file, a character file, a stream of records) and feeds it to the same
// code the tools use.  Input the readers refuse with an InputError is
// fine; anything else they do (another exception, a crash, a hang, a
// leak, a record that does not read back as it was written) is a bug.
// Built into libFuzzer binaries by tests/fuzz/libfuzzer.cc (`make fuzz`)
// and into tests/fuzz/replay (g++, `make test`), which feeds the inputs
// kept under tests/fuzz/corpus/ to the same entries.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace fuzz {

// Each returns 0; a bug aborts (with a message on stderr).
int config(const uint8_t* data, size_t size);
int character(const uint8_t* data, size_t size);
int records(const uint8_t* data, size_t size);

// The entry of a target by name ("config", "character", "records"), or nullptr.
using Entry = int (*)(const uint8_t*, size_t);
Entry find(const std::string& name);

}  // namespace fuzz
