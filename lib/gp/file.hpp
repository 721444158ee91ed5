// Writing a file whole or not at all, for every tool that writes one: a
// reader of the file sees the old contents or the new, never a part.
#pragma once
#include <functional>
#include <string>

namespace gp {

// `fill` writes a temporary file beside `path` (in the same directory, so
// the rename is atomic; ending in the same extension, so a writer that picks
// its format by the name picks the same), which is then renamed over `path`.
// When fill throws, its exception passes on; when the rename fails, it
// throws "path: reason".  Either way the temporary file is removed.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& fill);

// The same for a whole text: throws "path: reason" when the temporary file
// cannot be created and "path: write failed" when it cannot be written.
void write_file(const std::string& path, const std::string& text);

}  // namespace gp
