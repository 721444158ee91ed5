// One libFuzzer binary per target: built with -DFUZZ_TARGET=config (or
// character, records) by `make fuzz`.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return fuzz::FUZZ_TARGET(data, size); }
