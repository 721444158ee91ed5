// Data-root addresses, as far as ghost-render needs them:
//   Job:Sequence:Category:Character.Batch:Run:Section:Format
// No wildcards; every level must be a plain name.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace render {

// Level indexes.
enum Level { Job, Sequence, Category, Character, Batch, Run, Section, Format, level_count };

// "job", "sequence" ... "format".
const char* level_name(size_t level);

// $GP_DATA_ROOT, or $HOME/gp-data when unset or empty.
std::string data_root();

// True for text that is meant as an address rather than a path: it has a
// ':' and no '/'.
bool looks_like_address(const std::string& text);

// Splits an address into level names; throws std::runtime_error naming the
// address and the bad level.
std::vector<std::string> parse_address(const std::string& text);
std::string format_address(const std::vector<std::string>& levels);
// The directory an address names under the data root.
std::string address_path(const std::vector<std::string>& levels);

// The address of a directory inside the data root, or nothing when it lies
// outside.
std::optional<std::vector<std::string>> address_of_path(const std::string& path);

// The visualisation address of a run (its first six levels), with a section
// and a format: Job:Sequence:visualisation:Character.Batch:Run:SECTION:FORMAT.
std::vector<std::string> visualisation_address(const std::vector<std::string>& run, const std::string& section,
                                               const std::string& format);

}  // namespace render
