// Blends (thesis 6.8): one record driving a character with two controller
// sets, say a walker and a balancer.  The record stays an ordinary one-line
// record: its controllers are named SET:CONTROLLER (walk:knee.l,
// balance:knee.l) and a field (blend STABLE UNSTABLE) names the two sets,
// stable first.  Crossover and mutation work on it unchanged, since they
// pair controllers by name.  The character's (stability ...) says when
// each set drives.
#pragma once
#include <string>
#include <vector>

#include "gp/individual.hpp"

namespace sim {

// "walk:knee.l".
std::string set_controller_name(const std::string& set, const std::string& controller);
std::vector<std::string> set_controller_names(const std::string& set, const std::vector<std::string>& controllers);

// A set name is a plain word: letters, digits, '-' and '_'.
bool is_set_name(const std::string& name);

// The sets named by a record's (blend STABLE UNSTABLE) field into sets[0],
// sets[1]; false when it has none.  Throws std::runtime_error naming the
// record for a malformed field.
bool blend_field(const gp::Individual& ind, std::string sets[2]);

// Whether any controller of the record belongs to a set (its name has a
// SET: prefix); `set` empty asks about any set.
bool has_set_controllers(const gp::Individual& ind, const std::string& set = "");

// Throws std::runtime_error when a record cannot go into a blend: it is a
// blend already, or lacks one of `controllers` (when not empty).
void check_blendable(const gp::Individual& ind, const std::vector<std::string>& controllers);

// The blend of two plain records: every controller of each, renamed into its
// set, and the (blend ...) field.  `controllers` (when not empty) are the
// names every set must carry; a missing one throws std::runtime_error.
// Throws too when a record is a blend already or a set name is bad.
gp::Individual make_blend(const gp::Individual& stable, const gp::Individual& unstable, const std::string& stable_set,
                          const std::string& unstable_set, const std::vector<std::string>& controllers);

}  // namespace sim
