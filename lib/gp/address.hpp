// Data-root addresses: the one C++ reading of
//   Job:Sequence:Category:Character.Batch:Run:Section:Format
// (gp-address(7)).  Every level is a plain name; the wildcard "+" is the
// Python tools' alone (pipeline/gppipe.py), which agree with this file on
// every address without one: tests/fixtures/addresses.txt holds the
// answers both, and the gp-address tool, are tested against.
//
// Here too is the data root, found once for C++, and the confinement rule
// every tool follows: a path, once its symbolic links are resolved, stays
// inside the resolved data root, or the tool refuses it naming the address
// and the link that leads out.
#pragma once
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gp {

// Level indexes.
enum Level { Job, Sequence, Category, Character, Batch, Run, Section, Format, level_count };

// "job", "sequence" ... "format".
const char* level_name(size_t level);
// "level 5 (batch)": how messages name a level.
std::string level_label(size_t level);

// A malformed address, or one that leads outside the data root.  what() is
// the whole message: address "TEXT": PROBLEM.
struct AddressError : std::runtime_error {
	AddressError(const std::string& text, const std::string& problem);
};

// $GP_DATA_ROOT, or $HOME/gp-data when unset or empty; without HOME the
// account's home directory.  Absolute and lexically normal.
std::string data_root();

// True for text that is meant as an address rather than a path: it has a
// ':' and no '/'.
bool looks_like_address(const std::string& text);

// Splits an address into level names; throws AddressError naming the
// address and the bad level.
std::vector<std::string> parse_address(const std::string& text);
std::string format_address(const std::vector<std::string>& levels);
// The directory an address names under the data root (not resolved).
std::string address_path(const std::vector<std::string>& levels);

// The address of a directory inside the data root, or nothing when it lies
// outside.
std::optional<std::vector<std::string>> address_of_path(const std::string& path);

// A path leading out of the data root through a symbolic link.
struct OutsideRootError : AddressError {
	using AddressError::AddressError;
};

// The real path of `path` (relative paths taken from `root`), which must
// stay inside the real `root` once symbolic links are followed; it need not
// exist yet.  Otherwise OutsideRootError naming the address and the link.
std::string confine(const std::string& root, const std::string& path);
// The path a tool uses for a path it was given: confined to the data root
// when it lies in the data root as written, absolute otherwise.
std::string confine_path(const std::string& path);

}  // namespace gp
